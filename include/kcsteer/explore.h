/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: design-space exploration of a target spec (docs/explore.md) — sample plans
 * over the free parameters (full-factorial grid, Sobol, Latin hypercube, tolerance Monte
 * Carlo) and constant-memory statistics of the target metrics.
 *
 * Every plan is counter-based: sample k depends only on the plan (method, bounds, seed,
 * number of samples) and k, so any contiguous range [first, first + count) can be
 * generated on its own and equals the same indices of a full run. That is what makes a
 * run split over worker processes give the same samples whatever the number of workers.
 *
 * Values are SI, as kcs_spec_param (kcs_vehicle units).
 */
#ifndef KCSTEER_EXPLORE_H
#define KCSTEER_EXPLORE_H

#include <stddef.h>
#include <stdint.h>

#include "common.h"
#include "error.h"
#include "spec.h"

/** Most dimensions of a Sobol plan (GSL's gsl_qrng_sobol limit). */
#define KCS_EXPLORE_SOBOL_MAX_DIM 40
/** Samples per block of the Monte Carlo and LHS generators (one RNG seeding per block). */
#define KCS_EXPLORE_BLOCK 1024
/** Most histogram bins. */
#define KCS_EXPLORE_MAX_BINS 100
/** Fine bins per histogram bin, used for the percentiles. */
#define KCS_EXPLORE_FINE 50

typedef enum kcs_explore_method {
    KCS_EXPLORE_GRID = 0,       ///< full factorial, levels per parameter from N
    KCS_EXPLORE_SOBOL = 1,      ///< gsl_qrng_sobol scaled to [lower, upper]
    KCS_EXPLORE_LHS = 2,        ///< Latin hypercube over [lower, upper]
    KCS_EXPLORE_MONTECARLO = 3, ///< tolerance Monte Carlo around the base values
} kcs_explore_method;

typedef enum kcs_explore_dist {
    KCS_EXPLORE_NORMAL = 0,  ///< base + N(0, sigma), sigma = (upper - lower) / 6; not clipped
    KCS_EXPLORE_UNIFORM = 1, ///< uniform over [lower, upper]
} kcs_explore_dist;

/** A sample plan. Fill with kcs_explore_plan_init(); plain data, copyable. */
typedef struct kcs_explore_plan {
    kcs_explore_method method;
    kcs_explore_dist dist;   ///< KCS_EXPLORE_MONTECARLO only
    uint64_t seed;           ///< MONTECARLO and LHS
    size_t n_dims;           ///< the spec's free parameters
    uint64_t n_samples;      ///< total; for a grid levels^n_dims (may exceed the request)
    unsigned levels;         ///< grid levels per parameter, >= 2; 0 for other methods
    double lower[KCS_SPEC_MAX_FREE];
    double upper[KCS_SPEC_MAX_FREE];
    double base[KCS_SPEC_MAX_FREE];
} kcs_explore_plan;

/**
 * Set up a plan over the free parameters of @p spec.
 *
 * @param requested number of samples, >= 1; a grid uses levels = max(2, round(N^(1/n)))
 *                  and levels^n samples in all
 * @return KCS_OK; KCS_EINVAL (no samples, Sobol beyond 40 dimensions, a grid of more than
 *         2^53 samples)
 */
KCS_API int kcs_explore_plan_init(kcs_explore_plan *plan, const kcs_spec *spec,
                                  kcs_explore_method method, kcs_explore_dist dist,
                                  uint64_t requested, uint64_t seed, kcs_error *err);

/**
 * Samples [first, first + count) of @p plan into @p out, row-major (count x n_dims), SI.
 * Depends only on the plan and the indices. Sobol is generated sequentially from index 0
 * (skipping to @p first costs first * n_dims steps); the others start anywhere at once.
 *
 * @return KCS_OK; KCS_EINVAL (indices beyond n_samples); KCS_ENOMEM
 */
KCS_API int kcs_explore_samples(const kcs_explore_plan *plan, uint64_t first, size_t count,
                                double *out, kcs_error *err);

/** What a kcs_explore_stat has seen so far. */
typedef struct kcs_explore_summary {
    uint64_t n;             ///< finite values seen
    uint64_t n_nan;         ///< non-finite values (a metric that does not exist, failures)
    double mean;            ///< of the finite values (Welford); 0 when n is 0
    double min, max;        ///< of the finite values; +HUGE_VAL, -HUGE_VAL when n is 0
    double lo, hi;          ///< histogram range, fixed before the run
    unsigned bins;          ///< histogram bins, 1 to KCS_EXPLORE_MAX_BINS
    uint64_t below, above;  ///< values outside [lo, hi], counted in the edge bins too
} kcs_explore_summary;

/**
 * Running statistics of one scalar, constant memory: Welford's mean and sum of squared
 * deviations, mergeable (Chan et al.), and a fine histogram of bins * KCS_EXPLORE_FINE
 * cells for the quantiles (about 40 kB, so opaque: kcs_explore_stat_new(),
 * kcs_explore_stat_free()).
 */
typedef struct kcs_explore_stat kcs_explore_stat;

/** New statistics with a histogram of @p bins bins (clamped to 1..KCS_EXPLORE_MAX_BINS)
 *  over [lo, hi] (widened when lo == hi, 0..1 when not finite); NULL when out of memory. */
KCS_API kcs_explore_stat *kcs_explore_stat_new(double lo, double hi, unsigned bins);
/** Free @p s; NULL is a no-op. */
KCS_API void kcs_explore_stat_free(kcs_explore_stat *s);
/** The counts, moments and range of @p s, owned by @p s (updated as values are added). */
KCS_API const kcs_explore_summary *kcs_explore_stat_summary(const kcs_explore_stat *s);
/** Add one value. */
KCS_API void kcs_explore_stat_add(kcs_explore_stat *s, double x);
/** Merge @p b into @p a (Chan et al. for mean and m2; same histogram range required). */
KCS_API void kcs_explore_stat_merge(kcs_explore_stat *a, const kcs_explore_stat *b);
/** Forget every value of @p s (its histogram range stays). */
KCS_API void kcs_explore_stat_clear(kcs_explore_stat *s);
/** The most bytes kcs_explore_stat_pack() writes for @p s. */
KCS_API size_t kcs_explore_stat_packed_max(const kcs_explore_stat *s);
/**
 * Pack @p s into @p buf (a worker sends its partial statistics so): the counts, moments and
 * range, and only the fine cells that are not empty. Returns the bytes written.
 */
KCS_API size_t kcs_explore_stat_pack(void *buf, const kcs_explore_stat *s);
/**
 * Merge the packed statistics at @p buf (at most @p len bytes, packed from statistics of
 * the same range and bins) into @p a, as kcs_explore_stat_merge() does. Returns the bytes
 * read; 0 when they are cut short or do not fit @p a (then @p a is unchanged).
 */
KCS_API size_t kcs_explore_stat_merge_packed(kcs_explore_stat *a, const void *buf, size_t len);
/** Sample standard deviation (n - 1); NaN below 2 values. */
KCS_API double kcs_explore_stat_stddev(const kcs_explore_stat *s);
/** Count of histogram bin @p i (< bins). */
KCS_API uint64_t kcs_explore_stat_bin(const kcs_explore_stat *s, unsigned i);
/**
 * The @p p quantile (0..1) from the fine histogram, linear within a fine bin: resolution
 * (hi - lo) / (bins * KCS_EXPLORE_FINE); values outside [lo, hi] count at the edges.
 */
KCS_API double kcs_explore_stat_quantile(const kcs_explore_stat *s, double p);

/**
 * Margin of @p value for target @p t: the distance inside [min, max] (negative outside),
 * -HUGE_VAL for NaN. HUGE_VAL, a speed beyond every speed (kcs_spec_target_eval()),
 * meets a min and misses a finite max. The target is met when the margin is >= 0.
 */
KCS_API double kcs_explore_margin(const kcs_spec_target *t, double value);

#endif /* KCSTEER_EXPLORE_H */
