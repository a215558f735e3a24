/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the study engine's evaluation (src/spec_eval.c, include/kcsteer/study.h):
 * kcs_spec_eval() against the roll gradient by hand (docs/physics.md 5.2) and against
 * kcs_metric_eval() target by target on a fresh copy of the design (each call its own
 * budget from scratch, nothing shared or hoisted), with the roll state hoisted (only K&C
 * free) and not hoisted (the CG height free), and the first failure in the spec's order.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include <kcsteer/kcsteer.h>

#include "kcstest.h"

#define G 9.80665
#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

#define parse(yaml) PARSE_SPEC((yaml), "tests/unit/inline.yaml")

/* Targets in three (ay, speed) groups, interleaved so the order matters. */
static const char *const SPEC =
    "name: t\ndesign: ../../designs/sedan.yaml\n"
    "free:\n"
    "  vehicle.cg_height: {min: 0.3 m, max: 10 m}\n"
    "  front.roll_steer: {min: 0 %, max: 8 %}\n"
    "targets:\n"
    "  - {metric: roll_gradient_deg_per_g, max: 10}\n"
    "  - {metric: K_deg_per_g, at_ay: 0.3 g, min: 1}\n"
    "  - {metric: torque_gradient_0g_Nm_per_g, at_speed: 100 km/h, min: 1}\n"
    "  - {metric: characteristic_speed_mps, min: 1 m/s}\n"
    "  - {metric: yaw_damping_ratio, at_speed: 30 m/s, min: 0.1}\n"
    "  - {metric: Dr_deg_per_g, at_ay: 0.3 g, min: 0}\n";

/* Every target's value and status as kcs_metric_eval() gives them on @p v. */
static size_t reference(double *val, int *st, kcs_error *first, const kcs_spec *s,
                        const kcs_vehicle *v)
{
    size_t failed = 0;
    for (size_t j = 0; j < s->n_targets; j++) {
        kcs_error e;
        st[j] = kcs_metric_eval(&val[j], s->targets[j].metric, v, &s->targets[j].args, &e);
        if (st[j]) {
            val[j] = NAN;
            if (!failed++)
                *first = e;
        }
    }
    return failed;
}

static int same(double a, double b)
{
    return (isnan(a) && isnan(b)) || memcmp(&a, &b, sizeof a) == 0;
}

/* Evaluate at x and compare with the reference on a fresh copy with x applied. */
static void check_point(kcs_spec_evaluator *ev, const kcs_spec *s, const double *x)
{
    double got[KCS_SPEC_MAX_TARGETS], want[KCS_SPEC_MAX_TARGETS];
    int gst[KCS_SPEC_MAX_TARGETS], wst[KCS_SPEC_MAX_TARGETS];
    kcs_error ge = {0}, we = {0};
    kcs_vehicle *v = malloc(sizeof *v);
    *v = *kcs_design_vehicle(s->base);
    for (size_t i = 0; i < s->n_free; i++)
        kcs_vehicle_field_set(v, &s->free[i].field, x[i]);
    size_t wf = reference(want, wst, &we, s, v);
    size_t gf = kcs_spec_eval(got, gst, ev, x, &ge);
    CHECK(gf == wf);
    for (size_t j = 0; j < s->n_targets; j++) {
        CHECK(same(got[j], want[j]));
        CHECK((gst[j] == KCS_OK) == (wst[j] == KCS_OK));
    }
    if (wf) {
        CHECK_STR(ge.message, we.message);
        CHECK(ge.code == we.code);
    }
    free(v);
}

/* @p body on SPEC parsed and its evaluator (a failed check when either fails), then both
 * freed. */
static void with_evaluator(void (*body)(kcs_spec_evaluator *ev, const kcs_spec *s))
{
    kcs_spec_evaluator *ev = NULL;
    kcs_error e;
    kcs_spec *s = parse(SPEC);
    if (s)
        CHECK_OK(kcs_spec_evaluator_new(&ev, s, NULL, &e), &e);
    if (ev)
        body(ev, s);
    kcs_spec_evaluator_free(ev);
    kcs_spec_free(s);
}

static void against_metric_eval(kcs_spec_evaluator *ev, const kcs_spec *s)
{
    const double pts[][2] = {{0.55, 0.04}, {0.65, 0.02}, {0.45, 0.07}, {0.55, 0.04}};
    for (size_t k = 0; k < 4; k++)
        check_point(ev, s, pts[k]);
}

static void test_against_metric_eval(void) { with_evaluator(against_metric_eval); }

/* The CG height feeds the roll solve: the roll gradient follows it, by hand. */
static void roll_by_hand(kcs_spec_evaluator *ev, const kcs_spec *s)
{
    (void)s;
    kcs_error e;
    const double L = 2.775, a = 1.050, b = L - a;
    const double axis = (b * 0.070 + a * 0.110) / L;
    const double K = 2150.0 / DEG, m = 1600.0;
    const double hs[] = {0.55, 0.70, 0.40};
    for (size_t k = 0; k < 3; k++) {
        const double x[2] = {hs[k], 0.04};
        double val[KCS_SPEC_MAX_TARGETS];
        CHECK(kcs_spec_eval(val, NULL, ev, x, &e) == 0);
        const double h1 = hs[k] - axis;
        const double kp = m * h1 / (K - m * G * h1); /* rad per m/s^2 */
        CHECK_REL(val[0], kp * G / DEG, 1e-12);
    }
}

static void test_roll_by_hand(void) { with_evaluator(roll_by_hand); }

/* Past m g h1 = roll stiffness every target that needs the roll fails; the first one's
 * message, in the spec's order, is the error. */
static void roll_over(kcs_spec_evaluator *ev, const kcs_spec *s)
{
    kcs_error e;
    const double x[2] = {9.0, 0.04};
    double val[KCS_SPEC_MAX_TARGETS];
    int st[KCS_SPEC_MAX_TARGETS];
    CHECK(kcs_spec_eval(val, st, ev, x, &e) == 6);
    const double h1 = 9.0 - (1.725 * 0.070 + 1.050 * 0.110) / 2.775;
    char want[256];
    snprintf(want, sizeof want,
             "total roll stiffness (2150.0 N*m/deg) does not exceed the gravity roll moment m g "
             "h1 (%.1f N*m/deg): the body would roll over", 1600.0 * G * h1 * DEG);
    CHECK_STR(e.message, want);
    CHECK(e.code == KCS_ERANGE);
    CHECK_STR(e.key[0], "vehicle.cg_height");
    for (size_t j = 0; j < 6; j++)
        CHECK(st[j] != KCS_OK && isnan(val[j]));
    check_point(ev, s, x);
    /* Back to the base: every value again. */
    const double x0[2] = {0.55, 0.04};
    CHECK(kcs_spec_eval(val, st, ev, x0, &e) == 0);
}

static void test_roll_over(void) { with_evaluator(roll_over); }

/* K&C only free (a tolerance study): the roll and steering state is solved once and
 * reused; every sample still equals the from-scratch evaluation to the bit. */
static void test_hoisted(void)
{
    kcs_spec *s = kcst_load_spec("specs/sedan-tolerance.yaml");
    CHECK(s != NULL);
    if (!s)
        return;
    kcs_spec_evaluator *ev;
    kcs_error e;
    CHECK_OK(kcs_spec_evaluator_new(&ev, s, NULL, &e), &e);
    kcs_explore_plan plan;
    CHECK_OK(kcs_explore_plan_init(&plan, s, KCS_EXPLORE_MONTECARLO, KCS_EXPLORE_NORMAL, 200, 7,
                                   &e), &e);
    static double x[200 * KCS_SPEC_MAX_FREE];
    CHECK_OK(kcs_explore_samples(&plan, 0, 200, x, &e), &e);
    for (size_t k = 0; k < 200; k++)
        check_point(ev, s, x + k * s->n_free);
    kcs_spec_evaluator_free(ev);
    kcs_spec_free(s);
}

int main(void)
{
    gsl_set_error_handler_off();
    static const kcst_case cases[] = {
        {"every target as kcs_metric_eval gives it", test_against_metric_eval},
        {"the roll gradient follows a free CG height, by hand", test_roll_by_hand},
        {"a roll-over: every target fails, the first one's message", test_roll_over},
        {"a K&C tolerance study: state hoisted, values to the bit", test_hoisted},
        {NULL, NULL},
    };
    return kcst_run(cases);
}
