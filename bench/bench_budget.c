/* SPDX-License-Identifier: MIT */
/*
 * Benchmark: the full linear budget plus the 2-DOF metrics (K, Df, Dr,
 * characteristic/critical speed, eigenvalues at one speed) of many designs through
 * the public API, allocating nothing per evaluation.
 *
 * usage: bench-budget [EVALUATIONS] [DESIGN.yaml] [AX_G]
 * AX_G: the budget at that longitudinal acceleration (g; docs/traction.md), default 0.
 * The design (default: the sedan) is perturbed into 1024 variants (mass, CG,
 * stiffnesses, K&C gradients +/- up to 10 %) so the loop is not one cached answer. The
 * variants are parameter arrays applied to one working copy of the model before each
 * evaluation, as a Monte Carlo or optimisation run does: the figure is the arithmetic
 * (kcs_vehicle is ~18 kB with its curve tables, so 1024 whole copies would measure
 * memory traffic instead).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <kcsteer/kcsteer.h>

#include "bench.h"

#define VARIANTS 1024

int main(int argc, char **argv)
{
    kcs_gsl_handler_install();
    long n = argc > 1 ? atol(argv[1]) : 2000000;
    const char *path = argc > 2 ? argv[2] : SOURCE_ROOT "/designs/sedan.yaml";
    const double ax = argc > 3 ? atof(argv[3]) * KCS_G_MPS2 : 0.0;
    kcs_design *d = NULL;
    kcs_diag_list *diags = malloc(sizeof *diags);
    kcs_diag_init(diags);
    if (kcs_design_load_file(&d, path, diags) != KCS_OK) {
        for (size_t i = 0; i < diags->count; i++) {
            char buf[1024];
            kcs_error_format(&diags->items[i], buf, sizeof buf);
            fprintf(stderr, "%s\n", buf);
        }
        return 1;
    }
    /* Perturbed parameters, one array per field (structure of arrays). */
    enum { MASS, A, C1F, C1R, CAXF, CAXR, EPSF, EPSR, EYF, EYR, NPAR };
    static double par[NPAR][VARIANTS];
    const kcs_vehicle *base = kcs_design_vehicle(d);
    const double L = base->a_m + base->b_m;
    unsigned seed = 12345;
    for (int i = 0; i < VARIANTS; i++) {
        par[MASS][i] = base->mass_kg * bench_jitter(&seed);
        double a = base->a_m * bench_jitter(&seed);
        par[A][i] = a > 0.8 * L ? 0.8 * L : a;
        par[C1F][i] = base->front.cornering_c1_per_rad * bench_jitter(&seed);
        par[C1R][i] = base->rear.cornering_c1_per_rad * bench_jitter(&seed);
        par[CAXF][i] = base->front.axle_cornering_stiffness_n_per_rad * bench_jitter(&seed);
        par[CAXR][i] = base->rear.axle_cornering_stiffness_n_per_rad * bench_jitter(&seed);
        par[EPSF][i] = base->front.roll_steer * bench_jitter(&seed);
        par[EPSR][i] = base->rear.roll_steer * bench_jitter(&seed);
        par[EYF][i] = base->front.lateral_force_steer_rad_per_n * bench_jitter(&seed);
        par[EYR][i] = base->rear.lateral_force_steer_rad_per_n * bench_jitter(&seed);
    }
    kcs_vehicle *w = malloc(sizeof *w);
    *w = *base;
    const double speed = 27.0;
    double checksum = 0.0;
    long failures = 0;
    /* Warm-up, then the timed loop. */
    for (int pass = 0; pass < 2; pass++) {
        long count = pass == 0 ? n / 10 + 1 : n;
        checksum = 0.0;
        failures = 0;
        double t0 = bench_now();
        for (long k = 0; k < count; k++) {
            const int i = (int)(k & (VARIANTS - 1));
            w->mass_kg = par[MASS][i];
            w->a_m = par[A][i];
            w->b_m = L - par[A][i];
            w->front.cornering_c1_per_rad = par[C1F][i];
            w->rear.cornering_c1_per_rad = par[C1R][i];
            w->front.axle_cornering_stiffness_n_per_rad = par[CAXF][i];
            w->rear.axle_cornering_stiffness_n_per_rad = par[CAXR][i];
            w->front.roll_steer = par[EPSF][i];
            w->rear.roll_steer = par[EPSR][i];
            w->front.lateral_force_steer_rad_per_n = par[EYF][i];
            w->rear.lateral_force_steer_rad_per_n = par[EYR][i];
            const kcs_vehicle *vk = w;
            kcs_budget b;
            kcs_bicycle bike;
            kcs_modes m;
            if (kcs_budget_compute_ax(&b, vk, 0.0, ax, KCS_REFERENCE_SPEED_MPS, NULL) != KCS_OK) {
                failures++;
                continue;
            }
            kcs_budget_bicycle(&bike, vk, &b);
            kcs_bicycle_modes(&m, &bike, speed);
            double speed_limit = isfinite(b.characteristic_speed_mps) ? b.characteristic_speed_mps
                                                                       : b.critical_speed_mps;
            checksum += b.k_rad_per_mps2 + b.df_rad_per_mps2 + b.dr_rad_per_mps2 + 1e-6 * speed_limit +
                        1e-6 * (m.eig_re[0] + m.eig_im[0]);
        }
        double dt = bench_now() - t0;
        if (pass == 1)
            printf("%ld evaluations in %.3f s: %.0f designs/s, %.1f ns each (one core; "
                   "checksum %.12g, %ld outside the model's domain)\n",
                   count, dt, (double)count / dt, 1e9 * dt / (double)count, checksum, failures);
    }
    free(w);
    free(diags);
    kcs_design_free(d);
    return 0;
}
