/* SPDX-License-Identifier: MIT */
/* kcsteer unit tests: Steffen curves (curve.h) against GSL's gsl_interp_steffen and by hand. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>

#include <kcsteer/curve.h>

#include "base.h"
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

static kcs_curve make_odd(const double *x, const double *y, size_t n)
{
    kcs_curve c;
    memset(&c, 0, sizeof c);
    c.n = n;
    memcpy(c.x, x, n * sizeof x[0]);
    memcpy(c.y, y, n * sizeof y[0]);
    kcs_curve_prepare_odd(&c);
    return c;
}

/* Convex valve-like tables: the sedan's, uneven spacing, and a steep near-relief rise. */
static const table convex[] = {
    {"valve", 7, {0, 1, 2, 3, 4, 5, 6}, {0, 0.05, 0.3, 1.0, 2.6, 5.4, 8.6}},
    {"uneven", 6, {0, 0.4, 1.9, 2.3, 4.8, 5.1}, {0, 0.01, 0.2, 0.35, 2.4, 3.1}},
    {"steep", 5, {0, 1, 2, 3, 4}, {0, 0.001, 0.1, 1.5, 9.0}},
};

/*
 * Valve table by hand. Steffen's interior slopes (test_valve_by_hand): 0.1 at 1, 0.475 at 2,
 * 1.15 at 3; at 4: s 1.6, 2.8, p 2.2, 2 min(1.6, 2.8, 1.1) = 2.2; at 5: s 2.8, 3.2, p 3.0,
 * 2 min(2.8, 3.2, 1.5) = 3.0. Ends (3 s - d)/2: centre (0.15 - 0.1)/2 = 0.025 (the old end
 * secant 0.05 made the slope dip to 0.033 at 0.33), far end (9.6 - 3.0)/2 = 3.3.
 * First interval: inner knot at 1/3, slope 0.025 up to it, then linear to 0.1 at 1:
 * y(1/3) = 0.025/3, y'(2/3) = 0.025 + 0.075 (1/3)/(2/3) = 0.0625,
 * y(2/3) = 0.025/3 + (0.025 + 0.0625)/2 (1/3) = 0.0229166...
 * Interval [2, 3]: s 0.7 between d0 0.475 and d1 1.15, |d1 - s| = 0.45 >= |d0 - s| = 0.225:
 * inner knot at 1 - (1/2)(0.225/0.675) = 5/6, db = 1.4 - (5/6 0.475 + 1/6 1.15) = 0.8125;
 * y(2.5) = 0.3 + 0.5 (0.475 + (0.8125 - 0.475)(0.5/(5/6))/2) = 0.3 + 0.5 x 0.57625 = 0.588125.
 */
static void test_odd_valve_by_hand(void)
{
    kcs_curve c = make_odd(convex[0].x, convex[0].y, 7);
    const double want[7] = {0.025, 0.1, 0.475, 1.15, 2.2, 3.0, 3.3};
    for (size_t i = 0; i < 7; i++) {
        double d;
        CHECK_REL(c.slope[i], want[i], 1e-14);
        CHECK_ABS(kcs_curve_eval(&c, c.x[i], &d), c.y[i], 1e-15);
        CHECK_REL(d, want[i], 1e-13);
    }
    double d;
    CHECK_REL(kcs_curve_eval(&c, 1.0 / 3.0, &d), 0.025 / 3.0, 1e-13);
    CHECK_REL(d, 0.025, 1e-13);
    CHECK_REL(kcs_curve_eval(&c, 0.2, &d), 0.005, 1e-13); /* straight: 0.025 x */
    CHECK_REL(d, 0.025, 1e-13);
    CHECK_REL(kcs_curve_eval(&c, 2.0 / 3.0, &d), 0.025 / 3.0 + 0.0875 / 6.0, 1e-13);
    CHECK_REL(d, 0.0625, 1e-13);
    CHECK_REL(kcs_curve_eval(&c, 2.5, &d), 0.588125, 1e-13);
    CHECK_REL(kcs_curve_eval(&c, 2.0 + 5.0 / 6.0, &d), 0.3 + (5.0 / 6.0) * (0.475 + 0.8125) / 2.0, 1e-13);
    CHECK_REL(d, 0.8125, 1e-12);
    /* The old centre: the end secant 0.05 is more than convexity allows. */
    CHECK(c.slope[0] < 0.05);
}

/* Convex data: the slope never falls on [0, x_last] (dense sampling), and it is >= 0. */
static void test_odd_convex_slope_monotone(void)
{
    for (size_t k = 0; k < sizeof convex / sizeof convex[0]; k++) {
        const table *t = &convex[k];
        kcs_curve c = make_odd(t->x, t->y, t->n);
        const double xe = t->x[t->n - 1];
        double prev = -HUGE_VAL;
        size_t bad = 0;
        const int m = 20001;
        for (int j = 0; j < m; j++) {
            double x = xe * j / (double)(m - 1), d;
            kcs_curve_eval_odd(&c, x, &d);
            double slack = 1e-13 * fabs(d);
            int ok = d >= prev - slack && d >= 0.0;
            CHECK(ok);
            if (!ok && bad++ < 5)
                kcst_note("%s: x = %.17g: slope %.17g after %.17g", t->name, x, d, prev);
            prev = d;
        }
        /* And the old interpolant does dip there: the test would catch it. */
        if (k == 0) {
            kcs_curve old = make_curve(t);
            double d0, d1;
            kcs_curve_eval_odd(&old, 0.0, &d0);
            kcs_curve_eval_odd(&old, 1.0 / 3.0, &d1);
            CHECK(d1 < d0);
        }
    }
}

/* Odd, through the knots, C1 (left and right slopes agree at every knot and inner knot,
 * and the returned slope matches a central difference), monotone values. */
static void test_odd_shape(void)
{
    for (size_t k = 0; k < sizeof convex / sizeof convex[0]; k++) {
        const table *t = &convex[k];
        kcs_curve c = make_odd(t->x, t->y, t->n);
        const double xe = t->x[t->n - 1];
        double ys, ss;
        scales(t, &ys, &ss);
        for (size_t i = 0; i < t->n; i++) {
            double d;
            CHECK_ABS(kcs_curve_eval_odd(&c, t->x[i], &d), t->y[i], 1e-15 * ys);
            CHECK_ABS(kcs_curve_eval_odd(&c, -t->x[i], NULL), -t->y[i], 1e-15 * ys);
            if (i + 1 < t->n && i > 0) {
                double dl, dr, e = 1e-9 * (t->x[i + 1] - t->x[i - 1]);
                kcs_curve_eval(&c, t->x[i] - e, &dl);
                kcs_curve_eval(&c, t->x[i] + e, &dr);
                CHECK_ABS(dl, dr, 1e-6 * ss);
            }
        }
        double prev = -HUGE_VAL;
        for (int j = -4000; j <= 4000; j++) {
            double x = xe * j / 4000.0, dp, dm;
            double yp = kcs_curve_eval_odd(&c, x, &dp), ym = kcs_curve_eval_odd(&c, -x, &dm);
            CHECK(ym == -yp);
            CHECK(dm == dp);
            CHECK(yp >= prev);
            prev = yp;
            /* C1 everywhere, inner knots included: a central difference over +-1e-7 of the
             * range agrees with the slope to the second-derivative jump times 1e-7. */
            double e = 1e-7 * xe;
            if (fabs(x) + e < xe) {
                double fd = (kcs_curve_eval_odd(&c, x + e, NULL) - kcs_curve_eval_odd(&c, x - e, NULL)) / (2 * e);
                CHECK_ABS(fd, dp, 1e-5 * ss);
            }
        }
    }
}

/* Monotone non-convex tables stay monotone within each interval (no overshoot). */
static void test_odd_monotone_general(void)
{
    static const table t[] = {
        {"flat", 5, {0, 1.3, 2.1, 3.7, 4.4}, {0, 1.1, 1.1, 1.1, 2.9}},
        {"concave", 5, {0, 1, 2, 3, 4}, {0, 3.0, 4.5, 5.2, 5.4}},
        {"s-shape", 6, {0, 1, 2, 3, 4, 5}, {0, 0.1, 2.0, 2.2, 5.0, 5.1}},
    };
    for (size_t k = 0; k < sizeof t / sizeof t[0]; k++) {
        kcs_curve c = make_odd(t[k].x, t[k].y, t[k].n);
        for (size_t i = 0; i + 1 < t[k].n; i++) {
            double prev = t[k].y[i];
            for (int j = 0; j <= 400; j++) {
                double x = t[k].x[i] + (t[k].x[i + 1] - t[k].x[i]) * j / 400.0, d;
                double y = kcs_curve_eval_odd(&c, x, &d);
                int ok = y >= prev - 1e-15 && y <= t[k].y[i + 1] + 1e-15 && d >= 0.0;
                CHECK(ok);
                if (!ok)
                    kcst_note("%s: x = %.17g: y %.17g after %.17g, y' %.17g", t[k].name, x, y, prev, d);
                prev = y;
            }
        }
    }
    /* Concave data: the slope never rises (the mirror of the convex case). */
    kcs_curve c = make_odd(t[1].x, t[1].y, t[1].n);
    double prev = HUGE_VAL;
    for (int j = 0; j <= 8000; j++) {
        double d;
        kcs_curve_eval_odd(&c, 4.0 * j / 8000.0, &d);
        CHECK(d <= prev * (1 + 1e-13));
        prev = d;
    }
    /* Two points: the straight line. */
    const double x2[2] = {0, 2}, y2[2] = {0, 3};
    kcs_curve l = make_odd(x2, y2, 2);
    for (int j = -50; j <= 50; j++) {
        double x = 2.0 * j / 50.0, d;
        CHECK_ABS(kcs_curve_eval_odd(&l, x, &d), 1.5 * x, 1e-15);
        CHECK_REL(d, 1.5, 1e-15);
    }
}

/*
 * kcs_curve__solve_affine(): a x + b y(x) = target on the odd valve table. By hand
 * (test_odd_valve_by_hand): straight on [0, 1/3] with slope 0.025, so there
 * x = target/(a + 0.025 b); y(2/3) = 0.025/3 + 0.0875/6 with slope 0.0625, y(2.5) =
 * 0.588125 (interval [2, 3], second piece); beyond the last knot y = 8.6 held (slope 0).
 * Then every root of a dense set of targets against kcs_curve_eval(), an independent
 * evaluation: the residual to rounding, y and its slope as eval gives them.
 */
static void test_solve_affine(void)
{
    kcs_curve c = make_odd(convex[0].x, convex[0].y, 7);
    const double a = 2.0, b = 3.0;
    double y, d, x = kcs_curve__solve_affine(&c, a, b, 0.5, &y, &d);
    CHECK_REL(x, 0.5 / (a + 0.025 * b), 1e-14);
    CHECK_REL(y, 0.025 * x, 1e-14);
    CHECK_REL(d, 0.025, 1e-14);
    const double y23 = 0.025 / 3.0 + 0.0875 / 6.0;
    CHECK_REL(kcs_curve__solve_affine(&c, a, b, a * 2.0 / 3.0 + b * y23, &y, &d), 2.0 / 3.0, 1e-14);
    CHECK_REL(y, y23, 1e-14);
    CHECK_REL(d, 0.0625, 1e-13);
    CHECK_REL(kcs_curve__solve_affine(&c, a, b, a * 2.5 + b * 0.588125, &y, &d), 2.5, 1e-14);
    CHECK_REL(y, 0.588125, 1e-14);
    CHECK_REL(kcs_curve__solve_affine(&c, a, b, a * 7.0 + b * 8.6, &y, &d), 7.0, 1e-14);
    CHECK(y == 8.6 && d == 0.0);
    CHECK(kcs_curve__solve_affine(&c, a, b, 0.0, &y, &d) == 0.0 && y == 0.0);
    for (size_t k = 0; k < sizeof convex / sizeof convex[0]; k++) {
        const table *t = &convex[k];
        kcs_curve ck = make_odd(t->x, t->y, t->n);
        const double top = a * t->x[t->n - 1] + b * t->y[t->n - 1];
        for (int j = 1; j <= 2000; j++) {
            const double target = 1.1 * top * j / 2000.0;
            x = kcs_curve__solve_affine(&ck, a, b, target, &y, &d);
            double de, ye = kcs_curve_eval(&ck, x, &de);
            CHECK_ABS(a * x + b * ye, target, 1e-14 * top);
            CHECK_ABS(y, ye, 1e-14 * t->y[t->n - 1]);
            CHECK_ABS(d, de, 1e-12 * ck.slope[t->n - 1]);
        }
    }
    /* A Steffen cubic (kcs_curve_prepare) is not its curve: NaN, the caller's Newton. */
    kcs_curve cubic = make_curve(&tables[0]);
    CHECK(isnan(kcs_curve__solve_affine(&cubic, a, b, 0.5, &y, &d)) && isnan(y) && isnan(d));
}

/*
 * The inner knots stored by kcs_curve_prepare_odd() follow the table: a shape-1 curve
 * whose y is changed and prepared again (kcs_curve_prepare() keeps the shape) is still
 * continuous on every interval (the two quadratic pieces meet: with the old inner knots
 * they would not) and passes through every knot.
 */
static void test_inner_knots_follow(void)
{
    kcs_curve c = make_odd(convex[0].x, convex[0].y, 7);
    for (size_t i = 0; i < 7; i++)
        c.y[i] = convex[2].y[i < 5 ? i : 4] * (1.0 + 0.3 * (double)i);
    kcs_curve_prepare(&c);
    CHECK(c.shape == 1);
    for (size_t i = 0; i + 1 < c.n; i++) {
        CHECK_ABS(kcs_curve_eval(&c, c.x[i], NULL), c.y[i], 1e-13 * fabs(c.y[6]));
        const double h = c.x[i + 1] - c.x[i];
        double worst = 0.0;
        for (int j = 1; j < 400; j++) {
            const double x = c.x[i] + h * j / 400.0, e = 1e-9 * h;
            worst = fmax(worst, fabs(kcs_curve_eval(&c, x + e, NULL) - kcs_curve_eval(&c, x - e, NULL)));
        }
        CHECK(worst < 1e-7 * fabs(c.y[6]));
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
    {"odd valve curve: knot slopes, inner knots and values by hand", test_odd_valve_by_hand},
    {"odd curve of convex data: slope monotone on [0, x_last]", test_odd_convex_slope_monotone},
    {"odd curve: odd, through the knots, C1, monotone", test_odd_shape},
    {"odd curve: monotone and concave data keep their shape; 2 points a line", test_odd_monotone_general},
    {"the stored inner knots follow the table when it is prepared again", test_inner_knots_follow},
    {"a x + b y(x) = target in closed form: by hand and against kcs_curve_eval", test_solve_affine},
    {NULL, NULL},
};

int main(void)
{
    gsl_set_error_handler_off();
    return kcst_run(cases);
}
