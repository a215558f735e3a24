/* SPDX-License-Identifier: MIT */
/*
 * Benchmark: the bundled sedan spec optimised end to end (Ipopt, least change, finite-
 * difference metric derivatives), per run; also the iteration count.
 *
 * usage: bench-optimise [RUNS] [SPEC.yaml]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <kcsteer/kcsteer.h>

#include "bench.h"

int main(int argc, char **argv)
{
    kcs_gsl_handler_install();
    int runs = argc > 1 ? atoi(argv[1]) : 10;
    const char *path = argc > 2 ? argv[2] : SOURCE_ROOT "/specs/sedan-targets.yaml";
    kcs_spec *spec = bench_load_spec(path);
    kcs_target_result *r = malloc(sizeof *r);
    kcs_target_result_init(r);
    double best = HUGE_VAL, total = 0.0;
    size_t iterations = 0;
    kcs_error e;
    for (int i = 0; i < runs; i++) {
        double t0 = bench_now();
        int rc = kcs_target_optimise(r, spec, NULL, &e);
        double dt = bench_now() - t0;
        if (rc != KCS_OK) {
            fprintf(stderr, "optimise: %s\n", r->message);
            return 1;
        }
        iterations = r->run.iterations;
        total += dt;
        best = fmin(best, dt);
    }
    printf("%s: %zu Ipopt iterations; best %.1f ms, mean %.1f ms per optimisation over %d runs "
           "(one core)\n",
           spec->name, iterations, 1e3 * best, 1e3 * total / runs, runs);
    kcs_target_result_dispose(r);
    free(r);
    kcs_spec_free(spec);
    return 0;
}
