/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the plausibility warnings (src/design/design_plausible.c): the table against the
 * schema (every key exists, units of the key's dimension, lo < hi, a source for each), the
 * inclusive bounds after unit conversion, the forms that are and are not checked, the
 * exact message and its location, and that the design is left as it was.
 *
 * The YAML is written inline; expected values are hand conversions (1 kN = 1000 N,
 * 1 t = 1000 kg, 1 % = 0.01) and expected columns are counted from the inline text.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <kcsteer/kcsteer.h>

#include "kcstest.h"

static const char NAME[] = "inline.yaml";

static const char BASE[] =
    "vehicle: {mass: 1600 kg, yaw_inertia: 2650 kg*m^2, cg_to_front_axle: 1.05 m, wheelbase: 2.775 m}\n"
    "front: {axle_cornering_stiffness: 120 kN/rad}\n"
    "rear: {axle_cornering_stiffness: 110 kN/rad}\n";

/* Load BASE plus @p extra; the warnings go to @p w (initialised, cleared here). NULL when
 * the design does not load. */
static kcs_design *load(const char *extra, kcs_diag_list *w)
{
    static char buf[4096];
    snprintf(buf, sizeof buf, "%s%s", BASE, extra);
    kcs_design *d = PARSE_DESIGN(buf, NAME);
    if (!d)
        return NULL;
    kcs_diag_clear(w);
    kcs_design_warnings(w, d);
    return d;
}

/* 1-based line and column of @p needle in @p text. */
static void find_loc(const char *text, const char *needle, size_t *line, size_t *col)
{
    const char *at = strstr(text, needle), *bol = text;
    *line = 1;
    for (const char *p = text; at && p < at; p++)
        if (*p == '\n') {
            (*line)++;
            bol = p + 1;
        }
    *col = at ? (size_t)(at - bol) + 1 : 0;
}

static int field_unit(const char *path, char *unit, size_t size)
{
    kcs_field_info fi;
    for (size_t i = 0; i < kcs_design_field_count(); i++) {
        kcs_design_field(&fi, i);
        if (strcmp(fi.path, path) == 0) {
            snprintf(unit, size, "%s", fi.default_unit);
            return 1;
        }
    }
    return 0;
}

static void test_table(void)
{
    size_t n = kcs_design_plausible_count();
    CHECK(n >= 30);
    kcs_plausible_info p;
    for (size_t i = 0; i < n; i++) {
        CHECK_OK(kcs_design_plausible_range(&p, i), NULL);
        char path[128], unit[64];
        snprintf(path, sizeof path, "%s%s", p.per_axle ? "front." : "", p.key);
        int known = field_unit(path, unit, sizeof unit);
        if (!known)
            kcst_note("no schema key '%s'", path);
        CHECK(known);
        CHECK(p.lo < p.hi);
        CHECK(p.source[0] != '\0' && p.typical[0] != '\0');
        /* The unit has the key's dimension; a value per N of load is per angle. */
        const char *want = strcmp(p.form, "per N of load") == 0 ? "1/rad" : unit;
        kcs_unit a, b;
        int ok = (p.unit[0] ? kcs_unit_parse(&a, p.unit, strlen(p.unit), NULL, NULL) == KCS_OK : 1) &&
                 (want[0] ? kcs_unit_parse(&b, want, strlen(want), NULL, NULL) == KCS_OK : 1);
        if (ok && p.unit[0] && want[0])
            ok = kcs_dim_equal(a.dim, b.dim);
        else if (ok)
            ok = !p.unit[0] == !want[0] || strcmp(p.unit, "%") == 0;
        if (!ok)
            kcst_note("'%s': unit '%s' is not of the dimension of '%s'", path, p.unit, want);
        CHECK(ok);
    }
    CHECK(kcs_design_plausible_range(&p, n) == KCS_EINVAL);
}

static void test_bounds_inclusive(void)
{
    kcs_diag_list w;
    kcs_diag_init(&w);
    /* 2 kN = 2000 N: the upper end itself is plausible. */
    kcs_design *d = load("steering: {rack_friction: 2 kN}\n", &w);
    CHECK(d && w.count == 0);
    kcs_design_free(d);
    /* 2000.5 N is not; the warning is at the value. */
    d = load("steering: {rack_friction: 2000.5 N}\n", &w);
    CHECK(d && w.count == 1);
    size_t line, col;
    char text[1024];
    snprintf(text, sizeof text, "%ssteering: {rack_friction: 2000.5 N}\n", BASE);
    find_loc(text, "2000.5 N", &line, &col);
    if (d && w.count == 1) {
        CHECK_STR(w.items[0].message, "steering.rack_friction: 2000.5 N is outside the range seen on "
                                      "production vehicles (0..2000 N)");
        CHECK(w.items[0].where.line == line && w.items[0].where.column == col);
        CHECK(w.items[0].where.file != NULL && strcmp(w.items[0].where.file, NAME) == 0);
        char buf[512];
        kcs_warning_format(&w.items[0], buf, sizeof buf);
        char want[512];
        snprintf(want, sizeof want, "inline.yaml:%zu:%zu: warning: steering.rack_friction: 2000.5 N "
                 "is outside the range seen on production vehicles (0..2000 N)", line, col);
        CHECK_STR(buf, want);
    }
    kcs_diag_dispose(&w);
    kcs_design_free(d);
}

static void test_units_converted(void)
{
    kcs_diag_list w;
    kcs_design *d = NULL;
    /* 4.5 t = 4500 kg, the end of the mass range; a fraction 0.3 is 30 %, the end of the
     * roll-steer range, and -0.31 is -31 %, outside it. */
    static const char txt[] =
        "vehicle: {mass: 4.5 t, yaw_inertia: 2650 kg*m^2, cg_to_front_axle: 1.05 m, wheelbase: 2.775 m}\n"
        "front: {axle_cornering_stiffness: 120 kN/rad, roll_steer: 0.3}\n"
        "rear: {axle_cornering_stiffness: 110 kN/rad, roll_steer: -0.31}\n"
        "roll: {gradient: 3.6 deg/g}\n";
    d = PARSE_DESIGN(txt, NAME);
    kcs_diag_init(&w);
    CHECK(d && kcs_design_warnings(&w, d) == 1);
    if (w.count == 1) {
        CHECK_STR(w.items[0].message, "rear.roll_steer: -31 % is outside the range seen on "
                                      "production vehicles (-30..30 %)");
        size_t line, col;
        find_loc(txt, "-0.31", &line, &col);
        CHECK(w.items[0].where.line == line && w.items[0].where.column == col);
    }
    kcs_diag_dispose(&w);
    kcs_design_free(d);
}

static void test_forms(void)
{
    kcs_diag_list w;
    kcs_design *d = NULL;
    /* A K&C table is not checked (only the gradient form is): 10 deg of steer per deg of
     * roll would be 1000 % as a gradient. */
    static const char txt[] =
        "vehicle: {mass: 1600 kg, yaw_inertia: 2650 kg*m^2, cg_to_front_axle: 1.05 m, wheelbase: 2.775 m}\n"
        "front:\n"
        "  axle_cornering_stiffness: 120 kN/rad\n"
        "  roll_steer: {roll: [0, 1], steer: [0, 10]}\n"
        "rear: {axle_cornering_stiffness: 110 kN/rad}\n"
        "roll: {gradient: 3.6 deg/g}\n"
        "steering:\n"
        "  ratio: 15\n"
        "  torsion_bar_stiffness: 1.5 N*m/deg\n"
        "  rack_c_factor: 48 mm/rev\n"
        "  rack_piston_area: 804 mm^2\n"
        "  valve_curve: {torque: [0, 3, 6], pressure: [0, 16.5, 16.5]}\n";
    d = PARSE_DESIGN(txt, NAME);
    kcs_diag_init(&w);
    kcs_vehicle before;
    if (d)
        before = *kcs_design_vehicle(d);
    /* The valve curve's highest point, 16.5 MPa, once; the table is silent. */
    CHECK(d && kcs_design_warnings(&w, d) == 1);
    if (w.count == 1)
        CHECK_STR(w.items[0].message, "steering.valve_curve.pressure: 16.5 MPa is outside the range "
                                      "seen on production vehicles (0..16 MPa)");
    /* Nothing in the model changed. */
    CHECK(d && memcmp(&before, kcs_design_vehicle(d), sizeof before) == 0);
    kcs_diag_dispose(&w);
    kcs_design_free(d);
}

/* A bundled design gives no warning. */
static void no_warning(kcs_design *d, const char *path, const char *name, void *ctx)
{
    (void)name, (void)ctx;
    kcs_diag_list w;
    kcs_diag_init(&w);
    size_t n = kcs_design_warnings(&w, d);
    if (n)
        kcst_note("%s: %s", path, w.items[0].message);
    CHECK(n == 0);
    kcs_diag_dispose(&w);
}

static void test_bundled_designs(void)
{
    static const char *const names[] = {"designs/sedan.yaml", "designs/sedan-nonlinear.yaml",
                                        "designs/buick-1949.yaml", "designs/ferrari-monza.yaml",
                                        "designs/arbitrary-understeer.yaml"};
    KCST_EACH_LISTED(names, no_warning, NULL);
}

static const kcst_case cases[] = {
    {"every range names a schema key, a unit of its dimension, a source", test_table},
    {"the ends of a range are plausible; the message and its location", test_bounds_inclusive},
    {"values are compared in the range's unit (fractions as %)", test_units_converted},
    {"tables are not checked, a valve curve at its highest point; the model is unchanged", test_forms},
    {"the bundled designs give no warning", test_bundled_designs},
    {NULL, NULL},
};

int main(void)
{
    return kcst_run(cases);
}
