/* SPDX-License-Identifier: MIT */
/* kcsteer: the tyres of one axle at its wheel loads for the sweep: the linear tyre in
 * closed form, the Magic Formula pair inverted on its monotone branch (sweep.c has the
 * algorithm). */
#include <math.h>
#include <string.h>

#include <kcsteer/tyre_mf.h>

#include "../base/base.h"
#include "sweep_priv.h"

/* Per tyre cornering stiffness C(Fz) and its slope. */
static double tyre_c(const kcs_axle *ax, double fz, double *dc)
{
    switch (ax->stiffness_model) {
    case KCS_STIFFNESS_AXLE: *dc = 0.0; return 0.5 * ax->axle_cornering_stiffness_n_per_rad;
    case KCS_STIFFNESS_TYRE: *dc = 0.0; return ax->tyre_cornering_stiffness_n_per_rad;
    case KCS_STIFFNESS_COEFF:
    default:
        *dc = ax->cornering_c1_per_rad + 2.0 * ax->cornering_c2_per_rad_n * fz;
        return ax->cornering_c1_per_rad * fz + ax->cornering_c2_per_rad_n * fz * fz;
    }
}

/* Per tyre camber stiffness at load fz. */
double kcs_sweep__camber_c(const kcs_axle *ax, double fz)
{
    switch (ax->camber_model) {
    case KCS_CAMBER_TYRE: return ax->camber_stiffness_n_per_rad;
    case KCS_CAMBER_COEFF: return ax->camber_coefficient_per_rad * fz;
    case KCS_CAMBER_NONE:
    default: return 0.0;
    }
}

/* One wheel's Magic Formula at its load, with the load derivatives of B and D. */
typedef struct mf_wheel {
    double B, C, D, E, dB, dD;
} mf_wheel;

static int mf_setup(mf_wheel *w, const tyre_model *t, double fz)
{
    double dca, ca = tyre_c(t->ax, fz, &dca);
    const double mu = t->mu0 * (1.0 + t->sens * (fz - t->fzn) / t->fzn);
    const double dmu = t->mu0 * t->sens / t->fzn;
    w->C = t->C;
    w->E = t->E;
    w->D = mu * fz;
    w->dD = mu + fz * dmu;
    if (!(ca > 0.0) || !(w->D > 0.0))
        return -1;
    w->B = ca / (w->C * w->D);
    w->dB = (dca * w->D - ca * w->dD) / (w->C * w->D * w->D);
    w->D *= t->gp; /* the ellipse scales the curve, not its slip scale */
    w->dD *= t->gp;
    if (t->g != t->gp) { /* a property file: the slope by its combined-slip factor */
        w->B *= t->g / t->gp;
        w->dB *= t->g / t->gp;
    }
    return 0;
}

/* T(alpha) with dT/dalpha and dT/dFz. */
static double mf_eval(const mf_wheel *w, double a, double *dfda, double *dfdfz)
{
    const double x = w->B * a;
    const double phi = x - w->E * (x - atan(x));
    const double th = w->C * atan(phi);
    const double s = sin(th);
    const double common = w->D * cos(th) * w->C / (1.0 + phi * phi) *
                          (1.0 - w->E + w->E / (1.0 + x * x));
    *dfda = common * w->B;
    if (dfdfz)
        *dfdfz = w->dD * s + common * a * w->dB;
    return w->D * s;
}

/* The axle's sum over its two wheels and dS/dalpha. */
static double mf_sum(const mf_wheel w[2], double a, double *ds)
{
    double d0, d1;
    double s = mf_eval(&w[0], a, &d0, NULL) + mf_eval(&w[1], a, &d1, NULL);
    *ds = d0 + d1;
    return s;
}

/* B alpha at a single tyre's peak: (1 - E) x + E atan x = tan(pi / (2 C)). */
double kcs_sweep__mf_peak_x(double C, double E)
{
    if (!(C > 1.0))
        return (double)INFINITY;
    const double tc = tan(HALF_PI / C);
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 200 && (1.0 - E) * hi + E * atan(hi) < tc; i++) {
        hi *= 2.0;
        if (hi > 1e12)
            return (double)INFINITY;
    }
    for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; i++) {
        double mid = 0.5 * (lo + hi);
        if ((1.0 - E) * mid + E * atan(mid) < tc)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* The two wheels at one slip: forces, slopes and load sensitivities. */
typedef struct mf_pair {
    double a, t[2], d[2], z[2];
} mf_pair;

static double mf_pair_eval(mf_pair *q, const mf_wheel w[2], double a)
{
    q->a = a;
    q->t[0] = mf_eval(&w[0], a, &q->d[0], &q->z[0]);
    q->t[1] = mf_eval(&w[1], a, &q->d[1], &q->z[1]);
    return q->t[0] + q->t[1];
}

/* S(alpha) = target on [lo, hi] where S increases: Newton safeguarded by bisection.
 * Returns 1 when |S - target| <= tolf at q->a (q holds that evaluation), 0 when the
 * bracket holds no root. */
typedef struct mf_target {
    mf_pair *q;
    const mf_wheel *w;
    double target;
} mf_target;

static double mf_residual(double a, double *df, void *params)
{
    const mf_target *t = params;
    double f = mf_pair_eval(t->q, t->w, a) - t->target;
    *df = t->q->d[0] + t->q->d[1];
    return f;
}

static int mf_invert(mf_pair *q, const mf_wheel w[2], double target, double lo, double hi,
                     double guess, double tolf)
{
    mf_target t = {q, w, target};
    kcs_root r;
    double x0 = guess > lo && guess < hi ? guess : 0.5 * (lo + hi);
    if (kcs_root__newton_bracketed(&r, mf_residual, &t, lo, hi, x0, tolf, 1e-16, 200))
        return 1;
    return fabs(mf_pair_eval(q, w, r.x) - target) <= 1e3 * tolf;
}

/* The axle peak: dS/dalpha = 0 between the two wheels' peak slips (Illinois). */
static double mf_axle_peak(const mf_wheel w[2], double lo, double hi)
{
    double ga, gb;
    mf_sum(w, lo, &ga);
    mf_sum(w, hi, &gb);
    if (!(ga > 0.0))
        return lo;
    if (!(gb < 0.0))
        return hi;
    double a = lo, b = hi;
    for (int it = 0; it < 100 && fabs(b - a) > 1e-15 * fabs(b); it++) {
        double c = b - gb * (b - a) / (gb - ga), gc;
        mf_sum(w, c, &gc);
        if (gc == 0.0)
            return c;
        if ((gc < 0.0) != (gb < 0.0)) {
            a = b;
            ga = gb;
        } else {
            ga *= 0.5;
        }
        b = c;
        gb = gc;
    }
    return b;
}

/* Solve one axle's tyres at its loads for target = F A + camber thrust (>= 0 or < 0). */
void kcs_sweep__axle_tyres(axle_state *s, const tyre_model *t, double lambda, int want_peak,
                           const axle_state *hint)
{
    const double sg = s->force + s->thrust[0] + s->thrust[1] < 0.0 ? -1.0 : 1.0;
    const double target = fabs(s->force + s->thrust[0] + s->thrust[1]);
    s->target = target;
    if (!t->mf) {
        double dc0, dc1;
        double c0 = tyre_c(t->ax, s->fz[0], &dc0), c1 = tyre_c(t->ax, s->fz[1], &dc1);
        c0 *= t->g, c1 *= t->g, dc0 *= t->g, dc1 *= t->g;
        s->ct = c0 + c1;
        if (!(s->ct > 0.0)) {
            s->fail = AXLE_BAD_TYRE;
            return;
        }
        s->slip = sg * target / s->ct;
        s->xlt = s->slip * lambda * (dc0 - dc1);
        s->fy[0] = c0 * s->slip - s->thrust[0];
        s->fy[1] = c1 * s->slip - s->thrust[1];
        s->peak = (double)INFINITY;
        return;
    }
    mf_wheel w[2];
    if (mf_setup(&w[0], t, s->fz[0]) || mf_setup(&w[1], t, s->fz[1])) {
        s->fail = AXLE_BAD_TYRE;
        return;
    }
    const double ap0 = fmin(t->xpeak / w[0].B, HALF_PI), ap1 = fmin(t->xpeak / w[1].B, HALF_PI);
    const double plo = fmin(ap0, ap1), phi = fmax(ap0, ap1);
    const double tolf = 1e-14 * (w[0].D + w[1].D);
    mf_pair q = {0.0, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}};
    int solved = 0;
    if (target == 0.0) {
        mf_pair_eval(&q, w, 0.0);
        solved = 1;
    } else if (hint && !want_peak) {
        /* Near a solved state (the central differences): a first-order step from it, on
         * [0, plo] where both wheels rise; only a miss needs the peak. */
        solved = mf_invert(&q, w, target, 0.0, plo,
                           fabs(hint->slip) +
                               (target - hint->target -
                                (hint->slip < 0.0 ? -hint->xlt : hint->xlt) * (s->a_abs - hint->a_abs)) /
                                   hint->ct,
                           tolf);
    }
    if (want_peak) {
        double d, apeak = mf_axle_peak(w, plo, phi);
        s->grip = mf_sum(w, apeak, &d);
        s->peak = s->grip - s->thrust[0] - s->thrust[1];
    }
    if (!solved) {
        double d, s_lo = mf_sum(w, plo, &d), lo = 0.0, hi = plo;
        if (target > s_lo) {
            double apeak = mf_axle_peak(w, plo, phi);
            s->grip = mf_sum(w, apeak, &d);
            if (target > s->grip) {
                s->fail = AXLE_SATURATED;
                s->peak_slip = apeak;
                return;
            }
            lo = plo;
            hi = apeak;
        }
        const double guess = target / (w[0].B * w[0].C * w[0].D + w[1].B * w[1].C * w[1].D);
        mf_invert(&q, w, target, lo, hi, guess, tolf);
    }
    s->slip = sg * q.a;
    s->ct = q.d[0] + q.d[1];
    s->xlt = sg * lambda * (q.z[0] - q.z[1]);
    s->fy[0] = sg * q.t[0] - s->thrust[0];
    s->fy[1] = sg * q.t[1] - s->thrust[1];
}

double kcs_sweep__mf_mz(const kcs_tyre_mf *t, double fz, double slip)
{
    /* The file's axes: a normal tyre gives Fy < 0 and Mz > 0 at alpha > 0. The sign of
     * its cornering slope maps them onto kcsteer's (force toward the turn > 0). */
    const double h = 1e-6;
    const double sk = kcs_tyre_mf_fy(t, fz, h, 0.0) - kcs_tyre_mf_fy(t, fz, -h, 0.0) < 0.0 ? 1.0 : -1.0;
    return sk * 0.5 * (kcs_tyre_mf_mz(t, fz, slip, 0.0, NULL, NULL) -
                       kcs_tyre_mf_mz(t, fz, -slip, 0.0, NULL, NULL));
}
