/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the g-g diagram (include/kcsteer/sweep.h, docs/traction.md): in each direction
 * of the (ax, ay) plane the largest combined acceleration at which the sweep's steady turn
 * exists at the sweep's default constant-speed test speed (100 km/h; the path's curvature
 * ay/U^2, so pure ax is a straight line). It is the per-wheel model
 * of kcs_sweep_compute() at a constant ax: lateral and longitudinal load transfer, K&C
 * steer and camber, camber thrust, the property file's Mz, each axle's lateral
 * characteristic scaled by its friction-ellipse factor, Fx_f delta on the steered wheels.
 * So the pure-ay points are the sweep's limit ay, and the limit at a fixed ax is the
 * constant-speed sweep's at that ax. The radius of each direction is bracketed (holds,
 * fails) and the bracket closed by Illinois steps on a continuous margin (bisection where
 * it has none): the pure-ay ones and a limit at fixed ax to the sweep's tolerance, the
 * rest to 1e-10 relative. Tyres without a grip limit (linear, no wheel lift below 10 g) give
 * no envelope: NaN points, KCS_EINFEASIBLE for a limit.
 */
#include <math.h>
#include <string.h>

#include <kcsteer/roll.h>
#include <kcsteer/sweep.h>
#include <kcsteer/traction.h>

#include "../base/base.h"
#include "sweep_priv.h"

#define GG_SPEED_MPS (100.0 / 3.6) /* KCS_SWEEP_OPTIONS_INIT's constant-speed test */
#define GG_MAX_MPS2 (10.0 * KCS_G_MPS2) /* beyond it: no grip limit */

/* The margin of one axle: > 0 fails, <= 0 holds. Its inner wheel's load over the static
 * one (linear in the radius), and with a grip limit its target over the tyres' peak, less
 * one: both continuous in the radius where the failure is lift or saturation, and both
 * close to affine in it (1 + margin about proportional), which the search's steps use. */
static double gg_axle_margin(const axle_state *s, double fz0)
{
    const double lift = -s->fz[1] / fz0;
    if (s->fail == AXLE_LIFT || !isfinite(s->grip) || !(s->grip > 0.0))
        return lift;
    return fmax(lift, s->target / s->grip - 1.0);
}

/* Whether the turn at (ax, ay) exists; if not, the axle that fails in *axle. With @p want
 * (the axles' peaks: dearer) *margin is the largest margin (< 0 when it exists, > 0 when not), NaN where it does not agree
 * with the outcome (another failure: the search bisects there). */
static int gg_ok(const model *base, double ax, double ay, int want, int *axle, double *margin)
{
    model md = *base;
    *margin = (double)NAN;
    /* the traction margins: each axle's |Fx| over mu W (as far as the state got), its lift */
    kcs_traction_state ts;
    const int trc = kcs_traction_state_compute(&ts, md.v, ax, NULL);
    double mt = -1.0;
    for (int i = 0; i < 2 && want && ax != 0.0; i++) {
        const double w0 = 2.0 * md.fz0[i];
        mt = fmax(mt, -ts.load_n[i] / w0);
        if (ts.friction[i] > 0.0 && ts.load_n[i] > 0.0)
            mt = fmax(mt, fabs(ts.fx_n[i]) / (ts.friction[i] * ts.load_n[i]) - 1.0);
    }
    if (trc != KCS_OK || kcs_sweep__ax_setup(&md.tx, md.v, ax, NULL) != KCS_OK) {
        /* an axle cannot transmit its Fx: the driven or braked one that does */
        *axle = ax > 0.0 ? (ts.fx_n[0] != 0.0 ? 0 : 1) : 0;
        if (want && trc == KCS_EINFEASIBLE && mt > 0.0)
            *margin = mt;
        return 0;
    }
    md.t[0].g = md.tx.g[0];
    md.t[1].g = md.tx.g[1];
    md.t[0].gp = md.tx.gp[0];
    md.t[1].gp = md.tx.gp[1];
    state st;
    /* with the peaks (want_peak): the same outcome as kcs_sweep__eval(), and the margin */
    const int rc = kcs_sweep__eval_near(&st, &md, fabs(ay), GG_SPEED_MPS, want, NULL);
    const double m = fmax(mt, fmax(gg_axle_margin(&st.ax[0], md.fz0[0]),
                                   gg_axle_margin(&st.ax[1], md.fz0[1])));
    if (rc == KCS_OK) {
        *margin = want && m < 0.0 ? m : (double)NAN;
        return 1;
    }
    if (want && rc == KCS_EINFEASIBLE && m > 0.0)
        *margin = m;
    *axle = st.ax[0].fail != AXLE_OK ? 0 : st.ax[1].fail != AXLE_OK ? 1 : 0;
    return 0;
}

/* The next radius to try: lo holds (margin ml, NaN unknown), hi fails (+inf: not yet
 * found). Unbracketed: the affine estimate r / (1 + margin), at least a factor 1 +- pad
 * beyond the end (pad grows while the estimates fall short: a failure the margin does not
 * see), else doubling up or 0.8 down; bracketed: regula falsi kept tol/2 inside the ends
 * (so a step on the root closes the bracket), else bisection. */
static double gg_next(double lo, double ml, double hi, double xh, double mh, double start,
                      double tol, double pad, int bisect)
{
    if (isinf(hi)) {
        if (lo == 0.0)
            return start;
        if (isfinite(ml))
            return fmin(fmax(lo / (1.0 + ml), lo * (1.0 + pad)), fmin(4.0 * lo, GG_MAX_MPS2));
        return fmin(2.0 * lo, GG_MAX_MPS2);
    }
    if (lo == 0.0 && isnan(ml))
        return isfinite(mh) && xh == hi
                   ? fmax(fmin(hi / (1.0 + mh), hi * (1.0 - fmin(pad, 0.5))), 0.25 * hi)
                   : 0.8 * hi;
    const double d = 0.4 * tol * hi;
    if (bisect || !isfinite(ml) || !isfinite(mh))
        return 0.5 * (lo + hi);
    const double x = lo - ml * (xh - lo) / (mh - ml);
    return fmin(fmax(x, lo + d), hi - d);
}

/* Largest r at which the turn at (x0 + r c, r s) exists, to @p tol relative: from @p guess
 * (> 0: a neighbouring direction's radius; else 0.25 g) a bracket [holds, fails] is found
 * and closed by Illinois steps on the margin, with bisection where the margin is unknown
 * or the bracket does not shrink; the axle that fails just beyond in *axle. NaN when the
 * turn exists at r = GG_MAX_MPS2. */
static double gg_ray(const model *md, double x0, double c, double s, double guess, double tol,
                     int *axle)
{
    const double start = guess > 0.0 && guess < GG_MAX_MPS2 ? guess : 0.25 * KCS_G_MPS2;
    double lo = 0.0, ml = (double)NAN, hi = (double)INFINITY, xh = hi, mh = (double)NAN;
    double width = (double)INFINITY, pad = 4.0 * tol;
    double rl = (double)NAN, rh = (double)NAN; /* the margins at lo and hi, not halved */
    int a = -1, last = 0, slow = 0, blind = 0;
    *axle = -1;
    for (int k = 0; k < 200 && (isinf(hi) || hi - lo > tol * hi); k++) {
        const double x = gg_next(lo, ml, hi, xh, mh, start, tol, pad, blind);
        const int bracketed = isfinite(hi) && (lo > 0.0 || !isnan(ml));
        double m;
        int ax_ = -1;
        if (gg_ok(md, x0 + x * c, x * s, !blind, &ax_, &m)) {
            if (x >= GG_MAX_MPS2)
                return (double)NAN;
            /* a margin that falls toward the failure is not the failure's: bisection */
            blind = blind || (isfinite(rl) && !(m > rl));
            lo = x;
            ml = rl = m;
            if (last == 1 && isfinite(mh))
                mh *= 0.5; /* Illinois: the end kept twice in a row has its margin halved */
            last = 1;
        } else {
            hi = x;
            /* A failure the margin does not describe (none, or a jump: the steer of Fx_f
             * delta has no root): bisection from here on. */
            if (!isfinite(m) || m > 0.5 || (isfinite(rh) && !(m < rh))) {
                blind = blind || hi - lo > 1e-6 * hi;
            } else {
                xh = x;
                mh = rh = m;
            }
            a = ax_;
            if (last == -1 && isfinite(ml))
                ml *= 0.5;
            last = -1;
        }
        if (!bracketed)
            pad *= 8.0;
        if (isfinite(hi)) {
            slow = hi - lo > 0.5 * width ? slow + 1 : 0;
            blind = blind || slow >= 2; /* regula falsi that does not close the bracket */
            width = hi - lo;
        }
    }
    *axle = a;
    return lo;
}

static int gg_setup(model *md, const kcs_vehicle *v, kcs_error *err)
{
    kcs_roll_props rp;
    int rc = kcs_roll_compute(&rp, v, err); /* the roll solve's finding, reported */
    if (rc)
        return rc;
    kcs_sweep__setup(md, v);
    return KCS_OK;
}

int kcs_gg_compute(kcs_gg_point *points, size_t n, const kcs_vehicle *v, kcs_error *err)
{
    if (n < 4 || n > 3600)
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                             "the g-g diagram needs 4 to 3600 directions (got %zu)", n);
    model md;
    int rc = gg_setup(&md, v, err);
    if (rc)
        return rc;
    const int power = v->drive.layout != KCS_DRIVE_NONE, brakes = v->drive.brake_front_share > 0.0;
    double guess = 0.0;
    for (size_t k = 0; k < n; k++) {
        if (kcs__check_stop(err))
            return KCS_EINTR;
        const double t = 2.0 * 3.14159265358979323846 * (double)k / (double)n;
        double c = cos(t), s = sin(t);
        if (fabs(c) < 1e-12)
            c = 0.0; /* the pure-ay directions are exactly ax = 0 */
        if (fabs(s) < 1e-12)
            s = 0.0;
        kcs_gg_point *p = &points[k];
        p->direction_rad = t;
        p->limiting_axle = -1;
        if ((c > 0.0 && !power) || (c < 0.0 && !brakes)) {
            p->ax_mps2 = p->ay_mps2 = (double)NAN;
            continue;
        }
        if (2 * k > n) {
            /* The turn depends on |ay| only (kcs_sweep__eval() of |A|): the mirror of
             * direction n - k, already found. */
            const kcs_gg_point *q = &points[n - k];
            p->ax_mps2 = q->ax_mps2;
            p->ay_mps2 = -q->ay_mps2;
            p->limiting_axle = q->limiting_axle;
            continue;
        }
        /* The pure-ay points to the sweep's own tolerance, the rest to a chart's. */
        const double r = gg_ray(&md, 0.0, c, s, c == 0.0 ? 0.0 : guess, c == 0.0 ? 1e-13 : 1e-10,
                                &p->limiting_axle);
        guess = isnan(r) ? 0.0 : r;
        p->ax_mps2 = isnan(r) ? r : r * c;
        p->ay_mps2 = isnan(r) ? r : r * s;
    }
    return KCS_OK;
}

int kcs_gg_limit_ay(double *ay, int *axle, const kcs_vehicle *v, double ax, kcs_error *err)
{
    model md;
    int rc = gg_setup(&md, v, err);
    if (rc)
        return rc;
    kcs_traction_state ts;
    rc = kcs_traction_state_compute(&ts, v, ax, err);
    if (rc)
        return rc;
    *ay = gg_ray(&md, ax, 0.0, 1.0, 0.0, 1e-13, axle);
    if (isnan(*ay))
        return kcs_error_set(err, KCS_EINFEASIBLE, (kcs_srcloc){0},
                             "no limit ay at ax = %.3f g: the tyres have no grip limit (linear, "
                             "no magic_formula) and no inner wheel unloads below %.0f g",
                             ax / KCS_G_MPS2, GG_MAX_MPS2 / KCS_G_MPS2);
    return KCS_OK;
}
