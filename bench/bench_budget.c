/* SPDX-License-Identifier: MIT */
/*
 * Benchmark: the full linear budget plus the 2-DOF metrics (K, Df, Dr,
 * characteristic/critical speed, eigenvalues at one speed) of many designs through
 * the public API, allocating nothing per evaluation.
 *
 * usage: bench-budget [EVALUATIONS] [DESIGN.yaml]
 * The design (default: the sedan) is perturbed into 1024 variants (mass, CG,
 * stiffnesses, K&C gradients +/- up to 10 %) so the loop is not one cached answer.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <kcsteer/kcsteer.h>

#define VARIANTS 1024

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double jitter(unsigned *state)
{
    *state = *state * 1664525u + 1013904223u;
    return 0.9 + 0.2 * ((double)(*state >> 8) / 16777216.0);
}

int main(int argc, char **argv)
{
    kcs_gsl_handler_install();
    long n = argc > 1 ? atol(argv[1]) : 2000000;
    const char *path = argc > 2 ? argv[2] : SOURCE_ROOT "/designs/sedan.yaml";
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
    kcs_vehicle *v = malloc(VARIANTS * sizeof *v);
    unsigned seed = 12345;
    for (int i = 0; i < VARIANTS; i++) {
        v[i] = *kcs_design_vehicle(d);
        v[i].mass_kg *= jitter(&seed);
        double L = v[i].a_m + v[i].b_m, a = v[i].a_m * jitter(&seed);
        if (a > 0.8 * L)
            a = 0.8 * L;
        v[i].a_m = a;
        v[i].b_m = L - a;
        v[i].front.cornering_c1_per_rad *= jitter(&seed);
        v[i].rear.cornering_c1_per_rad *= jitter(&seed);
        v[i].front.axle_cornering_stiffness_n_per_rad *= jitter(&seed);
        v[i].rear.axle_cornering_stiffness_n_per_rad *= jitter(&seed);
        v[i].front.roll_steer *= jitter(&seed);
        v[i].rear.roll_steer *= jitter(&seed);
        v[i].front.lateral_force_steer_rad_per_n *= jitter(&seed);
        v[i].rear.lateral_force_steer_rad_per_n *= jitter(&seed);
    }
    const double speed = 27.0;
    double checksum = 0.0;
    long failures = 0;
    /* Warm-up, then the timed loop. */
    for (int pass = 0; pass < 2; pass++) {
        long count = pass == 0 ? n / 10 + 1 : n;
        checksum = 0.0;
        failures = 0;
        double t0 = now();
        for (long k = 0; k < count; k++) {
            const kcs_vehicle *vk = &v[k & (VARIANTS - 1)];
            kcs_budget b;
            kcs_bicycle bike;
            kcs_modes m;
            if (kcs_budget_compute(&b, vk, 0.0, NULL) != KCS_OK) {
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
        double dt = now() - t0;
        if (pass == 1)
            printf("%ld evaluations in %.3f s: %.0f designs/s, %.1f ns each (one core; "
                   "checksum %.12g, %ld outside the model's domain)\n",
                   count, dt, (double)count / dt, 1e9 * dt / (double)count, checksum, failures);
    }
    free(v);
    free(diags);
    kcs_design_free(d);
    return 0;
}
