/* SPDX-License-Identifier: MIT */
/* kcsteer: Magic Formula tyre property files (TYDEX/ADAMS .tir, MF 5.2 and MF 6.1). */
#ifndef KCSTEER_TYRE_MF_H
#define KCSTEER_TYRE_MF_H

#include "common.h"
#include "error.h"

/**
 * A tyre read from a .tir property file: its coefficients in SI (the [UNITS] block
 * converted), the scaling factors and the MF version. Opaque; kcs_tyre_mf_free() it.
 *
 * Axes and signs are those of the file (ISO/TYDEX W-axis): slip angle alpha > 0 gives
 * Fy < 0 on a normal tyre, inclination gamma > 0 is the top of the wheel leaning to -y,
 * and Mz = -t Fy + Mzr. The functions below evaluate the file as written (no TYRESIDE
 * mirroring); the derived stiffnesses are given as magnitudes where the sign is only the
 * axis convention (docs/tyre-mf.md).
 */
typedef struct kcs_tyre_mf kcs_tyre_mf;

/** Magic Formula versions kcsteer evaluates. */
typedef enum kcs_mf_version {
    KCS_MF_52 = 52,   ///< MF 5.2 / PAC2002: FITTYP 5, 6, 21 or 52, or PAC2002/MF_05 without FITTYP
    KCS_MF_61 = 61,   ///< MF 6.1 (FITTYP 61; FITTYP 62 steady-state forces are the same)
} kcs_mf_version;

/**
 * Read the .tir file @p path into *@p out. Errors (unsupported FITTYP, missing mandatory
 * coefficients, a [UNITS] block that cannot be converted, duplicate keys, values that
 * are not numbers, lines that are not `NAME = value`) go to @p diags with FILE:LINE:COL;
 * warnings (unknown sections and keys) to @p warnings (may be NULL). Locations borrow
 * @p path. Returns KCS_OK, KCS_EIO (cannot read: the message is in @p diags),
 * KCS_ESCHEMA (errors in @p diags) or KCS_ENOMEM.
 */
KCS_API int kcs_tyre_mf_load(kcs_tyre_mf **out, const char *path, kcs_diag_list *diags,
                             kcs_diag_list *warnings);

/** Free a tyre from kcs_tyre_mf_load(); NULL is allowed. */
KCS_API void kcs_tyre_mf_free(kcs_tyre_mf *t);

/** A copy of @p t (NULL on allocation failure). */
KCS_API kcs_tyre_mf *kcs_tyre_mf_copy(const kcs_tyre_mf *t);

/** The version the file is evaluated as. */
KCS_API kcs_mf_version kcs_tyre_mf_version(const kcs_tyre_mf *t);

/** FITTYP as given, or 0 when the file has none. */
KCS_API int kcs_tyre_mf_fittyp(const kcs_tyre_mf *t);

/** TYRESIDE as given ("LEFT", "RIGHT", "SYMMETRIC", ...), or "" when absent. */
KCS_API const char *kcs_tyre_mf_side(const kcs_tyre_mf *t);

/** Nominal load FNOMIN (N) and unloaded radius UNLOADED_RADIUS (m), in SI. */
KCS_API double kcs_tyre_mf_nominal_load(const kcs_tyre_mf *t);
KCS_API double kcs_tyre_mf_unloaded_radius(const kcs_tyre_mf *t);

/** Inflation pressure used (INFLPRES, else NOMPRES, else 0), Pa. */
KCS_API double kcs_tyre_mf_pressure(const kcs_tyre_mf *t);

/**
 * Pure lateral force Fy0 (N) at load @p fz (N, > 0), slip angle @p alpha (rad) and
 * inclination @p gamma (rad), ISO axes: Pacejka (2012) (4.E19)-(4.E30) for MF 6.1, the
 * PAC2002 form for MF 5.2.
 */
KCS_API double kcs_tyre_mf_fy(const kcs_tyre_mf *t, double fz, double alpha, double gamma);

/**
 * Pure aligning moment Mz0 (N*m) = -t Fy0 + Mzr (Pacejka (4.E31)-(4.E49)); *@p trail (m)
 * and *@p mzr (N*m) receive the pneumatic trail t and the residual moment Mzr (either may
 * be NULL).
 */
KCS_API double kcs_tyre_mf_mz(const kcs_tyre_mf *t, double fz, double alpha, double gamma,
                              double *trail, double *mzr);

/** Pure longitudinal force Fx0 (N) at longitudinal slip @p kappa (Pacejka (4.E9)-(4.E18)). */
KCS_API double kcs_tyre_mf_fx(const kcs_tyre_mf *t, double fz, double kappa, double gamma);

/**
 * Combined-slip weighting functions (Pacejka (4.E50)-(4.E67)): Gxa (Fx = Gxa Fx0) at
 * slip angle @p alpha and slip @p kappa, and Gyk (Fy = Gyk Fy0 + SVyk, SVyk not included).
 */
KCS_API double kcs_tyre_mf_gxa(const kcs_tyre_mf *t, double fz, double alpha, double kappa,
                               double gamma);
KCS_API double kcs_tyre_mf_gyk(const kcs_tyre_mf *t, double fz, double alpha, double kappa,
                               double gamma);

/**
 * The longitudinal slip *@p kappa at which the pure Fx0 at @p fz and @p gamma equals @p fx
 * (N, + driving), on the rising branch of the curve (the root between Fx0's zero and its
 * peak, Pacejka's combined model at alpha ~ 0). Returns 0, or -1 when |fx| is not below
 * the peak (the tyre cannot transmit it).
 */
KCS_API int kcs_tyre_mf_kappa_of_fx(const kcs_tyre_mf *t, double fz, double fx, double gamma,
                                    double *kappa);

/**
 * The cornering stiffness of the combined lateral force at @p fz, slip @p kappa and zero
 * camber: |d(Gyk Fy0 + SVyk)/d alpha| at alpha = 0 (N/rad; SVyk has no slope there),
 * analytic. *@p pure (may be NULL) gets |dFy0/d alpha| at alpha = 0, the same at kappa = 0.
 */
KCS_API double kcs_tyre_mf_combined_slope(const kcs_tyre_mf *t, double fz, double kappa,
                                          double *pure);

/**
 * Cornering stiffness |Kya| (N/rad, >= 0) at @p fz and inclination @p gamma: the slope
 * of Fy0 at its shifted origin (4.E25 for MF 6.1). *@p dkdfz (may be NULL) gets
 * d|Kya|/dFz (1/rad), the load sensitivity.
 */
KCS_API double kcs_tyre_mf_cornering_stiffness(const kcs_tyre_mf *t, double fz, double gamma,
                                               double *dkdfz);

/**
 * Camber stiffness at alpha = gamma = 0 in kcsteer's sign (N/rad): Kyg * sgn(Kya), so
 * that it is > 0 when camber thrust acts toward the lean, as on a normal tyre. MF 5.2:
 * Kyg = (PHY3 Kya + Fz (PVY3 + PVY4 dfz) LMUY) LGAY; MF 6.1: Kyg0 of (4.E30).
 */
KCS_API double kcs_tyre_mf_camber_stiffness(const kcs_tyre_mf *t, double fz);

/** Lateral peak friction |mu_y| at @p fz (gamma = 0): |Dy|/Fz. */
KCS_API double kcs_tyre_mf_peak_mu(const kcs_tyre_mf *t, double fz);

/** Longitudinal peak friction |mu_x| at @p fz (gamma = 0): |Dx|/Fz. */
KCS_API double kcs_tyre_mf_peak_mu_x(const kcs_tyre_mf *t, double fz);

/** Pneumatic trail at zero slip (m), Dt of (4.E42) at gamma = 0: the trail's peak value. */
KCS_API double kcs_tyre_mf_trail0(const kcs_tyre_mf *t, double fz);

/**
 * The lateral curve's shape for a simpler saturating model: *@p shape = PCY1 LCY, the
 * curvature at @p fz averaged over both slip directions, (PEY1 + PEY2 dfz) LEY, and the
 * friction's load sensitivity PDY2/PDY1 (mu(Fz) = mu(Fz0') (1 + sens dfz)). Returns the
 * scaled nominal load Fz0' = FNOMIN LFZO (N).
 */
KCS_API double kcs_tyre_mf_lateral_shape(const kcs_tyre_mf *t, double fz, double *shape,
                                         double *curvature, double *mu_load_sensitivity);

/** Longitudinal slip stiffness Kxk (N per unit slip) at @p fz (gamma = 0, 4.E15). */
KCS_API double kcs_tyre_mf_slip_stiffness(const kcs_tyre_mf *t, double fz);

#endif /* KCSTEER_TYRE_MF_H */
