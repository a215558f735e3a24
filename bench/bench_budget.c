/* SPDX-License-Identifier: MIT */
/*
 * Benchmark: the full linear budget plus the 2-DOF metrics (K, Df, Dr,
 * characteristic/critical speed, eigenvalues at one speed) of many designs through
 * the public API, allocating nothing per evaluation.
 *
 * usage: bench-budget [EVALUATIONS] [DESIGN.yaml] [AX_G] [REPETITIONS]
 * AX_G: the budget at that longitudinal acceleration (g; docs/traction.md), default 0
 * (the hoisted mode stays at ax = 0); then the three loops are followed by the issue's
 * figure, the budget at AX_G against ax = 0 in CPU time (target: within 1.5x), from 7 runs
 * of each alternated. REPETITIONS (default 7): each loop is timed that
 * many times; its last line gives the best and the median rate by CPU time (a shared
 * machine stretches some repetitions, never shortens one).
 * The design (default: the sedan) is perturbed into 1024 variants (mass, CG,
 * stiffnesses, K&C gradients +/- up to 10 %) so the loop is not one cached answer. The
 * variants are parameter arrays applied to one working copy of the model before each
 * evaluation, as a Monte Carlo or optimisation run does: the figure is the arithmetic
 * (kcs_vehicle is ~18 kB with its curve tables, so 1024 whole copies would measure
 * memory traffic instead).
 *
 * Three loops: (1) every perturbed input free, a budget from scratch per design (the
 * roll and steering solves included); (2) the mass and the axle positions fixed, the
 * tyre and K&C inputs free, still from scratch; (3) as (2) with the roll and steering
 * state (kcs_budget_state) solved once and hoisted out of the loop, as the study engine
 * does when no free parameter feeds it. The rates are per CPU second of this thread
 * (what other load on the machine does not stretch) and per wall-clock second; each loop
 * is repeated and summed up as its best and median rate by CPU time.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <kcsteer/kcsteer.h>

#include "bench.h"

#define VARIANTS 1024

/* Perturbed parameters, one array per field (structure of arrays). */
enum { MASS, A, C1F, C1R, CAXF, CAXR, EPSF, EPSR, EYF, EYR, NPAR };
static double par[NPAR][VARIANTS];

enum { ALL_FREE, KC_FREE, KC_FREE_HOISTED };

/* One timed loop of @p count evaluations in @p mode on the working copy @p w. */
static double bench_ax; /* m/s^2 */

static double run(kcs_vehicle *w, double L, long count, int mode, int print)
{
    const double speed = 27.0;
    double checksum = 0.0;
    long failures = 0;
    kcs_budget_state st;
    kcs_budget_state_init(&st, 0.0, KCS_REFERENCE_SPEED_MPS);
    if (mode == KC_FREE_HOISTED &&
        kcs_budget_state_solve(&st, w, KCS_BUDGET_ROLL | KCS_BUDGET_STEERING, NULL) != KCS_OK)
        failures = count;
    double t0 = bench_now(), c0 = bench_cpu_now();
    for (long k = 0; k < count && failures < count; k++) {
        const int i = (int)(k & (VARIANTS - 1));
        if (mode == ALL_FREE) {
            w->mass_kg = par[MASS][i];
            w->a_m = par[A][i];
            w->b_m = L - par[A][i];
        }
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
        int rc = mode == KC_FREE_HOISTED ? kcs_budget_compute_state(&b, vk, &st, NULL)
                                         : bench_ax != 0.0
                     ? kcs_budget_compute_ax(&b, vk, 0.0, bench_ax, KCS_REFERENCE_SPEED_MPS, NULL)
                     : kcs_budget_compute(&b, vk, 0.0, NULL);
        if (rc != KCS_OK) {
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
    double cpu = bench_cpu_now() - c0, dt = bench_now() - t0;
    static const char *const names[] = {
        "all inputs free, from scratch", "K&C and tyres free, from scratch",
        "K&C and tyres free, roll/steering state hoisted"};
    if (print)
        printf("%s: %ld evaluations in %.3f s CPU (%.3f s wall): %.0f designs/s, %.1f ns each "
               "(%.0f designs/s wall; one core; checksum %.12g, %ld outside the model's domain)\n",
               names[mode], count, cpu, dt, (double)count / cpu, 1e9 * cpu / (double)count,
               (double)count / dt, checksum, failures);
    return cpu;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* @p reps timed loops of @p n evaluations in @p mode (after a warm-up), from @p base each
 * time; prints the last loop's line and the best and median designs per CPU second. */
static void repeat(kcs_vehicle *w, const kcs_vehicle *base, double L, long n, int mode, int reps)
{
    static const char *const names[] = {"all inputs free", "K&C and tyres free",
                                        "K&C and tyres free, state hoisted"};
    double rate[64];
    if (reps < 1)
        reps = 1;
    if (reps > 64)
        reps = 64;
    *w = *base;
    run(w, L, n / 10 + 1, mode, 0); /* warm-up */
    for (int r = 0; r < reps; r++) {
        *w = *base;
        rate[r] = (double)n / run(w, L, n, mode, r == reps - 1);
    }
    qsort(rate, (size_t)reps, sizeof rate[0], cmp_double);
    const double median = reps % 2 ? rate[reps / 2] : 0.5 * (rate[reps / 2 - 1] + rate[reps / 2]);
    printf("%s: best %.2f M designs/s, median %.2f M designs/s (CPU time, %d repetitions of "
           "%ld)\n", names[mode], 1e-6 * rate[reps - 1], 1e-6 * median, reps, n);
}

/* The figure: the budget at ax (from scratch, all inputs free) against ax = 0 in
 * CPU time, alternated run by run so that other load falls on both alike. */
static void paired_ratio(kcs_vehicle *w, const kcs_vehicle *base, double L, long n, double ax)
{
    double best[2] = {INFINITY, INFINITY}, r[7];
    for (int k = 0; k < 7; k++) {
        double t[2];
        for (int j = 0; j < 2; j++) {
            bench_ax = j ? ax : 0.0;
            *w = *base;
            t[j] = run(w, L, n, ALL_FREE, 0) / (double)n;
            best[j] = fmin(best[j], t[j]);
        }
        r[k] = t[1] / t[0];
    }
    qsort(r, 7, sizeof r[0], cmp_double); /* for the median */
    printf("budget at ax = %.2f g against ax = 0 (all inputs free, CPU): %.1f ns against %.1f ns "
           "(best of 7): %.2fx; median of 7 paired ratios %.2fx (target <= 1.5x)\n",
           ax / KCS_G_MPS2, 1e9 * best[1], 1e9 * best[0], best[1] / best[0], r[3]);
    bench_ax = ax;
}

int main(int argc, char **argv)
{
    kcs_gsl_handler_install();
    long n = bench_count(argc, argv, 2000000,
                         "bench-budget [EVALUATIONS] [DESIGN.yaml] [AX_G] [REPETITIONS]", "EVALUATIONS");
    const char *path = argc > 2 ? argv[2] : SOURCE_ROOT "/designs/sedan.yaml";
    bench_ax = argc > 3 ? atof(argv[3]) * KCS_G_MPS2 : 0.0;
    const int reps = argc > 4 ? atoi(argv[4]) : 7;
    kcs_design *d = bench_load_design(path);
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
    for (int mode = ALL_FREE; mode <= KC_FREE_HOISTED; mode++)
        repeat(w, base, L, n, mode, reps);
    if (bench_ax != 0.0)
        paired_ratio(w, base, L, n / 5 + 1, bench_ax);
    free(w);
    kcs_design_free(d);
    return 0;
}
