/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the steering system — ratio and arm, hydraulic assist from the valve curve
 * (or a speed-indexed family), the rack force balance, torsion-bar and steering-wheel
 * torque, and the compliance steer with the steering wheel held (PHYSICS.md 7).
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
    double steering_wheel_torque_nm;      ///< quasi-static, without friction
    double dtorque_dforce_m;              ///< dT/dFyf, N*m per N
    double compliance_steer_rad;          ///< road-wheel steer out of the turn, wheel held
    double compliance_per_force_rad_per_n;///< d(compliance steer)/dFyf
    double wind_up_rad;                   ///< steering-wheel angle taken by the torsion bar and column
} kcs_steering_point;

/**
 * Solve the steering system of @p v at front axle force @p front_force_n (signed) and
 * speed @p speed_mps. Allocates nothing.
 *
 * @return KCS_OK; KCS_EINVAL for a non-finite force
 */
KCS_API int kcs_steering_solve(kcs_steering_point *out, const kcs_vehicle *v,
                               double front_force_n, double speed_mps, kcs_error *err);

#endif /* KCSTEER_STEERING_H */
