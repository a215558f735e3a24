/* SPDX-License-Identifier: MIT */
/* kcsteer benchmarks: the clocks and the perturbation every bench program shares. */
#ifndef KCS_BENCH_H
#define KCS_BENCH_H

#include <time.h>

/** Wall-clock seconds (CLOCK_MONOTONIC). */
static inline double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/** This thread's CPU seconds: what load from other processes does not stretch. */
static inline double bench_cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/** A factor in [0.9, 1.1) from a linear congruential generator (reproducible variants). */
static inline double bench_jitter(unsigned *state)
{
    *state = *state * 1664525u + 1013904223u;
    return 0.9 + 0.2 * ((double)(*state >> 8) / 16777216.0);
}

#endif
