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
 * constant-speed sweep's at that ax. The radius of each direction is bisected: the pure-ay
 * ones and a limit at fixed ax to the sweep's tolerance, the rest to 1e-10 relative. Tyres without a grip limit (linear, no wheel lift below 10 g) give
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

/* Whether the turn at (ax, ay) exists; if not, the axle that fails in *axle. */
static int gg_ok(const model *base, double ax, double ay, int *axle)
{
    model md = *base;
    if (kcs_sweep__ax_setup(&md.tx, md.v, ax, NULL) != KCS_OK) {
        /* an axle cannot transmit its Fx: the driven or braked one that does */
        kcs_traction_state ts;
        kcs_traction_state_compute(&ts, md.v, ax, NULL);
        *axle = ax > 0.0 ? (ts.fx_n[0] != 0.0 ? 0 : 1) : 0;
        return 0;
    }
    md.t[0].g = md.tx.g[0];
    md.t[1].g = md.tx.g[1];
    md.t[0].gp = md.tx.gp[0];
    md.t[1].gp = md.tx.gp[1];
    state st;
    if (kcs_sweep__eval(&st, &md, fabs(ay), GG_SPEED_MPS) == KCS_OK)
        return 1;
    *axle = st.ax[0].fail != AXLE_OK ? 0 : st.ax[1].fail != AXLE_OK ? 1 : 0;
    return 0;
}

/* Largest r at which the turn at (x0 + r c, r s) exists, to @p tol relative: bracket
 * around @p guess (> 0; else by doubling from 0.25 g), then bisect; the axle that fails
 * just beyond in *axle. NaN when the turn exists at r = GG_MAX_MPS2. */
static double gg_ray(const model *md, double x0, double c, double s, double guess, double tol,
                     int *axle)
{
    double lo = 0.0, hi = 0.25 * KCS_G_MPS2;
    int a = -1, hi_fails = 0; /* a: the failing axle at hi, once hi is known to fail */
    *axle = -1;
    if (guess > 0.0 && guess < GG_MAX_MPS2) {
        /* a neighbouring direction's radius: a 2 % bracket about it, widened as needed */
        hi = fmin(1.02 * guess, GG_MAX_MPS2);
        lo = 0.98 * guess;
        while (lo > 1e-3 && !gg_ok(md, x0 + lo * c, lo * s, &a)) {
            hi = lo;
            hi_fails = 1;
            lo *= 0.8;
        }
        if (!(lo > 1e-3))
            lo = 0.0;
    }
    while (!hi_fails && gg_ok(md, x0 + hi * c, hi * s, &a)) {
        if (hi >= GG_MAX_MPS2)
            return (double)NAN;
        lo = hi;
        hi = fmin(2.0 * hi, GG_MAX_MPS2);
    }
    /* Only a failure writes a: it stays the failing axle at hi (no evaluation again). */
    for (int k = 0; k < 200 && hi - lo > tol * hi; k++) {
        const double mid = 0.5 * (lo + hi);
        if (gg_ok(md, x0 + mid * c, mid * s, &a))
            lo = mid;
        else
            hi = mid;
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
