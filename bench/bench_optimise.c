/* SPDX-License-Identifier: MIT */
/*
 * Benchmark: the bundled sedan spec optimised end to end (kcs_target_optimise()) beside the
 * solver's floor, HS071 (Hock & Schittkowski no. 71, the Ipopt example, exact derivatives)
 * through the same Ipopt wrapper (kcs_optim_nlp_run()). Paired runs, alternated; process
 * CPU time, so that load from other processes does not count. Prints the best and the
 * median per run of each and their ratio (issue 15's target: optimise within 1.2x of the
 * floor).
 *
 * usage: bench-optimise [RUNS] [SPEC.yaml]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <kcsteer/kcsteer.h>

#include "bench.h"
#include "hs071.h"

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* One HS071 solve (exact derivatives); its iteration count in @p iters. */
static int hs071_solve(size_t *iters)
{
    const kcs_optim_nlp p = hs071(1);
    kcs_optim_result r = KCS_OPTIM_RESULT_INIT;
    kcs_error e;
    int rc = kcs_optim_nlp_run(&r, &p, NULL, &e);
    *iters = r.iterations;
    kcs_optim_result_dispose(&r);
    return rc;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int main(int argc, char **argv)
{
    kcs_gsl_handler_install();
    int runs = argc > 1 ? atoi(argv[1]) : 10;
    if (runs < 1)
        runs = 1;
    const char *path = argc > 2 ? argv[2] : SOURCE_ROOT "/specs/sedan-targets.yaml";
    kcs_spec *spec = bench_load_spec(path);
    kcs_target_result *r = malloc(sizeof *r);
    double *ts = malloc((size_t)runs * sizeof *ts), *th = malloc((size_t)runs * sizeof *th);
    if (!r || !ts || !th)
        return 1;
    kcs_target_result_init(r);
    size_t iterations = 0, hs_iters = 0;
    kcs_error e;
    for (int i = 0; i < runs; i++) {
        double t0 = cpu_now();
        int rc = kcs_target_optimise(r, spec, NULL, &e);
        double t1 = cpu_now();
        if (rc != KCS_OK) {
            fprintf(stderr, "optimise: %s\n", r->message);
            return 1;
        }
        if (hs071_solve(&hs_iters) != KCS_OK) {
            fprintf(stderr, "hs071: did not solve\n");
            return 1;
        }
        th[i] = cpu_now() - t1;
        ts[i] = t1 - t0;
        iterations = r->run.iterations;
    }
    double bs = ts[0], bh = th[0];
    for (int i = 1; i < runs; i++) {
        bs = fmin(bs, ts[i]);
        bh = fmin(bh, th[i]);
    }
    const double ms = median(ts, runs), mh = median(th, runs);
    printf("%s: %zu Ipopt iterations; best %.2f ms, median %.2f ms CPU per optimisation\n",
           spec->name, iterations, 1e3 * bs, 1e3 * ms);
    printf("HS071 through the same wrapper (exact derivatives): %zu iterations; best %.2f ms, "
           "median %.2f ms CPU per run\n", hs_iters, 1e3 * bh, 1e3 * mh);
    printf("ratio to the floor: %.2fx best, %.2fx median over %d paired runs (target <= 1.2x)\n",
           bs / bh, ms / mh, runs);
    free(ts);
    free(th);
    kcs_target_result_dispose(r);
    free(r);
    kcs_spec_free(spec);
    return 0;
}
