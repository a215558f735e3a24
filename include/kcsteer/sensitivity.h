/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the contribution of each design parameter to the metrics (docs/sensitivity.md)
 * — local derivatives, normalised elasticities and the swing of each metric over each
 * parameter's range or tolerance (the bars of a tornado chart).
 *
 * For parameter p (a numeric design field, kcs_vehicle_field_lookup()) and metric M
 * (kcs_metric_at()), with the vehicle's other fields held:
 *   derivative  dM/dp by central differences, M(p + h) - M(p - h) over 2h, with
 *               h = max(rel_step |p|, 1e-6 default units of the field); at a bound of
 *               the field's valid range the one-sided second-order form
 *               (-3 M(p) + 4 M(p + h) - M(p + 2h)) / 2h, pointing into the range
 *   elasticity  (dM/dp) p / M: the relative change of M per relative change of p
 *               (0.5: 1 % more p gives 0.5 % more M); NaN when M or p is 0 or M is NaN
 *   swing       M(hi) - M(lo) over the parameter's range [lo, hi]
 * Units: a metric's values are in the unit its name states (K_deg_per_g: deg/g);
 * parameter values, lo and hi are SI as stored in kcs_vehicle; `derivative` is per SI
 * unit of the field and `derivative_per_unit` per the field's default unit (the unit of a
 * bare number in a design file: deg/g per deg/kN for K and front.lateral_force_steer).
 */
#ifndef KCSTEER_SENSITIVITY_H
#define KCSTEER_SENSITIVITY_H

#include <stddef.h>

#include "common.h"
#include "design.h"
#include "error.h"
#include "metrics.h"
#include "spec.h"

/** Current version of kcs_sensitivity_options; set by KCS_SENSITIVITY_OPTIONS_INIT. */
#define KCS_SENSITIVITY_OPTIONS_VERSION 1

/** Options of kcs_sensitivity_compute(). Start from KCS_SENSITIVITY_OPTIONS_INIT. */
typedef struct kcs_sensitivity_options {
    int version;                    ///< KCS_SENSITIVITY_OPTIONS_VERSION
    double ay_mps2;                 ///< reference lateral acceleration of the metrics, >= 0; 0
    double speed_mps;               ///< forward speed, >= 0; 0: KCS_REFERENCE_SPEED_MPS
    double swing_fraction;          ///< without a spec: the range is p (1 -+ fraction),
                                    ///< clipped to the valid range; > 0; 0.1
    double rel_step;                ///< relative finite-difference step, > 0; 1e-3
    const kcs_metric *const *metrics; ///< the metrics (borrowed); NULL: the default set
                                    ///< (kcs_sensitivity_default_metrics())
    size_t n_metrics;               ///< entries of @c metrics
} kcs_sensitivity_options;

/** Default options: 0 g, 100 km/h, +-10 %, step 1e-3, the default metrics. */
#define KCS_SENSITIVITY_OPTIONS_INIT { KCS_SENSITIVITY_OPTIONS_VERSION, 0.0, 0.0, 0.1, 1e-3, NULL, 0 }

/** Where a parameter's swing range comes from. */
typedef enum kcs_sensitivity_range {
    KCS_SENSITIVITY_RANGE_NONE = 0,     ///< no range: the value is 0 and there is no spec (no swing)
    KCS_SENSITIVITY_RANGE_FRACTION = 1, ///< p (1 -+ swing_fraction), clipped to the valid range
    KCS_SENSITIVITY_RANGE_SPEC = 2,     ///< the spec's free-parameter bounds [lower, upper] (the
                                 ///< tolerance band of a Monte Carlo spec: +-3 sigma)
} kcs_sensitivity_range;

/** One parameter (a row of the result). */
typedef struct kcs_sensitivity_param {
    kcs_field_ref field;         ///< the design field (static strings)
    double value;                ///< the vehicle's value, SI
    double lo, hi;               ///< swing range, SI; NaN with KCS_SENSITIVITY_RANGE_NONE
    kcs_sensitivity_range range;        ///< where lo and hi come from
    double step;                 ///< finite-difference step h, SI
    int one_sided;               ///< 0 central; +1 forward (at the lower bound); -1 backward
} kcs_sensitivity_param;

/** The sensitivity of one metric to one parameter. NaN where the metric does not exist
 *  or an evaluation failed (an out-of-domain design at p -+ h or at a range end). */
typedef struct kcs_sensitivity_entry {
    double base;                 ///< M at the vehicle's values, metric's unit
    double derivative;           ///< dM/dp, metric unit per SI unit of the field
    double derivative_per_unit;  ///< dM/dp, metric unit per default unit of the field
    double elasticity;           ///< (dM/dp) p / M, dimensionless
    double at_lo, at_hi;         ///< M(lo), M(hi), metric's unit
    double swing;                ///< M(hi) - M(lo), metric's unit
} kcs_sensitivity_entry;

/** Result of kcs_sensitivity_compute(); release with kcs_sensitivity_result_dispose(). */
typedef struct kcs_sensitivity_result {
    size_t n_params;             ///< rows: parameters that move at least one metric
    size_t n_metrics;            ///< columns
    kcs_sensitivity_param *params;      ///< [n_params]
    const kcs_metric **metrics;  ///< [n_metrics], static registry entries
    double *base;                ///< [n_metrics] each metric of the unperturbed vehicle
    kcs_sensitivity_entry *entries;     ///< [n_params * n_metrics], row-major: kcs_sensitivity_at()
    size_t n_inert;              ///< parameters that change none of the metrics
    const char **inert;          ///< [n_inert] their paths (static)
    size_t n_unset;              ///< fields skipped because the value is outside the valid
                                 ///< range: a "not given" marker (0 for a > 0 field, a
                                 ///< negative roll.gradient); only without a spec
    const char **unset;          ///< [n_unset] their paths (static)
    size_t n_failed;             ///< metric evaluations of perturbed designs that failed
                                 ///< (recorded as NaN), not counting metrics that
                                 ///< already fail for the base design
    double ay_mps2, speed_mps;   ///< the metric arguments used (speed 0 resolved)
} kcs_sensitivity_result;

/**
 * The default metric set: K, Df, Dr, characteristic and critical speed, then every
 * on-centre metric of the registry (description starting "on-centre"), in registry order.
 *
 * @param[out] out room for @p cap metrics (may be NULL with cap 0)
 * @return the size of the set (which may exceed @p cap; only @p cap are written)
 */
KCS_API size_t kcs_sensitivity_default_metrics(const kcs_metric **out, size_t cap);

/**
 * Sensitivities of the metrics to the parameters of a vehicle.
 *
 * Parameters: without a spec, every schema key (kcs_design_field()) that
 * kcs_vehicle_field_lookup() resolves, in schema order, whose value lies inside the valid
 * range; with a spec, its free parameters only, in spec order, with the spec's bounds as
 * the swing range. Parameters for which every evaluation equals the base value exactly
 * (NaN counting as equal to NaN) are listed as inert instead of as rows. A failed
 * evaluation of a perturbed design is NaN in the entries it affects and counted in
 * n_failed; it does not end the run. The base design must evaluate.
 *
 * @param[out] out  the result; zeroed on failure. The caller owns it:
 *                  kcs_sensitivity_result_dispose()
 * @param[in]  v    the vehicle; NULL with a spec: the spec's base design
 * @param[in]  spec optional; borrowed for the call
 * @param[in]  opt  NULL: KCS_SENSITIVITY_OPTIONS_INIT
 * @param[out] err  optional
 * @return KCS_OK; KCS_EINVAL (no vehicle, wrong options version, a non-positive swing
 *         fraction or step, a metric not from the registry, no metrics); KCS_ENOMEM; the
 *         error of a metric of the base design that cannot be evaluated (e.g. a
 *         KCS_ERANGE budget), passed through
 */
KCS_API int kcs_sensitivity_compute(kcs_sensitivity_result *out, const kcs_vehicle *v,
                                    const kcs_spec *spec, const kcs_sensitivity_options *opt,
                                    kcs_error *err);

/** Release the contents of @p r and zero it; NULL and a zeroed result are no-ops. */
KCS_API void kcs_sensitivity_result_dispose(kcs_sensitivity_result *r);

/** Entry of parameter @p param (< n_params) and metric @p metric (< n_metrics). */
KCS_API const kcs_sensitivity_entry *kcs_sensitivity_at(const kcs_sensitivity_result *r,
                                                        size_t param, size_t metric);

/**
 * The tornado order of metric @p metric: parameter indices by |swing| largest first,
 * parameters without a swing (NaN) last in row order; ties keep row order.
 *
 * @param[out] idx room for r->n_params indices
 * @return KCS_OK; KCS_EINVAL (@p metric out of range)
 */
KCS_API int kcs_sensitivity_order(size_t *idx, const kcs_sensitivity_result *r, size_t metric);

#endif /* KCSTEER_SENSITIVITY_H */
