/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: tabulated curves y(x) with monotone (Steffen) interpolation.
 *
 * Steffen's method (M. Steffen, A&A 239, 443, 1990; the same scheme as GSL's
 * gsl_interp_steffen) is a C1 piecewise cubic that never overshoots the data: a
 * monotone table gives a monotone curve. Evaluation allocates nothing.
 */
#ifndef KCSTEER_CURVE_H
#define KCSTEER_CURVE_H

#include <stddef.h>

#include "common.h"

/** Most points a curve holds; a longer table is a design error. */
#define KCS_CURVE_MAX 32

/** A table of strictly increasing x and its y, with the slopes at the knots. */
typedef struct kcs_curve {
    size_t n;                      ///< number of points; 0 = no curve
    double x[KCS_CURVE_MAX];       ///< strictly increasing
    double y[KCS_CURVE_MAX];
    double slope[KCS_CURVE_MAX];   ///< dy/dx at each knot, set by kcs_curve_prepare()
} kcs_curve;

/**
 * Compute the knot slopes of @p c (n >= 2, x strictly increasing).
 * With n == 2 the curve is the straight line through the points.
 */
KCS_API void kcs_curve_prepare(kcs_curve *c);

/**
 * Evaluate the curve and its slope at @p x. Outside [x[0], x[n-1]] the curve is
 * held at its end value (slope 0): a valve curve ends at the relief pressure.
 *
 * @param[out] dydx optional slope
 */
KCS_API double kcs_curve_eval(const kcs_curve *c, double x, double *dydx);

/**
 * The odd extension of the curve, y(-x) = -y(x), for curves that start at (0, 0)
 * and describe a symmetric system (assist pressure vs torsion-bar torque).
 */
KCS_API double kcs_curve_eval_odd(const kcs_curve *c, double x, double *dydx);

#endif /* KCSTEER_CURVE_H */
