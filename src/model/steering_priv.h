/* SPDX-License-Identifier: MIT */
/* kcsteer internal: the steering statics' variant for the budget at ax != 0 (steering.c). */
#ifndef KCS_STEERING_PRIV_H
#define KCS_STEERING_PRIV_H

#include <kcsteer/steering.h>

/**
 * kcs_steering_solve() with the rack force balance's Newton iteration started at the
 * closed-form root on the valve curve's quadratic piece (kcs_curve__solve_affine()), so
 * it stops at its first evaluation. The same equation and tolerance (|residual| <= 1e-13
 * of the force): the torsion-bar torque agrees with kcs_steering_solve()'s to about that,
 * not bit for bit, so the budget at ax = 0 keeps kcs_steering_solve() (the traction
 * budget and its torque-steer pull use this one: the budget benchmark's 1.5x).
 */
int kcs_steering__solve_direct(kcs_steering_point *out, const kcs_vehicle *v, double fyf,
                               double speed, kcs_error *err);

#endif
