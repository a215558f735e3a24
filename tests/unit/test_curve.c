/* SPDX-License-Identifier: MIT */
/* kcsteer unit tests: Steffen curves (curve.h) against GSL's gsl_interp_steffen and by hand. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>

#include <kcsteer/curve.h>

#include "kcstest.h"

typedef struct table {
    const char *name;
    size_t n;
    double x[8];
    double y[8];
} table;

/*
 * The valve-like table is torsion-bar torque (N*m) against assist pressure (MPa); the
 * others exercise a flat run (slope 0 at its knots), uneven spacing, a decreasing
 * table and local extrema (slope 0 where the secants change sign).
 */
static const table tables[] = {
    {"valve", 7, {0, 1, 2, 3, 4, 5, 6}, {0, 0.05, 0.3, 1.0, 2.6, 5.4, 8.6}},
    {"flat", 6, {0, 1.3, 2.1, 3.7, 4.4, 6.0}, {0.2, 1.1, 1.1, 1.1, 2.9, 3.05}},
    {"uneven", 7, {-2.5, -2.3, 0.1, 0.35, 4.9, 5.0, 11.7}, {1.0, 1.4, 3.9, 4.05, 7.3, 7.31, 12.6}},
    {"decreasing", 5, {0, 0.7, 1.9, 2.2, 4.0}, {9.4, 8.8, 5.1, 4.95, 0.3}},
    {"wiggly", 6, {0, 1, 2, 3, 4, 5}, {0, 2.3, 1.1, 1.1, 3.7, -0.4}},
};
#define NTABLES (sizeof tables / sizeof tables[0])

static kcs_curve make_curve(const table *t)
{
    kcs_curve c;
    memset(&c, 0, sizeof c);
    c.n = t->n;
    memcpy(c.x, t->x, t->n * sizeof t->x[0]);
    memcpy(c.y, t->y, t->n * sizeof t->y[0]);
    kcs_curve_prepare(&c);
    return c;
}

/* Largest |y| and largest |secant| of a table: the scales of value and slope errors. */
static void scales(const table *t, double *yscale, double *sscale)
{
    *yscale = 0;
    *sscale = 0;
    for (size_t i = 0; i < t->n; i++)
        *yscale = fmax(*yscale, fabs(t->y[i]));
    for (size_t i = 0; i + 1 < t->n; i++)
        *sscale = fmax(*sscale, fabs((t->y[i + 1] - t->y[i]) / (t->x[i + 1] - t->x[i])));
}

/* Knots, interval midpoints and 997 uniform points: an odd count so no grid hits a knot. */
static void test_matches_gsl_steffen(void)
{
    for (size_t k = 0; k < NTABLES; k++) {
        const table *t = &tables[k];
        kcs_curve c = make_curve(t);
        gsl_interp *g = gsl_interp_alloc(gsl_interp_steffen, t->n);
        gsl_interp_accel *acc = gsl_interp_accel_alloc();
        CHECK(g != NULL && acc != NULL);
        if (!g || !acc) {
            gsl_interp_free(g);
            gsl_interp_accel_free(acc);
            continue;
        }
        CHECK(gsl_interp_init(g, t->x, t->y, t->n) == GSL_SUCCESS);
        double ys, ss;
        scales(t, &ys, &ss);
        const double x0 = t->x[0], x1 = t->x[t->n - 1];
        size_t bad = 0;
        const size_t m = 997;
        for (size_t j = 0; j < m + 2 * t->n; j++) {
            double x;
            if (j < m)
                x = x0 + (x1 - x0) * (double)j / (double)(m - 1);
            else if (j < m + t->n)
                x = t->x[j - m];
            else if (j - m - t->n + 1 < t->n)
                x = 0.5 * (t->x[j - m - t->n] + t->x[j - m - t->n + 1]);
            else
                continue;
            double want, dwant, dgot;
            int s1 = gsl_interp_eval_e(g, t->x, t->y, x, acc, &want);
            int s2 = gsl_interp_eval_deriv_e(g, t->x, t->y, x, acc, &dwant);
            CHECK(s1 == GSL_SUCCESS && s2 == GSL_SUCCESS);
            double got = kcs_curve_eval(&c, x, &dgot);
            /* 1e-12 relative; near a zero of y or y', relative to the table's scale. */
            double ey = 1e-12 * fabs(want) + 1e-14 * ys, ed = 1e-12 * fabs(dwant) + 1e-14 * ss;
            CHECK_ABS(got, want, ey);
            CHECK_ABS(dgot, dwant, ed);
            if ((fabs(got - want) > ey || fabs(dgot - dwant) > ed) && bad++ < 5)
                kcst_note("%s: x = %.17g: y %.17g vs gsl %.17g, y' %.17g vs gsl %.17g", t->name,
                          x, got, want, dgot, dwant);
        }
        gsl_interp_accel_free(acc);
        gsl_interp_free(g);
    }
}

/*
 * Hand values on the valve table (unit spacing). Steffen 1990 eq. 11 at x = 3:
 * s(2,3) = 0.7, s(3,4) = 1.6, p = (0.7 + 1.6)/2 = 1.15, y' = 2 min(0.7, 1.6, 0.575) = 1.15.
 * At x = 2: s = 0.25, 0.7, p = 0.475, y' = 2 min(0.25, 0.7, 0.2375) = 0.475.
 * At x = 1: s = 0.05, 0.25, p = 0.15, y' = 2 min(0.05, 0.25, 0.075) = 0.1.
 * Ends (GSL's rule, Steffen sec. 2.2 "simplest possibility"): the end secants 0.05 and 3.2.
 * Midpoint of [2, 3] from the cubic Hermite basis at t = 1/2:
 * y = (0.3 + 1.0)/2 + (0.475 - 1.15)/8 = 0.565625,
 * y' = 1.5 (1.0 - 0.3) - 0.25 (0.475 + 1.15) = 0.64375.
 */
static void test_valve_by_hand(void)
{
    kcs_curve c = make_curve(&tables[0]);
    double d;
    CHECK_REL(kcs_curve_eval(&c, 3.0, &d), 1.0, 1e-15);
    CHECK_REL(d, 1.15, 1e-14);
    CHECK_REL(kcs_curve_eval(&c, 2.0, &d), 0.3, 1e-15);
    CHECK_REL(d, 0.475, 1e-14);
    CHECK_REL(kcs_curve_eval(&c, 1.0, &d), 0.05, 1e-15);
    CHECK_REL(d, 0.1, 1e-14);
    CHECK_REL(c.slope[0], 0.05, 1e-14);
    CHECK_REL(c.slope[6], 3.2, 1e-14);
    CHECK_REL(kcs_curve_eval(&c, 2.5, &d), 0.565625, 1e-14);
    CHECK_REL(d, 0.64375, 1e-14);
    /* The end knots belong to the curve: their values are exact and their slopes one-sided. */
    CHECK(kcs_curve_eval(&c, 0.0, &d) == 0.0);
    CHECK_REL(d, 0.05, 1e-14);
    CHECK(kcs_curve_eval(&c, 6.0, &d) == 8.6);
    CHECK_REL(d, 3.2, 1e-14);
}

/* The flat run keeps slope 0 at its inner knots and stays exactly flat between them. */
static void test_flat_section(void)
{
    kcs_curve c = make_curve(&tables[1]);
    CHECK(c.slope[1] == 0.0 && c.slope[2] == 0.0 && c.slope[3] == 0.0);
    for (int j = 0; j <= 100; j++) {
        double x = 1.3 + (3.7 - 1.3) * j / 100.0, d;
        CHECK_ABS(kcs_curve_eval(&c, x, &d), 1.1, 1e-15);
        CHECK_ABS(d, 0.0, 1e-15);
    }
}

/* 10,000 samples over the range and a margin either side: monotone data, monotone curve. */
static void test_monotone(void)
{
    for (size_t k = 0; k < 4; k++) { /* all but "wiggly" */
        const table *t = &tables[k];
        kcs_curve c = make_curve(t);
        const double dir = t->y[t->n - 1] > t->y[0] ? 1.0 : -1.0;
        const double x0 = t->x[0], x1 = t->x[t->n - 1], pad = 0.1 * (x1 - x0);
        double prev = -dir * HUGE_VAL;
        size_t bad = 0;
        for (int j = 0; j < 10000; j++) {
            double x = x0 - pad + (x1 - x0 + 2 * pad) * j / 9999.0, d;
            double y = kcs_curve_eval(&c, x, &d);
            int ok = dir * (y - prev) >= 0.0 && dir * d >= 0.0;
            CHECK(ok);
            if (!ok && bad++ < 5)
                kcst_note("%s: x = %.17g: y %.17g after %.17g, y' %.17g", t->name, x, y, prev, d);
            prev = y;
        }
    }
}

/* Steffen's point: in every interval the curve stays between the two knot values. */
static void test_no_overshoot(void)
{
    for (size_t k = 0; k < NTABLES; k++) {
        const table *t = &tables[k];
        kcs_curve c = make_curve(t);
        for (size_t i = 0; i + 1 < t->n; i++) {
            double lo = fmin(t->y[i], t->y[i + 1]), hi = fmax(t->y[i], t->y[i + 1]);
            double slack = 1e-14 * fmax(fabs(lo), fabs(hi));
            for (int j = 0; j <= 400; j++) {
                double x = t->x[i] + (t->x[i + 1] - t->x[i]) * j / 400.0;
                double y = kcs_curve_eval(&c, x, NULL);
                CHECK(y >= lo - slack && y <= hi + slack);
                if (!(y >= lo - slack && y <= hi + slack))
                    kcst_note("%s: x = %.17g: y %.17g outside [%g, %g]", t->name, x, y, lo, hi);
            }
        }
    }
}

static void test_held_outside(void)
{
    for (size_t k = 0; k < NTABLES; k++) {
        const table *t = &tables[k];
        kcs_curve c = make_curve(t);
        const double x0 = t->x[0], x1 = t->x[t->n - 1];
        const double before[] = {nextafter(x0, -HUGE_VAL), x0 - 0.37, x0 - 1e6, -HUGE_VAL};
        const double after[] = {nextafter(x1, HUGE_VAL), x1 + 2.9, x1 + 1e6, HUGE_VAL};
        for (size_t j = 0; j < 4; j++) {
            double d = 99;
            CHECK(kcs_curve_eval(&c, before[j], &d) == t->y[0]);
            CHECK(d == 0.0);
            d = 99;
            CHECK(kcs_curve_eval(&c, after[j], &d) == t->y[t->n - 1]);
            CHECK(d == 0.0);
        }
    }
}

/* f(-x) = -f(x), f'(-x) = f'(x); the slope at 0 is the first knot slope, not 0. */
static void test_odd_extension(void)
{
    kcs_curve c = make_curve(&tables[0]);
    for (int j = 0; j <= 1000; j++) {
        double x = 7.5 * j / 1000.0, dp, dm;
        double yp = kcs_curve_eval_odd(&c, x, &dp), ym = kcs_curve_eval_odd(&c, -x, &dm);
        CHECK_ABS(ym, -yp, 0.0);
        CHECK_ABS(dm, dp, 0.0);
        double d;
        CHECK_ABS(yp, kcs_curve_eval(&c, x, &d), 0.0);
        CHECK_ABS(dp, d, 0.0);
    }
    double d0, dl, dr;
    CHECK(kcs_curve_eval_odd(&c, 0.0, &d0) == 0.0);
    CHECK_REL(d0, 0.05, 1e-14);
    /* C1 through 0: the slope just either side tends to the same limit. */
    kcs_curve_eval_odd(&c, -1e-9, &dl);
    kcs_curve_eval_odd(&c, 1e-9, &dr);
    CHECK_REL(dl, 0.05, 1e-6);
    CHECK_REL(dr, 0.05, 1e-6);
    CHECK(kcs_curve_eval_odd(&c, -9.0, &d0) == -8.6);
    CHECK(d0 == 0.0);
}

/* Two points: the straight line y = 1.3 - 0.8 (x - 0.4) through (0.4, 1.3), (2.9, -0.7). */
static void test_two_points(void)
{
    kcs_curve c;
    memset(&c, 0, sizeof c);
    c.n = 2;
    c.x[0] = 0.4;
    c.x[1] = 2.9;
    c.y[0] = 1.3;
    c.y[1] = -0.7;
    kcs_curve_prepare(&c);
    for (int j = 0; j <= 250; j++) {
        double x = 0.4 + 2.5 * j / 250.0, d;
        CHECK_ABS(kcs_curve_eval(&c, x, &d), 1.3 - 0.8 * (x - 0.4), 1e-14);
        CHECK_REL(d, -0.8, 1e-14);
    }
}

static const kcst_case cases[] = {
    {"value and slope match gsl_interp_steffen to 1e-12", test_matches_gsl_steffen},
    {"valve table: Steffen eq. 11 slopes and a midpoint by hand", test_valve_by_hand},
    {"a flat run stays flat", test_flat_section},
    {"monotone data gives a monotone curve (10,000 samples)", test_monotone},
    {"no overshoot beyond the knot values in any interval", test_no_overshoot},
    {"outside the table the end value is held with slope 0", test_held_outside},
    {"kcs_curve_eval_odd is odd with an even slope", test_odd_extension},
    {"a 2-point curve is the straight line", test_two_points},
    {NULL, NULL},
};

int main(void)
{
    gsl_set_error_handler_off();
    return kcst_run(cases);
}
