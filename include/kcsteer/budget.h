/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the linear understeer budget — every contribution to the front and rear
 * cornering compliances Df and Dr, their sums, K = Df - Dr and the 2-DOF metrics
 * that follow from them.
 *
 * D_i is the tangent gradient of the axle's effective slip angle (tyre slip plus
 * steer generated out of the turn) with lateral acceleration, at a reference
 * lateral acceleration A (default 0). Rows per axle i, with m_i the axle's share
 * of the mass, F_i the axle lateral force per unit ay (m_i shifted by the
 * pneumatic trails), C0 the axle cornering stiffness at static load, Cg = camber
 * stiffness / cornering stiffness, Kp the roll gradient; tabulated K&C terms enter with
 * their local slope at the reference ay (docs/conventions.md derives
 * each row):
 *   tyre                    m_i / C0
 *   load_transfer           (F_i + Cgam X_i) (1/C(A) - A C'(A)/C(A)^2 - 1/C0)
 *   roll_steer              eps_i Kp
 *   roll_camber             Cg Gp_i Kp
 *   lateral_force_steer     Ey_i m_i / 2             (per wheel: half the axle force)
 *   lateral_force_camber    Cg Gy_i m_i / 2
 *   aligning_torque_shift   (F_i - m_i) c_i          (c_i: all force compliances of the axle)
 *   aligning_torque_steer   En_i p_i m_i / 2
 *   aligning_torque_camber  Cg Gn_i p_i m_i / 2
 *   steering_compliance     m_f (p_f + t_c) / K_ss   (front; K_ss with assist at A)
 * The rows sum exactly to D_i; K = Df - Dr.
 */
#ifndef KCSTEER_BUDGET_H
#define KCSTEER_BUDGET_H

#include "bicycle.h"
#include "common.h"
#include "design.h"
#include "error.h"

/** The budget rows, in the order of docs/physics.md 5.10 (front and rear alike). */
typedef enum kcs_budget_row {
    KCS_ROW_TYRE = 0,
    KCS_ROW_LOAD_TRANSFER,
    KCS_ROW_ROLL_STEER,
    KCS_ROW_ROLL_CAMBER,
    KCS_ROW_LATERAL_FORCE_STEER,
    KCS_ROW_LATERAL_FORCE_CAMBER,
    KCS_ROW_ALIGNING_TORQUE_SHIFT,
    KCS_ROW_ALIGNING_TORQUE_STEER,
    KCS_ROW_ALIGNING_TORQUE_CAMBER,
    KCS_ROW_STEERING_COMPLIANCE,
    KCS_ROW_COUNT
} kcs_budget_row;

/** The rows a longitudinal acceleration adds (include/kcsteer/traction.h, docs/traction.md). */
typedef enum kcs_traction_row {
    KCS_TROW_LONGITUDINAL_LOAD_TRANSFER = 0, ///< m ax h / L through C(Fz)
    KCS_TROW_COMBINED_SLIP,                  ///< friction-ellipse loss of cornering stiffness
    KCS_TROW_TRACTIVE_ALIGNING,              ///< Fx on the laterally displaced contact patch
    KCS_TROW_TRACTIVE_LATERAL,               ///< Fx delta: lateral component on steered wheels
    KCS_TROW_TORQUE_STEER,                   ///< FWD torque steer from unequal driveshafts (front;
                                             ///< listed only where it applies:
                                             ///< kcs_traction_row_count())
    KCS_TROW_COUNT
} kcs_traction_row;

/** Row name as used in JSON ("lateral_force_steer"); static storage. */
KCS_API const char *kcs_budget_row_name(kcs_budget_row row);

/** Derived properties of one axle at the reference lateral acceleration. */
typedef struct kcs_axle_props {
    double mass_kg;                        ///< m_i: static axle load / g
    double lateral_force_per_ay_kg;        ///< F_i: axle lateral force per unit ay (N per m/s^2)
    double cornering_stiffness_n_per_rad;  ///< C0, both tyres, static load
    double cornering_stiffness_ref_n_per_rad; ///< C(A), with load transfer at the reference ay
    double camber_stiffness_n_per_rad;     ///< both tyres
    double camber_ratio;                   ///< Cg = camber / cornering stiffness at static load
    double load_transfer_n_per_mps2;       ///< per-wheel vertical load change per unit ay
    double effective_stiffness_n_per_rad;  ///< C_eff = m_i / D_i
} kcs_axle_props;

/** The budget and its 2-DOF consequences. Angles in rad, SI throughout. */
typedef struct kcs_budget {
    double reference_ay_mps2;
    double speed_mps;                      ///< for speed-sensitive assist only
    double front[KCS_ROW_COUNT];           ///< rows of Df, rad/(m/s^2)
    double rear[KCS_ROW_COUNT];            ///< rows of Dr, rad/(m/s^2)
    int steering_compliance_skipped;       ///< 1 when K&C steer already includes it
    double df_rad_per_mps2;
    double dr_rad_per_mps2;
    double k_rad_per_mps2;                 ///< K = Df - Dr
    double roll_gradient_rad_per_mps2;     ///< used (given or derived), 0 if unknown
    double steering_stiffness_nm_per_rad;  ///< K_ss at the reference ay; 0 = rigid
    double torsion_bar_torque_nm;          ///< at the reference ay (0 without a torsion bar)
    kcs_axle_props front_axle, rear_axle;
    double stability_margin_nm_per_rad;    ///< b Cr_eff - a Cf_eff
    double static_margin;                  ///< (b Cr - a Cf)/(L (Cf + Cr)), effective stiffnesses
    double neutral_steer_point_m;          ///< distance of the NSP behind the front axle
    double characteristic_speed_mps;       ///< sqrt(L/K) when K > 0, else NaN
    double critical_speed_mps;             ///< sqrt(-L/K) when K < 0, else NaN
    double longitudinal_accel_mps2;        ///< ax of the traction rows (0: none, all rows 0)
    double traction_front[KCS_TROW_COUNT]; ///< rows of Df from longitudinal force, in df
    double traction_rear[KCS_TROW_COUNT];  ///< rows of Dr, in dr
    /* FWD torque steer (drive.driveshaft given and ax > 0 on a driven front axle;
     * docs/traction.md "Torque steer"); all 0 otherwise. */
    int torque_steer_given;                ///< 1 when the torque-steer row (in traction_front)
                                           ///< and the pull were computed
    double torque_steer_pull_rad;          ///< road-wheel angle at ay = 0, wheel held; + left
    double torque_steer_pull_torque_nm;    ///< steering-wheel torque holding it; NaN if unknown
} kcs_budget;

/** The parts of a kcs_budget_state (flags). */
typedef enum kcs_budget_part {
    KCS_BUDGET_ROLL = 1u,     ///< the roll solve: gradient and both axles' load transfer
    KCS_BUDGET_STEERING = 2u, ///< the steering statics at the front force of the reference ay
} kcs_budget_part;

/**
 * The solved roll and steering state a budget rests on, computed once per design state
 * and passed down. A study whose free parameters touch none of a part's inputs solves
 * that part once for the whole run (the roll reads the mass, the axle positions, the CG
 * height, the roll centres, tracks, springs, bars and the roll block; the steering reads
 * the steering block, the front pneumatic trail and the axle forces per ay: mass, axle
 * positions and pneumatic trails). A part not in @c solved is solved by
 * kcs_budget_compute_state(). Each part also keeps the divisions of the budget that only
 * its inputs feed (the axle mass shares, the axle forces per ay, the steering stiffness),
 * so that a hoisted part leaves a sample the rows that its free parameters move.
 */
typedef struct kcs_budget_state {
    double reference_ay_mps2;         ///< A, >= 0
    double speed_mps;                 ///< for speed-sensitive assist only
    unsigned solved;                  ///< kcs_budget_part flags of the parts filled in
    double roll_gradient_rad_per_mps2;
    double load_transfer_n_per_mps2[2]; ///< per wheel, front and rear
    double steer_per_force_rad_per_n; ///< front compliance steer per N of front force at A
    double torsion_bar_torque_nm;     ///< at the front force of A
    double axle_mass_kg[2];           ///< roll part: m b/L, m a/L (front, rear)
    double lateral_force_per_ay_kg[2]; ///< steering part: F_f, F_r (kcs_axle_props)
    double steering_stiffness_nm_per_rad; ///< steering part: (p_f + t_c) / steer per force
} kcs_budget_state;

/** A state at @p ay_mps2 and @p speed_mps with no part solved yet. */
KCS_API void kcs_budget_state_init(kcs_budget_state *st, double ay_mps2, double speed_mps);

/**
 * Solve the @p parts (kcs_budget_part flags) of @p st for @p v; the others are kept.
 *
 * @return KCS_OK; the roll solve's or the steering solve's error (located at the
 *         responsible design key); the parts that failed stay unsolved
 */
KCS_API int kcs_budget_state_solve(kcs_budget_state *st, const kcs_vehicle *v, unsigned parts,
                                   kcs_error *err);

/**
 * The budget of @p v on the solved state @p st (its parts not solved are solved here, on
 * a copy, in the order kcs_budget_compute_at() solves them: same values, same errors).
 */
KCS_API int kcs_budget_compute_state(kcs_budget *out, const kcs_vehicle *v,
                                     const kcs_budget_state *st, kcs_error *err);

/**
 * Compute the budget of @p v at the reference lateral acceleration @p ay_mps2 (>= 0).
 * Allocates nothing.
 *
 * @return KCS_OK; KCS_EINVAL (negative ay); KCS_ERANGE when the model leaves its
 *         domain at that ay (an inner wheel unloaded, a non-positive stiffness or
 *         compliance)
 */
KCS_API int kcs_budget_compute(kcs_budget *out, const kcs_vehicle *v, double ay_mps2,
                               kcs_error *err);

/**
 * As kcs_budget_compute() at forward speed @p speed_mps, which matters only for a
 * speed-indexed valve-curve family (kcs_budget_compute() uses KCS_REFERENCE_SPEED_MPS).
 */
KCS_API int kcs_budget_compute_at(kcs_budget *out, const kcs_vehicle *v, double ay_mps2,
                                  double speed_mps, kcs_error *err);

/** The 2-DOF model with the budget's effective axle stiffnesses C_eff = m_i / D_i. */
KCS_API void kcs_budget_bicycle(kcs_bicycle *out, const kcs_vehicle *v, const kcs_budget *b);

/**
 * The roll gradient of @p v (rad per m/s^2): given, or derived with the gravity term
 * Kp = m h1 / (Kphi_f + Kphi_r - m g h1); 0 when neither is possible.
 */
KCS_API double kcs_budget_roll_gradient(const kcs_vehicle *v);

#endif /* KCSTEER_BUDGET_H */
