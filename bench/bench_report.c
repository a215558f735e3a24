/* SPDX-License-Identifier: MIT */
/*
 * Benchmark: the full target-setting report of the bundled sedan spec — load, optimise
 * (Ipopt), the design-space exploration (1024 Sobol samples), every section and chart
 * (PLplot SVG), the data files, and the atomic rename — per run. Goal: under 2 s.
 *
 * usage: bench-report [RUNS] [SPEC.yaml] [OUT_DIR]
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
    int runs = argc > 1 ? atoi(argv[1]) : 5;
    const char *path = argc > 2 ? argv[2] : SOURCE_ROOT "/specs/sedan-targets.yaml";
    const char *out = argc > 3 ? argv[3] : "bench-report.out";
    double best = HUGE_VAL, total = 0.0;
    size_t figures = 0;
    for (int i = 0; i < runs; i++) {
        double t0 = bench_now();
        kcs_spec *spec = bench_load_spec(path);
        kcs_report_options o = KCS_REPORT_OPTIONS_INIT;
        kcs_report_outcome res;
        kcs_error e;
        if (kcs_report_spec(&res, out, spec, &o, &e) != KCS_OK) {
            fprintf(stderr, "report failed: %s\n", e.message);
            return 1;
        }
        kcs_spec_free(spec);
        double t = bench_now() - t0;
        best = fmin(best, t);
        total += t;
        figures = res.figures;
    }
    printf("report of %s: %zu charts, best %.1f ms, mean %.1f ms over %d runs (goal 2000 ms)\n",
           path, figures, 1e3 * best, 1e3 * total / runs, runs);
    return 0;
}
