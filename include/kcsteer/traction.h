/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: longitudinal forces in the steady turn — traction and braking at a constant
 * longitudinal acceleration ax, their budget rows, and the g-g diagram.
 * docs/traction.md derives the rows. Axle tractive (braking) force Fx_i = share_i m ax,
 * the share from drive.layout / front_torque_share (ax > 0) or brakes.front_share
 * (ax < 0); axle loads W_f = m g b/L - m ax h/L, W_r = m g a/L + m ax h/L.
 * The rows, added to the budget in this order (each the change of D_i it makes):
 *   longitudinal_transfer  C(Fz) at the shifted static load
 *   combined_slip               C g_i, g_i = sqrt(1 - (Fx_i/(mu_i W_i))^2) (friction ellipse)
 *   tractive_aligning           Fx_i/2 on the patch moved Fy_w/k_lat: steer via the
 *                               aligning-torque compliances (and the steering, front)
 *   tractive_lateral            Fx_f delta adds to the front lateral force: at constant
 *                               radius K = K''/(1 + Fx_f (k_f c_f + k_r c_r))
 *   torque_steer                (front) the driveshafts' moment about the kingpins as it
 *                               changes with roll: joins Df before the division above
 */
#ifndef KCSTEER_TRACTION_H
#define KCSTEER_TRACTION_H

#include <stddef.h>

#include "budget.h"
#include "common.h"
#include "design.h"
#include "error.h"

/** Row name as used in JSON ("combined_slip"); static storage. */
KCS_API const char *kcs_traction_row_name(kcs_traction_row row);

/**
 * The number of traction rows a budget of @p v at @p ax_mps2 lists: KCS_TROW_COUNT when the
 * torque-steer row applies (drive.driveshaft given and ax > 0 with a driven front axle),
 * else KCS_TROW_TORQUE_STEER (the row is then 0). 0 at ax = 0 (no traction rows).
 */
KCS_API int kcs_traction_row_count(const kcs_vehicle *v, double ax_mps2);

/** "FWD", "RWD", "AWD" or "none"; static storage. */
KCS_API const char *kcs_drive_layout_name(kcs_drive_layout layout);

/** The axle forces and loads at a longitudinal acceleration. */
typedef struct kcs_traction_state {
    double ax_mps2;
    double front_share;             ///< front share of the longitudinal force
    double fx_n[2];                 ///< front, rear axle longitudinal force (N, + driving)
    double load_n[2];               ///< axle loads with the longitudinal load transfer
    double friction[2];             ///< mu of each axle's tyres at its mean wheel load
    double ellipse[2];              ///< g_i = sqrt(1 - (Fx_i/(mu_i W_i))^2); with a property
                                    ///< file the combined-slip stiffness factor (docs/traction.md)
    double kappa[2];                ///< each wheel's longitudinal slip (property file), else 0
    double peak[2];                 ///< factor of the lateral peak in the sweep: g_i, or with a
                                    ///< property file sqrt(1 - (Fx_i/(mu_x,i W_i))^2)
} kcs_traction_state;

/**
 * The axle forces of @p v at @p ax_mps2. ax = 0 needs nothing and gives g = 1.
 * @return KCS_OK; KCS_ESCHEMA when the design lacks what ax needs (drive for ax > 0,
 *         brakes for ax < 0, vehicle.cg_height), naming the key in err; KCS_EINFEASIBLE
 *         when an axle cannot transmit its force (Fx_i >= mu_i W_i) or unloads
 */
KCS_API int kcs_traction_state_compute(kcs_traction_state *out, const kcs_vehicle *v,
                                       double ax_mps2, kcs_error *err);

/**
 * kcs_budget_compute_at() at longitudinal acceleration @p ax_mps2: the same ten rows
 * (unchanged by ax) plus the traction rows in traction_front/traction_rear, which df,
 * dr, K and the derived metrics include. ax = 0 is kcs_budget_compute_at() exactly.
 */
KCS_API int kcs_budget_compute_ax(kcs_budget *out, const kcs_vehicle *v, double ay_mps2,
                                  double ax_mps2, double speed_mps, kcs_error *err);

/**
 * kcs_budget_compute_ax() at the operating point of a steady turn with road-wheel steer
 * @p steer_rad (e.g. kcs_reconcile_solve_turn_ax() on the reconciliation radius): the
 * K&C slopes, steering compliance and C'(A) are taken at the axle forces the tractive
 * force's lateral part Fx_f delta leaves, so the rows reconcile with that solve to rounding
 * at ay > 0 too (docs/traction.md). ax = 0 is kcs_budget_compute_at() exactly.
 */
KCS_API int kcs_budget_compute_ax_turn(kcs_budget *out, const kcs_vehicle *v, double ay_mps2,
                                       double ax_mps2, double steer_rad, double speed_mps,
                                       kcs_error *err);

#endif /* KCSTEER_TRACTION_H */
