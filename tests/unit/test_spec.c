/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the target-spec loader (src/study/spec_yaml.c): the bundled specs, free
 * parameters and targets against hand conversions, design path resolution, and every
 * diagnostic rule (each also has a tests/data/bad-spec/ file with its exact stderr).
 *
 * Hand conversions: deg = pi/180 rad, g = 9.80665 m/s^2, km/h = 1/3.6 m/s, % = 0.01.
 * Targets are kept in the metric's own unit (deg/g, m/s, N*m/g), parameters in SI.
 */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/kcsteer.h>

#include "kcstest.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define G 9.80665
#define KMH (1.0 / 3.6)
#define EPS 1e-12

/* The findings of the last parse or load, shared by the helpers; cleared before each use
 * (kcs_diag_clear keeps its storage), disposed once in main(). */
static kcs_diag_list dl;

static const kcs_spec_param *param(const kcs_spec *s, const char *path)
{
    for (size_t i = 0; i < s->n_free; i++)
        if (strcmp(s->free[i].path, path) == 0)
            return &s->free[i];
    return NULL;
}

/* Parse @p yaml as "<root>/tests/unit/inline.yaml" (so ../../designs/sedan.yaml is the
 * sedan) and return the status; the findings are in dl. */
static char inline_name[4096];
static int parse(kcs_spec **out, const char *yaml)
{
    kcs_diag_clear(&dl);
    return kcs_spec_parse(out, yaml, strlen(yaml), inline_name, &dl);
}

/* The spec head with the sedan as base design. */
#define HEAD "name: t\ndesign: ../../designs/sedan.yaml\n"
#define FREE1 "free:\n  front.roll_steer: {min: 0 %, max: 8 %}\n"
#define TGT1 "targets:\n  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1}\n"

/* Exactly one finding, with @p code, containing @p text, at @p line:@p col. */
static void expect_one(const char *yaml, int code, const char *text, size_t line, size_t col)
{
    kcs_spec *s = (kcs_spec *)1;
    int rc = parse(&s, yaml);
    CHECK(rc == code);
    CHECK(s == NULL);
    CHECK(dl.count == 1);
    if (dl.count >= 1) {
        CHECK(dl.items[0].code == code);
        CHECK(strstr(dl.items[0].message, text) != NULL);
        CHECK(dl.items[0].where.line == line);
        CHECK(dl.items[0].where.column == col);
        CHECK(kcst_same_name(dl.items[0].where.file, inline_name));
    }
    if (dl.count != 1 || !strstr(dl.items[0].message, text) || dl.items[0].where.line != line ||
        dl.items[0].where.column != col) {
        kcst_note("expected '%s' at %zu:%zu", text, line, col);
        kcst_show_diags(&dl);
    }
    kcs_spec_free(s);
}

/* ------------------------------------------------------------------------------------------ */

static void test_bundled(void)
{
    char path[4096];
    if (!kcst_source_path(path, sizeof path, "specs/sedan-targets.yaml"))
        return;
    kcs_spec *s = NULL;
    kcs_diag_clear(&dl);
    CHECK_OK(kcs_spec_load_file(&s, path, &dl), dl.count ? &dl.items[0] : NULL);
    kcst_show_diags(&dl);
    if (!s)
        return;
    CHECK(s->n_free >= 8);
    CHECK(s->n_targets >= 4);
    CHECK(s->base != NULL);
    CHECK(s->objective == KCS_SPEC_LEAST_CHANGE);
    CHECK_STR(s->name, "Sedan understeer and on-centre targets");
    /* The design path is resolved against specs/ and "specs/.." folded. */
    char want[4096];
    kcst_source_path(want, sizeof want, "designs/sedan.yaml");
    CHECK_STR(s->design_path, want);
    CHECK_STR(kcs_design_path(s->base), want);

    const kcs_spec_param *p = param(s, "front.roll_steer");
    CHECK(p != NULL);
    if (p) {
        CHECK_ABS(p->lower, 0.0, EPS);
        CHECK_REL(p->upper, 0.08, EPS);
        CHECK_REL(p->base, 0.04, EPS); /* the sedan's 4 % */
        CHECK(p->where.line > 0 && p->where.column == 3);
    }
    p = param(s, "steering.torsion_bar_stiffness");
    CHECK(p != NULL);
    if (p) {
        CHECK_REL(p->lower, 1.0 / DEG, 1e-12); /* 1.0 N*m/deg = 57.2958 N*m/rad */
        CHECK_REL(p->upper, 2.5 / DEG, 1e-12);
        CHECK_REL(p->base, 1.5 / DEG, 1e-12);
    }
    p = param(s, "front.aligning_torque_steer");
    CHECK(p != NULL);
    if (p) {
        CHECK_REL(p->lower, 0.1 * DEG / 100.0, 1e-12); /* deg/100Nm -> rad/(N*m) */
        CHECK_REL(p->upper, 0.5 * DEG / 100.0, 1e-12);
    }
    p = param(s, "rear.lateral_force_steer");
    if (p) {
        CHECK_REL(p->lower, -0.05 * DEG / 1000.0, 1e-12); /* deg/kN -> rad/N */
        CHECK_REL(p->base, -0.025 * DEG / 1000.0, 1e-12);
    }
    p = param(s, "front.roll_stiffness");
    if (p)
        CHECK_REL(p->upper, 1800.0 / DEG, 1e-12);

    const kcs_spec_target *t = &s->targets[0];
    CHECK_STR(t->name, "K_deg_per_g");
    CHECK(t->has_value);
    CHECK_REL(t->value, 3.0, EPS);
    CHECK_REL(t->tolerance, 0.1, EPS);
    CHECK_REL(t->min, 2.9, 1e-12);
    CHECK_REL(t->max, 3.1, 1e-12);
    CHECK_ABS(t->args.ay_mps2, 0.0, EPS);
    CHECK_REL(t->weight, 1.0, EPS);
    t = &s->targets[1];
    CHECK_STR(t->name, "characteristic_speed_mps");
    CHECK(!t->has_value);
    CHECK_REL(t->min, 70.0 / 3.6, 1e-12); /* km/h -> the metric's m/s */
    CHECK_REL(t->max, 95.0 / 3.6, 1e-12);
    CHECK_STR(t->unit, "km/h");
    CHECK_REL(t->unit_scale, 1.0 / 3.6, 1e-12);
    CHECK_STR(t->conditions, "0 g, 100 km/h");
    t = &s->targets[2];
    CHECK_STR(t->name, "torque_gradient_0g_Nm_per_g");
    CHECK_REL(t->min, 20.0, EPS); /* bare: the metric's N*m/g */
    CHECK_REL(t->args.speed_mps, 100.0 / 3.6, 1e-12);
    CHECK_STR(t->conditions, "100 km/h"); /* it does not depend on ay */
    t = &s->targets[4];
    CHECK_STR(t->name, "critical_speed_mps");
    CHECK(t->form == KCS_TARGET_FORM_INVERSE_SPEED2);
    /* Ucrit >= 250 km/h is K/L >= -1/(250/3.6 m/s)^2; no upper limit. */
    CHECK_REL(t->q_min, -1.0 / ((250.0 / 3.6) * (250.0 / 3.6)), 1e-12);
    CHECK(t->q_max == HUGE_VAL);
    CHECK_STR(t->conditions, "0.4 g, 100 km/h");

    /* The targets are met at the point the spec's comment names: torsion bar 1.1 N*m/deg. */
    kcs_vehicle v = *kcs_design_vehicle(s->base);
    kcs_vehicle_field_set(&v, &param(s, "steering.torsion_bar_stiffness")->field, 1.1 / DEG);
    for (size_t i = 0; i < s->n_targets; i++) {
        double x = NAN;
        kcs_error e;
        /* x is HUGE_VAL for the critical speed of the understeering sedan: none, met. */
        CHECK_OK(kcs_spec_target_eval(NULL, &x, &s->targets[i], &v, &e), &e);
        CHECK(x >= s->targets[i].min && x <= s->targets[i].max);
        if (!(x >= s->targets[i].min && x <= s->targets[i].max))
            kcst_note("%s = %g outside [%g, %g]", s->targets[i].name, x, s->targets[i].min,
                      s->targets[i].max);
    }
    kcs_spec_free(s);

    kcst_source_path(path, sizeof path, "specs/sedan-infeasible.yaml");
    kcs_diag_clear(&dl);
    CHECK_OK(kcs_spec_load_file(&s, path, &dl), dl.count ? &dl.items[0] : NULL);
    if (!s)
        return;
    CHECK(s->objective == KCS_SPEC_LEAST_CHANGE); /* the elastic diagnosis is the point */
    CHECK(s->n_targets == 2);
    /* K >= 3.5 deg/g and Uchar >= 100 km/h exclude each other: Uchar = sqrt(L / K). */
    const double L = kcs_vehicle_wheelbase(kcs_design_vehicle(s->base));
    const double k_rad = s->targets[0].min * DEG / G;
    CHECK(sqrt(L / k_rad) < s->targets[1].min);
    CHECK_REL(s->targets[1].min, 100.0 / 3.6, 1e-12);
    CHECK(isinf(s->targets[0].max) && s->targets[0].max > 0.0);
    CHECK_REL(s->targets[1].weight, 2.0, EPS);
    kcs_spec_free(s);
}

static void test_units_and_defaults(void)
{
    kcs_spec *s = NULL;
    CHECK_OK(parse(&s, HEAD
                   "free:\n"
                   "  rear.roll_steer: {min: -0.08, max: 0.01, typical: 2 %}\n"
                   "  front.lateral_force_steer: {min: 0, max: 6e-7 rad/N}\n"
                   "  vehicle.cg_to_front_axle: {min: 1000 mm, max: 1.1}\n"
                   "targets:\n"
                   "  - {metric: K_deg_per_g, at_ay: 2.4517 m/s^2, min: 0.05 rad/g}\n"
                   "  - {metric: yaw_natural_frequency_hz, at_speed: 27.78 m/s, max: 1.5}\n"
                   "  - {metric: characteristic_speed_mps, max: 90 km/h, weight: 0.5}\n"),
             dl.count ? &dl.items[0] : NULL);
    kcst_show_diags(&dl);
    if (!s)
        return;
    CHECK(s->objective == KCS_SPEC_LEAST_CHANGE);
    CHECK(s->n_free == 3);
    CHECK_REL(s->free[0].lower, -0.08, EPS);
    CHECK_REL(s->free[0].typical, 0.02, EPS);
    CHECK_REL(s->free[0].base, -0.05, EPS);
    CHECK_ABS(s->free[1].lower, 0.0, EPS);
    CHECK_REL(s->free[1].upper, 6e-7, EPS);
    CHECK_REL(s->free[1].base, 0.03 * DEG / 1000.0, 1e-12);
    CHECK_ABS(s->free[1].typical, 0.0, EPS);
    CHECK_REL(s->free[2].lower, 1.0, EPS);
    CHECK_REL(s->free[2].base, 1.05, EPS);
    CHECK(s->free[2].where.line == 6 && s->free[2].where.column == 3);
    CHECK_REL(s->targets[0].args.ay_mps2, 2.4517, EPS);
    CHECK_REL(s->targets[0].min, 0.05 / DEG, 1e-12); /* rad/g -> deg/g */
    CHECK(isinf(s->targets[0].max));
    CHECK_REL(s->targets[1].args.speed_mps, 27.78, EPS);
    CHECK_REL(s->targets[1].max, 1.5, EPS);
    CHECK(isinf(s->targets[1].min) && s->targets[1].min < 0.0);
    CHECK_REL(s->targets[2].max, 25.0, 1e-12);
    CHECK_REL(s->targets[2].weight, 0.5, EPS);
    CHECK(s->targets[2].where.line == 10 && s->targets[2].where.column == 5);
    CHECK_STR(kcs_spec_objective_name(KCS_SPEC_WEIGHTED_ERRORS), "weighted_errors");
    kcs_spec_free(s);
}

static void test_design_paths(void)
{
    /* Relative to the spec's directory; "." and "dir/.." folded. */
    kcs_spec *s = NULL;
    const char *root = getenv("KCS_SOURCE_ROOT");
    if (!root)
        return;
    CHECK_OK(parse(&s, "design: ./../../designs/./sedan.yaml\n" FREE1 TGT1), NULL);
    char want[4096];
    snprintf(want, sizeof want, "%s/designs/sedan.yaml", root);
    if (s)
        CHECK_STR(s->design_path, want);
    kcs_spec_free(s);
    /* An absolute path is kept. */
    char yaml[8192];
    snprintf(yaml, sizeof yaml, "design: %s\n%s%s", want, FREE1, TGT1);
    CHECK_OK(parse(&s, yaml), NULL);
    if (s)
        CHECK_STR(s->design_path, want);
    kcs_spec_free(s);
    /* A name without a directory: relative to the current directory. The name of a spec
     * without `name:` is its file name. */
    kcs_diag_clear(&dl);
    snprintf(yaml, sizeof yaml, "design: %s\n%s%s", want, FREE1, TGT1);
    CHECK_OK(kcs_spec_parse(&s, yaml, strlen(yaml), "plain.yaml", &dl), NULL);
    if (s)
        CHECK_STR(s->name, "plain.yaml");
    kcs_spec_free(s);
    kcs_diag_clear(&dl);
    static const char rel[] = "design: nowhere/x.yaml\n" FREE1 TGT1;
    CHECK(kcs_spec_parse(&s, rel, strlen(rel), "plain.yaml", &dl) == KCS_ESCHEMA);
    CHECK(dl.count == 1 && strstr(dl.items[0].message, "'nowhere/x.yaml': cannot open"));
}

static void test_design_diagnostics(void)
{
    /* A missing design: one finding at the `design:` value. */
    expect_one("design: no-such.yaml\n" FREE1 TGT1, KCS_ESCHEMA, "cannot open", 1, 9);
    /* An invalid design: the spec finding, then the design's own, pointing into it. */
    kcs_spec *s = NULL;
    CHECK(parse(&s, "targets: []\ndesign: ../data/bad/unknown-key-suggestion.yaml\n" FREE1) ==
          KCS_ESCHEMA);
    kcst_show_diags(&dl);
    CHECK(dl.count == 3);
    if (dl.count == 3) {
        CHECK(strstr(dl.items[0].message, "no targets") && dl.items[0].where.line == 1);
        CHECK(strstr(dl.items[1].message, "is invalid") && dl.items[1].where.line == 2 &&
              dl.items[1].where.column == 9);
        CHECK(strstr(dl.items[2].message, "cg_heigth") != NULL);
        CHECK(strstr(dl.items[2].where.file, "tests/data/bad/unknown-key-suggestion.yaml") != NULL);
        CHECK(dl.items[2].where.line == 7 && dl.items[2].where.column == 3);
    }
}

static void test_diagnostics(void)
{
    static const struct {
        const char *yaml;
        int code;
        const char *text;
        size_t line, col;
    } rows[] = {
        /* Syntax. */
        {"design: [a\n", KCS_ESYNTAX, "did not find expected", 2, 1},
        {"", KCS_ESCHEMA, "empty spec", 1, 1},
        {"- 1\n", KCS_ESCHEMA, "expected a mapping", 1, 1},
        /* Keys. */
        {HEAD "objectve: least_change\n" FREE1 TGT1, KCS_ESCHEMA,
         "unknown key 'objectve'; did you mean 'objective'?", 3, 1},
        {HEAD FREE1 TGT1 "name: u\n", KCS_ESCHEMA, "duplicate key 'name'", 7, 1},
        {"name: t\n" FREE1 TGT1, KCS_ESCHEMA, "missing required key 'design'", 1, 1},
        {HEAD TGT1, KCS_ESCHEMA, "missing required key 'free'", 1, 1},
        {HEAD FREE1, KCS_ESCHEMA, "missing required key 'targets'", 1, 1},
        {HEAD "objective: least_changes\n" FREE1 TGT1, KCS_ESCHEMA,
         "did you mean 'least_change'?", 3, 12},
        /* Free parameters. */
        {HEAD "free:\n  front.rol_steer: {min: 0, max: 0.08}\n" TGT1, KCS_ESCHEMA,
         "did you mean 'front.roll_steer'?", 4, 3},
        {HEAD "free:\n  steering.valve_curve: {min: 0, max: 1}\n" TGT1, KCS_ESCHEMA,
         "not a number", 4, 3},
        {HEAD "free:\n  front.roll_steer: {min: 0 %}\n" TGT1, KCS_ESCHEMA,
         "missing required key 'max' in 'free.front.roll_steer'", 4, 3},
        {HEAD "free:\n  front.roll_steer: {lower: 0 %, max: 8 %}\n" TGT1, KCS_ESCHEMA,
         "did you mean 'min'?", 4, 22},
        {HEAD "free:\n  front.roll_steer: 4 %\n" TGT1, KCS_ESCHEMA, "expected a mapping", 4,
         21},
        {HEAD "free:\n  steering.torsion_bar_stiffness: {min: 1 N*m/deg, max: 2 N/deg}\n" TGT1,
         KCS_ESCHEMA, "wrong unit in '2 N/deg'", 4, 59},
        {HEAD "free:\n  front.roll_steer: {min: 8 %, max: 0 %}\n" TGT1, KCS_ERANGE,
         "min (8 %) must be less than max (0 %)", 4, 37},
        {HEAD "free:\n  front.roll_steer: {min: 4 %, max: 4 %}\n" TGT1, KCS_ERANGE,
         "must be less than", 4, 37},
        {HEAD "free:\n  front.roll_steer: {min: 5 %, max: 8 %}\n" TGT1, KCS_ERANGE,
         "the base design's value 0.04 is below min (5 %)", 4, 27},
        {HEAD "free:\n  steering.torsion_bar_stiffness: {min: 1 N*m/deg, max: 1.2 N*m/deg}\n"
         TGT1, KCS_ERANGE, "value 1.5 N*m/deg is above max", 4, 57},
        {HEAD "free:\n  steering.ratio: {min: 0, max: 20}\n" TGT1, KCS_ERANGE,
         "free.steering.ratio.min must be 1 to 100", 4, 25},
        {HEAD "free:\n  front.roll_steer: {min: 0 %, max: 8 %, typical: 0}\n" TGT1,
         KCS_ERANGE, "typical must be > 0", 4, 51},
        {HEAD "free:\n  front.roll_steer: {min: 0, max: 0.08}\n  rear.roll_steer: {min: -0.08, "
         "max: 0}\n  front.roll_steer: {min: 0, max: 0.06}\n" TGT1,
         KCS_ESCHEMA, "duplicate key 'front.roll_steer' in 'free'", 6, 3},
        {HEAD "free: {}\n" TGT1, KCS_ESCHEMA, "no free parameters", 3, 7},
        {HEAD "free: [front.roll_steer]\n" TGT1, KCS_ESCHEMA, "expected a mapping", 3, 7},
        /* Targets. */
        {HEAD FREE1 "targets: []\n", KCS_ESCHEMA, "no targets", 5, 10},
        {HEAD FREE1 "targets:\n  - {metric: K_deg_per_gg, min: 2}\n", KCS_ESCHEMA,
         "unknown metric 'K_deg_per_gg'; did you mean 'K_deg_per_g'?", 6, 14},
        {HEAD FREE1 "targets:\n  - {min: 2}\n", KCS_ESCHEMA,
         "missing required key 'metric' in 'targets[0]'", 6, 5},
        {HEAD FREE1 "targets:\n  - {metric: K_deg_per_g, at_ay: 0.1}\n", KCS_ESCHEMA,
         "no limit", 6, 5},
        {HEAD FREE1 "targets:\n  - {metric: K_deg_per_g, value: 3}\n", KCS_ESCHEMA,
         "value needs a tolerance", 6, 27},
        {HEAD FREE1 "targets:\n  - {metric: K_deg_per_g, tolerance: 0.1, min: 2}\n",
         KCS_ESCHEMA, "tolerance needs a value", 6, 27},
        {HEAD FREE1 "targets:\n  - {metric: K_deg_per_g, value: 3, tolerance: 0.1, max: 4}\n",
         KCS_ESCHEMA, "not both", 6, 53},
        {HEAD FREE1 "targets:\n  - {metric: K_deg_per_g, value: 3, tolerance: 0}\n",
         KCS_ERANGE, "targets[0].tolerance must be > 0 (got 0)", 6, 48},
        {HEAD FREE1 "targets:\n  - {metric: characteristic_speed_mps, min: 95 km/h, max: 70 "
         "km/h}\n", KCS_ERANGE, "min (95 km/h) must not exceed max (70 km/h)", 6, 59},
        {HEAD FREE1 "targets:\n  - {metric: characteristic_speed_mps, min: 70 km}\n",
         KCS_ESCHEMA, "wrong unit in '70 km': expected m/s, got m", 6, 48},
        {HEAD FREE1 "targets:\n  - {metric: K_deg_per_g, min: 2, weight: -1}\n", KCS_ERANGE,
         "weight must be > 0", 6, 43},
        {HEAD FREE1 "targets:\n  - {metric: torque_at_0_1g_Nm, at_ay: 0.1, min: 2}\n",
         KCS_ESCHEMA, "does not depend on at_ay", 6, 33},
        {HEAD FREE1 "targets:\n  - {metric: K_deg_per_g, at_speed: 0, min: 2}\n", KCS_ERANGE,
         "at_speed must be > 0", 6, 37},
        {HEAD FREE1 "targets:\n  - {metric: K_deg_per_g, min: 2, tolerence: 1}\n", KCS_ESCHEMA,
         "did you mean 'tolerance'?", 6, 35},
        {HEAD FREE1 "targets:\n  - K_deg_per_g\n", KCS_ESCHEMA, "expected a mapping", 6, 5},
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++)
        expect_one(rows[i].yaml, rows[i].code, rows[i].text, rows[i].line, rows[i].col);
    /* An alias: reported at the key, with a note at the anchor. */
    kcs_spec *s = NULL;
    CHECK(parse(&s, HEAD "free:\n  front.roll_steer: {min: &a 0 m, max: 0.08}\n"
                "  rear.roll_steer: {min: *a, max: 0}\n" TGT1) == KCS_ESCHEMA);
    CHECK(dl.count == 2);
    if (dl.count == 2) {
        CHECK(dl.items[1].where.line == 5 && dl.items[1].where.column == 21);
        CHECK(dl.items[1].note_where.line == 4 && dl.items[1].note_where.column == 27);
    }
}

static void test_limits(void)
{
    /* 33 targets, 33 free parameters: one finding each, at the first one too many. */
    static char yaml[16384];
    size_t n = (size_t)snprintf(yaml, sizeof yaml, "%s%stargets:\n", HEAD, FREE1);
    for (int i = 0; i < 33; i++)
        n += (size_t)snprintf(yaml + n, sizeof yaml - n, "  - {metric: K_deg_per_g, min: %d}\n", i);
    expect_one(yaml, KCS_ERANGE, "more than 32 targets", 5 + 33, 5);
    kcs_spec *s = NULL;
    n = (size_t)snprintf(yaml, sizeof yaml, "%s%stargets:\n", HEAD, FREE1);
    for (int i = 0; i < 32; i++)
        n += (size_t)snprintf(yaml + n, sizeof yaml - n, "  - {metric: K_deg_per_g, min: %d}\n", i);
    CHECK_OK(parse(&s, yaml), NULL);
    if (s)
        CHECK(s->n_targets == 32);
    kcs_spec_free(s);
    /* The free-parameter limit is covered by tests/data/bad-spec/too-many-free.yaml. */
    kcs_diag_clear(&dl);
    CHECK(kcs_spec_load_file(&s, "/nonexistent/spec.yaml", &dl) == KCS_EIO);
    CHECK(dl.count == 1 && dl.items[0].where.line == 0);
    /* NULL diagnostics list. */
    CHECK(kcs_spec_parse(&s, "x: 1\n", 5, "n.yaml", NULL) == KCS_ESCHEMA);
    CHECK(s == NULL);
    kcs_spec_free(NULL);
}

int main(void)
{
    const char *root = getenv("KCS_SOURCE_ROOT");
    snprintf(inline_name, sizeof inline_name, "%s/tests/unit/inline.yaml", root ? root : ".");
    static const kcst_case cases[] = {
        {"bundled specs: sedan-targets (SI, achievable point), sedan-infeasible", test_bundled},
        {"units, defaults and locations of parameters and targets", test_units_and_defaults},
        {"design path: relative to the spec, folded, absolute", test_design_paths},
        {"base design missing or invalid: its own findings", test_design_diagnostics},
        {"every diagnostic rule: message, code, line and column", test_diagnostics},
        {"limits: 32 targets, I/O errors, NULL list", test_limits},
        {NULL, NULL},
    };
    int rc = kcst_run(cases);
    kcs_diag_dispose(&dl);
    return rc;
}
