/* SPDX-License-Identifier: MIT */
/*
 * Benchmark: the batch API (include/kcsteer/batch.h) on bench-budget's problem — the
 * sedan with mass, CG position, tyre c1, axle stiffness, roll steer and lateral-force steer
 * free (+/- 10 %), and K, Df, Dr, the characteristic and critical speeds and the 2-DOF
 * natural frequency and damping at 27 m/s out — for every instruction set this CPU runs.
 *
 * usage: bench-batch [DESIGNS_PER_REPETITION] [REPETITIONS] [DESIGN.yaml]
 *
 * Figures, each the best and the median of the repetitions (one core; the machine may be
 * shared, so the best is the closer estimate of the core's rate):
 *  - "cached": one 4096-design batch, evaluated again and again (inputs and outputs stay
 *    in L2): the arithmetic rate, by the wall clock and by this thread's CPU time (which
 *    leaves out the time other processes had the core);
 *  - "streamed": one pass over 1e6 designs (36 MB in, 56 MB out): with memory traffic, by
 *    the wall clock and by the CPU time;
 *  - the divider's and square root's throughput, the kernel's limit (docs/batch.md), and the
 *    issue's target per instruction set against the best cached CPU-time figure.
 *
 * The limit. For this problem the kernel's fast path (every design passes) takes, per design,
 * counted in batch_kernel.c: 21 divisions (axle loads and forces 4, roll axis and gradient 2,
 * 1/C0, m_i/C0 and Cgam/C0 per axle 6, L/|K| 1, C_i = m_i/D_i 2, the 2-DOF modes 6) and 2
 * square roots (the speeds, omega_n), and about 190 additions and multiplications and 100
 * comparisons, absolute values and selects. The divider is the one unit that is not fully
 * pipelined: 21 t_div + 2 t_sqrt per design is the floor, with t_div and t_sqrt the measured
 * throughput per vector lane. The other operations issue on several pipes per cycle and
 * overlap with the divider.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <kcsteer/kcsteer.h>

#include "bench.h"

#define CHUNK 4096
#define STREAM 1000000
#define NFIELD 11
#define NMETRIC 7
#define MAX_REPS 101
#define DIVS_PER_DESIGN 21
#define SQRTS_PER_DESIGN 2
#define ADDMUL_PER_DESIGN 190
#define SELECT_PER_DESIGN 100

/* This thread's CPU time: on a shared machine, the time the core actually ran it. */
static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Sort @p t (seconds per unit) and give the best and the median. */
static void best_median(double *t, int n, double *best, double *median)
{
    qsort(t, (size_t)n, sizeof *t, cmp_double);
    *best = t[0];
    *median = n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

/* ---- divider and square root throughput: independent operations, vectorised ---------------- */

#define DIV_N 2048
#define OPS_LOOP(name, attr, expr)                                                  \
    attr static void name(double *restrict y, const double *restrict x, int reps)  \
    {                                                                               \
        for (int r = 0; r < reps; r++) {                                            \
            for (int i = 0; i < DIV_N; i++)                                         \
                y[i] = (expr);                                                      \
            __asm__ volatile("" : : "r"(y) : "memory");                             \
        }                                                                           \
    }
#define BASE_ATTR
OPS_LOOP(div_base, BASE_ATTR, x[i] / y[i])
OPS_LOOP(sqrt_base, BASE_ATTR, sqrt(x[i] + y[i]))
#if defined(__x86_64__) && defined(__GNUC__)
#define AVX2_ATTR __attribute__((target("avx2")))
#if defined(__clang__)
#define AVX512_ATTR __attribute__((target("avx512f,avx512dq,avx512vl")))
#else
#define AVX512_ATTR __attribute__((target("avx512f,avx512dq,avx512vl,prefer-vector-width=512")))
#endif
OPS_LOOP(div_avx2, AVX2_ATTR, x[i] / y[i])
OPS_LOOP(sqrt_avx2, AVX2_ATTR, sqrt(x[i] + y[i]))
OPS_LOOP(div_avx512, AVX512_ATTR, x[i] / y[i])
OPS_LOOP(sqrt_avx512, AVX512_ATTR, sqrt(x[i] + y[i]))
#endif

typedef void (*ops_fn)(double *restrict, const double *restrict, int);

/* Best ns per operation of @p f over @p reps repetitions. */
static double ops_ns(ops_fn f, int reps)
{
    static double x[DIV_N], y[DIV_N];
    for (int i = 0; i < DIV_N; i++) {
        x[i] = 1.0 + 1e-3 * i;
        y[i] = 1.0 + 1e-4 * i;
    }
    double t[MAX_REPS];
    const int inner = 2000;
    for (int r = 0; r < reps; r++) {
        double t0 = bench_now();
        f(y, x, inner);
        t[r] = (bench_now() - t0) / ((double)inner * DIV_N);
        for (int i = 0; i < DIV_N; i++)
            y[i] = 1.0 + 1e-4 * i; /* keep the operands normal */
    }
    double best, median;
    best_median(t, reps, &best, &median);
    return 1e9 * best;
}

/* ---- the batch ------------------------------------------------------------------------------- */

static void fill(double *par[NFIELD], size_t n, const kcs_vehicle *base, unsigned *seed)
{
    const double L = base->a_m + base->b_m;
    for (size_t i = 0; i < n; i++) {
        par[0][i] = base->mass_kg * bench_jitter(seed);
        double a = base->a_m * bench_jitter(seed);
        a = a > 0.8 * L ? 0.8 * L : a;
        par[1][i] = a;
        par[2][i] = L - a;
        par[3][i] = base->front.cornering_c1_per_rad * bench_jitter(seed);
        par[4][i] = base->rear.cornering_c1_per_rad * bench_jitter(seed);
        par[5][i] = base->front.axle_cornering_stiffness_n_per_rad * bench_jitter(seed);
        par[6][i] = base->rear.axle_cornering_stiffness_n_per_rad * bench_jitter(seed);
        par[7][i] = base->front.roll_steer * bench_jitter(seed);
        par[8][i] = base->rear.roll_steer * bench_jitter(seed);
        par[9][i] = base->front.lateral_force_steer_rad_per_n * bench_jitter(seed);
        par[10][i] = base->rear.lateral_force_steer_rad_per_n * bench_jitter(seed);
    }
}

static double checksum(double *const out[NMETRIC], size_t n)
{
    double s = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double speed = isfinite(out[3][i]) ? out[3][i] : out[4][i];
        s += out[0][i] + out[1][i] + out[2][i] + 1e-6 * speed + 1e-6 * (out[5][i] + out[6][i]);
    }
    return s;
}

int main(int argc, char **argv)
{
    kcs_gsl_handler_install();
    const long per_rep = argc > 1 ? atol(argv[1]) : 4000000;
    int reps = argc > 2 ? atoi(argv[2]) : 7;
    const char *path = argc > 3 ? argv[3] : SOURCE_ROOT "/designs/sedan.yaml";
    if (per_rep < CHUNK || reps < 1) {
        fprintf(stderr, "usage: bench-batch [DESIGNS_PER_REPETITION >= %d] [REPETITIONS] [DESIGN.yaml]\n",
                CHUNK);
        return 2;
    }
    if (reps > MAX_REPS)
        reps = MAX_REPS;
    kcs_design *d = bench_load_design(path);
    const kcs_vehicle *base = kcs_design_vehicle(d);
    const char *fields[NFIELD] = {
        "vehicle.mass", "vehicle.cg_to_front_axle", "vehicle.cg_to_rear_axle",
        "front.tyre.cornering_stiffness.c1", "rear.tyre.cornering_stiffness.c1",
        "front.axle_cornering_stiffness", "rear.axle_cornering_stiffness", "front.roll_steer",
        "rear.roll_steer", "front.lateral_force_steer", "rear.lateral_force_steer"};
    const char *names[NMETRIC] = {"K_deg_per_g", "Df_deg_per_g", "Dr_deg_per_g",
                                  "characteristic_speed_mps", "critical_speed_mps",
                                  "yaw_natural_frequency_hz", "yaw_damping_ratio"};
    const kcs_metric *ms[NMETRIC];
    for (int k = 0; k < NMETRIC; k++)
        kcs_metric_lookup(&ms[k], names[k], NULL);
    kcs_metric_args args = {.ay_mps2 = 0.0, .speed_mps = 27.0};
    kcs_batch *b = NULL;
    kcs_error err;
    if (kcs_batch_create(&b, base, fields, NFIELD, ms, NMETRIC, &args, &err) != KCS_OK) {
        fprintf(stderr, "bench-batch: %s\n", err.message);
        return 1;
    }
    double *par[NFIELD], *out[NMETRIC];
    for (int j = 0; j < NFIELD; j++)
        par[j] = malloc(STREAM * sizeof(double));
    for (int k = 0; k < NMETRIC; k++)
        out[k] = malloc(STREAM * sizeof(double));
    unsigned seed = 12345;
    fill(par, STREAM, base, &seed);
    const double *in[NFIELD];
    for (int j = 0; j < NFIELD; j++)
        in[j] = par[j];

    printf("bench-batch: %s, %d free fields, %d metrics, %d repetitions\n", path, NFIELD, NMETRIC,
           reps);
    double best_cpu[KCS_BATCH_ISA_AVX512 + 1] = {0};
    for (int isa = KCS_BATCH_ISA_BASELINE; isa <= KCS_BATCH_ISA_AVX512; isa++) {
        if (!kcs_batch_isa_supported((kcs_batch_isa)isa) ||
            kcs_batch_set_isa(b, (kcs_batch_isa)isa, NULL) != KCS_OK)
            continue;
        const long chunks = per_rep / CHUNK;
        double tc[MAX_REPS], tcpu[MAX_REPS], ts[MAX_REPS], tscpu[MAX_REPS], best, median;
        kcs_batch_eval(out, NULL, b, in, CHUNK, NULL); /* warm-up */
        for (int r = 0; r < reps; r++) {
            double t0 = bench_now(), c0 = bench_cpu_now();
            for (long c = 0; c < chunks; c++)
                kcs_batch_eval(out, NULL, b, in, CHUNK, NULL);
            tcpu[r] = (bench_cpu_now() - c0) / (double)(chunks * CHUNK);
            tc[r] = (bench_now() - t0) / (double)(chunks * CHUNK);
        }
        const double sum_cached = checksum(out, CHUNK);
        best_median(tc, reps, &best, &median);
        printf("%-8s cached   (%ld designs x %d): best %6.1f M designs/s (%5.2f ns), median %6.1f M/s "
               "(%5.2f ns); checksum %.12g\n",
               kcs_batch_isa_name((kcs_batch_isa)isa), chunks * CHUNK, reps, 1e-6 / best, 1e9 * best,
               1e-6 / median, 1e9 * median, sum_cached);
        best_median(tcpu, reps, &best, &median);
        best_cpu[isa] = best;
        printf("%-8s cached, CPU time:                 best %6.1f M designs/s (%5.2f ns), median %6.1f M/s "
               "(%5.2f ns)\n",
               kcs_batch_isa_name((kcs_batch_isa)isa), 1e-6 / best, 1e9 * best, 1e-6 / median,
               1e9 * median);
        for (int r = 0; r < reps; r++) {
            double t0 = bench_now(), c0 = bench_cpu_now();
            kcs_batch_eval(out, NULL, b, in, STREAM, NULL);
            tscpu[r] = (bench_cpu_now() - c0) / (double)STREAM;
            ts[r] = (bench_now() - t0) / (double)STREAM;
        }
        best_median(ts, reps, &best, &median);
        printf("%-8s streamed (%d designs x %d):    best %6.1f M designs/s (%5.2f ns), median %6.1f M/s "
               "(%5.2f ns); checksum %.12g\n",
               kcs_batch_isa_name((kcs_batch_isa)isa), STREAM, reps, 1e-6 / best, 1e9 * best,
               1e-6 / median, 1e9 * median, checksum(out, STREAM));
        best_median(tscpu, reps, &best, &median);
        printf("%-8s streamed, CPU time:               best %6.1f M designs/s (%5.2f ns), median %6.1f M/s "
               "(%5.2f ns)\n",
               kcs_batch_isa_name((kcs_batch_isa)isa), 1e-6 / best, 1e9 * best, 1e-6 / median,
               1e9 * median);
    }
    /* The kernel's limit: its divisions and square roots, one after another per lane. */
    struct {
        kcs_batch_isa isa;
        ops_fn div, sq;
    } ops[] = {
        {KCS_BATCH_ISA_BASELINE, div_base, sqrt_base},
#if defined(__x86_64__) && defined(__GNUC__)
        {KCS_BATCH_ISA_AVX2, div_avx2, sqrt_avx2},
        {KCS_BATCH_ISA_AVX512, div_avx512, sqrt_avx512},
#endif
    };
    for (size_t k = 0; k < sizeof ops / sizeof ops[0]; k++) {
        if (!kcs_batch_isa_supported(ops[k].isa))
            continue;
        const double tdiv = ops_ns(ops[k].div, reps), tsq = ops_ns(ops[k].sq, reps);
        const double floor_ns = DIVS_PER_DESIGN * tdiv + SQRTS_PER_DESIGN * tsq;
        const char *name = kcs_batch_isa_name(ops[k].isa);
        printf("%-8s divider: %.3f ns per division, %.3f ns per square root (best of %d)\n", name,
               tdiv, tsq, reps);
        printf("%-8s limit: %d divisions + %d square roots per design (and about %d additions and "
               "multiplications, %d comparisons and selects): %.2f ns, %.0f M designs/s; the "
               "kernel's best %.2f ns is %.0f %% of it\n",
               name, DIVS_PER_DESIGN, SQRTS_PER_DESIGN, ADDMUL_PER_DESIGN, SELECT_PER_DESIGN, floor_ns,
               1e3 / floor_ns, 1e9 * best_cpu[ops[k].isa], 100.0 * floor_ns / (1e9 * best_cpu[ops[k].isa]));
    }
    /* The targets: one core, CPU time, cached. */
    for (int isa = KCS_BATCH_ISA_BASELINE; isa <= KCS_BATCH_ISA_AVX512; isa++) {
        if (!(best_cpu[isa] > 0.0))
            continue;
        const double target = isa == KCS_BATCH_ISA_BASELINE ? 25.0 : 80.0;
        printf("%-8s target >= %.0f M designs/s on one core (CPU time, cached): best %.1f M designs/s, "
               "%s\n",
               kcs_batch_isa_name((kcs_batch_isa)isa), target, 1e-6 / best_cpu[isa],
               1e-6 / best_cpu[isa] >= target ? "met" : "not met");
    }
    for (int j = 0; j < NFIELD; j++)
        free(par[j]);
    for (int k = 0; k < NMETRIC; k++)
        free(out[k]);
    kcs_batch_free(b);
    kcs_design_free(d);
    return 0;
}
