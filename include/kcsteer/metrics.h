/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: named scalar metrics — with the design fields addressed by path (design.h),
 * the two vocabularies of target optimisation and design-space studies (docs/metrics.md).
 *
 * A metric is a scalar the calculator reports, named like the command line's JSON
 * keys with the unit in the name ("K_deg_per_g", "yaw_natural_frequency_hz");
 * kcs_metric_eval() returns it in that unit.
 */
#ifndef KCSTEER_METRICS_H
#define KCSTEER_METRICS_H

#include <stddef.h>

#include "common.h"
#include "design.h"
#include "error.h"

/** Which arguments of kcs_metric_args a metric depends on (flags). */
typedef enum kcs_metric_arg {
    KCS_METRIC_ARG_AY = 1u,     ///< reference lateral acceleration of the budget
    KCS_METRIC_ARG_SPEED = 2u,  ///< forward speed
    KCS_METRIC_ARG_AX = 4u,     ///< longitudinal acceleration of the budget (docs/traction.md)
    KCS_METRIC_ARG_FREQUENCY = 8u, ///< steering frequency of a frequency-response metric
} kcs_metric_arg;

/** The frequency of a frequency-response metric when kcs_metric_args gives none. */
#define KCS_METRIC_DEFAULT_FREQUENCY_HZ 1.0

/** Arguments of kcs_metric_eval(); zero fields take the defaults. */
typedef struct kcs_metric_args {
    double ay_mps2;     ///< budget reference lateral acceleration, >= 0; default 0 g
    double speed_mps;   ///< forward speed, >= 0; 0: KCS_REFERENCE_SPEED_MPS (100 km/h)
    double ax_mps2;     ///< longitudinal acceleration, finite; default 0 (kcs_budget_compute_ax())
    double frequency_hz; ///< steering frequency, >= 0; 0: KCS_METRIC_DEFAULT_FREQUENCY_HZ (1 Hz)
} kcs_metric_args;

/** One named scalar metric; static storage, listed by kcs_metric_at(). */
typedef struct kcs_metric {
    const char *name;         ///< "K_deg_per_g": the unit is the name's suffix
    const char *unit;         ///< the value's unit, "deg/g"; "" = dimensionless
    unsigned args;            ///< kcs_metric_arg flags the value depends on
    const char *description;  ///< one line
} kcs_metric;

/** Number of metrics. */
KCS_API size_t kcs_metric_count(void);

/** Metric @p i (< kcs_metric_count()), or NULL. */
KCS_API const kcs_metric *kcs_metric_at(size_t i);

/**
 * Find a metric by name.
 *
 * @param[out] out  the metric, or NULL on failure
 * @param[out] err  optional: "unknown metric 'K_deg_per'; did you mean 'K_deg_per_g'?"
 * @return KCS_OK or KCS_EINVAL
 */
KCS_API int kcs_metric_lookup(const kcs_metric **out, const char *name, kcs_error *err);

/**
 * Evaluate metric @p m of @p v, in the unit its name states. A metric that does not
 * exist for this vehicle is KCS_OK with NaN: the critical speed of an understeering car,
 * the characteristic speed of an oversteering one, frequencies and damping of an
 * unstable 2-DOF model, friction loop widths without friction. Each call computes what
 * the metric needs (a budget, or the quasi-static on-centre metrics); nothing is cached.
 *
 * @param[out] out  the value
 * @param[in]  m    from kcs_metric_lookup() or kcs_metric_at()
 * @param[in]  v    the vehicle
 * @param[in]  args NULL for the defaults
 * @param[out] err  optional
 * @return KCS_OK; KCS_EINVAL (a metric not from this table, negative or non-finite
 *         arguments, a steering-wheel metric without steering.ratio); the errors of
 *         kcs_budget_compute_ax() and kcs_oncentre_quasi_static(), passed through
 */
KCS_API int kcs_metric_eval(double *out, const kcs_metric *m, const kcs_vehicle *v,
                            const kcs_metric_args *args, kcs_error *err);

#endif /* KCSTEER_METRICS_H */
