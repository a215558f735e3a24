/* SPDX-License-Identifier: MIT */
/* kcsteer: one K&C characteristic from a rig test, both wheels or one, in kcsteer's
 * convention (docs/kc-data.md). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <kcsteer/kcdata.h>

#include "../base/base.h"
#include "kcdata_priv.h"

#define KC_NAN ((double)NAN)

static int strip(const char **s, const char *prefix)
{
    size_t n = strlen(prefix);
    if (strncmp(*s, prefix, n) != 0)
        return 0;
    *s += n;
    return 1;
}

/* Column channel name of @p base and @p side for @p axle: "front_toe_left" when the file
 * has it, else "toe_left". */
static void column_for(char *out, size_t size, const kcs_kcdata *d, const char *axle,
                       const char *base, const char *side)
{
    if (axle && axle[0]) {
        snprintf(out, size, "%s_%s_%s", axle, base, side);
        if (kcs_kcdata_has_channel(d, out))
            return;
    }
    snprintf(out, size, "%s_%s", base, side);
}

int kcs_kc_value(kcs_kc_source *out, const kcs_kcdata *d, size_t test, const char *axle,
                 const char *channel, double window, kcs_error *err)
{
    memset(out, 0, sizeof *out);
    out->value_left = out->value_right = out->hysteresis = KC_NAN;
    kcs_srcloc none = {NULL, 0, 0};
    const char *c = channel;
    char ax[8] = "";
    if (strip(&c, "front_"))
        snprintf(ax, sizeof ax, "front");
    else if (strip(&c, "rear_"))
        snprintf(ax, sizeof ax, "rear");
    else if (axle)
        snprintf(ax, sizeof ax, "%s", axle);
    static const char *const bases[] = {"toe", "camber", "lateral_displacement"};
    int q = -1;
    for (int i = 0; i < 3; i++)
        if (strip(&c, bases[i])) {
            q = i;
            break;
        }
    int side = -1; /* -1 both */
    if (q >= 0 && *c) {
        if (strcmp(c, "_left") == 0)
            side = KCS_KC_LEFT;
        else if (strcmp(c, "_right") == 0)
            side = KCS_KC_RIGHT;
        else
            q = -1;
    }
    if (q < 0) {
        static const char *const forms[] = {"toe", "toe_left", "toe_right", "camber",
                                            "camber_left", "camber_right"};
        char hint[48] = "";
        for (size_t i = 0; i < sizeof forms / sizeof forms[0]; i++)
            if (kcs_kcdata__distance(channel, forms[i]) <= 2) {
                snprintf(hint, sizeof hint, " (did you mean '%s'?)", forms[i]);
                break;
            }
        return kcs_error_set(err, KCS_ESCHEMA, none,
                             "unknown channel '%s'%s: expected toe, camber or "
                             "lateral_displacement, optionally with _left or _right", channel, hint);
    }
    kcs_kc_test kind = kcs_kcdata_test_kind(d, test);
    snprintf(out->channel, sizeof out->channel, "%s", channel);
    snprintf(out->test, sizeof out->test, "%s", kcs_kcdata_test_label(d, test));
    out->test_kind = kind;
    out->window = window;
    double v[2] = {KC_NAN, KC_NAN};
    kcs_kc_fit f[2];
    char names[2][80];
    double sum = 0.0;
    int used = 0;
    out->residual = 0.0;
    for (int s = 0; s < 2; s++) {
        if (side >= 0 && side != s)
            continue;
        column_for(names[s], sizeof names[s], d, ax, bases[q], s ? "right" : "left");
        int rc = kcs_kcdata_fit(&f[s], d, test, names[s], window, err);
        if (rc)
            return rc;
        if (kcs_kc_to_kcsteer(&v[s], kind, (kcs_kc_quantity)q, (kcs_kc_side)s, f[s].slope))
            return kcs_error_set(err, KCS_ESCHEMA, none, "test '%s' (%s) has no %s gradient",
                                 out->test, kcs_kc_test_name(kind), bases[q]);
        sum += v[s];
        used++;
        snprintf(out->chan[s], sizeof out->chan[s], "%s", names[s]);
        out->rig_slope[s] = f[s].slope;
        out->rig_intercept[s] = f[s].intercept;
        out->residual = fmax(out->residual, f[s].residual);
        if (!isnan(f[s].hysteresis))
            out->hysteresis = isnan(out->hysteresis) ? f[s].hysteresis
                                                      : fmax(out->hysteresis, f[s].hysteresis);
        out->points = f[s].points;
    }
    out->value_left = v[0];
    out->value_right = v[1];
    out->value = sum / used;
    /* A symmetric axle gives about the same value on both wheels; half the larger apart is a
     * channel in another sign convention or a wrong column, not measurement scatter. */
    if (used == 2 && fabs(v[0] - v[1]) > 0.5 * fmax(fabs(v[0]), fabs(v[1]))) {
        const char *u;
        double l = kcs_kc_display(v[0], kind, (kcs_kc_quantity)q, &u);
        double r = kcs_kc_display(v[1], kind, (kcs_kc_quantity)q, &u);
        return kcs_error_set(err, KCS_ESCHEMA, f[1].at,
                             "left/right mismatch in test '%s': %s gives %.4g %s, %s %.4g %s "
                             "(kcsteer convention); is one wheel in another sign convention?",
                             out->test, names[0], l, u, names[1], r, u);
    }
    return KCS_OK;
}

double kcs_kc_display(double si, kcs_kc_test test, kcs_kc_quantity q, const char **unit)
{
    const double deg = KCS_DEG_PER_RAD;
    if (q == KCS_KC_LATERAL_DISP) {
        *unit = "mm/kN";
        return si * 1e6;
    }
    switch (test) {
    case KCS_KC_BUMP: *unit = "deg/m"; return si * deg;
    case KCS_KC_ROLL: *unit = "%"; return si * 100.0;
    case KCS_KC_LATERAL_PARALLEL:
    case KCS_KC_LATERAL_OPPOSED: *unit = "deg/kN"; return si * deg * 1e3;
    case KCS_KC_ALIGNING_PARALLEL:
    case KCS_KC_ALIGNING_OPPOSED: *unit = "deg/100Nm"; return si * deg * 100.0;
    case KCS_KC_TEST_COUNT: break;
    }
    *unit = "";
    return si;
}
