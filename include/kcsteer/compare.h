/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: several vehicles side by side (docs/compare.md) — the understeer budget row by
 * row and every registered metric, with each vehicle's difference from the first.
 *
 * Rows, in this order: the budget rows of the front axle ("front.tyre", ...,
 * "front.steering_compliance") and of the rear axle ("rear.tyre", ...), in deg/g, as
 * kcs_budget_row_name(); "Df", "Dr" and "K" in deg/g; then every metric of the registry
 * (kcs_metric_at()) in the unit its name states. A metric that does not exist for a
 * vehicle, or cannot be evaluated for it (an on-centre metric without a steering system),
 * is NaN, and so is every difference it enters.
 */
#ifndef KCSTEER_COMPARE_H
#define KCSTEER_COMPARE_H

#include <stddef.h>

#include "common.h"
#include "design.h"
#include "error.h"
#include "metrics.h"

/** Current version of kcs_compare_options; set by KCS_COMPARE_OPTIONS_INIT. */
#define KCS_COMPARE_OPTIONS_VERSION 1

/** Options of kcs_compare_compute(). Start from KCS_COMPARE_OPTIONS_INIT. */
typedef struct kcs_compare_options {
    int version;        ///< KCS_COMPARE_OPTIONS_VERSION
    double ay_mps2;     ///< reference lateral acceleration of the budget and metrics, >= 0; 0
    double speed_mps;   ///< forward speed, >= 0; 0: KCS_REFERENCE_SPEED_MPS (100 km/h)
} kcs_compare_options;

/** Default options: the 0 g budget at 100 km/h. */
#define KCS_COMPARE_OPTIONS_INIT { KCS_COMPARE_OPTIONS_VERSION, 0.0, 0.0 }

/** What a row holds. */
typedef enum kcs_compare_kind {
    KCS_COMPARE_FRONT_ROW = 0, ///< a front budget row
    KCS_COMPARE_REAR_ROW = 1,  ///< a rear budget row
    KCS_COMPARE_TOTAL = 2,     ///< Df, Dr or K
    KCS_COMPARE_METRIC = 3,    ///< a registry metric
} kcs_compare_kind;

/** One row of the comparison. */
typedef struct kcs_compare_row {
    char name[48];              ///< "front.roll_steer", "K", "characteristic_speed_mps"
    const char *unit;           ///< "deg/g", the metric's unit ("" = dimensionless); static
    kcs_compare_kind kind;
    const kcs_metric *metric;   ///< KCS_COMPARE_METRIC: the registry entry, else NULL
    double *values;             ///< [n_vehicles] in @c unit; NaN: n/a
    double *diffs;              ///< [n_vehicles] values[i] - values[0]; NaN when either is
} kcs_compare_row;

/** Result of kcs_compare_compute(); release with kcs_compare_result_dispose(). */
typedef struct kcs_compare_result {
    size_t n_vehicles;          ///< >= 2; vehicle 0 is the reference
    size_t n_rows;
    kcs_compare_row *rows;      ///< [n_rows]
    double *storage;            ///< the values and diffs of every row (owned)
    double ay_mps2, speed_mps;  ///< the arguments used (speed 0 resolved)
} kcs_compare_result;

/**
 * Compare @p n vehicles, the first being the reference.
 *
 * @param[out] out the table; zeroed on failure. The caller owns it:
 *                 kcs_compare_result_dispose()
 * @param[in]  v   @p n vehicles (borrowed for the call)
 * @param[in]  n   >= 2
 * @param[in]  opt NULL: KCS_COMPARE_OPTIONS_INIT
 * @param[out] err optional; a budget failure names the vehicle in its note
 *                 ("in vehicle 2 of the comparison")
 * @return KCS_OK; KCS_EINVAL (fewer than 2 vehicles, a NULL vehicle, wrong options
 *         version, negative or non-finite ay or speed); KCS_ENOMEM; the error of
 *         kcs_budget_compute_at() for a vehicle whose budget cannot be computed
 */
KCS_API int kcs_compare_compute(kcs_compare_result *out, const kcs_vehicle *const *v, size_t n,
                                const kcs_compare_options *opt, kcs_error *err);

/** Release the contents of @p r and zero it; NULL and a zeroed result are no-ops. */
KCS_API void kcs_compare_result_dispose(kcs_compare_result *r);

#endif /* KCSTEER_COMPARE_H */
