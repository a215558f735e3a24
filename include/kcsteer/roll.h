/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: roll stiffness and lateral load transfer (docs/physics.md 5.2).
 *
 * Roll stiffness per axle is given directly or built from the corner springs,
 * Kphi_s = 1/2 k MR^2 t^2, and the anti-roll bar, Kphi_arb = (G J / l) (MR / lever)^2 t^2
 * with J = pi (D^4 - d^4)/32. The roll gradient is given or derived with the gravity
 * term, Kp = m h1 / (Kphi_f + Kphi_r - m g h1), h1 the CG height above the roll axis.
 * Per-wheel load transfer per unit ay (outer wheel +, inner -):
 *   geometric  m_i h_rc,i / t_i          elastic  RSD_i m h1 (1 + g Kp) / t_i,
 * i.e. the elastic share of the roll moment m h1 (ay + g phi). The lateral load transfer
 * distribution (LLTD) is on the force basis: dFz_f / (dFz_f + dFz_r).
 */
#ifndef KCSTEER_ROLL_H
#define KCSTEER_ROLL_H

#include "common.h"
#include "design.h"
#include "error.h"

/** Roll properties of one axle. */
typedef struct kcs_roll_axle {
    double spring_stiffness_nm_per_rad;     ///< from the corner springs (0 when given directly)
    double bar_stiffness_nm_per_rad;        ///< from the anti-roll bar
    double stiffness_nm_per_rad;            ///< total suspension roll stiffness; 0 = unknown
    double geometric_transfer_n_per_mps2;   ///< per wheel, through the roll centre
    double elastic_transfer_n_per_mps2;     ///< per wheel, through the springs and bar
    double load_transfer_n_per_mps2;        ///< per wheel, the sum
    double static_wheel_load_n;             ///< per wheel
} kcs_roll_axle;

/** Roll properties of the vehicle. */
typedef struct kcs_roll_props {
    kcs_roll_axle front, rear;
    double total_stiffness_nm_per_rad;      ///< 0 when unknown
    double stiffness_distribution_front;    ///< RSD used for the elastic split (0..1)
    double roll_axis_height_m;              ///< at the CG
    double roll_arm_m;                      ///< h1: CG height above the roll axis
    double gradient_rad_per_mps2;           ///< used: given, or derived; 0 when unknown
    int gradient_given;                     ///< 1 when the design gives roll.gradient
    double gradient_derived_rad_per_mps2;   ///< from the stiffnesses when known, else NaN
    double lltd_front;                      ///< front share of the total load transfer (force basis)
} kcs_roll_props;

/**
 * Roll stiffness, distribution, gradient and load transfer of @p v. Allocates nothing.
 *
 * @return KCS_OK, or KCS_ERANGE when the roll stiffness does not exceed the gravity
 *         moment m g h1 (the body would roll over)
 */
KCS_API int kcs_roll_compute(kcs_roll_props *out, const kcs_vehicle *v, kcs_error *err);

/**
 * The model's check of a loaded design: a design can pass the loader's rules and still not
 * be analysable because of its values (a body that would roll over). The command line
 * runs this after every load; a library user calls it after kcs_design_load_file().
 * The finding is located at the responsible key; its file is @p d's path (valid while
 * @p d lives).
 *
 * @return KCS_OK, or the code of the finding added to @p diags (KCS_ERANGE)
 */
KCS_API int kcs_design_check_analysable(const kcs_design *d, kcs_diag_list *diags);

/**
 * kcs_vehicle_check_rules() and the model's check (the body would roll over) of a model
 * with no file. Findings carry no location.
 *
 * @return KCS_OK or the first finding's code
 */
KCS_API int kcs_vehicle_validate(const kcs_vehicle *v, kcs_diag_list *diags);

#endif /* KCSTEER_ROLL_H */
