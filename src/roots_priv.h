/* SPDX-License-Identifier: MIT */
/* kcsteer internal: the one bracketed root finder of the model (steering balance, tyre
 * inversion). */
#ifndef KCS_ROOTS_PRIV_H
#define KCS_ROOTS_PRIV_H

/** f(x) and its slope *df at @p x. */
typedef double (*kcs_root_fdf)(double x, double *df, void *params);

/** Where kcs_root__newton_bracketed() stopped. */
typedef struct kcs_root {
    double x;      ///< the root, or where the iteration stopped
    double f;      ///< the last value of f evaluated (at x when converged)
    double lo, hi; ///< the bracket at the end
} kcs_root;

/**
 * A root of an increasing @p fdf in [lo, hi] (f(lo) <= 0 <= f(hi)) from @p x0: Newton's
 * method safeguarded by bisection (a step that leaves the bracket, or a slope that is not
 * positive, bisects it instead), as in Numerical Recipes' rtsafe. Stops when |f| <= @p
 * epsabs (returns 1; the last evaluation was at r->x), when the bracket is no wider than
 * @p epsrel * hi (returns 0; r->x is where f was last evaluated) or after @p max_iter
 * evaluations (returns 0; r->x is the next iterate, not evaluated). A NaN value of f moves
 * the lower end: the bracket still shrinks.
 */
int kcs_root__newton_bracketed(kcs_root *r, kcs_root_fdf fdf, void *params, double lo, double hi,
                               double x0, double epsabs, double epsrel, int max_iter);

#endif
