/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the steering system — ratio and arm, hydraulic assist from the valve curve
 * (or a speed-indexed family), the rack force balance, torsion-bar and steering-wheel
 * torque, and the compliance steer with the steering wheel held (docs/physics.md 7).
 *
 * Force path (front axle lateral force Fyf > 0 in a left turn):
 *   kingpin moment   M = Fyf (p_f + t_c)           (both wheels; pneumatic + caster trail)
 *   rack force       F = M / d_arm
 *   balance          F = T/r_p + A_p P(T)          (manual + assist; P odd in T, <= relief)
 * with T the torsion-bar torque, r_p the rack travel per radian of pinion (c-factor/2 pi)
 * and d_arm = N r_p unless given. With the steering wheel held, the road wheels steer
 * out of the turn by
 *   [T (1/K_tb + 1/K_col) + F r_p / K_gear] / N
 * (torsion bar, column, and gear referred to the pinion; each term absent when that
 * part is rigid), or by M/K_ss when the design gives the kingpin stiffness K_ss.
 *
 * Friction (upstream column friction, downstream rack friction; docs/physics.md 7.3):
 * for a direction of steering s (+1 winding on, against the
 * aligning moment; -1 returning; 0 quasi-static) and sigma = sign(F) (+1 at F = 0),
 *   rack friction    F_eff = F + s sigma F_fric    (before the balance: the assist helps)
 *   column friction  T_sw  = T + s sigma T_fric    (upstream: straight to the wheel)
 * docs/steering.md derives every output and lists the sources.
 */
#ifndef KCSTEER_STEERING_H
#define KCSTEER_STEERING_H

#include "common.h"
#include "design.h"
#include "error.h"

/** Default reference speed for speed-sensitive assist: 100 km/h, in m/s. */
#define KCS_REFERENCE_SPEED_MPS (100.0 / 3.6)

/** Overall ratio: given, or steering_arm / rack gain; 0 when neither is known. */
KCS_API double kcs_steering_ratio(const kcs_steering *s);

/** Steering-arm length: given, or ratio * rack gain; 0 when unknown. */
KCS_API double kcs_steering_arm(const kcs_steering *s);

/** 1 when the design has hydraulic assist (a valve curve or family, piston, rack gain). */
KCS_API int kcs_steering_assisted(const kcs_steering *s);

/**
 * Assist pressure at torsion-bar torque @p torque_nm (odd in the torque, held at the
 * curve's end, never above the relief pressure) and speed @p speed_mps (a family is
 * interpolated linearly in speed, held outside its speed range).
 *
 * @param[out] dp_dt optional slope dP/dT, Pa/(N*m)
 * @return pressure in Pa (0 without assist)
 */
KCS_API double kcs_steering_assist_pressure(const kcs_steering *s, double torque_nm,
                                            double speed_mps, double *dp_dt);

/** Road-wheel angle at full lock when the design gives none: 40 deg, in rad. */
#define KCS_DEFAULT_LOCK_RAD (40.0 / 57.29577951308232)

/**
 * Build-up angle of the standstill scrub torque: M(delta) = M_max tanh(delta / delta_0),
 * 2 deg in rad. An assumption (docs/steering.md "Parking effort"), not a measured value.
 */
#define KCS_PARKING_BUILDUP_RAD (2.0 / 57.29577951308232)

/** Direction of steering-wheel motion for the friction terms. */
typedef enum kcs_steer_direction {
    KCS_STEER_RETURNING = -1,   ///< towards centre: friction helps hold the load
    KCS_STEER_QUASI_STATIC = 0, ///< no friction (the mean of the two branches)
    KCS_STEER_WINDING = 1,      ///< away from centre, against the aligning moment
} kcs_steer_direction;

/** The steering system at one front axle force. */
typedef struct kcs_steering_point {
    double front_force_n;                 ///< Fyf, the axle lateral force
    double speed_mps;
    double kingpin_moment_nm;             ///< both wheels
    double rack_force_n;                  ///< 0 when the arm is unknown
    double torsion_bar_torque_nm;         ///< T; without a torsion bar, the steering-wheel torque
    double valve_angle_rad;               ///< T / K_tb (0 without a torsion bar)
    double assist_pressure_pa;
    double assist_force_n;                ///< A_p P
    double manual_force_n;                ///< T / r_p
    double steering_wheel_torque_nm;      ///< T plus column friction (none from kcs_steering_solve)
    double dtorque_dforce_m;              ///< dT/dFyf, N*m per N
    double compliance_steer_rad;          ///< road-wheel steer out of the turn, wheel held
    double compliance_per_force_rad_per_n;///< d(compliance steer)/dFyf
    double wind_up_rad;                   ///< steering-wheel angle taken by the torsion bar and column
    int direction;                        ///< kcs_steer_direction used
    double rack_friction_force_n;         ///< s sigma F_fric, added to the rack force before the balance
    double column_friction_torque_nm;     ///< s sigma T_fric, added to T at the wheel
} kcs_steering_point;

/**
 * Solve the steering system of @p v at front axle force @p front_force_n (signed) and
 * speed @p speed_mps. Allocates nothing.
 *
 * @return KCS_OK; KCS_EINVAL for a non-finite force; KCS_ENOCONVERGE as
 *         kcs_steering_solve_dir()
 */
KCS_API int kcs_steering_solve(kcs_steering_point *out, const kcs_vehicle *v,
                               double front_force_n, double speed_mps, kcs_error *err);

/**
 * As kcs_steering_solve() with the friction of steering in @p direction: the rack
 * friction joins the rack force before the balance (so the assist carries part of it)
 * and the column friction adds to the steering-wheel torque. Direction
 * KCS_STEER_QUASI_STATIC gives exactly kcs_steering_solve(). The compliance terms use
 * the torsion-bar torque found (friction included); the gear term the tyre rack force.
 * Allocates nothing.
 *
 * @return KCS_OK; KCS_EINVAL for a non-finite force or a direction outside -1..1;
 *         KCS_ENOCONVERGE when the rack force balance of an assisted steering does not
 *         converge in its 100 safeguarded Newton steps (a valve curve that is not a function)
 */
KCS_API int kcs_steering_solve_dir(kcs_steering_point *out, const kcs_vehicle *v,
                                   double front_force_n, double speed_mps, int direction,
                                   kcs_error *err);

/** Front axle lateral force per unit ay with both pneumatic trails (budget.h F_f), kg:
 *  m (b + p_r) / (L + p_r - p_f). */
KCS_API double kcs_steering_front_force_per_ay(const kcs_vehicle *v);

/** The steering system in a steady turn at one lateral acceleration. */
typedef struct kcs_steering_ay {
    double ay_mps2;
    kcs_steering_point point;             ///< at Fyf = F_f ay, quasi-static (no friction)
    double steering_wheel_torque_winding_nm;   ///< with rack and column friction, winding on
    double steering_wheel_torque_returning_nm; ///< with friction, returning (the lower branch)
    double road_wheel_angle_rad;          ///< as given by the caller
    double steering_wheel_angle_rad;      ///< N (road-wheel angle + compliance steer)
    double torque_gradient_nm_per_mps2;   ///< dT/d(ay), frictionless tangent
    double understeer_rad_per_mps2;       ///< steering-system understeer, budget-row basis:
                                          ///< compliance_per_force * m_f (= budget steering_compliance)
    double understeer_total_rad_per_mps2; ///< the whole steer gradient, compliance_per_force * F_f
                                          ///< (the budget books (F_f - m_f) of it under aligning_torque_shift)
} kcs_steering_ay;

/**
 * The steering system of @p v at lateral acceleration @p ay_mps2 (signed; Fyf = F_f ay)
 * and speed @p speed_mps, with the road wheels at @p road_wheel_angle_rad (the steer the
 * turn needs, e.g. from a trim; it only sets the steering-wheel angle): the quasi-static
 * point and the steering-wheel torque of both friction branches (three rack balances).
 * Allocates nothing.
 *
 * @return KCS_OK; KCS_EINVAL for a non-finite input
 */
KCS_API int kcs_steering_at_ay(kcs_steering_ay *out, const kcs_vehicle *v, double ay_mps2,
                               double speed_mps, double road_wheel_angle_rad, kcs_error *err);

/**
 * The on-centre torque gradient: dT_sw/d(ay) of the frictionless steady turn at
 * @p ay_mps2, the tangent (kcs_steering_ay.torque_gradient_nm_per_mps2). The one
 * definition behind `steering` (kcs_steering_curves_compute()) and the quasi-static column
 * of `oncentre` (kcs_oncentre_quasi_static()), N*m per m/s^2.
 *
 * @return KCS_OK; KCS_EINVAL for a non-finite input
 */
KCS_API int kcs_steering_torque_gradient(double *out, const kcs_vehicle *v, double ay_mps2,
                                         double speed_mps, kcs_error *err);

/** Road-wheel angle at full lock: steering.lock, or KCS_DEFAULT_LOCK_RAD. */
KCS_API double kcs_steering_lock(const kcs_steering *s);

/** Standstill steering at one road-wheel angle (docs/steering.md "Parking effort"). */
typedef struct kcs_parking_point {
    double road_wheel_angle_rad;
    double steering_wheel_angle_rad;      ///< d sin(delta)/r_p (N sin(delta) without a rack gain) + wind-up
    double scrub_moment_nm;               ///< 2 M_p tanh(delta/delta_0), both wheels
    double kingpin_lift_moment_nm;        ///< 2 Fz d sin(KPI) sin(delta), both wheels
    double kingpin_moment_nm;             ///< the sum, resisting the steer
    double effective_arm_m;               ///< d cos(delta) (plan-view arm shortening)
    double rack_force_n;                  ///< kingpin moment / effective arm (0 without an arm)
    double rack_friction_force_n;         ///< winding on
    double torsion_bar_torque_nm;
    double assist_pressure_pa;
    double assist_force_n;
    double manual_force_n;
    double steering_wheel_torque_nm;      ///< T + column friction, winding on
} kcs_parking_point;

/**
 * Parking effort of @p v at road-wheel angle @p road_wheel_angle_rad (>= 0), steering
 * away from centre at standstill: the scrub torque of the front tyres at static load
 * (front parking_torque), the kingpin-inclination lift moment, the effective arm
 * d cos(delta), and the rack balance with the assist at speed 0 (a family's lowest curve)
 * plus rack and column friction. Allocates nothing.
 *
 * @return KCS_OK; KCS_EINVAL for a negative or non-finite angle, or a design without a
 *         steering ratio or without front parking_torque; KCS_ENOCONVERGE as
 *         kcs_steering_solve_dir()
 */
KCS_API int kcs_steering_parking(kcs_parking_point *out, const kcs_vehicle *v,
                                 double road_wheel_angle_rad, kcs_error *err);

#endif /* KCSTEER_STEERING_H */
