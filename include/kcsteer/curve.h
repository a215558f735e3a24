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
    int shape;                     ///< 0: Steffen cubic; 1: shape-preserving quadratic (prepare_odd)
    /** Shape 1: interval i's inner knot, its offset from x[i] and the slope there, set by
     *  kcs_curve_prepare_odd() (an evaluation is then a few multiply-adds). */
    double inner_x[KCS_CURVE_MAX - 1], inner_slope[KCS_CURVE_MAX - 1];
} kcs_curve;

/**
 * Compute the knot slopes of @p c (n >= 2, x strictly increasing).
 * With n == 2 the curve is the straight line through the points.
 */
KCS_API void kcs_curve_prepare(kcs_curve *c);

/**
 * Prepare a curve through (0, 0) for its odd extension (kcs_curve_eval_odd()): valve
 * curves. The interior knot slopes are Steffen's; between the knots the curve is
 * Schumaker's shape-preserving C1 quadratic spline (L. L. Schumaker, "On shape preserving
 * quadratic spline interpolation", SIAM J. Numer. Anal. 20, 854-864, 1983), which keeps
 * monotone data monotone and strictly convex (or concave) data convex (concave): the slope
 * of a convex table rises on every interval. The end slopes are (3 s - d) / 2, s the end
 * secant and d the neighbouring knot slope, less than s for convex data: with the end
 * secant (Steffen's end rule) a convex table's slope dips after the knot, and at the
 * centre of the odd extension that dip would be the on-centre gradient. On the first
 * interval the inner knot is at a third, where the slope is still the centre slope: the
 * curvature is zero at the centre, so the odd extension is C2 there and straight on
 * |x| <= x[1]/3.
 */
KCS_API void kcs_curve_prepare_odd(kcs_curve *c);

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
