/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: on-centre steering feel — quasi-static metrics from the budget and the
 * steering system, and a simulated weave test (sinusoidal steering-wheel angle) in the
 * time domain with the 2-DOF vehicle, the compliant assisted steering and its friction
 * (docs/physics.md 3.3, 7.3 and 8; definitions and model in docs/oncentre.md).
 *
 * Angles here are steering-wheel angles (SWA) unless a name says road wheel. Internal
 * units are SI with radians: a steering sensitivity is (m/s^2)/rad of SWA, a torque
 * gradient N*m/(m/s^2); the command line converts to g/100 deg, N*m/g, N*m/deg.
 *
 * Weave model (docs/oncentre.md "Weave model"):
 *   SWA(t)  = A sin(2 pi f t), A = the quasi-static SWA of the peak ay
 *   vehicle = 2-DOF (v, r) with front stiffness C'_f = m_f / (D_f - c F_f), the 0 g
 *             budget's without its steering share, and the rear C_r,eff
 *   delta   = SWA / N - s(F_e)         road-wheel angle, solved per evaluation
 *   F_e     = F_tyre + sigma F_rf d/(p_f + t_c)   rack friction as an equivalent front force
 *   T_sw    = T_tb(F_e) + sigma T_col, sigma = tanh(SWA_dot / omega0)
 * with s the compliance steer of kcs_steering_solve() (torsion bar, column, gear or
 * the given kingpin stiffness; it already contains the wind-up), F_tyre the front tyre
 * force at its pneumatic trail, d the steering arm, T_col the column friction.
 */
#ifndef KCSTEER_ONCENTRE_H
#define KCSTEER_ONCENTRE_H

#include <stddef.h>

#include "common.h"
#include "design.h"
#include "error.h"

/** Default weave frequency, Hz (Norman 1984 / ISO 13674-1). */
#define KCS_ONCENTRE_FREQUENCY_HZ 0.2
/** Lowest weave frequency, Hz: slower is the quasi-static column, and the integration's
 *  work grows with the period. */
#define KCS_ONCENTRE_FREQUENCY_MIN_HZ 0.01
/** Highest weave frequency, Hz: far above the 2-DOF model's yaw and sideslip modes. */
#define KCS_ONCENTRE_FREQUENCY_MAX_HZ 10.0
/** Lowest and highest speed of the weave, m/s: on-centre feel is a road-speed test, and
 *  below 1 m/s the tyres' lag makes the integration stiff. */
#define KCS_ONCENTRE_SPEED_MIN_MPS 1.0
#define KCS_ONCENTRE_SPEED_MAX_MPS 100.0
/** Default steady-state peak lateral acceleration of the weave: 0.2 g, in m/s^2. */
#define KCS_ONCENTRE_PEAK_AY_MPS2 (0.2 * KCS_G_MPS2)
/** Default number of weave cycles integrated (the loops come from the last). */
#define KCS_ONCENTRE_CYCLES 3u
/** Default loop samples per cycle. */
#define KCS_ONCENTRE_SAMPLES_PER_CYCLE 360u
/** Most loop samples kept (samples_per_cycle + 1, the loop closed). */
#define KCS_ONCENTRE_SAMPLES_MAX 1441u
/** The lateral acceleration of the "0.1 g" metrics, m/s^2. */
#define KCS_ONCENTRE_AY_01G_MPS2 (0.1 * KCS_G_MPS2)

/** Options of kcs_oncentre_compute(); zero fields take the defaults. */
typedef struct kcs_oncentre_opts {
    double speed_mps;          ///< 0: KCS_REFERENCE_SPEED_MPS (100 km/h)
    double frequency_hz;       ///< 0: KCS_ONCENTRE_FREQUENCY_HZ
    double peak_ay_mps2;       ///< 0: KCS_ONCENTRE_PEAK_AY_MPS2 (sets the SWA amplitude)
    unsigned cycles;           ///< 0: KCS_ONCENTRE_CYCLES; at least 2
    size_t samples_per_cycle;  ///< 0: KCS_ONCENTRE_SAMPLES_PER_CYCLE; 36 .. SAMPLES_MAX - 1
    double level_step;         ///< 0: 0.05; half-step of the mean-curve slopes, fraction of
                               ///< the peak (ay levels) or of the SWA amplitude (SWA levels)
    double friction_smoothing; ///< 0: 0.02; omega0 of tanh(SWA_dot/omega0) as a fraction of
                               ///< the peak steering-wheel rate 2 pi f A
    double epsrel;             ///< 0: 1e-9; ODE error per step, relative to the states'
                               ///< peak sizes (rkf45)
    size_t max_evaluations;    ///< 0: proportional to the problem, 20000 + 20 x cycles x
                               ///< samples_per_cycle + cycles x period x min(200 x |fastest
                               ///< eigenvalue|, 10000 1/s) (about 10 x what a weave needs); the weave
                               ///< fails with KCS_ENOCONVERGE when its right-hand side
                               ///< would be evaluated more often
    double min_step_s;         ///< 0: 1e-9 of the period; the weave fails with
                               ///< KCS_ENOCONVERGE when the ODE step falls below it
    unsigned quasi_static_parts; ///< kcs_oncentre_quasi_static() only: 0 = every metric;
                               ///< otherwise the KCS_ONCENTRE_QS_* parts to compute (the
                               ///< others are NaN; each computed value is the same)
} kcs_oncentre_opts;

/** Parts of the quasi-static metrics (kcs_oncentre_opts.quasi_static_parts). */
enum {
    KCS_ONCENTRE_QS_SENSITIVITY = 1u,     ///< sensitivities at 0 g and 0.1 g, yaw-rate gain
    KCS_ONCENTRE_QS_MIN_SENSITIVITY = 2u, ///< the least sensitivity and where (16 bands)
    KCS_ONCENTRE_QS_TORQUE = 4u,          ///< torque gradients, torque at 0.1 g, steering
                                          ///< stiffness (with the 0 g sensitivity)
    KCS_ONCENTRE_QS_FRICTION = 8u,        ///< torque at 0 g, hysteresis, deadbands
};

/**
 * The on-centre metrics. kcs_oncentre_result holds two sets: the quasi-static one
 * (slopes of the steady-state curves; friction as two steady branches) and the
 * weave's (from the loops). Slopes are central differences over +- level_step of the
 * peak ay (or the SWA of that ay), read on the mean curve of the loop's two branches.
 *
 * The four loop widths are signed: positive when the loop is open the way friction
 * opens it (torque leading ay and SWA, ay lagging SWA), negative when it is open the
 * other way. Vehicle dynamics open the ay-SWA and torque-ay loops the friction way but
 * the torque-SWA loop the other way (the torque follows the front force, which lags
 * the SWA), so a small friction can close the torque deadband and a frictionless weave
 * shows a negative one. A metric that does not exist (a loop that does not cross the
 * level once each way, no torque at all) is NaN.
 */
typedef struct kcs_oncentre_metrics {
    double sensitivity_0g_mps2_per_rad;     ///< d(ay)/d(SWA) at 0 g
    double sensitivity_01g_mps2_per_rad;    ///< d(ay)/d(SWA) at 0.1 g
    double min_sensitivity_mps2_per_rad;    ///< least d(ay)/d(SWA) from 0 to 0.75 of the peak ay
    double min_sensitivity_ay_mps2;         ///< where it is least
    double torque_gradient_0g_nm_per_mps2;  ///< dT_sw/d(ay) at 0 g
    double torque_gradient_01g_nm_per_mps2; ///< dT_sw/d(ay) at 0.1 g
    double torque_01g_nm;                   ///< T_sw at 0.1 g (mean of the branches)
    double steering_stiffness_nm_per_rad;   ///< dT_sw/d(SWA) at 0 g
    double yaw_gain_per_s;                  ///< d(r)/d(SWA) at 0 g, (rad/s)/rad
    double torque_at_0g_nm;                 ///< half-width of the T_sw-ay loop at ay = 0:
                                            ///< (T rising ay - T falling ay)/2
    double ay_deadband_mps2;                ///< ay width of the T_sw-ay loop at T_sw = 0:
                                            ///< ay falling T - ay rising T
    double torque_deadband_rad;             ///< SWA width of the T_sw-SWA loop at T_sw = 0:
                                            ///< SWA falling T - SWA rising T
    double hysteresis_rad;                  ///< SWA width of the ay-SWA loop at ay = 0:
                                            ///< SWA rising ay - SWA falling ay
} kcs_oncentre_metrics;

/** One weave sample. */
typedef struct kcs_oncentre_sample {
    double t_s;
    double steering_wheel_angle_rad;
    double steering_wheel_rate_radps;
    double road_wheel_angle_rad;            ///< delta, what the steering delivers
    double lateral_acceleration_mps2;       ///< v_dot + U r
    double yaw_rate_radps;
    double front_force_n;                   ///< front tyre force (at its pneumatic trail)
    double torsion_bar_torque_nm;           ///< rack friction included
    double steering_wheel_torque_nm;        ///< torsion-bar torque + column friction
} kcs_oncentre_sample;

/** The scalars of an on-centre analysis of one design at one speed. */
typedef struct kcs_oncentre_summary {
    double speed_mps;
    double frequency_hz;
    double peak_ay_mps2;                    ///< the target steady-state peak
    unsigned cycles;
    double swa_amplitude_rad;               ///< A: the weave model's steady SWA at the peak ay
    kcs_oncentre_metrics quasi_static;
    kcs_oncentre_metrics weave;
    double weave_peak_ay_mps2;              ///< largest |ay| of the last cycle
    double weave_ay_lag_s;                  ///< ay's upward zero crossing after SWA's
    double front_stiffness_n_per_rad;       ///< C'_f: the 0 g effective front stiffness
                                            ///< without the steering compliance
    double rear_stiffness_n_per_rad;        ///< C_r,eff at 0 g
    double column_friction_nm;              ///< T_col, at the steering wheel
    double rack_friction_torque_nm;         ///< the rack friction as torsion-bar torque at 0 g
    int rack_friction_ignored;              ///< 1: rack friction given but no arm to refer it
    size_t rhs_evaluations;                 ///< ODE right-hand-side calls
    size_t max_evaluations;                 ///< the bound they were held to
} kcs_oncentre_summary;

/**
 * The on-centre analysis of one design at one speed: the summary and the loop of the
 * last weave cycle (about 100 kB, so opaque: kcs_oncentre_result_new(), filled by
 * kcs_oncentre_compute(), read through the accessors, kcs_oncentre_result_free()).
 */
typedef struct kcs_oncentre_result kcs_oncentre_result;

/** A new, empty result (summary zero, no loop samples); NULL when out of memory. */
KCS_API kcs_oncentre_result *kcs_oncentre_result_new(void);

/** Free @p r; NULL is a no-op. */
KCS_API void kcs_oncentre_result_free(kcs_oncentre_result *r);

/** The scalars of @p r, owned by @p r. */
KCS_API const kcs_oncentre_summary *kcs_oncentre_result_summary(const kcs_oncentre_result *r);

/**
 * The loop of @p r: the last weave cycle, SWA from 0 up, closed (samples_per_cycle + 1
 * samples, at most KCS_ONCENTRE_SAMPLES_MAX), owned by @p r. @p n receives the count (0
 * before a successful kcs_oncentre_compute()).
 */
KCS_API const kcs_oncentre_sample *kcs_oncentre_result_loop(const kcs_oncentre_result *r,
                                                            size_t *n);

/**
 * Quasi-static on-centre metrics of @p v: sensitivities from the budget's tangent K(ay)
 * averaged over each +-h band (Simpson), torque from kcs_steering_solve() at F_f ay,
 * friction metrics from the two steady branches (winding and returning). Allocates
 * nothing; about 40 us for every metric, a few us for the sensitivities or the torque
 * part alone (opts->quasi_static_parts), fast enough for an optimiser objective.
 *
 * @param[out] out   the metrics
 * @param[in]  v     the vehicle; must have a steering ratio
 * @param[in]  opts  NULL for the defaults (only speed, peak ay and quasi_static_parts are
 *                   used)
 * @param[out] err   optional
 * @return KCS_OK; KCS_EINVAL (bad options, no steering ratio); KCS_ERANGE (the budget
 *         leaves its domain within the peak ay)
 */
KCS_API int kcs_oncentre_quasi_static(kcs_oncentre_metrics *out, const kcs_vehicle *v,
                                      const kcs_oncentre_opts *opts, kcs_error *err);

/**
 * The quasi-static metrics and the simulated weave of @p v (docs/oncentre.md). The
 * weave is integrated with GSL's rkf45 from straight running over opts->cycles cycles;
 * the loops and the weave metrics come from the last cycle. Allocates only the ODE
 * driver, once.
 *
 * @param[out] out   the result, from kcs_oncentre_result_new() (overwritten)
 * @param[in]  v     the vehicle (borrowed for the call)
 * @param[in]  opts  NULL for the defaults
 * @param[out] err   optional
 * The work is bounded: the integration stops with KCS_ENOCONVERGE when it needs more
 * right-hand-side evaluations than opts->max_evaluations or a step shorter than
 * opts->min_step_s (a design whose steering makes the weave too stiff, such as an
 * enormous rack friction), and it polls the stop flag (kcs_stop_flag_set) at every
 * evaluation.
 *
 * @return KCS_OK; KCS_EINVAL (bad options, no steering ratio, a 2-DOF model unstable
 *         at the speed); KCS_ERANGE (budget); KCS_ENOMEM; KCS_ENUMERIC (the
 *         integration or the steering loop failed); KCS_ENOCONVERGE (a work bound was
 *         hit); KCS_EINTR (the stop flag was set)
 */
KCS_API int kcs_oncentre_compute(kcs_oncentre_result *out, const kcs_vehicle *v,
                                 const kcs_oncentre_opts *opts, kcs_error *err);

/**
 * Where the closed loop (x[i s], y[i s]), i < @p n, crosses x = @p level: the y values
 * at the crossings by linear interpolation, in sample order, at most @p cap of them.
 * The loop is closed from the last sample back to the first. The stride @p stride
 * (in doubles, >= 1) lets x and y point into an array of kcs_oncentre_sample.
 *
 * @return the number of crossings found (may exceed @p cap; only @p cap are written)
 */
KCS_API size_t kcs_oncentre_loop_cross(double *y_out, size_t cap, const double *x,
                                       const double *y, size_t stride, size_t n,
                                       double level);

#endif /* KCSTEER_ONCENTRE_H */
