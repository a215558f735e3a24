/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: plausibility warnings — values a design may legally hold but that no production
 * vehicle has (a 75 MPa valve curve, a 1e20 N rack friction). They are warnings, never
 * errors: a loaded design is analysed as given, and the caller decides whether to refuse
 * it (`kcsteer check --strict`). The ranges and their sources are documented in
 * docs/design-format.md ("Plausible ranges"), generated from this table by
 * `kcsteer schema --plausible --format md`.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <kcsteer/units.h>

#include "../base/base.h"
#include "design_priv.h"

/* How the value of an entry is found in the loaded design. */
typedef enum plaus_form {
    PF_VALUE,      ///< the number at the schema node (a K&C gradient only when not a table)
    PF_TYRE_VALUE, ///< a tyre stiffness given as a value (N/rad), not per N of load
    PF_TYRE_COEFF, ///< a tyre stiffness given per N of load (the c1 coefficient)
    PF_LIST_MAX,   ///< the largest point of a list (valve-curve pressures)
} plaus_form;

typedef struct plaus_entry {
    const char *key;      ///< schema path, without "front."/"rear." when per_axle
    unsigned char per_axle;
    plaus_form form;
    const char *unit;     ///< unit of lo and hi, and of the value in the warning
    double lo, hi;
    const char *typical;
    const char *source;
} plaus_entry;

/* Sources (docs/design-format.md spells them out):
 *   G     Gillespie, Fundamentals of Vehicle Dynamics (SAE, 1992)
 *   MM    Milliken & Milliken, Race Car Vehicle Dynamics (SAE, 1995)
 *   R     Reimpell, Stoll & Betzler, The Automotive Chassis (2nd ed., 2001)
 *   P     Pacejka, Tyre and Vehicle Dynamics (2nd ed., 2006)
 *   NHTSA NHTSA rollover ratings: static stability factor t/(2h) of 1.0 to 1.5
 *   spec  manufacturers' published specifications */
static const plaus_entry table[] = {
    {"vehicle.mass", 0, PF_VALUE, "kg", 400, 4500,
     "city cars ~800 kg to full-size SUVs and pickups ~3000 kg", "spec"},
    {"vehicle.yaw_inertia", 0, PF_VALUE, "kg*m^2", 200, 12000,
     "dynamic index Iz/(m a b) of 0.8 to 1.1", "MM (yaw inertia, dynamic index)"},
    {"vehicle.cg_to_front_axle", 0, PF_VALUE, "m", 0.4, 3.0,
     "35 to 65 % of the weight on the front axle", "spec"},
    {"vehicle.cg_to_rear_axle", 0, PF_VALUE, "m", 0.4, 3.0,
     "35 to 65 % of the weight on the front axle", "spec"},
    {"vehicle.wheelbase", 0, PF_VALUE, "m", 1.8, 4.5, "2.3 to 3.2 m for cars, to 4 m for pickups",
     "spec"},
    {"vehicle.cg_height", 0, PF_VALUE, "m", 0.3, 1.2,
     "0.45 to 0.6 m for cars, 0.65 to 0.8 m for SUVs and pickups", "NHTSA; G ch. 9"},
    {"track", 1, PF_VALUE, "m", 1.1, 2.0, "1.4 to 1.7 m", "spec"},
    {"roll_centre_height", 1, PF_VALUE, "mm", -100, 600,
     "independent suspensions 0 to 150 mm, rigid axles 250 to 500 mm", "R; G ch. 7"},
    {"roll_stiffness", 1, PF_VALUE, "N*m/deg", 100, 10000, "300 to 2000 N*m/deg per axle",
     "G ch. 7; MM"},
    {"axle_cornering_stiffness", 1, PF_VALUE, "kN/rad", 20, 500,
     "both tyres 60 to 250 kN/rad", "G ch. 10"},
    {"tyre.cornering_stiffness", 1, PF_TYRE_VALUE, "N/deg", 200, 5000,
     "500 to 2000 N/deg per tyre at its static load", "G ch. 10; P"},
    {"tyre.cornering_stiffness.c1", 1, PF_TYRE_COEFF, "1/deg", 0.05, 0.5,
     "cornering coefficient 0.1 to 0.3 1/deg", "G ch. 10"},
    {"tyre.camber_stiffness", 1, PF_TYRE_VALUE, "N/deg", 5, 300,
     "20 to 100 N/deg per tyre at its static load", "G ch. 10; P"},
    {"tyre.camber_stiffness", 1, PF_TYRE_COEFF, "1/deg", 0.002, 0.05,
     "per N of load: ~0.01 1/deg (radial), ~0.02 1/deg (bias ply)", "G ch. 10"},
    {"tyre.pneumatic_trail", 1, PF_VALUE, "mm", 0, 80, "20 to 50 mm at small slip angles",
     "P; MM"},
    {"tyre.magic_formula.peak_friction", 1, PF_VALUE, "", 0.3, 1.6,
     "0.8 to 1.2 on a dry road", "P"},
    {"spring_rate", 1, PF_VALUE, "N/mm", 5, 400, "15 to 60 N/mm for cars", "G ch. 5 and 7"},
    {"anti_roll_bar.diameter", 1, PF_VALUE, "mm", 10, 50, "15 to 30 mm", "R"},
    {"roll_steer", 1, PF_VALUE, "%", -30, 30,
     "front 0 to 10 %, rear -10 to 5 % (out of the turn positive)", "G ch. 6; MM"},
    {"roll_camber", 1, PF_VALUE, "%", -20, 120,
     "rigid axles 0 %, independent suspensions 50 to 100 % (to the ground)", "G ch. 6; R"},
    {"lateral_force_steer", 1, PF_VALUE, "deg/kN", -0.5, 0.5,
     "-0.1 to 0.1 deg/kN per wheel", "G ch. 6; MM"},
    {"lateral_force_camber", 1, PF_VALUE, "deg/kN", -0.5, 1.0, "0.1 to 0.4 deg/kN per wheel",
     "G ch. 6; MM"},
    {"aligning_torque_steer", 1, PF_VALUE, "deg/100Nm", -1.0, 2.0,
     "front 0.1 to 0.5, rear 0 to 0.15 deg/(100 N*m) per wheel", "G ch. 6; MM"},
    {"aligning_torque_camber", 1, PF_VALUE, "deg/100Nm", -1.0, 1.0,
     "up to 0.1 deg/(100 N*m) per wheel", "G ch. 6"},
    {"roll.gradient", 0, PF_VALUE, "deg/g", 0.5, 10,
     "2.5 to 5 deg/g for cars, to 7 deg/g for SUVs", "G ch. 6"},
    {"roll.stiffness_distribution_front", 0, PF_VALUE, "%", 30, 85, "50 to 70 %", "MM"},
    {"steering.ratio", 0, PF_VALUE, "", 8, 30, "14 to 20 for cars, to 24 for trucks", "G ch. 8"},
    {"steering.caster_trail", 0, PF_VALUE, "mm", -10, 80, "10 to 40 mm", "R; G ch. 8"},
    {"steering.stiffness", 0, PF_VALUE, "N*m/deg", 50, 5000,
     "200 to 1000 N*m/deg at the kingpins, wheel held", "G ch. 8"},
    {"steering.torsion_bar_stiffness", 0, PF_VALUE, "N*m/deg", 0.5, 6, "1.5 to 2.5 N*m/deg", "R"},
    {"steering.rack_c_factor", 0, PF_VALUE, "mm/rev", 25, 120, "40 to 60 mm/rev", "R"},
    {"steering.rack_piston_area", 0, PF_VALUE, "mm^2", 200, 3000,
     "500 to 1200 mm^2 (38 to 46 mm bores)", "R"},
    {"steering.valve_curve.pressure", 0, PF_LIST_MAX, "MPa", 0, 16,
     "up to the pump's relief pressure, 8 to 15 MPa", "R"},
    {"steering.valve_curves.pressure", 0, PF_LIST_MAX, "MPa", 0, 16,
     "up to the pump's relief pressure, 8 to 15 MPa", "R"},
    {"steering.relief_pressure", 0, PF_VALUE, "MPa", 3, 16, "8 to 15 MPa", "R"},
    {"steering.steering_arm", 0, PF_VALUE, "mm", 50, 250, "100 to 150 mm", "R"},
    {"steering.kingpin_inclination", 0, PF_VALUE, "deg", -2, 20, "5 to 15 deg", "R; G ch. 8"},
    {"steering.kingpin_offset", 0, PF_VALUE, "mm", -40, 100, "-20 to 60 mm", "R; G ch. 8"},
    {"steering.column_friction", 0, PF_VALUE, "N*m", 0, 3,
     "0.2 to 1 N*m at the steering wheel", "G ch. 8"},
    {"steering.rack_friction", 0, PF_VALUE, "N", 0, 2000, "100 to 600 N", "G ch. 8; R"},
    {"steering.lock", 0, PF_VALUE, "deg", 20, 55, "30 to 45 deg (road wheel)", "spec; R"},
};

#define N_ENTRIES (sizeof table / sizeof table[0])

size_t kcs_design_plausible_count(void)
{
    return N_ENTRIES;
}

int kcs_design_plausible_range(kcs_plausible_info *out, size_t i)
{
    if (i >= N_ENTRIES)
        return KCS_EINVAL;
    const plaus_entry *e = &table[i];
    static const char *const forms[] = {[PF_VALUE] = "", [PF_TYRE_VALUE] = "as a value",
                                        [PF_TYRE_COEFF] = "per N of load",
                                        [PF_LIST_MAX] = "every point"};
    *out = (kcs_plausible_info){e->key, e->per_axle, forms[e->form], e->unit, e->lo, e->hi,
                                e->typical, e->source};
    return KCS_OK;
}

static double scale_of(const char *unit)
{
    kcs_unit u;
    if (!unit[0] || kcs_unit_parse(&u, unit, strlen(unit), NULL, NULL) != KCS_OK)
        return 1.0;
    return u.scale;
}

static size_t node(const char *path)
{
    return kcs_schema__find(path, strlen(path));
}

static const kcs_axle *axle_of(const kcs_design *d, const char *path)
{
    if (strncmp(path, "front.", 6) == 0)
        return &d->v.front;
    if (strncmp(path, "rear.", 5) == 0)
        return &d->v.rear;
    return NULL;
}

/* 1 when a K&C term at schema node @p i was given as a table, not as a gradient. */
static int given_as_table(const kcs_design *d, size_t i)
{
    const char *p = kcs_schema[i].path;
    size_t pl = strlen(p);
    for (size_t k = 0; k < kcs_schema_count; k++)
        if (strncmp(kcs_schema[k].path, p, pl) == 0 && kcs_schema[k].path[pl] == '.' &&
            d->loc[k].line)
            return 1;
    return 0;
}

static void warn(kcs_diag_list *out, kcs_srcloc at, const char *key, double v, const plaus_entry *e)
{
    const char *sp = e->unit[0] ? " " : "";
    kcs_diag_add(out, KCS_ERANGE, at,
                 "%s: %g%s%s is outside the range seen on production vehicles (%g..%g%s%s)", key, v,
                 sp, e->unit, e->lo, e->hi, sp, e->unit);
}

/* The value of @p e at @p path (a full schema path, which may be shortened to the key
 * actually written) in SI, and where it was; 0 when the design does not give it in this
 * form. */
static int value_at(double *si, kcs_srcloc *at, const kcs_design *d, const plaus_entry *e,
                    char *path)
{
    size_t i = node(path);
    if (i == (size_t)-1)
        return 0;
    const kcs_axle *ax = axle_of(d, path);
    const void *p = (const char *)&d->v + kcs_schema[i].offset;
    *at = d->loc[i];
    if (e->form == PF_TYRE_VALUE || e->form == PF_TYRE_COEFF) {
        int camber = strstr(path, "camber_stiffness") != NULL;
        int model = camber ? (int)ax->camber_model : (int)ax->stiffness_model;
        int want = e->form == PF_TYRE_VALUE ? (camber ? KCS_CAMBER_TYRE : KCS_STIFFNESS_TYRE)
                                            : (camber ? KCS_CAMBER_COEFF : KCS_STIFFNESS_COEFF);
        if (model != want)
            return 0;
        if (e->form == PF_TYRE_VALUE) {
            *si = camber ? ax->camber_stiffness_n_per_rad : ax->tyre_cornering_stiffness_n_per_rad;
            return d->loc[i].line != 0;
        }
        *si = camber ? ax->camber_coefficient_per_rad : ax->cornering_c1_per_rad;
        /* A bare coefficient (`cornering_stiffness: 0.2 1/deg`) has no c1 key: point at
         * the stiffness itself. */
        if (!d->loc[i].line && !camber) {
            *strrchr(path, '.') = '\0';
            *at = d->loc[node(path)];
        }
        return at->line != 0;
    }
    if (!d->loc[i].line)
        return 0;
    if (kcs_schema[i].kind == SK_TABLE && given_as_table(d, i))
        return 0;
    *si = strcmp(path, "vehicle.wheelbase") == 0 ? d->wheelbase_m : *(const double *)p;
    return 1;
}

static double curve_max(const kcs_curve *c)
{
    double m = c->n ? c->y[0] : 0.0;
    for (size_t k = 1; k < c->n; k++)
        if (c->y[k] > m)
            m = c->y[k];
    return m;
}

static void check_lists(kcs_diag_list *out, const kcs_design *d, const plaus_entry *e, double s)
{
    size_t i = node(e->key);
    if (strcmp(e->key, "steering.valve_curves.pressure") != 0) {
        const kcs_curve *c = (const kcs_curve *)(const void *)((const char *)&d->v + kcs_schema[i].offset);
        double v = curve_max(c) / s;
        if (d->loc[i].line && c->n && (v < e->lo || v > e->hi))
            warn(out, d->loc[i], e->key, v, e);
        return;
    }
    for (size_t k = 0; k < d->v.steering.valve_family_n; k++) {
        double v = curve_max(&d->v.steering.valve_family[k]) / s;
        char key[64];
        snprintf(key, sizeof key, "steering.valve_curves[%zu].pressure", k);
        if (d->v.steering.valve_family[k].n && (v < e->lo || v > e->hi))
            warn(out, d->item_y_loc[k], key, v, e);
    }
}

size_t kcs_design_warnings(kcs_diag_list *out, const kcs_design *d)
{
    if (!out || !d)
        return 0;
    const size_t before = out->count, total = out->count + out->dropped;
    for (size_t k = 0; k < N_ENTRIES; k++) {
        const plaus_entry *e = &table[k];
        double s = scale_of(e->unit);
        if (e->form == PF_LIST_MAX) {
            check_lists(out, d, e, s);
            continue;
        }
        for (int a = 0; a < (e->per_axle ? 2 : 1); a++) {
            char path[128];
            snprintf(path, sizeof path, "%s%s", e->per_axle ? (a ? "rear." : "front.") : "", e->key);
            double si;
            kcs_srcloc at;
            if (!value_at(&si, &at, d, e, path))
                continue;
            double v = si / s;
            if (v < e->lo || v > e->hi)
                warn(out, at, path, v, e);
        }
    }
    /* In file order, like the errors. */
    kcs_diag_sort(out, before);
    /* The property files' own warnings, located in those files, after the design's. */
    for (size_t i = 0; d->tyre_warn && i < d->tyre_warn->count + d->tyre_warn->dropped; i++) {
        if (i < d->tyre_warn->count)
            kcs_diag_push(out, &d->tyre_warn->items[i]);
        else
            kcs_diag_add(out, KCS_ESCHEMA, (kcs_srcloc){0}, "more property-file warnings");
    }
    return out->count + out->dropped - total;
}
