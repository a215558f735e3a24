/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: Steffen monotone interpolation (M. Steffen, "A simple method for monotonic
 * interpolation in one dimension", A&A 239, 443-450, 1990, eq. 11 for interior
 * slopes). The end slopes are the end secants, as in GSL's gsl_interp_steffen,
 * which tests/unit/test_curve.c checks against. Curves for an odd extension use the
 * same knot slopes inside a shape-preserving quadratic spline (Schumaker 1983, curve.h).
 */
#include <math.h>

#include <kcsteer/curve.h>

#include "base.h"

static double sign(double v)
{
    return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

static void store_inner_knots(kcs_curve *c);

void kcs_curve_prepare(kcs_curve *c)
{
    size_t n = c->n;
    if (n < 2)
        return;
    double s_first = (c->y[1] - c->y[0]) / (c->x[1] - c->x[0]);
    double s_last = (c->y[n - 1] - c->y[n - 2]) / (c->x[n - 1] - c->x[n - 2]);
    c->slope[0] = s_first;
    c->slope[n - 1] = s_last;
    for (size_t i = 1; i + 1 < n; i++) {
        double h0 = c->x[i] - c->x[i - 1], h1 = c->x[i + 1] - c->x[i];
        double s0 = (c->y[i] - c->y[i - 1]) / h0, s1 = (c->y[i + 1] - c->y[i]) / h1;
        double p = (s0 * h1 + s1 * h0) / (h0 + h1);
        double m = fmin(fabs(s0), fmin(fabs(s1), 0.5 * fabs(p)));
        c->slope[i] = (sign(s0) + sign(s1)) * m;
    }
    if (c->shape) /* a curve of kcs_curve_prepare_odd() evaluates through its inner knots */
        store_inner_knots(c);
}

static double inner_knot(double h, double s, double d0, double d1, int centre, double *db);

/* Each interval's inner knot from the knot slopes, as kcs_curve_eval() uses them. */
static void store_inner_knots(kcs_curve *c)
{
    const size_t n = c->n;
    for (size_t i = 0; i + 1 < n; i++) {
        const double h = c->x[i + 1] - c->x[i], s = (c->y[i + 1] - c->y[i]) / h;
        c->inner_x[i] = inner_knot(h, s, c->slope[i], c->slope[i + 1], i == 0 && n > 2,
                                   &c->inner_slope[i]);
    }
}

void kcs_curve_prepare_odd(kcs_curve *c)
{
    size_t n = c->n;
    kcs_curve_prepare(c);
    c->shape = 1;
    if (n >= 3) { /* else the straight line: both end slopes are the secant */
        /* Steffen's interior slope lies between its two secants and within twice the
         * smaller one, so (3 s - d) / 2 lies between s/2 and 3s/2 (monotone) and below s
         * when d > s (convex). */
        double s_first = (c->y[1] - c->y[0]) / (c->x[1] - c->x[0]);
        double s_last = (c->y[n - 1] - c->y[n - 2]) / (c->x[n - 1] - c->x[n - 2]);
        c->slope[0] = 0.5 * (3.0 * s_first - c->slope[1]);
        c->slope[n - 1] = 0.5 * (3.0 * s_last - c->slope[n - 2]);
    }
    store_inner_knots(c);
}

/*
 * Schumaker's quadratic on [x0, x0 + h] with secant s and knot slopes d0, d1: the slope is
 * linear from d0 to db at the inner knot x0 + al, then linear to d1, with db fixed by the
 * secant. The inner knot (Schumaker 1983, lemma 2.4 and 2.5) puts db between d0 and d1
 * whenever s is, so a convex interval stays convex; when s is not between them the
 * midpoint keeps db of the sign of s (|d0|, |d1| <= 2 |s|), so monotone stays monotone.
 */
static double inner_knot(double h, double s, double d0, double d1, int centre, double *db)
{
    double al;
    if (centre)
        al = h / 3.0; /* db = d0 for d0 = (3 s - d1)/2: y'' = 0 at the centre, y'' odd-continuous */
    else if ((d0 - s) * (d1 - s) >= 0.0)
        al = 0.5 * h;
    else if (fabs(d1 - s) < fabs(d0 - s))
        al = 0.5 * h * (d1 - s) / (d1 - d0);
    else
        al = h - 0.5 * h * (s - d0) / (d1 - d0);
    *db = 2.0 * s - (al * d0 + (h - al) * d1) / h;
    return al;
}

static double quadratic(double t, double h, double y0, double y1, double al, double db, double d0,
                        double d1, double *dydx)
{
    const double be = h - al;
    if (t <= al && al > 0.0) {
        if (dydx)
            *dydx = d0 + (db - d0) * (t / al);
        return y0 + t * (d0 + 0.5 * (db - d0) * (t / al));
    }
    /* From the right end, so that the value at x0 + h is y1 exactly. */
    const double u = h - t;
    if (!(be > 0.0)) { /* al rounded to h: t == h */
        if (dydx)
            *dydx = d1;
        return y1;
    }
    if (dydx)
        *dydx = d1 - (d1 - db) * (u / be);
    return y1 - u * (d1 - 0.5 * (d1 - db) * (u / be));
}

double kcs_curve_eval(const kcs_curve *c, double x, double *dydx)
{
    size_t n = c->n;
    if (n == 0) {
        if (dydx)
            *dydx = 0.0;
        return 0.0;
    }
    /* Held only strictly outside: at x[0] the odd extension's slope is slope[0], not 0. */
    if (n == 1 || x < c->x[0] || x > c->x[n - 1]) {
        if (dydx)
            *dydx = 0.0;
        return n == 1 || x < c->x[0] ? c->y[0] : c->y[n - 1];
    }
    if (x == c->x[n - 1]) { /* exact end value; the polynomial at t = h only rounds to it */
        if (dydx)
            *dydx = c->slope[n - 1];
        return c->y[n - 1];
    }
    /* Binary search for the interval x[lo] <= x < x[lo+1]. */
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (c->x[mid] <= x)
            lo = mid;
        else
            hi = mid;
    }
    double h = c->x[lo + 1] - c->x[lo];
    double t = x - c->x[lo];
    double y0 = c->y[lo], d0 = c->slope[lo], d1 = c->slope[lo + 1];
    if (c->shape) /* the inner knot of kcs_curve_prepare_odd() */
        return quadratic(t, h, y0, c->y[lo + 1], c->inner_x[lo], c->inner_slope[lo], d0, d1, dydx);
    double s = (c->y[lo + 1] - c->y[lo]) / h;
    /* Cubic a (x-xi)^3 + b (x-xi)^2 + d0 (x-xi) + y0 (Steffen eq. 2-5). */
    double a = (d0 + d1 - 2.0 * s) / (h * h);
    double b = (3.0 * s - 2.0 * d0 - d1) / h;
    if (dydx)
        *dydx = (3.0 * a * t + 2.0 * b) * t + d0;
    return ((a * t + b) * t + d0) * t + y0;
}

double kcs_curve_eval_odd(const kcs_curve *c, double x, double *dydx)
{
    if (x < 0.0)
        return -kcs_curve_eval(c, -x, dydx);
    return kcs_curve_eval(c, x, dydx);
}

/*
 * The x >= 0 where a x + b y(x) = target on a curve of kcs_curve_prepare_odd() (the rack
 * force balance T/r_p + A_p P(T) = F): the knot interval by bisection of the knot values,
 * then the root of the quadratic piece in closed form (the stable form of the quadratic
 * formula), from the left knot on the first piece and from the right knot on the second,
 * as kcs_curve_eval() evaluates them; y and its slope there the same way. Beyond the last
 * knot the curve is held.
 */
double kcs_curve__solve_affine(const kcs_curve *c, double a, double b, double target, double *y,
                               double *dydx)
{
    const size_t n = c->n;
    *y = *dydx = (double)NAN;
    if (!c->shape || n < 2 || c->x[0] != 0.0 || !(a > 0.0) || !(b >= 0.0) || !(target >= 0.0))
        return (double)NAN;
    if (n > 2 && c->y[0] == 0.0) {
        /* The odd curve is straight on |x| <= x[1]/3 (curve.h): there the root is linear,
         * as on centre (a steering solve at small force, the torque-steer pull's). */
        const double k = a + b * c->slope[0];
        if (k * c->x[1] >= 3.0 * target) {
            *dydx = c->slope[0];
            const double x = target / k;
            *y = c->slope[0] * x;
            return x;
        }
    }
    if (a * c->x[n - 1] + b * c->y[n - 1] <= target) {
        const double x = (target - b * c->y[n - 1]) / a;
        *y = c->y[n - 1];
        *dydx = x > c->x[n - 1] ? 0.0 : c->slope[n - 1];
        return x;
    }
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        const size_t mid = (lo + hi) / 2;
        if (a * c->x[mid] + b * c->y[mid] < target)
            lo = mid;
        else
            hi = mid;
    }
    const double x0 = c->x[lo], x1 = c->x[lo + 1], h = x1 - x0;
    const double y0 = c->y[lo], y1 = c->y[lo + 1];
    const double d0 = c->slope[lo], d1 = c->slope[lo + 1];
    const double al = c->inner_x[lo], db = c->inner_slope[lo], be = h - al;
    if (al > 0.0 && a * (x0 + al) + b * (y0 + al * (d0 + 0.5 * (db - d0))) >= target) {
        /* g0 + (a + b d0) t + b (db - d0)/(2 al) t^2 = 0, g0 <= 0 */
        const double g0 = a * x0 + b * y0 - target, k = (db - d0) / al; /* y'' */
        const double q1 = a + b * d0, q2 = 0.5 * b * k;
        const double t = -2.0 * g0 / (q1 + sqrt(q1 * q1 - 4.0 * q2 * g0));
        *dydx = d0 + k * t;
        *y = y0 + t * (d0 + 0.5 * k * t);
        return x0 + t;
    }
    if (!(be > 0.0)) {
        *y = y1;
        *dydx = d1;
        return x1;
    }
    /* g1 - (a + b d1) u + b (d1 - db)/(2 be) u^2 = 0 with u = x1 - x, g1 >= 0 */
    const double g1 = a * x1 + b * y1 - target, k = (d1 - db) / be; /* y'' */
    const double q1 = a + b * d1, q2 = 0.5 * b * k;
    const double u = 2.0 * g1 / (q1 + sqrt(q1 * q1 - 4.0 * q2 * g1));
    *dydx = d1 - k * u;
    *y = y1 - u * (d1 - 0.5 * k * u);
    return x1 - u;
}
