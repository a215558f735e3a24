/* SPDX-License-Identifier: MIT */
/*
 * Acceptance tests: seed 000's tables reproduced to the printed digit, end to end —
 * the bundled designs through the loader, the budget (effective axle stiffnesses) and the
 * 2-DOF model.
 *
 * "To the printed digit": |computed - printed| <= half a unit of the last printed digit
 * plus the effect of the seed's own rounding of its inputs (the vehicle table prints
 * 2.045 t, 1.488 m, 77.85 kN/rad...). That slack is computed here by perturbing each
 * input by half a unit of its printed last digit and summing the absolute changes
 * (first-order propagation); it is zero where the inputs are exact.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include <kcsteer/kcsteer.h>

#include "kcstest.h"

#define G 9.80665
#define DEGPR (180.0 / 3.14159265358979323846)

static kcs_vehicle load(const char *name)
{
    char path[1024];
    const char *root = getenv("KCS_SOURCE_ROOT");
    snprintf(path, sizeof path, "%s/designs/%s", root ? root : "..", name);
    kcs_design *d = NULL;
    kcs_diag_list diags;
    kcs_diag_init(&diags);
    kcs_vehicle v;
    memset(&v, 0, sizeof v);
    int rc = kcs_design_load_file(&d, path, &diags);
    CHECK_OK(rc, diags.count ? &diags.items[0] : NULL);
    kcs_diag_dispose(&diags);
    if (rc == KCS_OK)
        v = *kcs_design_vehicle(d);
    kcs_design_free(d);
    return v;
}

/* Everything a seed table prints, from a vehicle. */
typedef struct seed_out {
    double k_deg_per_g, sm_knm_per_rad, ucrit_mps;
    kcs_trim trim;
    kcs_modes modes[3]; /* 20, 30, 50 m/s */
} seed_out;

static void evaluate(seed_out *o, const kcs_vehicle *v)
{
    kcs_budget b;
    kcs_bicycle bike;
    kcs_error e;
    memset(o, 0, sizeof *o);
    CHECK_OK(kcs_budget_compute(&b, v, 0.0, &e), &e);
    kcs_budget_bicycle(&bike, v, &b);
    o->k_deg_per_g = b.k_rad_per_mps2 * G * DEGPR;
    o->sm_knm_per_rad = b.stability_margin_nm_per_rad / 1000.0;
    o->ucrit_mps = b.critical_speed_mps;
    CHECK_OK(kcs_bicycle_trim(&o->trim, &bike, 20.0, KCS_TRIM_LATERAL_ACCELERATION, 0.3 * G, &e), &e);
    const double speeds[3] = {20.0, 30.0, 50.0};
    for (int i = 0; i < 3; i++)
        kcs_bicycle_modes(&o->modes[i], &bike, speeds[i]);
}

typedef double (*pick_fn)(const seed_out *o, int arg);

/* Half-unit input rounding of the seed's vehicle table. */
static double slack(const kcs_vehicle *v, pick_fn pick, int arg)
{
    seed_out base, pert;
    evaluate(&base, v);
    double p0 = pick(&base, arg), sum = 0.0;
    for (int field = 0; field < 6; field++) {
        kcs_vehicle w = *v;
        switch (field) {
        case 0: w.mass_kg += 0.5; break;            /* 2.045 t: 0.0005 t */
        case 1: w.yaw_inertia_kgm2 += 0.5; break;   /* 5.428 t m^2 */
        case 2: w.a_m += 0.0005; break;             /* 1.488 m */
        case 3: w.b_m += 0.0005; break;
        case 4: w.front.axle_cornering_stiffness_n_per_rad += 5.0; break; /* 77.85 kN/rad */
        case 5: w.rear.axle_cornering_stiffness_n_per_rad += 5.0; break;
        }
        evaluate(&pert, &w);
        sum += fabs(pick(&pert, arg) - p0);
    }
    return sum;
}

static double pick_k(const seed_out *o, int arg) { (void)arg; return o->k_deg_per_g; }
static double pick_sm(const seed_out *o, int arg) { (void)arg; return o->sm_knm_per_rad; }
static double pick_trim(const seed_out *o, int arg)
{
    const kcs_trim *t = &o->trim;
    switch (arg) {
    case 0: return t->lateral_velocity_mps;
    case 1: return t->steer_rad * DEGPR;
    case 2: return t->front_slip_rad * DEGPR;
    case 3: return t->rear_slip_rad * DEGPR;
    case 4: return t->front_force_n / 1000.0;
    case 5: return t->rear_force_n / 1000.0;
    default: return t->radius_m;
    }
}
static double pick_mode(const seed_out *o, int arg)
{
    const kcs_modes *m = &o->modes[arg / 4];
    switch (arg % 4) {
    case 0: return m->eig_re[0];
    case 1: return m->eig_im[0];
    case 2: return m->damped_frequency_hz;
    default: return m->damping_ratio;
    }
}

#define PRINTED(v, pick, arg, printed, ulp)                                                        \
    do {                                                                                           \
        seed_out o_;                                                                               \
        evaluate(&o_, &(v));                                                                       \
        CHECK_PRINTED(pick(&o_, arg), printed, ulp, slack(&(v), pick, arg));                       \
    } while (0)

static void test_buick_ferrari_parameters(void)
{
    kcs_vehicle buick = load("buick-1949.yaml"), ferrari = load("ferrari-monza.yaml");
    PRINTED(buick, pick_k, 0, 0.91, 0.01);
    PRINTED(ferrari, pick_k, 0, 0.05, 0.01);
    PRINTED(buick, pick_sm, 0, 15.15, 0.01);
    PRINTED(ferrari, pick_sm, 0, 3.20, 0.01);
}

static void test_cornering_tables(void)
{
    /* 0.3 g at 20 m/s: v, steer, alpha_f, alpha_r (deg), Fyf, Fyr (kN), radius (m). */
    kcs_vehicle buick = load("buick-1949.yaml"), ferrari = load("ferrari-monza.yaml");
    const double bt[7] = {-0.48, 1.62, -2.37, -2.09, 3.22, 2.80, 136.0};
    const double ft[7] = {-0.07, 0.96, -0.66, -0.64, 1.34, 1.62, 136.0};
    const double ulp[7] = {0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 1.0};
    for (int i = 0; i < 7; i++) {
        PRINTED(buick, pick_trim, i, bt[i], ulp[i]);
        PRINTED(ferrari, pick_trim, i, ft[i], ulp[i]);
    }
}

static void test_eigenvalue_tables(void)
{
    /* Per speed (20, 30, 50 m/s): re, im (1/s), damped frequency (Hz), damping ratio. */
    kcs_vehicle buick = load("buick-1949.yaml"), ferrari = load("ferrari-monza.yaml");
    const double b[12] = {-3.71, 1.65, 0.26, 0.91, -2.48, 1.66, 0.26, 0.83, -1.49, 1.67, 0.27, 0.67};
    const double f[12] = {-14.5, 0.91, 0.14, 1.00, -9.68, 1.45, 0.23, 0.99, -5.81, 1.65, 0.26, 0.96};
    const double fu[12] = {0.1, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01};
    for (int i = 0; i < 12; i++) {
        PRINTED(buick, pick_mode, i, b[i], 0.01);
        PRINTED(ferrari, pick_mode, i, f[i], fu[i]);
    }
}

static void test_arbitrary_vehicle(void)
{
    /* Seed 000 p. 24: inputs are exact (1 t, 1.5 t m^2, 53 kN/rad, 1.15/1.35 m): no slack. */
    kcs_vehicle us = load("arbitrary-understeer.yaml"), ns = load("arbitrary-neutral.yaml");
    kcs_vehicle os = load("arbitrary-oversteer.yaml");
    seed_out o;
    evaluate(&o, &us);
    CHECK_PRINTED(o.sm_knm_per_rad, 10.6, 0.1, 0.0);
    CHECK_PRINTED(o.k_deg_per_g, 0.85, 0.01, 0.0);
    CHECK(isnan(o.ucrit_mps));
    evaluate(&o, &ns);
    CHECK_ABS(o.sm_knm_per_rad, 0.0, 1e-12);
    CHECK_ABS(o.k_deg_per_g, 0.0, 1e-12);
    evaluate(&o, &os);
    CHECK_PRINTED(o.sm_knm_per_rad, -10.6, 0.1, 0.0);
    CHECK_PRINTED(o.k_deg_per_g, -0.85, 0.01, 0.0);
    CHECK_PRINTED(o.ucrit_mps, 41.0, 1.0, 0.0);
    /* Beyond its critical speed the oversteering car has a positive real eigenvalue. */
    kcs_budget b;
    kcs_bicycle bike;
    kcs_modes m;
    kcs_error e;
    CHECK_OK(kcs_budget_compute(&b, &os, 0.0, &e), &e);
    kcs_budget_bicycle(&bike, &os, &b);
    kcs_bicycle_modes(&m, &bike, 50.0);
    CHECK(!m.stable && m.eig_re[0] > 0.0 && m.eig_im[0] == 0.0);
}

static void test_reconciled(void)
{
    static const char *names[] = {"buick-1949.yaml", "ferrari-monza.yaml",
                                  "arbitrary-understeer.yaml", "arbitrary-neutral.yaml",
                                  "arbitrary-oversteer.yaml", "sedan.yaml",
                                  "sedan-nonlinear.yaml"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        kcs_vehicle v = load(names[i]);
        const double ays[] = {0.0, 0.3 * G};
        for (int k = 0; k < 2; k++) {
            kcs_budget b;
            kcs_reconcile rc;
            RECONCILED(&b, &rc, &v, ays[k], 100.0);
            CHECK(rc.residual < 1e-6);
            kcst_note("%s at %.1f g: residual %.2e", names[i], ays[k] / G, rc.residual);
        }
    }
}

int main(void)
{
    gsl_set_error_handler_off();
    static const kcst_case cases[] = {
        {"seed 000: Buick and Ferrari K and stability margin", test_buick_ferrari_parameters},
        {"seed 000: cornering tables at 0.3 g and 20 m/s", test_cornering_tables},
        {"seed 000: eigenvalue tables at 20, 30, 50 m/s", test_eigenvalue_tables},
        {"seed 000: the arbitrary vehicle's three cases", test_arbitrary_vehicle},
        {"bundled designs reconcile below 1e-6", test_reconciled},
        {NULL, NULL},
    };
    return kcst_run(cases);
}
