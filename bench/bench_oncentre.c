/* SPDX-License-Identifier: MIT */
/*
 * Benchmark: the on-centre weave (3 cycles at 0.2 Hz, 0.2 g, with the steering system and
 * its friction) and the quasi-static on-centre metrics of a design, per call.
 *
 * usage: bench-oncentre [RUNS] [DESIGN.yaml]   (default: the nonlinear sedan, which has
 * column and rack friction and a speed-sensitive valve family)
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
    int runs = argc > 1 ? atoi(argv[1]) : 20;
    const char *path = argc > 2 ? argv[2] : SOURCE_ROOT "/designs/sedan-nonlinear.yaml";
    kcs_design *d = bench_load_design(path);
    const kcs_vehicle *v = kcs_design_vehicle(d);
    kcs_oncentre_result *r = kcs_oncentre_result_new();
    if (!r)
        return 1;
    kcs_error e;
    double best = HUGE_VAL, total = 0.0, qs_best = HUGE_VAL;
    for (int i = 0; i < runs; i++) {
        double t0 = bench_now();
        if (kcs_oncentre_compute(r, v, NULL, &e) != KCS_OK) {
            fprintf(stderr, "weave: %s\n", e.message);
            return 1;
        }
        double dt = bench_now() - t0;
        total += dt;
        best = fmin(best, dt);
        kcs_oncentre_metrics m;
        t0 = bench_now();
        if (kcs_oncentre_quasi_static(&m, v, NULL, &e) != KCS_OK)
            return 1;
        qs_best = fmin(qs_best, bench_now() - t0);
    }
    printf("%s: 3-cycle weave best %.2f ms, mean %.2f ms over %d runs; quasi-static metrics best "
           "%.1f us (one core)\n",
           kcs_design_name(d), 1e3 * best, 1e3 * total / runs, runs, 1e6 * qs_best);
    kcs_oncentre_result_free(r);
    kcs_design_free(d);
    return 0;
}
