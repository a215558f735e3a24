/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the design loader (src/design/design_yaml.c, src/design/design.c,
 * src/design/design_schema.c):
 * units in values, the documented alternatives, the bundled designs, kcs_vehicle_validate,
 * the diagnostics API and the schema table against docs/design-format.md.
 *
 * The YAML is written inline. Every expected SI value is a hand conversion written here
 * (deg = pi/180 rad, g = 9.80665 m/s^2, rev = 2 pi rad, % = 0.01, bar = 1e5 Pa), and every
 * expected location is counted from the inline text by find_loc(), never pasted from the
 * loader's output.
 */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L /* strdup; meson defines it project-wide */
#endif

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/kcsteer.h>

#include "base.h" /* kcs_fileio__read_all */
#include "kcstest.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define G 9.80665
#define EPS 1e-12

static const char NAME[] = "inline.yaml";

/* ------------------------------------------------------------------------------------------ */
/* Helpers. */

/* 1-based line and column of the @p nth (0-based) occurrence of @p needle in @p buf. */
static void find_loc(const char *buf, const char *needle, int nth, size_t *line, size_t *col)
{
    const char *p = buf;
    for (;;) {
        p = strstr(p, needle);
        if (!p || nth-- == 0)
            break;
        p++;
    }
    *line = 0;
    *col = 0;
    if (!p)
        return;
    *line = 1;
    const char *bol = buf;
    for (const char *q = buf; q < p; q++) {
        if (*q == '\n') {
            (*line)++;
            bol = q + 1;
        }
    }
    *col = (size_t)(p - bol) + 1;
}

/* The findings are in file order: line, then column. */
static int sorted(const kcs_diag_list *dl)
{
    for (size_t i = 1; i < dl->count; i++) {
        const kcs_srcloc *a = &dl->items[i - 1].where, *b = &dl->items[i].where;
        if (a->line > b->line || (a->line == b->line && a->column > b->column))
            return 0;
    }
    return 1;
}

static char sentinel;

/* Parse @p yaml (named NAME), expecting success. Free with kcs_design_free(). */
static kcs_design *parse_ok_at(const char *yaml, const char *file, int line)
{
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    kcs_design *d = (kcs_design *)(void *)&sentinel;
    int rc = kcs_design_parse(&d, yaml, strlen(yaml), NAME, &dl);
    kcst_check_status(rc, KCS_OK, dl.count ? &dl.items[0] : NULL, file, line, "kcs_design_parse");
    kcst_check(dl.count == 0 && dl.dropped == 0, file, line, "no findings on success");
    if (rc != KCS_OK) {
        kcst_show_diags(&dl);
        kcst_check(d == NULL, file, line, "*out is NULL on failure");
        kcs_diag_dispose(&dl);
        return NULL;
    }
    kcs_diag_dispose(&dl);
    kcst_check(d != NULL && d != (kcs_design *)(void *)&sentinel, file, line, "*out set");
    return d;
}
#define parse_ok(yaml) parse_ok_at((yaml), __FILE__, __LINE__)

/* Parse @p yaml expecting failure with @p want; the findings stay in @p dl. */
static void parse_fail_at(const char *yaml, int want, kcs_diag_list *dl, const char *file,
                          int line)
{
    kcs_diag_clear(dl);
    kcs_design *d = (kcs_design *)(void *)&sentinel;
    int rc = kcs_design_parse(&d, yaml, strlen(yaml), NAME, dl);
    kcst_check_status(rc, want, dl->count ? &dl->items[0] : NULL, file, line, "kcs_design_parse");
    if (rc != want)
        kcst_show_diags(dl);
    kcst_check(d == NULL, file, line, "*out is NULL on failure");
    if (d && d != (kcs_design *)(void *)&sentinel)
        kcs_design_free(d);
    kcst_check(dl->count >= 1, file, line, "at least one finding");
    kcst_check(dl->count == 0 || dl->items[0].code == rc, file, line,
               "the return code is the first finding's");
    kcst_check(sorted(dl), file, line, "findings sorted by line and column");
    for (size_t i = 0; i < dl->count; i++)
        kcst_check(kcst_same_name(dl->items[i].where.file, NAME), file, line,
                   "finding points at the caller's name");
}
#define parse_fail(yaml, want, dl) parse_fail_at((yaml), (want), (dl), __FILE__, __LINE__)

static const double *field_at(const kcs_vehicle *v, size_t off)
{
    return (const double *)(const void *)((const char *)v + off);
}

/* ------------------------------------------------------------------------------------------ */
/* 1. Units in values. */

#define OFF(m) offsetof(kcs_vehicle, m)

/* One value of the units template, in three spellings. */
typedef struct ufield {
    const char *path; /* for messages */
    size_t off;       /* the double in kcs_vehicle */
    double si;        /* hand conversion to SI (radians) */
    const char *si_unit;
    const char *eng;  /* engineering spelling */
    const char *bare; /* bare number in the schema's default unit; NULL: the SI number */
} ufield;

/* The keys both axles of the units template have: the roll geometry, then the tyre's camber
 * stiffness and trail, then the six K&C terms. */
#define UNITS_AXLE_ROLL "  track: @\n  roll_centre_height: @\n  roll_stiffness: @\n"
#define UNITS_AXLE_TYRE_KC                                                                   \
    "    camber_stiffness: @\n    pneumatic_trail: @\n"                                       \
    "  roll_steer: @\n  roll_camber: @\n  lateral_force_steer: @\n  lateral_force_camber: @\n" \
    "  aligning_torque_steer: @\n  aligning_torque_camber: @\n"

/* Placeholders '@' are filled in the order of ufields[]. */
static const char units_template[] =
    "name: units check\n"
    "vehicle:\n"
    "  mass: @\n"
    "  yaw_inertia: @\n"
    "  cg_to_front_axle: @\n"
    "  cg_to_rear_axle: @\n"
    "  cg_height: @\n"
    "front:\n" UNITS_AXLE_ROLL
    "  tyre:\n"
    "    cornering_stiffness: {c1: @, c2: @}\n" UNITS_AXLE_TYRE_KC
    "rear:\n" UNITS_AXLE_ROLL
    "  axle_cornering_stiffness: @\n"
    "  tyre:\n" UNITS_AXLE_TYRE_KC
    "roll:\n"
    "  gradient: @\n"
    "steering:\n"
    "  ratio: @\n"
    "  caster_trail: @\n"
    "  stiffness: @\n"
    "  torsion_bar_stiffness: @\n"
    "  rack_c_factor: @\n"
    "  rack_piston_area: @\n"
    "  valve_curve:\n"
    "    torque: [@, @, @, @, @, @, @]\n"
    "    pressure: [@, @, @, @, @, @, @]\n"
    "  kc_includes_steering_compliance: true\n";

static const ufield ufields[] = {
    {"vehicle.mass", OFF(mass_kg), 1587.3, "kg", "1.5873 t", NULL},
    {"vehicle.yaw_inertia", OFF(yaw_inertia_kgm2), 2611.9, "kg*m^2", "2.6119 t*m^2", NULL},
    {"vehicle.cg_to_front_axle", OFF(a_m), 1.0731, "m", "1073.1 mm", NULL},
    {"vehicle.cg_to_rear_axle", OFF(b_m), 1.6842, "m", "1684.2 mm", NULL},
    {"vehicle.cg_height", OFF(cg_height_m), 0.5437, "m", "543.7 mm", NULL},
    {"front.track", OFF(front.track_m), 1.5619, "m", "1561.9 mm", NULL},
    {"front.roll_centre_height", OFF(front.roll_centre_height_m), 0.0713, "m", "71.3 mm", NULL},
    {"front.roll_stiffness", OFF(front.roll_stiffness_nm_per_rad), 1323.7 / DEG, "N*m/rad",
     "1323.7 N*m/deg", "1323.7"},
    {"front.tyre.cornering_stiffness.c1", OFF(front.cornering_c1_per_rad), 0.2713 / DEG, "1/rad",
     "0.2713 1/deg", "0.2713"},
    {"front.tyre.cornering_stiffness.c2", OFF(front.cornering_c2_per_rad_n), -1.137e-5 / DEG,
     "1/(rad*N)", "-1.137e-5 1/(deg*N)", "-1.137e-5"},
    {"front.tyre.camber_stiffness", OFF(front.camber_stiffness_n_per_rad), 47.3 / DEG, "N/rad",
     "47.3 N/deg", NULL},
    {"front.tyre.pneumatic_trail", OFF(front.pneumatic_trail_m), 0.0271, "m", "27.1 mm", NULL},
    {"front.roll_steer", OFF(front.roll_steer), 0.0417, "rad/rad", "4.17 %", NULL},
    {"front.roll_camber", OFF(front.roll_camber), 0.8312, "rad/rad", "83.12 %", NULL},
    {"front.lateral_force_steer", OFF(front.lateral_force_steer_rad_per_n), 0.0337 * DEG / 1000.0,
     "rad/N", "0.0337 deg/kN", "0.0337"},
    {"front.lateral_force_camber", OFF(front.lateral_force_camber_rad_per_n),
     0.2417 * DEG / 1000.0, "rad/N", "0.2417 deg/kN", "0.2417"},
    {"front.aligning_torque_steer", OFF(front.aligning_torque_steer_rad_per_nm),
     0.2683 * DEG / 100.0, "rad/(N*m)", "0.2683 deg/100Nm", "0.2683"},
    {"front.aligning_torque_camber", OFF(front.aligning_torque_camber_rad_per_nm),
     0.0471 * DEG / 100.0, "rad/(N*m)", "0.0471 deg/100Nm", "0.0471"},
    {"rear.track", OFF(rear.track_m), 1.5583, "m", "1558.3 mm", NULL},
    {"rear.roll_centre_height", OFF(rear.roll_centre_height_m), -0.0137, "m", "-13.7 mm", NULL},
    {"rear.roll_stiffness", OFF(rear.roll_stiffness_nm_per_rad), 781.3 / DEG, "N*m/rad",
     "781.3 N*m/deg", "781.3"},
    {"rear.axle_cornering_stiffness", OFF(rear.axle_cornering_stiffness_n_per_rad), 97310.0,
     "N/rad", "97.31 kN/rad", NULL},
    {"rear.tyre.camber_stiffness", OFF(rear.camber_stiffness_n_per_rad), 43.7 / DEG, "N/rad",
     "43.7 N/deg", NULL},
    {"rear.tyre.pneumatic_trail", OFF(rear.pneumatic_trail_m), 0.0243, "m", "24.3 mm", NULL},
    {"rear.roll_steer", OFF(rear.roll_steer), -0.0483, "rad/rad", "-4.83 %", NULL},
    {"rear.roll_camber", OFF(rear.roll_camber), 0.6117, "rad/rad", "61.17 %", NULL},
    {"rear.lateral_force_steer", OFF(rear.lateral_force_steer_rad_per_n), -0.0231 * DEG / 1000.0,
     "rad/N", "-0.0231 deg/kN", "-0.0231"},
    {"rear.lateral_force_camber", OFF(rear.lateral_force_camber_rad_per_n), 0.1913 * DEG / 1000.0,
     "rad/N", "0.1913 deg/kN", "0.1913"},
    {"rear.aligning_torque_steer", OFF(rear.aligning_torque_steer_rad_per_nm),
     0.0817 * DEG / 100.0, "rad/(N*m)", "0.0817 deg/100Nm", "0.0817"},
    {"rear.aligning_torque_camber", OFF(rear.aligning_torque_camber_rad_per_nm),
     0.0291 * DEG / 100.0, "rad/(N*m)", "0.0291 deg/100Nm", "0.0291"},
    {"roll.gradient", OFF(roll.gradient_rad_per_mps2), 3.617 * DEG / G, "rad/(m/s^2)",
     "3.617 deg/g", "3.617"},
    {"steering.ratio", OFF(steering.ratio), 15.37, "", "1537 %", NULL},
    {"steering.caster_trail", OFF(steering.caster_trail_m), 0.0213, "m", "21.3 mm", NULL},
    {"steering.stiffness", OFF(steering.stiffness_nm_per_rad), 2731.0 / DEG, "N*m/rad",
     "2731 N*m/deg", "2731"},
    {"steering.torsion_bar_stiffness", OFF(steering.torsion_bar_stiffness_nm_per_rad),
     1.513 / DEG, "N*m/rad", "1.513 N*m/deg", "1.513"},
    {"steering.rack_c_factor", OFF(steering.rack_gain_m_per_rad), 0.0487 / (2.0 * PI), "m/rad",
     "48.7 mm/rev", "48.7"},
    {"steering.rack_piston_area", OFF(steering.rack_piston_area_m2), 797e-6, "m^2", "797 mm^2",
     "797"},
    /* Torsion-bar torque, N*m (the default unit); the engineering column mixes symbols. */
    {"valve_curve.torque[0]", OFF(steering.valve_curve.x[0]), 0.0, "N*m", "0 Nm", NULL},
    {"valve_curve.torque[1]", OFF(steering.valve_curve.x[1]), 1.1, "N*m", "1.1 Nm", NULL},
    {"valve_curve.torque[2]", OFF(steering.valve_curve.x[2]), 2.3, "N*m", "2300 Nmm", NULL},
    {"valve_curve.torque[3]", OFF(steering.valve_curve.x[3]), 3.2, "N*m", "3.2 Nm", NULL},
    {"valve_curve.torque[4]", OFF(steering.valve_curve.x[4]), 4.4, "N*m", "4.4 N*m", NULL},
    {"valve_curve.torque[5]", OFF(steering.valve_curve.x[5]), 5.1, "N*m", "5.1 Nm", NULL},
    {"valve_curve.torque[6]", OFF(steering.valve_curve.x[6]), 6.3, "N*m", "0.0063 kNm", NULL},
    /* Assist pressure, MPa by default, Pa in SI; MPa, bar and kPa mixed in one list. */
    {"valve_curve.pressure[0]", OFF(steering.valve_curve.y[0]), 0.0, "Pa", "0 MPa", "0"},
    {"valve_curve.pressure[1]", OFF(steering.valve_curve.y[1]), 0.05e6, "Pa", "0.5 bar", "0.05"},
    {"valve_curve.pressure[2]", OFF(steering.valve_curve.y[2]), 0.3e6, "Pa", "0.3 MPa", "0.3"},
    {"valve_curve.pressure[3]", OFF(steering.valve_curve.y[3]), 1.0e6, "Pa", "10 bar", "1.0"},
    {"valve_curve.pressure[4]", OFF(steering.valve_curve.y[4]), 2.6e6, "Pa", "2600 kPa", "2.6"},
    {"valve_curve.pressure[5]", OFF(steering.valve_curve.y[5]), 5.4e6, "Pa", "54 bar", "5.4"},
    {"valve_curve.pressure[6]", OFF(steering.valve_curve.y[6]), 8.6e6, "Pa", "8.6 MPa", "8.6"},
};
#define NUFIELDS (sizeof ufields / sizeof ufields[0])

enum { SPELL_SI, SPELL_ENG, SPELL_BARE };

/* The template with every '@' replaced by the value in @p spelling. */
static size_t fill_template(char *out, size_t size, int spelling)
{
    size_t n = 0, k = 0;
    for (const char *t = units_template; *t && n + 64 < size; t++) {
        if (*t != '@') {
            out[n++] = *t;
            continue;
        }
        if (k >= NUFIELDS) {
            k++;
            continue;
        }
        const ufield *f = &ufields[k++];
        int w;
        if (spelling == SPELL_ENG)
            w = snprintf(out + n, size - n, "%s", f->eng);
        else if (spelling == SPELL_BARE && f->bare)
            w = snprintf(out + n, size - n, "%s", f->bare);
        else if (spelling == SPELL_SI && f->si_unit[0])
            w = snprintf(out + n, size - n, "%.17g %s", f->si, f->si_unit);
        else
            w = snprintf(out + n, size - n, "%.17g", f->si);
        n += w > 0 ? (size_t)w : 0;
    }
    out[n] = '\0';
    return k;
}

/* The values the template does not set keep their documented defaults. */
static void check_units_vehicle(const kcs_vehicle *v)
{
    for (size_t i = 0; i < NUFIELDS; i++)
        kcst_check_rel(*field_at(v, ufields[i].off), ufields[i].si, EPS, __FILE__, __LINE__,
                       ufields[i].path);
    CHECK(v->front.stiffness_model == KCS_STIFFNESS_COEFF);
    CHECK(v->rear.stiffness_model == KCS_STIFFNESS_AXLE);
    CHECK(v->front.camber_model == KCS_CAMBER_TYRE);
    CHECK(v->rear.camber_model == KCS_CAMBER_TYRE);
    CHECK_ABS(v->front.axle_cornering_stiffness_n_per_rad, 0.0, 0.0);
    CHECK_ABS(v->front.tyre_cornering_stiffness_n_per_rad, 0.0, 0.0);
    CHECK_ABS(v->front.camber_coefficient_per_rad, 0.0, 0.0);
    CHECK_ABS(v->rear.tyre_cornering_stiffness_n_per_rad, 0.0, 0.0);
    CHECK_ABS(v->rear.cornering_c1_per_rad, 0.0, 0.0);
    CHECK_ABS(v->rear.cornering_c2_per_rad_n, 0.0, 0.0);
    CHECK_ABS(v->rear.camber_coefficient_per_rad, 0.0, 0.0);
    CHECK(v->roll.stiffness_distribution_front < 0.0);
    CHECK(v->steering.kc_includes_steering_compliance == 1);
    CHECK(v->steering.valve_curve.n == 7);
    CHECK_REL(kcs_vehicle_wheelbase(v), 1.0731 + 1.6842, EPS);
}

static void test_units(void)
{
    static const char *const names[] = {"SI", "engineering", "bare (default units)"};
    static char yaml[3][8192];
    kcs_vehicle got[3];
    for (int s = 0; s < 3; s++) {
        size_t k = fill_template(yaml[s], sizeof yaml[s], s);
        CHECK(k == NUFIELDS);
        kcst_note("spelling: %s", names[s]);
        kcs_design *d = parse_ok(yaml[s]);
        if (!d) {
            kcst_note("%s", yaml[s]);
            memset(&got[s], 0, sizeof got[s]);
            continue;
        }
        got[s] = *kcs_design_vehicle(d);
        check_units_vehicle(&got[s]);
        CHECK_STR(kcs_design_name(d), "units check");
        CHECK_STR(kcs_design_path(d), NAME);
        kcs_design_free(d);
    }
    /* The three spellings agree with one another as well (to rounding of the decimals). */
    for (size_t i = 0; i < NUFIELDS; i++) {
        kcst_check_rel(*field_at(&got[1], ufields[i].off), *field_at(&got[0], ufields[i].off),
                       EPS, __FILE__, __LINE__, ufields[i].path);
        kcst_check_rel(*field_at(&got[2], ufields[i].off), *field_at(&got[0], ufields[i].off),
                       EPS, __FILE__, __LINE__, ufields[i].path);
    }
}

/* A few more spellings of single values from docs/design-format.md's table. */
static void test_unit_spellings(void)
{
    /* One vehicle value replaced at a time; the others are bare numbers. */
    static const struct {
        const char *mass, *inertia, *cg_height;
        double mass_kg, inertia_kgm2, cg_height_m;
    } cases[] = {
        {"2045 kg", "2400", "0.5", 2045.0, 2400.0, 0.5},
        {"2.045 t", "2400", "0.5", 2045.0, 2400.0, 0.5},
        {"1500", "5.428 t*m^2", "0.5", 1500.0, 5428.0, 0.5},
        {"1500", "5428 kg m^2", "0.5", 1500.0, 5428.0, 0.5},
        {"1500", "2400", "55.3 cm", 1500.0, 2400.0, 0.553},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char yaml[512];
        snprintf(yaml, sizeof yaml,
                 "vehicle:\n  mass: %s\n  yaw_inertia: %s\n  cg_to_front_axle: 1.3\n"
                 "  cg_to_rear_axle: 1.4\n  cg_height: %s\n"
                 "front: {axle_cornering_stiffness: 81234}\n"
                 "rear: {axle_cornering_stiffness: 92345}\n",
                 cases[i].mass, cases[i].inertia, cases[i].cg_height);
        kcs_design *d = parse_ok(yaml);
        if (!d)
            continue;
        const kcs_vehicle *v = kcs_design_vehicle(d);
        kcst_check_rel(v->mass_kg, cases[i].mass_kg, EPS, __FILE__, __LINE__, cases[i].mass);
        kcst_check_rel(v->yaw_inertia_kgm2, cases[i].inertia_kgm2, EPS, __FILE__, __LINE__,
                       cases[i].inertia);
        kcst_check_rel(v->cg_height_m, cases[i].cg_height_m, EPS, __FILE__, __LINE__,
                       cases[i].cg_height);
        kcs_design_free(d);
    }
    /* A unit of the wrong dimension is a schema error at the value. */
    static const char bad[] = "vehicle:\n  mass: 1600 kg/m\n  yaw_inertia: 2400\n"
                              "  cg_to_front_axle: 1.3\n  cg_to_rear_axle: 1.4\n"
                              "front: {axle_cornering_stiffness: 81234}\n"
                              "rear: {axle_cornering_stiffness: 92345}\n";
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    parse_fail(bad, KCS_ESCHEMA, &dl);
    size_t line, col;
    find_loc(bad, "1600 kg/m", 0, &line, &col);
    CHECK(dl.count == 1);
    CHECK(dl.items[0].where.line == line && dl.items[0].where.column == col);
    /* An angle is a dimension: a roll stiffness without one is refused. */
    static const char bad2[] = "vehicle: {mass: 1500, yaw_inertia: 2400, cg_to_front_axle: 1.3, "
                               "cg_to_rear_axle: 1.4}\n"
                               "front: {axle_cornering_stiffness: 81234, "
                               "roll_stiffness: 1350 N*m}\n"
                               "rear: {axle_cornering_stiffness: 92345, roll_stiffness: 800}\n";
    parse_fail(bad2, KCS_ESCHEMA, &dl);
    find_loc(bad2, "1350 N*m", 0, &line, &col);
    CHECK(dl.count >= 1 && dl.items[0].where.line == line && dl.items[0].where.column == col);
    kcs_diag_dispose(&dl);
}

/* ------------------------------------------------------------------------------------------ */
/* 2. The alternatives. */

#define AXLES "front: {axle_cornering_stiffness: 81234}\nrear: {axle_cornering_stiffness: 92345}\n"

static void test_geometry(void)
{
    const double a = 1.2345, b = 1.5432;
    static const char *const vehicles[] = {
        "vehicle: {mass: 1234.5, yaw_inertia: 2345.6, cg_to_front_axle: 1.2345 m, "
        "cg_to_rear_axle: 1.5432 m}\n",
        "vehicle: {mass: 1234.5, yaw_inertia: 2345.6, cg_to_front_axle: 1.2345 m, "
        "wheelbase: 2.7777 m}\n",
        "vehicle: {mass: 1234.5, yaw_inertia: 2345.6, cg_to_rear_axle: 1543.2 mm, "
        "wheelbase: 2777.7 mm}\n",
        "vehicle: {mass: 1234.5, yaw_inertia: 2345.6, wheelbase: 2.7777, "
        "cg_to_rear_axle: 1.5432}\n",
        /* All three, consistent within 0.5 mm: a and b are kept as given. */
        "vehicle: {mass: 1234.5, yaw_inertia: 2345.6, cg_to_front_axle: 1.2345, "
        "cg_to_rear_axle: 1.5432, wheelbase: 2.7777}\n",
        "vehicle: {mass: 1234.5, yaw_inertia: 2345.6, cg_to_front_axle: 1.2345, "
        "cg_to_rear_axle: 1.5432, wheelbase: 2.7781}\n",
        "vehicle: {mass: 1234.5, yaw_inertia: 2345.6, cg_to_front_axle: 1.2345, "
        "cg_to_rear_axle: 1.5432, wheelbase: 2.7773}\n",
    };
    for (size_t i = 0; i < sizeof vehicles / sizeof vehicles[0]; i++) {
        char yaml[512];
        snprintf(yaml, sizeof yaml, "%s%s", vehicles[i], AXLES);
        kcst_note("geometry %zu", i);
        kcs_design *d = parse_ok(yaml);
        if (!d)
            continue;
        const kcs_vehicle *v = kcs_design_vehicle(d);
        CHECK_REL(v->a_m, a, EPS);
        CHECK_REL(v->b_m, b, EPS);
        kcs_design_free(d);
    }
    /* Inconsistent by 1 mm either way: a range error at the wheelbase value. */
    static const char *const bad[] = {
        "vehicle:\n  mass: 1234.5\n  yaw_inertia: 2345.6\n  cg_to_front_axle: 1.2345\n"
        "  cg_to_rear_axle: 1.5432\n  wheelbase: 2.7787\n" AXLES,
        "vehicle:\n  mass: 1234.5\n  yaw_inertia: 2345.6\n  cg_to_front_axle: 1.2345\n"
        "  cg_to_rear_axle: 1.5432\n  wheelbase: 2776.7 mm\n" AXLES,
    };
    static const char *const at[] = {"2.7787", "2776.7 mm"};
    for (size_t i = 0; i < 2; i++) {
        kcs_diag_list dl;
        kcs_diag_init(&dl);
        parse_fail(bad[i], KCS_ERANGE, &dl);
        size_t line, col;
        find_loc(bad[i], at[i], 0, &line, &col);
        CHECK(dl.count == 1);
        CHECK(dl.items[0].where.line == line && dl.items[0].where.column == col);
        kcs_diag_dispose(&dl);
    }
    /* Only one of the three, and a >= L. */
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    parse_fail("vehicle: {mass: 1234.5, yaw_inertia: 2345.6, cg_to_front_axle: 1.2345}\n" AXLES,
               KCS_ESCHEMA, &dl);
    parse_fail("vehicle: {mass: 1234.5, yaw_inertia: 2345.6, cg_to_front_axle: 2.8, "
               "wheelbase: 2.7777}\n" AXLES,
               KCS_ERANGE, &dl);
    kcs_diag_dispose(&dl);
}

#define VEH                                                                                        \
    "vehicle: {mass: 1234.5, yaw_inertia: 2345.6, cg_to_front_axle: 1.2345, "                    \
    "cg_to_rear_axle: 1.5432, cg_height: 0.5123}\n"
#define REAR "rear: {axle_cornering_stiffness: 92345}\n"

static void test_cornering_stiffness(void)
{
    static const struct {
        const char *front;
        kcs_stiffness_model model;
        double axle, tyre, c1, c2;
    } cases[] = {
        {"front: {axle_cornering_stiffness: 77.85 kN/rad}", KCS_STIFFNESS_AXLE, 77850.0, 0, 0, 0},
        {"front: {axle_cornering_stiffness: 1359 N/deg}", KCS_STIFFNESS_AXLE, 1359.0 / DEG, 0, 0,
         0},
        {"front: {tyre: {cornering_stiffness: 1359 N/deg}}", KCS_STIFFNESS_TYRE, 0,
         1359.0 / DEG, 0, 0},
        {"front: {tyre: {cornering_stiffness: 41234.5}}", KCS_STIFFNESS_TYRE, 0, 41234.5, 0, 0},
        {"front: {tyre: {cornering_stiffness: 41.2345 kN/rad}}", KCS_STIFFNESS_TYRE, 0, 41234.5,
         0, 0},
        /* A coefficient (per N of load): c1 with c2 = 0. */
        {"front: {tyre: {cornering_stiffness: 0.22 1/deg}}", KCS_STIFFNESS_COEFF, 0, 0,
         0.22 / DEG, 0.0},
        {"front: {tyre: {cornering_stiffness: 12.3 1/rad}}", KCS_STIFFNESS_COEFF, 0, 0, 12.3, 0.0},
        {"front: {track: 1.55, tyre: {cornering_stiffness: "
         "{c1: 0.28 1/deg, c2: -1.2e-5 1/(deg*N)}}}",
         KCS_STIFFNESS_COEFF, 0, 0, 0.28 / DEG, -1.2e-5 / DEG},
        {"front: {track: 1.55, tyre: {cornering_stiffness: {c1: 0.28, c2: -1.2e-5}}}",
         KCS_STIFFNESS_COEFF, 0, 0, 0.28 / DEG, -1.2e-5 / DEG},
        {"front: {tyre: {cornering_stiffness: {c1: 0.28}}}", KCS_STIFFNESS_COEFF, 0, 0,
         0.28 / DEG, 0.0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char yaml[512];
        snprintf(yaml, sizeof yaml, VEH "%s\n" REAR, cases[i].front);
        kcst_note("%s", cases[i].front);
        kcs_design *d = parse_ok(yaml);
        if (!d)
            continue;
        const kcs_axle *f = &kcs_design_vehicle(d)->front;
        CHECK(f->stiffness_model == cases[i].model);
        CHECK_REL(f->axle_cornering_stiffness_n_per_rad, cases[i].axle, EPS);
        CHECK_REL(f->tyre_cornering_stiffness_n_per_rad, cases[i].tyre, EPS);
        CHECK_REL(f->cornering_c1_per_rad, cases[i].c1, EPS);
        CHECK_REL(f->cornering_c2_per_rad_n, cases[i].c2, EPS);
        CHECK(kcs_design_vehicle(d)->rear.stiffness_model == KCS_STIFFNESS_AXLE);
        kcs_design_free(d);
    }
    static const struct {
        const char *front;
        int want;
    } bad[] = {
        /* Exactly one of the two. */
        {"front: {axle_cornering_stiffness: 80000, tyre: {cornering_stiffness: 40000}}",
         KCS_ESCHEMA},
        {"front: {track: 1.55}", KCS_ESCHEMA},
        /* Neither a stiffness nor a per-load coefficient. */
        {"front: {tyre: {cornering_stiffness: 1359 N}}", KCS_ESCHEMA},
        /* c2 <= 0 and c1 is required in the mapping. */
        {"front: {track: 1.55, tyre: {cornering_stiffness: {c1: 0.28, c2: 1.0e-6}}}", KCS_ERANGE},
        {"front: {tyre: {cornering_stiffness: {c2: -1.0e-6}}}", KCS_ESCHEMA},
        /* c2 != 0 needs the axle's track. */
        {"front: {tyre: {cornering_stiffness: {c1: 0.28, c2: -1.2e-5}}}", KCS_ESCHEMA},
        /* C(Fz) must be positive at the static tyre load (here c2 Fz^2 swamps c1 Fz). */
        {"front: {track: 1.55, tyre: {cornering_stiffness: {c1: 0.01, c2: -1.0e-4}}}",
         KCS_ERANGE},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char yaml[512];
        snprintf(yaml, sizeof yaml, VEH "%s\n" REAR, bad[i].front);
        kcst_note("%s", bad[i].front);
        kcs_diag_list dl;
        kcs_diag_init(&dl);
        parse_fail(yaml, bad[i].want, &dl);
        kcs_diag_dispose(&dl);
    }
}

static void test_camber_stiffness(void)
{
    static const struct {
        const char *camber;
        kcs_camber_model model;
        double value, coeff;
    } cases[] = {
        {"58.5 N/deg", KCS_CAMBER_TYRE, 58.5 / DEG, 0.0},
        {"3352.1", KCS_CAMBER_TYRE, 3352.1, 0.0},
        {"0.012 1/deg", KCS_CAMBER_COEFF, 0.0, 0.012 / DEG},
        {"0.687 1/rad", KCS_CAMBER_COEFF, 0.0, 0.687},
        {NULL, KCS_CAMBER_NONE, 0.0, 0.0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char yaml[512];
        if (cases[i].camber)
            snprintf(yaml, sizeof yaml,
                     VEH "front: {tyre: {cornering_stiffness: 1359 N/deg, camber_stiffness: %s}}\n"
                         REAR,
                     cases[i].camber);
        else
            snprintf(yaml, sizeof yaml, "%s",
                     VEH "front: {tyre: {cornering_stiffness: 1359 N/deg}}\n" REAR);
        kcs_design *d = parse_ok(yaml);
        if (!d)
            continue;
        const kcs_axle *f = &kcs_design_vehicle(d)->front;
        CHECK(f->camber_model == cases[i].model);
        CHECK_REL(f->camber_stiffness_n_per_rad, cases[i].value, EPS);
        CHECK_REL(f->camber_coefficient_per_rad, cases[i].coeff, EPS);
        CHECK(f->stiffness_model == KCS_STIFFNESS_TYRE);
        kcs_design_free(d);
    }
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    parse_fail(VEH "front: {tyre: {cornering_stiffness: 1359 N/deg, camber_stiffness: 58 N}}\n"
                   REAR,
               KCS_ESCHEMA, &dl);
    /* A camber term needs camber thrust. */
    parse_fail(VEH "front: {axle_cornering_stiffness: 81234, lateral_force_camber: 0.2}\n" REAR,
               KCS_ESCHEMA, &dl);
    kcs_diag_dispose(&dl);
}

/* A valve curve's knot slopes, by hand: interior Steffen eq. 11; the ends (3 s - d)/2 from
 * the end secant s and the neighbouring interior slope d (curve.h, kcs_curve_prepare_odd). */
static double steffen_slope(const double *x, const double *y, size_t n, size_t i)
{
    if (i == 0)
        return 0.5 * (3.0 * (y[1] - y[0]) / (x[1] - x[0]) - steffen_slope(x, y, n, 1));
    if (i == n - 1)
        return 0.5 * (3.0 * (y[n - 1] - y[n - 2]) / (x[n - 1] - x[n - 2]) - steffen_slope(x, y, n, n - 2));
    double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
    double s0 = (y[i] - y[i - 1]) / h0, s1 = (y[i + 1] - y[i]) / h1;
    double p = (s0 * h1 + s1 * h0) / (h0 + h1);
    double m = fmin(fabs(s0), fmin(fabs(s1), 0.5 * fabs(p)));
    double sg = (s0 > 0.0) - (s0 < 0.0) + (s1 > 0.0) - (s1 < 0.0);
    return sg * m;
}

#define STEER_HEAD                                                                                 \
    "steering:\n  ratio: 15.5\n  torsion_bar_stiffness: 1.5 N*m/deg\n  rack_c_factor: 48 mm/rev\n" \
    "  rack_piston_area: 804 mm^2\n  valve_curve:\n"

static void test_valve_curve(void)
{
    static const double tq[] = {0.0, 0.8, 1.9, 3.1, 4.2, 5.3, 6.7};      /* N*m */
    static const double mpa[] = {0.0, 0.07, 0.33, 1.1, 2.7, 5.6, 8.9};   /* MPa */
    static const char *const lists[] = {
        "    torque: [0, 0.8, 1.9, 3.1, 4.2, 5.3, 6.7]\n"
        "    pressure: [0, 0.07, 0.33, 1.1, 2.7, 5.6, 8.9]\n",
        "    torque: [0 N*m, 0.8 N*m, 1.9 N*m, 3.1 N*m, 4.2 N*m, 5.3 N*m, 6.7 N*m]\n"
        "    pressure: [0 MPa, 0.07 MPa, 0.33 MPa, 1.1 MPa, 2.7 MPa, 5.6 MPa, 8.9 MPa]\n",
        "    torque:\n      - 0\n      - 0.8\n      - 1.9\n      - 3.1\n      - 4.2\n"
        "      - 5.3\n      - 6.7\n"
        "    pressure: [0 bar, 0.7 bar, 3.3 bar, 11 bar, 27 bar, 56 bar, 89 bar]\n",
    };
    const size_t n = sizeof tq / sizeof tq[0];
    double y_si[7];
    for (size_t i = 0; i < n; i++)
        y_si[i] = mpa[i] * 1e6;
    for (size_t k = 0; k < sizeof lists / sizeof lists[0]; k++) {
        char yaml[1024];
        snprintf(yaml, sizeof yaml, VEH AXLES STEER_HEAD "%s", lists[k]);
        kcs_design *d = parse_ok(yaml);
        if (!d)
            continue;
        const kcs_curve *c = &kcs_design_vehicle(d)->steering.valve_curve;
        CHECK(c->n == n);
        for (size_t i = 0; i < n && i < c->n; i++) {
            CHECK_REL(c->x[i], tq[i], EPS);
            CHECK_REL(c->y[i], y_si[i], EPS);
            CHECK_REL(c->slope[i], steffen_slope(tq, y_si, n, i), 1e-10);
            double dydx = (double)NAN;
            CHECK_REL(kcs_curve_eval(c, c->x[i], &dydx), c->y[i], EPS);
            CHECK_REL(dydx, c->slope[i], 1e-10);
        }
        /* Between knots: monotone, inside the secant's bracket. */
        double mid = kcs_curve_eval(c, 0.5 * (tq[3] + tq[4]), NULL);
        CHECK(mid > y_si[3] && mid < y_si[4]);
        kcs_design_free(d);
    }
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    /* Lists of different lengths; a pressure list that decreases; a unit on the list. */
    parse_fail(VEH AXLES STEER_HEAD "    torque: [0, 1, 2]\n    pressure: [0, 0.5]\n",
               KCS_ESCHEMA, &dl);
    parse_fail(VEH AXLES STEER_HEAD "    torque: [0, 1, 2]\n    pressure: [0, 0.5, 0.4]\n",
               KCS_ERANGE, &dl);
    parse_fail(VEH AXLES STEER_HEAD "    torque: [0, 1, 2]\n    pressure: [0 N, 0.5, 0.7]\n",
               KCS_ESCHEMA, &dl);
    /* A valve curve needs the rack and the torsion bar. */
    parse_fail(VEH AXLES "steering:\n  ratio: 15.5\n  valve_curve:\n    torque: [0, 1, 2]\n"
                         "    pressure: [0, 0.5, 0.7]\n",
               KCS_ESCHEMA, &dl);
    kcs_diag_dispose(&dl);
}

static void test_kc_bool(void)
{
    static const struct {
        const char *text;
        int want;
    } cases[] = {{"true", 1}, {"false", 0}, {"yes", 1}, {"no", 0}, {NULL, 0}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char yaml[512];
        if (cases[i].text)
            snprintf(yaml, sizeof yaml,
                     VEH AXLES "steering: {kc_includes_steering_compliance: %s}\n",
                     cases[i].text);
        else
            snprintf(yaml, sizeof yaml, VEH AXLES "steering: {ratio: 15.5}\n");
        kcs_design *d = parse_ok(yaml);
        if (!d)
            continue;
        kcst_check(kcs_design_vehicle(d)->steering.kc_includes_steering_compliance == cases[i].want,
                   __FILE__, __LINE__, cases[i].text ? cases[i].text : "(absent)");
        kcs_design_free(d);
    }
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    parse_fail(VEH AXLES "steering: {kc_includes_steering_compliance: maybe}\n", KCS_ESCHEMA, &dl);
    parse_fail(VEH AXLES "steering: {kc_includes_steering_compliance: 1}\n", KCS_ESCHEMA, &dl);
    kcs_diag_dispose(&dl);
}

static void test_roll(void)
{
    /* Gradient given (with or without roll stiffnesses) vs absent = derive. */
    static const struct {
        const char *text;
        double want; /* < 0: derive */
    } grad[] = {
        {VEH AXLES "roll: {gradient: 3.6 deg/g}\n", 3.6 * DEG / G},
        {VEH AXLES "roll: {gradient: 3.6}\n", 3.6 * DEG / G},
        {VEH AXLES "roll: {gradient: 0.0628 rad/g}\n", 0.0628 / G},
        {VEH "front: {axle_cornering_stiffness: 81234, roll_stiffness: 1350}\n"
             "rear: {axle_cornering_stiffness: 92345, roll_stiffness: 800}\n"
             "roll: {gradient: 3.6 deg/g}\n",
         3.6 * DEG / G},
        {VEH AXLES, -1.0},
        {VEH "front: {axle_cornering_stiffness: 81234, roll_stiffness: 1350}\n"
             "rear: {axle_cornering_stiffness: 92345, roll_stiffness: 800}\n",
         -1.0},
    };
    for (size_t i = 0; i < sizeof grad / sizeof grad[0]; i++) {
        kcs_design *d = parse_ok(grad[i].text);
        if (!d)
            continue;
        double g = kcs_design_vehicle(d)->roll.gradient_rad_per_mps2;
        if (grad[i].want < 0.0)
            CHECK(g < 0.0);
        else
            CHECK_REL(g, grad[i].want, EPS);
        kcs_design_free(d);
    }
    /* Load-transfer distribution: a fraction or a percentage. */
    static const char *const dist[] = {"60 %", "0.6", "0.6 rad/rad"};
    for (size_t i = 0; i < sizeof dist / sizeof dist[0]; i++) {
        char yaml[512];
        snprintf(yaml, sizeof yaml, VEH AXLES "roll: {stiffness_distribution_front: %s}\n",
                 dist[i]);
        kcs_design *d = parse_ok(yaml);
        if (!d)
            continue;
        kcst_check_rel(kcs_design_vehicle(d)->roll.stiffness_distribution_front, 0.6, EPS,
                       __FILE__, __LINE__, dist[i]);
        kcs_design_free(d);
    }
    kcs_design *d = parse_ok(VEH AXLES);
    if (d) {
        CHECK(kcs_design_vehicle(d)->roll.stiffness_distribution_front < 0.0);
        kcs_design_free(d);
    }
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    /* A bare 60 is 6000 %; 0 and 1 are excluded. */
    parse_fail(VEH AXLES "roll: {stiffness_distribution_front: 60}\n", KCS_ERANGE, &dl);
    parse_fail(VEH AXLES "roll: {stiffness_distribution_front: 100 %}\n", KCS_ERANGE, &dl);
    parse_fail(VEH AXLES "roll: {stiffness_distribution_front: 0}\n", KCS_ERANGE, &dl);
    parse_fail(VEH AXLES "roll: {gradient: -1 deg/g}\n", KCS_ERANGE, &dl);
    /* Distribution and both stiffnesses together; a stiffness on one axle only. */
    parse_fail(VEH "front: {axle_cornering_stiffness: 81234, roll_stiffness: 1350}\n"
                   "rear: {axle_cornering_stiffness: 92345, roll_stiffness: 800}\n"
                   "roll: {stiffness_distribution_front: 60 %}\n",
               KCS_ESCHEMA, &dl);
    parse_fail(VEH "front: {axle_cornering_stiffness: 81234, roll_stiffness: 1350}\n" REAR,
               KCS_ESCHEMA, &dl);
    /* Roll steer needs a roll gradient, given or derivable. */
    parse_fail(VEH "front: {axle_cornering_stiffness: 81234, roll_steer: 4 %}\n" REAR,
               KCS_ESCHEMA, &dl);
    kcs_diag_dispose(&dl);
}

/* ------------------------------------------------------------------------------------------ */
/* 3. Bundled designs and kcs_vehicle_validate. */

/* One bundled design: its path kept, and the unperturbed model passes the model-only
 * validation, which does not modify it; @p ctx notes whether the sedan was seen. */
static void bundled_one(kcs_design *d, const char *path, const char *name, void *ctx)
{
    int *saw_sedan = ctx;
    *saw_sedan |= strcmp(name, "sedan.yaml") == 0;
    CHECK_STR(kcs_design_path(d), path);
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    kcs_vehicle v = *kcs_design_vehicle(d);
    kcst_check_status(kcs_vehicle_validate(kcs_design_vehicle(d), &dl), KCS_OK,
                      dl.count ? &dl.items[0] : NULL, __FILE__, __LINE__, name);
    CHECK(dl.count == 0 && dl.dropped == 0);
    CHECK(memcmp(&v, kcs_design_vehicle(d), sizeof v) == 0);
    kcst_check_status(kcs_vehicle_validate(&v, NULL), KCS_OK, NULL, __FILE__, __LINE__, name);
    kcs_diag_dispose(&dl);
}

static void test_bundled_designs(void)
{
    char dir[1024];
    if (!kcst_source_path(dir, sizeof dir, "designs"))
        return;
    int saw_sedan = 0;
    size_t loaded = kcst_each_design(bundled_one, &saw_sedan);
    kcst_note("%zu bundled designs loaded", loaded);
    CHECK(loaded >= 6);
    CHECK(saw_sedan);
}

typedef void (*corrupt_fn)(kcs_vehicle *v);
static void c_mass0(kcs_vehicle *v) { v->mass_kg = 0.0; }
static void c_mass_neg(kcs_vehicle *v) { v->mass_kg = -1600.0; }
static void c_mass_nan(kcs_vehicle *v) { v->mass_kg = (double)NAN; }
static void c_inertia0(kcs_vehicle *v) { v->yaw_inertia_kgm2 = 0.0; }
static void c_a_neg(kcs_vehicle *v) { v->a_m = -1.05; }
static void c_b0(kcs_vehicle *v) { v->b_m = 0.0; }
static void c_b_nan(kcs_vehicle *v) { v->b_m = (double)NAN; }
static void c_both_stiff(kcs_vehicle *v) { v->front.axle_cornering_stiffness_n_per_rad = 80000.0; }
static void c_no_stiff(kcs_vehicle *v) { v->rear.stiffness_model = KCS_STIFFNESS_AXLE; }
static void c_c1_zero(kcs_vehicle *v) { v->front.cornering_c1_per_rad = 0.0; }
static void c_c1_small(kcs_vehicle *v) { v->front.cornering_c1_per_rad = 0.01 / DEG; }
static void c_c2_huge(kcs_vehicle *v) { v->rear.cornering_c2_per_rad_n = -1.0; }
static void c_cg0(kcs_vehicle *v) { v->cg_height_m = 0.0; }
static void c_track0(kcs_vehicle *v) { v->front.track_m = 0.0; }
static void c_no_camber(kcs_vehicle *v) { v->front.camber_model = KCS_CAMBER_NONE; }
static void c_trail0(kcs_vehicle *v) { v->rear.pneumatic_trail_m = 0.0; }
static void c_one_roll_k(kcs_vehicle *v) { v->rear.roll_stiffness_nm_per_rad = 0.0; }
static void c_dist_and_k(kcs_vehicle *v) { v->roll.stiffness_distribution_front = 0.6; }
static void c_rollover(kcs_vehicle *v)
{
    v->front.roll_stiffness_nm_per_rad = 100.0;
    v->rear.roll_stiffness_nm_per_rad = 100.0;
}
static void c_ratio0(kcs_vehicle *v) { v->steering.ratio = 0.0; }
static void c_curve_n1(kcs_vehicle *v) { v->steering.valve_curve.n = 1; }
static void c_curve_x0(kcs_vehicle *v) { v->steering.valve_curve.x[0] = 0.3; }
static void c_curve_y0(kcs_vehicle *v) { v->steering.valve_curve.y[0] = 1e4; }
static void c_curve_flat_x(kcs_vehicle *v)
{
    v->steering.valve_curve.x[4] = v->steering.valve_curve.x[3];
}
static void c_curve_down_y(kcs_vehicle *v)
{
    v->steering.valve_curve.y[5] = v->steering.valve_curve.y[4] - 1e5;
}
static void c_area0(kcs_vehicle *v) { v->steering.rack_piston_area_m2 = 0.0; }
static void c_gain0(kcs_vehicle *v) { v->steering.rack_gain_m_per_rad = 0.0; }
static void c_tbar0(kcs_vehicle *v) { v->steering.torsion_bar_stiffness_nm_per_rad = 0.0; }
/* Still valid by the rules. */
static void c_grad_wins(kcs_vehicle *v)
{
    c_rollover(v);
    v->roll.gradient_rad_per_mps2 = 3.6 * DEG / G;
}
static void c_front_c2_0_track0(kcs_vehicle *v)
{
    v->front.cornering_c2_per_rad_n = 0.0;
    v->front.track_m = 0.0;
}
static void c_no_curve(kcs_vehicle *v)
{
    v->steering.valve_curve.n = 0;
    v->steering.rack_piston_area_m2 = 0.0;
}
/* Outside the documented ranges, but not checked without a file (reported, not asserted). */
static void c_c2_pos(kcs_vehicle *v) { v->front.cornering_c2_per_rad_n = 1e-6 / DEG; }
static void c_roll_steer3(kcs_vehicle *v) { v->front.roll_steer = 3.0; }
static void c_roll_camber5(kcs_vehicle *v) { v->rear.roll_camber = 5.0; }
static void c_grad_nan(kcs_vehicle *v) { v->roll.gradient_rad_per_mps2 = (double)NAN; }
static void c_lfs_nan(kcs_vehicle *v) { v->front.lateral_force_steer_rad_per_n = (double)NAN; }
static void c_dist_15(kcs_vehicle *v)
{
    v->front.roll_stiffness_nm_per_rad = 0.0;
    v->rear.roll_stiffness_nm_per_rad = 0.0;
    v->roll.gradient_rad_per_mps2 = 3.6 * DEG / G;
    v->roll.stiffness_distribution_front = 1.5;
}

static void test_validate_corruptions(void)
{
    char path[1024];
    if (!kcst_source_path(path, sizeof path, "designs/sedan.yaml"))
        return;
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    kcs_design *d = NULL;
    int rc = kcs_design_load_file(&d, path, &dl);
    CHECK_OK(rc, dl.count ? &dl.items[0] : NULL);
    if (rc != KCS_OK) {
        kcs_diag_dispose(&dl);
        return;
    }
    const kcs_vehicle base = *kcs_design_vehicle(d);
    kcs_design_free(d);
    /* The sedan's shape, which the corruptions below rely on. */
    CHECK(base.front.stiffness_model == KCS_STIFFNESS_COEFF);
    CHECK(base.rear.stiffness_model == KCS_STIFFNESS_COEFF);
    CHECK(base.front.cornering_c2_per_rad_n < 0.0 && base.rear.cornering_c2_per_rad_n < 0.0);
    CHECK(base.front.camber_model != KCS_CAMBER_NONE && base.front.roll_camber != 0.0);
    CHECK(base.rear.aligning_torque_steer_rad_per_nm != 0.0);
    CHECK(base.roll.gradient_rad_per_mps2 < 0.0 && base.roll.stiffness_distribution_front < 0.0);
    CHECK(base.steering.valve_curve.n == 7 && base.steering.torsion_bar_stiffness_nm_per_rad > 0.0);

    static const struct {
        const char *what;
        corrupt_fn fn;
        int want;
    } cases[] = {
        {"mass 0", c_mass0, KCS_ERANGE},
        {"mass negative", c_mass_neg, KCS_ERANGE},
        {"mass NaN", c_mass_nan, KCS_ERANGE},
        {"yaw inertia 0", c_inertia0, KCS_ERANGE},
        {"a negative", c_a_neg, KCS_ERANGE},
        {"b 0", c_b0, KCS_ERANGE},
        {"b NaN", c_b_nan, KCS_ERANGE},
        {"axle and tyre stiffness both", c_both_stiff, KCS_ESCHEMA},
        {"no cornering stiffness", c_no_stiff, KCS_ESCHEMA},
        /* The rule is C(Fz) = c1 Fz + c2 Fz^2 > 0 at the static tyre load (docs: cross-field
         * rules); c1's own range (> 0) is a loader check, so without a file only C(Fz) can
         * catch c1 = 0, and with c2 < 0 C(Fz) is negative. */
        {"c1 0: C(Fz) <= 0", c_c1_zero, KCS_ERANGE},
        {"c1 0.01/deg: C(Fz) <= 0", c_c1_small, KCS_ERANGE},
        {"c2 -1: C(Fz) <= 0", c_c2_huge, KCS_ERANGE},
        {"cg_height 0 with c2", c_cg0, KCS_ESCHEMA},
        {"front track 0 with c2", c_track0, KCS_ESCHEMA},
        {"roll camber without camber stiffness", c_no_camber, KCS_ESCHEMA},
        {"aligning torque steer without trail", c_trail0, KCS_ESCHEMA},
        {"roll stiffness on one axle", c_one_roll_k, KCS_ESCHEMA},
        {"distribution and both stiffnesses", c_dist_and_k, KCS_ESCHEMA},
        {"roll stiffness below m g h1", c_rollover, KCS_ERANGE},
        {"torsion bar without ratio", c_ratio0, KCS_ESCHEMA},
        {"valve curve of 1 point", c_curve_n1, KCS_ERANGE},
        {"valve curve not from 0 N*m", c_curve_x0, KCS_ERANGE},
        {"valve curve not from 0 Pa", c_curve_y0, KCS_ERANGE},
        {"valve torque not increasing", c_curve_flat_x, KCS_ERANGE},
        {"valve pressure decreasing", c_curve_down_y, KCS_ERANGE},
        {"valve curve without piston area", c_area0, KCS_ESCHEMA},
        {"valve curve without c-factor", c_gain0, KCS_ESCHEMA},
        {"valve curve without torsion bar", c_tbar0, KCS_ESCHEMA},
        {"gradient given wins over a rollover", c_grad_wins, KCS_OK},
        {"front c2 0 needs no track", c_front_c2_0_track0, KCS_OK},
        {"no valve curve needs no piston", c_no_curve, KCS_OK},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        kcs_vehicle v = base;
        cases[i].fn(&v);
        kcs_diag_clear(&dl);
        rc = kcs_vehicle_validate(&v, &dl);
        kcst_check_status(rc, cases[i].want, dl.count ? &dl.items[0] : NULL, __FILE__, __LINE__,
                          cases[i].what);
        if (cases[i].want == KCS_OK) {
            kcst_check(dl.count == 0, __FILE__, __LINE__, cases[i].what);
            continue;
        }
        kcst_check(dl.count >= 1 && dl.items[0].code == rc, __FILE__, __LINE__, cases[i].what);
        /* "Findings carry no location." */
        for (size_t k = 0; k < dl.count; k++)
            kcst_check(dl.items[k].where.file == NULL && dl.items[k].where.line == 0, __FILE__,
                       __LINE__, cases[i].what);
        /* Same code without a list. */
        kcst_check_status(kcs_vehicle_validate(&v, NULL), cases[i].want, NULL, __FILE__, __LINE__,
                          cases[i].what);
    }
    static const struct {
        const char *what;
        corrupt_fn fn;
    } unchecked[] = {
        {"front c2 > 0 (range <= 0)", c_c2_pos},
        {"front roll_steer 3 (range -1 to 1)", c_roll_steer3},
        {"rear roll_camber 5 (range -2 to 2)", c_roll_camber5},
        {"roll.gradient NaN (range >= 0)", c_grad_nan},
        {"front lateral_force_steer NaN", c_lfs_nan},
        {"stiffness_distribution_front 1.5 (range 0 to 1)", c_dist_15},
    };
    for (size_t i = 0; i < sizeof unchecked / sizeof unchecked[0]; i++) {
        kcs_vehicle v = base;
        unchecked[i].fn(&v);
        rc = kcs_vehicle_validate(&v, NULL);
        kcst_note("kcs_vehicle_validate does not check per-field ranges other than mass, "
                  "inertia, a, b: %s -> %s",
                  unchecked[i].what, kcs_strerror(rc));
    }
    kcs_diag_dispose(&dl);
}

/* ------------------------------------------------------------------------------------------ */
/* 4. The diagnostics API. */

#define GOOD                                                                                       \
    "vehicle:\n  mass: 1500\n  yaw_inertia: 2400\n  cg_to_front_axle: 1.3\n"                      \
    "  cg_to_rear_axle: 1.4\n" AXLES

static void test_diag_overflow(void)
{
    /* 60 unknown top-level keys and the three required mappings missing: 63 findings. */
    static char yaml[2048];
    size_t n = 0;
    for (int i = 0; i < 60; i++)
        n += (size_t)snprintf(yaml + n, sizeof yaml - n, "k%02d: %d\n", i, i);
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    parse_fail(yaml, KCS_ESCHEMA, &dl);
    CHECK(dl.count == KCS_DIAG_MAX);
    CHECK(dl.dropped == 63 - KCS_DIAG_MAX);
    /* The first 50 found are kept, in file order. */
    for (size_t i = 0; i < dl.count; i++) {
        char key[32];
        snprintf(key, sizeof key, "k%02zu:", i);
        size_t line, col;
        find_loc(yaml, key, 0, &line, &col);
        kcst_check(dl.items[i].where.line == line && dl.items[i].where.column == col, __FILE__,
                   __LINE__, key);
        kcst_check(strstr(dl.items[i].message, "unknown key") != NULL, __FILE__, __LINE__, key);
    }

    /* A duplicate key found once the list is full is dropped with its note: no stored
     * finding gets the note "first given here". */
    n = 0;
    for (int i = 0; i < KCS_DIAG_MAX; i++)
        n += (size_t)snprintf(yaml + n, sizeof yaml - n, "k%02d: %d\n", i, i);
    snprintf(yaml + n, sizeof yaml - n, "%s", GOOD "name: a\nname: b\n");
    parse_fail(yaml, KCS_ESCHEMA, &dl);
    CHECK(dl.count == KCS_DIAG_MAX);
    CHECK(dl.dropped == 1);
    for (size_t i = 0; i < dl.count; i++)
        kcst_check(dl.items[i].note[0] == '\0' || strstr(dl.items[i].message, "duplicate") != NULL,
                   __FILE__, __LINE__, "a note only on a duplicate-key finding");
    for (size_t i = 0; i < dl.count; i++)
        if (dl.items[i].note[0])
            kcst_note("finding %zu '%s' carries note '%s'", i, dl.items[i].message,
                      dl.items[i].note);
    kcs_diag_dispose(&dl);
}

static void test_diag_sorted(void)
{
    /* Found in walk order: the range error at -5 and the unknown key; then the geometry rule
     * (at the 'vehicle' key) and the cross-field rule at roll_camber's value, which sits
     * before -5 on its line. Reported in file order. */
    static const char yaml[] =
        "vehicle:\n"
        "  mass: 1500\n"
        "  yaw_inertia: 2400\n"
        "  cg_to_front_axle: 1.3\n"
        "front: {roll_camber: 50 %, axle_cornering_stiffness: -5}\n"
        "rear:\n"
        "  axle_cornering_stiffness: 92345\n"
        "  bogus: 1\n";
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    parse_fail(yaml, KCS_ESCHEMA, &dl);
    kcst_show_diags(&dl);
    size_t lv, cv, lr, cr, ls, cs, lb, cb;
    find_loc(yaml, "vehicle", 0, &lv, &cv);
    find_loc(yaml, "50 %", 0, &lr, &cr);
    find_loc(yaml, "-5", 0, &ls, &cs);
    find_loc(yaml, "bogus", 0, &lb, &cb);
    /* vehicle: two-of-three; front.roll_camber: needs camber stiffness and a roll gradient;
     * front.axle_cornering_stiffness -5: range; front has no stiffness (it was refused);
     * rear.bogus: unknown. */
    int seen_v = 0, seen_r = 0, seen_s = 0, seen_b = 0;
    for (size_t i = 0; i < dl.count; i++) {
        const kcs_srcloc *w = &dl.items[i].where;
        seen_v |= w->line == lv && w->column == cv && dl.items[i].code == KCS_ESCHEMA;
        seen_r |= w->line == lr && w->column == cr && dl.items[i].code == KCS_ESCHEMA;
        seen_s |= w->line == ls && w->column == cs && dl.items[i].code == KCS_ERANGE;
        seen_b |= w->line == lb && w->column == cb && dl.items[i].code == KCS_ESCHEMA;
    }
    CHECK(seen_v && seen_r && seen_s && seen_b);
    CHECK(dl.count >= 4);
    CHECK(dl.items[0].where.line == lv && dl.items[0].where.column == cv);
    CHECK(dl.items[dl.count - 1].where.line == lb && dl.items[dl.count - 1].where.column == cb);
    CHECK(sorted(&dl));
    kcs_diag_dispose(&dl);
}

static void test_diag_format(void)
{
    /* Unknown key: one finding, no note. */
    static const char unknown[] = GOOD "steering:\n  zzzz: 1\n";
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    parse_fail(unknown, KCS_ESCHEMA, &dl);
    CHECK(dl.count == 1);
    size_t line, col;
    find_loc(unknown, "zzzz", 0, &line, &col);
    char want[512], got[512];
    snprintf(want, sizeof want, "inline.yaml:%zu:%zu: error: unknown key 'zzzz' in 'steering'",
             line, col);
    int len = kcs_error_format(&dl.items[0], got, sizeof got);
    CHECK_STR(got, want);
    CHECK(len == (int)strlen(want));
    /* Truncation: like snprintf. */
    char small[12];
    len = kcs_error_format(&dl.items[0], small, sizeof small);
    CHECK(len == (int)strlen(want));
    CHECK(strlen(small) == sizeof small - 1 && strncmp(small, want, sizeof small - 1) == 0);

    /* Duplicate key: the error at the second key, a note at the first. */
    static const char dup[] = "vehicle:\n  mass: 1500\n  yaw_inertia: 2400\n  mass: 1700\n"
                              "  cg_to_front_axle: 1.3\n  cg_to_rear_axle: 1.4\n" AXLES;
    parse_fail(dup, KCS_ESCHEMA, &dl);
    CHECK(dl.count == 1);
    size_t l1, c1, l2, c2;
    find_loc(dup, "mass", 0, &l1, &c1);
    find_loc(dup, "mass", 1, &l2, &c2);
    snprintf(want, sizeof want,
             "inline.yaml:%zu:%zu: error: duplicate key 'vehicle.mass'\n"
             "inline.yaml:%zu:%zu: note: first given here",
             l2, c2, l1, c1);
    kcs_error_format(&dl.items[0], got, sizeof got);
    CHECK_STR(got, want);
    CHECK(kcst_same_name(dl.items[0].note_where.file, NAME));

    /* A file-level finding without a line: "file: error: ...". */
    kcs_error e;
    memset(&e, 0, sizeof e);
    e.code = KCS_EIO;
    e.where.file = "x.yaml";
    snprintf(e.message, sizeof e.message, "cannot open: gone");
    kcs_error_format(&e, got, sizeof got);
    CHECK_STR(got, "x.yaml: error: cannot open: gone");
    e.where.file = NULL;
    kcs_error_format(&e, got, sizeof got);
    CHECK_STR(got, "error: cannot open: gone");
    kcs_diag_dispose(&dl);
}

static void test_diag_syntax(void)
{
    /* Schema problems before the syntax error are not reported: libyaml stops the load. */
    static const char yaml[] = "vehicle:\n"
                               "  massss: 1500\n"
                               "  bogus: 2\n"
                               "name: \"ab\\qc\"\n"
                               "front: {axle_cornering_stiffness: -1}\n";
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    parse_fail(yaml, KCS_ESYNTAX, &dl);
    CHECK(dl.count == 1 && dl.dropped == 0);
    size_t line, col, ql, qc;
    find_loc(yaml, "\\q", 0, &line, &col);  /* libyaml marks the backslash */
    find_loc(yaml, "\"ab", 0, &ql, &qc);    /* and the quoted scalar's start as context */
    CHECK(dl.items[0].code == KCS_ESYNTAX);
    CHECK(dl.items[0].where.line == line && dl.items[0].where.column == col);
    CHECK(dl.items[0].note_where.line == ql && dl.items[0].note_where.column == qc);
    CHECK(kcst_same_name(dl.items[0].note_where.file, NAME));
    kcst_note("syntax: %s (%s)", dl.items[0].message, dl.items[0].note);

    /* An unclosed flow sequence: one finding, on or after the line of the '['. */
    static const char unclosed[] = GOOD "steering:\n  ratio: [1, 2\n";
    parse_fail(unclosed, KCS_ESYNTAX, &dl);
    find_loc(unclosed, "[1, 2", 0, &line, &col);
    CHECK(dl.count == 1 && dl.items[0].where.line >= line);

    /* NULL diags: the code alone. */
    kcs_design *d = (kcs_design *)(void *)&sentinel;
    CHECK(kcs_design_parse(&d, yaml, strlen(yaml), NAME, NULL) == KCS_ESYNTAX);
    CHECK(d == NULL);
    kcs_diag_dispose(&dl);
}

static void test_diag_io(void)
{
    static const char missing[] = "/nonexistent-kcsteer-dir/missing.yaml";
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    kcs_design *d = (kcs_design *)(void *)&sentinel;
    CHECK(kcs_design_load_file(&d, missing, &dl) == KCS_EIO);
    CHECK(d == NULL);
    CHECK(dl.count == 1);
    if (dl.count != 1) {
        kcs_diag_dispose(&dl);
        return;
    }
    CHECK(dl.items[0].code == KCS_EIO);
    CHECK_STR(dl.items[0].message, "cannot open: No such file or directory");
    CHECK(kcst_same_name(dl.items[0].where.file, missing) && dl.items[0].where.line == 0);
    char got[512];
    kcs_error_format(&dl.items[0], got, sizeof got);
    CHECK_STR(got, "/nonexistent-kcsteer-dir/missing.yaml: error: cannot open: No such file or "
                   "directory");
    d = (kcs_design *)(void *)&sentinel;
    CHECK(kcs_design_load_file(&d, missing, NULL) == KCS_EIO);
    CHECK(d == NULL);
    kcs_diag_dispose(&dl);
}

static void test_diag_null_and_names(void)
{
    /* NULL diags, success and failure. */
    kcs_design *d = NULL;
    CHECK_OK(kcs_design_parse(&d, GOOD, strlen(GOOD), NAME, NULL), NULL);
    CHECK(d != NULL);
    kcs_design_free(d);
    static const char bad[] = GOOD "steering: {ratio: -2}\n";
    d = (kcs_design *)(void *)&sentinel;
    CHECK(kcs_design_parse(&d, bad, strlen(bad), NAME, NULL) == KCS_ERANGE);
    CHECK(d == NULL);
    d = (kcs_design *)(void *)&sentinel;
    CHECK(kcs_design_parse(&d, GOOD, strlen(GOOD), NULL, NULL) == KCS_OK);
    CHECK(d != NULL && d != (kcs_design *)(void *)&sentinel);
    if (d && d != (kcs_design *)(void *)&sentinel)
        kcs_design_free(d);
    kcs_design_free(NULL);

    /* The findings point at the caller's name, not the design's freed copy, after every kind
     * of failure: schema, range, cross-field, syntax, empty, two documents. */
    static const char *const failures[] = {
        GOOD "steering: {zzzz: 1}\n",
        GOOD "steering: {ratio: -2}\n",
        GOOD "steering: {torsion_bar_stiffness: 1.5}\n",
        GOOD "name: \"a\\qb\"\n",
        "",
        "# only a comment\n",
        GOOD "---\nvehicle: {}\n",
        "- a list\n",
    };
    for (size_t i = 0; i < sizeof failures / sizeof failures[0]; i++) {
        char *name = strdup("heap-name.yaml");
        CHECK(name != NULL);
        if (!name)
            return;
        kcs_diag_list dl;
        kcs_diag_init(&dl);
        d = (kcs_design *)(void *)&sentinel;
        int rc = kcs_design_parse(&d, failures[i], strlen(failures[i]), name, &dl);
        CHECK(rc != KCS_OK);
        CHECK(d == NULL);
        CHECK(dl.count >= 1);
        for (size_t k = 0; k < dl.count; k++) {
            const kcs_error *e = &dl.items[k];
            kcst_check(kcst_same_name(e->where.file, name), __FILE__, __LINE__, failures[i]);
            kcst_check(!e->note[0] || kcst_same_name(e->note_where.file, name), __FILE__, __LINE__, failures[i]);
            /* Readable (ASan would catch a freed copy here). */
            if (e->where.file)
                CHECK_STR(e->where.file, "heap-name.yaml");
        }
        free(name);
        kcs_diag_dispose(&dl);
    }
}

static void test_diag_accumulate(void)
{
    /* A list that already holds findings: a good design still loads and adds nothing. */
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    parse_fail(GOOD "steering: {zzzz: 1}\n", KCS_ESCHEMA, &dl);
    size_t before = dl.count;
    kcs_design *d = NULL;
    CHECK_OK(kcs_design_parse(&d, GOOD, strlen(GOOD), NAME, &dl), NULL);
    CHECK(d != NULL);
    kcs_design_free(d);
    CHECK(dl.count == before);

    /* A second bad design: its code is returned, not the earlier finding's. */
    d = NULL;
    CHECK(kcs_design_parse(&d, GOOD "steering: {ratio: -2}\n",
                           strlen(GOOD "steering: {ratio: -2}\n"), NAME, &dl) == KCS_ERANGE);
    CHECK(d == NULL);
    CHECK(dl.count == before + 1);
    CHECK(dl.items[before].code == KCS_ERANGE);

    /* A full list (50 stored, some dropped): a good design still loads. */
    static char yaml[2048];
    size_t n = 0;
    for (int i = 0; i < 60; i++)
        n += (size_t)snprintf(yaml + n, sizeof yaml - n, "k%02d: %d\n", i, i);
    parse_fail(yaml, KCS_ESCHEMA, &dl);
    CHECK(dl.count == KCS_DIAG_MAX && dl.dropped > 0);
    d = NULL;
    int rc = kcs_design_parse(&d, GOOD, strlen(GOOD), NAME, &dl);
    CHECK_OK(rc, NULL);
    CHECK(d != NULL);
    kcs_design_free(d);

    /* A full list: a bad design returns its own first code (range), not items[0]'s. */
    kcs_diag_list full;
    kcs_diag_init(&full);
    for (int i = 0; i < KCS_DIAG_MAX; i++) {
        d = NULL;
        kcs_design_load_file(&d, "/nonexistent-kcsteer-dir/missing.yaml", &full);
    }
    CHECK(full.count == KCS_DIAG_MAX && full.items[0].code == KCS_EIO);
    d = NULL;
    rc = kcs_design_parse(&d, GOOD "steering: {ratio: -2}\n",
                          strlen(GOOD "steering: {ratio: -2}\n"), NAME, &full);
    CHECK_STATUS(rc, KCS_ERANGE, NULL);
    CHECK(d == NULL);
    /* And kcs_vehicle_validate into the full list: the vehicle's own first code. */
    kcs_vehicle v;
    memset(&v, 0, sizeof v);
    v.roll.gradient_rad_per_mps2 = -1.0;
    v.roll.stiffness_distribution_front = -1.0;
    v.yaw_inertia_kgm2 = 2400.0;
    v.a_m = 1.3;
    v.b_m = 1.4;
    v.front.axle_cornering_stiffness_n_per_rad = 81234.0;
    v.rear.axle_cornering_stiffness_n_per_rad = 92345.0;
    CHECK_STATUS(kcs_vehicle_validate(&v, NULL), KCS_ERANGE, NULL); /* mass 0 */
    CHECK_STATUS(kcs_vehicle_validate(&v, &full), KCS_ERANGE, NULL);
    v.mass_kg = 1500.0;
    CHECK_OK(kcs_vehicle_validate(&v, &full), NULL);
    kcs_diag_dispose(&dl);
    kcs_diag_dispose(&full);
}

/* ------------------------------------------------------------------------------------------ */
/* 5. The schema table against docs/design-format.md. */

static char *read_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *buf;
    size_t len;
    int rc = kcs_fileio__read_all(&buf, &len, f, SIZE_MAX - 1);
    fclose(f);
    if (rc != KCS_OK)
        return NULL;
    char *text = realloc(buf, len + 1); /* NUL-terminated */
    if (!text) {
        free(buf);
        return NULL;
    }
    text[len] = '\0';
    return text;
}

static int is_numeric(const char *type)
{
    return strcmp(type, "number") == 0 || strcmp(type, "number or mapping") == 0 ||
           strcmp(type, "list of numbers") == 0;
}

/* The nonlinear/steering part of the format: K&C tables, springs and bars, the Magic
 * Formula, the valve curve by angle, the speed family, the steering extras. */
static void test_nonlinear_format(void)
{
    static const char yaml[] =
        "vehicle: {mass: 1500 kg, yaw_inertia: 2500 kg*m^2, cg_to_front_axle: 1.1 m,\n"
        "          wheelbase: 2.7 m, cg_height: 0.55 m}\n"
        "front:\n"
        "  track: 1.55 m\n"
        "  spring_rate: 31 N/mm\n"
        "  spring_motion_ratio: 0.93\n"
        "  anti_roll_bar: {diameter: 21 mm, length: 780 mm, lever_arm: 175 mm}\n"
        "  tyre:\n"
        "    cornering_stiffness: 1200 N/deg\n"
        "    parking_torque: 240 N*m\n"
        "    magic_formula: {peak_friction: 1.02, nominal_load: 4.4 kN}\n"
        "  roll_steer: {roll: [0, 2, 4], steer: [0, 0.09, 0.2]}\n"
        "  lateral_force_steer: {force: [0, 2 kN, 4 kN], steer: [0, 3 mrad, 6.5 mrad]}\n"
        "rear:\n"
        "  track: 1.54 m\n"
        "  spring_rate: 26 N/mm\n"
        "  anti_roll_bar: {diameter: 19 mm, inner_diameter: 13 mm, length: 0.9 m, lever_arm: 200 mm,\n"
        "                  motion_ratio: 0.8, shear_modulus: 80 GPa}\n"
        "  tyre: {cornering_stiffness: 1100 N/deg}\n"
        "steering:\n"
        "  steering_arm: 120 mm\n"
        "  rack_c_factor: 50 mm/rev\n"
        "  torsion_bar_stiffness: 1.6 N*m/deg\n"
        "  rack_piston_area: 8 cm^2\n"
        "  kingpin_inclination: 12.5 deg\n"
        "  kingpin_offset: 14 mm\n"
        "  column_stiffness: 55 N*m/deg\n"
        "  gear_stiffness: 140 N*m/deg\n"
        "  column_friction: 0.35 N*m\n"
        "  rack_friction: 120 N\n"
        "  relief_pressure: 95 bar\n"
        "  lock: 37 deg\n"
        "  valve_curves:\n"
        "    - {speed: 0, angle: [0, 1, 2, 3], pressure: [0, 0.2, 2, 8]}\n"
        "    - {speed: 90 km/h, torque: [0, 2, 4], pressure: [0, 0.4, 4]}\n";
    kcs_design *d = parse_ok(yaml);
    if (!d)
        return;
    const kcs_vehicle *v = kcs_design_vehicle(d);
    const double deg = PI / 180.0;
    CHECK_REL(v->front.spring_rate_n_per_m, 31000.0, 1e-15);
    CHECK_REL(v->front.spring_motion_ratio, 0.93, 1e-15);
    CHECK_REL(v->rear.spring_motion_ratio, 1.0, 0.0); /* default */
    CHECK_REL(v->front.anti_roll_bar.diameter_m, 0.021, 1e-15);
    CHECK_REL(v->front.anti_roll_bar.motion_ratio, 1.0, 0.0);         /* default */
    CHECK_REL(v->front.anti_roll_bar.shear_modulus_pa, 79.3e9, 1e-15); /* default steel */
    CHECK_REL(v->rear.anti_roll_bar.inner_diameter_m, 0.013, 1e-15);
    CHECK_REL(v->rear.anti_roll_bar.shear_modulus_pa, 80e9, 1e-15);
    CHECK(v->front.magic_formula.enabled && !v->rear.magic_formula.enabled);
    CHECK_REL(v->front.magic_formula.nominal_load_n, 4400.0, 1e-15);
    CHECK_REL(v->front.magic_formula.shape, 1.3, 0.0); /* default */
    CHECK_REL(v->front.parking_torque_nm, 240.0, 0.0);
    /* Tables in SI: roll and steer in rad, force in N. */
    const kcs_curve *rs = &v->front.roll_steer_table;
    CHECK(rs->n == 3);
    CHECK_REL(rs->x[1], 2.0 * deg, 1e-15);
    CHECK_REL(rs->y[2], 0.2 * deg, 1e-15);
    double slope;
    CHECK_REL(kcs_curve_eval(rs, 2.0 * deg, &slope), 0.09 * deg, 1e-12); /* prepared */
    const kcs_curve *lf = &v->front.lateral_force_steer_table;
    CHECK(lf->n == 3);
    CHECK_REL(lf->x[2], 4000.0, 1e-15);
    CHECK_REL(lf->y[1], 0.003, 1e-15);
    /* Steering: angle -> torque through the torsion bar; family speeds in m/s. */
    const kcs_steering *s = &v->steering;
    CHECK(s->valve_family_n == 2 && s->valve_curve.n == 0);
    CHECK_REL(s->valve_family[0].x[3], 3.0 * deg * (1.6 / deg), 1e-12); /* 3 deg * 1.6 N*m/deg */
    CHECK_REL(s->valve_family[0].y[3], 8e6, 1e-15);
    CHECK_REL(s->valve_family_speed_mps[1], 25.0, 1e-15);
    CHECK_REL(s->valve_family[1].x[2], 4.0, 1e-15);
    CHECK_REL(s->relief_pressure_pa, 9.5e6, 1e-15);
    CHECK_REL(s->rack_piston_area_m2, 8e-4, 1e-15);
    CHECK_REL(s->rack_gain_m_per_rad, 0.05 / (2.0 * PI), 1e-15);
    CHECK_REL(s->steering_arm_m, 0.12, 1e-15);
    CHECK_REL(s->kingpin_inclination_rad, 12.5 * deg, 1e-15);
    CHECK_REL(s->kingpin_offset_m, 0.014, 1e-15);
    CHECK_REL(s->column_stiffness_nm_per_rad, 55.0 / deg, 1e-15);
    CHECK_REL(s->gear_stiffness_nm_per_rad, 140.0 / deg, 1e-15);
    CHECK_REL(s->column_friction_nm, 0.35, 0.0);
    CHECK_REL(s->rack_friction_n, 120.0, 0.0);
    CHECK_REL(s->lock_rad, 37.0 * deg, 1e-15);
    CHECK(s->ratio == 0.0); /* derived, not stored: arm / gain */
    kcs_design_free(d);
}

static void test_schema_table(void)
{
    size_t n = kcs_design_field_count();
    kcst_note("%zu design fields", n);
    CHECK(n > 40);
    kcs_field_info fi;
    CHECK(kcs_design_field(&fi, n) == KCS_EINVAL);

    char path[1024];
    char *doc = NULL;
    if (kcst_source_path(path, sizeof path, "docs/design-format.md")) {
        doc = read_file(path);
        CHECK(doc != NULL);
    }
    const char *table = doc ? strstr(doc, "## Key reference") : NULL;
    CHECK(!doc || table != NULL);
    for (size_t i = 0; i < n; i++) {
        CHECK_OK(kcs_design_field(&fi, i), NULL);
        CHECK(fi.path && fi.type && fi.default_unit && fi.si_unit && fi.range &&
              fi.default_value && fi.doc);
        if (table) {
            /* A row "| `path` | unit | si |" of the generated table. */
            char row[256];
            snprintf(row, sizeof row, "\n| `%s` |", fi.path);
            kcst_check(strstr(table, row) != NULL, __FILE__, __LINE__, fi.path);
            if (is_numeric(fi.type)) {
                snprintf(row, sizeof row, "\n| `%s` | %s | %s |", fi.path,
                         fi.default_unit[0] ? fi.default_unit : "1 (dimensionless)", fi.si_unit);
                kcst_check(strstr(table, row) != NULL, __FILE__, __LINE__, fi.path);
            }
        }
        if (!is_numeric(fi.type))
            continue;
        /* The default unit parses and has the dimension of the SI unit ("" = 1). */
        kcs_unit du = {1.0, {0, 0, 0, 0}}, su = {1.0, {0, 0, 0, 0}};
        kcs_error e;
        if (fi.default_unit[0])
            kcst_check_status(kcs_unit_parse(&du, fi.default_unit, strlen(fi.default_unit), NULL,
                                             &e),
                              KCS_OK, &e, __FILE__, __LINE__, fi.path);
        kcst_check_status(kcs_unit_parse(&su, fi.si_unit, strlen(fi.si_unit), NULL, &e), KCS_OK,
                          &e, __FILE__, __LINE__, fi.path);
        kcst_check(kcs_dim_equal(du.dim, su.dim), __FILE__, __LINE__, fi.path);
        /* The SI spelling is SI: scale 1. */
        kcst_check_rel(su.scale, 1.0, EPS, __FILE__, __LINE__, fi.si_unit);
    }
    free(doc);
}

/* Analysis errors name keys; the design turns them into the value's location in the file. */
static void test_locate_error(void)
{
    static const char yaml[] = "name: x\n"
                               "vehicle:\n"
                               "  mass: 1000 kg\n"
                               "  yaw_inertia: 1500 kg*m^2\n"
                               "  cg_to_front_axle: 1.15 m\n"
                               "  cg_to_rear_axle: 1.35 m\n"
                               "front:\n"
                               "  axle_cornering_stiffness: 53 kN/rad\n"
                               "rear:\n"
                               "  axle_cornering_stiffness: 53 kN/rad\n"
                               "  lateral_force_steer: -3 deg/kN\n";
    kcs_design *d = parse_ok_at(yaml, __FILE__, __LINE__);
    if (!d)
        return;
    kcs_budget b;
    kcs_error e;
    CHECK(kcs_budget_compute(&b, kcs_design_vehicle(d), 0.0, &e) == KCS_ERANGE);
    CHECK_STR(e.key[0], "rear.lateral_force_steer");
    CHECK_STR(e.key[1], "rear.axle_cornering_stiffness");
    kcs_design_locate_error(d, &e);
    /* Line 11 "  lateral_force_steer: -3 deg/kN": the value starts at column 24. */
    CHECK(e.where.line == 11 && e.where.column == 24);
    CHECK(e.where.file != NULL && strcmp(e.where.file, kcs_design_path(d)) == 0);
    CHECK_STR(e.note, "rear.axle_cornering_stiffness is here");
    CHECK(e.note_where.line == 10 && e.note_where.column == 29);
    /* A key left to its default points at the nearest mapping given: 'rear' (line 9). */
    kcs_error f;
    memset(&f, 0, sizeof f);
    snprintf(f.key[0], sizeof f.key[0], "rear.roll_steer");
    kcs_design_locate_error(d, &f);
    CHECK(f.where.line == 9 && f.where.column == 1);
    CHECK(f.note[0] == '\0');
    /* Anything that is not a schema path names no place, only the file. */
    memset(&f, 'x', sizeof f);
    f.where.line = 0;
    f.note[0] = '\0';
    kcs_design_locate_error(d, &f);
    CHECK(f.where.line == 0 && f.where.file == kcs_design_path(d));
    kcs_design_free(d);
}

/* A finding keeps its own copy of the file name: the caller's buffer and the failed design
 * are gone by the time it is printed. The old list borrowed the caller's name. */
static void test_diag_owns_names(void)
{
    static const char dup[] = "vehicle:\n  mass: 1500\n  yaw_inertia: 2400\n  mass: 1700\n"
                              "  cg_to_front_axle: 1.3\n  cg_to_rear_axle: 1.4\n" AXLES;
    char *name = strdup("owned-name.yaml");
    CHECK(name != NULL);
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    kcs_design *d = NULL;
    CHECK(kcs_design_parse(&d, dup, strlen(dup), name, &dl) == KCS_ESCHEMA);
    memset(name, 'x', strlen(name));
    free(name);
    CHECK(d == NULL && dl.count == 1);
    if (dl.count == 1) {
        CHECK_STR(dl.items[0].where.file, "owned-name.yaml");
        CHECK_STR(dl.items[0].note_where.file, "owned-name.yaml");
    }
    kcs_diag_dispose(&dl);
    CHECK(dl.count == 0 && dl.items == NULL);
}

int main(void)
{
    static const kcst_case cases[] = {
        {"units: SI, engineering and bare spellings load the same model", test_units},
        {"units: more spellings and wrong dimensions", test_unit_spellings},
        {"alternatives: two of a, b, wheelbase; all three within 0.5 mm", test_geometry},
        {"alternatives: cornering stiffness value, coefficient, {c1, c2}",
         test_cornering_stiffness},
        {"alternatives: camber stiffness value or coefficient", test_camber_stiffness},
        {"valve curve in SI, prepared slopes, evaluation at the knots", test_valve_curve},
        {"kc_includes_steering_compliance true/false/yes/no", test_kc_bool},
        {"roll gradient given or derived; distribution as % or fraction", test_roll},
        {"every bundled design loads and validates", test_bundled_designs},
        {"kcs_vehicle_validate: single-field corruptions of the sedan",
         test_validate_corruptions},
        {"diagnostics: more than KCS_DIAG_MAX findings", test_diag_overflow},
        {"diagnostics: sorted by line and column", test_diag_sorted},
        {"diagnostics: kcs_error_format, note for a duplicate key", test_diag_format},
        {"diagnostics: a syntax error is the only finding", test_diag_syntax},
        {"diagnostics: missing file", test_diag_io},
        {"analysis errors located at the keys they name", test_locate_error},
        {"diagnostics: NULL lists, *out on failure, file names", test_diag_null_and_names},
        {"diagnostics: a list reused across loads", test_diag_accumulate},
        {"diagnostics: findings own their file names", test_diag_owns_names},
        {"schema table: count, docs table, units", test_schema_table},
        {"nonlinear format: tables, springs and bars, magic formula, valve family",
         test_nonlinear_format},
        {NULL, NULL},
    };
    return kcst_run(cases);
}
