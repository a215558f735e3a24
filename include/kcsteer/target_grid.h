/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: buildable values — round an optimum to the grid of the free parameters that
 * carry `step:` or `values:` in the spec (docs/optimise.md "Buildable values"), searching
 * the neighbouring grid points, and say whether the rounded design meets every target.
 */
#ifndef KCSTEER_TARGET_GRID_H
#define KCSTEER_TARGET_GRID_H

#include <stddef.h>

#include "common.h"
#include "error.h"
#include "spec.h"

/** Most parameters on a grid whose two neighbours are both searched (2^12 designs). */
#define KCS_GRID_SEARCH_MAX 12

/** The rounded design. */
typedef struct kcs_grid_result {
    size_t n_grid;                 ///< free parameters on a grid (0: nothing to round)
    double x[KCS_SPEC_MAX_FREE];   ///< the rounded point, SI (continuous where no grid)
    size_t tried;                  ///< grid designs evaluated
    int met;                       ///< 1: the rounded design meets every target
    size_t worst;                  ///< the target with the smallest margin (or the largest miss)
    double worst_margin;           ///< its margin in the metric's unit (< 0: missed by that);
                                   ///< +-HUGE_VAL for a speed that does not exist
} kcs_grid_result;

/**
 * Round @p x (an optimum of @p spec, SI) to the grids: each parameter with `step:` or
 * `values:` takes the grid point below or above it (both searched for up to
 * KCS_GRID_SEARCH_MAX parameters, the nearest beyond), the others keep their value. Of the
 * designs that meet every target the least change from the base wins (the spec's
 * least-change measure, each parameter over its bound range); when none does, the one
 * with the smallest worst miss (in units of each target's tolerance).
 *
 * @return KCS_OK; the errors of kcs_spec_target_eval() at the rounded point
 */
KCS_API int kcs_target_round(kcs_grid_result *out, const kcs_spec *spec, const double *x,
                             kcs_error *err);

#endif /* KCSTEER_TARGET_GRID_H */
