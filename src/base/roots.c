/* SPDX-License-Identifier: MIT */
/* kcsteer: the bracketed Newton root finder (base.h). */
#include <math.h>

#include "base.h"

int kcs_root__newton_bracketed(kcs_root *r, kcs_root_fdf fdf, void *params, double lo, double hi,
                               double x0, double epsabs, double epsrel, int max_iter)
{
    double x = x0, f = (double)NAN;
    int converged = 0;
    for (int i = 0; i < max_iter; i++) {
        double df;
        f = fdf(x, &df, params);
        if (fabs(f) <= epsabs) {
            converged = 1;
            break;
        }
        if (f > 0.0)
            hi = x;
        else
            lo = x;
        double xn = x - f / df;
        if (!(df > 0.0) || !(xn > lo && xn < hi))
            xn = 0.5 * (lo + hi);
        if (hi - lo <= epsrel * hi)
            break;
        x = xn;
    }
    *r = (kcs_root){x, f, lo, hi};
    return converged;
}
