/* SPDX-License-Identifier: MIT */
/* kcsteer: private to the sweep — the traction hooks of sweep.c (sweep_ax.c). */
#ifndef KCSTEER_SWEEP_PRIV_H
#define KCSTEER_SWEEP_PRIV_H

#include <kcsteer/sweep.h>

/* The longitudinal state of a constant-ax sweep (docs/traction.md): what the per-wheel
 * model of sweep.c adds at ax != 0. All zero / one at ax = 0. */
typedef struct sweep_ax {
    double ax;              ///< m/s^2
    double g[2];            ///< friction-ellipse factor of each axle's lateral characteristic
    double dfz[2];          ///< per-wheel static load change from the longitudinal transfer, N
    double fxf;             ///< front axle longitudinal force, N (its lateral component Fx_f delta)
    double kf, kr;          ///< share of Fx_f delta taken off the front, added to the rear tyres
    double dmz[2];          ///< patch moment per wheel per unit wheel lateral force, m
    double arm;             ///< front pneumatic + caster trail (the moment on the rack), m
    double kappa_hold;      ///< >= 0: curvature held in delta (constant-radius differences); < 0: A/U^2
} sweep_ax;

/** The state at @p ax (kcs_traction_state_compute()'s errors). ax = 0 sets the neutral state. */
int kcs_sweep__ax_setup(sweep_ax *s, const kcs_vehicle *v, double ax, kcs_error *err);

/** Tyre-force offsets of the two axles (magnitudes toward the turn) for road-wheel steer @p delta. */
void kcs_sweep__ax_forces(double out[2], const sweep_ax *s, double delta);

/** The equivalent front force on the rack of tyre force @p yf with the patch moments. */
double kcs_sweep__ax_rack_force(const sweep_ax *s, double yf);

#endif
