/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: Steffen monotone interpolation (M. Steffen, "A simple method for monotonic
 * interpolation in one dimension", A&A 239, 443-450, 1990, eq. 11 for interior
 * slopes). The end slopes are the end secants, as in GSL's gsl_interp_steffen,
 * which tests/unit/test_curve.c checks against.
 */
#include <math.h>

#include <kcsteer/curve.h>

static double sign(double v)
{
    return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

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
    double s = (c->y[lo + 1] - c->y[lo]) / h;
    double y0 = c->y[lo], d0 = c->slope[lo], d1 = c->slope[lo + 1];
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
