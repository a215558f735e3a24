/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: how a spec's target is evaluated and shown (include/kcsteer/spec.h).
 *
 * A critical or characteristic speed exists on one side of neutral steer only, and goes
 * to infinity as K goes to 0, so a target on it cannot be a constraint on the speed
 * itself: an optimiser, a sample or a sensitivity would meet NaN. With q = K/L
 * (K in rad/(m/s^2), L the wheelbase) the speeds are Ucrit = 1/sqrt(-q) (q < 0) and
 * Uchar = 1/sqrt(q) (q > 0), and every speed target is an interval of q:
 *   Ucrit >= X  <=>  q >= -1/X^2      (every understeering car meets it)
 *   Ucrit <= X  <=>  q <= -1/X^2
 *   Uchar <= X  <=>  q >= 1/X^2
 *   Uchar >= X  <=>  0 <= q <= 1/X^2  (neutral steer: the yaw-rate gain grows without
 *                                      bound, so its speed of greatest gain is infinite)
 * q is smooth and finite across neutral steer.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <kcsteer/budget.h>
#include <kcsteer/curve.h>
#include <kcsteer/spec.h>
#include <kcsteer/steering.h>
#include <kcsteer/traction.h>

#include "../base/base.h"

static int speed_metric(const kcs_metric *m, int *critical)
{
    if (strcmp(m->name, "critical_speed_mps") == 0)
        *critical = 1;
    else if (strcmp(m->name, "characteristic_speed_mps") == 0)
        *critical = 0;
    else
        return 0;
    return 1;
}

/* 1/X^2 of a speed limit X > 0 (infinite speed: 0). */
static double inv2(double x)
{
    return isinf(x) ? 0.0 : 1.0 / (x * x);
}

void kcs_spec_target_set_form(kcs_spec_target *t)
{
    int crit;
    t->form = KCS_TARGET_FORM_METRIC;
    t->q_min = t->min;
    t->q_max = t->max;
    if (!speed_metric(t->metric, &crit))
        return;
    t->form = KCS_TARGET_FORM_INVERSE_SPEED2;
    /* A limit at or below 0 m/s is no limit on a speed that is positive when it exists. */
    const int has_min = t->min > 0.0, has_max = t->max > 0.0 && isfinite(t->max);
    if (crit) {
        t->q_min = has_min ? -inv2(t->min) : -HUGE_VAL;
        t->q_max = has_max ? -inv2(t->max) : HUGE_VAL;
        if (!(t->max > 0.0)) /* Ucrit <= 0: never */
            t->q_max = -HUGE_VAL;
    } else {
        t->q_min = has_max ? inv2(t->max) : 0.0;
        t->q_max = has_min ? inv2(t->min) : HUGE_VAL;
        if (!(t->max > 0.0))
            t->q_min = HUGE_VAL;
    }
}

int kcs_spec_target_eval(double *q, double *value, const kcs_spec_target *t,
                         const kcs_vehicle *v, kcs_error *err)
{
    double g;
    if (t->form == KCS_TARGET_FORM_VALVE_END) {
        const kcs_curve *c = kcs_vehicle_valve_curve(v, t->valve_curve);
        g = c ? c->y[c->n - 1] * 1e-6 : (double)NAN;
        if (q)
            *q = g;
        if (value)
            *value = g;
        return KCS_OK;
    }
    if (t->form != KCS_TARGET_FORM_INVERSE_SPEED2) {
        int rc = kcs_metric_eval(&g, t->metric, v, &t->args, err);
        if (rc)
            return rc;
        if (q)
            *q = g;
        if (value)
            *value = g;
        return KCS_OK;
    }
    /* As kcs_metric_eval() does for the speeds: the budget at the target's ay and speed. */
    const double speed = t->args.speed_mps > 0.0 ? t->args.speed_mps : KCS_REFERENCE_SPEED_MPS;
    kcs_budget b;
    int rc = kcs_budget_compute_ax(&b, v, t->args.ay_mps2, t->args.ax_mps2, speed, err);
    if (rc)
        return rc;
    const double L = kcs_vehicle_wheelbase(v);
    const double qq = b.k_rad_per_mps2 / L;
    int crit = 0;
    speed_metric(t->metric, &crit);
    if (q)
        *q = qq;
    if (value) {
        const double u = crit ? b.critical_speed_mps : b.characteristic_speed_mps;
        /* Ucrit of K >= 0 and Uchar of K = 0 lie beyond every speed; Uchar of K < 0 is none. */
        *value = isfinite(u) ? u : crit || qq == 0.0 ? HUGE_VAL : (double)NAN;
    }
    return KCS_OK;
}

const char *kcs_spec_target_none(const kcs_spec_target *t, double q)
{
    int crit;
    if (t->form != KCS_TARGET_FORM_INVERSE_SPEED2 || !speed_metric(t->metric, &crit) || isnan(q))
        return NULL;
    if (q == 0.0)
        return "none: neutral steer";
    if (crit && q > 0.0)
        return "none: understeer";
    if (!crit && q < 0.0)
        return "none: oversteer";
    return NULL;
}

void kcs_spec_target_format(char *buf, size_t size, const kcs_spec_target *t, double value,
                            int digits)
{
    if (!isfinite(value)) {
        snprintf(buf, size, "none");
        return;
    }
    const char *u = t->unit[0] ? t->unit : t->metric->unit;
    const double s = t->unit[0] && t->unit_scale > 0.0 ? t->unit_scale : 1.0;
    snprintf(buf, size, "%.*g%s%s", digits, value / s, u[0] ? " " : "", u);
}

/* limit_axle: 0 front, 1 rear. */
static int is_axle(const kcs_spec_target *t)
{
    return strcmp(t->metric->name, "limit_axle") == 0;
}

const char *kcs_spec_target_word(const kcs_spec_target *t, double value)
{
    if (!is_axle(t))
        return NULL;
    return value == 0.0 ? "front" : value == 1.0 ? "rear" : NULL;
}

void kcs_spec_target_range_text(char *buf, size_t size, const kcs_spec_target *t)
{
    /* An axle target that admits one axle only is shown as that axle. */
    if (is_axle(t) && t->has_value && (t->value == 0.0 || t->value == 1.0) &&
        t->tolerance > 0.0 && t->tolerance < 1.0) {
        snprintf(buf, size, "%s", t->value == 0.0 ? "front (plough)" : "rear (spin)");
        return;
    }
    const char *u = t->unit[0] ? t->unit : t->metric->unit;
    const char *sp = u[0] ? " " : "";
    const double s = t->unit[0] && t->unit_scale > 0.0 ? t->unit_scale : 1.0;
    if (t->has_value)
        snprintf(buf, size, "%.6g +/- %.6g%s%s", t->value / s, t->tolerance / s, sp, u);
    else if (isfinite(t->min) && isfinite(t->max))
        snprintf(buf, size, "%.6g to %.6g%s%s", t->min / s, t->max / s, sp, u);
    else if (isfinite(t->min))
        snprintf(buf, size, ">= %.6g%s%s", t->min / s, sp, u);
    else
        snprintf(buf, size, "<= %.6g%s%s", t->max / s, sp, u);
}

void kcs_spec_target_speed_outcome(double *margin, double *violation, double *multiplier,
                                   const kcs_spec_target *t, double q, double value, int met)
{
    if (isfinite(value)) {
        /* A speed that exists: margin and violation in its unit. */
        *violation = met ? 0.0 : value < t->min ? t->min - value : value - t->max;
        *margin = met ? fmin(value - t->min, t->max - value) : -*violation;
    } else {
        /* Beyond every speed or none: met without limit, or missed without measure. */
        *violation = met ? 0.0 : HUGE_VAL;
        *margin = met ? HUGE_VAL : -HUGE_VAL;
    }
    if (*multiplier == 0.0 || t->form != KCS_TARGET_FORM_INVERSE_SPEED2)
        return;
    /* Per unit of q, to per m/s of the nearer speed limit U: q_lim = +-1/U^2, so
     * d q_lim / dU = -2 q_lim / U. */
    const int lower = fabs(q - t->q_min) <= fabs(q - t->q_max);
    const double ql = lower ? t->q_min : t->q_max;
    const double u = ql == 0.0 ? HUGE_VAL : 1.0 / sqrt(fabs(ql));
    *multiplier = isfinite(u) ? *multiplier * (-2.0 * ql / u) : 0.0;
}
