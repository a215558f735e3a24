/* SPDX-License-Identifier: MIT */
/*
 * Benchmark: the full nonlinear steady-state sweep (kcs_sweep_compute) from 0 to 0.8 g in
 * 0.01 g steps on the 100 m constant radius — 81 points, each with the per-wheel solve,
 * the steering system (torsion-bar torque, assist), the tangent budget and its
 * reconciliation by central differences — per design, on one core. The goal is < 2 ms.
 *
 * usage: bench-sweep [SWEEPS] [DESIGN.yaml ...]
 * Default: 2000 sweeps of each reference design. Each design is also timed with a
 * Magic-Formula tyre added to both axles (mu 1.0, C 1.35, E -0.5, load sensitivity
 * -0.12), which is the slower path (and may end at the limit before 0.8 g).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <kcsteer/kcsteer.h>

#include "bench.h"

#define NPTS 128

static int run(const char *label, const kcs_vehicle *v, long n, kcs_sweep_point *pts)
{
    kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
    o.ay_max_mps2 = 0.8 * KCS_G_MPS2;
    kcs_sweep_summary s;
    kcs_error e;
    double checksum = 0.0, best = HUGE_VAL;
    for (long pass = 0; pass < 2; pass++) {
        long count = pass == 0 ? n / 10 + 1 : n;
        double t0 = bench_now();
        for (long k = 0; k < count; k++) {
            double t1 = bench_now();
            if (kcs_sweep_compute(pts, NPTS, &s, v, &o, &e) != KCS_OK) {
                fprintf(stderr, "%s: %s\n", label, e.message);
                return 1;
            }
            double dt1 = bench_now() - t1;
            if (dt1 < best)
                best = dt1;
            checksum += pts[s.n_points - 1].steer_rad + pts[s.n_points - 1].torsion_bar_torque_nm;
        }
        double dt = bench_now() - t0;
        if (pass == 1)
            printf("%-44s %3zu points (%s) %8.3f ms per sweep (best %.3f ms), %6.2f us per "
                   "point; checksum %.9g\n",
                   label, s.n_points, kcs_sweep_stop_name(s.stop), 1e3 * dt / (double)count,
                   1e3 * best, 1e6 * dt / (double)count / (double)s.n_points, checksum);
    }
    return 0;
}

int main(int argc, char **argv)
{
    kcs_gsl_handler_install();
    long n = argc > 1 ? atol(argv[1]) : 2000;
    static const char *defaults[] = {
        SOURCE_ROOT "/designs/sedan.yaml",        SOURCE_ROOT "/designs/buick-1949.yaml",
        SOURCE_ROOT "/designs/ferrari-monza.yaml", SOURCE_ROOT "/designs/arbitrary-understeer.yaml",
        SOURCE_ROOT "/designs/arbitrary-neutral.yaml", SOURCE_ROOT "/designs/arbitrary-oversteer.yaml",
    };
    const char **paths = argc > 2 ? (const char **)(argv + 2) : defaults;
    int np = argc > 2 ? argc - 2 : (int)(sizeof defaults / sizeof defaults[0]);
    kcs_sweep_point *pts = malloc(NPTS * sizeof *pts);
    if (!pts)
        return 1;
    int rc = 0;
    for (int i = 0; i < np && !rc; i++) {
        kcs_design *d = bench_load_design(paths[i]);
        const char *base = strrchr(paths[i], '/') ? strrchr(paths[i], '/') + 1 : paths[i];
        kcs_vehicle v = *kcs_design_vehicle(d);
        char label[128];
        snprintf(label, sizeof label, "%s (linear tyres)", base);
        rc = run(label, &v, n, pts);
        kcs_magic_formula mf = {1, 1.0, -0.12, 0.0, 1.35, -0.5};
        v.front.magic_formula = v.rear.magic_formula = mf;
        snprintf(label, sizeof label, "%s (Magic Formula)", base);
        if (!rc)
            rc = run(label, &v, n, pts);
        kcs_design_free(d);
    }
    free(pts);
    return rc;
}
