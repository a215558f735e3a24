/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the g-g diagram (include/kcsteer/traction.h, docs/traction.md): in each
 * direction of the (ax, ay) plane the largest acceleration at which both axles keep
 * every wheel inside its friction ellipse, (Fx_w/(mu Fz_w))^2 + (Fy_w/(mu Fz_w))^2 <= 1,
 * found by bisection. The axle lateral forces are those of the yaw balance (F_i ay,
 * with the pneumatic trails); each wheel carries half the axle's Fx, and the axle's
 * lateral capacity is sum_w mu Fz_w sqrt(1 - (Fx_w/(mu Fz_w))^2). All arithmetic.
 */
#include <math.h>
#include <string.h>

#include <kcsteer/roll.h>
#include <kcsteer/traction.h>

#include "../base/base.h"
#include "model.h"

typedef struct gg_model {
    const kcs_vehicle *v;
    double F[2];      ///< axle lateral force per unit ay, kg
    double lambda[2]; ///< per-wheel lateral load transfer per unit ay
    double w0[2];     ///< static axle loads, N
} gg_model;

static int gg_setup(gg_model *g, const kcs_vehicle *v, kcs_error *err)
{
    const double L = v->a_m + v->b_m, m = v->mass_kg;
    const double pf = v->front.pneumatic_trail_m, pr = v->rear.pneumatic_trail_m;
    g->v = v;
    g->F[0] = m * (v->b_m + pr) / (L + pr - pf);
    g->F[1] = m * (v->a_m - pf) / (L + pr - pf);
    g->w0[0] = m * KCS_G_MPS2 * v->b_m / L;
    g->w0[1] = m * KCS_G_MPS2 * v->a_m / L;
    kcs_roll_props rp;
    int rc = kcs_roll_compute(&rp, v, err);
    if (rc)
        return rc;
    g->lambda[0] = rp.front.load_transfer_n_per_mps2;
    g->lambda[1] = rp.rear.load_transfer_n_per_mps2;
    return KCS_OK;
}

/* The smaller of the two axles' lateral margins (capacity - need) at (ax, ay), N; the axle
 * with it in *axle. -inf when a wheel lifts or cannot carry its Fx. */
static double margin(const gg_model *g, double ax, double ay, int *axle)
{
    kcs_traction_state ts;
    if (kcs_traction_state_compute(&ts, g->v, ax, NULL) != KCS_OK) {
        *axle = ax > 0.0 ? (ts.fx_n[0] != 0.0 ? 0 : 1) : 0;
        return -INFINITY;
    }
    const kcs_axle *axes[2] = {&g->v->front, &g->v->rear};
    double worst = INFINITY;
    for (int i = 0; i < 2; i++) {
        double cap = 0.0;
        for (int s = -1; s <= 1; s += 2) {
            const double fz = 0.5 * ts.load_n[i] + s * g->lambda[i] * fabs(ay);
            const double mu = kcs_traction__friction(axes[i], fz, 0.5 * g->w0[i]);
            const double u = 0.5 * ts.fx_n[i] / (mu * fz);
            if (!(fz > 0.0) || !(fabs(u) < 1.0)) {
                *axle = i;
                return -INFINITY;
            }
            cap += mu * fz * sqrt(1.0 - u * u);
        }
        const double mg = cap - g->F[i] * fabs(ay);
        if (mg < worst) {
            worst = mg;
            *axle = i;
        }
    }
    return worst;
}

/* Largest r along (cos t, sin t) with a non-negative margin: bracket, then bisect. */
static double gg_radius(const gg_model *g, double c, double s, int *axle)
{
    double lo = 0.0, hi = 0.25 * KCS_G_MPS2;
    int a = -1;
    while (hi < 10.0 * KCS_G_MPS2 && margin(g, hi * c, hi * s, &a) >= 0.0) {
        lo = hi;
        hi *= 2.0;
    }
    for (int k = 0; k < 60 && hi - lo > 1e-12 * hi; k++) {
        const double mid = 0.5 * (lo + hi);
        if (margin(g, mid * c, mid * s, &a) >= 0.0)
            lo = mid;
        else
            hi = mid;
    }
    margin(g, hi * c, hi * s, axle);
    return lo;
}

int kcs_gg_compute(kcs_gg_point *points, size_t n, const kcs_vehicle *v, kcs_error *err)
{
    if (n < 4 || n > 3600)
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                             "the g-g diagram needs 4 to 3600 directions (got %zu)", n);
    gg_model g;
    int rc = gg_setup(&g, v, err);
    if (rc)
        return rc;
    const int power = v->drive.layout != KCS_DRIVE_NONE, brakes = v->drive.brake_front_share > 0.0;
    for (size_t k = 0; k < n; k++) {
        const double t = 2.0 * 3.14159265358979323846 * (double)k / (double)n;
        double c = cos(t), s = sin(t);
        if (fabs(c) < 1e-12)
            c = 0.0; /* the pure-ay directions are exactly ax = 0 */
        kcs_gg_point *p = &points[k];
        p->direction_rad = t;
        p->limiting_axle = -1;
        if ((c > 0.0 && !power) || (c < 0.0 && !brakes)) {
            p->ax_mps2 = p->ay_mps2 = NAN;
            continue;
        }
        const double r = gg_radius(&g, c, s, &p->limiting_axle);
        p->ax_mps2 = r * c;
        p->ay_mps2 = r * s;
    }
    return KCS_OK;
}

int kcs_gg_limit_ay(double *ay, int *axle, const kcs_vehicle *v, double ax, kcs_error *err)
{
    gg_model g;
    int rc = gg_setup(&g, v, err);
    if (rc)
        return rc;
    kcs_traction_state ts;
    rc = kcs_traction_state_compute(&ts, v, ax, err);
    if (rc)
        return rc;
    double lo = 0.0, hi = 0.25 * KCS_G_MPS2;
    int a = -1;
    while (hi < 10.0 * KCS_G_MPS2 && margin(&g, ax, hi, &a) >= 0.0) {
        lo = hi;
        hi *= 2.0;
    }
    for (int k = 0; k < 60 && hi - lo > 1e-12 * hi; k++) {
        const double mid = 0.5 * (lo + hi);
        if (margin(&g, ax, mid, &a) >= 0.0)
            lo = mid;
        else
            hi = mid;
    }
    margin(&g, ax, hi, axle);
    *ay = lo;
    return KCS_OK;
}
