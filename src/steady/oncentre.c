/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: on-centre metrics — quasi-static (slopes of the steady curves from the
 * budget's K(ay) and the steering statics, two steady friction branches) and the
 * simulated weave (include/kcsteer/oncentre.h, docs/oncentre.md).
 *
 * Axes ISO 8855 as in bicycle.h: a left turn has positive SWA, delta, r, ay, front
 * force and steering-wheel torque. Weave right-hand side, state x = [v, r]:
 *
 *   Fyr     = -C_r (v - b r)/U
 *   Fyf     = C'_f (delta - (v + a r)/U)                axle-equivalent front force
 *   F_tyre  = (Fyf (L + p_r) + Fyr p_r)/(L + p_r - p_f) the same resultant force and yaw
 *                                                       moment with each tyre force a
 *                                                       pneumatic trail behind its axle
 *   delta   : delta - SWA/N + s(F_tyre + sigma F_rf,e) = 0   (Newton, s' from the steering)
 *   v_dot   = (Fyf + Fyr)/m - U r,   r_dot = (a Fyf - b Fyr)/Iz
 *
 * In a steady turn F_tyre = F_f ay with F_f = m (b + p_r)/(L + p_r - p_f), the force
 * the budget and the steering module use, and SWA/N = (L/U^2 + D'_f - D_r) ay + s(F_f ay),
 * whose tangent at 0 g is the budget's N (L/U^2 + K). So the frictionless weave and the
 * quasi-static metrics are one model; what remains between them is the dynamics of a
 * 0.2 Hz input and the budget's own nonlinearity away from 0 g (load transfer, K&C
 * tables), which the 2-DOF vehicle linearises at 0 g.
 */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <kcsteer/bicycle.h>
#include <kcsteer/budget.h>
#include <kcsteer/oncentre.h>
#include <kcsteer/steering.h>

#include "../base/base.h"
#include "../model/model.h"

static const double two_pi = 6.283185307179586476925286766559;

/* Newton on the steering loop: its gain s' C'_f is below 1 for any real car and the
 * steer is smooth, so a handful of steps reach the resolution of a double. */
#define STEER_ITER_MAX 30

/* Default option values (oncentre.h). */
#define DEFAULT_LEVEL_STEP 0.05
#define DEFAULT_FRICTION_SMOOTHING 0.02
#define DEFAULT_EPSREL 1e-9
/* Default work bounds of the weave (oncentre.h): the least step as a fraction of the
 * period, and the evaluation budget's terms. A weave needs about 2 evaluations per
 * sample interval, and for its stiffness about 2 per unit of period x |eigenvalue|
 * (rkf45's stability limit); the factors leave a margin of ~10. */
#define DEFAULT_MIN_STEP 1e-9
#define BUDGET_BASE 20000.0
#define BUDGET_PER_SAMPLE 20.0
#define BUDGET_PER_STIFFNESS 200.0
/* ...but never more than this per second of weave (a bundled design needs about 500, and
 * even 1 m/s, where the tyres' lag C/(m U) is ~130 1/s, about 300): a design whose yaw or
 * lateral modes are orders of magnitude faster than any car's (a yaw inertia of 0.5 kg m^2)
 * would need millions of explicit steps, and stops with an error instead. */
#define BUDGET_MAX_PER_SECOND 10000.0
/* The metrics' range for the least sensitivity, as a fraction of the peak ay: beyond
 * it the weave's mean curve runs into the rounded ends of the loop. */
#define MIN_SENSITIVITY_SPAN 0.75

typedef struct model {
    const kcs_vehicle *v;
    double U, N, m, iz, a, b, L, pf, pr;
    double cf, cr;          /* C'_f, C_r,eff */
    double ff;              /* F_f, N per m/s^2 */
    double tyre_scale;      /* dF_tyre/dFyf = (L + p_r)/(L + p_r - p_f) */
    double k_rest;          /* L/U^2 + D'_f - D_r, rad per m/s^2 (road wheel) */
    double rack_equiv_n;    /* F_rf referred to a front force: F_rf d/(p_f + t_c) */
    double rack_torque_nm;  /* F_rf r_p when it cannot be referred to a force */
    double col_nm;          /* T_col */
    /* Weave input. */
    double amp, omega, omega0;
    double delta_guess;
    size_t nrhs, max_rhs;   /* evaluations so far and their bound */
    int status;             /* first failure inside the RHS: steering, bound, stop */
} model;

/* The steering system at a front tyre force with friction direction sigma in [-1, 1]. */
static int steer(kcs_steering_point *sp, const model *m, double f_tyre, double sigma)
{
    return kcs_steering_solve(sp, m->v, f_tyre + sigma * m->rack_equiv_n, m->U, NULL);
}

static double wheel_torque(const model *m, const kcs_steering_point *sp, double sigma)
{
    return sp->steering_wheel_torque_nm + sigma * (m->col_nm + m->rack_torque_nm);
}

/* Everything at one instant. */
typedef struct instant {
    double swa, swa_rate, sigma, delta, fyf, fyr, f_tyre, v_dot, r_dot, ay;
    kcs_steering_point sp;
} instant;

static int evaluate(instant *q, model *m, double t, const double x[2])
{
    const double U = m->U;
    q->swa = m->amp * sin(m->omega * t);
    q->swa_rate = m->amp * m->omega * cos(m->omega * t);
    q->sigma = m->omega0 > 0.0 ? tanh(q->swa_rate / m->omega0) : 0.0;
    const double kin = (x[0] + m->a * x[1]) / U;
    q->fyr = -m->cr * (x[0] - m->b * x[1]) / U;
    const double target = q->swa / m->N;
    double delta = m->delta_guess;
    int done = 0;
    for (int k = 0; k < STEER_ITER_MAX; k++) {
        q->fyf = m->cf * (delta - kin);
        q->f_tyre = (q->fyf * (m->L + m->pr) + q->fyr * m->pr) / (m->L + m->pr - m->pf);
        if (steer(&q->sp, m, q->f_tyre, q->sigma) != KCS_OK)
            return KCS_ENUMERIC;
        const double g = delta - target + q->sp.compliance_steer_rad;
        /* The steering's own balance is solved to ~1e-13, so the steer is resolved
         * to that relative to the weave's amplitude, far below the ODE tolerance. */
        const double scale = m->amp / m->N + fabs(delta) + DBL_MIN;
        if (fabs(g) <= 1024.0 * DBL_EPSILON * scale) {
            done = 1;
            break;
        }
        delta -= g / (1.0 + q->sp.compliance_per_force_rad_per_n * m->cf * m->tyre_scale);
    }
    if (!done)
        return KCS_ENUMERIC;
    q->delta = delta;
    m->delta_guess = delta;
    q->v_dot = (q->fyf + q->fyr) / m->m - U * x[1];
    q->r_dot = (m->a * q->fyf - m->b * q->fyr) / m->iz;
    q->ay = q->v_dot + U * x[1];
    return KCS_OK;
}

static int weave_rhs(double t, const double x[], double dx[], void *params)
{
    model *m = params;
    instant q;
    /* The bounds are checked here, where the work is done: a stiff weave takes tiny
     * steps inside one driver call, so a check between samples would come too late. */
    int rc = KCS_OK;
    if (kcs_stop_requested())
        rc = KCS_EINTR;
    else if (m->nrhs >= m->max_rhs)
        rc = KCS_ENOCONVERGE;
    if (rc != KCS_OK) {
        m->status = rc;
        return GSL_EBADFUNC;
    }
    m->nrhs++;
    rc = evaluate(&q, m, t, x);
    if (rc != KCS_OK) {
        if (m->status == KCS_OK)
            m->status = rc;
        return GSL_EBADFUNC;
    }
    dx[0] = q.v_dot;
    dx[1] = q.r_dot;
    if (!isfinite(dx[0]) || !isfinite(dx[1]))
        return GSL_EBADFUNC;
    return GSL_SUCCESS;
}

size_t kcs_oncentre_loop_cross(double *y_out, size_t cap, const double *x, const double *y,
                               size_t stride, size_t n, double level)
{
    size_t found = 0;
    for (size_t i = 0; i < n && n >= 2; i++) {
        const size_t j = i + 1 < n ? i + 1 : 0;
        const double x0 = x[i * stride] - level, x1 = x[j * stride] - level;
        if ((x0 < 0.0) == (x1 < 0.0))
            continue;
        const double y0 = y[i * stride], y1 = y[j * stride];
        if (found < cap)
            y_out[found] = y0 + (y1 - y0) * (x0 / (x0 - x1));
        found++;
    }
    return found;
}

/* Mean of the loop's two branches at x = level; NaN unless there are exactly two. */
static double loop_mean(const double *x, const double *y, size_t stride, size_t n, double level)
{
    double c[2];
    if (kcs_oncentre_loop_cross(c, 2, x, y, stride, n, level) != 2)
        return (double)NAN;
    return 0.5 * (c[0] + c[1]);
}

/*
 * Signed width of the loop at x = level: y where x falls through the level minus y
 * where it rises; NaN unless the loop crosses exactly once each way.
 */
static double loop_width(const double *x, const double *y, size_t stride, size_t n, double level)
{
    double up = (double)NAN, down = (double)NAN;
    size_t nup = 0, ndown = 0;
    for (size_t i = 0; i < n && n >= 2; i++) {
        const size_t j = i + 1 < n ? i + 1 : 0;
        const double x0 = x[i * stride] - level, x1 = x[j * stride] - level;
        if ((x0 < 0.0) == (x1 < 0.0))
            continue;
        const double yc = y[i * stride] + (y[j * stride] - y[i * stride]) * (x0 / (x0 - x1));
        if (x1 >= 0.0) {
            up = yc;
            nup++;
        } else {
            down = yc;
            ndown++;
        }
    }
    return nup == 1 && ndown == 1 ? down - up : (double)NAN;
}

/* Slope of the mean curve y(x) at x = level, central difference over +-h. */
static double loop_slope(const double *x, const double *y, size_t stride, size_t n,
                         double level, double h)
{
    return (loop_mean(x, y, stride, n, level + h) - loop_mean(x, y, stride, n, level - h)) /
           (2.0 * h);
}

typedef struct settings {
    double U, f, peak, level_step, smoothing, epsrel, min_step;
    unsigned cycles;
    size_t spc, max_rhs;
} settings;

static int read_opts(settings *s, const kcs_oncentre_opts *o, kcs_error *err)
{
    static const kcs_oncentre_opts none = {0};
    if (!o)
        o = &none;
    s->U = o->speed_mps > 0.0 ? o->speed_mps : KCS_REFERENCE_SPEED_MPS;
    s->f = o->frequency_hz > 0.0 ? o->frequency_hz : KCS_ONCENTRE_FREQUENCY_HZ;
    s->peak = o->peak_ay_mps2 > 0.0 ? o->peak_ay_mps2 : KCS_ONCENTRE_PEAK_AY_MPS2;
    s->cycles = o->cycles ? o->cycles : KCS_ONCENTRE_CYCLES;
    s->spc = o->samples_per_cycle ? o->samples_per_cycle : KCS_ONCENTRE_SAMPLES_PER_CYCLE;
    s->level_step = o->level_step > 0.0 ? o->level_step : DEFAULT_LEVEL_STEP;
    s->smoothing = o->friction_smoothing > 0.0 ? o->friction_smoothing
                                               : DEFAULT_FRICTION_SMOOTHING;
    s->epsrel = o->epsrel > 0.0 ? o->epsrel : DEFAULT_EPSREL;
    s->max_rhs = o->max_evaluations;
    s->min_step = o->min_step_s > 0.0 ? o->min_step_s : DEFAULT_MIN_STEP / s->f;
    const kcs_srcloc nowhere = {0};
    if (!(o->speed_mps >= 0.0) || !(o->frequency_hz >= 0.0) || !(o->peak_ay_mps2 >= 0.0) ||
        !isfinite(s->U) || !isfinite(s->f) || !isfinite(s->peak))
        return kcs_error_set(err, KCS_EINVAL, nowhere,
                             "speed, frequency and peak ay must be positive and finite");
    if (s->cycles < 2 || s->cycles > 1000)
        return kcs_error_set(err, KCS_EINVAL, nowhere, "cycles must be 2 to 1000 (got %u)",
                             s->cycles);
    if (s->spc < 36 || s->spc + 1 > KCS_ONCENTRE_SAMPLES_MAX)
        return kcs_error_set(err, KCS_EINVAL, nowhere,
                             "samples per cycle must be 36 to %u (got %zu)",
                             KCS_ONCENTRE_SAMPLES_MAX - 1u, s->spc);
    if (!(s->level_step < 0.25) || !(s->smoothing < 0.5) || !(s->epsrel < 1e-3))
        return kcs_error_set(err, KCS_EINVAL, nowhere,
                             "level step < 0.25, friction smoothing < 0.5 and epsrel < 1e-3");
    return KCS_OK;
}

/* The weave model of v at speed U: 0 g budget, the front stiffness without the
 * steering, friction referral. */
static int model_setup(model *m, const kcs_vehicle *v, double U, kcs_error *err)
{
    const kcs_srcloc nowhere = {0};
    memset(m, 0, sizeof *m);
    m->v = v;
    m->U = U;
    m->N = kcs_steering_ratio(&v->steering);
    if (!(m->N > 0.0)) {
        kcs_error_set(err, KCS_EINVAL, nowhere,
                      "on-centre metrics need a steering ratio (steering.ratio, or "
                      "steering_arm and rack_c_factor)");
        kcs_error_key(err, NULL, "steering.ratio", NULL);
        return KCS_EINVAL;
    }
    kcs_budget b0;
    int rc = kcs_budget_compute_at(&b0, v, 0.0, U, err);
    if (rc)
        return rc;
    kcs_steering_point sp0;
    rc = kcs_steering_solve(&sp0, v, 0.0, U, err);
    if (rc)
        return rc;
    m->m = v->mass_kg;
    m->iz = v->yaw_inertia_kgm2;
    m->a = v->a_m;
    m->b = v->b_m;
    m->L = v->a_m + v->b_m;
    m->pf = v->front.pneumatic_trail_m;
    m->pr = v->rear.pneumatic_trail_m;
    m->ff = b0.front_axle.lateral_force_per_ay_kg;
    m->tyre_scale = (m->L + m->pr) / (m->L + m->pr - m->pf);
    /* The budget books c F_f of Df to the steering (its steering_compliance row and its
     * share of aligning_torque_shift); the weave supplies that part dynamically. */
    const double df_rest = b0.df_rad_per_mps2 - sp0.compliance_per_force_rad_per_n * m->ff;
    if (!(df_rest > 0.0)) {
        kcs_error_set(err, KCS_ERANGE, nowhere,
                      "the front cornering compliance without the steering is %.4g deg/g, not "
                      "positive: the steering_compliance row is all of it",
                      df_rest * KCS_DEG_PER_RAD * KCS_G_MPS2);
        kcs_error_key(err, NULL, "steering.torsion_bar_stiffness", "front");
        return KCS_ERANGE;
    }
    m->cf = b0.front_axle.mass_kg / df_rest;
    m->cr = b0.rear_axle.effective_stiffness_n_per_rad;
    m->k_rest = m->L / (U * U) + df_rest - b0.dr_rad_per_mps2;
    const kcs_steering *s = &v->steering;
    const double trail = m->pf + s->caster_trail_m, arm = kcs_steering_arm(s);
    m->col_nm = s->column_friction_nm;
    if (s->rack_friction_n > 0.0 && arm > 0.0) {
        if (fabs(trail) > 0.0)
            m->rack_equiv_n = s->rack_friction_n * arm / trail;
        else
            m->rack_torque_nm = s->rack_friction_n * arm / m->N;
    }
    return KCS_OK;
}

/* Steady branch with friction direction sigma at ay: steering-wheel angle and torque. */
static int branch(const model *m, double ay, double sigma, double *swa, double *torque)
{
    kcs_steering_point sp;
    if (steer(&sp, m, m->ff * ay, sigma) != KCS_OK)
        return KCS_ENUMERIC;
    if (swa)
        *swa = m->N * (m->k_rest * ay + sp.compliance_steer_rad);
    if (torque)
        *torque = wheel_torque(m, &sp, sigma);
    return KCS_OK;
}

/* The ay (< 0) where the winding branch's torque is zero: bisection on a monotone
 * function, 200 halvings at most (it stops at the resolution of a double). */
static double winding_zero_torque_ay(const model *m, double span)
{
    double lo = -span, hi = 0.0, t;
    if (branch(m, lo, 1.0, NULL, &t) != KCS_OK || !(t < 0.0))
        return (double)NAN;
    for (int k = 0; k < 200; k++) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi)
            break;
        if (branch(m, mid, 1.0, NULL, &t) != KCS_OK)
            return (double)NAN;
        if (t < 0.0)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* Road-wheel steer gradient L/U^2 + K(A) of the budget at |A|, rad per m/s^2. */
static int steer_gradient(double *out, const model *m, const kcs_vehicle *v, double A,
                          kcs_error *err)
{
    kcs_budget b;
    int rc = kcs_budget_compute_at(&b, v, fabs(A), m->U, err);
    *out = m->L / (m->U * m->U) + b.k_rad_per_mps2;
    return rc;
}

/*
 * The mean slope of the steady SWA-ay curve over [A - h, A + h]: the average of its
 * tangent N (L/U^2 + K) there, by Simpson's rule on each half (K is even in ay and has
 * a cusp at 0 where the odd valve curve's slope does, so 0 must be a panel end), given
 * as the sensitivity 2h / (SWA(A + h) - SWA(A - h)).
 */
static int qs_sensitivity(double *out, const model *m, const kcs_vehicle *v, double A, double h,
                          kcs_error *err)
{
    static const double w[5] = {1.0, 4.0, 2.0, 4.0, 1.0};
    double sum = 0.0;
    for (int k = 0; k < 5; k++) {
        double kk;
        int rc = steer_gradient(&kk, m, v, A + 0.5 * h * (double)(k - 2), err);
        if (rc) {
            *out = (double)NAN;
            return rc;
        }
        sum += w[k] * kk;
    }
    *out = 12.0 / (m->N * sum);
    return KCS_OK;
}

static double qs_torque(const model *m, double ay)
{
    kcs_steering_point sp;
    return steer(&sp, m, m->ff * ay, 0.0) == KCS_OK ? sp.steering_wheel_torque_nm : (double)NAN;
}

static void metrics_nan(kcs_oncentre_metrics *o)
{
    const double nan = (double)NAN;
    *o = (kcs_oncentre_metrics){nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan};
}

/* Every part of the quasi-static metrics. */
#define QS_ALL (KCS_ONCENTRE_QS_SENSITIVITY | KCS_ONCENTRE_QS_MIN_SENSITIVITY | \
                KCS_ONCENTRE_QS_TORQUE | KCS_ONCENTRE_QS_FRICTION)

/* The friction metrics: the winding (sigma = +1) and returning (-1) steady branches, odd
 * in ay. */
static int qs_friction(kcs_oncentre_metrics *out, const model *m, double peak, kcs_error *err)
{
    double swa_p, t_p, swa_m, t_m;
    if (branch(m, 0.0, 1.0, &swa_p, &t_p) || branch(m, 0.0, -1.0, &swa_m, &t_m))
        return kcs_error_set(err, KCS_ENUMERIC, (kcs_srcloc){0}, "steering solve failed");
    out->torque_at_0g_nm = 0.5 * fabs(t_p - t_m);
    out->hysteresis_rad = fabs(swa_p - swa_m);
    if (t_p > 0.0) {
        const double a0 = winding_zero_torque_ay(m, peak);
        double s0 = (double)NAN;
        if (isfinite(a0))
            branch(m, a0, 1.0, &s0, NULL);
        out->ay_deadband_mps2 = 2.0 * fabs(a0);
        out->torque_deadband_rad = 2.0 * fabs(s0);
    } else {
        out->ay_deadband_mps2 = 0.0;
        out->torque_deadband_rad = 0.0;
    }
    return KCS_OK;
}

/*
 * Quasi-static metrics: the slopes are central differences over +-h of the steady
 * curves, the same band the weave's mean curves are read over (docs/oncentre.md
 * "Gradients"), so the two columns compare like with like. Only the @p parts asked for
 * are computed (an optimiser that needs one sensitivity skips the 16 bands of the least
 * one and the deadband's bisection); each part's values do not depend on the others.
 */
static int quasi_static(kcs_oncentre_metrics *out, const model *m, const kcs_vehicle *v,
                        double peak, double level_step, unsigned parts, kcs_error *err)
{
    const double g01 = KCS_ONCENTRE_AY_01G_MPS2, h = level_step * peak;
    metrics_nan(out);
    int rc = KCS_OK;
    if (parts & (KCS_ONCENTRE_QS_SENSITIVITY | KCS_ONCENTRE_QS_TORQUE))
        rc = qs_sensitivity(&out->sensitivity_0g_mps2_per_rad, m, v, 0.0, h, err);
    if (!rc && (parts & KCS_ONCENTRE_QS_SENSITIVITY)) {
        rc = qs_sensitivity(&out->sensitivity_01g_mps2_per_rad, m, v, g01, h, err);
        out->yaw_gain_per_s = out->sensitivity_0g_mps2_per_rad / m->U; /* steady r = ay/U */
    }
    const size_t nlev = (size_t)floor(MIN_SENSITIVITY_SPAN / level_step + 1e-9);
    double smin = HUGE_VAL, amin = 0.0;
    for (size_t k = 0; k <= nlev && !rc && (parts & KCS_ONCENTRE_QS_MIN_SENSITIVITY); k++) {
        const double A = (double)k * h;
        double sk;
        rc = qs_sensitivity(&sk, m, v, A, h, err);
        if (!rc && sk < smin) {
            smin = sk;
            amin = A;
        }
    }
    if (rc)
        return rc;
    if (parts & KCS_ONCENTRE_QS_MIN_SENSITIVITY) {
        out->min_sensitivity_mps2_per_rad = smin;
        out->min_sensitivity_ay_mps2 = amin;
    }
    if (parts & KCS_ONCENTRE_QS_TORQUE) {
        /* At 0 g the steering command's tangent (one definition of the on-centre gradient);
         * on the valve curve's straight centre (curve.h) it is also the band slope. */
        rc = kcs_steering_torque_gradient(&out->torque_gradient_0g_nm_per_mps2, v, 0.0, m->U, err);
        if (rc)
            return rc;
        out->torque_gradient_01g_nm_per_mps2 =
            (qs_torque(m, g01 + h) - qs_torque(m, g01 - h)) / (2.0 * h);
        out->torque_01g_nm = qs_torque(m, g01);
        out->steering_stiffness_nm_per_rad =
            out->torque_gradient_0g_nm_per_mps2 * out->sensitivity_0g_mps2_per_rad;
    }
    return parts & KCS_ONCENTRE_QS_FRICTION ? qs_friction(out, m, peak, err) : KCS_OK;
}

int kcs_oncentre_quasi_static(kcs_oncentre_metrics *out, const kcs_vehicle *v,
                              const kcs_oncentre_opts *opts, kcs_error *err)
{
    settings s;
    model m;
    int rc = read_opts(&s, opts, err);
    if (!rc)
        rc = model_setup(&m, v, s.U, err);
    if (!rc)
        rc = quasi_static(out, &m, v, s.peak, s.level_step,
                          opts && opts->quasi_static_parts ? opts->quasi_static_parts : QS_ALL,
                          err);
    return rc;
}

/* The weave's own ranges (oncentre.h): beyond them it is meaningless or its work grows
 * without bound. */
static int weave_range(const settings *s, kcs_error *err)
{
    const kcs_srcloc nowhere = {0};
    if (!(s->f >= KCS_ONCENTRE_FREQUENCY_MIN_HZ && s->f <= KCS_ONCENTRE_FREQUENCY_MAX_HZ))
        return kcs_error_set(err, KCS_EINVAL, nowhere,
                             "weave frequency must be between %g and %g Hz (got %g)",
                             KCS_ONCENTRE_FREQUENCY_MIN_HZ, KCS_ONCENTRE_FREQUENCY_MAX_HZ, s->f);
    if (!(s->U >= KCS_ONCENTRE_SPEED_MIN_MPS && s->U <= KCS_ONCENTRE_SPEED_MAX_MPS))
        return kcs_error_set(err, KCS_EINVAL, nowhere,
                             "weave speed must be between %g and %g m/s (got %g)",
                             KCS_ONCENTRE_SPEED_MIN_MPS, KCS_ONCENTRE_SPEED_MAX_MPS, s->U);
    return KCS_OK;
}

/* The evaluation budget of a weave (oncentre.h): fixed, per sample, and per unit of
 * stiffness, the integrated time over the fastest mode's time constant. */
static size_t weave_budget(const settings *s, const kcs_modes *modes, double period)
{
    double lambda = 0.0;
    for (int i = 0; i < 2; i++)
        lambda = fmax(lambda, hypot(modes->eig_re[i], modes->eig_im[i]));
    const double per_sample = BUDGET_PER_SAMPLE * (double)s->cycles * (double)s->spc;
    const double n = BUDGET_BASE + per_sample +
                     fmin(BUDGET_PER_STIFFNESS * lambda, BUDGET_MAX_PER_SECOND) * period *
                         (double)s->cycles;
    return (size_t)n;
}

/* The hints of a weave that stops on a bound name what makes it stiff. */
static const kcs_ode_words weave_words = {
    "weave",
    " (its dynamics are too fast for the weave: check the steering's frictions and stiffnesses "
    "and the vehicle's inertia)",
    " (the steering makes it too stiff to integrate; check its frictions and stiffnesses)", 4};

struct kcs_oncentre_result {
    kcs_oncentre_summary s;
    size_t n;                               /* samples in loop (samples_per_cycle + 1) */
    kcs_oncentre_sample loop[KCS_ONCENTRE_SAMPLES_MAX]; /* the last cycle, SWA from 0 up */
};

kcs_oncentre_result *kcs_oncentre_result_new(void)
{
    return calloc(1, sizeof(kcs_oncentre_result));
}

void kcs_oncentre_result_free(kcs_oncentre_result *r)
{
    free(r);
}

const kcs_oncentre_summary *kcs_oncentre_result_summary(const kcs_oncentre_result *r)
{
    return &r->s;
}

const kcs_oncentre_sample *kcs_oncentre_result_loop(const kcs_oncentre_result *r, size_t *n)
{
    *n = r->n;
    return r->loop;
}

/* The weave metrics from the loop samples. */
static void weave_metrics(kcs_oncentre_metrics *w, const kcs_oncentre_result *r, double h)
{
    const size_t st = sizeof(kcs_oncentre_sample) / sizeof(double), n = r->n;
    const kcs_oncentre_sample *L = r->loop;
    const double *swa = &L->steering_wheel_angle_rad, *ay = &L->lateral_acceleration_mps2;
    const double *trq = &L->steering_wheel_torque_nm, *yaw = &L->yaw_rate_radps;
    /* SWA levels: the SWA band of the ay band on the steady curve, so that both columns
     * read the steering stiffness over the same part of the curve. */
    const double ha = h * r->s.peak_ay_mps2;
    const double hs = ha / r->s.quasi_static.sensitivity_0g_mps2_per_rad;
    const double g01 = KCS_ONCENTRE_AY_01G_MPS2;
    /* Sensitivity as the inverse of the mean SWA-ay slope (levels in ay). */
    w->sensitivity_0g_mps2_per_rad = 1.0 / loop_slope(ay, swa, st, n, 0.0, ha);
    w->sensitivity_01g_mps2_per_rad = 1.0 / loop_slope(ay, swa, st, n, g01, ha);
    w->min_sensitivity_mps2_per_rad = (double)NAN;
    w->min_sensitivity_ay_mps2 = (double)NAN;
    const size_t nlev = (size_t)floor(MIN_SENSITIVITY_SPAN / h + 1e-9);
    for (size_t k = 0; k <= nlev; k++) {
        const double A = (double)k * ha;
        const double s = 1.0 / loop_slope(ay, swa, st, n, A, ha);
        if (isfinite(s) && !(s >= w->min_sensitivity_mps2_per_rad)) {
            w->min_sensitivity_mps2_per_rad = s;
            w->min_sensitivity_ay_mps2 = A;
        }
    }
    w->torque_gradient_0g_nm_per_mps2 = loop_slope(ay, trq, st, n, 0.0, ha);
    w->torque_gradient_01g_nm_per_mps2 = loop_slope(ay, trq, st, n, g01, ha);
    w->torque_01g_nm = loop_mean(ay, trq, st, n, g01);
    w->steering_stiffness_nm_per_rad = loop_slope(swa, trq, st, n, 0.0, hs);
    w->yaw_gain_per_s = loop_slope(swa, yaw, st, n, 0.0, hs);
    /* Signed so that friction opens each loop the positive way (oncentre.h). */
    w->torque_at_0g_nm = -0.5 * loop_width(ay, trq, st, n, 0.0);
    w->ay_deadband_mps2 = loop_width(trq, ay, st, n, 0.0);
    w->torque_deadband_rad = loop_width(trq, swa, st, n, 0.0);
    w->hysteresis_rad = -loop_width(ay, swa, st, n, 0.0);
}

static void fill_sample(kcs_oncentre_sample *o, const model *m, double t, const double x[2],
                        const instant *q)
{
    o->t_s = t;
    o->steering_wheel_angle_rad = q->swa;
    o->steering_wheel_rate_radps = q->swa_rate;
    o->road_wheel_angle_rad = q->delta;
    o->lateral_acceleration_mps2 = q->ay;
    o->yaw_rate_radps = x[1];
    o->front_force_n = q->f_tyre;
    o->torsion_bar_torque_nm = q->sp.torsion_bar_torque_nm;
    o->steering_wheel_torque_nm = wheel_torque(m, &q->sp, q->sigma);
}

int kcs_oncentre_compute(kcs_oncentre_result *out, const kcs_vehicle *v,
                         const kcs_oncentre_opts *opts, kcs_error *err)
{
    const kcs_srcloc nowhere = {0};
    gsl_odeiv2_driver *drv = NULL;
    settings s;
    model m;
    memset(&out->s, 0, sizeof out->s);
    out->n = 0;
    int rc = read_opts(&s, opts, err);
    if (!rc)
        rc = weave_range(&s, err);
    if (!rc)
        rc = model_setup(&m, v, s.U, err);
    if (!rc)
        rc = quasi_static(&out->s.quasi_static, &m, v, s.peak, s.level_step, QS_ALL, err);
    if (rc)
        return rc;
    out->s.speed_mps = s.U;
    out->s.frequency_hz = s.f;
    out->s.peak_ay_mps2 = s.peak;
    out->s.cycles = s.cycles;
    out->s.front_stiffness_n_per_rad = m.cf;
    out->s.rear_stiffness_n_per_rad = m.cr;
    out->s.column_friction_nm = m.col_nm;
    out->s.rack_friction_ignored = v->steering.rack_friction_n > 0.0 &&
                                 !(kcs_steering_arm(&v->steering) > 0.0);
    {
        kcs_steering_point spf, sp0;
        if (steer(&spf, &m, 0.0, 1.0) || steer(&sp0, &m, 0.0, 0.0))
            return kcs_error_set(err, KCS_ENUMERIC, nowhere, "steering solve failed");
        out->s.rack_friction_torque_nm =
            spf.torsion_bar_torque_nm - sp0.torsion_bar_torque_nm + m.rack_torque_nm;
    }

    /* The 2-DOF vehicle must settle to the periodic response. */
    kcs_bicycle bike = {m.m, m.iz, m.a, m.b, m.cf, m.cr};
    kcs_modes modes;
    kcs_bicycle_modes(&modes, &bike, s.U);
    if (!modes.stable)
        return kcs_error_set(err, KCS_EINVAL, nowhere,
                             "no weave at %g m/s: the 2-DOF model is unstable (beyond the "
                             "critical speed)", s.U);
    const double period = 1.0 / s.f;
    m.max_rhs = s.max_rhs ? s.max_rhs : weave_budget(&s, &modes, period);
    out->s.max_evaluations = m.max_rhs;

    /* Amplitude: the weave model's own steady SWA at the peak ay (oncentre.h). */
    double amp;
    if (branch(&m, s.peak, 0.0, &amp, NULL))
        return kcs_error_set(err, KCS_ENUMERIC, nowhere, "steering solve failed");
    /* Finite in any unit it is printed in (a K of 1e306 rad/(m/s^2) passes the loader). */
    if (!isfinite(amp * 1e4))
        return kcs_error_set(err, KCS_ERANGE, nowhere,
                             "the weave's steering-wheel amplitude overflows: the understeer "
                             "gradient is out of range");
    out->s.swa_amplitude_rad = amp;
    m.amp = amp;
    m.omega = two_pi * s.f;
    m.omega0 = (m.col_nm > 0.0 || m.rack_equiv_n > 0.0 || m.rack_torque_nm > 0.0)
                   ? s.smoothing * amp * m.omega
                   : 0.0;

    /* Error control per state, scaled by its peak size (as bicycle_numeric.c). */
    const double r_pk = s.peak / s.U;
    const double scale[2] = {m.L * r_pk, r_pk};
    gsl_odeiv2_system sys = {weave_rhs, NULL, 2, &m};
    drv = gsl_odeiv2_driver_alloc_scaled_new(&sys, gsl_odeiv2_step_rkf45, period * 1e-3,
                                             s.epsrel, 0.0, 0.0, 0.0, scale);
    if (!drv)
        return kcs_error_set(err, KCS_ENOMEM, nowhere, "cannot allocate the ODE driver");
    double x[2] = {0.0, 0.0}, t = 0.0;
    const double t0 = (double)(s.cycles - 1) * period;
    out->n = s.spc + 1;
    for (size_t k = 0; k <= s.spc && rc == KCS_OK; k++) {
        const double tk = t0 + period * (double)k / (double)s.spc;
        const int st = kcs_bicycle__ode_advance(drv, &t, tk, x, s.min_step);
        if (st != GSL_SUCCESS || m.status != KCS_OK) {
            rc = kcs_bicycle__ode_failed(err, &weave_words, m.status, st, t, t0 + period,
                                         m.max_rhs, s.min_step,
                                         m.status != KCS_OK ? "the steering loop did not converge"
                                                            : NULL);
            break;
        }
        instant q;
        if (evaluate(&q, &m, tk, x) != KCS_OK) {
            rc = kcs_error_set(err, KCS_ENUMERIC, nowhere, "the steering loop did not converge");
            break;
        }
        fill_sample(&out->loop[k], &m, tk, x, &q);
    }
    gsl_odeiv2_driver_free(drv);
    out->s.rhs_evaluations = m.nrhs;
    if (rc) {
        out->n = 0; /* a partial loop is not a result */
        return rc;
    }

    for (size_t k = 0; k < out->n; k++)
        out->s.weave_peak_ay_mps2 = fmax(out->s.weave_peak_ay_mps2,
                                       fabs(out->loop[k].lateral_acceleration_mps2));
    /* ay's upward zero crossing (SWA's is at the window's start). */
    out->s.weave_ay_lag_s = (double)NAN;
    for (size_t k = 0; k + 1 < out->n; k++) {
        const double y0 = out->loop[k].lateral_acceleration_mps2;
        const double y1 = out->loop[k + 1].lateral_acceleration_mps2;
        if (y0 < 0.0 && y1 >= 0.0) {
            const double tc = out->loop[k].t_s +
                              (out->loop[k + 1].t_s - out->loop[k].t_s) * (-y0 / (y1 - y0));
            out->s.weave_ay_lag_s = tc - t0;
            break;
        }
    }
    weave_metrics(&out->s.weave, out, s.level_step);
    return KCS_OK;
}
