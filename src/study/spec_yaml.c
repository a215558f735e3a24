/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: YAML target specs -> kcs_spec (docs/spec-format.md is the authoritative
 * description).
 *
 * This is the SECOND file that includes <yaml.h> (the house rule names design_yaml.c as
 * the only one). The rule keeps libyaml behind one boundary; a spec is a different
 * document with its own schema, and threading it through the design loader's
 * schema-table walk would make that walk know about metrics. The two loaders share
 * their conventions (event pre-pass, syntax-error mapping, did-you-mean, notes for
 * duplicates and aliases, findings sorted by position), not code.
 *
 * Accepted shape:
 *   spec    := MAPPING { name | description | design | objective | free | targets }
 *   design  := SCALAR path, relative to the spec file's directory        (required)
 *   objective := "least_change" | "weighted_errors"          (default least_change)
 *   free    := MAPPING { design-path: bounds }, 1 to 32 entries          (required)
 *   bounds  := MAPPING { min: quantity, max: quantity [, typical: quantity] }
 *   targets := SEQUENCE of target, 1 to 32 items                         (required)
 *   target  := MAPPING { metric: name [, at_ay: quantity] [, at_speed: quantity]
 *                        ( value: quantity, tolerance: quantity
 *                        | [min: quantity] [, max: quantity] ) [, weight: number] }
 *   quantity := PLAIN-SCALAR "number [unit]"
 *
 * Bare numbers take the free field's default unit (as in a design file) or the
 * target metric's unit; a unit is converted by dimension. Bounds are stored in SI,
 * target limits in the metric's unit (what kcs_metric_eval() returns).
 *
 * Findings: a syntax error stops the load; every schema and range problem is collected.
 * A value that is rejected is not used by later rules (no cascades): a free parameter
 * whose path is unknown has its bounds skipped, a target whose metric is unknown has its
 * limits skipped. The base design's own findings follow the spec finding that names it.
 */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L /* strdup, lstat; meson defines it project-wide */
#endif

#include <errno.h>
#include <math.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <yaml.h>

#include <kcsteer/fileio.h>
#include <kcsteer/spec.h>
#include <kcsteer/traction.h>
#include <kcsteer/units.h>

#include "../base/base.h"

/** Larger files are refused before parsing: a spec is a page of YAML. */
#define MAX_FILE_BYTES (1u << 20)

/** Deepest nesting accepted; a spec needs 3. */
#define MAX_DEPTH 16

/** Most anchors accepted (libyaml's composer is quadratic in them). */
#define MAX_ANCHORS 200

#define NO_LIMIT HUGE_VAL

typedef struct loader {
    kcs_spec *s;
    yaml_document_t *doc;
    kcs_diag_list *diags;      ///< the spec's findings
    kcs_diag_list *design;     ///< the base design's findings, placed after `intro`
    kcs_srcloc intro;          ///< where the finding that introduces them is (line 0: none)
    size_t free_seen;          ///< entries of `free` met so far
    const char *buf;
    size_t len;
} loader;

static kcs_srcloc mark_loc(const loader *ld, yaml_mark_t m)
{
    return (kcs_srcloc){ld->s->path, m.line + 1, m.column + 1};
}

#define REPORT(ld, code, where, ...) kcs_diag_add((ld)->diags, (code), (where), __VA_ARGS__)

/* A value that starts before its key is an alias of an anchor defined earlier: libyaml's
 * document API keeps only the anchor's position, so findings about it go to the key, with
 * a note at the anchor. */
static int aliased(const yaml_node_t *key, const yaml_node_t *val)
{
    return val->start_mark.index < key->start_mark.index;
}

static kcs_srcloc value_loc(const loader *ld, const yaml_node_t *key, const yaml_node_t *val)
{
    return mark_loc(ld, aliased(key, val) ? key->start_mark : val->start_mark);
}

#define REPORT_VALUE(ld, code, key, val, ...)                                                      \
    do {                                                                                           \
        size_t n_before_ = (ld)->diags->count;                                                     \
        REPORT(ld, code, value_loc(ld, key, val), __VA_ARGS__);                                    \
        if (aliased(key, val) && (ld)->diags->count > n_before_)                                   \
            kcs_error_note(&(ld)->diags->items[(ld)->diags->count - 1],                            \
                           mark_loc(ld, (val)->start_mark), "the value is the anchor defined here"); \
    } while (0)

static const char *node_kind_name(const yaml_node_t *n)
{
    switch (n->type) {
    case YAML_MAPPING_NODE: return "a mapping";
    case YAML_SEQUENCE_NODE: return "a list";
    case YAML_SCALAR_NODE:
        if (n->data.scalar.length == 0 && n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE)
            return "nothing";
        return n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE ? "a plain scalar" : "a quoted string";
    default: return "nothing";
    }
}

static size_t edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63)
        return 99;
    size_t row[64];
    for (size_t j = 0; j <= lb; j++)
        row[j] = j;
    for (size_t i = 1; i <= la; i++) {
        size_t prev = row[0];
        row[0] = i;
        for (size_t j = 1; j <= lb; j++) {
            size_t cur = row[j];
            size_t best = prev + (a[i - 1] != b[j - 1]);
            if (row[j] + 1 < best)
                best = row[j] + 1;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            row[j] = best;
            prev = cur;
        }
    }
    return row[lb];
}

/* "; did you mean 'x'?" for @p word among the NULL-terminated @p choices, or "". Words a
 * user may bring from elsewhere (lower/upper for min/max) are mapped explicitly. Returns
 * the index of the suggestion, or -1. */
static int suggest(const char *word, const char *const *choices, char *out, size_t size)
{
    static const char *const synonyms[][2] = {
        {"lower", "min"}, {"upper", "max"}, {"minimum", "min"}, {"maximum", "max"},
        {"lo", "min"},    {"hi", "max"},    {"tol", "tolerance"}, {"target", "value"},
        {"ay", "at_ay"},  {"speed", "at_speed"}, {"base", "design"}, {"parameters", "free"},
    };
    out[0] = '\0';
    size_t best = 99;
    int best_i = -1;
    for (int i = 0; choices[i]; i++) {
        size_t d = edit_distance(word, choices[i]);
        if (d < best) {
            best = d;
            best_i = i;
        }
    }
    size_t wl = strlen(word);
    if (best > (wl <= 4 ? 1u : (wl <= 8 ? 2u : 3u))) {
        best_i = -1;
        for (size_t i = 0; i < sizeof synonyms / sizeof synonyms[0]; i++)
            for (int j = 0; choices[j]; j++)
                if (strcmp(word, synonyms[i][0]) == 0 && strcmp(choices[j], synonyms[i][1]) == 0)
                    best_i = j;
    }
    if (best_i >= 0)
        snprintf(out, size, "; did you mean '%s'?", choices[best_i]);
    return best_i;
}

/* NUL-terminated copy of a scalar; NULL with *has_nul when it holds a NUL byte. */
static char *scalar_text(const yaml_node_t *n, int *has_nul)
{
    size_t len = n->data.scalar.length;
    *has_nul = memchr(n->data.scalar.value, '\0', len) != NULL;
    char *t = malloc(len + 1);
    if (t) {
        memcpy(t, n->data.scalar.value, len);
        t[len] = '\0';
    }
    return t;
}

/* A text value (`name`, `design`, `metric`, `objective`); NULL when rejected (reported). */
static char *get_text(loader *ld, const char *label, const yaml_node_t *key, const yaml_node_t *val)
{
    if (val->type != YAML_SCALAR_NODE || (val->data.scalar.length == 0 &&
                                          val->data.scalar.style == YAML_PLAIN_SCALAR_STYLE)) {
        REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "%s: expected text, got %s", label,
                     node_kind_name(val));
        return NULL;
    }
    int has_nul;
    char *t = scalar_text(val, &has_nul);
    if (!t) {
        REPORT(ld, KCS_ENOMEM, value_loc(ld, key, val), "out of memory");
        return NULL;
    }
    if (has_nul) {
        REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "%s: text contains a NUL byte", label);
        free(t);
        return NULL;
    }
    return t;
}

/* A quantity in SI with the dimension of @p unit ("" or NULL: dimensionless); *text_out
 * gets the text as written (caller frees). Returns KCS_OK or the reported code. */
static int get_quantity(loader *ld, const char *label, const yaml_node_t *key,
                        const yaml_node_t *val, const char *unit, double *si, char **text_out)
{
    *text_out = NULL;
    if (val->type != YAML_SCALAR_NODE || val->data.scalar.style != YAML_PLAIN_SCALAR_STYLE) {
        REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "%s: expected a number, got %s", label,
                     node_kind_name(val));
        return KCS_ESCHEMA;
    }
    int has_nul;
    char *text = scalar_text(val, &has_nul);
    if (!text)
        return REPORT(ld, KCS_ENOMEM, value_loc(ld, key, val), "out of memory");
    if (has_nul) {
        REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "%s: expected a number, got text with a NUL byte",
                     label);
        free(text);
        return KCS_ESCHEMA;
    }
    kcs_error e;
    size_t col = 0;
    int rc = kcs_quantity_parse_as(si, text, unit && unit[0] ? unit : NULL, &col, &e);
    if (rc) {
        kcs_srcloc where = value_loc(ld, key, val);
        /* Point into the scalar when it sits on one line, as plain scalars mostly do. */
        if (!aliased(key, val) && val->start_mark.line == val->end_mark.line)
            where.column += col;
        size_t before = ld->diags->count;
        REPORT(ld, rc == KCS_EINVAL ? KCS_ESCHEMA : rc, where, "%s: %s", label, e.message);
        if (aliased(key, val) && ld->diags->count > before)
            kcs_error_note(&ld->diags->items[ld->diags->count - 1], mark_loc(ld, val->start_mark),
                           "the value is the anchor defined here");
        free(text);
        return rc;
    }
    *text_out = text;
    return KCS_OK;
}

/* SI value of one @p unit ("" = 1). */
static double unit_scale(const char *unit)
{
    kcs_unit u;
    if (!unit || !unit[0] || kcs_unit_parse(&u, unit, strlen(unit), NULL, NULL) != KCS_OK)
        return 1.0;
    return u.scale;
}

/* Iterate a mapping's pairs, reporting non-scalar keys and duplicates (with a note at the
 * first). Calls @p fn for each first occurrence of a text key. */
typedef void (*pair_fn)(loader *ld, const char *k, const yaml_node_t *key, const yaml_node_t *val,
                        void *payload);

static void walk_pairs(loader *ld, const char *where, const yaml_node_t *map, pair_fn fn,
                       void *payload)
{
    yaml_node_pair_t *start = map->data.mapping.pairs.start;
    for (yaml_node_pair_t *p = start; p < map->data.mapping.pairs.top; p++) {
        const yaml_node_t *key = yaml_document_get_node(ld->doc, p->key);
        const yaml_node_t *val = yaml_document_get_node(ld->doc, p->value);
        if (!key || !val)
            continue;
        if (key->type != YAML_SCALAR_NODE) {
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark), "expected a key name, got %s",
                   node_kind_name(key));
            continue;
        }
        int has_nul;
        char *k = scalar_text(key, &has_nul);
        if (!k) {
            REPORT(ld, KCS_ENOMEM, mark_loc(ld, key->start_mark), "out of memory");
            return;
        }
        if (has_nul) {
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark), "key contains a NUL byte");
            free(k);
            continue;
        }
        const yaml_node_t *first = NULL;
        for (yaml_node_pair_t *q = start; q < p && !first; q++) {
            const yaml_node_t *qk = yaml_document_get_node(ld->doc, q->key);
            if (qk && qk->type == YAML_SCALAR_NODE && qk->data.scalar.length == key->data.scalar.length &&
                memcmp(qk->data.scalar.value, key->data.scalar.value, key->data.scalar.length) == 0)
                first = qk;
        }
        if (first) {
            size_t stored = ld->diags->count;
            if (where[0])
                REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark), "duplicate key '%s' in '%s'", k,
                       where);
            else
                REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark), "duplicate key '%s'", k);
            if (ld->diags->count > stored)
                kcs_error_note(&ld->diags->items[ld->diags->count - 1],
                               mark_loc(ld, first->start_mark), "first given here");
        } else {
            fn(ld, k, key, val, payload);
        }
        free(k);
    }
}

/* Report an unknown key; returns the index of the suggested key (which is then not also
 * reported missing), or -1. */
static int unknown_key(loader *ld, const char *k, const yaml_node_t *key, const char *where,
                       const char *const *choices)
{
    char hint[128];
    int near = suggest(k, choices, hint, sizeof hint);
    if (where[0])
        REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark), "unknown key '%.80s' in '%s'%s", k,
               where, hint);
    else
        REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark), "unknown key '%.80s'%s", k, hint);
    return near;
}

/* ------------------------------------------------------------------------------------------ */
/* Free parameters. */

typedef struct bounds_state {
    kcs_spec_param *p;
    char label[160];
    const yaml_node_t *key[3], *val[3]; ///< min, max, typical as found
    int suggested[3];                   ///< a misspelling of it was reported
    double si[3];
    char *text[3];
    int ok[3];
} bounds_state;

static const char *const bound_keys[] = {"min", "max", "typical", NULL};

/* "must be > 0" from a field's range; NULL when @p x lies in it. */
static int in_field_range(const kcs_field_ref *f, double x)
{
    return (f->lo_open ? x > f->lo : x >= f->lo) && (f->hi_open ? x < f->hi : x <= f->hi);
}

static void bound_pair(loader *ld, const char *k, const yaml_node_t *key, const yaml_node_t *val,
                       void *payload)
{
    bounds_state *b = payload;
    int i = 0;
    while (bound_keys[i] && strcmp(bound_keys[i], k) != 0)
        i++;
    if (!bound_keys[i]) {
        int near = unknown_key(ld, k, key, b->label, bound_keys);
        if (near >= 0)
            b->suggested[near] = 1;
        return;
    }
    char label[200];
    snprintf(label, sizeof label, "%s.%s", b->label, k);
    b->key[i] = key;
    b->val[i] = val;
    if (get_quantity(ld, label, key, val, b->p->field.default_unit, &b->si[i], &b->text[i]))
        return;
    if (i < 2 && !in_field_range(&b->p->field, b->si[i])) {
        REPORT_VALUE(ld, KCS_ERANGE, key, val, "%s must be %s (got %s)", label, b->p->field.range,
                     b->text[i]);
        return;
    }
    if (i == 2 && !(b->si[i] > 0.0)) {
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

static void free_pair(loader *ld, const char *k, const yaml_node_t *key, const yaml_node_t *val,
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
    kcs_error e;
    kcs_field_ref f;
    if (kcs_vehicle_field_lookup(&f, k, &e) != KCS_OK) {
        REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark), "free: %s", e.message);
        return;
    }
    bounds_state b = {0};
    kcs_spec_param tmp = {0};
    tmp.field = f;
    b.p = &tmp;
    snprintf(b.label, sizeof b.label, "free.%s", k);
    if (val->type != YAML_MAPPING_NODE) {
        REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "%s: expected a mapping {min, max}, got %s", b.label,
                     node_kind_name(val));
        return;
    }
    walk_pairs(ld, b.label, val, bound_pair, &b);
    for (int i = 0; i < 2; i++)
        if (!b.key[i] && !b.suggested[i])
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark), "missing required key '%s' in '%s'",
                   bound_keys[i], b.label);
    int ok = b.ok[0] && b.ok[1] && (b.ok[2] || !b.key[2]);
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
    for (int i = 0; i < 3; i++)
        free(b.text[i]);
    if (!ok)
        return;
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

/* ------------------------------------------------------------------------------------------ */
/* Targets. */

enum { T_METRIC, T_AY, T_SPEED, T_AX, T_VALUE, T_TOL, T_MIN, T_MAX, T_WEIGHT, T_N };

static const char *const target_keys[] = {"metric",    "at_ay", "at_speed", "at_ax", "value",
                                          "tolerance", "min",   "max",      "weight", NULL};

typedef struct target_state {
    char label[48];                      ///< "targets[2]", for its keys
    char what[160];                      ///< "targets[2] (K_deg_per_g)", for the item
    const yaml_node_t *key[T_N], *val[T_N];
    int suggested[T_N];                  ///< a misspelling of it was reported
} target_state;

static void target_pair(loader *ld, const char *k, const yaml_node_t *key, const yaml_node_t *val,
                        void *payload)
{
    target_state *t = payload;
    int i = 0;
    while (target_keys[i] && strcmp(target_keys[i], k) != 0)
        i++;
    if (!target_keys[i]) {
        int near = unknown_key(ld, k, key, t->label, target_keys);
        if (near >= 0)
            t->suggested[near] = 1;
        return;
    }
    t->key[i] = key;
    t->val[i] = val;
}

/* The rules on which limits a target gives, once its values are parsed. */
static void limit_rules(loader *ld, const target_state *t, const yaml_node_t *item,
                        const int ok[], const double v[], char *const texts[])
{
    if (t->key[T_VALUE] && (t->key[T_MIN] || t->key[T_MAX])) {
        int i = t->key[T_MIN] ? T_MIN : T_MAX;
        REPORT(ld, KCS_ESCHEMA, mark_loc(ld, t->key[i]->start_mark),
               "%s: give value and tolerance, or min and/or max, not both", t->what);
    } else if (t->key[T_VALUE] && !t->key[T_TOL]) {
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
static double ax_needs(loader *ld, const yaml_node_t *key, const yaml_node_t *val,
                       const char *label, double ax)
{
    kcs_traction_state ts;
    kcs_error e;
    if (ld->s->base && kcs_traction_state_compute(&ts, kcs_design_vehicle(ld->s->base), ax, &e) ==
                           KCS_ESCHEMA)
        REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "%s: %s", label, e.message);
    return ax;
}

static void load_target(loader *ld, size_t k, const yaml_node_t *item)
{
    kcs_spec *s = ld->s;
    target_state t = {0};
    snprintf(t.label, sizeof t.label, "targets[%zu]", k);
    if (item->type != YAML_MAPPING_NODE) {
        REPORT(ld, KCS_ESCHEMA, mark_loc(ld, item->start_mark),
               "%s: expected a mapping {metric, ...}, got %s", t.label, node_kind_name(item));
        return;
    }
    size_t before = ld->diags->count + ld->diags->dropped;
    walk_pairs(ld, t.label, item, target_pair, &t);
    if (!t.key[T_METRIC] && !t.suggested[T_METRIC]) {
        REPORT(ld, KCS_ESCHEMA, mark_loc(ld, item->start_mark), "missing required key 'metric' in '%s'",
               t.label);
        return;
    }
    if (!t.key[T_METRIC])
        return;
    char *name = get_text(ld, "metric", t.key[T_METRIC], t.val[T_METRIC]);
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
    kcs_spec_target tg = {m, m->name, {0.0, 0.0, 0.0}, -NO_LIMIT, NO_LIMIT, 0, 0.0, 0.0, 1.0,
                          mark_loc(ld, item->start_mark)};
    snprintf(t.what, sizeof t.what, "%s (%s)", t.label, m->name);

    /* Arguments: SI; each must be one the metric depends on. */
    static const struct { int slot; unsigned flag; const char *unit; } args[] = {
        {T_AY, KCS_METRIC_ARG_AY, "g"}, {T_SPEED, KCS_METRIC_ARG_SPEED, "m/s"},
        {T_AX, KCS_METRIC_ARG_AX, "g"}};
    for (size_t a = 0; a < 3; a++) {
        int i = args[a].slot;
        if (!t.key[i])
            continue;
        if (!(m->args & args[a].flag)) {
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, t.key[i]->start_mark),
                   "%s: %s does not depend on %s", t.label, m->name, target_keys[i]);
            continue;
        }
        double x;
        char *text;
        char label[96];
        snprintf(label, sizeof label, "%s.%s", t.label, target_keys[i]);
        if (get_quantity(ld, label, t.key[i], t.val[i], args[a].unit, &x, &text))
            continue;
        /* at_ax: the range of road-vehicle traction and braking, as --ax (docs/traction.md) */
        if (i == T_AX && !(fabs(x) <= 1.5 * KCS_G_MPS2))
            REPORT_VALUE(ld, KCS_ERANGE, t.key[i], t.val[i],
                         "%s must be between -1.5 g and 1.5 g (got %s)", label, text);
        else if (i == T_AX)
            tg.args.ax_mps2 = ax_needs(ld, t.key[i], t.val[i], label, x);
        /* 0 speed would mean "the default speed" to kcs_metric_eval: not what was written. */
        else if (i == T_AY ? !(x >= 0.0) : !(x > 0.0))
            REPORT_VALUE(ld, KCS_ERANGE, t.key[i], t.val[i], "%s must be %s (got %s)", label,
                         i == T_AY ? ">= 0" : "> 0", text);
        else if (i == T_AY)
            tg.args.ay_mps2 = x;
        else
            tg.args.speed_mps = x;
        free(text);
    }

    /* Limits, in the metric's unit. */
    double v[T_N] = {0};
    int ok[T_N] = {0};
    char *texts[T_N] = {0};
    const double scale = unit_scale(m->unit);
    for (int i = T_VALUE; i < T_N; i++) {
        if (!t.key[i])
            continue;
        char label[96], *text;
        snprintf(label, sizeof label, "%s.%s", t.label, target_keys[i]);
        if (get_quantity(ld, label, t.key[i], t.val[i], i == T_WEIGHT ? NULL : m->unit, &v[i], &text))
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
        limit_rules(ld, &t, item, ok, v, texts);
    for (int i = 0; i < T_N; i++)
        free(texts[i]);
    if (ld->diags->count + ld->diags->dropped > before)
        return;
    if (t.key[T_VALUE]) {
        tg.has_value = 1;
        tg.value = v[T_VALUE];
        tg.tolerance = v[T_TOL];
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
    s->targets[s->n_targets++] = tg;
}

/* ------------------------------------------------------------------------------------------ */
/* The base design. */

/*
 * Findings about the base design name the design file, and a finding only borrows its
 * file name. When the load fails the spec (and its copy of the path) is freed before
 * the caller prints the findings, so the name must outlive it: failed base-design paths
 * are interned for the life of the process. This breaks the "every allocation has an
 * owner" rule on purpose; kcs_diag_list has no string storage, and one copy of each
 * distinct failing path is bounded by the files a process tries to load.
 */
typedef struct interned {
    struct interned *next;
    char text[];
} interned;

static _Atomic(interned *) intern_head;

static const char *intern(const char *s)
{
    for (interned *p = atomic_load(&intern_head); p; p = p->next)
        if (strcmp(p->text, s) == 0)
            return p->text;
    size_t n = strlen(s) + 1;
    interned *node = malloc(sizeof *node + n);
    if (!node)
        return "<base design>";
    memcpy(node->text, s, n);
    node->next = atomic_load(&intern_head);
    while (!atomic_compare_exchange_weak(&intern_head, &node->next, node))
        ;
    return node->text;
}

/* @p rel against the directory of @p spec_path, with "dir/.." folded where dir is a real
 * directory (not a symbolic link, where ".." would lead elsewhere) and "." dropped. */
static char *resolve_path(const char *spec_path, const char *rel)
{
    size_t dl = 0;
    if (rel[0] != '/') {
        const char *slash = strrchr(spec_path, '/');
        dl = slash ? (size_t)(slash - spec_path) + 1 : 0;
    }
    size_t rl = strlen(rel);
    char *joined = malloc(dl + rl + 1);
    char *out = malloc(dl + rl + 2);
    if (!joined || !out) {
        free(joined);
        free(out);
        return NULL;
    }
    memcpy(joined, spec_path, dl);
    memcpy(joined + dl, rel, rl + 1);
    /* out holds the folded prefix; seg[] the start of each kept component in it. */
    size_t seg[256], n = 0, ol = 0;
    const int absolute = joined[0] == '/';
    if (absolute)
        out[ol++] = '/';
    for (char *p = joined; *p;) {
        while (*p == '/')
            p++;
        if (!*p)
            break;
        char *end = strchr(p, '/');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        int is_dot = len == 1 && p[0] == '.';
        int is_up = len == 2 && p[0] == '.' && p[1] == '.';
        if (is_dot) {
            p += len;
            continue;
        }
        if (is_up && n > 0 && !(ol - seg[n - 1] == 2 && out[seg[n - 1]] == '.' &&
                                out[seg[n - 1] + 1] == '.')) {
            struct stat st;
            out[ol] = '\0';
            if (lstat(out, &st) == 0 && S_ISDIR(st.st_mode)) {
                ol = seg[--n];
                if (ol > (size_t)absolute)
                    ol--; /* the separator before the removed component */
                p += len;
                continue;
            }
        }
        if (ol > (size_t)absolute)
            out[ol++] = '/';
        if (n < sizeof seg / sizeof seg[0])
            seg[n++] = ol;
        memcpy(out + ol, p, len);
        ol += len;
        p += len;
    }
    if (ol == 0)
        out[ol++] = '.';
    out[ol] = '\0';
    free(joined);
    return out;
}

static void load_design(loader *ld, const yaml_node_t *key, const yaml_node_t *val)
{
    kcs_spec *s = ld->s;
    char *rel = get_text(ld, "design", key, val);
    if (!rel)
        return;
    s->design_path = resolve_path(s->path, rel);
    free(rel);
    if (!s->design_path) {
        REPORT(ld, KCS_ENOMEM, value_loc(ld, key, val), "out of memory");
        return;
    }
    kcs_diag_init(ld->design);
    int rc = kcs_design_load_file(&s->base, s->design_path, ld->design);
    if (rc == KCS_OK)
        return;
    const char *name = intern(s->design_path);
    int located = 0;
    for (size_t i = 0; i < ld->design->count; i++) {
        kcs_error *e = &ld->design->items[i];
        if (e->where.file == s->design_path)
            e->where.file = name;
        if (e->note_where.file == s->design_path)
            e->note_where.file = name;
        located |= e->where.line > 0;
    }
    if (!located) {
        /* Cannot open, cannot read, too large: a problem of the `design:` value itself. */
        /* A path that cannot be opened is a wrong value in the spec: a schema error. */
        for (size_t i = 0; i < ld->design->count; i++)
            REPORT_VALUE(ld, ld->design->items[i].code == KCS_EIO ? KCS_ESCHEMA
                                                                   : ld->design->items[i].code,
                         key, val, "base design '%s': %s", name, ld->design->items[i].message);
        if (!ld->design->count)
            REPORT_VALUE(ld, rc, key, val, "base design '%s' does not load", name);
        kcs_diag_init(ld->design);
        return;
    }
    ld->intro = value_loc(ld, key, val);
    REPORT(ld, rc, ld->intro, "base design '%s' is invalid", name);
}

/* ------------------------------------------------------------------------------------------ */
/* The top level. */

static const char *const top_keys[] = {"name",      "description", "design", "objective",
                                       "free",      "targets",     NULL};

typedef struct top_state {
    const yaml_node_t *key[6], *val[6];
} top_state;

static void top_pair(loader *ld, const char *k, const yaml_node_t *key, const yaml_node_t *val,
                     void *payload)
{
    top_state *t = payload;
    int i = 0;
    while (top_keys[i] && strcmp(top_keys[i], k) != 0)
        i++;
    if (!top_keys[i]) {
        unknown_key(ld, k, key, "", top_keys);
        return;
    }
    t->key[i] = key;
    t->val[i] = val;
}

static void walk_spec(loader *ld, const yaml_node_t *root)
{
    kcs_spec *s = ld->s;
    top_state t = {0};
    walk_pairs(ld, "", root, top_pair, &t);
    kcs_srcloc at = mark_loc(ld, root->start_mark);
    for (int i = 2; i < 6; i++)
        if (i != 3 && !t.key[i])
            REPORT(ld, KCS_ESCHEMA, at, "missing required key '%s'", top_keys[i]);
    if (t.key[0]) {
        char *name = get_text(ld, "name", t.key[0], t.val[0]);
        if (name) {
            free(s->name);
            s->name = name;
        }
    }
    if (t.key[1])
        free(get_text(ld, "description", t.key[1], t.val[1]));
    /* The design first: the free parameters' base values come from it. */
    if (t.key[2])
        load_design(ld, t.key[2], t.val[2]);
    if (t.key[3]) {
        static const char *const objectives[] = {"least_change", "weighted_errors", NULL};
        char *o = get_text(ld, "objective", t.key[3], t.val[3]);
        if (o && strcmp(o, objectives[0]) == 0) {
            s->objective = KCS_SPEC_LEAST_CHANGE;
        } else if (o && strcmp(o, objectives[1]) == 0) {
            s->objective = KCS_SPEC_WEIGHTED_ERRORS;
        } else if (o) {
            char hint[96];
            suggest(o, objectives, hint, sizeof hint);
            REPORT_VALUE(ld, KCS_ESCHEMA, t.key[3], t.val[3],
                         "unknown objective '%.80s'%s (least_change or weighted_errors)", o, hint);
        }
        free(o);
    }
    if (t.key[4]) {
        const yaml_node_t *key = t.key[4], *val = t.val[4];
        if (val->type != YAML_MAPPING_NODE)
            REPORT_VALUE(ld, KCS_ESCHEMA, key, val,
                         "free: expected a mapping of design paths to bounds, got %s",
                         node_kind_name(val));
        else if (val->data.mapping.pairs.top == val->data.mapping.pairs.start)
            REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "free: no free parameters (at least one is needed)");
        else
            walk_pairs(ld, "free", val, free_pair, NULL);
    }
    if (t.key[5]) {
        const yaml_node_t *key = t.key[5], *val = t.val[5];
        if (val->type != YAML_SEQUENCE_NODE) {
            REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "targets: expected a list of targets, got %s",
                         node_kind_name(val));
            return;
        }
        size_t count = (size_t)(val->data.sequence.items.top - val->data.sequence.items.start);
        if (count == 0)
            REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "targets: no targets (at least one is needed)");
        for (size_t k = 0; k < count; k++) {
            const yaml_node_t *item = yaml_document_get_node(ld->doc, val->data.sequence.items.start[k]);
            if (!item)
                continue;
            if (k == KCS_SPEC_MAX_TARGETS) {
                REPORT(ld, KCS_ERANGE, mark_loc(ld, item->start_mark),
                       "more than %d targets (at most %d)", KCS_SPEC_MAX_TARGETS,
                       KCS_SPEC_MAX_TARGETS);
                break;
            }
            load_target(ld, k, item);
        }
    }
}

/* ------------------------------------------------------------------------------------------ */
/* libyaml: syntax errors and the event pre-pass, as in design_yaml.c. */

static kcs_srcloc offset_loc(const loader *ld, size_t off)
{
    kcs_srcloc l = {ld->s->path, 1, 1};
    for (size_t i = 0; i < off && i < ld->len; i++) {
        if (ld->buf[i] == '\n') {
            l.line++;
            l.column = 1;
        } else if (((unsigned char)ld->buf[i] & 0xC0) != 0x80) {
            l.column++;
        }
    }
    return l;
}

static void syntax_error(loader *ld, yaml_parser_t *p)
{
    if (p->error == YAML_MEMORY_ERROR) {
        REPORT(ld, KCS_ENOMEM, ((kcs_srcloc){ld->s->path, 0, 0}), "out of memory");
        return;
    }
    const char *problem = p->problem ? p->problem : "malformed YAML";
    if (p->error == YAML_READER_ERROR) {
        REPORT(ld, KCS_ESYNTAX, offset_loc(ld, p->problem_offset), "%s (byte %zu)", problem,
               p->problem_offset);
        return;
    }
    if (p->error == YAML_COMPOSER_ERROR && p->context && strstr(p->context, "duplicate anchor")) {
        REPORT(ld, KCS_ESYNTAX, mark_loc(ld, p->problem_mark),
               "duplicate anchor: an anchor name may be defined only once");
        if (ld->diags->count)
            kcs_error_note(&ld->diags->items[ld->diags->count - 1], mark_loc(ld, p->context_mark),
                           "first defined here");
        return;
    }
    REPORT(ld, KCS_ESYNTAX, mark_loc(ld, p->problem_mark), "%s", problem);
    if (p->context && ld->diags->count)
        kcs_error_note(&ld->diags->items[ld->diags->count - 1], mark_loc(ld, p->context_mark), "%s",
                       p->context);
}

/* libyaml's input: the buffer in 16 kB pieces, refused once the stop flag is set, so
 * that a hostile file's seconds of parsing end at Ctrl-C (reported as KCS_EINTR). */
typedef struct source {
    const unsigned char *p;
    size_t left;
} source;

static int read_source(void *data, unsigned char *buffer, size_t size, size_t *size_read)
{
    source *src = data;
    if (kcs_stop_requested())
        return 0; /* a reader error; parse_failed() asks the flag again */
    const size_t n = size < src->left ? size : src->left;
    memcpy(buffer, src->p, n);
    src->p += n;
    src->left -= n;
    *size_read = n;
    return 1;
}

/* A failed parse: interrupted (the stop flag), or a syntax error. */
static void parse_failed(loader *ld, yaml_parser_t *parser)
{
    if (kcs_stop_requested())
        REPORT(ld, KCS_EINTR, ((kcs_srcloc){ld->s->path, 0, 0}), "interrupted");
    else
        syntax_error(ld, parser);
}

/* Refuse deep nesting and many anchors before composing (libyaml is quadratic in both). */
static int prepass(loader *ld)
{
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser))
        return REPORT(ld, KCS_ENOMEM, ((kcs_srcloc){ld->s->path, 0, 0}), "out of memory");
    source src = {(const unsigned char *)ld->buf, ld->len};
    yaml_parser_set_input(&parser, read_source, &src);
    int depth = 0, anchors = 0, rc = KCS_OK;
    for (;;) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&parser, &ev)) {
            parse_failed(ld, &parser);
            rc = kcs_diag_status(ld->diags);
            break;
        }
        yaml_event_type_t type = ev.type;
        const yaml_char_t *anchor = type == YAML_SCALAR_EVENT           ? ev.data.scalar.anchor
                                    : type == YAML_SEQUENCE_START_EVENT ? ev.data.sequence_start.anchor
                                    : type == YAML_MAPPING_START_EVENT  ? ev.data.mapping_start.anchor
                                                                        : NULL;
        if (anchor && ++anchors > MAX_ANCHORS)
            rc = REPORT(ld, KCS_ESCHEMA, mark_loc(ld, ev.start_mark),
                        "more than %d anchors: not a spec", MAX_ANCHORS);
        if (type == YAML_SEQUENCE_START_EVENT || type == YAML_MAPPING_START_EVENT) {
            if (++depth > MAX_DEPTH)
                rc = REPORT(ld, KCS_ESCHEMA, mark_loc(ld, ev.start_mark),
                            "nesting deeper than %d levels: not a spec", MAX_DEPTH);
        } else if (type == YAML_SEQUENCE_END_EVENT || type == YAML_MAPPING_END_EVENT) {
            depth--;
        }
        yaml_event_delete(&ev);
        if (rc || type == YAML_STREAM_END_EVENT)
            break;
    }
    yaml_parser_delete(&parser);
    return rc;
}

static void load_yaml(loader *ld)
{
    if (prepass(ld))
        return;
    yaml_parser_t parser;
    yaml_document_t doc, extra;
    if (!yaml_parser_initialize(&parser)) {
        REPORT(ld, KCS_ENOMEM, ((kcs_srcloc){ld->s->path, 0, 0}), "out of memory");
        return;
    }
    source src = {(const unsigned char *)ld->buf, ld->len};
    yaml_parser_set_input(&parser, read_source, &src);
    if (!yaml_parser_load(&parser, &doc)) {
        parse_failed(ld, &parser);
        yaml_parser_delete(&parser);
        return;
    }
    ld->doc = &doc;
    yaml_node_t *root = yaml_document_get_root_node(&doc);
    if (!root) {
        REPORT(ld, KCS_ESCHEMA, ((kcs_srcloc){ld->s->path, 1, 1}),
               "empty spec: expected a mapping with 'design', 'free' and 'targets'");
    } else if (!yaml_parser_load(&parser, &extra)) {
        parse_failed(ld, &parser);
    } else {
        if (yaml_document_get_root_node(&extra))
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, extra.start_mark),
                   "a spec file holds one YAML document; a second one starts here");
        else if (root->type != YAML_MAPPING_NODE)
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, root->start_mark),
                   "expected a mapping with 'design', 'free' and 'targets', got %s",
                   node_kind_name(root));
        else
            walk_spec(ld, root);
        yaml_document_delete(&extra);
    }
    yaml_document_delete(&doc);
    yaml_parser_delete(&parser);
}

/* ------------------------------------------------------------------------------------------ */
/* Entry points. */

void kcs_spec_free(kcs_spec *spec)
{
    if (!spec)
        return;
    for (size_t i = 0; i < spec->n_free; i++)
        free(spec->free[i].path);
    kcs_design_free(spec->base);
    free(spec->design_path);
    free(spec->name);
    free(spec->path);
    free(spec);
}

const char *kcs_spec_objective_name(kcs_spec_objective objective)
{
    switch (objective) {
    case KCS_SPEC_LEAST_CHANGE: return "least_change";
    case KCS_SPEC_WEIGHTED_ERRORS: return "weighted_errors";
    }
    return "unknown";
}

/* Sort position of finding @p i: its own, or for the base design's, the introducing one. */
typedef struct sort_key {
    size_t line, column, sub;
} sort_key;

static int key_before(sort_key a, sort_key b)
{
    if (a.line != b.line)
        return a.line < b.line;
    if (a.column != b.column)
        return a.column < b.column;
    return a.sub < b.sub;
}

/* Merge the spec's findings (in file order) and the base design's (after their
 * introduction) into @p dst. */
static void merge_sorted(kcs_diag_list *dst, const loader *ld)
{
    const size_t n = ld->diags->count, m = ld->design->count;
    sort_key keys[2 * KCS_DIAG_MAX];
    const kcs_error *items[2 * KCS_DIAG_MAX];
    for (size_t i = 0; i < n; i++) {
        keys[i] = (sort_key){ld->diags->items[i].where.line, ld->diags->items[i].where.column, 0};
        items[i] = &ld->diags->items[i];
    }
    for (size_t j = 0; j < m; j++) {
        keys[n + j] = (sort_key){ld->intro.line, ld->intro.column, j + 1};
        items[n + j] = &ld->design->items[j];
    }
    /* Stable insertion sort: equal positions keep the order they were found in. */
    for (size_t i = 1; i < n + m; i++) {
        sort_key k = keys[i];
        const kcs_error *e = items[i];
        size_t j = i;
        while (j > 0 && key_before(k, keys[j - 1])) {
            keys[j] = keys[j - 1];
            items[j] = items[j - 1];
            j--;
        }
        keys[j] = k;
        items[j] = e;
    }
    for (size_t i = 0; i < n + m; i++)
        kcs_diag_push(dst, items[i]);
    if (dst)
        dst->dropped += ld->diags->dropped + ld->design->dropped;
}

int kcs_spec_parse(kcs_spec **out, const char *buf, size_t len, const char *name,
                   kcs_diag_list *diags)
{
    if (!out)
        return kcs_diag_add(diags, KCS_EINVAL, (kcs_srcloc){0}, "invalid argument: 'out'");
    *out = NULL;
    if (!name)
        name = "<input>";
    kcs_spec *s = calloc(1, sizeof *s);
    kcs_diag_list *mine = malloc(2 * sizeof *mine);
    if (s) {
        s->path = strdup(name);
        s->name = strdup(name);
    }
    if (!s || !mine || !s->path || !s->name) {
        kcs_spec_free(s);
        free(mine);
        return kcs_diag_add(diags, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
    }
    kcs_diag_init(&mine[0]);
    kcs_diag_init(&mine[1]);
    loader ld = {s, NULL, &mine[0], &mine[1], {0}, 0, buf, len};
    if (len > MAX_FILE_BYTES)
        REPORT(&ld, KCS_ESCHEMA, ((kcs_srcloc){name, 0, 0}),
               "file is too large for a spec (%zu bytes; at most %u)", len, MAX_FILE_BYTES);
    else
        load_yaml(&ld);
    int rc = kcs_diag_status(&mine[0]);
    if (rc == KCS_OK && mine[0].dropped)
        rc = KCS_ESCHEMA;
    if (rc != KCS_OK) {
        /* The findings borrowed the spec's copy of its name: point them at the caller's. */
        for (int l = 0; l < 2; l++)
            for (size_t i = 0; i < mine[l].count; i++) {
                if (mine[l].items[i].where.file == s->path)
                    mine[l].items[i].where.file = name;
                if (mine[l].items[i].note_where.file == s->path)
                    mine[l].items[i].note_where.file = name;
            }
        merge_sorted(diags, &ld);
        kcs_spec_free(s);
    } else {
        *out = s;
    }
    free(mine);
    return rc;
}

int kcs_spec_load_file(kcs_spec **out, const char *path, kcs_diag_list *diags)
{
    if (!out || !path)
        return kcs_diag_add(diags, KCS_EINVAL, (kcs_srcloc){0}, "invalid argument: '%s'",
                            out ? "path" : "out");
    *out = NULL;
    FILE *f;
    kcs_error open_err;
    if (kcs_fileio_open_input(&f, path, &open_err) != KCS_OK)
        return kcs_diag_add(diags, open_err.code, open_err.where, "%s", open_err.message);
    /* A huge file is refused without being read; a pipe is read to one byte past the limit. */
    const size_t limit = (size_t)MAX_FILE_BYTES + 1;
    struct stat st;
    if (fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) && (uintmax_t)st.st_size >= limit) {
        fclose(f);
        return kcs_diag_add(diags, KCS_ESCHEMA, (kcs_srcloc){path, 0, 0},
                            "file is too large for a spec (%ju bytes; at most %u)",
                            (uintmax_t)st.st_size, MAX_FILE_BYTES);
    }
    char *buf = malloc(limit);
    if (!buf) {
        fclose(f);
        return kcs_diag_add(diags, KCS_ENOMEM, (kcs_srcloc){path, 0, 0}, "out of memory");
    }
    size_t len = 0, got;
    while (len < limit && (got = fread(buf + len, 1, limit - len, f)) > 0)
        len += got;
    int rc = KCS_OK;
    if (ferror(f))
        rc = kcs_diag_add(diags, KCS_EIO, (kcs_srcloc){path, 0, 0}, "cannot read: %s",
                          strerror(errno));
    fclose(f);
    if (rc == KCS_OK)
        rc = kcs_spec_parse(out, buf, len, path, diags);
    free(buf);
    return rc;
}
