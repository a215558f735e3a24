/* SPDX-License-Identifier: MIT */
/*
 * HS071 (Hock & Schittkowski no. 71, the Ipopt example), for the optimiser's unit test and
 * for bench-optimise's floor: the same problem through the same wrapper in both; with
 * box_nlp(), the box-bounded form it and the unit test's other problems start from.
 *
 * min x1 x4 (x1 + x2 + x3) + x3
 * s.t. x1 x2 x3 x4 >= 25,  x1^2 + x2^2 + x3^2 + x4^2 = 40,  1 <= x <= 5
 */
#ifndef KCSTEER_TEST_HS071_H
#define KCSTEER_TEST_HS071_H

#include <math.h>
#include <string.h>

#include <kcsteer/optim.h>

/* An n-variable problem in the box [lb, ub] from x0, objective f (gradient g, or NULL for
 * finite differences), no constraints. */
static inline kcs_optim_nlp box_nlp(size_t n, const double *lb, const double *ub, const double *x0,
                                    int (*f)(const double *, double *, void *),
                                    int (*g)(const double *, double *, void *))
{
    return (kcs_optim_nlp){.n = n, .x_lower = lb, .x_upper = ub, .x_start = x0,
                           .cb = {.f = f, .grad_f = g}};
}

static const double hs_lb[4] = {1, 1, 1, 1}, hs_ub[4] = {5, 5, 5, 5};
static const double hs_x0[4] = {1, 5, 5, 1};
static const double hs_gl[2] = {25, 40}, hs_gu[2] = {HUGE_VAL, 40};

static inline int hs_f(const double *x, double *obj, void *payload)
{
    (void)payload;
    *obj = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
    return KCS_OK;
}

static inline int hs_g(const double *x, double *g, void *payload)
{
    (void)payload;
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
    return KCS_OK;
}

static inline int hs_grad(const double *x, double *d, void *payload)
{
    (void)payload;
    d[0] = x[3] * (2 * x[0] + x[1] + x[2]);
    d[1] = x[0] * x[3];
    d[2] = x[0] * x[3] + 1;
    d[3] = x[0] * (x[0] + x[1] + x[2]);
    return KCS_OK;
}

static inline int hs_jac(const double *x, double *j, void *payload)
{
    (void)payload;
    j[0] = x[1] * x[2] * x[3];
    j[1] = x[0] * x[2] * x[3];
    j[2] = x[0] * x[1] * x[3];
    j[3] = x[0] * x[1] * x[2];
    for (int i = 0; i < 4; i++)
        j[4 + i] = 2 * x[i];
    return KCS_OK;
}

/* The problem from x0; with @p exact the analytic gradient and Jacobian, else the
 * wrapper's finite differences. */
static inline kcs_optim_nlp hs071(int exact)
{
    kcs_optim_nlp p = box_nlp(4, hs_lb, hs_ub, hs_x0, hs_f, exact ? hs_grad : NULL);
    p.m = 2;
    p.g_lower = hs_gl;
    p.g_upper = hs_gu;
    p.cb.g = hs_g;
    if (exact)
        p.cb.jac_g = hs_jac;
    return p;
}

#endif /* KCSTEER_TEST_HS071_H */
