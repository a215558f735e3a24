/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: numerical steady-state solves of the vehicle model, independent of the
 * budget's closed-form rows: used to reconcile the budget (the residual is part of
 * every budget output).
 *
 * The steady turn at lateral acceleration A on radius R is the root of the lateral
 * and yaw balance (tyre forces acting a pneumatic trail behind each axle), the two
 * axle tyre laws with load-transferred cornering stiffness, camber thrust, roll,
 * lateral-force and aligning-torque compliance steer and camber, and, with hydraulic
 * assist, the rack force balance (manual plus assist force) for the torsion-bar torque. GSL's hybrid Powell
 * solver (gsl_multiroot_fsolver_hybrids) finds it.
 */
#ifndef KCSTEER_RECONCILE_H
#define KCSTEER_RECONCILE_H

#include "budget.h"
#include "common.h"
#include "design.h"
#include "error.h"

/** A solved steady turn of the axle-level K&C model. */
typedef struct kcs_reconcile_turn {
    double lateral_acceleration_mps2;
    double radius_m;
    double steer_rad;              ///< road-wheel steer delta
    double sideslip_rad;           ///< beta at the CG
    double front_force_n;
    double rear_force_n;
    double torsion_bar_torque_nm;  ///< 0 without a torsion bar
    double front_effective_slip_rad; ///< delta - beta - a/R
    double rear_effective_slip_rad;  ///< b/R - beta
    int iterations;
} kcs_reconcile_turn;

/**
 * Solve the steady turn at @p ay_mps2 (may be negative: a turn with the opposite
 * balance) on radius @p radius_m; @p speed_mps matters only for speed-sensitive assist.
 *
 * @return KCS_OK; KCS_ENOCONVERGE when the solver does not converge; KCS_ENUMERIC;
 *         KCS_ERANGE (model out of its domain at that ay)
 */
KCS_API int kcs_reconcile_solve_turn(kcs_reconcile_turn *out, const kcs_vehicle *v, double ay_mps2,
                                     double radius_m, double speed_mps, kcs_error *err);

/**
 * As kcs_reconcile_solve_turn() at a constant longitudinal acceleration @p ax_mps2 (the
 * model of include/kcsteer/traction.h: shifted loads, friction ellipse, the tractive
 * force's patch moment and its lateral component Fx_f delta). ax = 0 is
 * kcs_reconcile_solve_turn().
 */
KCS_API int kcs_reconcile_solve_turn_ax(kcs_reconcile_turn *out, const kcs_vehicle *v,
                                        double ay_mps2, double ax_mps2, double radius_m,
                                        double speed_mps, kcs_error *err);

/** Budget against numerical solve (at the budget's longitudinal_accel_mps2). */
typedef struct kcs_reconcile {
    double radius_m;               ///< constant-radius test radius used
    double reference_ay_mps2;
    double k_numeric_rad_per_mps2; ///< d(delta)/d(ay) at constant radius (Richardson)
    double df_numeric_rad_per_mps2;
    double dr_numeric_rad_per_mps2;
    double residual;               ///< |K_num - K| / max(Df, Dr): relative to the compliances,
                                   ///< so a neutral car has a meaningful residual
    double residual_df;            ///< |Df_num - Df| / Df
    double residual_dr;            ///< |Dr_num - Dr| / Dr
} kcs_reconcile;

/**
 * Reconcile @p b (computed for @p v) with central differences of kcs_reconcile_solve_turn()
 * about the budget's reference ay, at constant radius @p radius_m (K is then the
 * slope of steer against ay, with no Ackermann term to subtract).
 */
KCS_API int kcs_reconcile_budget(kcs_reconcile *out, const kcs_vehicle *v, const kcs_budget *b,
                                 double radius_m, kcs_error *err);

/** The radius of the turn a budget at ax != 0 is taken and reconciled on (docs/traction.md,
 * "Reconciliation"): large, so that the turn is nearly straight-running. */
#define KCS_RECONCILE_TRACTION_RADIUS_M 1e4

/**
 * The budget at (@p ay_mps2, @p ax_mps2) as `kcsteer budget --ax` gives it: kcs_budget_compute_ax(),
 * and with ax != 0 its rows taken again at the steer of the turn solved on
 * KCS_RECONCILE_TRACTION_RADIUS_M (kcs_budget_compute_ax_turn()), so that the driveshafts'
 * pull and the tractive force's lateral component act at the steer they would have.
 */
KCS_API int kcs_reconcile_budget_ax(kcs_budget *out, const kcs_vehicle *v, double ay_mps2,
                                    double ax_mps2, double speed_mps, kcs_error *err);

#endif /* KCSTEER_RECONCILE_H */
