/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the trade-off front of two targets of a spec by the epsilon-constraint method
 * (docs/optimise.md "Trade-off fronts"). Target B is held at each of N values across the
 * part of its wanted range that the other targets allow; at each, Ipopt optimises target
 * A's metric (minimised, or maximised when A's target has a lower limit only) subject to
 * every other target, warm-started from the neighbouring point. Points run in worker
 * processes (Ipopt is not thread-safe), each sweeping a contiguous run of points.
 */
#ifndef KCSTEER_TARGET_FRONT_H
#define KCSTEER_TARGET_FRONT_H

#include <signal.h>
#include <stddef.h>

#include "common.h"
#include "error.h"
#include "message.h"
#include "spec.h"

/** Most points of a front. */
#define KCS_FRONT_MAX_POINTS 100

/** Options of kcs_target_front(). */
typedef struct kcs_front_options {
    int version;       ///< KCS_FRONT_OPTIONS_VERSION
    size_t points;     ///< 2 to KCS_FRONT_MAX_POINTS; default 20
    size_t jobs;       ///< worker processes, 1 to 64; default 1
    int max_iter;      ///< per solve; default 100
    double tol;        ///< Ipopt tolerance of the scaled problem; default 1e-7
    const volatile sig_atomic_t *stop; ///< optional: stop after the current iteration
} kcs_front_options;

#define KCS_FRONT_OPTIONS_VERSION 1
#define KCS_FRONT_OPTIONS_INIT {KCS_FRONT_OPTIONS_VERSION, 20, 1, 100, 1e-7, NULL}

/** One point of a front. */
typedef struct kcs_front_point {
    double held_b;            ///< the value target B is held at, in its metric's unit
    int status;               ///< KCS_OK: converged with every other target met; else the code
    double a, b;              ///< the metrics of targets A and B there, in their units
    size_t iterations;
    double x[KCS_SPEC_MAX_FREE];             ///< the free parameters, SI
    unsigned char at_lower[KCS_SPEC_MAX_FREE]; ///< 1: on its lower bound (within 1e-6 of its scale)
    unsigned char at_upper[KCS_SPEC_MAX_FREE];
} kcs_front_point;

/** A front; kcs_front_result_dispose() frees it. */
typedef struct kcs_front_result {
    size_t target_a, target_b; ///< indices into the spec's targets
    int maximise_a;            ///< 1: A is maximised (a lower limit only), else minimised
    double b_lo, b_hi;         ///< the range of B swept: its wanted range cut to what the
                               ///< other targets allow (metric unit)
    double base_a, base_b;     ///< the base design's values
    size_t n;                  ///< points, B ascending
    kcs_front_point *point;    ///< [n], owned
    int interrupted;           ///< 1: stopped through options.stop (the points are partial)
} kcs_front_result;

/**
 * The target of @p spec named by @p name: a metric that exactly one target has, or
 * "targets[N]". A speed target (constrained through q = K/L) and a relief constraint
 * cannot be on a front.
 *
 * @return KCS_OK; KCS_EINVAL with a message naming what is wrong
 */
KCS_API int kcs_target_front_find(size_t *index, const kcs_spec *spec, const char *name,
                                  kcs_error *err);

/**
 * Trace the front of targets @p target_a and @p target_b of @p spec.
 *
 * @return KCS_OK (points whose solve failed carry their own status); KCS_EINFEASIBLE (the
 *         other targets leave no range of B); KCS_EINVAL; KCS_ENOMEM; KCS_ERROR (a worker)
 */
KCS_API int kcs_target_front(kcs_front_result *out, const kcs_spec *spec, size_t target_a,
                             size_t target_b, const kcs_front_options *opts, kcs_error *err);

/** Free what @p r owns; NULL-safe, safe twice. */
KCS_API void kcs_front_result_dispose(kcs_front_result *r);

#endif /* KCSTEER_TARGET_FRONT_H */
