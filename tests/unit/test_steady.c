/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the nonlinear quasi-static cornering sweep (src/steady/sweep.c). Expected
 * values come from closed forms written out here (the 2-DOF steady state of PHYSICS.md
 * 3.3 and seed 001, the load-transferred axle stiffness of PHYSICS.md 5.2, the Magic
 * Formula peak D = mu Fz), from independent methods (GSL hybrids in kcs_reconcile_solve_turn(),
 * the linear budget of kcs_budget_compute(), a brute-force scan of the tyre curves), and
 * never from the sweep's own output.
 */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include <kcsteer/kcsteer.h>

#include "model.h"
#include "kcstest.h"

#define G 9.80665
#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define NPTS 400

static kcs_sweep_point pts[NPTS];

/* The plain vehicle's (kcst_plain()) wheelbase, mass and axle masses, by hand. */
#define PLAIN_L (1.1273 + 1.5819)
#define PLAIN_M 1493.7
#define PLAIN_MF (PLAIN_M * 1.5819 / PLAIN_L)
#define PLAIN_MR (PLAIN_M * 1.1273 / PLAIN_L)

/* The sweep of @p v under @p o into pts[], with a check (at @p file:@p line) that it runs. */
static kcs_sweep_summary sweep_at(const kcs_vehicle *v, const kcs_sweep_options *o,
                                  const char *file, int line)
{
    kcs_sweep_summary s;
    memset(&s, 0, sizeof s);
    kcs_error e;
    kcst_check_status(kcs_sweep_compute(pts, NPTS, &s, v, o, &e), KCS_OK, &e, file, line,
                      "kcs_sweep_compute");
    return s;
}
#define SWEEP(v, o) sweep_at((v), (o), __FILE__, __LINE__)



/* Per-wheel load transfer per unit ay (PHYSICS.md 5.2) of the plain vehicle, by hand. */
static void plain_lambda(const kcs_vehicle *v, double lam[2], double fz0[2])
{
    const double L = v->a_m + v->b_m, m = v->mass_kg;
    const double mf = m * v->b_m / L, mr = m * v->a_m / L;
    const double h1 = v->cg_height_m - (v->b_m * v->front.roll_centre_height_m +
                                        v->a_m * v->rear.roll_centre_height_m) / L;
    const double moment = m * h1 * (1.0 + G * v->roll.gradient_rad_per_mps2);
    const double rsd = v->roll.stiffness_distribution_front;
    lam[0] = (mf * v->front.roll_centre_height_m + rsd * moment) / v->front.track_m;
    lam[1] = (mr * v->rear.roll_centre_height_m + (1.0 - rsd) * moment) / v->rear.track_m;
    fz0[0] = 0.5 * mf * G;
    fz0[1] = 0.5 * mr * G;
}

static void test_closed_form_constant_radius(void)
{
    kcs_vehicle v = kcst_plain();
    kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
    o.radius_m = 87.3;
    o.ay_max_mps2 = 0.6 * G;
    o.ay_step_mps2 = 0.05 * G;
    const kcs_sweep_summary s = SWEEP(&v, &o);
    CHECK(s.n_points == 13);
    CHECK(s.stop == KCS_SWEEP_STOP_AY_MAX);
    const double L = PLAIN_L, mf = PLAIN_MF, mr = PLAIN_MR;
    const double K = mf / 101300.0 - mr / 93700.0; /* PHYSICS.md 3.2, K1 */
    double lam[2], fz0[2];
    plain_lambda(&v, lam, fz0);
    for (size_t i = 0; i < s.n_points; i++) {
        const kcs_sweep_point *p = &pts[i];
        const double A = 0.05 * G * (double)i;
        CHECK_REL(p->ay_mps2, A, 1e-14);
        CHECK_REL(p->speed_mps, sqrt(A * 87.3), 1e-14);
        /* Seed 001: delta = L/R + K ay; beta = b/R - alpha_r. */
        CHECK_REL(p->steer_rad, L / 87.3 + K * A, 1e-13);
        CHECK_REL(p->steering_wheel_angle_rad, 15.7 * (L / 87.3 + K * A), 1e-13);
        CHECK_ABS(p->sideslip_rad, 1.5819 / 87.3 - mr * A / 93700.0, 1e-15);
        CHECK_ABS(p->slip_rad[0], mf * A / 101300.0, 1e-15);
        CHECK_ABS(p->roll_rad, 3.71 * DEG / G * A, 1e-15);
        CHECK_REL(p->wheel_load_n[KCS_WHEEL_FRONT_OUTER], fz0[0] + lam[0] * A, 1e-13);
        CHECK_REL(p->wheel_load_n[KCS_WHEEL_FRONT_INNER], fz0[0] - lam[0] * A, 1e-13);
        CHECK_REL(p->wheel_load_n[KCS_WHEEL_REAR_OUTER], fz0[1] + lam[1] * A, 1e-13);
        CHECK_REL(p->wheel_load_n[KCS_WHEEL_REAR_INNER], fz0[1] - lam[1] * A, 1e-13);
        /* Load-independent tyres share the axle force equally. */
        CHECK_ABS(p->wheel_force_n[KCS_WHEEL_FRONT_OUTER], 0.5 * mf * A, 1e-10);
        CHECK_REL(p->k_tangent_rad_per_mps2, K, 1e-9);
        CHECK_REL(p->k_secant_rad_per_mps2, K, 1e-12);
        CHECK_REL(p->k_rad_per_mps2, K, 1e-13);
        CHECK(p->residual < 1e-9);
        CHECK_ABS(p->handling_rad, -K * A, 1e-15);
        CHECK(isinf(p->peak_force_n[0]));
    }
}

/* Load-sensitive tyres: the axle stiffness C(Fz0 + dFz) + C(Fz0 - dFz) per wheel by hand. */
static void test_load_sensitive_secant_tangent(void)
{
    kcs_vehicle v = kcst_plain();
    const double c1f = 0.2731 / DEG, c2f = -1.173e-5 / DEG, c1r = 0.2857 / DEG, c2r = -1.291e-5 / DEG;
    v.front.stiffness_model = v.rear.stiffness_model = KCS_STIFFNESS_COEFF;
    v.front.cornering_c1_per_rad = c1f;
    v.front.cornering_c2_per_rad_n = c2f;
    v.rear.cornering_c1_per_rad = c1r;
    v.rear.cornering_c2_per_rad_n = c2r;
    kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
    o.test = KCS_TEST_CONSTANT_SPEED;
    o.speed_mps = 23.7;
    o.ay_max_mps2 = 0.7 * G;
    o.ay_step_mps2 = 0.07 * G;
    const kcs_sweep_summary s = SWEEP(&v, &o);
    CHECK(s.n_points == 11);
    const double L = PLAIN_L, mf = PLAIN_MF, mr = PLAIN_MR;
    double lam[2], fz0[2];
    plain_lambda(&v, lam, fz0);
#define CT(c1, c2, fz) ((c1) * (fz) + (c2) * (fz) * (fz))
    for (size_t i = 1; i < s.n_points; i++) {
        const kcs_sweep_point *p = &pts[i];
        const double A = p->ay_mps2;
        const double cf = CT(c1f, c2f, fz0[0] + lam[0] * A) + CT(c1f, c2f, fz0[0] - lam[0] * A);
        const double cr = CT(c1r, c2r, fz0[1] + lam[1] * A) + CT(c1r, c2r, fz0[1] - lam[1] * A);
        const double secant = mf / cf - mr / cr;
        /* d/dA [A m/C(A)] = m/C - A m C'/C^2 with C' = 4 c2 lambda^2 A. */
        const double dcf = 4.0 * c2f * lam[0] * lam[0] * A, dcr = 4.0 * c2r * lam[1] * lam[1] * A;
        const double tangent = mf / cf - A * mf * dcf / (cf * cf) - (mr / cr - A * mr * dcr / (cr * cr));
        CHECK_REL(p->k_secant_rad_per_mps2, secant, 1e-12);
        CHECK_REL(p->k_tangent_rad_per_mps2, tangent, 1e-9);
        CHECK_REL(p->k_rad_per_mps2, tangent, 1e-12);
        /* Constant speed: delta = L A/U^2 + secant A (seed 001 with K(ay)). */
        CHECK_REL(p->steer_rad, L * A / (23.7 * 23.7) + secant * A, 1e-12);
        CHECK_REL(p->radius_m, 23.7 * 23.7 / A, 1e-13);
        CHECK_REL(p->tangent_stiffness_n_per_rad[0], cf, 1e-13);
    }
#undef CT
    /* At 0 g the straight line: no radius, no steer. */
    CHECK(isinf(pts[0].radius_m));
    CHECK_ABS(pts[0].steer_rad, 0.0, 0.0);
}

/* Seed 001 handling diagram: d(ay/g)/d(L/R - delta) = -1/K2 with K2 in rad/g. */
static void test_handling_diagram(void)
{
    kcs_vehicle v = kcst_plain();
    kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
    o.test = KCS_TEST_CONSTANT_SPEED;
    o.speed_mps = 31.3;
    o.ay_max_mps2 = 0.4 * G;
    const kcs_sweep_summary s = SWEEP(&v, &o);
    CHECK(s.n_points == 41);
    const double L = 1.1273 + 1.5819, m = 1493.7;
    const double K2 = (m * 1.5819 / L / 101300.0 - m * 1.1273 / L / 93700.0) * G;
    const kcs_sweep_point *p = &pts[10], *q = &pts[30];
    double slope = (q->ay_mps2 - p->ay_mps2) / G / (q->handling_rad - p->handling_rad);
    CHECK_REL(slope, -1.0 / K2, 1e-10);
    /* Constant-speed test: K = d(delta)/d(ay) - L/U^2 (PHYSICS.md 3.3). */
    double dd = (q->steer_rad - p->steer_rad) / (q->ay_mps2 - p->ay_mps2);
    CHECK_REL(dd - L / (31.3 * 31.3), K2 / G, 1e-10);
}

static void test_constant_steer(void)
{
    kcs_vehicle v = kcst_plain();
    kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
    o.test = KCS_TEST_CONSTANT_STEER;
    o.steering_wheel_angle_rad = 15.0 * DEG;
    o.ay_max_mps2 = 1.2 * G;
    o.speed_max_mps = 1e4;
    const kcs_sweep_summary s = SWEEP(&v, &o);
    const double L = 1.1273 + 1.5819, m = 1493.7;
    const double K = m * 1.5819 / L / 101300.0 - m * 1.1273 / L / 93700.0;
    const double delta = 15.0 * DEG / 15.7;
    CHECK(K > 0.0);
    /* Understeer: the angle holds at most delta/K, approached as U -> infinity. */
    CHECK(s.stop == KCS_SWEEP_STOP_STEER);
    CHECK(s.limiting_axle == -1);
    CHECK_REL(s.limit_ay_mps2, delta / K, 1e-9);
    CHECK(s.n_points == (size_t)floor(delta / K / (0.01 * G)) + 1);
    CHECK_REL(pts[0].curvature_per_m, delta / L, 1e-14);
    for (size_t i = 1; i < s.n_points; i++) {
        const kcs_sweep_point *p = &pts[i];
        /* delta = L A/U^2 + K A  =>  U^2 = L A / (delta - K A). */
        CHECK_REL(p->speed_mps, sqrt(L * p->ay_mps2 / (delta - K * p->ay_mps2)), 1e-11);
        CHECK_REL(p->steer_rad, delta, 1e-13);
    }
    /* Constant steer: K = -L d(1/R)/d(ay) (PHYSICS.md 3.3). */
    const kcs_sweep_point *p = &pts[5], *q = &pts[25];
    CHECK_REL(-L * (q->curvature_per_m - p->curvature_per_m) / (q->ay_mps2 - p->ay_mps2), K, 1e-10);
}

/* The sweep against the core calculator and the GSL hybrids solve, linear tyres. */
static void test_linear_matches_core(void)
{
    kcs_vehicle v = kcst_sedan();
    kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
    o.ay_max_mps2 = 0.6 * G;
    kcs_sweep_summary s;
    kcs_error e;
    CHECK_OK(kcs_sweep_compute(pts, NPTS, &s, &v, &o, &e), &e);
    CHECK(s.n_points == 61);
    kcs_budget b0;
    CHECK_OK(kcs_budget_compute(&b0, &v, 0.0, &e), &e);
    /* Small ay: the numerical slopes of the per-wheel solve are the linear budget. */
    CHECK_REL(pts[0].k_numeric_rad_per_mps2, b0.k_rad_per_mps2, 1e-8);
    CHECK_REL(pts[1].k_numeric_rad_per_mps2, pts[1].k_rad_per_mps2, 1e-9);
    CHECK_REL(pts[1].df_numeric_rad_per_mps2, pts[1].df_rad_per_mps2, 1e-9);
    CHECK_REL(pts[1].dr_numeric_rad_per_mps2, pts[1].dr_rad_per_mps2, 1e-9);
    CHECK_REL(pts[0].k_rad_per_mps2, b0.k_rad_per_mps2, 1e-15);
    for (int r = 0; r < KCS_ROW_COUNT; r++) {
        CHECK_REL(pts[0].front[r] + 1.0, b0.front[r] + 1.0, 1e-15);
        CHECK_REL(pts[0].rear[r] + 1.0, b0.rear[r] + 1.0, 1e-15);
    }
    const size_t idx[] = {1, 5, 30, 55};
    for (size_t k = 0; k < sizeof idx / sizeof idx[0]; k++) {
        const kcs_sweep_point *p = &pts[idx[k]];
        kcs_reconcile_turn ss;
        CHECK_OK(kcs_reconcile_solve_turn(&ss, &v, p->ay_mps2, 100.0, p->speed_mps, &e), &e);
        CHECK_REL(p->steer_rad, ss.steer_rad, 1e-9);
        CHECK_REL(p->sideslip_rad, ss.sideslip_rad, 1e-8);
        CHECK_REL(p->axle_force_n[0], ss.front_force_n, 1e-9);
        CHECK_REL(p->effective_slip_rad[1], ss.rear_effective_slip_rad, 1e-9);
        CHECK_REL(p->torsion_bar_torque_nm, ss.torsion_bar_torque_nm, 1e-9);
        CHECK(p->residual < 1e-7);
        kcs_budget b;
        CHECK_OK(kcs_budget_compute_at(&b, &v, p->ay_mps2, p->speed_mps, &e), &e);
        CHECK_REL(p->k_rad_per_mps2, b.k_rad_per_mps2, 1e-15);
        CHECK_REL(p->k_tangent_rad_per_mps2, b.k_rad_per_mps2, 1e-7);
        /* Steering-wheel angle: N delta = N (rack steer) + torsion-bar wind-up. */
        kcs_steering_point sp;
        CHECK_OK(kcs_steering_solve(&sp, &v, p->axle_force_n[0], p->speed_mps, &e), &e);
        CHECK_REL(p->steering_wheel_angle_rad, 15.37 * p->rack_steer_rad + sp.wind_up_rad, 1e-12);
        /* Per-wheel forces sum to the axle force. */
        CHECK_REL(p->wheel_force_n[0] + p->wheel_force_n[1], p->axle_force_n[0], 1e-12);
        CHECK_REL(p->wheel_force_n[2] + p->wheel_force_n[3], p->axle_force_n[1], 1e-12);
    }
    kcst_note("linear full vehicle: K(0) %.6f deg/g, residual max %.2e", b0.k_rad_per_mps2 * G / DEG,
              s.max_residual);
}

/* kcs_budget__compute_tangent() with the linear tyre's tangent is kcs_budget_compute_at(). */
static void test_tangent_budget_is_linear_budget(void)
{
    kcs_vehicle v = kcst_sedan();
    const double A = 0.47 * G, U = 21.3;
    kcs_budget b, t;
    kcs_error e;
    CHECK_OK(kcs_budget_compute_at(&b, &v, A, U, &e), &e);
    kcs_sweep_point p;
    CHECK_OK(kcs_sweep_point_compute(&p, &v, A, U * U / A, U, 0.0, &e), &e);
    /* xlt = alpha dC/dA; alpha from the point's tyre slip. */
    const double ct[2] = {b.front_axle.cornering_stiffness_ref_n_per_rad,
                          b.rear_axle.cornering_stiffness_ref_n_per_rad};
    double lam[2] = {b.front_axle.load_transfer_n_per_mps2, b.rear_axle.load_transfer_n_per_mps2};
    double xlt[2] = {p.slip_rad[0] * 4.0 * -1.137e-5 / DEG * lam[0] * lam[0] * A,
                     p.slip_rad[1] * 4.0 * -1.213e-5 / DEG * lam[1] * lam[1] * A};
    CHECK_OK(kcs_budget__compute_tangent(&t, &v, A, U, ct, xlt, &e), &e);
    for (int r = 0; r < KCS_ROW_COUNT; r++) {
        CHECK_REL(t.front[r] + 1.0, b.front[r] + 1.0, 1e-14);
        CHECK_REL(t.rear[r] + 1.0, b.rear[r] + 1.0, 1e-14);
    }
    CHECK_REL(t.k_rad_per_mps2, b.k_rad_per_mps2, 1e-11);
    CHECK_REL(p.tangent_stiffness_n_per_rad[0], ct[0], 1e-13);
}


static void test_mf_limit_closed_form(void)
{
    kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
    kcs_sweep_summary s;
    kcs_error e;
    const double L = 1.1273 + 1.5819, m = 1493.7, mf = m * 1.5819 / L;
    kcs_vehicle v = kcst_mf_plain(0.873, 0.931);
    CHECK(kcs_sweep_saturating(&v));
    CHECK_OK(kcs_sweep_compute(pts, NPTS, &s, &v, &o, &e), &e);
    CHECK(s.stop == KCS_SWEEP_STOP_SATURATION);
    CHECK(s.limiting_axle == 0); /* plough */
    CHECK_REL(s.limit_ay_mps2, 0.873 * G, 1e-9);
    CHECK(s.n_points == 88);     /* 0 ... 0.87 g */
    CHECK_REL(pts[50].peak_force_n[0], 0.873 * mf * G, 1e-9);
    CHECK(s.max_residual < 1e-6);
    v = kcst_mf_plain(0.947, 0.911);
    CHECK_OK(kcs_sweep_compute(pts, NPTS, &s, &v, &o, &e), &e);
    CHECK(s.stop == KCS_SWEEP_STOP_SATURATION);
    CHECK(s.limiting_axle == 1); /* spin */
    CHECK_REL(s.limit_ay_mps2, 0.911 * G, 1e-9);
    /* Beyond the limit a single point has no steady state. */
    kcs_sweep_point p;
    CHECK_STATUS(kcs_sweep_point_compute(&p, &v, 0.92 * G, 100.0, 30.0, 0.0, &e), KCS_EINFEASIBLE, &e);
    CHECK(strstr(e.message, "rear") != NULL && strstr(e.message, "spin") != NULL);
}

/* An independent Magic Formula for the brute-force limit. */
static double mf_force(double alpha, double fz, double c1, double c2, double mu0, double sens,
                       double fzn, double C, double E)
{
    double D = mu0 * (1.0 + sens * (fz - fzn) / fzn) * fz;
    double B = (c1 * fz + c2 * fz * fz) / (C * D);
    double x = B * alpha;
    return D * sin(C * atan(x - E * (x - atan(x))));
}

typedef struct mf_axle_case {
    double c1, c2, mu0, sens, C, E, fz0, lam, F, cam_k, gp, gy;
} mf_axle_case;

/* Most the axle gives at A: scan, then golden-section refinement. */
static double capacity(const mf_axle_case *c, double A)
{
    double fo = c->fz0 + c->lam * A, fi = c->fz0 - c->lam * A;
    double best = 0.0, at = 0.0;
    for (int k = 1; k <= 4000; k++) {
        double a = 0.6 * k / 4000.0;
        double f = mf_force(a, fo, c->c1, c->c2, c->mu0, c->sens, c->fz0, c->C, c->E) +
                   mf_force(a, fi, c->c1, c->c2, c->mu0, c->sens, c->fz0, c->C, c->E);
        if (f > best) {
            best = f;
            at = a;
        }
    }
    double lo = at - 0.6 / 4000.0, hi = at + 0.6 / 4000.0;
    const double gr = 0.5 * (sqrt(5.0) - 1.0);
    for (int it = 0; it < 80; it++) {
        double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo);
        double f1 = mf_force(x1, fo, c->c1, c->c2, c->mu0, c->sens, c->fz0, c->C, c->E) +
                    mf_force(x1, fi, c->c1, c->c2, c->mu0, c->sens, c->fz0, c->C, c->E);
        double f2 = mf_force(x2, fo, c->c1, c->c2, c->mu0, c->sens, c->fz0, c->C, c->E) +
                    mf_force(x2, fi, c->c1, c->c2, c->mu0, c->sens, c->fz0, c->C, c->E);
        if (f1 > f2)
            hi = x2;
        else
            lo = x1;
        best = fmax(best, fmax(f1, f2));
    }
    return best;
}

/* Force the tyres must give: F A plus the camber thrust of both wheels, k (Fz_o + Fz_i) gamma. */
static double margin(const mf_axle_case *c, double A, double kp)
{
    double gamma = c->gp * kp * A + c->gy * 0.5 * c->F * A;
    return capacity(c, A) - (c->F * A + c->cam_k * 2.0 * c->fz0 * gamma);
}

static void test_mf_limit_brute_force(void)
{
    kcs_vehicle v = kcst_plain();
    v.cg_height_m = 0.47;
    const double c1[2] = {0.2713 / DEG, 0.2789 / DEG}, c2[2] = {-1.137e-5 / DEG, -1.213e-5 / DEG};
    const double mu[2] = {0.983, 1.017}, sens[2] = {-0.137, -0.113}, C[2] = {1.33, 1.41};
    const double E[2] = {-0.47, 0.19}, k[2] = {0.0117 / DEG, 0.0093 / DEG};
    const double gp[2] = {0.8312, 0.6117}, gy[2] = {0.2417 * DEG / 1000.0, 0.1913 * DEG / 1000.0};
    kcs_axle *ax[2] = {&v.front, &v.rear};
    for (int i = 0; i < 2; i++) {
        ax[i]->stiffness_model = KCS_STIFFNESS_COEFF;
        ax[i]->cornering_c1_per_rad = c1[i];
        ax[i]->cornering_c2_per_rad_n = c2[i];
        ax[i]->camber_model = KCS_CAMBER_COEFF;
        ax[i]->camber_coefficient_per_rad = k[i];
        ax[i]->roll_camber = gp[i];
        ax[i]->lateral_force_camber_rad_per_n = gy[i];
        ax[i]->roll_steer = i ? -0.0483 : 0.0417;
        kcs_magic_formula mf = {1, mu[i], sens[i], 0.0, C[i], E[i]};
        ax[i]->magic_formula = mf;
    }
    v.front.pneumatic_trail_m = 0.0271;
    v.rear.pneumatic_trail_m = 0.0243;
    kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
    kcs_sweep_summary s;
    kcs_error e;
    CHECK_OK(kcs_sweep_compute(pts, NPTS, &s, &v, &o, &e), &e);
    CHECK(s.stop == KCS_SWEEP_STOP_SATURATION);
    const double L = 1.1273 + 1.5819, m = 1493.7, pf = 0.0271, pr = 0.0243;
    double lam[2], fz0[2];
    plain_lambda(&v, lam, fz0);
    const double F[2] = {m * (1.5819 + pr) / (L + pr - pf), m * (1.1273 - pf) / (L + pr - pf)};
    const double kp = v.roll.gradient_rad_per_mps2;
    double lim[2];
    for (int i = 0; i < 2; i++) {
        mf_axle_case c = {c1[i], c2[i], mu[i], sens[i], C[i], E[i], fz0[i], lam[i], F[i], k[i], gp[i], gy[i]};
        double lo = 0.3 * G, hi = 1.5 * G;
        CHECK(margin(&c, lo, kp) > 0.0 && margin(&c, hi, kp) < 0.0);
        for (int it = 0; it < 60; it++) {
            double mid = 0.5 * (lo + hi);
            if (margin(&c, mid, kp) > 0.0)
                lo = mid;
            else
                hi = mid;
        }
        lim[i] = 0.5 * (lo + hi);
    }
    const int first = lim[1] < lim[0];
    kcst_note("brute force: front %.6f g, rear %.6f g; sweep %.6f g (%s)", lim[0] / G, lim[1] / G,
              s.limit_ay_mps2 / G, s.limiting_axle ? "rear" : "front");
    CHECK(s.limiting_axle == first);
    CHECK_REL(s.limit_ay_mps2, lim[first], 1e-8);
    CHECK(s.max_residual < 1e-6);
    /* The capacity reported at a point is the scanned one. */
    mf_axle_case cf = {c1[0], c2[0], mu[0], sens[0], C[0], E[0], fz0[0], lam[0], F[0], k[0], gp[0], gy[0]};
    const kcs_sweep_point *p = &pts[60];
    double gamma = gp[0] * kp * p->ay_mps2 + gy[0] * 0.5 * F[0] * p->ay_mps2;
    CHECK_REL(p->peak_force_n[0], capacity(&cf, p->ay_mps2) - k[0] * 2.0 * fz0[0] * gamma, 1e-10);
    /* At 0 g the saturating tyre is the linear one: the rows are the linear budget's. */
    kcs_vehicle lin = v;
    lin.front.magic_formula.enabled = lin.rear.magic_formula.enabled = 0;
    kcs_budget b;
    CHECK_OK(kcs_budget_compute(&b, &lin, 0.0, &e), &e);
    for (int r = 0; r < KCS_ROW_COUNT; r++) {
        CHECK_REL(pts[0].front[r] + 1.0, b.front[r] + 1.0, 1e-14);
        CHECK_REL(pts[0].rear[r] + 1.0, b.rear[r] + 1.0, 1e-14);
    }
    /* Saturation adds compliance as the limit nears, at the limiting axle. */
    const kcs_sweep_point *last = &pts[s.n_points - 1];
    CHECK(last->saturation_rad_per_mps2[first] > 0.0);
    CHECK(last->k_tangent_rad_per_mps2 > pts[s.n_points / 2].k_tangent_rad_per_mps2 || first == 1);
}

/*
 * The reconciliation bound docs/sweep.md states, over every bundled design and test at two
 * steps: within 0.01 g of the limit the residual stays below 1e-7 (the difference step
 * shrinks with the distance to it; it was 2.8e-4 at 0.92 g for sedan-nonlinear), and
 * everywhere below 2e-5 (first-order differences where a point falls within the step of
 * a curvature jump of a tabulated curve).
 */
static void test_residual_bound(void)
{
    static const char *designs[] = {"arbitrary-neutral", "arbitrary-oversteer", "arbitrary-understeer",
                                    "buick-1949", "ferrari-monza", "sedan-nonlinear", "sedan"};
    static kcs_sweep_point many[600];
    const double steps[] = {0.01, 0.0037};
    double worst = 0.0, worst_near = 0.0;
    for (size_t k = 0; k < sizeof designs / sizeof designs[0]; k++) {
        char rel[128];
        snprintf(rel, sizeof rel, "designs/%s.yaml", designs[k]);
        kcs_design *d = kcst_load_design(rel);
        if (!d)
            continue;
        for (int t = 0; t < 3; t++) {
            if (t == KCS_TEST_CONSTANT_STEER && !(kcs_steering_ratio(&kcs_design_vehicle(d)->steering) > 0.0))
                continue; /* the seed designs have no steering */
            for (int j = 0; j < 2; j++) {
                kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
                o.test = (kcs_sweep_test)t;
                o.ay_max_mps2 = 1.5 * G;
                o.ay_step_mps2 = steps[j] * G;
                kcs_sweep_summary sum;
                kcs_error e;
                CHECK_OK(kcs_sweep_compute(many, 600, &sum, kcs_design_vehicle(d), &o, &e), &e);
                for (size_t i = 0; i < sum.n_points; i++) {
                    const double r = many[i].residual;
                    const int near = sum.limit_ay_mps2 > 0.0 && isfinite(sum.limit_ay_mps2) &&
                                     sum.limit_ay_mps2 - many[i].ay_mps2 < 0.01 * G;
                    CHECK(r < 2e-5 && (!near || r < 1e-7));
                    if (!(r < 2e-5 && (!near || r < 1e-7)))
                        kcst_note("%s test %d step %g g: residual %.3g at %.5f g (limit %.5f g)", designs[k],
                                  t, steps[j], r, many[i].ay_mps2 / G, sum.limit_ay_mps2 / G);
                    worst = fmax(worst, r);
                    if (near)
                        worst_near = fmax(worst_near, r);
                }
            }
        }
        kcs_design_free(d);
    }
    kcst_note("largest residual %.3g; within 0.01 g of a limit %.3g", worst, worst_near);
}

/* The worst residual of a sweep at @p ax over every point, and over those more than 0.01 g
 * below the limit (*far). */
static double ax_sweep_residual(const kcs_vehicle *v, int test, double ax, double *far)
{
    static kcs_sweep_point axp[200];
    kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
    o.test = (kcs_sweep_test)test;
    o.ay_max_mps2 = 1.5 * G;
    o.ax_mps2 = ax;
    kcs_sweep_summary sum;
    kcs_error e;
    *far = (double)NAN;
    CHECK_OK(kcs_sweep_compute(axp, 200, &sum, v, &o, &e), &e);
    double worst = 0.0, w_far = 0.0;
    for (size_t i = 0; i < sum.n_points; i++) {
        const int near = sum.limit_ay_mps2 > 0.0 && isfinite(sum.limit_ay_mps2) &&
                         sum.limit_ay_mps2 - axp[i].ay_mps2 < 0.01 * G;
        worst = fmax(worst, axp[i].residual);
        if (!near)
            w_far = fmax(w_far, axp[i].residual);
    }
    *far = w_far;
    return sum.n_points ? worst : (double)NAN;
}

/*
 * At ax = +-0.2 g the sweep meets the bound of ax = 0 (test_residual_bound: below 2e-5)
 * on every test: sedan-nonlinear (saturating tyres: the tangent budget at the point's
 * steer with the traction rows at that tangent; it was 0.93 at +0.2 g and 0.18 at -0.2 g
 * with tractive_aligning and tractive_lateral left in the residual), sedan (FWD) and
 * coupe-rwd. sedan-measured (property files) has the residual of the file's Mz against
 * the budget's zero-slip trail at ax = 0 already (docs/tyre-mf.md: up to 5e-2 here, 1.4e-2
 * at constant steer), which grows with the front load under braking: more than 0.01 g
 * below the limit it stays under 0.1 (it was 0.71 at +0.2 g and 1.07 at -0.2 g).
 */
static void test_residual_bound_ax(void)
{
    static const char *designs[] = {"sedan-nonlinear", "sedan", "coupe-rwd", "sedan-measured"};
    for (size_t k = 0; k < 4; k++) {
        char rel[128];
        snprintf(rel, sizeof rel, "designs/%s.yaml", designs[k]);
        kcs_design *d = kcst_load_design(rel);
        CHECK(d != NULL);
        if (!d)
            continue;
        const kcs_vehicle *v = kcs_design_vehicle(d);
        for (int t = 0; t < 3; t++) {
            double far0, far;
            ax_sweep_residual(v, t, 0.0, &far0);
            for (int j = -1; j <= 1; j += 2) {
                const double r = ax_sweep_residual(v, t, 0.2 * j * G, &far);
                kcst_note("%s test %d ax %+.1f g: residual %.3g (%.3g below limit - 0.01 g; "
                          "ax = 0: %.3g)", designs[k], t, 0.2 * j, r, far, far0);
                if (k < 3)
                    CHECK(r < 2e-5);
                else
                    CHECK(far < 0.1);
            }
        }
        kcs_design_free(d);
    }
}

/* e = delta - L/R of the point at (A, U) on radius R, at ax. */
static double e_at(const kcs_vehicle *v, double A, double ax, double R, double U)
{
    kcs_sweep_point p;
    kcs_error e;
    CHECK_OK(kcs_sweep_point_compute_ax(&p, v, A, ax, R, U, 0.0, &e), &e);
    return p.steer_rad - p.ackermann_steer_rad;
}

/*
 * sedan-nonlinear braking at -0.2 g, constant radius 100 m: the 0 g tangent sat ~1 % under
 * the right-hand ones. Why: at 0 g the rack carries the front force of Fx_f delta, and the
 * speed-sensitive assist makes e(0, U) depend on U; along the test (U = sqrt(ay R)) the
 * slope is the fixed-speed K plus (de/dU) R/(2U), which grows without bound as ay -> 0.
 * Checked here with de/dU from central differences in U written in the test; the 0 g point
 * takes the fixed-speed gradient (no path tangent exists there).
 */
static void test_ax_zero_g_tangent(void)
{
    LOAD_OR_RETURN(d, v, "designs/sedan-nonlinear.yaml");
    const double R = 100.0, du = 1e-3;
    for (int j = -1; j <= 1; j += 2) {
        const double ax = 0.2 * j * G;
        /* the cause: e(0, U) moves with U at ax != 0, not at ax = 0 */
        const double de0 = (e_at(v, 0.0, ax, R, 1.0 + du) - e_at(v, 0.0, ax, R, 1.0 - du)) / (2 * du);
        const double dz = (e_at(v, 0.0, 0.0, R, 1.0 + du) - e_at(v, 0.0, 0.0, R, 1.0 - du)) / (2 * du);
        kcst_note("ax %+.1f g: de/dU at 0 g %.3g rad/(m/s) (ax = 0: %.3g)", 0.2 * j, de0, dz);
        CHECK(fabs(de0) > 1e-7 && fabs(dz) < 1e-12);
        kcs_sweep_point zp[8];
        kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
        o.ax_mps2 = ax;
        o.radius_m = R;
        o.ay_step_mps2 = 0.001 * G;
        o.ay_max_mps2 = 0.007 * G;
        kcs_sweep_summary sum;
        kcs_error e;
        CHECK_OK(kcs_sweep_compute(zp, 8, &sum, v, &o, &e), &e);
        CHECK(sum.n_points == 8);
        CHECK(zp[0].k_tangent_rad_per_mps2 == zp[0].k_numeric_rad_per_mps2);
        CHECK_REL(zp[0].k_tangent_rad_per_mps2, zp[0].k_rad_per_mps2, 1e-9);
        for (size_t i = 1; i < sum.n_points; i++) {
            const double A = zp[i].ay_mps2, U = sqrt(A * R);
            const double dedu = (e_at(v, A, ax, R, U + du) - e_at(v, A, ax, R, U - du)) / (2 * du);
            CHECK_REL(zp[i].k_tangent_rad_per_mps2, zp[i].k_numeric_rad_per_mps2 + dedu * R / (2 * U),
                      1e-5);
        }
    }
    kcs_design_free(d);
}

static void test_tables(void)
{
    kcs_vehicle v = kcst_plain();
    kcs_curve *c = &v.front.roll_steer_table;
    static const double roll[] = {0, 1, 2, 3, 4.5, 6};
    static const double steer[] = {0, 0.041, 0.087, 0.139, 0.229, 0.337};
    c->n = 6;
    for (int i = 0; i < 6; i++) {
        c->x[i] = roll[i] * DEG;
        c->y[i] = steer[i] * DEG;
    }
    kcs_curve_prepare(c);
    kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
    const kcs_sweep_summary s = SWEEP(&v, &o);
    const double kp = v.roll.gradient_rad_per_mps2;
    for (size_t i = 0; i < s.n_points; i += 7) {
        const kcs_sweep_point *p = &pts[i];
        double slope, y = kcs_curve_eval_odd(c, kp * p->ay_mps2, &slope);
        CHECK_REL(p->kc_steer_rad[0] + 1.0, y + 1.0, 1e-15);
        CHECK_REL(p->front[KCS_ROW_ROLL_STEER], slope * kp, 1e-14);
        CHECK(p->residual < 1e-7);
    }
}

static void test_wheel_lift(void)
{
    kcs_vehicle v = kcst_plain();
    v.cg_height_m = 0.93;
    double lam[2], fz0[2];
    plain_lambda(&v, lam, fz0);
    const double lift_f = fz0[0] / lam[0], lift_r = fz0[1] / lam[1];
    const int first = lift_r < lift_f;
    CHECK(fmin(lift_f, lift_r) < 0.8 * G);
    kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
    const kcs_sweep_summary s = SWEEP(&v, &o);
    CHECK(s.stop == KCS_SWEEP_STOP_WHEEL_LIFT);
    CHECK(s.limiting_axle == first);
    CHECK_REL(s.limit_ay_mps2, fmin(lift_f, lift_r), 1e-11);
    CHECK(strstr(s.message, first ? "rear" : "front") != NULL);
}

static void test_errors(void)
{
    kcs_vehicle v = kcst_plain();
    kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
    kcs_sweep_summary s;
    kcs_error e;
    o.ay_step_mps2 = 0.0;
    CHECK_STATUS(kcs_sweep_compute(pts, NPTS, &s, &v, &o, &e), KCS_EINVAL, &e);
    o = (kcs_sweep_options)KCS_SWEEP_OPTIONS_INIT;
    o.version = 7;
    CHECK_STATUS(kcs_sweep_compute(pts, NPTS, &s, &v, &o, &e), KCS_EINVAL, &e);
    o = (kcs_sweep_options)KCS_SWEEP_OPTIONS_INIT;
    CHECK_STATUS(kcs_sweep_compute(pts, 0, &s, &v, &o, &e), KCS_EINVAL, &e);
    o.test = KCS_TEST_CONSTANT_SPEED;
    o.speed_mps = -3.0;
    CHECK_STATUS(kcs_sweep_compute(pts, NPTS, &s, &v, &o, &e), KCS_EINVAL, &e);
    o = (kcs_sweep_options)KCS_SWEEP_OPTIONS_INIT;
    o.test = KCS_TEST_CONSTANT_STEER;
    v.steering.ratio = 0.0;
    CHECK_STATUS(kcs_sweep_compute(pts, NPTS, &s, &v, &o, &e), KCS_EINVAL, &e);
    CHECK(strstr(e.message, "steering ratio") != NULL);
    v = kcst_plain();
    /* A full array is a stop, not an error. */
    o = (kcs_sweep_options)KCS_SWEEP_OPTIONS_INIT;
    CHECK_OK(kcs_sweep_compute(pts, 7, &s, &v, &o, &e), &e);
    CHECK(s.stop == KCS_SWEEP_STOP_CAPACITY && s.n_points == 7);
    CHECK(kcs_sweep_capacity(&v, &o) == 81);
    /* Constant radius: the speed limit ends the test. */
    o.radius_m = 2000.0;
    o.speed_max_mps = 50.0;
    CHECK_OK(kcs_sweep_compute(pts, NPTS, &s, &v, &o, &e), &e);
    CHECK(s.stop == KCS_SWEEP_STOP_SPEED);
    CHECK(s.n_points == (size_t)floor(50.0 * 50.0 / 2000.0 / (0.01 * G)) + 1);
    kcs_sweep_point p;
    CHECK_STATUS(kcs_sweep_point_compute(&p, &v, -1.0, 100.0, 10.0, 0.0, &e), KCS_EINVAL, &e);
    CHECK_STATUS(kcs_sweep_point_compute(&p, &v, 1.0, 0.0, 10.0, 0.0, &e), KCS_EINVAL, &e);
    CHECK_STR(kcs_sweep_test_name(KCS_TEST_CONSTANT_STEER), "constant-steer");
    CHECK_STR(kcs_sweep_stop_name(KCS_SWEEP_STOP_SATURATION), "saturation");
}

/* The stop flag abandons a sweep (KCS_EINTR), and a cleared flag lets it run. */
static void test_stop_flag(void)
{
    kcs_vehicle v = kcst_plain();
    kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
    o.radius_m = 87.3;
    kcs_sweep_summary s;
    kcs_error e;
    static volatile sig_atomic_t flag = 1;
    kcs_stop_flag_set(&flag);
    CHECK_STATUS(kcs_sweep_compute(pts, NPTS, &s, &v, &o, &e), KCS_EINTR, &e);
    CHECK_STR(e.message, "interrupted");
    flag = 0;
    CHECK_OK(kcs_sweep_compute(pts, NPTS, &s, &v, &o, &e), &e);
    kcs_stop_flag_set(NULL);
}

int main(void)
{
    gsl_set_error_handler_off();
    static const kcst_case cases[] = {
        {"constant radius: closed-form 2-DOF steady state", test_closed_form_constant_radius},
        {"load-sensitive tyres: secant and tangent K by hand", test_load_sensitive_secant_tangent},
        {"handling diagram slope -1/K2 (seed 001)", test_handling_diagram},
        {"constant steer: speed and asymptotic ay in closed form", test_constant_steer},
        {"linear tyres reproduce the budget and the GSL solve", test_linear_matches_core},
        {"tangent budget with the linear tangent is the budget", test_tangent_budget_is_linear_budget},
        {"Magic Formula limit mu g, plough and spin", test_mf_limit_closed_form},
        {"Magic Formula limit against a brute-force scan", test_mf_limit_brute_force},
        {"tabulated roll steer", test_tables},
        {"reconciliation residual within the documented bound, bundled designs", test_residual_bound},
        {"the same bound at ax = +-0.2 g (traction rows at the tangent stiffness)",
         test_residual_bound_ax},
        {"0 g tangent at ax: the speed term of the constant-radius path", test_ax_zero_g_tangent},
        {"inner wheel lift", test_wheel_lift},
        {"invalid options and stops", test_errors},
        {"stop flag", test_stop_flag},
        {NULL, NULL},
    };
    return kcst_run(cases);
}
