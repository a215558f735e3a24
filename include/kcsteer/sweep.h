/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: nonlinear quasi-static cornering — the steady turn at each lateral
 * acceleration from 0 g to the limit, per wheel, and the three ISO 4138 steady-state
 * test procedures (constant radius, constant speed, constant steering-wheel angle).
 * docs/sweep.md has the model, the definitions and the limits of validity.
 *
 * Model at lateral acceleration A (ISO 8855, a left turn, A >= 0; magnitudes toward
 * the turn, steer out of the turn positive, camber leaning out positive):
 *   axle forces      F_i A from the lateral and yaw balance with the tyre forces a
 *                    pneumatic trail behind each axle (budget.h: F_f = m (b + p_r)/(L + p_r - p_f))
 *   roll             phi = Kp A
 *   wheel loads      Fz = Fz0 +/- lambda_i A (outer +, inner -; roll.h)
 *   K&C steer s_i    roll steer(phi) + lateral-force steer(F_i A / 2) + aligning-torque
 *                    steer(p_i F_i A / 2) [+ steering compliance at the front force]
 *   camber g_i       the same three terms for camber (gradients or tabulated curves)
 *   tyres            both wheels of an axle share its slip alpha_i:
 *                    sum_w [T(alpha_i, Fz_w) - Cgam_w g_i] = F_i A,
 *                    T = C(Fz) alpha (linear, the default) or the Magic Formula of
 *                    design.h (B C D = C(Fz), D = mu(Fz) Fz), camber thrust linear
 *   kinematics       delta = L/R + e_f - e_r, beta = b/R - e_r, e_i = alpha_i + s_i
 * The K&C steer uses the axle's mean wheel force (the K&C rig's parallel load case),
 * as the budget and kcs_reconcile_solve_turn() do. Steering-wheel angle = N delta: delta is
 * the steering-wheel angle over the overall ratio, the angle K is the gradient of;
 * the rack sets delta minus the steering-system compliance steer, and the torsion bar
 * and column take the rest of the steering-wheel angle (kcs_steering_point.wind_up_rad).
 *
 * With linear tyres this is algebraically the model of kcs_budget_compute() and
 * kcs_reconcile_solve_turn(): sum_w C(Fz0 +/- dFz) = C0 + 2 c2 dFz^2.
 */
#ifndef KCSTEER_SWEEP_H
#define KCSTEER_SWEEP_H

#include <stddef.h>

#include "budget.h"
#include "common.h"
#include "design.h"
#include "error.h"

/** The ISO 4138 steady-state circular test procedures. */
typedef enum kcs_sweep_test {
    KCS_TEST_CONSTANT_RADIUS = 0,  ///< fixed radius, speed rises: U = sqrt(A R)
    KCS_TEST_CONSTANT_SPEED = 1,   ///< fixed speed, radius falls: R = U^2 / A
    KCS_TEST_CONSTANT_STEER = 2,   ///< fixed steering-wheel angle, speed rises to reach A
} kcs_sweep_test;

/** Why a sweep ended. */
typedef enum kcs_sweep_stop {
    KCS_SWEEP_STOP_AY_MAX = 0,     ///< reached ay_max_mps2
    KCS_SWEEP_STOP_SATURATION = 1, ///< an axle cannot produce the force: the limit
    KCS_SWEEP_STOP_WHEEL_LIFT = 2, ///< an inner wheel unloads
    KCS_SWEEP_STOP_STEER = 3,      ///< constant steer: no speed gives more ay with this angle
    KCS_SWEEP_STOP_SPEED = 4,      ///< the test needs more than speed_max_mps
    KCS_SWEEP_STOP_DOMAIN = 5,     ///< the budget left its domain (non-positive compliance)
    KCS_SWEEP_STOP_CAPACITY = 6,   ///< the caller's point array is full
} kcs_sweep_stop;

/** Wheels of a sweep point, for a turn in either direction. */
enum {
    KCS_WHEEL_FRONT_OUTER = 0,
    KCS_WHEEL_FRONT_INNER = 1,
    KCS_WHEEL_REAR_OUTER = 2,
    KCS_WHEEL_REAR_INNER = 3,
};

/** Options of a sweep; transparent, start from KCS_SWEEP_OPTIONS_INIT. */
typedef struct kcs_sweep_options {
    int version;                       ///< 1
    kcs_sweep_test test;               ///< default constant radius
    double radius_m;                   ///< constant-radius test radius; default 100 m
    double speed_mps;                  ///< constant-speed test speed; default 100 km/h
    double steering_wheel_angle_rad;   ///< constant-steer angle; 0 = N L / radius_m
                                       ///< (the angle that holds radius_m at walking pace)
    double ay_max_mps2;                ///< last ay; default 0 = 0.8 g with linear tyres,
                                       ///< 1.5 g with a saturating tyre (the limit ends it)
    double ay_step_mps2;               ///< ay step; default 0.01 g
    double speed_max_mps;              ///< stop when a test needs more; default 100 m/s
    double diff_step_mps2;             ///< central-difference step of the reconciliation
                                       ///< and of K (Richardson over h, h/2, h/4); default 0.002 m/s^2
    double ax_mps2;                    ///< constant longitudinal acceleration (negative: braking);
                                       ///< default 0 (docs/traction.md, "Sweeps at ax")
} kcs_sweep_options;

#define KCS_SWEEP_OPTIONS_INIT                                                                     \
    {1, KCS_TEST_CONSTANT_RADIUS, 100.0, 100.0 / 3.6, 0.0, 0.0, 0.01 * KCS_G_MPS2, 100.0, 0.002, 0.0}

/** One steady turn. Angles in rad, SI; a turn-relative sign convention (see the top). */
typedef struct kcs_sweep_point {
    double ay_mps2;
    double speed_mps;
    double radius_m;                   ///< +inf at 0 g in the constant-speed test
    double curvature_per_m;            ///< 1/R
    double steer_rad;                  ///< delta: road-wheel steer = steering-wheel angle / N
    double ackermann_steer_rad;        ///< L/R
    double handling_rad;               ///< L/R - delta: abscissa of the handling diagram (Pacejka ch. 1)
    double rack_steer_rad;             ///< delta minus the steering-system compliance steer
    double steering_wheel_angle_rad;   ///< N delta; NaN without a steering ratio
    double sideslip_rad;               ///< beta at the CG, ISO sign
    double roll_rad;                   ///< toward the outside of the turn
    double wheel_load_n[4];            ///< KCS_WHEEL_*: Fz0 +/- lambda A
    double wheel_force_n[4];           ///< lateral force per wheel toward the turn, with camber thrust
    double axle_force_n[2];            ///< front, rear: F_i A
    double peak_force_n[2];            ///< most the axle can give at this ay (camber thrust
                                       ///< included); +inf with linear tyres
    double slip_rad[2];                ///< tyre slip angle (magnitude toward the turn)
    double kc_steer_rad[2];            ///< suspension + steering steer out of the turn
    double camber_rad[2];              ///< to the ground, leaning out
    double effective_slip_rad[2];      ///< slip + steer out: the Bundorf effective slip
    double tangent_stiffness_n_per_rad[2]; ///< d(axle tyre force)/d(slip) at the operating point
    double k_tangent_rad_per_mps2;     ///< d(delta - L/R)/d(ay) along the test path (numerical)
    double k_secant_rad_per_mps2;      ///< (delta - L/R)/ay; the tangent at 0 g
    double speed_gradient_rad_per_mps2;///< L/U^2 + K tangent: d(delta)/d(ay) at constant speed;
                                       ///< < 0 beyond the critical speed (the steady state is
                                       ///< unstable); +inf at U = 0
    double front[KCS_ROW_COUNT];       ///< budget rows of Df at this ay (tangent, budget.h)
    double rear[KCS_ROW_COUNT];        ///< budget rows of Dr
    double saturation_rad_per_mps2[2]; ///< part of the load_transfer row from tyre saturation
                                       ///< (Magic Formula against the linear C(Fz)); 0 if linear
    double df_rad_per_mps2;            ///< row sums
    double dr_rad_per_mps2;
    double k_rad_per_mps2;             ///< Df - Dr from the rows
    double df_numeric_rad_per_mps2;    ///< central differences of the solve, fixed speed
    double dr_numeric_rad_per_mps2;
    double k_numeric_rad_per_mps2;
    double residual;                   ///< max(|Df_num - Df|, |Dr_num - Dr|) / max(|Df|, |Dr|)
    double torsion_bar_torque_nm;      ///< kcs_steering_solve() at the front axle force
    double steering_wheel_torque_nm;   ///< quasi-static, without friction
    double assist_pressure_pa;
    double ax_mps2;                    ///< the sweep's longitudinal acceleration
    double traction_front[KCS_TROW_COUNT]; ///< traction rows of Df (linear tyres; 0 at ax = 0)
    double traction_rear[KCS_TROW_COUNT];  ///< traction rows of Dr
} kcs_sweep_point;

/** How a sweep went. */
typedef struct kcs_sweep_summary {
    kcs_sweep_test test;
    size_t n_points;                   ///< points written
    kcs_sweep_stop stop;
    int limiting_axle;                 ///< 0 front, 1 rear, -1 none (for saturation and wheel lift)
    double limit_ay_mps2;              ///< where the sweep physically ends (saturation, wheel
                                       ///< lift, constant-steer asymptote), found by bisection;
                                       ///< NaN when it ended at ay_max, speed or capacity
    double radius_m;                   ///< as run (the test's fixed value, else NaN)
    double speed_mps;
    double steering_wheel_angle_rad;
    double ay_max_mps2;                ///< as run
    double ay_step_mps2;
    double max_residual;               ///< over the points
    char message[256];                 ///< why it stopped, in words
} kcs_sweep_summary;

/** "constant-radius", "constant-speed", "constant-steer"; static storage. */
KCS_API const char *kcs_sweep_test_name(kcs_sweep_test test);

/** "ay-max", "saturation", "wheel-lift", "steer", "speed", "domain", "capacity"; static. */
KCS_API const char *kcs_sweep_stop_name(kcs_sweep_stop stop);

/** 1 when either axle of @p v has the saturating (Magic-Formula) tyre. */
KCS_API int kcs_sweep_saturating(const kcs_vehicle *v);

/**
 * Points a sweep with @p opt can write at most: floor(ay_max / step) + 1, with the
 * defaults of KCS_SWEEP_OPTIONS_INIT resolved for @p v. 0 for invalid options.
 */
KCS_API size_t kcs_sweep_capacity(const kcs_vehicle *v, const kcs_sweep_options *opt);

/**
 * Solve one steady turn at lateral acceleration @p ay_mps2 (>= 0) on radius
 * @p radius_m (+inf for a straight line at 0 g) at speed @p speed_mps (which matters
 * for a speed-indexed valve family), with its tangent budget and the reconciliation.
 * The caller chooses any consistent (ay, R, U); the sweep uses ay = U^2/R. Allocates nothing.
 *
 * @param[out] out      the point
 * @param[in]  v        the vehicle (borrowed)
 * @param[in]  diff_step_mps2 central-difference step (0 = 0.002 m/s^2)
 * @return KCS_OK; KCS_EINVAL (negative or non-finite ay, non-positive radius);
 *         KCS_EINFEASIBLE when an axle cannot produce its force (the message names it)
 *         or an inner wheel unloads; KCS_ERANGE when the budget leaves its domain;
 *         KCS_ENUMERIC for a tyre or stiffness that is not positive
 */
KCS_API int kcs_sweep_point_compute(kcs_sweep_point *out, const kcs_vehicle *v, double ay_mps2,
                                    double radius_m, double speed_mps, double diff_step_mps2,
                                    kcs_error *err);

/**
 * kcs_sweep_point_compute() at longitudinal acceleration @p ax_mps2 (docs/traction.md);
 * ax = 0 is kcs_sweep_point_compute(). Also the errors of kcs_traction_state_compute().
 */
KCS_API int kcs_sweep_point_compute_ax(kcs_sweep_point *out, const kcs_vehicle *v, double ay_mps2,
                                       double ax_mps2, double radius_m, double speed_mps,
                                       double diff_step_mps2, kcs_error *err);

/**
 * Sweep lateral acceleration from 0 in steps of @p opt->ay_step_mps2 following the
 * test of @p opt, writing one point per step into @p points (caller-owned, @p cap
 * entries; kcs_sweep_capacity() is enough). It ends at ay_max, or where the model
 * does: an axle saturates (the limit ay is bisected and the axle named: front =
 * plough, limit understeer; rear = spin, limit oversteer), an inner wheel unloads,
 * or, in the constant-steer test, the angle cannot hold more ay at any speed. A
 * physical end is a result, reported in @p summary, not an error. Allocates nothing.
 *
 * @param[out] points   @p cap points; the first summary->n_points are set
 * @param[out] summary  how it went
 * @return KCS_OK (the summary says why it stopped); KCS_EINVAL for invalid options or
 *         @p cap == 0; KCS_EINFEASIBLE / KCS_ERANGE / KCS_ENUMERIC when not even the
 *         0 g point exists; KCS_EINTR when the stop flag (kcs_stop_flag_set) is set
 */
KCS_API int kcs_sweep_compute(kcs_sweep_point *points, size_t cap, kcs_sweep_summary *summary,
                              const kcs_vehicle *v, const kcs_sweep_options *opt, kcs_error *err);

/** One direction of the g-g diagram. */
typedef struct kcs_gg_point {
    double direction_rad;           ///< from +ax (traction) toward +ay: ax = r cos, ay = r sin
    double ax_mps2, ay_mps2;        ///< the envelope point
    int limiting_axle;              ///< 0 front (plough under ay), 1 rear (spin)
} kcs_gg_point;

/**
 * The g-g envelope of @p v: in each of @p n directions (from +ax, counter-clockwise,
 * 2 pi k / n) the largest combined acceleration at which the sweep's steady turn exists
 * on its default constant radius (100 m): the per-wheel model of kcs_sweep_compute() at
 * that ax (load transfers, K&C, camber thrust, each axle's lateral characteristic scaled
 * by its friction-ellipse factor, Fx_f delta), so the pure-ay points are the sweep's
 * limit ay (docs/traction.md). Directions with ax > 0 need drive, ax < 0 brakes; without
 * them only the two pure-ay directions are computed (the rest NaN).
 * @return KCS_OK; KCS_EINVAL (n < 4 or > 3600); the roll solve's errors; KCS_EINTR when
 *         the stop flag is set
 */
KCS_API int kcs_gg_compute(kcs_gg_point *points, size_t n, const kcs_vehicle *v, kcs_error *err);

/**
 * The steady-turn limit ay at a fixed @p ax_mps2 by the same construction (the limit of
 * the constant-radius sweep at that ax), and the axle that saturates first (0 front =
 * plough, 1 rear = spin). Also the errors of kcs_traction_state_compute().
 */
KCS_API int kcs_gg_limit_ay(double *ay_mps2, int *axle, const kcs_vehicle *v, double ax_mps2,
                            kcs_error *err);

#endif /* KCSTEER_SWEEP_H */
