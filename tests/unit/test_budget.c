/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the linear understeer budget (src/model/budget.c) and its reconciliation
 * (src/steady/reconcile.c). Every row is recomputed here by hand in engineering units (N, kN,
 * deg, N/deg, deg/kN) from the formulas of DESIGN.md and PHYSICS.md 5, so a slip of
 * radians, a factor 2 between wheel and axle, or a dropped term cannot pass.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include <kcsteer/kcsteer.h>

#include "kcstest.h"

#define G 9.80665
#define PI 3.14159265358979323846
#define DEG (PI / 180.0)


/* rad/(m/s^2) -> deg/g */
static double dg(double x)
{
    return x * G / DEG;
}

/* Hand values shared by the cases, engineering units. */
typedef struct hand {
    double W, Wf, Wr, L;              /* N, m */
    double Cf, Cr;                    /* axle N/deg at static load */
    double Cgf, Cgr;                  /* camber/cornering stiffness ratio */
    double Kp;                        /* deg/g */
    double Kss;                       /* N*m/deg, at 0 g */
} hand;

static hand hand_values(const kcs_vehicle *v)
{
    hand h;
    h.L = 1.0731 + 1.6842;
    h.W = 1587.3 * G;
    h.Wf = h.W * 1.6842 / h.L;
    h.Wr = h.W * 1.0731 / h.L;
    double fzf = h.Wf / 2.0, fzr = h.Wr / 2.0;
    double cft = 0.2713 * fzf - 1.137e-5 * fzf * fzf; /* N/deg per tyre */
    double crt = 0.2789 * fzr - 1.213e-5 * fzr * fzr;
    h.Cf = 2.0 * cft;
    h.Cr = 2.0 * crt;
    h.Cgf = 0.0117 * fzf / cft;
    h.Cgr = 43.7 / crt;
    /* Roll gradient with the gravity term: phi/A = W h1 / (Kphi - W h1) per rad. */
    double h1 = 0.5437 - (1.6842 * 0.0713 + 1.0731 * 0.1137) / h.L;
    double kphi_deg = 1323.7 + 781.3;
    h.Kp = h.W * h1 / (kphi_deg - h.W * h1 * DEG);
    /* Kingpin stiffness: N^2 K_tb (1 + r_p A_p dP/dT), dP/dT at 0 = first secant 0.05 MPa/N*m. */
    double rp = 0.0487 / (2.0 * PI);
    h.Kss = 15.37 * 15.37 * 1.513 * (1.0 + rp * 797e-6 * 0.05e6);
    (void)v;
    return h;
}

static void test_rows_by_hand(void)
{
    kcs_vehicle v = kcst_sedan();
    kcs_budget b;
    kcs_error e;
    CHECK_OK(kcs_budget_compute(&b, &v, 0.0, &e), &e);
    hand h = hand_values(&v);
    const double eps = 1e-10;
    CHECK_REL(dg(b.roll_gradient_rad_per_mps2), h.Kp, eps);
    CHECK_REL(dg(b.front[KCS_ROW_TYRE]), h.Wf / h.Cf, eps);
    CHECK_REL(dg(b.rear[KCS_ROW_TYRE]), h.Wr / h.Cr, eps);
    CHECK_ABS(dg(b.front[KCS_ROW_LOAD_TRANSFER]), 0.0, 1e-15);
    CHECK_ABS(dg(b.rear[KCS_ROW_LOAD_TRANSFER]), 0.0, 1e-15);
    CHECK_REL(dg(b.front[KCS_ROW_ROLL_STEER]), 0.0417 * h.Kp, eps);
    CHECK_REL(dg(b.rear[KCS_ROW_ROLL_STEER]), -0.0483 * h.Kp, eps);
    CHECK_REL(dg(b.front[KCS_ROW_ROLL_CAMBER]), h.Cgf * 0.8312 * h.Kp, eps);
    CHECK_REL(dg(b.rear[KCS_ROW_ROLL_CAMBER]), h.Cgr * 0.6117 * h.Kp, eps);
    /* Per wheel, parallel load case: each wheel carries half the axle force per g. */
    CHECK_REL(dg(b.front[KCS_ROW_LATERAL_FORCE_STEER]), 0.0337 * (h.Wf / 1000.0) / 2.0, eps);
    CHECK_REL(dg(b.rear[KCS_ROW_LATERAL_FORCE_STEER]), -0.0231 * (h.Wr / 1000.0) / 2.0, eps);
    CHECK_REL(dg(b.front[KCS_ROW_LATERAL_FORCE_CAMBER]), h.Cgf * 0.2417 * (h.Wf / 1000.0) / 2.0, eps);
    CHECK_REL(dg(b.rear[KCS_ROW_LATERAL_FORCE_CAMBER]), h.Cgr * 0.1913 * (h.Wr / 1000.0) / 2.0, eps);
    CHECK_REL(dg(b.front[KCS_ROW_ALIGNING_TORQUE_STEER]), 0.2683 * (h.Wf / 2.0 * 0.0271) / 100.0, eps);
    CHECK_REL(dg(b.rear[KCS_ROW_ALIGNING_TORQUE_STEER]), 0.0817 * (h.Wr / 2.0 * 0.0243) / 100.0, eps);
    CHECK_REL(dg(b.front[KCS_ROW_ALIGNING_TORQUE_CAMBER]),
              h.Cgf * 0.0471 * (h.Wf / 2.0 * 0.0271) / 100.0, eps);
    CHECK_REL(dg(b.rear[KCS_ROW_ALIGNING_TORQUE_CAMBER]),
              h.Cgr * 0.0291 * (h.Wr / 2.0 * 0.0243) / 100.0, eps);
    /* Steering compliance (Gillespie): Wf (p + t)/K_ss, front only. */
    CHECK_REL(dg(b.front[KCS_ROW_STEERING_COMPLIANCE]), h.Wf * (0.0271 + 0.0213) / h.Kss, eps);
    CHECK_ABS(b.rear[KCS_ROW_STEERING_COMPLIANCE], 0.0, 0.0);
    CHECK_REL(b.steering_stiffness_nm_per_rad * DEG, h.Kss, eps);
    /* Force shift: the trails put Fyf = W (b + pr)/(L + pr - pf) on the front axle; the
     * change from W b/L passes through every force compliance of the axle. */
    double pf = 0.0271, pr = 0.0243;
    double dFf = h.W * ((1.6842 + pr) / (h.L + pr - pf) - 1.6842 / h.L);
    double dFr = h.W * ((1.0731 - pf) / (h.L + pr - pf) - 1.0731 / h.L);
    CHECK(dFf > 0.0 && dFr < 0.0);
    double cf = 1.0 / h.Cf + (0.0337 + h.Cgf * 0.2417) / 2000.0 +
                pf * (0.2683 + h.Cgf * 0.0471) / 200.0 + (pf + 0.0213) / h.Kss; /* deg/N */
    double cr = 1.0 / h.Cr + (-0.0231 + h.Cgr * 0.1913) / 2000.0 + pr * (0.0817 + h.Cgr * 0.0291) / 200.0;
    CHECK_REL(dg(b.front[KCS_ROW_ALIGNING_TORQUE_SHIFT]), dFf * cf, eps);
    CHECK_REL(dg(b.rear[KCS_ROW_ALIGNING_TORQUE_SHIFT]), dFr * cr, eps);
}

static void test_rows_sum(void)
{
    kcs_vehicle v = kcst_sedan();
    const double ays[] = {0.0, 0.1 * G, 0.37 * G, 0.6 * G};
    for (size_t k = 0; k < sizeof ays / sizeof ays[0]; k++) {
        kcs_budget b;
        kcs_error e;
        CHECK_OK(kcs_budget_compute(&b, &v, ays[k], &e), &e);
        double sf = 0.0, sr = 0.0;
        for (int r = 0; r < KCS_ROW_COUNT; r++) {
            sf += b.front[r];
            sr += b.rear[r];
        }
        CHECK_REL(sf, b.df_rad_per_mps2, 1e-15);
        CHECK_REL(sr, b.dr_rad_per_mps2, 1e-15);
        CHECK_REL(b.k_rad_per_mps2, b.df_rad_per_mps2 - b.dr_rad_per_mps2, 1e-15);
        /* The 2-DOF model on the effective stiffnesses has the same K. */
        kcs_bicycle bike;
        kcs_budget_bicycle(&bike, &v, &b);
        CHECK_REL(kcs_bicycle_understeer_gradient(&bike), b.k_rad_per_mps2, 1e-12);
        CHECK_REL(b.stability_margin_nm_per_rad, kcs_bicycle_stability_margin(&bike), 1e-12);
        double L = v.a_m + v.b_m;
        CHECK_REL(b.characteristic_speed_mps, sqrt(L / b.k_rad_per_mps2), 1e-12);
        CHECK(isnan(b.critical_speed_mps));
        /* Static margin and neutral steer point agree: NSP - a = SM L. */
        CHECK_REL(b.neutral_steer_point_m - v.a_m, b.static_margin * L, 1e-12);
    }
}

/* Load transfer: lambda per wheel per g by hand, and the row as the difference between a
 * numerical tangent of the hand-written tyre slip and its static-stiffness part. */
static void test_load_transfer(void)
{
    kcs_vehicle v = kcst_sedan();
    hand h = hand_values(&v);
    const double A = 0.43; /* g */
    kcs_budget b;
    kcs_error e;
    CHECK_OK(kcs_budget_compute(&b, &v, A * G, &e), &e);
    double h1 = 0.5437 - (1.6842 * 0.0713 + 1.0731 * 0.1137) / h.L;
    double rsd = 1323.7 / (1323.7 + 781.3);
    double moment = h.W * h1 * (1.0 + h.Kp * DEG); /* N*m per g, with the gravity term */
    double lf = (h.Wf * 0.0713 + rsd * moment) / 1.5619; /* N per g per wheel */
    double lr = (h.Wr * 0.1137 + (1.0 - rsd) * moment) / 1.5583;
    CHECK_REL(b.front_axle.load_transfer_n_per_mps2 * G, lf, 1e-10);
    CHECK_REL(b.rear_axle.load_transfer_n_per_mps2 * G, lr, 1e-10);
    /* Front tyre slip (deg) at A from the tyre law written out per wheel:
     * slip = (F A + Cgam gamma(A)) / (C(Fz0 + lf A) + C(Fz0 - lf A)). */
    double pf = 0.0271, pr = 0.0243;
    double Ff = h.W * (1.6842 + pr) / (h.L + pr - pf);
    double fz0 = h.Wf / 2.0;
    double cgam = 0.0117 * h.Wf; /* N/deg, both wheels */
    double cgf_static = h.Cgf;
#define SLIP_F(a)                                                                                  \
    ((Ff * (a) + cgam * (0.8312 * h.Kp * (a) + Ff * (a) * (0.2417 / 1000.0 + pf * 0.0471 / 100.0) / 2.0)) / \
     (0.2713 * (fz0 + lf * (a)) - 1.137e-5 * pow(fz0 + lf * (a), 2) + 0.2713 * (fz0 - lf * (a)) -   \
      1.137e-5 * pow(fz0 - lf * (a), 2)))
    double step = 1e-4;
    double tangent = (SLIP_F(A + step) - SLIP_F(A - step)) / (2.0 * step);
    double statics = Ff / h.Cf + cgf_static * (0.8312 * h.Kp + Ff * (0.2417 / 1000.0 + pf * 0.0471 / 100.0) / 2.0);
    CHECK_REL(dg(b.front[KCS_ROW_LOAD_TRANSFER]), tangent - statics, 1e-6);
    CHECK(b.front[KCS_ROW_LOAD_TRANSFER] > 0.0); /* c2 < 0: transfer softens the axle */
    CHECK(b.rear[KCS_ROW_LOAD_TRANSFER] > 0.0);
#undef SLIP_F
}

static void test_reconciliation(void)
{
    kcs_vehicle v = kcst_sedan();
    const double ays[] = {0.0, 0.05 * G, 0.3 * G, 0.55 * G};
    for (size_t k = 0; k < sizeof ays / sizeof ays[0]; k++) {
        kcs_budget b;
        kcs_reconcile rc;
        RECONCILED(&b, &rc, &v, ays[k], 100.0);
        CHECK(rc.residual < 1e-6);
        CHECK(rc.residual_df < 1e-6);
        CHECK(rc.residual_dr < 1e-6);
        kcst_note("ay %.2f g: K %.6f deg/g, residual %.2e (Df %.2e, Dr %.2e)", ays[k] / G,
                  dg(b.k_rad_per_mps2), rc.residual, rc.residual_df, rc.residual_dr);
    }
}

static void test_steering_variants(void)
{
    kcs_vehicle v = kcst_sedan();
    hand h = hand_values(&v);
    kcs_budget b;
    kcs_error e;
    /* A given kingpin stiffness replaces the torsion-bar estimate. */
    v.steering.stiffness_nm_per_rad = 2731.0 / DEG;
    CHECK_OK(kcs_budget_compute(&b, &v, 0.0, &e), &e);
    CHECK_REL(dg(b.front[KCS_ROW_STEERING_COMPLIANCE]), h.Wf * (0.0271 + 0.0213) / 2731.0, 1e-10);
    /* K&C measured with the wheel held: the row is skipped, not double counted. */
    v.steering.kc_includes_steering_compliance = 1;
    CHECK_OK(kcs_budget_compute(&b, &v, 0.0, &e), &e);
    CHECK(b.steering_compliance_skipped);
    CHECK_ABS(b.front[KCS_ROW_STEERING_COMPLIANCE], 0.0, 0.0);
    /* No steering data: rigid steering, row zero. */
    memset(&v.steering, 0, sizeof v.steering);
    CHECK_OK(kcs_budget_compute(&b, &v, 0.0, &e), &e);
    CHECK_ABS(b.front[KCS_ROW_STEERING_COMPLIANCE], 0.0, 0.0);
    /* Assist stiffens the system: with more assist the row falls as ay grows. */
    v = kcst_sedan();
    kcs_budget b0, b4;
    CHECK_OK(kcs_budget_compute(&b0, &v, 0.0, &e), &e);
    CHECK_OK(kcs_budget_compute(&b4, &v, 0.4 * G, &e), &e);
    CHECK(b4.front[KCS_ROW_STEERING_COMPLIANCE] < b0.front[KCS_ROW_STEERING_COMPLIANCE]);
    CHECK(b4.torsion_bar_torque_nm > 0.0);
}

static void test_domain_errors(void)
{
    kcs_vehicle v = kcst_sedan();
    kcs_budget b;
    kcs_error e;
    CHECK_STATUS(kcs_budget_compute(&b, &v, -1.0, &e), KCS_EINVAL, &e);
    /* Far beyond the limit the inner wheels unload: the linear model says so. That is no
     * result at the ay asked for (KCS_EINFEASIBLE), not the design's fault: no key named. */
    CHECK_STATUS(kcs_budget_compute(&b, &v, 3.0 * G, &e), KCS_EINFEASIBLE, &e);
    CHECK(strstr(e.message, "unloaded") != NULL);
    CHECK(e.key[0][0] == '\0');
    /* K&C terms that outweigh the tyres leave no positive compliance: the row is named. */
    v.rear.lateral_force_steer_rad_per_n = -3.0 * DEG / 1000.0;
    CHECK_STATUS(kcs_budget_compute(&b, &v, 0.0, &e), KCS_ERANGE, &e);
    CHECK_STR(e.key[0], "rear.lateral_force_steer");
    CHECK(strstr(e.message, "rear cornering compliance is ") == e.message);
    CHECK(strstr(e.message, "not positive: the lateral_force_steer row") != NULL);
    CHECK(strstr(e.message, "nan") == NULL);
}

static void test_seed_style(void)
{
    /* Axle stiffnesses only: Df = W_f/C_f, K equals seed 000's formula. */
    kcs_vehicle v = kcst_chassis(1000.0, 1500.0, 1.35, 1.15, 0.0);
    v.front.axle_cornering_stiffness_n_per_rad = 53000.0;
    v.rear.axle_cornering_stiffness_n_per_rad = 53000.0;
    kcs_budget b;
    kcs_error e;
    CHECK_OK(kcs_budget_compute(&b, &v, 0.0, &e), &e);
    double k1 = 1000.0 * (1.15 * 53000.0 - 1.35 * 53000.0) / (2.5 * 53000.0 * 53000.0);
    CHECK_REL(b.k_rad_per_mps2, k1, 1e-13);
    CHECK_REL(b.critical_speed_mps, sqrt(-2.5 / k1), 1e-13);
    CHECK(isnan(b.characteristic_speed_mps));
    CHECK_REL(b.stability_margin_nm_per_rad, -10600.0, 1e-12);
}

/* A body that would roll over: every analysis that needs the roll solve fails with its
 * message at vehicle.cg_height (not a silent roll gradient of 0). */
static void test_roll_failure(void)
{
    kcs_vehicle v = kcst_sedan();
    v.front.roll_stiffness_nm_per_rad = 50.0 / DEG;
    v.rear.roll_stiffness_nm_per_rad = 40.0 / DEG;
    /* m g h1 by hand, N*m/deg: h1 = h - (b z_f + a z_r)/L. */
    const double L = 1.0731 + 1.6842;
    const double h1 = 0.5437 - (1.6842 * 0.0713 + 1.0731 * 0.1137) / L;
    char want[256];
    snprintf(want, sizeof want,
             "total roll stiffness (90.0 N*m/deg) does not exceed the gravity roll moment m g h1 "
             "(%.1f N*m/deg): the body would roll over", 1587.3 * G * h1 * DEG);
    kcst_note("expected: %s", want);
    kcs_error e;
    kcs_reconcile_turn ss;
    CHECK_STATUS(kcs_reconcile_solve_turn(&ss, &v, 0.3 * G, 100.0, 20.0, &e), KCS_ERANGE, &e);
    CHECK_STR(e.message, want);
    CHECK_STR(e.key[0], "vehicle.cg_height");
    CHECK_STR(e.key[1], "rear.roll_stiffness");
    kcs_budget_state st;
    kcs_budget_state_init(&st, 0.0, 20.0);
    CHECK_STATUS(kcs_budget_state_solve(&st, &v, KCS_BUDGET_ROLL, &e), KCS_ERANGE, &e);
    CHECK_STR(e.message, want);
    CHECK(st.solved == 0);
    kcs_budget b;
    CHECK_STATUS(kcs_budget_compute_state(&b, &v, &st, &e), KCS_ERANGE, &e);
    CHECK_STR(e.message, want);
    CHECK_STR(e.key[0], "vehicle.cg_height");
}

/* A state solved once serves every design whose roll and steering inputs are unchanged:
 * the budget on it is the budget computed from scratch, to the bit. */
static void test_state_reuse(void)
{
    kcs_vehicle v = kcst_sedan();
    hand h = hand_values(&v);
    const double A = 0.3 * G;
    kcs_budget_state st;
    kcs_error e;
    kcs_budget_state_init(&st, A, 20.0);
    CHECK_OK(kcs_budget_state_solve(&st, &v, KCS_BUDGET_ROLL | KCS_BUDGET_STEERING, &e), &e);
    CHECK(st.solved == (KCS_BUDGET_ROLL | KCS_BUDGET_STEERING));
    CHECK_REL(st.roll_gradient_rad_per_mps2 * G / DEG, h.Kp, 1e-10);
    const double shifts[] = {1.0, 0.7, 1.3};
    for (size_t k = 0; k < 3; k++) {
        v.front.roll_steer = 0.0417 * shifts[k];
        v.rear.lateral_force_steer_rad_per_n = -0.0231 * DEG / 1000.0 * shifts[k];
        v.front.cornering_c1_per_rad = 0.2713 / DEG * shifts[k];
        kcs_budget fresh, reused;
        CHECK_OK(kcs_budget_compute_at(&fresh, &v, A, 20.0, &e), &e);
        CHECK_OK(kcs_budget_compute_state(&reused, &v, &st, &e), &e);
        CHECK(memcmp(&fresh, &reused, sizeof fresh) == 0);
    }
    /* The state is taken as given: a changed roll input is the caller's to re-solve. */
    v.cg_height_m = 0.6;
    kcs_budget fresh, stale;
    CHECK_OK(kcs_budget_compute_at(&fresh, &v, A, 20.0, &e), &e);
    CHECK_OK(kcs_budget_compute_state(&stale, &v, &st, &e), &e);
    CHECK(fresh.roll_gradient_rad_per_mps2 > stale.roll_gradient_rad_per_mps2);
    CHECK_OK(kcs_budget_state_solve(&st, &v, KCS_BUDGET_ROLL, &e), &e);
    CHECK_OK(kcs_budget_compute_state(&stale, &v, &st, &e), &e);
    CHECK(memcmp(&fresh, &stale, sizeof fresh) == 0);
}

/* One budget from scratch and one on a state with @p parts solved on @p base: the same
 * status, and the same bytes (or the same error). Counts the budgets compared. */
static size_t same_budget(const kcs_vehicle *base, const kcs_vehicle *v, double A, double speed,
                          unsigned parts, const char *what)
{
    kcs_budget_state st;
    kcs_budget_state_init(&st, A, speed);
    kcs_error e0, e1;
    if (kcs_budget_state_solve(&st, base, parts, &e0) != KCS_OK)
        return 0; /* a part that fails on the base is not hoisted (src/study/spec_eval.c) */
    kcs_budget fresh, hoisted;
    memset(&e0, 0, sizeof e0);
    memset(&e1, 0, sizeof e1);
    const int rc0 = kcs_budget_compute_at(&fresh, v, A, speed, &e0);
    const int rc1 = kcs_budget_compute_state(&hoisted, v, &st, &e1);
    if (rc0 != rc1 || (rc0 == KCS_OK && memcmp(&fresh, &hoisted, sizeof fresh) != 0) ||
        (rc0 != KCS_OK && (strcmp(e0.message, e1.message) != 0 ||
                           strcmp(e0.key[0], e1.key[0]) != 0 || strcmp(e0.key[1], e1.key[1]) != 0)))
        kcst_note("differs: %s at %.2f g, %.1f m/s, parts %u (status %d, %d)", what, A / G,
                  speed, parts, rc0, rc1);
    CHECK(rc0 == rc1);
    if (rc0 == KCS_OK)
        CHECK(memcmp(&fresh, &hoisted, sizeof fresh) == 0);
    else {
        CHECK_STR(e1.message, e0.message);
        CHECK_STR(e1.key[0], e0.key[0]);
        CHECK_STR(e1.key[1], e0.key[1]);
    }
    return 1;
}

/*
 * Every bundled design, at 0, 0.3 and 0.9 g (beyond some designs' reference domain), at
 * two speeds (the speed-indexed valve curves), with each combination of hoisted parts and
 * the inputs no part reads (tyres, K&C, inertia) scaled as a study's free parameters
 * would: the budget on the hoisted state is the budget from scratch, to the bit, and so
 * are its errors. The state's cached divisions (axle shares, forces, steering stiffness)
 * must not change a digit.
 */
/* The hoisted-state comparisons of one bundled design; @p ctx counts the pairs compared. */
static void state_one_design(kcs_design *d, const char *path, const char *name, void *ctx)
{
    (void)path;
    size_t *compared = ctx;
    const kcs_vehicle *base = kcs_design_vehicle(d);
    kcs_vehicle *v = malloc(sizeof *v);
    const double As[] = {0.0, 0.3 * G, 0.9 * G}, speeds[] = {KCS_REFERENCE_SPEED_MPS, 33.0};
    const double scales[] = {1.0, 0.9, 1.1};
    for (size_t k = 0; k < 3; k++) {
        *v = *base;
        const double f = scales[k], g = scales[2 - k];
        kcs_axle *ax[2] = {&v->front, &v->rear};
        for (int i = 0; i < 2; i++) {
            ax[i]->cornering_c1_per_rad *= i ? g : f;
            ax[i]->axle_cornering_stiffness_n_per_rad *= i ? g : f;
            ax[i]->tyre_cornering_stiffness_n_per_rad *= i ? g : f;
            ax[i]->camber_stiffness_n_per_rad *= f;
            ax[i]->roll_steer *= i ? f : g;
            ax[i]->roll_camber *= g;
            ax[i]->lateral_force_steer_rad_per_n *= f;
            ax[i]->aligning_torque_steer_rad_per_nm *= g;
        }
        v->yaw_inertia_kgm2 *= f;
        for (size_t a = 0; a < 3; a++)
            for (size_t u = 0; u < 2; u++)
                for (unsigned parts = 1; parts <= 3; parts++)
                    *compared += same_budget(base, v, As[a], speeds[u], parts, name);
    }
    free(v);
}

static void test_state_bundled_designs(void)
{
    char dir[1024];
    if (!kcst_source_path(dir, sizeof dir, "designs"))
        return;
    size_t compared = 0;
    size_t designs = kcst_each_design(state_one_design, &compared);
    kcst_note("%zu designs, %zu budget pairs compared", designs, compared);
    CHECK(designs >= 9);
    CHECK(compared >= 9 * 3 * 2 * 3 * 2); /* the 0 g states solve on every design */
}

/* Bytes of @p b that are not zero, the doubles at the offsets @p keep left out. */
static size_t nonzero_bytes(const kcs_budget *b, const size_t *keep, size_t nkeep)
{
    const unsigned char *p = (const unsigned char *)b;
    size_t n = 0;
    for (size_t i = 0; i < sizeof *b; i++) {
        int kept = 0;
        for (size_t k = 0; k < nkeep; k++)
            kept |= i >= keep[k] && i < keep[k] + sizeof(double);
        n += !kept && p[i] != 0;
    }
    return n;
}

/*
 * A budget that fails is zero but for what the builder reached: the reference ay and
 * speed, then the roll gradient, then the rows and their sums; a budget that succeeds has
 * zero traction and torque-steer fields and zero padding (budgets compare by their bytes),
 * whatever the memory held before.
 */
static void test_failed_budget_bytes(void)
{
    const size_t head[] = {offsetof(kcs_budget, reference_ay_mps2), offsetof(kcs_budget, speed_mps),
                           offsetof(kcs_budget, roll_gradient_rad_per_mps2)};
    kcs_error e;
    kcs_budget b;
    /* The roll fails: the body would roll over (test_roll_failure). */
    kcs_vehicle v = kcst_sedan();
    v.front.roll_stiffness_nm_per_rad = 50.0 / DEG;
    v.rear.roll_stiffness_nm_per_rad = 40.0 / DEG;
    memset(&b, 0xAB, sizeof b);
    CHECK_STATUS(kcs_budget_compute_at(&b, &v, 0.2 * G, 20.0, &e), KCS_ERANGE, &e);
    CHECK(b.reference_ay_mps2 == 0.2 * G && b.speed_mps == 20.0);
    CHECK(nonzero_bytes(&b, head, 2) == 0);
    /* An inner wheel unloaded at 1.5 g: past the roll solve. */
    v = kcst_sedan();
    memset(&b, 0xAB, sizeof b);
    CHECK_STATUS(kcs_budget_compute_at(&b, &v, 1.5 * G, 20.0, &e), KCS_EINFEASIBLE, &e);
    CHECK(b.roll_gradient_rad_per_mps2 > 0.0);
    CHECK(nonzero_bytes(&b, head, 3) == 0);
    /* A front compliance that is not positive: the rows are there, the rest is zero. */
    v.front.roll_steer = -5.0;
    memset(&b, 0xAB, sizeof b);
    CHECK_STATUS(kcs_budget_compute_at(&b, &v, 0.0, 20.0, &e), KCS_ERANGE, &e);
    CHECK(b.front[KCS_ROW_ROLL_STEER] < 0.0 && b.df_rad_per_mps2 < 0.0);
    const unsigned char *p = (const unsigned char *)&b;
    size_t tail = 0;
    for (size_t i = offsetof(kcs_budget, front_axle); i < sizeof b; i++)
        tail += p[i] != 0;
    CHECK(tail == 0);
    /* A budget that succeeds over garbage: the same bytes as over zeroes. */
    v = kcst_sedan();
    kcs_budget z;
    memset(&z, 0, sizeof z);
    memset(&b, 0xAB, sizeof b);
    CHECK_OK(kcs_budget_compute_at(&z, &v, 0.3 * G, 20.0, &e), &e);
    CHECK_OK(kcs_budget_compute_at(&b, &v, 0.3 * G, 20.0, &e), &e);
    CHECK(memcmp(&z, &b, sizeof b) == 0);
}

int main(void)
{
    gsl_set_error_handler_off();
    static const kcst_case cases[] = {
        {"every row against a hand calculation", test_rows_by_hand},
        {"rows sum to Df and Dr; 2-DOF consistency", test_rows_sum},
        {"load transfer by hand and by numerical tangent", test_load_transfer},
        {"reconciliation residual below 1e-6", test_reconciliation},
        {"steering stiffness given, in K&C, rigid, assisted", test_steering_variants},
        {"domain errors", test_domain_errors},
        {"seed-style axle stiffnesses", test_seed_style},
        {"a roll solve that fails is an error at its key", test_roll_failure},
        {"a solved state reused gives the budget from scratch", test_state_reuse},
        {"hoisted and from-scratch budgets agree to the bit on the bundled designs",
         test_state_bundled_designs},
        {"a failed budget is zero beyond what the builder reached", test_failed_budget_bytes},
        {NULL, NULL},
    };
    return kcst_run(cases);
}
