/* SPDX-License-Identifier: MIT */
/*
 * Benchmark: a 100 000-row K&C rig file (a roll test, 8 channels: toe and camber of four
 * wheels, with noise) parsed from memory and fitted on every channel, as `kcsteer kc` and a
 * design's {from: ...} do. Target: under 0.1 s per read-and-fit.
 *
 * usage: bench-kcdata [REPEATS] [ROWS]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/kcsteer.h>

#include "bench.h"

int main(int argc, char **argv)
{
    int repeats = argc > 1 ? atoi(argv[1]) : 10;
    long rows = argc > 2 ? atol(argv[2]) : 100000;
    static const char *const ch[] = {"front_toe_left", "front_toe_right", "front_camber_left",
                                     "front_camber_right", "rear_toe_left", "rear_toe_right",
                                     "rear_camber_left", "rear_camber_right"};
    size_t cap = (size_t)rows * 120 + 1024, len = 0;
    char *buf = malloc(cap);
    if (!buf)
        return 1;
    len += (size_t)snprintf(buf, cap, "# test: roll\nbody_roll_deg");
    for (int k = 0; k < 8; k++)
        len += (size_t)snprintf(buf + len, cap - len, ",%s_deg", ch[k]);
    buf[len++] = '\n';
    unsigned seed = 1;
    /* One cycle 0 -> 3 -> -3 -> 0 deg over the rows. */
    for (long i = 0; i < rows; i++) {
        double u = (double)i / (double)rows;
        double x = u < 0.25 ? 12.0 * u : u < 0.75 ? 3.0 - 12.0 * (u - 0.25) : -3.0 + 12.0 * (u - 0.75);
        len += (size_t)snprintf(buf + len, cap - len, "%.4f", x);
        for (int k = 0; k < 8; k++)
            len += (size_t)snprintf(buf + len, cap - len, ",%.5f",
                                    0.04 * (k + 1) * x + 0.003 * (bench_jitter(&seed) - 1.0));
        buf[len++] = '\n';
    }
    double best = HUGE_VAL, sum = 0.0, check = 0.0, wall_best = HUGE_VAL;
    for (int r = 0; r < repeats; r++) {
        double t0 = bench_cpu_now(), w0 = bench_now();
        kcs_kcdata *d;
        kcs_error e;
        if (kcs_kcdata_parse(&d, buf, len, "bench.csv", &e) != KCS_OK) {
            fprintf(stderr, "%s\n", e.message);
            return 1;
        }
        for (int k = 0; k < 8; k++) {
            kcs_kc_fit f;
            if (kcs_kcdata_fit(&f, d, 0, ch[k], 1.0 / KCS_DEG_PER_RAD, &e) != KCS_OK) {
                fprintf(stderr, "%s\n", e.message);
                return 1;
            }
            check += f.slope;
        }
        kcs_kcdata_free(d);
        double t = bench_cpu_now() - t0, w = bench_now() - w0;
        if (w < wall_best)
            wall_best = w;
        sum += t;
        if (t < best)
            best = t;
    }
    printf("kcdata: %ld rows x 9 columns (%.1f MB), read and 8 channels fitted: CPU best %.4f s, "
           "mean %.4f s over %d (wall best %.4f s; target < 0.1 s); check %.6f\n", rows,
           (double)len / 1e6, best, sum / repeats, repeats, wall_best, check / repeats);
    free(buf);
    return 0;
}
