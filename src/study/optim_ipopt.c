/* SPDX-License-Identifier: MIT */
/* kcsteer: the Ipopt 3.11 backend of the generic NLP layer (include/kcsteer/optim.h). */

/*
 * This is the only translation unit that includes IpStdCInterface.h. That header
 * puts Number, Index, Bool, TRUE/FALSE and the unprefixed status names into the
 * global namespace.
 *
 * Variable mapping. Ipopt works on y. With caller scales (x_scale),
 *     x = o + w y,  w = x_scale,  y bounds (l - o)/w, (u - o)/w
 * with the offset o = l when l is finite and the start x0 lies within 1e3 w of it,
 * else o = x0. So y is of order one near the start however large or small the bounds
 * are; a y bound beyond Ipopt's infinity is dropped, and the clamp below keeps the x
 * bound. Otherwise (scale_bounds), for a variable with two finite, distinct bounds,
 *     x = l + w y,  w = u - l,  y in [0, 1]
 * and otherwise x = y (w = 0 below means "identity"). So
 *     df/dy_i = w_i df/dx_i,   dg_j/dy_i = w_i dg_j/dx_i,   z(x)_i = z(y)_i / w_i
 * and constraint multipliers are unchanged. The evaluation point is clamped into
 * [l, u] because Ipopt relaxes bounds by bound_relax_factor (1e-8). Callbacks
 * therefore never see an x outside the bounds.
 *
 * Finite differences are taken in x, with the step and the stencils documented at
 * kcs_optim_nlp. The one-sided stencil on points 0, d1, d2 (signed, d2 ~ 2 d1) is
 * the derivative of the quadratic interpolant at 0:
 *     c0 = -(d1 + d2)/(d1 d2),  c1 = d2/(d1 (d2 - d1)),  c2 = -d1/(d2 (d2 - d1))
 * which reduces to (-3, 4, -1)/(2h) for d = (h, 2h). Steps are rounded to
 * representable offsets ((x + h) - x) before being divided by.
 *
 * Ipopt 3.11 has no statistics getter, so iterations and the history come from the
 * intermediate callback. It is called for iteration 0, 1, ... N. A restoration
 * phase starts with a second call for the iteration number it interrupts.
 */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <IpStdCInterface.h>

#include <kcsteer/optim.h>

#include "../base/base.h"
#include "optim_priv.h"

/* Ipopt's default nlp_lower_bound_inf / nlp_upper_bound_inf. */
static const double ipopt_inf = 1e19;

static const kcs_srcloc nowhere;

/* With x_scale, y = 0 is the lower bound when the start is within this many scales of
 * it (with x_scale = u - l, the same y as scale_bounds), else the start itself. */
static const double scale_offset_max = 1e3;

typedef struct ctx {
    const kcs_optim_nlp *nlp;
    size_t n, m;
    double *lb, *ub;   /* [n] bounds in x, +/-HUGE_VAL for none */
    double *w;         /* [n] y -> x scale, 0 = identity */
    double *off;       /* [n] the x of y = 0 (with w > 0) */
    double *typ;       /* [n] typical magnitudes */
    double *x;         /* [n] evaluation point in x */
    double *xp;        /* [n] perturbed point */
    double *gbuf;      /* [m] constraint values at a perturbed point */
    double *g0;        /* [m] constraint values at x (one-sided stencils) */
    double *fdcol;     /* [m] one Jacobian column */
    int progress;
    const kcs_messenger *message;
    const volatile sig_atomic_t *stop;
    /* first failure of a callback (or of the wrapper inside a callback) */
    int failed;
    kcs_error first;
    size_t eval_failures, f_evals, g_evals;
    /* iteration history */
    kcs_optim_iter *hist;
    size_t hist_len, hist_cap;
    int last_iter;
} ctx;

static int set_num(IpoptProblem p, const char *kw, double v)
{
    char k[64];
    snprintf(k, sizeof k, "%s", kw);
    return AddIpoptNumOption(p, k, v);
}

static int set_int(IpoptProblem p, const char *kw, int v)
{
    char k[64];
    snprintf(k, sizeof k, "%s", kw);
    return AddIpoptIntOption(p, k, v);
}

static int set_str(IpoptProblem p, const char *kw, const char *v)
{
    char k[64], s[PATH_MAX];
    snprintf(k, sizeof k, "%s", kw);
    snprintf(s, sizeof s, "%s", v);
    return AddIpoptStrOption(p, k, s);
}

static const char *status_name(int s)
{
    switch (s) {
    case Solve_Succeeded: return "Solve_Succeeded";
    case Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Diverging_Iterates: return "Diverging_Iterates";
    case User_Requested_Stop: return "User_Requested_Stop";
    case Feasible_Point_Found: return "Feasible_Point_Found";
    case Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Restoration_Failed: return "Restoration_Failed";
    case Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Invalid_Option: return "Invalid_Option";
    case Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Unrecoverable_Exception: return "Unrecoverable_Exception";
    case NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Insufficient_Memory: return "Insufficient_Memory";
    case Internal_Error: return "Internal_Error";
    case KCS_OPTIM_BACKEND_NONE: return "not run";
    default: return "unknown Ipopt status";
    }
}

static const char *status_message(int s)
{
    switch (s) {
    case Solve_Succeeded: return "optimal point found within the tolerance";
    case Solved_To_Acceptable_Level:
        return "converged only to Ipopt's looser acceptable tolerance";
    case Infeasible_Problem_Detected:
        return "the constraints are locally infeasible: Ipopt converged to a point that "
               "minimises the constraint violation";
    case Search_Direction_Becomes_Too_Small:
        return "the search direction became too small to make progress";
    case Diverging_Iterates: return "the iterates diverged (the problem may be unbounded)";
    case User_Requested_Stop: return "the solve was stopped from the intermediate callback";
    case Feasible_Point_Found: return "a feasible point was found; optimality was not reached";
    case Maximum_Iterations_Exceeded: return "the iteration limit was reached before convergence";
    case Restoration_Failed: return "the feasibility restoration phase failed";
    case Error_In_Step_Computation:
        return "the step computation failed (singular or badly conditioned system)";
    case Maximum_CpuTime_Exceeded: return "the CPU-time limit was reached";
    case Not_Enough_Degrees_Of_Freedom: return "more equality constraints than free variables";
    case Invalid_Problem_Definition: return "Ipopt rejected the problem definition";
    case Invalid_Option: return "Ipopt rejected an option";
    case Invalid_Number_Detected:
        return "a function value or derivative was not a finite number";
    case Unrecoverable_Exception:
    case NonIpopt_Exception_Thrown: return "Ipopt stopped on an unrecoverable exception";
    case Insufficient_Memory: return "Ipopt ran out of memory";
    case Internal_Error: return "Ipopt internal error";
    case KCS_OPTIM_BACKEND_NONE: return "the solver was not run";
    default: return "unknown Ipopt status";
    }
}

/* Ipopt's ApplicationReturnStatus mapped onto kcs_status (kcsteer/error.h). */
static int map_status(int s)
{
    switch (s) {
    case Solve_Succeeded:
    case Solved_To_Acceptable_Level: return KCS_OK;
    case Infeasible_Problem_Detected: return KCS_EINFEASIBLE;
    case Maximum_Iterations_Exceeded:
    case Maximum_CpuTime_Exceeded:
    case Search_Direction_Becomes_Too_Small:
    case Restoration_Failed: return KCS_ENOCONVERGE;
    case Invalid_Number_Detected: return KCS_ENUMERIC;
    case Insufficient_Memory: return KCS_ENOMEM;
    case Invalid_Option:
    case Invalid_Problem_Definition: return KCS_EINVAL;
    default: return KCS_ERROR;
    }
}

static int is_finite_bound(double b)
{
    return isfinite(b) && fabs(b) < ipopt_inf;
}

/* Record the first failure; later ones are only counted. */
static void fail(ctx *c, int code, const char *what, const double *x, const char *fmt, ...)
    KCS_PRINTF(5, 6);

static void fail(ctx *c, int code, const char *what, const double *x, const char *fmt, ...)
{
    c->eval_failures++;
    if (c->failed)
        return;
    c->failed = 1;
    char detail[160];
    KCS_FORMAT_ARGS(detail, sizeof detail, fmt);
    kcs_error_set(&c->first, code, nowhere, "%s %s", what, detail);
    if (x) {
        char at[160];
        size_t len = 0;
        at[0] = '\0';
        for (size_t i = 0; i < c->n && len + 1 < sizeof at; i++) {
            int k = snprintf(at + len, sizeof at - len, "%s%.9g", i ? ", " : "", x[i]);
            if (k < 0)
                break;
            len += (size_t)k;
        }
        if (len >= sizeof at - 1 && sizeof at > 4)
            memcpy(at + sizeof at - 4, "...", 4);
        kcs_error_note(&c->first, nowhere, "at x = (%s)", at);
    }
}

/* 1 when a user callback returned KCS_OK; else its failure recorded as @p what's, and 0. */
static int callback_ok(ctx *c, int rc, const char *what, const double *x)
{
    if (rc == KCS_OK)
        return 1;
    fail(c, rc < 0 ? rc : KCS_ERROR, what, x, "failed with status %d (%s)", rc, kcs_strerror(rc));
    return 0;
}

static int call_f(ctx *c, const double *x, double *obj)
{
    c->f_evals++;
    if (!callback_ok(c, c->nlp->cb.f(x, obj, c->nlp->payload), "objective callback", x))
        return 0;
    if (!isfinite(*obj)) {
        fail(c, KCS_ENUMERIC, "objective callback", x, "returned a non-finite value (%g)", *obj);
        return 0;
    }
    return 1;
}

static int call_g(ctx *c, const double *x, double *gx)
{
    c->g_evals++;
    if (!callback_ok(c, c->nlp->cb.g(x, gx, c->nlp->payload), "constraint callback", x))
        return 0;
    for (size_t j = 0; j < c->m; j++)
        if (!isfinite(gx[j])) {
            fail(c, KCS_ENUMERIC, "constraint callback", x,
                 "returned a non-finite value g[%zu] = %g", j, gx[j]);
            return 0;
        }
    return 1;
}

/* y (Ipopt) -> x (caller), clamped into the bounds. */
static void to_x(const ctx *c, const double *y, double *x)
{
    for (size_t i = 0; i < c->n; i++) {
        double v = c->w[i] > 0 ? c->off[i] + c->w[i] * y[i] : y[i];
        if (v < c->lb[i])
            v = c->lb[i];
        if (v > c->ub[i])
            v = c->ub[i];
        x[i] = v;
    }
}

/* Column i of the derivative of F = f (m == 0 rows: out[0]) or g (out[0..m-1]) with one
 * stencil; 0 when an evaluation failed. f0 / g0 at x are computed once, on demand. */
static int fd_column(ctx *c, size_t i, const stencil *s, int is_g, double *f0, int *have0,
                     double *out)
{
    const size_t rows = is_g ? c->m : 1;
    for (size_t j = 0; j < rows; j++)
        out[j] = 0.0;
    if (s->c0 != 0.0) {
        if (!*have0 && !(is_g ? call_g(c, c->x, c->g0) : call_f(c, c->x, f0)))
            return 0;
        *have0 = 1;
        for (size_t j = 0; j < rows; j++)
            out[j] = s->c0 * (is_g ? c->g0[j] : *f0);
    }
    int ok = 1;
    for (int k = 0; k < s->k && ok; k++) {
        double fk = 0.0;
        c->xp[i] = c->x[i] + s->d[k];
        ok = is_g ? call_g(c, c->xp, c->gbuf) : call_f(c, c->xp, &fk);
        for (size_t j = 0; ok && j < rows; j++)
            out[j] += s->c[k] * (is_g ? c->gbuf[j] : fk);
    }
    c->xp[i] = c->x[i];
    return ok;
}

/*
 * Finite-difference gradient (is_g 0, out[n]) or dense Jacobian (is_g 1, out[m*n]). When
 * a perturbed point cannot be evaluated (a metric that stops existing just past x), the
 * column is retried one-sided on each side in turn: x itself was evaluated, so one side
 * usually is. The failures are still counted and the first is kept.
 */
static int fd_derivative(ctx *c, int is_g, double *out)
{
    double f0 = 0.0, col[1];
    int have0 = 0;
    double *buf = is_g ? c->fdcol : col;
    memcpy(c->xp, c->x, c->n * sizeof *c->xp);
    for (size_t i = 0; i < c->n; i++) {
        stencil s;
        kcs_optim__stencil(&s, c->x[i], c->lb[i], c->ub[i], c->typ[i], 0);
        int ok = fd_column(c, i, &s, is_g, &f0, &have0, buf);
        for (int side = 1; !ok && side >= -1; side -= 2) {
            stencil t;
            kcs_optim__stencil(&t, c->x[i], c->lb[i], c->ub[i], c->typ[i], side);
            if (t.k && !(s.c0 != 0.0 && t.d[0] == s.d[0]))
                ok = fd_column(c, i, &t, is_g, &f0, &have0, buf);
        }
        if (!ok)
            return 0;
        if (is_g)
            for (size_t j = 0; j < c->m; j++)
                out[j * c->n + i] = buf[j];
        else
            out[i] = buf[0];
    }
    return 1;
}

static Bool eval_f(Index n, Number *y, Bool new_x, Number *obj, UserDataPtr ud)
{
    ctx *c = ud;
    (void)n;
    (void)new_x;
    to_x(c, y, c->x);
    return call_f(c, c->x, obj) ? TRUE : FALSE;
}

static Bool eval_g(Index n, Number *y, Bool new_x, Index m, Number *g, UserDataPtr ud)
{
    ctx *c = ud;
    (void)n;
    (void)new_x;
    (void)m;
    if (c->m == 0)
        return TRUE; /* cb.g may be NULL */
    to_x(c, y, c->x);
    return call_g(c, c->x, g) ? TRUE : FALSE;
}

/* The gradient (the Jacobian when @p is_g) at @p y: the caller's callback when it gives
 * one, else finite differences; then each entry checked finite and weighted like its
 * variable. */
static Bool derivative(ctx *c, const Number *y, int is_g, Number *out)
{
    to_x(c, y, c->x);
    int (*cb)(const double *, double *, void *) = is_g ? c->nlp->cb.jac_g : c->nlp->cb.grad_f;
    if (cb) {
        int rc = cb(c->x, out, c->nlp->payload);
        if (!callback_ok(c, rc, is_g ? "Jacobian callback" : "gradient callback", c->x))
            return FALSE;
    } else if (!fd_derivative(c, is_g, out)) {
        return FALSE;
    }
    const size_t rows = is_g ? c->m : 1;
    for (size_t j = 0; j < rows; j++)
        for (size_t i = 0; i < c->n; i++) {
            double *v = &out[j * c->n + i];
            if (!isfinite(*v)) {
                if (is_g)
                    fail(c, KCS_ENUMERIC, "Jacobian", c->x,
                         "has a non-finite entry dg[%zu]/dx[%zu] = %g", j, i, *v);
                else
                    fail(c, KCS_ENUMERIC, "gradient", c->x,
                         "has a non-finite entry grad[%zu] = %g", i, *v);
                return FALSE;
            }
            if (c->w[i] > 0)
                *v *= c->w[i];
        }
    return TRUE;
}

static Bool eval_grad_f(Index n, Number *y, Bool new_x, Number *grad, UserDataPtr ud)
{
    (void)n;
    (void)new_x;
    return derivative(ud, y, 0, grad);
}

static Bool eval_jac_g(Index n, Number *y, Bool new_x, Index m, Index nele, Index *irow,
                       Index *jcol, Number *values, UserDataPtr ud)
{
    ctx *c = ud;
    (void)n;
    (void)new_x;
    (void)m;
    (void)nele;
    if (c->m == 0)
        return TRUE;
    if (!values) {
        /* Dense, row-major structure. */
        Index k = 0;
        for (size_t j = 0; j < c->m; j++)
            for (size_t i = 0; i < c->n; i++, k++) {
                irow[k] = (Index)j;
                jcol[k] = (Index)i;
            }
        return TRUE;
    }
    return derivative(c, y, 1, values);
}

/*
 * Never called: the Hessian is Ipopt's limited-memory approximation. Ipopt 3.11's C
 * interface still rejects a NULL eval_h with Invalid_Problem_Definition
 * (IpStdInterfaceTNLP.cpp line 102; checked on 3.11.9).
 */
static Bool eval_h(Index n, Number *y, Bool new_x, Number obj_factor, Index m, Number *lambda,
                   Bool new_lambda, Index nele, Index *irow, Index *jcol, Number *values,
                   UserDataPtr ud)
{
    (void)n;
    (void)y;
    (void)new_x;
    (void)obj_factor;
    (void)m;
    (void)lambda;
    (void)new_lambda;
    (void)nele;
    (void)irow;
    (void)jcol;
    (void)values;
    (void)ud;
    return FALSE;
}

static Bool intermediate(Index alg_mod, Index iter, Number obj, Number inf_pr, Number inf_du,
                         Number mu, Number d_norm, Number reg, Number alpha_du,
                         Number alpha_pr, Index ls_trials, UserDataPtr ud)
{
    ctx *c = ud;
    (void)mu;
    (void)d_norm;
    (void)reg;
    (void)alpha_du;
    (void)alpha_pr;
    (void)ls_trials;
    if (iter < 0)
        return TRUE;
    const size_t k = (size_t)iter;
    if (k >= c->hist_cap) {
        size_t cap = c->hist_cap ? 2 * c->hist_cap : 64;
        while (cap <= k)
            cap *= 2;
        kcs_optim_iter *h = realloc(c->hist, cap * sizeof *h);
        if (!h) {
            fail(c, KCS_ENOMEM, "iteration history", NULL, "could not grow to %zu entries", cap);
            return FALSE;
        }
        c->hist = h;
        c->hist_cap = cap;
    }
    /* A restoration phase re-reports the iteration it starts at: overwrite. */
    c->hist[k].objective = obj;
    c->hist[k].infeasibility = inf_pr;
    c->hist[k].dual_infeasibility = inf_du;
    c->hist[k].restoration = alg_mod == RestorationPhaseMode;
    if (k + 1 > c->hist_len)
        c->hist_len = k + 1;
    c->last_iter = iter;
    if (c->progress)
        kcs_message(c->message, "ipopt: iter %4d%c  objective %.10e  infeasibility %.3e\n", iter,
                alg_mod == RestorationPhaseMode ? 'r' : ' ', obj, inf_pr);
    return !(c->stop && *c->stop); /* FALSE: User_Requested_Stop with this iterate */
}

static void *alloc_n(size_t count, size_t size)
{
    return calloc(count ? count : 1, size);
}

/* x -> y for every variable (file comment): the bounds in x, the map w/off, and the
 * bounds and start in y. */
static void map_variables(ctx *c, int scale_bounds, double *yl, double *yu, double *y0)
{
    const kcs_optim_nlp *nlp = c->nlp;
    for (size_t i = 0; i < c->n; i++) {
        const double l = nlp->x_lower[i], u = nlp->x_upper[i];
        c->lb[i] = is_finite_bound(l) ? l : -HUGE_VAL;
        c->ub[i] = is_finite_bound(u) ? u : HUGE_VAL;
        c->typ[i] = nlp->x_typical ? nlp->x_typical[i] : 1.0;
        if (nlp->x_scale) {
            const double s = nlp->x_scale[i], x0 = nlp->x_start[i];
            c->w[i] = s;
            c->off[i] = is_finite_bound(l) && x0 - l <= scale_offset_max * s ? l : x0;
            yl[i] = is_finite_bound(l) ? (l - c->off[i]) / s : -ipopt_inf;
            yu[i] = is_finite_bound(u) ? (u - c->off[i]) / s : ipopt_inf;
            yl[i] = yl[i] > -ipopt_inf ? yl[i] : -ipopt_inf;
            yu[i] = yu[i] < ipopt_inf ? yu[i] : ipopt_inf;
            y0[i] = (x0 - c->off[i]) / s;
        } else if (scale_bounds && is_finite_bound(l) && is_finite_bound(u) && u > l) {
            c->w[i] = u - l;
            c->off[i] = l;
            yl[i] = 0.0;
            yu[i] = 1.0;
            y0[i] = (nlp->x_start[i] - l) / c->w[i];
        } else {
            yl[i] = is_finite_bound(l) ? l : -ipopt_inf;
            yu[i] = is_finite_bound(u) ? u : ipopt_inf;
            y0[i] = nlp->x_start[i];
        }
    }
}

/* The solver's work arrays and the result's, all or none (KCS_ENOMEM). */
static int alloc_work(ctx *c, double *bnd[4], kcs_optim_result *out, kcs_error *err)
{
    const size_t n = c->n, m = c->m;
    c->lb = alloc_n(n, sizeof *c->lb);
    c->ub = alloc_n(n, sizeof *c->ub);
    c->w = alloc_n(n, sizeof *c->w);
    c->off = alloc_n(n, sizeof *c->off);
    c->typ = alloc_n(n, sizeof *c->typ);
    c->x = alloc_n(n, sizeof *c->x);
    c->xp = alloc_n(n, sizeof *c->xp);
    c->gbuf = alloc_n(m, sizeof *c->gbuf);
    c->g0 = alloc_n(m, sizeof *c->g0);
    c->fdcol = alloc_n(m, sizeof *c->fdcol);
    for (int k = 0; k < 4; k++)
        bnd[k] = alloc_n(k < 2 ? n : m, sizeof *bnd[k]);
    out->n = n;
    out->m = m;
    out->x = alloc_n(n, sizeof *out->x);
    out->mult_x_lower = alloc_n(n, sizeof *out->mult_x_lower);
    out->mult_x_upper = alloc_n(n, sizeof *out->mult_x_upper);
    out->g = alloc_n(m, sizeof *out->g);
    out->mult_g = alloc_n(m, sizeof *out->mult_g);
    if (!c->lb || !c->ub || !c->w || !c->off || !c->typ || !c->x || !c->xp || !c->gbuf || !c->g0 ||
        !c->fdcol || !bnd[0] || !bnd[1] || !bnd[2] || !bnd[3] || !out->x || !out->mult_x_lower ||
        !out->mult_x_upper || !out->g || !out->mult_g)
        return kcs_error_set(err, KCS_ENOMEM, nowhere, "out of memory for a %zu x %zu problem", n,
                             m);
    return KCS_OK;
}

static void free_work(ctx *c, double *bnd[4])
{
    free(c->hist);
    for (int k = 3; k >= 0; k--)
        free(bnd[k]);
    free(c->g0);
    free(c->fdcol);
    free(c->gbuf);
    free(c->xp);
    free(c->x);
    free(c->typ);
    free(c->off);
    free(c->w);
    free(c->ub);
    free(c->lb);
}

/* The derivative checker writes its report to a temporary file (@p report_path, PATH_MAX)
 * that Ipopt opens; the options that run it. */
static int derivative_test_options(IpoptProblem p, char *report_path, const char **bad,
                                   kcs_error *err)
{
    const char *tmp = getenv("TMPDIR");
    snprintf(report_path, PATH_MAX, "%s/kcs-ipopt-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    const int fd = mkstemp(report_path);
    if (fd < 0) {
        report_path[0] = '\0';
        return kcs_error_set(err, KCS_EIO, nowhere,
                             "cannot create a temporary file for the derivative checker");
    }
    close(fd);
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s", report_path);
    /* J_WARNING (4): the checker's report, not the iteration lines. */
    if (!OpenIpoptOutputFile(p, path, 4))
        return kcs_error_set(err, KCS_EIO, nowhere, "Ipopt cannot open '%s'", report_path);
    if (!set_str(p, "derivative_test", "first-order"))
        *bad = "derivative_test";
    else if (!set_str(p, "derivative_test_print_all", "no"))
        *bad = "derivative_test_print_all";
    return KCS_OK;
}

/* Everything we rely on is set explicitly; ipopt.opt is not read. */
static int set_options(IpoptProblem p, const kcs_optim_options *opts, char *report_path,
                       kcs_error *err)
{
    const char *bad = NULL;
    if (!set_str(p, "option_file_name", ""))
        bad = "option_file_name";
    else if (!set_int(p, "print_level", 0))
        bad = "print_level";
    else if (!set_str(p, "sb", "yes"))
        bad = "sb";
    else if (!set_str(p, "linear_solver", "mumps"))
        bad = "linear_solver";
    else if (!set_num(p, "tol", opts->tol))
        bad = "tol";
    else if (!set_int(p, "max_iter", opts->max_iter))
        bad = "max_iter";
    else if (!set_str(p, "hessian_approximation", "limited-memory"))
        bad = "hessian_approximation";
    else if (!set_str(p, "mu_strategy", "adaptive"))
        bad = "mu_strategy";
    else if (!SetIntermediateCallback(p, intermediate))
        bad = "intermediate_callback";
    if (!bad && opts->derivative_test) {
        int rc = derivative_test_options(p, report_path, &bad, err);
        if (rc)
            return rc;
    }
    if (bad)
        return kcs_error_set(err, KCS_EINVAL, nowhere, "Ipopt rejected option '%s'", bad);
    return KCS_OK;
}

/* What Ipopt's status @p st and the iterate mean: the result's fields, in x, and the
 * status. *not_a_result: the root cause was an evaluation failure (no point to keep). */
static int take_result(kcs_optim_result *out, ctx *c, int st, double obj,
                       const char *report_path, const kcs_optim_options *opts,
                       int *not_a_result, kcs_error *err)
{
    out->backend_status = st;
    out->backend_status_name = status_name(st);
    out->message = status_message(st);
    out->acceptable_only = st == Solved_To_Acceptable_Level;
    out->iterations = c->last_iter > 0 ? (size_t)c->last_iter : 0;
    out->objective = obj;
    out->eval_failures = c->eval_failures;
    out->f_evals = c->f_evals;
    out->g_evals = c->g_evals;
    out->history = c->hist;
    out->history_len = c->hist_len;
    c->hist = NULL;
    if (report_path[0])
        out->derivative_errors = kcs_optim__derivative_report(report_path, &opts->message);

    /* Back to x: multipliers of y-bounds scale by 1/w. */
    double *y = c->x;
    memcpy(y, out->x, c->n * sizeof *y);
    to_x(c, y, out->x);
    for (size_t i = 0; i < c->n; i++)
        if (c->w[i] > 0) {
            out->mult_x_lower[i] /= c->w[i];
            out->mult_x_upper[i] /= c->w[i];
        }

    int rc = map_status(st);
    if (rc == KCS_OK) {
        if (report_path[0] && out->derivative_errors < 0)
            rc = kcs_error_set(err, KCS_EIO, nowhere,
                               "the derivative checker's report was not found in '%s'",
                               report_path);
    } else if (c->failed && (st == Invalid_Number_Detected || st == User_Requested_Stop)) {
        /* The root cause is ours to report: the callback's code and message. */
        rc = c->first.code;
        *not_a_result = 1;
        if (err) {
            *err = c->first;
            err->backend_status = st;
        }
    } else {
        kcs_error_set(err, rc, nowhere, "ipopt: %s (%s, %d)", out->message, out->backend_status_name,
                      st);
        if (c->failed)
            kcs_error_note(err, nowhere, "an evaluation failed earlier: %s", c->first.message);
        if (err)
            err->backend_status = st;
    }
    return rc;
}

int kcs_optim_nlp_run(kcs_optim_result *out, const kcs_optim_nlp *nlp,
                      const kcs_optim_options *opts, kcs_error *err)
{
    const kcs_optim_options defaults = KCS_OPTIM_OPTIONS_INIT;
    IpoptProblem p = NULL;
    ctx c;
    char report_path[PATH_MAX] = "";
    double *bnd[4] = {NULL, NULL, NULL, NULL}; /* y lower, y upper, g lower, g upper */
    int rc;
    int not_a_result = 0;

    memset(&c, 0, sizeof c);
    if (!out)
        return kcs_error_set(err, KCS_EINVAL, nowhere, "invalid argument: 'out'");
    kcs_optim_result_dispose(out);
    if (!opts)
        opts = &defaults;
    if ((rc = kcs_optim__check_problem(nlp, err)) != KCS_OK || (rc = kcs_optim__check_options(opts, err)) != KCS_OK) {
        out->status = rc;
        return rc;
    }

    const size_t n = nlp->n, m = nlp->m;
    c.nlp = nlp;
    c.n = n;
    c.m = m;
    c.progress = opts->progress;
    c.message = &opts->message;
    c.stop = opts->stop;
    c.last_iter = -1;
    if ((rc = alloc_work(&c, bnd, out, err)) != KCS_OK)
        goto out;

    map_variables(&c, opts->scale_bounds, bnd[0], bnd[1], out->x);
    for (size_t j = 0; j < m; j++) {
        bnd[2][j] = is_finite_bound(nlp->g_lower[j]) ? nlp->g_lower[j] : -ipopt_inf;
        bnd[3][j] = is_finite_bound(nlp->g_upper[j]) ? nlp->g_upper[j] : ipopt_inf;
    }

    p = CreateIpoptProblem((Index)n, bnd[0], bnd[1], (Index)m, bnd[2], bnd[3], (Index)(n * m), 0,
                           0, eval_f, eval_g, eval_grad_f, eval_jac_g, eval_h);
    if (!p) {
        rc = kcs_error_set(err, KCS_ENOMEM, nowhere, "CreateIpoptProblem failed");
        goto out;
    }
    if ((rc = set_options(p, opts, report_path, err)) != KCS_OK)
        goto out;

    double obj = nan("");
    const int st = IpoptSolve(p, out->x, m ? out->g : NULL, &obj, m ? out->mult_g : NULL,
                              out->mult_x_lower, out->mult_x_upper, &c);
    /* Freeing the problem closes the output file, which the parser then reads. */
    FreeIpoptProblem(p);
    p = NULL;
    rc = take_result(out, &c, st, obj, report_path, opts, &not_a_result, err);

out:
    if (p)
        FreeIpoptProblem(p);
    if (report_path[0])
        unlink(report_path);
    if (rc != KCS_OK && (out->backend_status == KCS_OPTIM_BACKEND_NONE || not_a_result)) {
        /* Not a result: nothing the caller could mistake for a solution. */
        const int backend = out->backend_status;
        const size_t iters = out->iterations, fails = out->eval_failures;
        kcs_optim_result_dispose(out);
        out->backend_status = backend;
        out->backend_status_name = status_name(backend);
        out->message = status_message(backend);
        out->iterations = iters;
        out->eval_failures = fails;
    }
    out->status = rc;
    free_work(&c, bnd);
    return rc;
}
