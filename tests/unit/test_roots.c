/* SPDX-License-Identifier: MIT */
/* kcsteer unit tests: the bracketed Newton root finder (src/base/base.h) against closed forms
 * and gsl_root_fsolver_brent. */
#include <math.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include "base.h"
#include "kcstest.h"

static int calls;

static double cube(double x, double *df, void *params)
{
    (void)params;
    calls++;
    *df = 3.0 * x * x;
    return x * x * x - 2.0;
}

/* atan(x - 1): Newton from far away overshoots out of any bracket; bisection must catch it. */
static double arctan(double x, double *df, void *params)
{
    (void)params;
    calls++;
    *df = 1.0 / (1.0 + (x - 1.0) * (x - 1.0));
    return atan(x - 1.0);
}

static double arctan_f(double x, void *params)
{
    double df;
    return arctan(x, &df, params);
}

static double nan_above(double x, double *df, void *params)
{
    (void)params;
    *df = 1.0;
    return x > 0.5 ? (double)NAN : x - 0.25;
}

static void test_cube_root(void)
{
    kcs_root r;
    calls = 0;
    CHECK(kcs_root__newton_bracketed(&r, cube, NULL, 0.0, 2.0, 2.0, 1e-14, 0.0, 100) == 1);
    CHECK_REL(r.x, cbrt(2.0), 1e-14);
    CHECK(fabs(r.f) <= 1e-14);
    /* Newton from 2 converges quadratically: far fewer than the 50 a bisection needs */
    CHECK(calls < 12);
}

static void test_overshoot_bisects(void)
{
    kcs_root r;
    /* From x0 = 9: the Newton step goes to 9 - atan(8)(1 + 64) < -80, out of [-10, 10]. */
    CHECK(kcs_root__newton_bracketed(&r, arctan, NULL, -10.0, 10.0, 9.0, 1e-15, 0.0, 200) == 1);
    CHECK_ABS(r.x, 1.0, 1e-14);
    CHECK(r.lo <= r.x && r.x <= r.hi);
    /* the same root by GSL's Brent on the same bracket */
    gsl_function fn = {arctan_f, NULL};
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    gsl_root_fsolver_set(s, &fn, -10.0, 10.0);
    int status = GSL_CONTINUE;
    for (int i = 0; i < 200 && status == GSL_CONTINUE; i++) {
        gsl_root_fsolver_iterate(s);
        status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s),
                                        1e-15, 0.0);
    }
    CHECK(status == GSL_SUCCESS);
    CHECK_ABS(r.x, gsl_root_fsolver_root(s), 1e-14);
    gsl_root_fsolver_free(s);
}

static void test_limits(void)
{
    kcs_root r;
    /* 3 evaluations: not converged, and x is the 4th iterate, inside the bracket */
    calls = 0;
    CHECK(kcs_root__newton_bracketed(&r, arctan, NULL, -10.0, 10.0, 9.0, 1e-15, 0.0, 3) == 0);
    CHECK(calls == 3);
    CHECK(r.lo <= r.x && r.x <= r.hi && r.hi - r.lo < 20.0);
    /* a bracket of relative width 1e-3 stops the search at once (x0 is then the point) */
    CHECK(kcs_root__newton_bracketed(&r, cube, NULL, 1.0, 2.0, 1.5, 0.0, 1.0, 100) == 0);
    CHECK(r.x == 1.5 && r.hi == 1.5);
    /* NaN above 0.5 moves the lower end as if f < 0 there: no root found, the bracket
     * collapses towards the upper end, f is NaN */
    CHECK(kcs_root__newton_bracketed(&r, nan_above, NULL, 0.0, 1.0, 0.9, 0.0, 1e-12, 200) == 0);
    CHECK(isnan(r.f));
}

static const kcst_case cases[] = {
    {"x^3 = 2 from the bracket's end: cbrt(2), quadratically", test_cube_root},
    {"atan(x - 1): a step out of the bracket bisects; the root Brent finds", test_overshoot_bisects},
    {"iteration limit, bracket width and NaN stop it with 0", test_limits},
    {NULL, NULL},
};

int main(void)
{
    gsl_set_error_handler_off();
    return kcst_run(cases);
}
