/* SPDX-License-Identifier: MIT */
/* kcsteer: GSL parts of the 2-DOF model: eigen-solve of A, step-steer integration. */

/*
 * Model: docs/physics.md 3.1 (Gillespie ch. 6), ISO 8855 axes, x = [v, r], x_dot = A x + B delta:
 *
 *     A = [ -(Cf+Cr)/(m U)          (b Cr - a Cf)/(m U) - U   ]    B = [ Cf/m    ]
 *         [ (b Cr - a Cf)/(Iz U)    -(a^2 Cf + b^2 Cr)/(Iz U) ]        [ a Cf/Iz ]
 *
 *     ay = v_dot + U r.
 *
 * The eigenvalues are the cross-check of the closed form in bicycle.c. The step is
 * the idealised one of docs/physics.md 3.6 (delta jumps at t = 0 from straight running),
 * not ISO 7401's origin at 50 % of the steering-wheel ramp.
 *
 * GSL errors: inputs are screened so that GSL is not asked to fail, and every return
 * code is converted; the default abort handler is the caller's to replace
 * (kcs_gsl_quiet()), since allocation failures still report through it.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_vector.h>

#include <kcsteer/bicycle.h>

#include "../base/base.h"
#include "bicycle_priv.h"
#include "model.h"

static const double two_pi = 6.283185307179586476925286766559;

typedef struct lin2 {
    double a11, a12, a21, a22;
    double b1, b2;
} lin2;

static lin2 state_matrix(const kcs_bicycle *v, double U)
{
    const double m = v->mass_kg, iz = v->yaw_inertia_kgm2, a = v->a_m, b = v->b_m;
    const double cf = v->cf_n_per_rad, cr = v->cr_n_per_rad;
    const double sm = b * cr - a * cf;
    lin2 s = {
        .a11 = -(cf + cr) / (m * U),
        .a12 = sm / (m * U) - U,
        .a21 = sm / (iz * U),
        .a22 = -(a * a * cf + b * b * cr) / (iz * U),
        .b1 = cf / m,
        .b2 = a * cf / iz,
    };
    return s;
}

static int lin2_finite(const lin2 *s)
{
    return isfinite(s->a11) && isfinite(s->a12) && isfinite(s->a21) && isfinite(s->a22)
           && isfinite(s->b1) && isfinite(s->b2);
}

/* Frequencies and damping from the eigenvalues, through the invariants of D(s). */
static void derive_modes(kcs_modes *out)
{
    const double wn2 = out->eig_re[0] * out->eig_re[1] - out->eig_im[0] * out->eig_im[1];
    const double two_zeta_wn = -(out->eig_re[0] + out->eig_re[1]);

    out->oscillatory = out->eig_im[0] != 0;
    kcs_bicycle__derive_modes(out, wn2, two_zeta_wn);
}

int kcs_bicycle_modes_numeric(kcs_modes *out, const kcs_bicycle *v, double speed_mps,
                              kcs_error *err)
{
    const kcs_srcloc nowhere = {0};
    gsl_matrix *A = NULL;
    gsl_vector_complex *eval = NULL;
    gsl_eigen_nonsymm_workspace *w = NULL;
    int rc = KCS_OK;

    out->speed_mps = speed_mps;
    out->eig_re[0] = out->eig_re[1] = out->eig_im[0] = out->eig_im[1] = (double)NAN;
    out->oscillatory = out->stable = 0;
    out->natural_frequency_hz = out->damped_frequency_hz = out->damping_ratio = (double)NAN;

    const lin2 s = state_matrix(v, speed_mps);
    if (!lin2_finite(&s)) {
        /* GSL's QR iteration on Inf/NaN entries would not converge or would lie. */
        rc = kcs_error_set(err, KCS_ENUMERIC, nowhere,
                           "state matrix is not finite at speed %g m/s", speed_mps);
        goto out;
    }

    A = gsl_matrix_alloc(2, 2);
    eval = gsl_vector_complex_alloc(2);
    w = gsl_eigen_nonsymm_alloc(2);
    if (!A || !eval || !w) {
        rc = kcs_error_set(err, KCS_ENOMEM, nowhere, "cannot allocate the eigen workspace");
        goto out;
    }
    /* A fresh copy: gsl_eigen_nonsymm overwrites its input with the Schur form. */
    gsl_matrix_set(A, 0, 0, s.a11);
    gsl_matrix_set(A, 0, 1, s.a12);
    gsl_matrix_set(A, 1, 0, s.a21);
    gsl_matrix_set(A, 1, 1, s.a22);

    const int st = gsl_eigen_nonsymm(A, eval, w);
    if (st != GSL_SUCCESS) {
        rc = kcs_error_set(err, KCS_ENUMERIC, nowhere,
                           "eigenvalues of the state matrix failed at %g m/s: %s",
                           speed_mps, gsl_strerror(st));
        if (err)
            err->backend_status = st;
        goto out;
    }

    gsl_complex e0 = gsl_vector_complex_get(eval, 0);
    gsl_complex e1 = gsl_vector_complex_get(eval, 1);
    double re0 = GSL_REAL(e0), im0 = GSL_IMAG(e0), re1 = GSL_REAL(e1), im1 = GSL_IMAG(e1);
    if (re0 < re1 || (re0 == re1 && im0 < im1)) {
        double t = re0;
        re0 = re1;
        re1 = t;
        t = im0;
        im0 = im1;
        im1 = t;
    }
    out->eig_re[0] = re0;
    out->eig_re[1] = re1;
    out->eig_im[0] = im0;
    out->eig_im[1] = im1;
    derive_modes(out);

out:
    gsl_eigen_nonsymm_free(w);
    gsl_vector_complex_free(eval);
    gsl_matrix_free(A);
    return rc;
}

typedef struct step_params {
    lin2 s;
    double U;
    double delta;
    size_t nrhs, max_rhs;   /* evaluations so far and their bound */
    int status;             /* KCS_ENOCONVERGE (bound) or KCS_EINTR (stop flag) */
} step_params;

/* Default work bounds (bicycle_priv.h): as oncentre.c's, about 10 x what is needed. */
#define STEP_MIN_STEP 1e-9
#define STEP_BUDGET_BASE 20000.0
#define STEP_BUDGET_PER_SAMPLE 20.0
#define STEP_BUDGET_PER_STIFFNESS 200.0

static void step_deriv(const step_params *p, const double x[2], double dx[2])
{
    dx[0] = p->s.a11 * x[0] + p->s.a12 * x[1] + p->s.b1 * p->delta;
    dx[1] = p->s.a21 * x[0] + p->s.a22 * x[1] + p->s.b2 * p->delta;
}

static int step_rhs(double t, const double x[], double dx[], void *params)
{
    (void)t;
    step_params *p = params;
    if (kcs_stop_requested() || p->nrhs >= p->max_rhs) {
        p->status = kcs_stop_requested() ? KCS_EINTR : KCS_ENOCONVERGE;
        return GSL_EBADFUNC;
    }
    p->nrhs++;
    step_deriv(params, x, dx);
    if (!isfinite(dx[0]) || !isfinite(dx[1]))
        return GSL_EBADFUNC;
    return GSL_SUCCESS;
}

/*
 * One output sample: values and time derivatives of the metrics' signals, for the
 * cubic Hermite interpolation between samples (the input is constant after t = 0,
 * so x_ddot = A x_dot).
 */
typedef struct sample {
    double t, r, r_dot, ay, ay_dot;
} sample;

static sample make_sample(const step_params *p, double t, const double x[2])
{
    double dx[2], ddx[2];
    step_deriv(p, x, dx);
    ddx[0] = p->s.a11 * dx[0] + p->s.a12 * dx[1];
    ddx[1] = p->s.a21 * dx[0] + p->s.a22 * dx[1];
    sample q = {
        .t = t,
        .r = x[1],
        .r_dot = dx[1],
        .ay = dx[0] + p->U * x[1],
        .ay_dot = ddx[0] + p->U * dx[1],
    };
    return q;
}

/* Cubic Hermite on [0, 1]: value and derivative (per unit of u) at u. */
static double hermite(double y0, double m0, double y1, double m1, double u, double *dy)
{
    const double u2 = u * u, u3 = u2 * u;
    *dy = (6 * u2 - 6 * u) * y0 + (3 * u2 - 4 * u + 1) * m0 + (6 * u - 6 * u2) * y1
          + (3 * u2 - 2 * u) * m1;
    return (2 * u3 - 3 * u2 + 1) * y0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * y1
           + (u3 - u2) * m1;
}

/*
 * Bisection on the Hermite cubic (want_slope = 0) or on its derivative
 * (want_slope = 1) for a sign change bracketed by [0, 1]; 60 halvings reach the
 * resolution of a double.
 */
static double hermite_root(double y0, double m0, double y1, double m1, double level,
                           int want_slope)
{
    double lo = 0, hi = 1, dy;
    double flo = want_slope ? m0 : y0 - level;
    for (int k = 0; k < 60; k++) {
        const double mid = 0.5 * (lo + hi);
        const double y = hermite(y0, m0, y1, m1, mid, &dy);
        const double f = want_slope ? dy : y - level;
        if ((f < 0) == (flo < 0)) {
            lo = mid;
            flo = f;
        } else {
            hi = mid;
        }
    }
    return 0.5 * (lo + hi);
}

/* When the normalised signal (steady state 1) reaches 0.9 within [t0, t1]. */
static double crossing_90(double t0, double y0, double d0, double t1, double y1, double d1)
{
    const double h = t1 - t0;
    if (y0 >= 0.9)
        return t0;
    return t0 + h * hermite_root(y0, d0 * h, y1, d1 * h, 0.9, 0);
}

int kcs_bicycle_step_response(kcs_step_result *out, const kcs_bicycle *v,
                              double speed_mps, double steer_rad, double t_end_s,
                              double dt_s, double *t_s, double *yaw_rate_radps,
                              double *lateral_acceleration_mps2, double *sideslip_rad,
                              size_t capacity, kcs_error *err)
{
    return kcs_bicycle__step_response_bounded(out, v, speed_mps, steer_rad, t_end_s, dt_s, t_s,
                                              yaw_rate_radps, lateral_acceleration_mps2,
                                              sideslip_rad, capacity, 0, 0.0, err);
}

int kcs_bicycle__ode_advance(gsl_odeiv2_driver *d, double *t, double t1, double y[],
                             double hmin)
{
    while (*t < t1) {
        const double t0 = *t;
        const int st = gsl_odeiv2_evolve_apply(d->e, d->c, d->s, d->sys, t, t1, &d->h, y);
        if (st != GSL_SUCCESS)
            return st;
        if (*t < t1 && *t - t0 < hmin)
            return GSL_ENOPROG;
    }
    return GSL_SUCCESS;
}

static const kcs_ode_words step_words = {"step-response", "", "", 6};

int kcs_bicycle__ode_failed(kcs_error *err, const kcs_ode_words *w, int status, int st, double t,
                            double t_end, size_t max_rhs, double hmin, const char *why)
{
    const kcs_srcloc nowhere = {0};
    int rc;
    if (status == KCS_EINTR)
        return kcs_error_set(err, KCS_EINTR, nowhere, "interrupted");
    if (status == KCS_ENOCONVERGE)
        rc = kcs_error_set(err, KCS_ENOCONVERGE, nowhere,
                           "%s integration stopped at t = %.4g s of %.4g s: it needs more than "
                           "%zu evaluations%s", w->name, t, t_end, max_rhs, w->rhs_hint);
    else if (st == GSL_ENOPROG)
        rc = kcs_error_set(err, KCS_ENOCONVERGE, nowhere,
                           "%s integration stopped at t = %.4g s of %.4g s: its step fell below "
                           "%.3g s%s", w->name, t, t_end, hmin, w->step_hint);
    else
        rc = kcs_error_set(err, KCS_ENUMERIC, nowhere, "%s integration failed at t = %.*g s: %s",
                           w->name, w->t_digits, t, why ? why : gsl_strerror(st));
    if (err)
        err->backend_status = st;
    return rc;
}

/* The arguments of a step response: positive dt and t_end, not too many samples, a
 * positive speed and a finite steer. */
static int check_step_args(double speed_mps, double steer_rad, double t_end_s, double dt_s,
                           kcs_error *err)
{
    const kcs_srcloc nowhere = {0};
    if (!(isfinite(dt_s) && dt_s > 0 && isfinite(t_end_s) && t_end_s > 0))
        return kcs_error_set(err, KCS_EINVAL, nowhere,
                             "step response needs positive dt and t_end, got %g s and %g s",
                             dt_s, t_end_s);
    if (!(isfinite(speed_mps) && speed_mps > 0) || !isfinite(steer_rad))
        return kcs_error_set(err, KCS_EINVAL, nowhere,
                             "step response needs a positive speed and a finite steer");
    const double steps = t_end_s / dt_s;
    if (!(steps < (double)(SIZE_MAX / 2)))
        return kcs_error_set(err, KCS_EINVAL, nowhere, "t_end/dt = %g is too many samples",
                             steps);
    return KCS_OK;
}

int kcs_bicycle__step_response_bounded(kcs_step_result *out, const kcs_bicycle *v,
                                       double speed_mps, double steer_rad, double t_end_s,
                                       double dt_s, double *t_s, double *yaw_rate_radps,
                                       double *lateral_acceleration_mps2, double *sideslip_rad,
                                       size_t capacity, size_t max_evaluations,
                                       double min_step_s, kcs_error *err)
{
    const kcs_srcloc nowhere = {0};
    gsl_odeiv2_driver *drv = NULL;
    int rc = KCS_OK;

    out->steer_rad = steer_rad;
    out->steady_yaw_rate_radps = (double)NAN;
    out->steady_lateral_acceleration_mps2 = (double)NAN;
    out->yaw_rate_response_time_s = (double)NAN;
    out->yaw_rate_peak_time_s = (double)NAN;
    out->yaw_rate_overshoot = 0;
    out->lateral_acceleration_response_time_s = (double)NAN;
    out->n = 0;

    const double steps = t_end_s / dt_s;
    if ((rc = check_step_args(speed_mps, steer_rad, t_end_s, dt_s, err)) != KCS_OK)
        goto out;

    kcs_modes modes;
    kcs_bicycle_modes(&modes, v, speed_mps);
    if (!modes.stable) {
        rc = kcs_error_set(err, KCS_EINVAL, nowhere,
                           "no steady state to step to: the model is unstable at %g m/s",
                           speed_mps);
        goto out;
    }
    kcs_gains gains;
    kcs_bicycle_gains(&gains, v, speed_mps);
    const double r_ss = gains.yaw_rate_gain_per_s * steer_rad;
    const double ay_ss = speed_mps * r_ss;
    out->steady_yaw_rate_radps = r_ss;
    out->steady_lateral_acceleration_mps2 = ay_ss;

    step_params p = {.s = state_matrix(v, speed_mps), .U = speed_mps, .delta = steer_rad};
    if (!lin2_finite(&p.s)) {
        rc = kcs_error_set(err, KCS_EINVAL, nowhere, "model parameters give a non-finite "
                           "state matrix");
        goto out;
    }

    /*
     * Error control per state, scaled by its steady-state size (r_ss, and L r_ss
     * for v): v can pass through zero and the states differ in units, so a bare
     * absolute tolerance would be too loose for one or too tight for the other.
     * With no steer the response is identically zero and needs no integration.
     */
    const double L = v->a_m + v->b_m;
    const double scale[2] = {L * fabs(r_ss), fabs(r_ss)};
    const double eps = 1e5 * DBL_EPSILON;
    const size_t total = (size_t)floor(steps * (1 + 4 * DBL_EPSILON)) + 1;
    const int store = t_s || yaw_rate_radps || lateral_acceleration_mps2 || sideslip_rad;
    gsl_odeiv2_system sys = {step_rhs, NULL, 2, &p};
    double hmin = 0.0;
    if (r_ss != 0) {
        const double t_fast = 1.0 / (2 * modes.damping_ratio * modes.natural_frequency_hz
                                     * two_pi);
        drv = gsl_odeiv2_driver_alloc_scaled_new(&sys, gsl_odeiv2_step_rkf45,
                                                 fmin(dt_s, t_fast) * 1e-2, eps, eps,
                                                 0.0, 0.0, scale);
        if (!drv) {
            rc = kcs_error_set(err, KCS_ENOMEM, nowhere, "cannot allocate the ODE driver");
            goto out;
        }
        /* The work bounds: per sample, and per unit of t_end over the fastest mode's time
         * constant (|eigenvalue|), where rkf45's stability limits the step. */
        double lambda = 0.0;
        for (int i = 0; i < 2; i++)
            lambda = fmax(lambda, hypot(modes.eig_re[i], modes.eig_im[i]));
        const double budget = STEP_BUDGET_BASE + STEP_BUDGET_PER_SAMPLE * (double)total +
                              STEP_BUDGET_PER_STIFFNESS * t_end_s * lambda;
        p.max_rhs = max_evaluations ? max_evaluations
                                    : budget < 1e12 ? (size_t)budget : (size_t)1e12;
        hmin = min_step_s > 0.0 ? min_step_s : STEP_MIN_STEP * fmin(dt_s, t_fast);
    }

    double x[2] = {0, 0}, t = 0;
    sample prev = make_sample(&p, 0.0, x);
    int rt_done = 0, pk_done = 0, ayt_done = 0;
    for (size_t i = 0; i < total; i++) {
        const double ti = (double)i * dt_s;
        if (i > 0 && drv) {
            const int st = kcs_bicycle__ode_advance(drv, &t, ti, x, hmin);
            if (st != GSL_SUCCESS) {
                rc = kcs_bicycle__ode_failed(err, &step_words, p.status, st, t, t_end_s, p.max_rhs,
                                             hmin, NULL);
                goto out;
            }
        }
        const sample cur = make_sample(&p, ti, x);
        if (store && i < capacity) {
            if (t_s)
                t_s[i] = ti;
            if (yaw_rate_radps)
                yaw_rate_radps[i] = cur.r;
            if (lateral_acceleration_mps2)
                lateral_acceleration_mps2[i] = cur.ay;
            if (sideslip_rad)
                sideslip_rad[i] = x[0] / speed_mps;
            out->n = i + 1;
        }
        if (i > 0 && r_ss != 0) {
            /* Normalise by the steady state so that a negative step reads the same. */
            const double h = cur.t - prev.t;
            const double y0 = prev.r / r_ss, d0 = prev.r_dot / r_ss;
            const double y1 = cur.r / r_ss, d1 = cur.r_dot / r_ss;
            if (!rt_done && y1 >= 0.9) {
                out->yaw_rate_response_time_s = crossing_90(prev.t, y0, d0, cur.t, y1, d1);
                rt_done = 1;
            }
            if (!pk_done && d0 > 0 && d1 <= 0) {
                const double u = hermite_root(y0, d0 * h, y1, d1 * h, 0.0, 1);
                double dy;
                const double yp = hermite(y0, d0 * h, y1, d1 * h, u, &dy);
                /* An overshoot below the integration tolerance is not resolved. */
                if (yp - 1 > 100 * eps) {
                    out->yaw_rate_peak_time_s = prev.t + u * h;
                    out->yaw_rate_overshoot = yp - 1;
                }
                pk_done = 1;
            }
            const double a0 = prev.ay / ay_ss, ad0 = prev.ay_dot / ay_ss;
            const double a1 = cur.ay / ay_ss, ad1 = cur.ay_dot / ay_ss;
            if (!ayt_done && a1 >= 0.9) {
                out->lateral_acceleration_response_time_s =
                    crossing_90(prev.t, a0, ad0, cur.t, a1, ad1);
                ayt_done = 1;
            }
        }
        prev = cur;
    }

out:
    if (drv) // gsl_odeiv2_driver_free() is not NULL-safe
        gsl_odeiv2_driver_free(drv);
    return rc;
}
