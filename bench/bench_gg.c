/* SPDX-License-Identifier: MIT */
/*
 * Benchmark: the g-g diagram of 72 directions (kcs_gg_compute(), docs/traction.md) of
 * the FWD sedan (linear tyres: the limit is an inner wheel lifting) or of another design,
 * through the public API. The target is under 50 ms of CPU per diagram; the last line
 * prints it.
 *
 * usage: bench-gg [DIAGRAMS] [DESIGN.yaml]
 */
#include <stdio.h>
#include <stdlib.h>

#include <kcsteer/kcsteer.h>

#include "bench.h"

int main(int argc, char **argv)
{
    kcs_gsl_handler_install();
    long n = bench_count(argc, argv, 200, "bench-gg [DIAGRAMS] [DESIGN.yaml]", "DIAGRAMS");
    const char *path = argc > 2 ? argv[2] : SOURCE_ROOT "/designs/sedan.yaml";
    kcs_design *d = bench_load_design(path);
    const kcs_vehicle *v = kcs_design_vehicle(d);
    kcs_gg_point p[72];
    double checksum = 0.0, cpu[5];
    for (int pass = 0; pass < 2; pass++) {
        long count = pass == 0 ? n / 10 + 1 : n;
        double t0 = bench_now(), c0 = bench_cpu_now();
        for (long k = 0; k < count; k++) {
            if (kcs_gg_compute(p, 72, v, NULL) != KCS_OK)
                return 1;
            checksum += p[k % 72].ay_mps2;
        }
        double dt = bench_now() - t0, dc = bench_cpu_now() - c0;
        if (pass == 1)
            printf("%ld g-g diagrams of 72 directions in %.3f s: %.3f ms each (%.3f ms CPU; "
                   "checksum %.12g)\n", count, dt, 1e3 * dt / (double)count,
                   1e3 * dc / (double)count, checksum);
    }
    /* The figure: CPU time of one diagram, best and median of 5 runs of n/5. */
    const long per = n / 5 > 0 ? n / 5 : 1;
    for (int r = 0; r < 5; r++) {
        double c0 = bench_cpu_now();
        for (long k = 0; k < per; k++)
            if (kcs_gg_compute(p, 72, v, NULL) != KCS_OK)
                return 1;
        cpu[r] = (bench_cpu_now() - c0) / (double)per;
        for (int j = r; j > 0 && cpu[j] < cpu[j - 1]; j--) {
            const double x = cpu[j];
            cpu[j] = cpu[j - 1];
            cpu[j - 1] = x;
        }
    }
    printf("g-g diagram of 72 directions (%s): %.2f ms CPU (best of 5), median %.2f ms "
           "(target < 50 ms)\n", path, 1e3 * cpu[0], 1e3 * cpu[2]);
    kcs_design_free(d);
    return 0;
}
