/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: target optimisation — find the design parameters of a spec (include/kcsteer/
 * spec.h) that meet its targets with the least change from the base design, or say which
 * targets conflict, by how much, and which bounds hold them back.
 *
 * The nonlinear program (docs/optimiser.md): variables are the free parameters in SI,
 * bounded, each with a scale s (its bound range, or 100 times its magnitude when the
 * range is wider than that); with the least-change objective f = sum ((x - base)/s)^2
 * and each target a constraint min <= metric(x) <= max; with weighted errors the targets
 * become the objective sum w (excess/scale)^2 and there are no constraints. Metric
 * derivatives are central finite differences (the optim layer's step per variable).
 * Ipopt sees each target as (metric - ref)/scale (ref the middle of its range or its
 * one limit; scale the tolerance, half the range, or 5 % of the limit's or base value's
 * magnitude, never 0). When Ipopt finds the constrained problem infeasible, the elastic
 * problem
 *   min sum (p_j + n_j)   s.t.   min_j <= metric_j(x) - scale_j (p_j - n_j) <= max_j,
 * p, n >= 0 (plus 1e-4 of the least change), is solved to report the smallest violation
 * of each target.
 */
#ifndef KCSTEER_TARGET_H
#define KCSTEER_TARGET_H

#include <stddef.h>

#include "common.h"
#include "design.h"
#include "error.h"
#include "optim.h"
#include "spec.h"

/** How a multi-start run screens its start points (kcs_target_options.screen). */
typedef enum kcs_target_screen_path {
    KCS_TARGET_SCREEN_AUTO = 0, ///< the batch path (batch.h) where the spec's free fields and
                                ///< metrics allow it, kcs_spec_eval_targets() otherwise
    KCS_TARGET_SCREEN_SCALAR,   ///< kcs_spec_eval_targets() at each point
    KCS_TARGET_SCREEN_BATCH,    ///< the batch path; KCS_EINVAL when the spec does not allow it
} kcs_target_screen_path;

/** Options of kcs_target_optimise(). */
typedef struct kcs_target_options {
    int version;       ///< KCS_TARGET_OPTIONS_VERSION
    int progress;      ///< 1: progress to the messenger (Ipopt iterations; finished starts)
    int max_iter;      ///< default 100
    double tol;        ///< Ipopt tolerance of the scaled problem; default 1e-7
    size_t starts;     ///< 1: from the base design; N > 1: also from N - 1 Sobol points of the box
    int derivative_test; ///< 1: Ipopt's first-order derivative checker on each run
    size_t jobs;       ///< worker processes for a multi-start run (1 to KCS_TARGET_JOBS_MAX)
    const volatile sig_atomic_t *stop; ///< optional: set by a signal handler to stop the run
                       ///< after the current iteration (result.interrupted); NULL = never
    kcs_messenger message; ///< where progress goes (see progress); default none (dropped)
    size_t solve;      ///< with starts > 1: Ipopt runs from the base design and the solve - 1
                       ///< best-screened Sobol points (kcs_target_screen()); 0: the default
                       ///< KCS_TARGET_SOLVE_DEFAULT(starts); more than starts: all of them
    kcs_target_screen_path screen; ///< how the starts are screened; results do not depend on it
} kcs_target_options;

#define KCS_TARGET_OPTIONS_VERSION 1
#define KCS_TARGET_OPTIONS_INIT \
    {KCS_TARGET_OPTIONS_VERSION, 0, 100, 1e-7, 1, 0, 1, NULL, {NULL, NULL}, 0, KCS_TARGET_SCREEN_AUTO}

/** Starts Ipopt runs from by default out of @p n screened: min(n, 8 + n/100). */
#define KCS_TARGET_SOLVE_DEFAULT(n) ((n) < 8 + (n) / 100 ? (n) : 8 + (n) / 100)

/** Most worker processes of a multi-start run (Ipopt and MUMPS are not thread-safe, so
 *  parallel starts run in forked processes; results do not depend on the count). */
#define KCS_TARGET_JOBS_MAX 64

/** Most distinct local optima kept from a multi-start run. */
#define KCS_TARGET_OPTIMA_MAX 16

/** A local optimum found from one start. */
typedef struct kcs_target_optimum {
    size_t start;                  ///< index of the start (0 = the base design)
    double objective;
    double x[KCS_SPEC_MAX_FREE];   ///< SI
    size_t times_found;            ///< starts that converged to it
} kcs_target_optimum;

/** One free parameter after the run. */
typedef struct kcs_target_param {
    double base;        ///< SI
    double optimum;     ///< SI, within [lower, upper]
    int at_lower;       ///< 1 when the optimum sits on the lower bound (within 1e-6 of its scale)
    int at_upper;
    double mult_lower;  ///< bound multipliers: the objective's sensitivity to each bound
    double mult_upper;
} kcs_target_param;

/** One target after the run. */
typedef struct kcs_target_outcome {
    double achieved;     ///< metric at the optimum, in its unit; for a speed, HUGE_VAL beyond
                         ///< every speed and NaN when none (kcs_spec_target_eval())
    double base_value;   ///< metric of the base design (as achieved)
    double achieved_q;   ///< the constrained quantity at the optimum (q = K/L for a speed)
    double base_q;       ///< the constrained quantity of the base design
    double margin;       ///< distance inside [min, max] to the nearer limit (< 0: violated);
                         ///< +-HUGE_VAL for a speed beyond every speed or none
    double violation;    ///< how far outside [min, max] (0 when met)
    double multiplier;   ///< Ipopt's constraint multiplier: objective per unit of the target's
                         ///< metric (Ipopt's sign)
    int met;             ///< 1 when min - tol <= achieved <= max + tol
    char limited_by[256];///< for a violated target: the bounds that hold it back
} kcs_target_outcome;

/** Result of kcs_target_optimise(); dispose with kcs_target_result_dispose(). */
typedef struct kcs_target_result {
    int status;               ///< KCS_OK only when every target is met
    int elastic;              ///< 1: the targets conflict; the elastic problem was solved
    char message[256];        ///< plain-English outcome
    kcs_optim_result run;     ///< the Ipopt run behind the reported point (history, status)
    size_t n, m;
    kcs_target_param param[KCS_SPEC_MAX_FREE];
    kcs_target_outcome target[KCS_SPEC_MAX_TARGETS];
    kcs_vehicle *optimum;     ///< the optimised model (owned; NULL before a result)
    size_t starts;            ///< starts screened (1: the base design alone)
    size_t solved;            ///< starts Ipopt ran from (the base and the best-screened)
    int screened_batch;       ///< 1: the starts were screened through the batch path
    size_t n_optima;          ///< distinct feasible local optima found (multi-start)
    kcs_target_optimum optima[KCS_TARGET_OPTIMA_MAX]; ///< sorted by objective
    int derivative_errors;    ///< with derivative_test: errors reported by Ipopt's checker
    int interrupted;          ///< 1: stopped through options.stop; the point shown is the last
                              ///< iterate, not an optimum (status KCS_ENOCONVERGE)
} kcs_target_result;

/** Prepare @p r for kcs_target_optimise(). */
KCS_API void kcs_target_result_init(kcs_target_result *r);

/** Free what @p r owns. NULL-safe; safe twice. */
KCS_API void kcs_target_result_dispose(kcs_target_result *r);

/**
 * Optimise @p spec. Ipopt is not thread-safe: one call per process at a time.
 *
 * @return KCS_OK (every target met); KCS_EINFEASIBLE (the targets conflict: the
 *         result holds the elastic point, each target's violation and its limiting
 *         bounds); KCS_ENOCONVERGE; KCS_ENUMERIC; KCS_ENOMEM; KCS_EINVAL
 */
KCS_API int kcs_target_optimise(kcs_target_result *out, const kcs_spec *spec,
                                const kcs_target_options *opts, kcs_error *err);

/**
 * The screening merit of @p count candidate start points of @p spec (row-major,
 * spec->n_free values each, SI, within the bounds): the least-change objective
 * sum ((x_i - base_i)/s_i)^2 plus the scaled violation sum_j excess_j / scale_j (the
 * parameter and target scales of the optimiser, target.h: an l1 penalty of unit weight in
 * the scaled problem Ipopt sees), HUGE_VAL where a target cannot be evaluated. A
 * multi-start run solves from the lowest merits (ties: the lower index).
 *
 * @param[out] merit    @p count values
 * @param[out] batched  optional: 1 when the batch path evaluated them
 * @param[in]  path     KCS_TARGET_SCREEN_AUTO, _SCALAR or _BATCH (the values agree to
 *                      about 1e-12 relative)
 * @return KCS_OK; KCS_EINVAL (no spec or points; _BATCH where the spec's fields or metrics
 *         need the scalar path); the base design's evaluation error; KCS_ENOMEM
 */
KCS_API int kcs_target_screen(double *merit, int *batched, const kcs_spec *spec, const double *x,
                              size_t count, kcs_target_screen_path path, kcs_error *err);

#endif /* KCSTEER_TARGET_H */
