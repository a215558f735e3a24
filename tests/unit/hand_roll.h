/* SPDX-License-Identifier: MIT */
/* Tests: the roll gradient worked out by hand from a vehicle's roll stiffnesses. */
#ifndef KCS_TEST_HAND_ROLL_H
#define KCS_TEST_HAND_ROLL_H

#include <kcsteer/design.h>

/*
 * Kp in rad per m/s^2 for a design that gives both axle roll stiffnesses (PHYSICS.md, the
 * gravity term included), not through the library:
 *   h_ra = hf + (hr - hf) a/L   roll-axis height under the CG
 *   h1   = h - h_ra             CG above the roll axis
 *   Kp   = m h1 / (Kphi_f + Kphi_r - m g h1)
 */
static inline double hand_roll_gradient(const kcs_vehicle *v)
{
    const double g = 9.80665, L = v->a_m + v->b_m;
    const double h_ra = v->front.roll_centre_height_m +
                        (v->rear.roll_centre_height_m - v->front.roll_centre_height_m) * v->a_m / L;
    const double h1 = v->cg_height_m - h_ra;
    return v->mass_kg * h1 /
           (v->front.roll_stiffness_nm_per_rad + v->rear.roll_stiffness_nm_per_rad -
            v->mass_kg * g * h1);
}

#endif
