/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the power-steering curve set of a design (docs/steering.md "Outputs") — the
 * valve curves, the steering-wheel angle and torque against ay, the parking effort. Built
 * on the steering statics (steering.h) and the budget (budget.h), a layer above both.
 */
#ifndef KCSTEER_STEERING_CURVES_H
#define KCSTEER_STEERING_CURVES_H

#include <stddef.h>

#include "common.h"
#include "design.h"
#include "error.h"
#include "steering.h"

/** One point of the valve curves at a torsion-bar torque. */
typedef struct kcs_valve_sample {
    double torsion_bar_torque_nm;
    double valve_angle_rad;               ///< T / K_tb
    double assist_pressure_pa;
    double assist_force_n;                ///< A_p P
    double manual_force_n;                ///< T / r_p
    double total_force_n;                 ///< manual + assist: the rack force this T holds
} kcs_valve_sample;

/** Most samples in each curve of kcs_steering_curves. */
#define KCS_STEERING_CURVE_MAX 201

/** Options of kcs_steering_curves_compute(); zero fields take the defaults. */
typedef struct kcs_steering_curve_opts {
    double speed_mps;                     ///< 0: KCS_REFERENCE_SPEED_MPS (100 km/h)
    double ay_max_mps2;                   ///< 0: 1 g
    double ay_step_mps2;                  ///< 0: 0.01 g (at most KCS_STEERING_CURVE_MAX points)
    size_t valve_n;                       ///< 0: 61 torques from 0 to the curve's end
    double parking_step_rad;              ///< 0: 0.5 deg, from 0 to lock
    double ax_mps2;                       ///< longitudinal acceleration of the vs-ay curves
                                          ///< (0: none; docs/traction.md "steering --ax")
} kcs_steering_curve_opts;

/** The scalars of a power-steering curve set. */
typedef struct kcs_steering_curve_summary {
    double speed_mps;
    int assisted;                         ///< kcs_steering_assisted()
    double torque_gradient_0g_nm_per_mps2;  ///< dT/d(ay) at 0 g
    double torque_gradient_01g_nm_per_mps2; ///< at 0.1 g
    double parking_peak_torque_nm;        ///< largest steering-wheel torque, 0 to lock
    double parking_plateau_torque_nm;     ///< mean beyond 3 delta_0 (scrub torque built up)
    double parking_plateau_spread_nm;     ///< max - min over that range
} kcs_steering_curve_summary;

/**
 * The power-steering curve set of a design (docs/steering.md "Outputs"): the summary and
 * three curves of at most KCS_STEERING_CURVE_MAX points each (about 70 kB, so opaque:
 * kcs_steering_curves_new(), filled by kcs_steering_curves_compute(), read through the
 * accessors, kcs_steering_curves_free()).
 */
typedef struct kcs_steering_curves kcs_steering_curves;

/** A new, empty curve set (no points); NULL when out of memory. */
KCS_API kcs_steering_curves *kcs_steering_curves_new(void);

/** Free @p c; NULL is a no-op. */
KCS_API void kcs_steering_curves_free(kcs_steering_curves *c);

/** The scalars of @p c, owned by @p c. */
KCS_API const kcs_steering_curve_summary *kcs_steering_curves_summary(const kcs_steering_curves *c);

/** The valve curves of @p c: pressure vs T and valve angle, forces vs T; @p n receives the
 *  count (0 without assist). Owned by @p c. */
KCS_API const kcs_valve_sample *kcs_steering_curves_valve(const kcs_steering_curves *c, size_t *n);

/** The vs-ay curves of @p c, ay = 0, step, ..., ay_max; @p n receives the count. Owned by
 *  @p c. */
KCS_API const kcs_steering_ay *kcs_steering_curves_ay(const kcs_steering_curves *c, size_t *n);

/** The parking effort of @p c, 0 to lock; @p n receives the count (0 without a front
 *  parking_torque). Owned by @p c. */
KCS_API const kcs_parking_point *kcs_steering_curves_parking(const kcs_steering_curves *c,
                                                             size_t *n);

/**
 * The power-steering curve set of @p v: valve curves (assist pressure vs
 * valve angle and vs torsion-bar torque; assist, manual and total force vs torque), the
 * vs-ay curves (torsion-bar and steering-wheel torque, total steering force,
 * steering-system understeer) at speed @p opts->speed_mps, and the parking effort. The
 * road-wheel angle at each ay is the linear estimate L ay/U^2 + K_rest ay, K_rest the
 * 0 g budget K without its steering share. At ax != 0 K is the budget's at ax and the
 * Ackermann part is L ay/(U^2 (1 + S)), S = Fx_f (k_f c_f + k_r c_r) from its
 * tractive_lateral rows (docs/traction.md). @p opts may be NULL. @p out comes from
 * kcs_steering_curves_new() and is overwritten. Allocates nothing.
 *
 * @return KCS_OK; KCS_EINVAL (no steering ratio, bad options); a budget error at 0 g
 */
KCS_API int kcs_steering_curves_compute(kcs_steering_curves *out, const kcs_vehicle *v,
                                        const kcs_steering_curve_opts *opts, kcs_error *err);

#endif /* KCSTEER_STEERING_CURVES_H */
