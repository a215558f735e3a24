/* SPDX-License-Identifier: MIT */
/*
 * Benchmark: a 20-point trade-off front of specs/sedan-steering-feel.yaml (18 valve-knot
 * parameters; the 0.5 g steering-wheel torque at 60 km/h minimised against the 0 g torque
 * gradient at 60 km/h, targets[8] and targets[0]) with 1 and with 2 worker processes: the
 * wall time of each, and the points that converged.
 *
 * usage: bench-front [POINTS] [SPEC.yaml [A B]]
 */
#include <stdio.h>
#include <stdlib.h>

#include <kcsteer/kcsteer.h>

#include "bench.h"

int main(int argc, char **argv)
{
    kcs_gsl_handler_install();
    const size_t points = argc > 1 ? (size_t)atoi(argv[1]) : 20;
    const char *path = argc > 2 ? argv[2] : SOURCE_ROOT "/specs/sedan-steering-feel.yaml";
    const char *na = argc > 4 ? argv[3] : "targets[8]", *nb = argc > 4 ? argv[4] : "targets[0]";
    kcs_spec *spec = bench_load_spec(path);
    size_t ia, ib;
    kcs_error e;
    if (kcs_target_front_find(&ia, spec, na, &e) || kcs_target_front_find(&ib, spec, nb, &e)) {
        fprintf(stderr, "front: %s\n", e.message);
        return 1;
    }
    for (size_t jobs = 1; jobs <= 2; jobs++) {
        kcs_front_options o = KCS_FRONT_OPTIONS_INIT;
        o.points = points;
        o.jobs = jobs;
        kcs_front_result r;
        double t0 = bench_now();
        int rc = kcs_target_front(&r, spec, ia, ib, &o, &e);
        double dt = bench_now() - t0;
        if (rc != KCS_OK) {
            fprintf(stderr, "front: %s\n", e.message);
            return 1;
        }
        size_t ok = 0, iters = 0;
        for (size_t k = 0; k < r.n; k++) {
            ok += r.point[k].status == KCS_OK;
            iters += r.point[k].iterations;
        }
        printf("%s: front of %zu points, --jobs %zu: %.2f s wall, %zu converged, %zu Ipopt "
               "iterations\n", spec->name, r.n, jobs, dt, ok, iters);
        kcs_front_result_dispose(&r);
    }
    kcs_spec_free(spec);
    return 0;
}
