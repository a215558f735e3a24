/* SPDX-License-Identifier: MIT */
/* kcsteer benchmarks: the clocks, the input loading and the perturbation the bench programs
 * share. */
#ifndef KCS_BENCH_H
#define KCS_BENCH_H

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <kcsteer/kcsteer.h>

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

/* The design (@p d non-NULL) or the spec at @p path, its findings freed; on failure the
 * findings, "PATH: cannot load" and exit(1) (a bench has no caller to tell). */
static inline void bench_load(const char *path, kcs_design **d, kcs_spec **spec)
{
    kcs_diag_list diags;
    kcs_diag_init(&diags);
    int rc = d ? kcs_design_load_file(d, path, &diags) : kcs_spec_load_file(spec, path, &diags);
    if (rc != KCS_OK) {
        for (size_t i = 0; i < diags.count; i++) {
            char buf[1024];
            kcs_error_format(&diags.items[i], buf, sizeof buf);
            fprintf(stderr, "%s\n", buf);
        }
        fprintf(stderr, "%s: cannot load\n", path);
        exit(1);
    }
    kcs_diag_dispose(&diags);
}

/** The spec at @p path, or exit(1). */
static inline kcs_spec *bench_load_spec(const char *path)
{
    kcs_spec *spec = NULL;
    bench_load(path, NULL, &spec);
    return spec;
}

/** The design at @p path, or exit(1). */
static inline kcs_design *bench_load_design(const char *path)
{
    kcs_design *d = NULL;
    bench_load(path, &d, NULL);
    return d;
}

/** A factor in [0.9, 1.1) from a linear congruential generator (reproducible variants). */
static inline double bench_jitter(unsigned *state)
{
    *state = *state * 1664525u + 1013904223u;
    return 0.9 + 0.2 * ((double)(*state >> 8) / 16777216.0);
}

/**
 * The count argv[1], @p deflt without it; when it is not a whole number >= 1 (none would
 * give no time per run: inf), "usage: USAGE: WHAT must be a whole number >= 1 (got 'ARG')"
 * and exit(2).
 */
static inline long bench_count(int argc, char **argv, long deflt, const char *usage,
                               const char *what)
{
    if (argc < 2)
        return deflt;
    char *end = NULL;
    long n = strtol(argv[1], &end, 10);
    if (end == argv[1] || *end || n < 1) {
        fprintf(stderr, "usage: %s: %s must be a whole number >= 1 (got '%s')\n", usage, what,
                argv[1]);
        exit(2);
    }
    return n;
}

#endif
