/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: YAML design files -> kcs_design. The libyaml front end (the guarded parse,
 * syntax errors, node helpers) is yaml_doc.c, shared with the spec loader.
 *
 * Accepted shape (the authoritative key table is docs/design-format.md, generated
 * from design_schema.c):
 *   design   := MAPPING { name | description | vehicle | front | rear | roll | steering }
 *   vehicle  := MAPPING { mass | yaw_inertia | cg_to_front_axle | cg_to_rear_axle
 *                         | wheelbase | cg_height }
 *   axle     := MAPPING { track | roll_centre_height | roll_stiffness
 *                         | axle_cornering_stiffness | tyre | roll_steer | roll_camber
 *                         | lateral_force_steer | lateral_force_camber
 *                         | aligning_torque_steer | aligning_torque_camber }
 *   tyre     := MAPPING { cornering_stiffness | camber_stiffness | pneumatic_trail }
 *   cornering_stiffness := quantity | MAPPING { c1 | c2 }
 *   valve_curve := MAPPING { torque: SEQUENCE of quantity, pressure: SEQUENCE of quantity }
 *   quantity := PLAIN-SCALAR "number [unit]"
 *
 * Three layers of findings: a syntax error from libyaml stops the load; schema
 * problems (unknown, duplicate or missing keys, wrong types and units, values out of
 * range) are all collected; cross-field rules run last (design.c).
 */
#include <ctype.h>
#include <math.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <yaml.h>

#include <kcsteer/units.h>

#include "../base/base.h"
#include "../base/yaml_doc.h"
#include "design_priv.h"

/** Larger files are refused before parsing: no design needs more than this. */
#define MAX_FILE_BYTES (8u << 20)

/** Deepest nesting of mappings and lists accepted; a design needs 4. */
#define MAX_DEPTH 32

/** Most anchors accepted: a design uses a handful, and libyaml's composer is quadratic in them. */
#define MAX_ANCHORS 1000

typedef struct loader {
    kcs_design *d;
    yaml_document_t *doc;
    kcs_diag_list *diags;
    const char *buf;
    size_t len;
    int failed;
    int aliased;          ///< the scalar or list being loaded is an alias (defined earlier)
    kcs_srcloc alias_at;  ///< then: the key that uses it, where its findings are reported
    kcs_srcloc anchor_at; ///< and the anchor's own position, given as a note
} loader;

static kcs_srcloc mark_loc(const loader *ld, yaml_mark_t m)
{
    return kcs_yaml__loc(ld->d->path, m);
}

#define REPORT(ld, code, where, ...)                                                               \
    do {                                                                                           \
        (ld)->failed = 1;                                                                          \
        kcs_diag_add((ld)->diags, (code), (where), __VA_ARGS__);                                   \
    } while (0)

/* Where a finding about value node @p n goes: the node itself, or, for an alias, the key
 * that uses it (libyaml's document API keeps only the anchor's position). */
static kcs_srcloc value_loc(const loader *ld, const yaml_node_t *n)
{
    return ld->aliased ? ld->alias_at : mark_loc(ld, n->start_mark);
}

/* A finding about a value, with a note pointing at the anchor when it came through an alias. */
#define REPORT_VALUE(ld, code, node, ...)                                                          \
    do {                                                                                           \
        size_t n_before_ = (ld)->diags->count;                                                     \
        REPORT(ld, code, value_loc(ld, node), __VA_ARGS__);                                        \
        if ((ld)->aliased && (ld)->diags->count > n_before_)                                       \
            kcs_diag_note((ld)->diags, (ld)->anchor_at,            \
                           "the value is the anchor defined here");                                \
    } while (0)

/* The last path component of schema node i, and whether its parent is @p parent. */
static int is_child(size_t i, const char *parent)
{
    const char *p = kcs_schema[i].path;
    size_t pl = strlen(parent);
    if (pl == 0)
        return strchr(p, '.') == NULL;
    return strncmp(p, parent, pl) == 0 && p[pl] == '.' && strchr(p + pl + 1, '.') == NULL;
}

static const char *leaf(const char *path)
{
    const char *dot = strrchr(path, '.');
    return dot ? dot + 1 : path;
}

/* The sibling key an unknown @p key is most likely a misspelling of, or (size_t)-1. */
static size_t nearest_sibling(const char *parent, const char *key)
{
    size_t best = 99, best_i = (size_t)-1, kl = strlen(key);
    for (size_t i = 0; i < kcs_schema_count; i++) {
        if (!is_child(i, parent))
            continue;
        size_t dist = kcs_edit_distance(key, leaf(kcs_schema[i].path), 0);
        if (dist < best) {
            best = dist;
            best_i = i;
        }
    }
    return best <= kcs_edit_limit(kl) ? best_i : (size_t)-1;
}

/* "did you mean" for an unknown key: the nearest sibling, else the same key elsewhere. */
static void suggest(const char *parent, const char *key, char *out, size_t size)
{
    out[0] = '\0';
    size_t near = nearest_sibling(parent, key);
    if (near != (size_t)-1) {
        snprintf(out, size, "; did you mean '%s'?", leaf(kcs_schema[near].path));
        return;
    }
    for (size_t i = 0; i < kcs_schema_count; i++) {
        if (strcmp(leaf(kcs_schema[i].path), key) == 0) {
            snprintf(out, size, "; did you mean '%s'?", kcs_schema[i].path);
            return;
        }
    }
}

static double *number_slot(kcs_design *d, size_t offset)
{
    return (double *)(void *)((char *)&d->v + offset);
}

/* Every number the model computes with is 0 or of a size within KCS_MAGNITUDE_MIN ..
 * KCS_MAGNITUDE_MAX in SI units: products of several such values stay finite in double
 * precision, and every vehicle's values lie well inside. */
static int check_magnitude(loader *ld, const schema_node *s, double v, const char *text,
                           kcs_srcloc where)
{
    double a = fabs(v);
    if (a == 0.0 || (a >= KCS_MAGNITUDE_MIN && a <= KCS_MAGNITUDE_MAX))
        return KCS_OK;
    REPORT(ld, KCS_ERANGE, where,
           "%s: %s is outside the sizes the model computes with (%g to %g %s, or 0)", s->path, text, KCS_MAGNITUDE_MIN, KCS_MAGNITUDE_MAX,
           s->si_unit[0] && strcmp(s->si_unit, "1") ? s->si_unit : "(dimensionless)");
    return KCS_ERANGE;
}

static int check_range(loader *ld, const schema_node *s, double v, const char *text,
                       kcs_srcloc where)
{
    if (check_magnitude(ld, s, v, text, where) != KCS_OK)
        return KCS_ERANGE;
    int bad = (s->lo_open ? !(v > s->lo) : !(v >= s->lo)) ||
              (s->hi_open ? !(v < s->hi) : !(v <= s->hi));
    if (bad) {
        /* A bare ratio above 1 is most likely a percentage written without its unit. */
        const char *hint = (!s->unit[0] && fabs(v) > 1.0 && !strpbrk(text, "%/") &&
                            (strstr(s->path, "roll_steer") || strstr(s->path, "roll_camber") ||
                             strstr(s->path, "distribution")))
                               ? " (a bare number is a fraction: write '4 %' for a percentage)"
                               : "";
        size_t before = ld->diags->count;
        REPORT(ld, KCS_ERANGE, where, "%s must be %s (got %s)%s", s->path, s->range_text, text, hint);
        if (ld->aliased && ld->diags->count > before)
            kcs_diag_note(ld->diags, ld->anchor_at,
                           "the value is the anchor defined here");
        return KCS_ERANGE;
    }
    return KCS_OK;
}

/* Parse a scalar quantity; on success *si_out and *dim_out are set. */
static int scalar_quantity(loader *ld, const schema_node *s, const yaml_node_t *n, double *si_out,
                           kcs_dim *dim_out, char **text_out)
{
    kcs_srcloc where = value_loc(ld, n);
    if (n->type != YAML_SCALAR_NODE || n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE) {
        REPORT_VALUE(ld, KCS_ESCHEMA, n, "%s: expected a number, got %s", s->path, kcs_yaml__node_kind(n, 0));
        return KCS_ESCHEMA;
    }
    int has_nul;
    char *text = kcs_yaml__scalar_text(n, &has_nul);
    if (!text) {
        REPORT(ld, KCS_ENOMEM, where, "out of memory");
        return KCS_ENOMEM;
    }
    if (has_nul) {
        REPORT_VALUE(ld, KCS_ESCHEMA, n, "%s: expected a number, got text with a NUL byte", s->path);
        free(text);
        return KCS_ESCHEMA;
    }
    kcs_error e;
    size_t col = 0;
    int rc = kcs_quantity_parse(si_out, dim_out, text, s->unit[0] ? s->unit : NULL, &col, &e);
    if (rc) {
        /* Point into the scalar when it sits on one line, as plain scalars mostly do. */
        if (n->start_mark.line == n->end_mark.line && !ld->aliased)
            where.column += col;
        size_t before = ld->diags->count;
        REPORT(ld, rc, where, "%s: %s", s->path, e.message);
        if (ld->aliased && ld->diags->count > before)
            kcs_diag_note(ld->diags, ld->anchor_at,
                           "the value is the anchor defined here");
        free(text);
        return rc;
    }
    *text_out = text;
    return KCS_OK;
}

static int want_dim(loader *ld, const schema_node *s, const yaml_node_t *n, const char *text,
                    kcs_dim got, const char *unit, const char *alt_unit)
{
    kcs_unit want, alt;
    kcs_unit_parse(&want, unit, strlen(unit), NULL, NULL);
    if (kcs_dim_equal(got, want.dim))
        return 1;
    if (alt_unit) {
        kcs_unit_parse(&alt, alt_unit, strlen(alt_unit), NULL, NULL);
        if (kcs_dim_equal(got, alt.dim))
            return 2;
    }
    char why[256];
    if (alt_unit) {
        char w[64], a[64], g[64];
        kcs_dim_format(want.dim, w, sizeof w);
        kcs_dim_format(alt.dim, a, sizeof a);
        kcs_dim_format(got, g, sizeof g);
        snprintf(why, sizeof why, "expected %s (a stiffness) or %s (per N of load), got %s", w, a,
                 g);
    } else {
        kcs_units__mismatch(why, sizeof why, want.dim, s->unit, got);
    }
    REPORT_VALUE(ld, KCS_ESCHEMA, n, "%s: wrong unit in '%s': %s", s->path, text, why);
    return 0;
}

static void set_loc(loader *ld, size_t idx, const yaml_node_t *key, const yaml_node_t *val)
{
    ld->d->loc[idx] = mark_loc(ld, val->start_mark);
    ld->d->key_loc[idx] = mark_loc(ld, key->start_mark);
}

static void load_number(loader *ld, size_t idx, const yaml_node_t *n)
{
    const schema_node *s = &kcs_schema[idx];
    double v;
    kcs_dim dim;
    char *text = NULL;
    if (scalar_quantity(ld, s, n, &v, &dim, &text))
        return;
    if (want_dim(ld, s, n, text, dim, s->unit[0] ? s->unit : "1", NULL) &&
        check_range(ld, s, v, text, value_loc(ld, n)) == KCS_OK) {
        if (strcmp(s->path, "vehicle.wheelbase") == 0)
            ld->d->wheelbase_m = v;
        else
            *number_slot(ld->d, s->offset) = v;
    }
    free(text);
}

static void walk_mapping(loader *ld, const char *path, const yaml_node_t *map, kcs_srcloc at);

static void load_stiffness(loader *ld, size_t idx, const yaml_node_t *n)
{
    const schema_node *s = &kcs_schema[idx];
    kcs_axle *ax = strncmp(s->path, "front", 5) == 0 ? &ld->d->v.front : &ld->d->v.rear;
    if (n->type == YAML_MAPPING_NODE) {
        ax->stiffness_model = KCS_STIFFNESS_COEFF;
        walk_mapping(ld, s->path, n, ld->d->key_loc[idx]);
        return;
    }
    double v;
    kcs_dim dim;
    char *text = NULL;
    if (scalar_quantity(ld, s, n, &v, &dim, &text))
        return;
    int which = want_dim(ld, s, n, text, dim, "N/rad", "1/rad");
    if (which && check_range(ld, s, v, text, value_loc(ld, n)) == KCS_OK) {
        if (s->kind == SK_STIFFNESS) {
            if (which == 1) {
                ax->stiffness_model = KCS_STIFFNESS_TYRE;
                ax->tyre_cornering_stiffness_n_per_rad = v;
            } else {
                ax->stiffness_model = KCS_STIFFNESS_COEFF;
                ax->cornering_c1_per_rad = v;
                ax->cornering_c2_per_rad_n = 0.0;
            }
        } else if (which == 1) {
            ax->camber_model = KCS_CAMBER_TYRE;
            ax->camber_stiffness_n_per_rad = v;
        } else {
            ax->camber_model = KCS_CAMBER_COEFF;
            ax->camber_coefficient_per_rad = v;
        }
    }
    free(text);
}

/* A list of quantities into @p dst (KCS_CURVE_MAX points); returns the count, or -1 when
 * rejected (reported). */
static long load_list_into(loader *ld, const schema_node *s, const yaml_node_t *n, double *dst)
{
    if (n->type != YAML_SEQUENCE_NODE) {
        REPORT_VALUE(ld, KCS_ESCHEMA, n, "%s: expected a list of numbers, got %s", s->path,
                     kcs_yaml__node_kind(n, 0));
        return -1;
    }
    size_t count = (size_t)(n->data.sequence.items.top - n->data.sequence.items.start);
    if (count > KCS_CURVE_MAX) {
        REPORT_VALUE(ld, KCS_ERANGE, n, "%s: too many points (%zu; at most %d)", s->path, count,
                     KCS_CURVE_MAX);
        return -1;
    }
    for (size_t i = 0; i < count; i++) {
        const yaml_node_t *item = yaml_document_get_node(ld->doc, n->data.sequence.items.start[i]);
        double v;
        kcs_dim dim;
        char *text = NULL;
        if (!item || scalar_quantity(ld, s, item, &v, &dim, &text))
            return -1;
        int ok = want_dim(ld, s, item, text, dim, s->unit, NULL) &&
                 check_magnitude(ld, s, v, text, value_loc(ld, item)) == KCS_OK;
        free(text);
        if (!ok)
            return -1;
        dst[i] = v;
    }
    return (long)count;
}

static void load_list(loader *ld, size_t idx, const yaml_node_t *n)
{
    const schema_node *s = &kcs_schema[idx];
    kcs_curve *c = (kcs_curve *)(void *)((char *)&ld->d->v + s->offset);
    long count = load_list_into(ld, s, n, s->kind == SK_LIST_X ? c->x : c->y);
    if (count >= 0)
        ld->d->list_n[idx] = (size_t)count;
}

/* steering.valve_curves: a list of {speed, torque | angle, pressure} mappings. */
static void load_valve_family(loader *ld, size_t idx, const yaml_node_t *n)
{
    const schema_node *s = &kcs_schema[idx];
    kcs_steering *st = &ld->d->v.steering;
    if (n->type != YAML_SEQUENCE_NODE) {
        REPORT_VALUE(ld, KCS_ESCHEMA, n, "%s: expected a list of mappings, got %s", s->path,
                     kcs_yaml__node_kind(n, 0));
        return;
    }
    size_t count = (size_t)(n->data.sequence.items.top - n->data.sequence.items.start);
    if (count < 2 || count > KCS_VALVE_FAMILY_MAX) {
        REPORT_VALUE(ld, KCS_ERANGE, n, "%s: give 2 to %d curves (got %zu)", s->path,
                     KCS_VALVE_FAMILY_MAX, count);
        return;
    }
    const size_t i_speed = kcs_schema__find("steering.valve_curves.speed", 27);
    const size_t i_torque = kcs_schema__find("steering.valve_curves.torque", 28);
    const size_t i_angle = kcs_schema__find("steering.valve_curves.angle", 27);
    const size_t i_press = kcs_schema__find("steering.valve_curves.pressure", 30);
    ld->d->items = count;
    for (size_t k = 0; k < count; k++) {
        const yaml_node_t *item = yaml_document_get_node(ld->doc, n->data.sequence.items.start[k]);
        if (!item)
            continue;
        ld->d->item_loc[k] = mark_loc(ld, item->start_mark);
        size_t before = ld->diags->count + ld->diags->dropped;
        if (item->type != YAML_MAPPING_NODE) {
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, item->start_mark),
                   "%s[%zu]: expected a mapping {speed, torque, pressure}, got %s", s->path, k,
                   kcs_yaml__node_kind(item, 0));
            ld->d->item_bad[k] = 1;
            continue;
        }
        int have_speed = 0, have_x = 0, have_y = 0;
        size_t near_miss[4] = {(size_t)-1, (size_t)-1, (size_t)-1, (size_t)-1};
        size_t n_near = 0;
        for (yaml_node_pair_t *p = item->data.mapping.pairs.start; p < item->data.mapping.pairs.top;
             p++) {
            const yaml_node_t *key = yaml_document_get_node(ld->doc, p->key);
            const yaml_node_t *val = yaml_document_get_node(ld->doc, p->value);
            if (!key || !val)
                continue;
            const char *k_text = key->type == YAML_SCALAR_NODE ? (const char *)key->data.scalar.value : "";
            size_t which = (size_t)-1;
            if (strcmp(k_text, "speed") == 0)
                which = i_speed;
            else if (strcmp(k_text, "torque") == 0)
                which = i_torque;
            else if (strcmp(k_text, "angle") == 0)
                which = i_angle;
            else if (strcmp(k_text, "pressure") == 0)
                which = i_press;
            if (which == (size_t)-1) {
                char hint[200];
                suggest(s->path, k_text, hint, sizeof hint);
                if (n_near < 4)
                    near_miss[n_near++] = nearest_sibling(s->path, k_text);
                REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark), "unknown key '%.60s' in '%s[%zu]'%s",
                       k_text, s->path, k, hint);
                continue;
            }
            int *have = which == i_speed ? &have_speed : which == i_press ? &have_y : &have_x;
            if (*have) {
                REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark),
                       which == i_speed || which == i_press ? "duplicate key '%s' in '%s[%zu]'"
                                                            : "%s: give torque or angle, not both (in '%s[%zu]')",
                       k_text, s->path, k);
                continue;
            }
            *have = 1;
            const schema_node *c = &kcs_schema[which];
            if (which == i_speed) {
                double v;
                kcs_dim dim;
                char *text = NULL;
                if (!scalar_quantity(ld, c, val, &v, &dim, &text)) {
                    if (want_dim(ld, c, val, text, dim, c->unit, NULL) &&
                        check_range(ld, c, v, text, value_loc(ld, val)) == KCS_OK)
                        st->valve_family_speed_mps[k] = v;
                    free(text);
                }
            } else {
                long got = load_list_into(ld, c, val,
                                          which == i_press ? st->valve_family[k].y : st->valve_family[k].x);
                if (which == i_press) {
                    ld->d->item_ny[k] = got > 0 ? (size_t)got : 0;
                    ld->d->item_y_loc[k] = mark_loc(ld, val->start_mark);
                } else {
                    ld->d->item_nx[k] = got > 0 ? (size_t)got : 0;
                    ld->d->item_x_loc[k] = mark_loc(ld, val->start_mark);
                    ld->d->item_angle[k] = which == i_angle;
                }
            }
        }
        for (size_t q = 0; q < n_near; q++) {
            have_speed |= near_miss[q] == i_speed;
            have_x |= near_miss[q] == i_torque || near_miss[q] == i_angle;
            have_y |= near_miss[q] == i_press;
        }
        if (!have_speed)
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, item->start_mark),
                   "missing required key 'speed' in '%s[%zu]'", s->path, k);
        if (!have_x)
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, item->start_mark),
                   "missing key 'torque' (or 'angle') in '%s[%zu]'", s->path, k);
        if (!have_y)
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, item->start_mark),
                   "missing required key 'pressure' in '%s[%zu]'", s->path, k);
        if (ld->diags->count + ld->diags->dropped > before)
            ld->d->item_bad[k] = 1;
    }
}

static void load_bool(loader *ld, size_t idx, const yaml_node_t *n)
{
    const schema_node *s = &kcs_schema[idx];
    static const char *yes[] = {"true", "True", "TRUE", "yes", "Yes", "YES", "on", "On", "ON"};
    static const char *no[] = {"false", "False", "FALSE", "no", "No", "NO", "off", "Off", "OFF"};
    if (n->type == YAML_SCALAR_NODE && n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE) {
        const char *t = (const char *)n->data.scalar.value;
        for (size_t i = 0; i < sizeof yes / sizeof yes[0]; i++) {
            int *slot = (int *)(void *)((char *)&ld->d->v + s->offset);
            if (strcmp(t, yes[i]) == 0) {
                *slot = 1;
                return;
            }
            if (strcmp(t, no[i]) == 0) {
                *slot = 0;
                return;
            }
        }
    }
    if (n->type == YAML_SCALAR_NODE && n->data.scalar.length < 64 &&
        !memchr(n->data.scalar.value, '\0', n->data.scalar.length))
        REPORT_VALUE(ld, KCS_ESCHEMA, n, "%s: expected true or false, got '%.*s'", s->path,
                     (int)n->data.scalar.length, (const char *)n->data.scalar.value);
    else
        REPORT_VALUE(ld, KCS_ESCHEMA, n, "%s: expected true or false, got %s", s->path,
                     kcs_yaml__node_kind(n, 0));
}

static void load_string(loader *ld, size_t idx, const yaml_node_t *n)
{
    const schema_node *s = &kcs_schema[idx];
    if (n->type != YAML_SCALAR_NODE) {
        REPORT_VALUE(ld, KCS_ESCHEMA, n, "%s: expected text, got %s", s->path, kcs_yaml__node_kind(n, 0));
        return;
    }
    int has_nul;
    char *t = kcs_yaml__scalar_text(n, &has_nul);
    if (!t) {
        REPORT(ld, KCS_ENOMEM, mark_loc(ld, n->start_mark), "out of memory");
        return;
    }
    if (has_nul) {
        REPORT_VALUE(ld, KCS_ESCHEMA, n, "%s: text contains a NUL byte", s->path);
        free(t);
        return;
    }
    if (strcmp(s->path, "drive.layout") == 0) {
        static const char *const layouts[] = {"FWD", "RWD", "AWD"};
        kcs_drive_layout *slot = (kcs_drive_layout *)(void *)((char *)&ld->d->v + s->offset);
        for (int i = 0; i < 3; i++)
            if (strcmp(t, layouts[i]) == 0)
                *slot = (kcs_drive_layout)(KCS_DRIVE_FWD + i);
        if (*slot == KCS_DRIVE_NONE)
            REPORT_VALUE(ld, KCS_ESCHEMA, n, "%s: expected FWD, RWD or AWD, got '%.40s'", s->path, t);
        free(t);
        return;
    }
    char **slot = strcmp(s->path, "name") == 0 ? &ld->d->name : &ld->d->description;
    if (strstr(s->path, ".tyre.property_file"))
        slot = &ld->d->tyre_file[strncmp(s->path, "rear", 4) == 0];
    free(*slot);
    *slot = t;
}

static int mark_before(yaml_mark_t a, yaml_mark_t b)
{
    return a.index < b.index;
}

static void load_leaf(loader *ld, size_t idx, const yaml_node_t *key, const yaml_node_t *val);

static void load_value(loader *ld, size_t idx, const yaml_node_t *key, const yaml_node_t *val)
{
    set_loc(ld, idx, key, val);
    const schema_node *s = &kcs_schema[idx];
    size_t before = ld->diags->count + ld->diags->dropped;
    /* A value that starts before its key is an alias of an anchor defined earlier. Findings on
     * scalars and lists go to the key; inside an aliased mapping they stay where the text is. */
    int outer = ld->aliased;
    if (s->kind != SK_MAP && !outer && mark_before(val->start_mark, key->start_mark)) {
        ld->aliased = 1;
        ld->alias_at = mark_loc(ld, key->start_mark);
        ld->anchor_at = mark_loc(ld, val->start_mark);
        ld->d->loc[idx] = ld->alias_at;
    }
    load_leaf(ld, idx, key, val);
    ld->aliased = outer;
    if (ld->diags->count + ld->diags->dropped > before)
        ld->d->rejected[idx] = 1;
}

/* A K&C value measured on a rig: {from: FILE, test: NAME, channel: NAME, window: QUANTITY,
 * as: gradient | table} (docs/kc-data.md); design_kc.c reads and fits the file. */
static void load_kc_ref(loader *ld, size_t idx, const yaml_node_t *map)
{
    const schema_node *s = &kcs_schema[idx];
    static const char *const names[] = {"from", "test", "channel", "window", "as"};
    kcs_kc_ref ref = {0};
    ref.at = mark_loc(ld, map->start_mark);
    char *text[5] = {0};
    kcs_srcloc *at[5] = {&ref.from_at, &ref.test_at, &ref.channel_at, &ref.window_at, &ref.as_at};
    int bad = 0;
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        const yaml_node_t *k = yaml_document_get_node(ld->doc, p->key);
        const yaml_node_t *v = yaml_document_get_node(ld->doc, p->value);
        if (!k || !v)
            continue;
        int has_nul;
        char *kt = k->type == YAML_SCALAR_NODE ? kcs_yaml__scalar_text(k, &has_nul) : NULL;
        size_t i = 0;
        while (kt && i < 5 && strcmp(kt, names[i]) != 0)
            i++;
        if (!kt || i == 5) {
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, k->start_mark),
                   "unknown key '%s' in '%s' (a measured value takes from, test, channel, window, as)",
                   kt ? kt : "?", s->path);
            bad = 1;
        } else if (text[i]) {
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, k->start_mark), "duplicate key '%s.%s'", s->path, kt);
            bad = 1;
        } else if (v->type != YAML_SCALAR_NODE || !(text[i] = kcs_yaml__scalar_text(v, &has_nul)) || has_nul) {
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, v->start_mark), "%s.%s: expected text, got %s",
                   s->path, kt, kcs_yaml__node_kind(v, 0));
            bad = 1;
        } else {
            *at[i] = mark_loc(ld, v->start_mark);
        }
        free(kt);
    }
    ref.from = text[0];
    ref.test = text[1];
    ref.channel = text[2];
    ref.window = text[3];
    ref.as = text[4];
    if (!bad && ref.as && strcmp(ref.as, "table") != 0 && strcmp(ref.as, "gradient") != 0) {
        REPORT(ld, KCS_ESCHEMA, ref.as_at, "%s.as: expected 'gradient' or 'table', got '%s'",
               s->path, ref.as);
        bad = 1;
    }
    double v;
    if (!bad && kcs_design__kc_resolve(ld->d, idx, &ref, &v, ld->diags) == KCS_OK) {
        char shown[64];
        snprintf(shown, sizeof shown, "%.6g (from %s)", v, ref.from);
        if (check_range(ld, s, v, shown, ref.at) == KCS_OK)
            *number_slot(ld->d, s->offset) = v;
    } else {
        ld->failed = 1;
    }
    for (int i = 0; i < 5; i++)
        free(text[i]);
}

static void load_leaf(loader *ld, size_t idx, const yaml_node_t *key, const yaml_node_t *val)
{
    const schema_node *s = &kcs_schema[idx];
    switch (s->kind) {
    case SK_MAP:
        if (val->type != YAML_MAPPING_NODE) {
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, val->start_mark), "%s: expected a mapping, got %s",
                   s->path, kcs_yaml__node_kind(val, 0));
            ld->d->loc[idx].line = 0; /* treat as absent for later rules */
            return;
        }
        walk_mapping(ld, s->path, val, mark_loc(ld, key->start_mark));
        return;
    case SK_NUMBER: load_number(ld, idx, val); return;
    case SK_TABLE:
        if (val->type == YAML_MAPPING_NODE && kcs_yaml__has_key(ld->doc, val, "from"))
            load_kc_ref(ld, idx, val);
        else if (val->type == YAML_MAPPING_NODE)
            walk_mapping(ld, s->path, val, mark_loc(ld, key->start_mark));
        else
            load_number(ld, idx, val);
        return;
    case SK_SEQ: load_valve_family(ld, idx, val); return;
    case SK_STIFFNESS:
    case SK_CAMBER: load_stiffness(ld, idx, val); return;
    case SK_LIST_X:
    case SK_LIST_Y: load_list(ld, idx, val); return;
    case SK_BOOL: load_bool(ld, idx, val); return;
    case SK_STRING: load_string(ld, idx, val); return;
    }
}

/* Walk @p map, the value of schema node @p path; missing keys are reported at @p at, the
 * mapping's key (or the top of the file). */
static void walk_mapping(loader *ld, const char *path, const yaml_node_t *map, kcs_srcloc at)
{
    unsigned char seen[KCS_SCHEMA_MAX] = {0};
    unsigned char suggested[KCS_SCHEMA_MAX] = {0}; /* a misspelling of it was reported */
    char child[160];
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        kcs_yaml_pair pr;
        int got = kcs_yaml__pair(&pr, ld->doc, p, ld->d->path, 0, ld->diags);
        ld->failed |= got < 0;
        if (got == KCS_ENOMEM)
            return;
        if (got != 1)
            continue;
        const yaml_node_t *key = pr.key, *val = pr.val;
        const int has_nul = pr.has_nul;
        char *k = pr.text;
        int n = path[0] ? snprintf(child, sizeof child, "%s.%s", path, k)
                        : snprintf(child, sizeof child, "%s", k);
        size_t idx = (n > 0 && (size_t)n < sizeof child && !has_nul)
                         ? kcs_schema__find(child, (size_t)n)
                         : (size_t)-1;
        if (idx == (size_t)-1) {
            char hint[200];
            char shown[64];
            snprintf(shown, sizeof shown, "%s", has_nul ? "(key with a NUL byte)" : k);
            suggest(path, shown, hint, sizeof hint);
            size_t near = nearest_sibling(path, shown);
            if (near != (size_t)-1)
                suggested[near] = 1;
            if (path[0])
                REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark), "unknown key '%s' in '%s'%s",
                       shown, path, hint);
            else
                REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark), "unknown key '%s'%s", shown,
                       hint);
        } else if (seen[idx]) {
            size_t stored = ld->diags->count;
            REPORT(ld, KCS_ESCHEMA, mark_loc(ld, key->start_mark), "duplicate key '%s'", child);
            if (ld->diags->count > stored)
                kcs_diag_note(ld->diags, ld->d->key_loc[idx],
                               "first given here");
        } else {
            seen[idx] = 1;
            load_value(ld, idx, key, val);
        }
        free(k);
    }
    /* Required keys of this mapping. */
    for (size_t i = 0; i < kcs_schema_count; i++) {
        /* A required key whose misspelling was reported ("did you mean") is not reported
         * missing as well. */
        if (is_child(i, path) && kcs_schema[i].required && !seen[i] && !suggested[i]) {
            if (path[0])
                REPORT(ld, KCS_ESCHEMA, at, "missing required key '%s' in '%s'",
                       leaf(kcs_schema[i].path), path);
            else
                REPORT(ld, KCS_ESCHEMA, at, "missing required key '%s'", kcs_schema[i].path);
        }
    }
}

size_t kcs_design__max_bytes(void)
{
    return MAX_FILE_BYTES;
}

static int load_yaml(kcs_design *d, const char *buf, size_t len, kcs_diag_list *diags)
{
    loader ld = {d, NULL, diags, buf, len, 0, 0, {0}, {0}};
    if (len > MAX_FILE_BYTES) {
        kcs_diag_add(diags, KCS_ESCHEMA, (kcs_srcloc){d->path, 0, 0},
                     "file is too large for a design (at least %zu bytes; at most %u)", len,
                     MAX_FILE_BYTES);
        return KCS_ESCHEMA;
    }
    const kcs_yaml_src src = {d->path, buf, len, diags, "design",
                              "a mapping with 'vehicle', 'front' and 'rear'", MAX_DEPTH, MAX_ANCHORS,
                              0, 0};
    yaml_document_t doc;
    int rc = kcs_yaml__load_mapping(&doc, &src);
    if (rc)
        return rc;
    ld.doc = &doc;
    yaml_node_t *root = yaml_document_get_root_node(&doc);
    walk_mapping(&ld, "", root, mark_loc(&ld, root->start_mark));
    d->root_loc = mark_loc(&ld, root->start_mark);
    yaml_document_delete(&doc);
    return kcs_diag_status(diags);
}

int kcs_design__load_yaml(kcs_design *d, const char *buf, size_t len, kcs_diag_list *diags)
{
    if (diags)
        return load_yaml(d, buf, len, diags);
    kcs_diag_list local;
    kcs_diag_init(&local);
    int rc = load_yaml(d, buf, len, &local);
    kcs_diag_dispose(&local);
    return rc;
}
