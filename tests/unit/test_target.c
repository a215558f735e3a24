/* SPDX-License-Identifier: MIT */
/*
 * Tests of target optimisation (src/study/target.c): a one-parameter spec whose optimum follows
 * in closed form, bounds respected, a bound that holds a target back, conflicting targets
 * diagnosed, never a success for an infeasible spec.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include <kcsteer/kcsteer.h>

#include "kcstest.h"

#define parse(yaml) PARSE_SPEC((yaml), "specs/inline.yaml")

/* The bundled spec specs/@p name, or NULL (a failed check). */
static kcs_spec *load(const char *name)
{
    char path[1024];
    const char *root = getenv("KCS_SOURCE_ROOT");
    snprintf(path, sizeof path, "%s/specs/%s", root ? root : "..", name);
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    kcs_spec *s = NULL;
    CHECK_OK(kcs_spec_load_file(&s, path, &dl), dl.count ? &dl.items[0] : NULL);
    kcs_diag_dispose(&dl);
    return s;
}

static double metric(const kcs_vehicle *v, const char *name)
{
    const kcs_metric *m;
    double x = (double)NAN;
    kcs_error e;
    CHECK_OK(kcs_metric_lookup(&m, name, &e), &e);
    CHECK_OK(kcs_metric_eval(&x, m, v, NULL, &e), &e);
    return x;
}

/* @p name of the spec's base design. */
static double base_metric(const kcs_spec *s, const char *name)
{
    return metric(kcs_design_vehicle(s->base), name);
}

/* Run kcs_target_optimise() into a fresh @p r. */
static int optimise(kcs_target_result *r, const kcs_spec *s, const kcs_target_options *o,
                    kcs_error *e)
{
    kcs_target_result_init(r);
    return kcs_target_optimise(r, s, o, e);
}

/* parse(@p yaml) and, on the spec's base design, the closed form's K0 = K and its slope Kp =
 * the roll gradient (K is linear in the front roll steer, below). */
static kcs_spec *parse_linear(const char *yaml, double *K0, double *Kp)
{
    kcs_spec *s = parse(yaml);
    if (s) {
        *K0 = base_metric(s, "K_deg_per_g");
        *Kp = base_metric(s, "roll_gradient_deg_per_g");
    }
    return s;
}

/* The sedan with the front roll steer free in [0, 20] %, the head of most specs here. */
#define ROLL_STEER_FREE \
    "design: ../designs/sedan.yaml\nfree:\n  front.roll_steer: {min: 0 %, max: 20 %}\n"
/* Soft targets on it that can be met. */
#define WEIGHTED_SPEC                                                  \
    "design: ../designs/sedan.yaml\nobjective: weighted_errors\n"     \
    "free:\n  front.roll_steer: {min: 0 %, max: 20 %}\n"              \
    "targets:\n  - {metric: K_deg_per_g, min: 3.0, max: 3.4}\n"

/* A spec and its optimisation run: what the run returned, its result and error. */
typedef struct spec_run {
    kcs_spec *s;
    int rc;
    kcs_target_result r;
    kcs_error e;
    double K0, Kp; /* the closed form's, by closed_form_run() */
} spec_run;

/* Optimise @p s (owned from here) under @p o into @p x: 1, or 0 when @p s is NULL (a spec
 * that did not load: its check has failed). End with spec_run_done(). */
static int spec_run_start(spec_run *x, kcs_spec *s, const kcs_target_options *o)
{
    memset(&x->e, 0, sizeof x->e);
    x->s = s;
    if (s)
        x->rc = optimise(&x->r, s, o, &x->e);
    return s != NULL;
}

static void spec_run_done(spec_run *x)
{
    kcs_target_result_dispose(&x->r);
    kcs_spec_free(x->s);
}

/* The closed form's run (ROLL_STEER_FREE and @p targets) into @p x with its K0 and Kp
 * (parse_linear()), and a check that it succeeds: 1, or 0 when the spec did not load. */
static int closed_form_run(spec_run *x, const char *targets)
{
    char yaml[1024];
    snprintf(yaml, sizeof yaml, "%s%s", ROLL_STEER_FREE, targets);
    if (!spec_run_start(x, parse_linear(yaml, &x->K0, &x->Kp), NULL))
        return 0;
    CHECK_OK(x->rc, &x->e);
    return 1;
}

/* K is linear in the front roll steer: K(eps) = K0 + (eps - eps0) Kp (the roll_steer row is
 * eps Kp), so the least change that brings K from below into [K* - tol, K* + tol] stops at
 * K* - tol: eps = eps0 + (K* - tol - K0)/Kp, with Kp in deg/g per unit of eps. */
static void test_closed_form(void)
{
    spec_run x;
    if (!closed_form_run(&x, "targets:\n  - {metric: K_deg_per_g, value: 2.8, tolerance: 0.05}\n"))
        return;
    const double eps_want = 0.04 + (2.8 - 0.05 - x.K0) / x.Kp;
    CHECK(x.r.status == KCS_OK && x.r.target[0].met);
    CHECK_REL(x.r.param[0].optimum, eps_want, 1e-6);
    CHECK_ABS(x.r.target[0].achieved, 2.75, 1e-6);
    CHECK(x.r.optimum != NULL);
    if (x.r.optimum)
        CHECK_ABS(metric(x.r.optimum, "K_deg_per_g"), x.r.target[0].achieved, 1e-12);
    kcst_note("eps %.8f (closed form %.8f), %zu iterations", x.r.param[0].optimum, eps_want,
              x.r.run.iterations);
    spec_run_done(&x);
}

static void test_bundled_feasible(void)
{
    kcs_spec *s = load("sedan-targets.yaml");
    if (!s)
        return;
    CHECK(s->n_free >= 8);
    kcs_target_result r;
    kcs_error e;
    CHECK_OK(optimise(&r, s, NULL, &e), &e);
    for (size_t i = 0; i < r.n; i++)
        CHECK(r.param[i].optimum >= s->free[i].lower && r.param[i].optimum <= s->free[i].upper);
    for (size_t j = 0; j < r.m; j++) {
        CHECK(r.target[j].met);
        /* Re-evaluate the metric independently on the reported model. */
        double x = (double)NAN;
        kcs_error e2;
        /* x is HUGE_VAL for a critical speed the understeering optimum does not have. */
        CHECK_OK(kcs_spec_target_eval(NULL, &x, &s->targets[j], r.optimum, &e2), &e2);
        CHECK(x >= s->targets[j].min - 1e-6 && x <= s->targets[j].max + 1e-6);
    }
    CHECK(r.run.iterations <= 50);
    kcst_note("sedan-targets: %zu iterations, objective %g", r.run.iterations, r.run.objective);
    kcs_target_result_dispose(&r);
    kcs_spec_free(s);
}

static void test_bound_limits(void)
{
    /* Roll steer alone, capped at 5 %: K >= 4 deg/g cannot be reached, the bound says why. */
    double K0, Kp;
    kcs_spec *s = parse_linear("design: ../designs/sedan.yaml\n"
                               "free:\n  front.roll_steer: {min: 0 %, max: 5 %}\n"
                               "targets:\n  - {metric: K_deg_per_g, min: 4}\n",
                               &K0, &Kp);
    if (!s)
        return;
    kcs_target_result r;
    kcs_error e;
    CHECK_STATUS(optimise(&r, s, NULL, &e), KCS_EINFEASIBLE, &e);
    CHECK(r.elastic && r.param[0].at_upper && !r.target[0].met);
    /* The best K at the bound, by hand: K0 + (0.05 - 0.04) Kp. */
    CHECK_REL(r.target[0].achieved, K0 + 0.01 * Kp, 1e-6);
    CHECK_REL(r.target[0].violation, 4.0 - (K0 + 0.01 * Kp), 1e-5);
    CHECK(strstr(r.target[0].limited_by, "front.roll_steer at its upper bound") != NULL);
    kcst_note("limited by: %s", r.target[0].limited_by);
    kcs_target_result_dispose(&r);
    kcs_spec_free(s);
}

static void test_conflict(void)
{
    spec_run x;
    if (!spec_run_start(&x, load("sedan-infeasible.yaml"), NULL))
        return;
    CHECK(x.rc == KCS_EINFEASIBLE);
    CHECK(x.r.status != KCS_OK);
    int violated = 0;
    for (size_t j = 0; j < x.r.m; j++)
        violated += !x.r.target[j].met;
    CHECK(violated >= 1);
    spec_run_done(&x);
}

static void test_weighted(void)
{
    /* Soft targets that can be met: the weighted-error optimum meets them (objective 0). */
    spec_run x;
    if (!spec_run_start(&x, parse(WEIGHTED_SPEC), NULL))
        return;
    CHECK_OK(x.rc, &x.e);
    CHECK(x.r.target[0].met);
    spec_run_done(&x);
}

/* A weighted run that stops short (here at its iteration limit) says so: the message and
 * the error are set, never blank. */
static void test_weighted_stopped(void)
{
    kcs_target_options o = KCS_TARGET_OPTIONS_INIT;
    o.max_iter = 1;
    spec_run x;
    if (!spec_run_start(&x, parse(WEIGHTED_SPEC), &o))
        return;
    CHECK_STATUS(x.rc, KCS_ENOCONVERGE, &x.e);
    CHECK(x.r.status == KCS_ENOCONVERGE);
    CHECK_STR(x.r.message, "the weighted-errors solve did not converge: ipopt: the iteration "
                           "limit was reached before convergence (Maximum_Iterations_Exceeded, -1)");
    CHECK_STR(x.e.message, "ipopt: the iteration limit was reached before convergence "
                           "(Maximum_Iterations_Exceeded, -1)");
    spec_run_done(&x);
}

/* An equality target (min = max) is met at its value: K = K0 + (eps - eps0) Kp as in
 * test_closed_form, so eps = eps0 + (2.9 - K0)/Kp. Its scale used to be 0. */
static void test_equality(void)
{
    spec_run x;
    if (!closed_form_run(&x, "targets:\n  - {metric: K_deg_per_g, min: 2.9, max: 2.9}\n"))
        return;
    CHECK(x.r.status == KCS_OK && x.r.target[0].met && !x.r.elastic);
    CHECK_REL(x.r.param[0].optimum, 0.04 + (2.9 - x.K0) / x.Kp, 1e-6);
    CHECK_ABS(x.r.target[0].achieved, 2.9, 1e-7);
    spec_run_done(&x);
}

/* Optimise @p s into a fresh @p r with Ipopt's derivative checker on: the run succeeds and
 * the checker reports no error. */
static void derivative_checked(kcs_target_result *r, const kcs_spec *s)
{
    kcs_target_options o = KCS_TARGET_OPTIONS_INIT;
    o.derivative_test = 1;
    kcs_error e;
    CHECK_OK(optimise(r, s, &o, &e), &e);
    CHECK(r->derivative_errors == 0);
}

/* Ipopt's derivative checker on the vehicle problem (exact objective gradient, the optim
 * layer's finite-difference Jacobian of the metrics) reports no error; several starts find
 * the same least-change optimum (the problem is nearly convex). */
static void test_derivatives_and_starts(void)
{
    kcs_spec *s = parse(ROLL_STEER_FREE
                        "  rear.lateral_force_steer: {min: -0.1 deg/kN, max: 0.1 deg/kN}\n"
                        "targets:\n  - {metric: K_deg_per_g, value: 2.8, tolerance: 0.05}\n"
                        "  - {metric: characteristic_speed_mps, min: 70 km/h}\n");
    if (!s)
        return;
    kcs_target_result r;
    derivative_checked(&r, s);
    double x1[2] = {r.param[0].optimum, r.param[1].optimum};
    kcs_target_result_dispose(&r);
    kcs_target_result_init(&r);
    kcs_target_options o = KCS_TARGET_OPTIONS_INIT;
    o.starts = 6;
    kcs_error e;
    CHECK_OK(kcs_target_optimise(&r, s, &o, &e), &e);
    CHECK(r.starts == 6 && r.n_optima >= 1);
    CHECK_ABS(r.param[0].optimum, x1[0], 1e-6 * 0.2);
    CHECK_ABS(r.param[1].optimum, x1[1], 1e-6 * 2e-4 * 3.14159265358979 / 180.0 * 1e3);
    kcs_target_result_dispose(&r);
    kcs_spec_free(s);
}

/* The valve family of designs/sedan-nonlinear.yaml freed through its knot increments (18
 * parameters), tuned at 60 and 120 km/h at once: Ipopt's derivative checker reports no
 * error on the on-centre metrics, which are smooth in the knot pressures where the curve
 * is (the relief constraints are linear in them). */
static void test_valve_derivatives(void)
{
    kcs_spec *s = parse("design: ../designs/sedan-nonlinear.yaml\n"
                        "free:\n  steering.valve_curves: {shape: increments, min: 0 MPa, max: 4 MPa}\n"
                        "targets:\n"
                        "  - {metric: torque_gradient_0g_Nm_per_g, at_speed: 60 km/h, min: 14, max: 16}\n"
                        "  - {metric: torque_gradient_at_ay_Nm_per_g, at_ay: 0.3 g, at_speed: 120 km/h, min: 8}\n"
                        "  - {metric: steering_wheel_torque_Nm, at_ay: 0.3 g, at_speed: 120 km/h, "
                        "max: 3.5}\n");
    if (!s)
        return;
    CHECK(s->n_free == 18 && s->n_targets == 3 + 3);
    kcs_target_result r;
    derivative_checked(&r, s);
    /* Monotone by construction, and within relief. */
    for (int c = 0; c < 3; c++) {
        const kcs_curve *cv = kcs_vehicle_valve_curve(r.optimum, c);
        CHECK(cv && cv->n == 7);
        for (size_t k = 1; cv && k < cv->n; k++)
            CHECK(cv->y[k] >= cv->y[k - 1]);
        CHECK(cv && cv->y[cv->n - 1] <= 9.5e6 * (1.0 + 1e-8));
    }
    kcs_target_result_dispose(&r);
    kcs_spec_free(s);
}

/*
 * A one-knot valve curve, P = k T (two points: the straight line), whose optimum follows by
 * hand. The rack balance T/r_p + A_p k T = F gives T = r_p F / (1 + c k), c = r_p A_p, so
 * the frictionless torque gradient is G(k) = G(0) / (1 + c k): G(k*) / G(k0) = (1 + c k0) /
 * (1 + c k*), whatever the geometry behind G(0). designs/sedan.yaml: rack c-factor 48 mm/rev
 * (r_p = 0.048 / 2 pi m/rad), piston 804 mm^2. Base k0 = 0.4 MPa / 4 N*m; asking for
 * G* = G(k0) (1 + c k0) / (1 + c k*) with k* = 0.8 MPa / 4 N*m, the least change is the
 * knot at 0.8 MPa.
 */
static void test_valve_closed_form(void)
{
    const double rp = 0.048 / (2.0 * 3.14159265358979323846), ap = 804e-6, c = rp * ap;
    const double k0 = 0.4e6 / 4.0, ks = 0.8e6 / 4.0;
    kcs_spec *s0 = parse("design: ../tests/data/valve/one-knot.yaml\n"
                         "free:\n  steering.valve_curve: {shape: increments, min: 0 bar, max: 40 bar}\n"
                         "targets:\n  - {metric: torque_gradient_0g_Nm_per_g, min: 1}\n");
    if (!s0)
        return;
    const double g0 = metric(kcs_design_vehicle(s0->base), "torque_gradient_0g_Nm_per_g");
    const double gs = g0 * (1.0 + c * k0) / (1.0 + c * ks);
    char yaml[512];
    snprintf(yaml, sizeof yaml, "design: ../tests/data/valve/one-knot.yaml\n"
             "free:\n  steering.valve_curve: {shape: increments, min: 0 bar, max: 40 bar}\n"
             "targets:\n  - {metric: torque_gradient_0g_Nm_per_g, min: %.17g, max: %.17g}\n", gs, gs);
    kcs_spec *s = parse(yaml);
    if (!s) {
        kcs_spec_free(s0);
        return;
    }
    CHECK(s->n_free == 1 && s->n_targets == 1); /* no relief given: no relief constraint */
    CHECK_ABS(s->free[0].base, 0.4e6, 1e-6);
    kcs_target_result r;
    kcs_error e;
    CHECK_OK(optimise(&r, s, NULL, &e), &e);
    CHECK_REL(r.param[0].optimum, 0.8e6, 1e-6);
    CHECK_REL(r.target[0].achieved, gs, 1e-7);
    kcs_target_result_dispose(&r);
    kcs_spec_free(s);
    kcs_spec_free(s0);
}

/* Screening (kcs_target_screen()) on the closed-form case of test_closed_form: K is linear in
 * the front roll steer, K(eps) = K0 + (eps - eps0) Kp, so a candidate's merit is by hand
 * ((eps - eps0)/0.2)^2 (the bound span scales the parameter) plus its K's distance outside
 * [2.75, 2.85] over the tolerance 0.05. On the grid eps = 0, 1 %, ..., 20 % the least merit is
 * the first point inside the window (it is outside at eps0 = 4 %, and the change grows from
 * there). Batch and scalar screening give the same merits and the same ranking. */
static void test_screen_closed_form(void)
{
    double K0, Kp;
    kcs_spec *s = parse_linear(ROLL_STEER_FREE "targets:\n  - {metric: K_deg_per_g, value: 2.8, "
                                               "tolerance: 0.05}\n", &K0, &Kp);
    if (!s)
        return;
    enum { NP = 21 };
    double x[NP], want[NP], mb[NP], ms[NP];
    size_t first_in = NP;
    for (size_t k = 0; k < NP; k++) {
        x[k] = 0.01 * (double)k;
        const double K = K0 + (x[k] - 0.04) * Kp, d = (x[k] - 0.04) / 0.2;
        const double out = K < 2.75 ? 2.75 - K : K > 2.85 ? K - 2.85 : 0.0;
        want[k] = d * d + out / 0.05;
        if (out == 0.0 && first_in == NP)
            first_in = k;
    }
    CHECK(first_in > 4 && first_in < NP); /* the base misses K; a point of the grid meets it */
    int batched = -1;
    kcs_error e;
    CHECK_OK(kcs_target_screen(mb, &batched, s, x, NP, KCS_TARGET_SCREEN_AUTO, &e), &e);
    CHECK(batched == 1);
    CHECK_OK(kcs_target_screen(ms, &batched, s, x, NP, KCS_TARGET_SCREEN_SCALAR, &e), &e);
    CHECK(batched == 0);
    size_t best_b = 0, best_s = 0;
    for (size_t k = 0; k < NP; k++) {
        CHECK_ABS(mb[k], want[k], 1e-9 * (1.0 + want[k]));
        CHECK_ABS(ms[k], mb[k], 1e-12 * (1.0 + mb[k]));
        best_b = mb[k] < mb[best_b] ? k : best_b;
        best_s = ms[k] < ms[best_s] ? k : best_s;
        for (size_t j = 0; j < k; j++) /* the same order of every pair */
            CHECK((mb[j] < mb[k]) == (ms[j] < ms[k]));
    }
    CHECK(best_b == first_in && best_s == first_in);
    kcs_spec_free(s);
}

/* A spec the batch path does not cover (speed targets, on-centre metrics, ay > 0): the batch
 * screening is refused with the reason, automatic screening evaluates each point. */
static void test_screen_scalar_only(void)
{
    kcs_spec *s = NULL;
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    const char *root = getenv("KCS_SOURCE_ROOT");
    char path[1024];
    snprintf(path, sizeof path, "%s/specs/sedan-targets.yaml", root ? root : "..");
    CHECK_OK(kcs_spec_load_file(&s, path, &dl), dl.count ? &dl.items[0] : NULL);
    kcs_diag_dispose(&dl);
    if (!s)
        return;
    double x[KCS_SPEC_MAX_FREE], m[1];
    for (size_t i = 0; i < s->n_free; i++)
        x[i] = s->free[i].base;
    kcs_error e;
    CHECK(kcs_target_screen(m, NULL, s, x, 1, KCS_TARGET_SCREEN_BATCH, &e) == KCS_EINVAL);
    CHECK_STR(e.message, "target characteristic_speed_mps is a speed, which the batch path does "
                         "not cover");
    int batched = -1;
    CHECK_OK(kcs_target_screen(m, &batched, s, x, 1, KCS_TARGET_SCREEN_AUTO, &e), &e);
    /* At the base (no change) the merit is the excess of the two targets it misses over
     * their scales: K (2.64 under 3 +/- 0.1 deg/g) and the 0.1 g sensitivity (1.62 over
     * 1.45..1.6 g/100deg, half-range 0.075); the others hold (the spec's header table). */
    CHECK(batched == 0);
    const kcs_vehicle *v = kcs_design_vehicle(s->base);
    const kcs_metric *sm;
    CHECK_OK(kcs_metric_lookup(&sm, "steering_sensitivity_0_1g_g_per_100deg", &e), &e);
    kcs_metric_args a = {.speed_mps = 100.0 / 3.6};
    double sens = NAN;
    CHECK_OK(kcs_metric_eval(&sens, sm, v, &a, &e), &e);
    const double K = metric(v, "K_deg_per_g");
    CHECK(sens > 1.6 && K < 2.9);
    CHECK_REL(m[0], (2.9 - K) / 0.1 + (sens - 1.6) / 0.075, 1e-9);
    kcs_spec_free(s);
}

/* A multi-start screened by either path solves the same starts to the same optimum, the
 * single-start one (the problem is convex in eps): 40 screened, 8 + 40/100 = 8 solved. */
static void test_screen_multistart(void)
{
    kcs_spec *s = parse("design: ../designs/sedan.yaml\n"
                        "free:\n  front.roll_steer: {min: 0 %, max: 20 %}\n"
                        "  rear.lateral_force_steer: {min: -0.1 deg/kN, max: 0.1 deg/kN}\n"
                        "targets:\n  - {metric: K_deg_per_g, value: 2.8, tolerance: 0.05}\n"
                        "  - {metric: Df_deg_per_g, max: 10}\n");
    if (!s)
        return;
    kcs_target_result r1, rb, rs;
    kcs_target_result_init(&r1);
    kcs_target_result_init(&rb);
    kcs_target_result_init(&rs);
    kcs_target_options o = KCS_TARGET_OPTIONS_INIT;
    kcs_error e;
    CHECK_OK(kcs_target_optimise(&r1, s, &o, &e), &e);
    CHECK(r1.starts == 1 && r1.solved == 1);
    o.starts = 40;
    CHECK_OK(kcs_target_optimise(&rb, s, &o, &e), &e);
    CHECK(rb.starts == 40 && rb.solved == 8 && rb.screened_batch == 1);
    o.screen = KCS_TARGET_SCREEN_SCALAR;
    o.solve = 3;
    CHECK_OK(kcs_target_optimise(&rs, s, &o, &e), &e);
    CHECK(rs.starts == 40 && rs.solved == 3 && rs.screened_batch == 0);
    for (size_t i = 0; i < 2; i++) {
        const double tol = 1e-6 * (i == 0 ? 0.2 : 2e-4 * 3.14159265358979 / 180.0 * 1e3);
        CHECK_ABS(rb.param[i].optimum, r1.param[i].optimum, tol);
        CHECK_ABS(rs.param[i].optimum, r1.param[i].optimum, tol);
    }
    kcs_target_result_dispose(&r1);
    kcs_target_result_dispose(&rb);
    kcs_target_result_dispose(&rs);
    kcs_spec_free(s);
}

int main(void)
{
    gsl_set_error_handler_off();
    static const kcst_case cases[] = {
        {"one parameter: the roll steer that gives the target K, in closed form", test_closed_form},
        {"sedan-targets: all met, bounds respected, metrics re-evaluated", test_bundled_feasible},
        {"a bound that holds a target back is named", test_bound_limits},
        {"sedan-infeasible: never a success, violations reported", test_conflict},
        {"weighted errors on reachable targets", test_weighted},
        {"a weighted run stopped short says why", test_weighted_stopped},
        {"an equality target is met at its value", test_equality},
        {"derivative checker clean; multi-start agrees", test_derivatives_and_starts},
        {"valve family freed: derivative checker clean, monotone, within relief", test_valve_derivatives},
        {"one-knot valve curve: the knot that gives the torque gradient, by hand", test_valve_closed_form},
        {"screening: closed-form merits, batch and scalar rank alike", test_screen_closed_form},
        {"screening: a spec the batch path does not cover", test_screen_scalar_only},
        {"screened multi-start: the same optimum by either path", test_screen_multistart},
        {NULL, NULL},
    };
    return kcst_run(cases);
}
