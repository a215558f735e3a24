/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the linear 2-DOF (single-track, "bicycle") handling model.
 *
 * Axes ISO 8855: x forward, y left, z up; a left turn, positive steer, positive yaw
 * rate and positive lateral acceleration go together. Slip angles follow
 * alpha_f = (v + a r)/U - delta, alpha_r = (v - b r)/U, and the axle force is
 * Fy = -C alpha with C > 0, so a steady left turn has negative slip angles and, for
 * a typical car, a negative lateral velocity (the signs of the Buick case study's tables, designs/buick-1949.yaml).
 *
 * The stiffnesses are axle values (both tyres). For a design with K&C data they are
 * the effective stiffnesses C_eff = W_axle / D of the understeer budget, so the
 * 2-DOF model reproduces the budget's K exactly.
 */
#ifndef KCSTEER_BICYCLE_H
#define KCSTEER_BICYCLE_H

#include <stddef.h>

#include "common.h"
#include "error.h"

/** Parameters of the 2-DOF model, SI units. */
typedef struct kcs_bicycle {
    double mass_kg;               ///< total mass m
    double yaw_inertia_kgm2;      ///< yaw moment of inertia Iz about the CG
    double a_m;                   ///< CG to front axle
    double b_m;                   ///< CG to rear axle
    double cf_n_per_rad;          ///< front axle cornering stiffness (> 0)
    double cr_n_per_rad;          ///< rear axle cornering stiffness (> 0)
} kcs_bicycle;

/** Understeer gradient K1 = m (b Cr - a Cf) / (L Cf Cr), rad/(m/s^2). */
KCS_API double kcs_bicycle_understeer_gradient(const kcs_bicycle *v);

/** Stability margin b Cr - a Cf, N*m/rad; > 0 is understeer. */
KCS_API double kcs_bicycle_stability_margin(const kcs_bicycle *v);

/** What a trim is asked to hold, besides the speed. */
typedef enum kcs_trim_input {
    KCS_TRIM_LATERAL_ACCELERATION = 0, ///< value: lateral acceleration, m/s^2
    KCS_TRIM_RADIUS = 1,               ///< value: path radius at the CG, m (> 0 = left)
    KCS_TRIM_STEER = 2,                ///< value: road-wheel steer angle, rad
} kcs_trim_input;

/** A steady-state turn of the 2-DOF model. */
typedef struct kcs_trim {
    double speed_mps;                  ///< U
    double lateral_acceleration_mps2;  ///< ay = U r
    double yaw_rate_radps;             ///< r
    double radius_m;                   ///< U / r; infinite when r = 0
    double curvature_per_m;            ///< r / U
    double lateral_velocity_mps;       ///< v at the CG
    double sideslip_rad;               ///< beta = v / U
    double steer_rad;                  ///< road-wheel steer delta
    double front_slip_rad;             ///< alpha_f
    double rear_slip_rad;              ///< alpha_r
    double front_force_n;              ///< Fyf = -Cf alpha_f
    double rear_force_n;               ///< Fyr = -Cr alpha_r
} kcs_trim;

/**
 * Solve the steady turn at @p speed_mps holding @p input at @p value.
 *
 * @param[out] out       the trim
 * @param[in]  v         the model
 * @param[in]  speed_mps forward speed, > 0
 * @param[in]  input     which quantity @p value holds
 * @param[in]  value     m/s^2, m or rad according to @p input
 * @param[out] err       optional
 * @return KCS_OK; KCS_EINVAL for a non-positive speed, a zero radius or a
 *         non-finite value;
 *         KCS_EINFEASIBLE when no steady turn exists (a steer input at the
 *         critical speed of an oversteering car)
 */
KCS_API int kcs_bicycle_trim(kcs_trim *out, const kcs_bicycle *v, double speed_mps,
                             kcs_trim_input input, double value, kcs_error *err);

/** Steady-state gains per road-wheel steer angle at one speed. */
typedef struct kcs_gains {
    double speed_mps;
    double yaw_rate_gain_per_s;                ///< r/delta, (rad/s)/rad
    double lateral_acceleration_gain_mps2_per_rad; ///< ay/delta
    double curvature_gain_per_m_rad;           ///< (1/R)/delta
    double sideslip_gain;                      ///< beta/delta, rad/rad
} kcs_gains;

/**
 * Steady-state gains r/delta = U/(L + K1 U^2), ay/delta = U r/delta,
 * (1/R)/delta = 1/(L + K1 U^2), beta/delta = (b - m a U^2/(L Cr))/(L + K1 U^2).
 * At and beyond the critical speed the gains are infinite or change sign, as the
 * formulas say; the caller decides how to present that.
 */
KCS_API void kcs_bicycle_gains(kcs_gains *out, const kcs_bicycle *v, double speed_mps);

/** Free (zero-input) modes of the 2-DOF model at one speed. */
typedef struct kcs_modes {
    double speed_mps;
    double eig_re[2];          ///< eigenvalues of the state matrix, 1/s; re[0] >= re[1]
    double eig_im[2];          ///< imaginary parts; im[0] >= 0 for a complex pair
    int oscillatory;           ///< 1 when the eigenvalues are a complex pair
    int stable;                ///< 1 when both real parts are < 0
    double natural_frequency_hz; ///< wn/(2 pi); NaN when wn^2 <= 0 (unstable)
    double damped_frequency_hz;  ///< wn sqrt(1 - zeta^2)/(2 pi); 0 when not oscillatory
    double damping_ratio;        ///< zeta = (2 zeta wn)/(2 wn); NaN when wn^2 <= 0
} kcs_modes;

/**
 * Eigenvalues from the closed form s^2 + 2 zeta wn s + wn^2 = 0 (docs/physics.md 3.4).
 * Pure arithmetic, no allocation: the form the benchmark and the optimiser use.
 */
KCS_API void kcs_bicycle_modes(kcs_modes *out, const kcs_bicycle *v, double speed_mps);

/**
 * The same eigenvalues from GSL's non-symmetric eigensolver applied to the state
 * matrix A of docs/physics.md 3.1; frequencies and damping are derived from them.
 *
 * @return KCS_OK, KCS_ENOMEM, or KCS_ENUMERIC when GSL fails
 */
KCS_API int kcs_bicycle_modes_numeric(kcs_modes *out, const kcs_bicycle *v, double speed_mps,
                                      kcs_error *err);

/** Gain and phase of the yaw rate and lateral acceleration per road-wheel steer. */
typedef struct kcs_freq_point {
    double frequency_hz;
    double yaw_rate_gain_per_s;                 ///< |r/delta|, (rad/s)/rad
    double yaw_rate_phase_deg;                  ///< arg(r/delta), degrees, in (-360, 0] or as continuous from 0 Hz
    double lateral_acceleration_gain_mps2_per_rad; ///< |ay/delta|
    double lateral_acceleration_phase_deg;      ///< arg(ay/delta), degrees
} kcs_freq_point;

/**
 * Evaluate the transfer functions of docs/physics.md 3.5 at s = j 2 pi f for each of the
 * @p n frequencies. Phases are unwrapped along the given (increasing) frequencies.
 */
KCS_API void kcs_bicycle_frequency_response(kcs_freq_point *out, const kcs_bicycle *v,
                                            double speed_mps, const double *frequency_hz,
                                            size_t n);

/** Step-steer metrics and time history. */
typedef struct kcs_step_result {
    double steer_rad;                 ///< the step size (road wheel)
    double steady_yaw_rate_radps;     ///< final value from the steady-state gain
    double steady_lateral_acceleration_mps2;
    double yaw_rate_response_time_s;  ///< first time r reaches 90 % of steady state (step at t = 0)
    double yaw_rate_peak_time_s;      ///< time of the first maximum of r; NaN if r never exceeds steady state
    double yaw_rate_overshoot;        ///< (r_peak - r_ss)/r_ss; 0 when there is no overshoot
    double lateral_acceleration_response_time_s; ///< first time ay reaches 90 % of steady state
    size_t n;                         ///< samples written to the caller's arrays
} kcs_step_result;

/**
 * Integrate the 2-DOF equations of motion after an ideal step of road-wheel steer
 * @p steer_rad at t = 0 from straight running, with GSL's ODE driver (rkf45,
 * adaptive, output sampled every @p dt_s up to @p t_end_s). The definition is the
 * idealised step of docs/physics.md 3.6 (not ISO 7401's 50 %-of-SWA origin).
 *
 * @param[out] out   metrics
 * @param[out] t_s, yaw_rate_radps, lateral_acceleration_mps2, sideslip_rad
 *                   optional arrays of @p capacity samples each (may be NULL)
 * The work is bounded: the integration fails with KCS_ENOCONVERGE when it would need
 * more than 20000 + 20 x samples + 200 x t_end x |fastest eigenvalue| right-hand-side
 * evaluations (about 10 x what it needs) or a step below 1e-9 of the shorter of dt and
 * the fastest mode's time constant; it polls the stop flag (kcs_stop_flag_set).
 *
 * @return KCS_OK, KCS_EINVAL (dt or t_end not positive, or an unstable speed),
 *         KCS_ENOMEM, KCS_ENUMERIC (integration failed), KCS_ENOCONVERGE (a work bound
 *         was hit), KCS_EINTR (the stop flag was set)
 */
KCS_API int kcs_bicycle_step_response(kcs_step_result *out, const kcs_bicycle *v,
                                      double speed_mps, double steer_rad, double t_end_s,
                                      double dt_s, double *t_s, double *yaw_rate_radps,
                                      double *lateral_acceleration_mps2, double *sideslip_rad,
                                      size_t capacity, kcs_error *err);

#endif /* KCSTEER_BICYCLE_H */
