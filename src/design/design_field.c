/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: design fields by path, over the schema table (include/kcsteer/design.h,
 * docs/metrics.md).
 */
#include <stddef.h>
#include <string.h>

#include <kcsteer/design.h>
#include <kcsteer/units.h>

#include "../base/base.h"
#include "design_priv.h"

/* ---- did-you-mean ---------------------------------------------------------------------- */

static const char *leaf(const char *path)
{
    const char *dot = strrchr(path, '.');
    return dot ? dot + 1 : path;
}

/* ---- fields ------------------------------------------------------------------------------- */

/* Why schema node @p s is not a numeric field, or NULL when it is one. */
static const char *not_a_field(const schema_node *s)
{
    if (strcmp(s->path, "vehicle.wheelbase") == 0)
        return "is a + b, not stored: address vehicle.cg_to_front_axle or "
               "vehicle.cg_to_rear_axle";
    if (strncmp(s->path, "steering.valve_curves.", 22) == 0)
        return "is one value per valve curve, not a number";
    switch (s->kind) {
    case SK_NUMBER:
    case SK_TABLE:
    case SK_STIFFNESS:
    case SK_CAMBER:
        return NULL;
    case SK_MAP:
        /* A mapping stored in the model is a curve (steering.valve_curve). */
        return s->offset ? "names a table, not a number" : "names a mapping, not a number";
    case SK_LIST_X:
    case SK_LIST_Y:
        return "names a list, not a number";
    case SK_SEQ:
        return "names a list of tables, not a number";
    case SK_BOOL:
        return "names a boolean, not a number";
    case SK_STRING:
        return "names text, not a number";
    }
    return "is not a number";
}

static double unit_scale(const char *unit)
{
    kcs_unit u;
    if (!unit[0] || kcs_unit_parse(&u, unit, strlen(unit), NULL, NULL) != KCS_OK)
        return 1.0;
    return u.scale;
}

int kcs_vehicle_field_lookup(kcs_field_ref *out, const char *path, kcs_error *err)
{
    if (!out || !path)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "no field path given");
    size_t i = kcs_schema__find(path, strlen(path));
    if (i != (size_t)-1) {
        const schema_node *s = &kcs_schema[i];
        const char *why = not_a_field(s);
        if (why)
            return kcs_error_set(err, KCS_EINVAL, NOLOC, "%s %s", s->path, why);
        *out = (kcs_field_ref){s->path, s->offset, s->si_unit, s->unit, unit_scale(s->unit),
                               s->lo, s->hi, s->lo_open, s->hi_open, s->range_text, 0, 0, 0};
        return KCS_OK;
    }
    /* The nearest field path; else a field with the same last component. */
    size_t best = 99, best_i = (size_t)-1;
    for (size_t k = 0; k < kcs_schema_count; k++) {
        if (not_a_field(&kcs_schema[k]))
            continue;
        size_t d = kcs_edit_distance(path, kcs_schema[k].path, 0);
        if (d < best) {
            best = d;
            best_i = k;
        }
    }
    if (best > kcs_edit_limit(strlen(path))) {
        best_i = (size_t)-1;
        for (size_t k = 0; k < kcs_schema_count && best_i == (size_t)-1; k++)
            if (!not_a_field(&kcs_schema[k]) && strcmp(leaf(kcs_schema[k].path), leaf(path)) == 0)
                best_i = k;
    }
    if (best_i != (size_t)-1)
        return kcs_error_set(err, KCS_EINVAL, NOLOC,
                             "unknown design field '%.80s'; did you mean '%s'?", path,
                             kcs_schema[best_i].path);
    return kcs_error_set(err, KCS_EINVAL, NOLOC,
                         "unknown design field '%.80s' (`kcsteer schema` lists them)", path);
}

double kcs_vehicle_field_get(const kcs_vehicle *v, const kcs_field_ref *f)
{
    if (f->kind != KCS_FIELD_NUMBER)
        return kcs_design__valve_get(v, f);
    double x;
    memcpy(&x, (const char *)v + f->offset, sizeof x);
    return x;
}

void kcs_vehicle_field_set(kcs_vehicle *v, const kcs_field_ref *f, double si)
{
    if (f->kind != KCS_FIELD_NUMBER) {
        kcs_design__valve_set(v, f, si);
        return;
    }
    memcpy((char *)v + f->offset, &si, sizeof si);
}
