/* SPDX-License-Identifier: MIT */
/* kcsteer internal: the traction model shared by the budget rows, the solve and the g-g. */
#ifndef KCS_TRACTION_PRIV_H
#define KCS_TRACTION_PRIV_H

#include <kcsteer/traction.h>

/** mu of @p ax's tyre at wheel load @p fz (drive/tyre.friction, else the Magic Formula's
 *  mu(Fz), else 1); @p fz_static is the default nominal load. */
double kcs_traction__friction(const kcs_axle *ax, double fz, double fz_static);

/** Change of the axle cornering stiffness (both tyres) when the axle load moves from
 *  @p w_static to @p w (N): 0 unless C(Fz) = c1 Fz + c2 Fz^2. */
double kcs_traction__stiffness_shift(const kcs_axle *ax, double w_static, double w);

/** Add the traction rows at @p ax to @p out, a budget of kcs_budget_compute_at(). */
int kcs_traction__rows(kcs_budget *out, const kcs_vehicle *v, double ax, kcs_error *err);

#endif
