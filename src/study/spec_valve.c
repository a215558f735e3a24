/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: a freed valve curve in a spec's `free` mapping (docs/spec-format.md "Valve
 * curves"): `steering.valve_curve`, `steering.valve_curves` (every curve of the family) or
 * `steering.valve_curves[i]`, each with {shape, min, max[, typical]}. Each knot after the
 * first becomes one free parameter (kcs_vehicle_valve_field()): its pressure increment
 * (shape increments: the curve stays monotone while min >= 0) or its rise above the
 * previous interval's slope (shape convex: monotone and convex). A curve whose bounds could
 * take its last knot above steering.relief_pressure gets a relief constraint, a target of
 * form KCS_TARGET_FORM_VALVE_END added after the spec's own.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/curve.h>
#include <kcsteer/spec.h>
#include <kcsteer/units.h>

#include "spec_priv.h"

enum { V_SHAPE, V_MIN, V_MAX, V_TYPICAL, V_N };
static const char *const valve_keys[] = {"shape", "min", "max", "typical", NULL};

typedef struct valve_state {
    char label[96];
    const yaml_node_t *key[V_N], *val[V_N];
    int suggested[V_N];
    int ok[V_N];
    double si[V_N];
    char *text[V_N];
    int kind;
} valve_state;

static void valve_key(spec_loader *ld, const char *k, const yaml_node_t *key, const yaml_node_t *val,
                      void *payload)
{
    valve_state *b = payload;
    int i = kcs_spec__key_index(ld, k, key, val, b->label, valve_keys, b->suggested, b->key, b->val);
    if (i < 0)
        return;
    char label[128];
    snprintf(label, sizeof label, "%s.%s", b->label, k);
    if (i == V_SHAPE) {
        char *t = kcs_spec__get_text(ld, label, key, val);
        if (t && (strcmp(t, "increments") == 0 || strcmp(t, "convex") == 0)) {
            b->kind = t[0] == 'i' ? KCS_FIELD_VALVE_INCREMENT : KCS_FIELD_VALVE_CONVEX;
            b->ok[i] = 1;
        } else if (t) {
            REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "%s: unknown shape '%.40s' (increments or convex)",
                         label, t);
        }
        free(t);
        return;
    }
    if (kcs_spec__get_quantity(ld, label, key, val, "MPa", &b->si[i], &b->text[i]))
        return;
    if (i == V_TYPICAL && !(b->si[i] > 0.0)) {
        REPORT_VALUE(ld, KCS_ERANGE, key, val, "%s must be > 0 (got %s)", label, b->text[i]);
        return;
    }
    b->ok[i] = 1;
}

/* "steering.valve_curve" -> -1 (*all 0); "steering.valve_curves" -> *all 1;
 * "steering.valve_curves[3]" -> 3. Returns 0 for any other path. */
static int valve_path(const char *k, int *curve, int *all)
{
    *all = 0;
    *curve = -1;
    if (strcmp(k, "steering.valve_curve") == 0)
        return 1;
    if (strcmp(k, "steering.valve_curves") == 0) {
        *all = 1;
        return 1;
    }
    const char *pre = "steering.valve_curves[";
    if (strncmp(k, pre, strlen(pre)) != 0)
        return 0;
    char *end;
    long i = strtol(k + strlen(pre), &end, 10);
    if (end == k + strlen(pre) || strcmp(end, "]") != 0 || i < 0 || i > 99)
        return 0;
    *curve = (int)i;
    return 1;
}

/* The last-knot pressure of curve @p c with every parameter at @p x. */
static double end_with(const kcs_vehicle *base, int c, int kind, double x)
{
    kcs_vehicle w = *base;
    const kcs_curve *cv = kcs_vehicle_valve_curve(&w, c);
    kcs_field_ref f;
    for (size_t k = 1; cv && k < cv->n; k++)
        if (kcs_vehicle_valve_field(&f, &w, c, k, kind, NULL) == KCS_OK)
            kcs_vehicle_field_set(&w, &f, x);
    return cv ? cv->y[cv->n - 1] : (double)NAN;
}

static void curve_name(char buf[static 40], size_t size, int c)
{
    if (c < 0)
        snprintf(buf, size, "steering.valve_curve");
    else
        snprintf(buf, size, "steering.valve_curves[%d]", c);
}

/* Check curve @p c against the bounds and add its parameters; 0 when it was refused. */
static int add_curve(spec_loader *ld, const valve_state *b, const yaml_node_t *key, int c)
{
    kcs_spec *s = ld->s;
    const kcs_vehicle *v = kcs_design_vehicle(s->base);
    const kcs_curve *cv = kcs_vehicle_valve_curve(v, c);
    kcs_field_ref f;
    kcs_error e;
    if (kcs_vehicle_valve_field(&f, v, c, 1, b->kind, &e) != KCS_OK) {
        REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark), "free: %s", e.message);
        return 0;
    }
    char name[40];
    curve_name(name, sizeof name, c);
    for (size_t i = 0; i < s->n_free; i++)
        if (s->free[i].field.kind != KCS_FIELD_NUMBER && s->free[i].field.curve == c) {
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark), "free: %s is freed twice (first "
                   "at line %zu)", name, s->free[i].where.line);
            return 0;
        }
    const char *what = b->kind == KCS_FIELD_VALVE_INCREMENT ? "increment" : "rise";
    if (s->n_free + cv->n - 1 > KCS_SPEC_MAX_FREE) {
        REPORT(ld, KCS_ERANGE, mark_loc(ld, key->start_mark),
               "free.%s: its %zu knots take the spec past %d free parameters", name, cv->n - 1,
               KCS_SPEC_MAX_FREE);
        return 0;
    }
    for (size_t k = 1; k < cv->n; k++) {
        kcs_vehicle_valve_field(&f, v, c, k, b->kind, NULL);
        const double base = kcs_vehicle_field_get(v, &f);
        const int lo = !(base >= b->si[V_MIN] - 1e-9 * fabs(b->si[V_MAX]));
        if (lo || !(base <= b->si[V_MAX] * (1.0 + 1e-12))) {
            int i = lo ? V_MIN : V_MAX;
            REPORT_VALUE(ld, KCS_ERANGE, b->key[i], b->val[i],
                         "free.%s: the base curve's %s at knot %zu (%g N*m) is %g MPa, %s %s (%s)%s",
                         name, what, k, cv->x[k], base * 1e-6, lo ? "below" : "above",
                         valve_keys[i], b->text[i],
                         lo && b->kind == KCS_FIELD_VALVE_CONVEX ? ": the base curve is not convex" : "");
            return 0;
        }
    }
    const double relief = v->steering.relief_pressure_pa;
    /* The base lies within the bounds and every parameter raises the last knot, so the
     * lowest curve the bounds allow ends below the base's end, which the design rules keep
     * at or below relief: only the highest can pass it. */
    if (relief > 0.0 && end_with(v, c, b->kind, b->si[V_MAX]) > relief && ld->n_relief < KCS_SPEC_MAX_FREE) {
        ld->relief[ld->n_relief] = c;
        ld->relief_at[ld->n_relief++] = mark_loc(ld, key->start_mark);
    }
    for (size_t k = 1; k < cv->n; k++) {
        kcs_spec_param p = {0};
        kcs_vehicle_valve_field(&p.field, v, c, k, b->kind, NULL);
        char path[96];
        snprintf(path, sizeof path, "%s.%s[%zu]", name, what, k);
        p.path = strdup(path);
        if (!p.path) {
            REPORT(ld, KCS_ENOMEM, mark_loc(ld, key->start_mark), "out of memory");
            return 0;
        }
        p.lower = b->si[V_MIN];
        p.upper = b->si[V_MAX];
        /* A base just outside by rounding (a convex rise of -1e-17) starts on its bound. */
        p.base = fmin(fmax(kcs_vehicle_field_get(v, &p.field), p.lower), p.upper);
        p.typical = b->ok[V_TYPICAL] ? b->si[V_TYPICAL] : 0.0;
        p.where = mark_loc(ld, key->start_mark);
        kcs_spec__written_unit(p.unit, sizeof p.unit, b->text[V_MIN]);
        p.unit_scale = p.unit[0] ? kcs_spec__unit_scale(p.unit) : p.field.default_scale;
        s->free[s->n_free++] = p;
    }
    return 1;
}

int kcs_spec__valve_pair(spec_loader *ld, const char *k, const yaml_node_t *key, const yaml_node_t *val)
{
    int curve, all;
    if (!valve_path(k, &curve, &all))
        return 0;
    const int indexed = !all && curve >= 0;
    if (!indexed && (val->type != YAML_MAPPING_NODE || !kcs_yaml__has_key(ld->doc, val, "shape")))
        return 0; /* the field rules say it names a table */
    valve_state b = {0};
    snprintf(b.label, sizeof b.label, "free.%s", k);
    if (val->type != YAML_MAPPING_NODE) {
        REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "%s: expected a mapping {shape, min, max}, got %s",
                     b.label, kcs_yaml__node_kind(val, 1));
        return 1;
    }
    kcs_spec__walk_pairs(ld, b.label, val, valve_key, &b);
    for (int i = 0; i < 3; i++)
        if (!b.key[i] && !b.suggested[i])
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark), "missing required key '%s' in '%s'",
                   valve_keys[i], b.label);
    int ok = b.ok[V_SHAPE] && b.ok[V_MIN] && b.ok[V_MAX] && (b.ok[V_TYPICAL] || !b.key[V_TYPICAL]);
    if (b.ok[V_MIN] && !(b.si[V_MIN] >= 0.0)) {
        REPORT_VALUE(ld, KCS_ERANGE, b.key[V_MIN], b.val[V_MIN],
                     "%s.min must be >= 0 (got %s): %s", b.label, b.text[V_MIN],
                     b.kind == KCS_FIELD_VALVE_CONVEX
                         ? "a negative rise would let the curve lose its convexity or fall"
                         : "a negative increment would let the curve fall");
        ok = 0;
    } else if (b.ok[V_MIN] && b.ok[V_MAX] && !(b.si[V_MIN] < b.si[V_MAX])) {
        REPORT_VALUE(ld, KCS_ERANGE, b.key[V_MAX], b.val[V_MAX], "%s: min (%s) must be less than max (%s)",
                     b.label, b.text[V_MIN], b.text[V_MAX]);
        ok = 0;
    }
    if (ok && ld->s->base) {
        const kcs_vehicle *v = kcs_design_vehicle(ld->s->base);
        size_t n = all ? v->steering.valve_family_n : 1;
        if (all && n == 0)
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark),
                   "free: steering.valve_curves: the base design gives no steering.valve_curves");
        for (size_t i = 0; i < n; i++)
            if (!add_curve(ld, &b, key, all ? (int)i : curve))
                break;
    }
    for (int i = 0; i < V_N; i++)
        free(b.text[i]);
    return 1;
}

/* A free relief pressure must stay above every knot: a relief below a knot cuts the curve
 * (the design rules refuse it), and with a freed curve its relief constraint is the base's. */
static void relief_free(spec_loader *ld, const kcs_vehicle *v)
{
    kcs_spec *s = ld->s;
    for (size_t i = 0; i < s->n_free; i++) {
        const kcs_spec_param *p = &s->free[i];
        if (p->field.kind != KCS_FIELD_NUMBER || strcmp(p->field.path, "steering.relief_pressure") != 0)
            continue;
        if (ld->n_relief) {
            REPORT(ld, KCS_ESCHEMA, p->where, "free.steering.relief_pressure cannot be free with a "
                   "freed valve curve: the curve's relief constraint holds it at its base value");
            continue;
        }
        for (int c = -1; c < (int)KCS_VALVE_FAMILY_MAX; c++) {
            const kcs_curve *cv = kcs_vehicle_valve_curve(v, c);
            if (!cv || !(p->lower < cv->y[cv->n - 1]))
                continue;
            char name[40];
            curve_name(name, sizeof name, c);
            REPORT(ld, KCS_ERANGE, p->where, "free.steering.relief_pressure: min (%g %s) is below the "
                   "last knot of %s (%g MPa): a relief below a knot cuts the curve",
                   p->lower / p->unit_scale, p->unit[0] ? p->unit : "MPa", name, cv->y[cv->n - 1] * 1e-6);
            break;
        }
    }
}

void kcs_spec__valve_relief(spec_loader *ld)
{
    kcs_spec *s = ld->s;
    const kcs_metric *m;
    if (!s->base || kcs_metric_lookup(&m, "valve_curve_end_pressure_MPa", NULL) != KCS_OK)
        return;
    const kcs_vehicle *v = kcs_design_vehicle(s->base);
    relief_free(ld, v);
    for (size_t i = 0; i < ld->n_relief; i++) {
        if (s->n_targets == KCS_SPEC_MAX_TARGETS) {
            REPORT(ld, KCS_ERANGE, ld->relief_at[i],
                   "free: no room for the relief constraint of a freed valve curve (at most %d "
                   "targets)", KCS_SPEC_MAX_TARGETS);
            return;
        }
        kcs_spec_target t = {0};
        t.metric = m;
        t.name = m->name;
        t.min = -HUGE_VAL;
        t.max = v->steering.relief_pressure_pa * 1e-6;
        t.weight = 1.0;
        t.where = ld->relief_at[i];
        t.unit_scale = 1.0;
        kcs_spec_target_set_form(&t);
        t.form = KCS_TARGET_FORM_VALVE_END;
        t.valve_curve = ld->relief[i];
        char name[40];
        curve_name(name, sizeof name, t.valve_curve);
        if (t.valve_curve >= 0)
            snprintf(t.conditions, sizeof t.conditions, "%.28s, %.4g km/h", name + 9,
                     v->steering.valve_family_speed_mps[t.valve_curve] * 3.6);
        else
            snprintf(t.conditions, sizeof t.conditions, "%s", name);
        s->targets[s->n_targets++] = t;
    }
}
