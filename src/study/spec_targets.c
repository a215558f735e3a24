/* SPDX-License-Identifier: MIT */
/* kcsteer: the `targets` list of a target spec (spec_yaml.c loads the rest). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/metrics.h>
#include <kcsteer/spec.h>
#include <kcsteer/traction.h>
#include <kcsteer/units.h>

#include "spec_priv.h"

enum { T_METRIC, T_AY, T_SPEED, T_AX, T_FREQ, T_VALUE, T_TOL, T_MIN, T_MAX, T_WEIGHT, T_N };

static const char *const target_keys[] = {"metric", "at_ay", "at_speed",  "at_ax", "at_frequency",
                                          "value",  "tolerance", "min", "max", "weight", NULL};

typedef struct target_state {
    char label[48];                      ///< "targets[2]", for its keys
    char what[160];                      ///< "targets[2] (K_deg_per_g)", for the item
    const yaml_node_t *key[T_N], *val[T_N];
    int suggested[T_N];                  ///< a misspelling of it was reported
} target_state;

static void target_pair(spec_loader *ld, const char *k, const yaml_node_t *key, const yaml_node_t *val,
                        void *payload)
{
    target_state *t = payload;
    kcs_spec__key_index(ld, k, key, val, t->label, target_keys, t->suggested, t->key, t->val);
}

/* The rules on which limits a target gives, once its values are parsed. */
static void limit_rules(spec_loader *ld, const target_state *t, const yaml_node_t *item,
                        const int ok[], const double v[], char *const texts[], int implied_tol)
{
    if (t->key[T_VALUE] && (t->key[T_MIN] || t->key[T_MAX])) {
        int i = t->key[T_MIN] ? T_MIN : T_MAX;
        REPORT(ld, KCS_ESCHEMA, mark_loc(ld, t->key[i]->start_mark),
               "%s: give value and tolerance, or min and/or max, not both", t->what);
    } else if (t->key[T_VALUE] && !t->key[T_TOL] && !implied_tol) {
        REPORT(ld, KCS_ESCHEMA, mark_loc(ld, t->key[T_VALUE]->start_mark),
               "%s: value needs a tolerance (the target is value +- tolerance)", t->what);
    } else if (t->key[T_TOL] && !t->key[T_VALUE]) {
        REPORT(ld, KCS_ESCHEMA, mark_loc(ld, t->key[T_TOL]->start_mark),
               "%s: tolerance needs a value", t->what);
    } else if (!t->key[T_VALUE] && !t->key[T_MIN] && !t->key[T_MAX]) {
        REPORT(ld, KCS_ESCHEMA, mark_loc(ld, item->start_mark),
               "%s: no limit: give value and tolerance, or min and/or max", t->what);
    } else if (ok[T_MIN] && ok[T_MAX] && v[T_MIN] > v[T_MAX]) {
        REPORT_VALUE(ld, KCS_ERANGE, t->key[T_MAX], t->val[T_MAX],
                     "%s: min (%s) must not exceed max (%s)", t->what, texts[T_MIN], texts[T_MAX]);
    }
}

/* at_ax on a base design without what ax needs (drive:, brakes:, cg_height): said at at_ax. */
static double ax_needs(spec_loader *ld, const yaml_node_t *key, const yaml_node_t *val,
                       const char *label, double ax)
{
    kcs_traction_state ts;
    kcs_error e;
    if (ld->s->base && kcs_traction_state_compute(&ts, kcs_design_vehicle(ld->s->base), ax, &e) ==
                           KCS_ESCHEMA)
        REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "%s: %s", label, e.message);
    return ax;
}

/* at_frequency: a frequency needs a unit, Hz or an angular one (rad/s, deg/s): a bare number
 * is refused like a bare speed, with the two spellings of the number written. */
static int get_frequency(spec_loader *ld, const char *label, const yaml_node_t *key,
                         const yaml_node_t *val, double *hz, char **text_out)
{
    *text_out = NULL;
    if (val->type != YAML_SCALAR_NODE || val->data.scalar.style != YAML_PLAIN_SCALAR_STYLE) {
        REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "%s: expected a frequency such as 1 Hz, got %s",
                     label, kcs_yaml__node_kind(val, 1));
        return KCS_ESCHEMA;
    }
    int has_nul;
    char *text = kcs_yaml__scalar_text(val, &has_nul);
    if (!text)
        return REPORT(ld, KCS_ENOMEM, value_loc(ld, key, val), "out of memory");
    kcs_error e;
    size_t col = 0;
    double si;
    kcs_dim dim;
    static const kcs_dim per_s = {0, 0, -1, 0}, rad_per_s = {0, 0, -1, 1};
    char unit[24];
    kcs_spec__written_unit(unit, sizeof unit, text);
    int rc = has_nul ? KCS_ESCHEMA : kcs_quantity_parse(&si, &dim, text, NULL, &col, &e);
    kcs_srcloc where = value_loc(ld, key, val);
    if (rc == KCS_OK && !unit[0]) {
        rc = REPORT(ld, KCS_ESCHEMA, where, "%s: a frequency needs a unit: write %s Hz or %.3g rad/s",
                    label, text, si * 2.0 * 3.14159265358979323846);
    } else if (rc == KCS_OK && !kcs_dim_equal(dim, per_s) && !kcs_dim_equal(dim, rad_per_s)) {
        rc = REPORT(ld, KCS_ESCHEMA, where, "%s: wrong unit in '%s': expected Hz or rad/s, got %s",
                    label, text, unit);
    } else if (rc != KCS_OK) {
        if (!aliased(key, val) && val->start_mark.line == val->end_mark.line)
            where.column += col;
        REPORT(ld, rc == KCS_EINVAL ? KCS_ESCHEMA : rc, where, "%s: %s", label,
               has_nul ? "expected a frequency, got text with a NUL byte" : e.message);
    }
    if (rc != KCS_OK) {
        free(text);
        return rc;
    }
    /* An angular frequency is 2 pi per cycle. */
    *hz = kcs_dim_equal(dim, rad_per_s) ? si / (2.0 * 3.14159265358979323846) : si;
    *text_out = text;
    return KCS_OK;
}

/* Append ", TEXT" (or "TEXT" first) to a target's conditions. */
static void add_condition(kcs_spec_target *tg, const char *prefix, const char *text)
{
    size_t used = strlen(tg->conditions);
    snprintf(tg->conditions + used, sizeof tg->conditions - used, "%s%s%.24s", used ? ", " : "",
             prefix, text);
}

/* The conditions (at_ay, at_speed, at_ax, at_frequency), SI, into @p tg; each must be one
 * the metric depends on. The conditions text shows them as written, the defaults
 * otherwise. */
static void load_args(spec_loader *ld, const target_state *t, kcs_spec_target *tg)
{
    const kcs_metric *m = tg->metric;
    char cond[4][32] = {"0 g", "100 km/h", "", "1 Hz"};
    static const struct { int slot; unsigned flag; const char *unit; } args[] = {
        {T_AY, KCS_METRIC_ARG_AY, "g"}, {T_SPEED, KCS_METRIC_ARG_SPEED, "m/s"},
        {T_AX, KCS_METRIC_ARG_AX, "g"}, {T_FREQ, KCS_METRIC_ARG_FREQUENCY, NULL}};
    for (size_t a = 0; a < 4; a++) {
        int i = args[a].slot;
        if (!t->key[i])
            continue;
        if (!(m->args & args[a].flag)) {
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, t->key[i]->start_mark),
                   "%s: %s does not depend on %s", t->label, m->name, target_keys[i]);
            continue;
        }
        double x;
        char *text;
        char label[96];
        snprintf(label, sizeof label, "%s.%s", t->label, target_keys[i]);
        if (i == T_FREQ ? get_frequency(ld, label, t->key[i], t->val[i], &x, &text)
                        : kcs_spec__get_quantity(ld, label, t->key[i], t->val[i], args[a].unit, &x,
                                                 &text))
            continue;
        /* at_ax: the range of road-vehicle traction and braking, as --ax (docs/traction.md) */
        if (i == T_AX && !(fabs(x) <= 1.5 * KCS_G_MPS2))
            REPORT_VALUE(ld, KCS_ERANGE, t->key[i], t->val[i],
                         "%s must be between -1.5 g and 1.5 g (got %s)", label, text);
        else if (i == T_AX)
            tg->args.ax_mps2 = ax_needs(ld, t->key[i], t->val[i], label, x);
        /* 0 speed or frequency would mean "the default" to kcs_metric_eval: not what was
         * written. */
        else if (i == T_AY ? !(x >= 0.0) : !(x > 0.0))
            REPORT_VALUE(ld, KCS_ERANGE, t->key[i], t->val[i], "%s must be %s (got %s)", label,
                         i == T_AY ? ">= 0" : "> 0", text);
        else if (i == T_AY)
            tg->args.ay_mps2 = x;
        else if (i == T_SPEED)
            tg->args.speed_mps = x;
        else
            tg->args.frequency_hz = x;
        snprintf(cond[a], sizeof cond[a], "%s", text);
        free(text);
    }
    /* Where the target is evaluated, as written (the defaults otherwise). */
    if (m->args & KCS_METRIC_ARG_AY)
        add_condition(tg, "", cond[0]);
    if (m->args & KCS_METRIC_ARG_SPEED)
        add_condition(tg, "", cond[1]);
    if (cond[2][0])
        add_condition(tg, "ax ", cond[2]);
    if (m->args & KCS_METRIC_ARG_FREQUENCY)
        add_condition(tg, "", cond[3]);
}

/* limit_axle's value as a word: front or plough (0), rear or spin (1). Returns 0 when the
 * scalar is not a word (a number: parsed as one), 1 when read into @p v, -1 when reported. */
static int axle_word(spec_loader *ld, const char *label, const yaml_node_t *key,
                     const yaml_node_t *val, double *v)
{
    static const char *const words[] = {"front", "plough", "rear", "spin", NULL};
    if (val->type != YAML_SCALAR_NODE || !val->data.scalar.length)
        return 0;
    const unsigned char c0 = val->data.scalar.value[0];
    if (!((c0 >= 'a' && c0 <= 'z') || (c0 >= 'A' && c0 <= 'Z')))
        return 0;
    int has_nul;
    char *text = kcs_yaml__scalar_text(val, &has_nul);
    if (!text)
        return REPORT(ld, KCS_ENOMEM, value_loc(ld, key, val), "out of memory"), -1;
    size_t best = 99, best_i = 0;
    for (size_t i = 0; words[i]; i++) {
        if (strcmp(text, words[i]) == 0) {
            *v = i < 2 ? 0.0 : 1.0;
            free(text);
            return 1;
        }
        size_t d = kcs_edit_distance(text, words[i], 0);
        if (d < best)
            best = d, best_i = i;
    }
    char hint[48] = "";
    if (best <= kcs_edit_limit(strlen(text)))
        snprintf(hint, sizeof hint, "; did you mean '%s'?", words[best_i]);
    REPORT_VALUE(ld, KCS_ESCHEMA, key, val,
                 "%s: unknown axle '%.40s' (front or plough: 0, rear or spin: 1)%s", label, text,
                 hint);
    free(text);
    return -1;
}

void kcs_spec__load_target(spec_loader *ld, size_t k, const yaml_node_t *item)
{
    kcs_spec *s = ld->s;
    target_state t = {0};
    snprintf(t.label, sizeof t.label, "targets[%zu]", k);
    if (item->type != YAML_MAPPING_NODE) {
        REPORT(ld, KCS_ESCHEMA, mark_loc(ld, item->start_mark),
               "%s: expected a mapping {metric, ...}, got %s", t.label, kcs_yaml__node_kind(item, 1));
        return;
    }
    size_t before = ld->diags->count + ld->diags->dropped;
    kcs_spec__walk_pairs(ld, t.label, item, target_pair, &t);
    if (!t.key[T_METRIC] && !t.suggested[T_METRIC]) {
        REPORT(ld, KCS_ESCHEMA, mark_loc(ld, item->start_mark), "missing required key 'metric' in '%s'",
               t.label);
        return;
    }
    if (!t.key[T_METRIC])
        return;
    char *name = kcs_spec__get_text(ld, "metric", t.key[T_METRIC], t.val[T_METRIC]);
    if (!name)
        return;
    kcs_error e;
    const kcs_metric *m;
    int rc = kcs_metric_lookup(&m, name, &e);
    free(name);
    if (rc != KCS_OK) {
        REPORT_VALUE(ld, KCS_ESCHEMA, t.key[T_METRIC], t.val[T_METRIC], "%s", e.message);
        return;
    }
    kcs_spec_target tg = {.metric = m, .name = m->name, .min = -NO_LIMIT, .max = NO_LIMIT,
                          .weight = 1.0, .where = mark_loc(ld, item->start_mark)};
    snprintf(t.what, sizeof t.what, "%s (%s)", t.label, m->name);

    load_args(ld, &t, &tg);
    /* The torque of the steady turn at 0 g is 0: a torque target without at_ay is a slip. */
    if (strcmp(m->name, "steering_wheel_torque_Nm") == 0 && !t.key[T_AY] && !t.suggested[T_AY])
        REPORT(ld, KCS_ESCHEMA, mark_loc(ld, item->start_mark),
               "%s: give at_ay, the lateral acceleration of the torque (at 0 g it is 0 N*m)",
               t.what);

    /* Limits, in the metric's unit. */
    double v[T_N] = {0};
    int ok[T_N] = {0};
    char *texts[T_N] = {0};
    const double scale = kcs_spec__unit_scale(m->unit);
    int word = 0; /* limit_axle's value given as a word: the tolerance is implied */
    for (int i = T_VALUE; i < T_N; i++) {
        if (!t.key[i])
            continue;
        char label[96], *text;
        snprintf(label, sizeof label, "%s.%s", t.label, target_keys[i]);
        if (i == T_VALUE && strcmp(m->name, "limit_axle") == 0 &&
            (word = axle_word(ld, label, t.key[i], t.val[i], &v[i])) != 0) {
            ok[i] = word > 0;
            if (word > 0 && !t.key[T_TOL])
                v[T_TOL] = 0.5, ok[T_TOL] = 1;
            continue;
        }
        if (kcs_spec__get_quantity(ld, label, t.key[i], t.val[i], i == T_WEIGHT ? NULL : m->unit, &v[i], &text))
            continue;
        if (i != T_WEIGHT)
            v[i] /= scale;
        if ((i == T_TOL || i == T_WEIGHT) && !(v[i] > 0.0))
            REPORT_VALUE(ld, KCS_ERANGE, t.key[i], t.val[i], "%s must be > 0 (got %s)", label, text);
        else
            ok[i] = 1;
        texts[i] = text;
    }
    /* A misspelt limit key was reported with its suggestion: no rule about the limits. */
    int shape_known = !t.suggested[T_VALUE] && !t.suggested[T_TOL] && !t.suggested[T_MIN] &&
                      !t.suggested[T_MAX];
    if (shape_known)
        limit_rules(ld, &t, item, ok, v, texts, word);
    /* Echo the limits in the unit of the first one written (value, min, else max). */
    for (int i = T_VALUE; i < T_WEIGHT && !tg.unit[0]; i++)
        if (texts[i] && i != T_TOL)
            kcs_spec__written_unit(tg.unit, sizeof tg.unit, texts[i]);
    tg.unit_scale = tg.unit[0] ? kcs_spec__unit_scale(tg.unit) / scale : 1.0;
    for (int i = 0; i < T_N; i++)
        free(texts[i]);
    if (ld->diags->count + ld->diags->dropped > before)
        return;
    if (t.key[T_VALUE]) {
        tg.has_value = 1;
        tg.value = v[T_VALUE];
        tg.tolerance = v[T_TOL]; /* implied 0.5 for an axle word */
        tg.min = tg.value - tg.tolerance;
        tg.max = tg.value + tg.tolerance;
    } else {
        if (t.key[T_MIN])
            tg.min = v[T_MIN];
        if (t.key[T_MAX])
            tg.max = v[T_MAX];
    }
    if (t.key[T_WEIGHT])
        tg.weight = v[T_WEIGHT];
    kcs_spec_target_set_form(&tg);
    s->targets[s->n_targets++] = tg;
}
