/* SPDX-License-Identifier: MIT */
/* kcsteer: the provenance of a design's K&C values taken from rig files, for the outputs of
 * budget, check and compare (docs/kc-data.md). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

static kcs_kc_quantity quantity_of(const kcs_kc_source *s)
{
    return strstr(s->key, "steer") ? KCS_KC_TOE : KCS_KC_CAMBER;
}

static void window_text(char *buf, size_t size, const kcs_kc_source *s)
{
    switch (s->test_kind) {
    case KCS_KC_BUMP: snprintf(buf, size, "+-%g mm", s->window * 1e3); break;
    case KCS_KC_ROLL: snprintf(buf, size, "+-%g deg", s->window * KCS_DEG_PER_RAD); break;
    case KCS_KC_LATERAL_PARALLEL:
    case KCS_KC_LATERAL_OPPOSED: snprintf(buf, size, "+-%g kN", s->window * 1e-3); break;
    default: snprintf(buf, size, "+-%g N*m", s->window); break;
    }
}

void cli_kc_sources_json(json *j, const kcs_design *d)
{
    json_kv_begin_array(j, "kc_sources");
    for (size_t i = 0; i < kcs_design_kc_source_count(d); i++) {
        const kcs_kc_source *s = kcs_design_kc_source(d, i);
        const char *u;
        char w[48];
        window_text(w, sizeof w, s);
        json_begin_object(j);
        json_kv_str(j, "key", s->key);
        json_kv_str(j, "file", s->file);
        json_kv_str(j, "path", s->path);
        json_kv_str(j, "test", s->test);
        json_kv_str(j, "channel", s->channel);
        json_kv_str(j, "window", w);
        json_kv_num(j, "value", kcs_kc_display(s->value, s->test_kind, quantity_of(s), &u));
        json_kv_num(j, "left", kcs_kc_display(s->value_left, s->test_kind, quantity_of(s), &u));
        json_kv_num(j, "right", kcs_kc_display(s->value_right, s->test_kind, quantity_of(s), &u));
        json_kv_str(j, "unit", u);
        json_kv_num(j, "value_si", s->value);
        json_kv_num(j, "residual_deg", s->residual * KCS_DEG_PER_RAD);
        json_kv_num(j, "hysteresis_deg", s->hysteresis * KCS_DEG_PER_RAD);
        json_key(j, "points");
        json_int(j, (long)s->points);
        json_end_object(j);
    }
    json_end_array(j);
}

void cli_kc_sources_text(FILE *f, const kcs_design *d)
{
    size_t n = kcs_design_kc_source_count(d);
    if (n == 0)
        return;
    fprintf(f, "K&C values from rig data (least squares over the window, up and down strokes "
               "averaged):\n");
    for (size_t i = 0; i < n; i++) {
        const kcs_kc_source *s = kcs_design_kc_source(d, i);
        const char *u;
        char w[48], hy[48];
        window_text(w, sizeof w, s);
        double v = kcs_kc_display(s->value, s->test_kind, quantity_of(s), &u);
        if (isnan(s->hysteresis))
            snprintf(hy, sizeof hy, "one stroke");
        else
            snprintf(hy, sizeof hy, "hysteresis %.3g deg", s->hysteresis * KCS_DEG_PER_RAD);
        fprintf(f, "  %-30s %10.4g %-10s %s, test %s, channel %s, window %s, residual %.3g deg, "
                   "%s\n", s->key, v, u, s->path, s->test, s->channel, w,
                s->residual * KCS_DEG_PER_RAD, hy);
    }
}
