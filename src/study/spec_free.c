/* SPDX-License-Identifier: MIT */
/* kcsteer: the `free` mapping of a target spec (spec_yaml.c loads the rest). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/spec.h>
#include <kcsteer/units.h>

#include "spec_priv.h"

typedef struct bounds_state {
    kcs_spec_param *p;
    char label[160];
    const yaml_node_t *key[5], *val[5]; ///< min, max, typical, step, values as found
    int suggested[5];                   ///< a misspelling of it was reported
    double si[5];
    char *text[5];
    int ok[5];
    size_t n_values;
    double values[KCS_SPEC_MAX_VALUES];
} bounds_state;

static const char *const bound_keys[] = {"min", "max", "typical", "step", "values", NULL};

/* `values: [18 mm, 19 mm, 20 mm]`: quantities in the field's dimension, ascending. */
static void values_list(spec_loader *ld, bounds_state *b, const char *label, const yaml_node_t *key,
                        const yaml_node_t *val)
{
    if (val->type != YAML_SEQUENCE_NODE || val->data.sequence.items.top == val->data.sequence.items.start) {
        REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "%s: expected a list of values, got %s", label,
                     kcs_yaml__node_kind(val, 1));
        return;
    }
    size_t n = (size_t)(val->data.sequence.items.top - val->data.sequence.items.start);
    if (n > KCS_SPEC_MAX_VALUES) {
        REPORT_VALUE(ld, KCS_ERANGE, key, val, "%s: at most %d values (got %zu)", label,
                     KCS_SPEC_MAX_VALUES, n);
        return;
    }
    for (size_t k = 0; k < n; k++) {
        const yaml_node_t *item = yaml_document_get_node(ld->doc, val->data.sequence.items.start[k]);
        char il[240], *text;
        if (snprintf(il, sizeof il, "%s[%zu]", label, k) >= (int)sizeof il)
            il[0] = '\0';
        if (!item || kcs_spec__get_quantity(ld, il, item, item, b->p->field.default_unit,
                                            &b->values[k], &text))
            return;
        int bad = k > 0 && !(b->values[k] > b->values[k - 1]);
        if (bad)
            REPORT_VALUE(ld, KCS_ERANGE, item, item, "%s: the values must be increasing (got %s)", il, text);
        free(text);
        if (bad)
            return;
    }
    b->n_values = n;
    b->ok[4] = 1;
}

/* "must be > 0" from a field's range; NULL when @p x lies in it. */
static int in_field_range(const kcs_field_ref *f, double x)
{
    return (f->lo_open ? x > f->lo : x >= f->lo) && (f->hi_open ? x < f->hi : x <= f->hi);
}

static void bound_pair(spec_loader *ld, const char *k, const yaml_node_t *key, const yaml_node_t *val,
                       void *payload)
{
    bounds_state *b = payload;
    int i = kcs_spec__key_index(ld, k, key, val, b->label, bound_keys, b->suggested, b->key, b->val);
    if (i < 0)
        return;
    char label[200];
    snprintf(label, sizeof label, "%s.%s", b->label, k);
    if (i == 4) {
        values_list(ld, b, label, key, val);
        return;
    }
    if (kcs_spec__get_quantity(ld, label, key, val, b->p->field.default_unit, &b->si[i], &b->text[i]))
        return;
    if (i < 2 && !in_field_range(&b->p->field, b->si[i])) {
        REPORT_VALUE(ld, KCS_ERANGE, key, val, "%s must be %s (got %s)", label, b->p->field.range,
                     b->text[i]);
        return;
    }
    if (i >= 2 && !(b->si[i] > 0.0)) {
        REPORT_VALUE(ld, KCS_ERANGE, key, val, "%s must be > 0 (got %s)", label, b->text[i]);
        return;
    }
    b->ok[i] = 1;
}

/* The base value in the field's default unit, for messages: "0.04", "1.5 N*m/deg". */
static void format_base(char *buf, size_t size, const kcs_field_ref *f, double si)
{
    const char *u = f->default_unit;
    snprintf(buf, size, "%.6g%s%s", si / f->default_scale, u[0] ? " " : "", u);
}

void kcs_spec__free_pair(spec_loader *ld, const char *k, const yaml_node_t *key, const yaml_node_t *val,
                      void *payload)
{
    (void)payload;
    kcs_spec *s = ld->s;
    if (++ld->free_seen == KCS_SPEC_MAX_FREE + 1)
        /* Reported once, at the first parameter too many. */
        REPORT(ld, KCS_ERANGE, mark_loc(ld, key->start_mark),
               "more than %d free parameters (at most %d)", KCS_SPEC_MAX_FREE, KCS_SPEC_MAX_FREE);
    if (ld->free_seen > KCS_SPEC_MAX_FREE)
        return;
    if (kcs_spec__valve_pair(ld, k, key, val))
        return;
    kcs_error e;
    kcs_field_ref f;
    if (kcs_vehicle_field_lookup(&f, k, &e) != KCS_OK) {
        REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark), "free: %s", e.message);
        return;
    }
    /* A property file's tyre values are taken once, at the base design's static wheel
     * loads (docs/tyre-mf.md): a free mass or CG position would move the loads and leave
     * the tyres behind. */
    if (s->base && (strcmp(k, "vehicle.mass") == 0 || strcmp(k, "vehicle.cg_to_front_axle") == 0 ||
                    strcmp(k, "vehicle.cg_to_rear_axle") == 0)) {
        int rear = kcs_design_tyre_file(s->base, 0) ? 0 : 1;
        if (kcs_design_tyre_file(s->base, rear)) {
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark),
                   "free: %s cannot be free: the %s tyres come from %s, whose values are taken "
                   "at the design's static wheel loads; type the tyre values to study it",
                   k, rear ? "rear" : "front", kcs_design_tyre_file(s->base, rear));
            return;
        }
    }
    bounds_state b = {0};
    kcs_spec_param tmp = {0};
    tmp.field = f;
    b.p = &tmp;
    snprintf(b.label, sizeof b.label, "free.%s", k);
    if (val->type != YAML_MAPPING_NODE) {
        REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "%s: expected a mapping {min, max}, got %s", b.label,
                     kcs_yaml__node_kind(val, 1));
        return;
    }
    kcs_spec__walk_pairs(ld, b.label, val, bound_pair, &b);
    for (int i = 0; i < 2; i++)
        if (!b.key[i] && !b.suggested[i])
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark), "missing required key '%s' in '%s'",
                   bound_keys[i], b.label);
    int ok = b.ok[0] && b.ok[1] && (b.ok[2] || !b.key[2]) && (b.ok[3] || !b.key[3]) &&
             (b.ok[4] || !b.key[4]);
    if (b.key[3] && b.key[4]) {
        REPORT(ld, KCS_ESCHEMA, mark_loc(ld, b.key[4]->start_mark),
               "%s: give step or values, not both", b.label);
        ok = 0;
    }
    for (size_t q = 0; ok && b.ok[4] && q < b.n_values; q++)
        if (!(b.values[q] >= b.si[0] && b.values[q] <= b.si[1])) {
            const yaml_node_t *item = yaml_document_get_node(ld->doc, b.val[4]->data.sequence.items.start[q]);
            REPORT_VALUE(ld, KCS_ERANGE, item, item, "%s.values[%zu] lies outside min and max", b.label, q);
            ok = 0;
        }
    if (b.ok[0] && b.ok[1] && !(b.si[0] < b.si[1])) {
        REPORT_VALUE(ld, KCS_ERANGE, b.key[1], b.val[1], "%s: min (%s) must be less than max (%s)",
                     b.label, b.text[0], b.text[1]);
        ok = 0;
    }
    if (ok && s->base) {
        double base = kcs_vehicle_field_get(kcs_design_vehicle(s->base), &f);
        char bt[64];
        format_base(bt, sizeof bt, &f, base);
        if (!(base >= b.si[0])) {
            REPORT_VALUE(ld, KCS_ERANGE, b.key[0], b.val[0],
                         "%s: the base design's value %s is below min (%s)", b.label, bt, b.text[0]);
            ok = 0;
        } else if (!(base <= b.si[1])) {
            REPORT_VALUE(ld, KCS_ERANGE, b.key[1], b.val[1],
                         "%s: the base design's value %s is above max (%s)", b.label, bt, b.text[1]);
            ok = 0;
        }
        tmp.base = base;
    }
    if (ok) {
        kcs_spec__written_unit(tmp.unit, sizeof tmp.unit, b.text[0]);
        tmp.unit_scale = tmp.unit[0] ? kcs_spec__unit_scale(tmp.unit) : f.default_scale;
    }
    for (int i = 0; i < 5; i++)
        free(b.text[i]);
    if (!ok)
        return;
    tmp.step = b.ok[3] ? b.si[3] : 0.0;
    tmp.n_values = b.n_values;
    memcpy(tmp.values, b.values, b.n_values * sizeof *b.values);
    tmp.path = strdup(k);
    if (!tmp.path) {
        REPORT(ld, KCS_ENOMEM, mark_loc(ld, key->start_mark), "out of memory");
        return;
    }
    tmp.lower = b.si[0];
    tmp.upper = b.si[1];
    tmp.typical = b.key[2] ? b.si[2] : 0.0;
    tmp.where = mark_loc(ld, key->start_mark);
    s->free[s->n_free++] = tmp;
}
