/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: YAML target specs -> kcs_spec (docs/spec-format.md is the authoritative
 * description).
 *
 * With design_yaml.c and yaml_doc.c, one of the files that include <yaml.h>. A spec is a
 * different document with its own schema, and threading it through the design loader's
 * schema-table walk would make that walk know about metrics; the two loaders share the
 * libyaml front end (src/base/yaml_doc.h: the guarded parse, syntax errors, node helpers) and
 * their conventions (did-you-mean, notes for duplicates and aliases, findings sorted by
 * position).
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
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <yaml.h>

#include <kcsteer/fileio.h>
#include <kcsteer/roll.h>
#include <kcsteer/spec.h>
#include <kcsteer/units.h>

#include "spec_priv.h"

/** Larger files are refused before parsing: a spec is a page of YAML. */
#define MAX_FILE_BYTES (1u << 20)

/** Deepest nesting accepted; a spec needs 3. */
#define MAX_DEPTH 16

/** Most anchors accepted (libyaml's composer is quadratic in them). */
#define MAX_ANCHORS 200

/* "; did you mean 'x'?" for @p word among the NULL-terminated @p choices, or "". Words a
 * user may bring from elsewhere (lower/upper for min/max) are mapped explicitly. Returns
 * the index of the suggestion, or -1. */
static int suggest(const char *word, const char *const *choices, char *out, size_t size)
{
    static const char *const synonyms[][2] = {
        {"lower", "min"}, {"upper", "max"}, {"minimum", "min"}, {"maximum", "max"},
        {"lo", "min"},    {"hi", "max"},    {"tol", "tolerance"}, {"target", "value"},
        {"ay", "at_ay"},  {"speed", "at_speed"}, {"frequency", "at_frequency"}, {"base", "design"}, {"parameters", "free"},
    };
    out[0] = '\0';
    size_t best = 99;
    int best_i = -1;
    for (int i = 0; choices[i]; i++) {
        size_t d = kcs_edit_distance(word, choices[i], 0);
        if (d < best) {
            best = d;
            best_i = i;
        }
    }
    size_t wl = strlen(word);
    if (best > kcs_edit_limit(wl)) {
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

/* A text value (`name`, `design`, `metric`, `objective`); NULL when rejected (reported). */
char *kcs_spec__get_text(spec_loader *ld, const char *label, const yaml_node_t *key, const yaml_node_t *val)
{
    if (val->type != YAML_SCALAR_NODE || (val->data.scalar.length == 0 &&
                                          val->data.scalar.style == YAML_PLAIN_SCALAR_STYLE)) {
        REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "%s: expected text, got %s", label,
                     kcs_yaml__node_kind(val, 1));
        return NULL;
    }
    int has_nul;
    char *t = kcs_yaml__scalar_text(val, &has_nul);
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
int kcs_spec__get_quantity(spec_loader *ld, const char *label, const yaml_node_t *key,
                        const yaml_node_t *val, const char *unit, double *si, char **text_out)
{
    *text_out = NULL;
    if (val->type != YAML_SCALAR_NODE || val->data.scalar.style != YAML_PLAIN_SCALAR_STYLE) {
        REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "%s: expected a number, got %s", label,
                     kcs_yaml__node_kind(val, 1));
        return KCS_ESCHEMA;
    }
    int has_nul;
    char *text = kcs_yaml__scalar_text(val, &has_nul);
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
            kcs_diag_note(ld->diags, mark_loc(ld, val->start_mark),
                           "the value is the anchor defined here");
        free(text);
        return rc;
    }
    *text_out = text;
    return KCS_OK;
}

/* SI value of one @p unit ("" = 1). */
double kcs_spec__unit_scale(const char *unit)
{
    kcs_unit u;
    if (!unit || !unit[0] || kcs_unit_parse(&u, unit, strlen(unit), NULL, NULL) != KCS_OK)
        return 1.0;
    return u.scale;
}

void kcs_spec__written_unit(char *buf, size_t size, const char *text)
{
    const char *p = kcs_units__skip_number(text);
    while (*p == ' ' || *p == '\t')
        p++;
    size_t n = strlen(p);
    while (n > 0 && (p[n - 1] == ' ' || p[n - 1] == '\t'))
        n--;
    if (n >= size)
        n = 0;
    memcpy(buf, p, n);
    buf[n] = '\0';
}

/* Iterate a mapping's pairs, reporting non-scalar keys and duplicates (with a note at the
 * first). Calls @p fn for each first occurrence of a text key. */
void kcs_spec__walk_pairs(spec_loader *ld, const char *where, const yaml_node_t *map, pair_fn fn,
                       void *payload)
{
    yaml_node_pair_t *start = map->data.mapping.pairs.start;
    for (yaml_node_pair_t *p = start; p < map->data.mapping.pairs.top; p++) {
        kcs_yaml_pair pr;
        int got = kcs_yaml__pair(&pr, ld->doc, p, ld->s->path, 1, ld->diags);
        if (got == KCS_ENOMEM)
            return;
        if (got != 1)
            continue;
        const yaml_node_t *key = pr.key, *val = pr.val;
        char *k = pr.text;
        if (pr.has_nul) {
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
                kcs_diag_note(ld->diags, mark_loc(ld, first->start_mark), "first given here");
        } else {
            fn(ld, k, key, val, payload);
        }
        free(k);
    }
}

/* Report an unknown key; returns the index of the suggested key (which is then not also
 * reported missing), or -1. */
int kcs_spec__unknown_key(spec_loader *ld, const char *k, const yaml_node_t *key, const char *where,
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

int kcs_spec__key_index(spec_loader *ld, const char *k, const yaml_node_t *key,
                        const yaml_node_t *val, const char *where, const char *const *choices,
                        int *suggested, const yaml_node_t *keys[], const yaml_node_t *vals[])
{
    for (int i = 0; choices[i]; i++)
        if (strcmp(choices[i], k) == 0) {
            keys[i] = key;
            vals[i] = val;
            return i;
        }
    int near = kcs_spec__unknown_key(ld, k, key, where, choices);
    if (near >= 0 && suggested)
        suggested[near] = 1;
    return -1;
}

/* ------------------------------------------------------------------------------------------ */
/* The base design. */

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

static void load_design(spec_loader *ld, const yaml_node_t *key, const yaml_node_t *val)
{
    kcs_spec *s = ld->s;
    char *rel = kcs_spec__get_text(ld, "design", key, val);
    if (!rel)
        return;
    s->design_path = resolve_path(s->path, rel);
    free(rel);
    if (!s->design_path) {
        REPORT(ld, KCS_ENOMEM, value_loc(ld, key, val), "out of memory");
        return;
    }
    kcs_diag_clear(ld->design);
    int rc = kcs_design_load_file(&s->base, s->design_path, ld->design);
    if (rc == KCS_OK && (rc = kcs_design_check_analysable(s->base, ld->design)) != KCS_OK) {
        /* The finding borrowed the design's path: point it at ours before the free. */
        for (size_t i = 0; i < ld->design->count; i++)
            if (ld->design->items[i].where.file == kcs_design_path(s->base))
                ld->design->items[i].where.file = s->design_path;
        kcs_design_free(s->base);
        s->base = NULL;
    }
    if (rc == KCS_OK)
        return;
    /* The findings own their copies of the file name, so they outlive the spec. */
    const char *name = s->design_path;
    int located = 0;
    for (size_t i = 0; i < ld->design->count; i++)
        located |= ld->design->items[i].where.line > 0;
    if (!located) {
        /* Cannot open, cannot read, too large: a problem of the `design:` value itself. */
        /* A path that cannot be opened is a wrong value in the spec: a schema error. */
        for (size_t i = 0; i < ld->design->count; i++)
            REPORT_VALUE(ld, ld->design->items[i].code == KCS_EIO ? KCS_ESCHEMA
                                                                   : ld->design->items[i].code,
                         key, val, "base design '%s': %s", name, ld->design->items[i].message);
        if (!ld->design->count)
            REPORT_VALUE(ld, rc, key, val, "base design '%s' does not load", name);
        kcs_diag_clear(ld->design);
        return;
    }
    ld->intro = value_loc(ld, key, val);
    REPORT(ld, rc, ld->intro, "base design '%s' is invalid", name);
}

/* ------------------------------------------------------------------------------------------ */
/* The top level. */

static const char *const top_keys[] = {"name",      "description", "design", "objective",
                                       "free",      "targets",     "front",  NULL};

typedef struct top_state {
    const yaml_node_t *key[7], *val[7];
} top_state;

static void top_pair(spec_loader *ld, const char *k, const yaml_node_t *key, const yaml_node_t *val,
                     void *payload)
{
    top_state *t = payload;
    kcs_spec__key_index(ld, k, key, val, "", top_keys, NULL, t->key, t->val);
}

static void walk_spec(spec_loader *ld, const yaml_node_t *root)
{
    kcs_spec *s = ld->s;
    top_state t = {0};
    kcs_spec__walk_pairs(ld, "", root, top_pair, &t);
    kcs_srcloc at = mark_loc(ld, root->start_mark);
    for (int i = 2; i < 6; i++)
        if (i != 3 && !t.key[i])
            REPORT(ld, KCS_ESCHEMA, at, "missing required key '%s'", top_keys[i]);
    if (t.key[0]) {
        char *name = kcs_spec__get_text(ld, "name", t.key[0], t.val[0]);
        if (name) {
            free(s->name);
            s->name = name;
        }
    }
    if (t.key[1])
        free(kcs_spec__get_text(ld, "description", t.key[1], t.val[1]));
    /* The design first: the free parameters' base values come from it. */
    if (t.key[2])
        load_design(ld, t.key[2], t.val[2]);
    if (t.key[3]) {
        static const char *const objectives[] = {"least_change", "weighted_errors", NULL};
        char *o = kcs_spec__get_text(ld, "objective", t.key[3], t.val[3]);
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
                         kcs_yaml__node_kind(val, 1));
        else if (val->data.mapping.pairs.top == val->data.mapping.pairs.start)
            REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "free: no free parameters (at least one is needed)");
        else
            kcs_spec__walk_pairs(ld, "free", val, kcs_spec__free_pair, NULL);
    }
    if (t.key[5]) {
        const yaml_node_t *key = t.key[5], *val = t.val[5];
        if (val->type != YAML_SEQUENCE_NODE) {
            REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "targets: expected a list of targets, got %s",
                         kcs_yaml__node_kind(val, 1));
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
            kcs_spec__load_target(ld, k, item);
        }
    }
    kcs_spec__valve_relief(ld);
    if (t.key[6])
        kcs_spec__load_front(ld, t.key[6], t.val[6]);
}

static void load_yaml(spec_loader *ld)
{
    const kcs_yaml_src src = {ld->s->path, ld->buf, ld->len, ld->diags, "spec",
                              "a mapping with 'design', 'free' and 'targets'", MAX_DEPTH,
                              MAX_ANCHORS, 1, 1};
    yaml_document_t doc;
    if (kcs_yaml__load_mapping(&doc, &src))
        return;
    ld->doc = &doc;
    walk_spec(ld, yaml_document_get_root_node(&doc));
    yaml_document_delete(&doc);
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
static void merge_sorted(kcs_diag_list *dst, const spec_loader *ld)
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
    spec_loader ld = {.s = s, .diags = &mine[0], .design = &mine[1], .buf = buf, .len = len};
    if (len > MAX_FILE_BYTES)
        REPORT(&ld, KCS_ESCHEMA, ((kcs_srcloc){name, 0, 0}),
               "file is too large for a spec (%zu bytes; at most %u)", len, MAX_FILE_BYTES);
    else
        load_yaml(&ld);
    int rc = kcs_diag_status(&mine[0]);
    if (rc == KCS_OK && mine[0].dropped)
        rc = KCS_ESCHEMA;
    if (rc != KCS_OK) {
        merge_sorted(diags, &ld);
        kcs_spec_free(s);
    } else {
        *out = s;
    }
    kcs_diag_dispose(&mine[0]);
    kcs_diag_dispose(&mine[1]);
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
