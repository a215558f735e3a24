/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the constant-ax sweep (docs/traction.md). The per-wheel model of sweep.c with
 * the traction model of the budget: wheel loads shifted by m ax h / (2 L), each axle's
 * lateral characteristic scaled by its friction-ellipse factor g_i (camber thrust keeps
 * its static value), Fx_f delta at the front axle shared between the axle tyre forces by
 * the yaw balance, and each wheel's Fx_i/2 acting on the patch moved Fy_w / k_lat.
 */
#include <math.h>
#include <string.h>

#include <kcsteer/traction.h>

#include "../base/base.h"
#include "sweep_priv.h"

int kcs_sweep__ax_setup(sweep_ax *s, const kcs_vehicle *v, double ax, kcs_error *err)
{
    memset(s, 0, sizeof *s);
    s->g[0] = s->g[1] = 1.0;
    s->gp[0] = s->gp[1] = 1.0;
    s->kappa_hold = -1.0;
    if (ax == 0.0)
        return KCS_OK;
    kcs_traction_state ts;
    int rc = kcs_traction_state_compute(&ts, v, ax, err);
    if (rc)
        return rc;
    const double L = v->a_m + v->b_m, m = v->mass_kg, g = KCS_G_MPS2;
    const double w0[2] = {m * g * v->b_m / L, m * g * v->a_m / L};
    const double pf = v->front.pneumatic_trail_m, pr = v->rear.pneumatic_trail_m;
    const kcs_axle *axes[2] = {&v->front, &v->rear};
    s->ax = ax;
    for (int i = 0; i < 2; i++) {
        s->g[i] = ts.ellipse[i];
        s->gp[i] = ts.peak[i];
        s->dfz[i] = 0.5 * (ts.load_n[i] - w0[i]);
        const double klat = axes[i]->tyre_lateral_stiffness_n_per_m;
        s->dmz[i] = klat > 0.0 ? 0.5 * ts.fx_n[i] / klat : 0.0;
    }
    s->fxf = ts.fx_n[0];
    s->kf = (L + pr) / (L + pr - pf);
    s->kr = pf / (L + pr - pf);
    s->arm = pf + v->steering.caster_trail_m;
    return KCS_OK;
}

void kcs_sweep__ax_forces(double out[2], const sweep_ax *s, double delta)
{
    out[0] = -s->kf * s->fxf * delta;
    out[1] = s->kr * s->fxf * delta;
}

double kcs_sweep__ax_rack_force(const sweep_ax *s, double yf)
{
    /* Both front wheels' moments dmz yf/2 on the rack, as a force at the trail arm. */
    return s->arm > 0.0 ? yf + s->dmz[0] * yf / s->arm : yf;
}

/*
 * The steer delta of Fx_f delta is a fixed point, delta = G(delta) = L kappa + e_f - e_r at
 * the axle forces it leaves. Under power (Fx_f > 0) a larger delta takes force off the
 * front tyres and puts it on the rear, so e_f falls and e_r rises: h(delta) = delta -
 * G(delta) increases. Below some steer the front cannot give its share; there h is
 * continued with the front slip held at its peak (continuous at that boundary, still
 * increasing), so the root of the continued h exists and the turn exists exactly when the
 * root lies where the front holds. Above some steer the rear saturates (h = +inf there).
 * Close to the limit G falls steeply (the front slip grows like the root of the distance
 * to the peak), so the plain iteration from delta = 0 leaves the range or oscillates:
 * there the root is bracketed and found by regula falsi (Illinois). Braking (Fx_f < 0)
 * raises G with delta and the iteration from 0 climbs to the first root from below, so it
 * alone is used.
 */
typedef struct ax_end {
    double d, h;            ///< steer, h(delta) (+inf: the rear saturates)
    int given;
} ax_end;

typedef struct ax_solve {
    state *st;
    const model *md;
    double A, U, lk, sg;
    int want_peak;
    const state *hint;
    int rc;                 ///< of the last trial
    double g;               ///< G(delta) of the last feasible trial
} ax_solve;

/* The state at @p d with *h set: 0 (a steady state), -1 (the front saturates: h continued
 * with its peak slip; the failed front is not mirrored, so magnitudes), +1 (the rear
 * saturates, h = +inf), 2 no turn at any delta (a wheel lifts, a tyre or the steering). */
static int ax_trial(ax_solve *q, double d, double *h)
{
    double df[2];
    kcs_sweep__ax_forces(df, &q->md->tx, d);
    q->rc = kcs_sweep__eval_forces(q->st, q->md, q->A, q->U, q->want_peak, q->hint, df);
    q->st->delta = d;
    if (q->rc == KCS_OK) {
        q->g = q->lk + q->sg * (q->st->ax[0].eff - q->st->ax[1].eff);
        *h = d - q->g;
        return 0;
    }
    const axle_state *f = &q->st->ax[0];
    const int r = q->st->ax[1].fail;
    if (q->rc != KCS_EINFEASIBLE || q->md->tx.fxf <= 0.0)
        return 2;
    if (f->fail == AXLE_SATURATED && r == AXLE_OK && isfinite(f->peak_slip)) {
        *h = d - (q->lk + (f->peak_slip + f->steer) - q->sg * q->st->ax[1].eff);
        return -1;
    }
    if (r == AXLE_SATURATED && f->fail == AXLE_OK && q->md->tx.kr > 0.0) {
        *h = (double)INFINITY;
        return 1;
    }
    return 2;
}

static void ax_keep(ax_end *lo, ax_end *hi, double d, double h)
{
    ax_end *e = h < 0.0 ? lo : hi;
    e->d = d;
    e->h = h;
    e->given = 1;
}

/* The end of a solve at a trial with *h ~ 0: the turn when the front holds there. */
static int ax_done(const ax_solve *q, int side)
{
    return side == 0 ? KCS_OK : side == 2 ? q->rc : KCS_EINFEASIBLE;
}

static int ax_converged(double d, double h)
{
    return fabs(h) <= 1e-15 * fabs(d - h) + 1e-300; /* the iteration's |G - d| <= 1e-15 |G| */
}

/* Bracket and solve h(delta) = 0 from what the iteration found (Fx_f > 0). */
static int ax_bracket(ax_solve *q, ax_end lo, ax_end hi)
{
    double h;
    int side;
    for (int k = 0; !lo.given && k < 60; k++) {
        const double d = hi.d - 1e-2 * (1.0 + fabs(hi.d)) * ldexp(1.0, k);
        if ((side = ax_trial(q, d, &h)) == 2 || (side != 1 && ax_converged(d, h)))
            return ax_done(q, side);
        ax_keep(&lo, &hi, d, h);
    }
    for (int k = 0; !hi.given && k < 60; k++) {
        const double d = lo.d + 1e-2 * (1.0 + fabs(lo.d)) * ldexp(1.0, k);
        if ((side = ax_trial(q, d, &h)) == 2 || (side != 1 && ax_converged(d, h)))
            return ax_done(q, side);
        ax_keep(&lo, &hi, d, h);
    }
    if (!lo.given || !hi.given)
        return KCS_EINFEASIBLE;
    int last = 0;
    for (int it = 0; it < 400; it++) {
        if (!(hi.d - lo.d > 1e-15 * fmax(fabs(lo.d), fabs(hi.d)) + 1e-300))
            break;
        double d = 0.5 * (lo.d + hi.d);
        if (isfinite(hi.h)) {
            const double rf = lo.d - lo.h * (hi.d - lo.d) / (hi.h - lo.h);
            if (rf > lo.d && rf < hi.d)
                d = rf;
        }
        if ((side = ax_trial(q, d, &h)) == 2 || (side != 1 && ax_converged(d, h)))
            return ax_done(q, side);
        const int now = h < 0.0 ? -1 : 1;
        ax_keep(&lo, &hi, d, h);
        /* Illinois: the end kept twice in a row has its h halved */
        if (now == last && now < 0 && isfinite(hi.h))
            hi.h *= 0.5;
        else if (now == last && now > 0)
            lo.h *= 0.5;
        last = now;
    }
    /* Collapsed to rounding. Next to the front's boundary the feasible h rises like the root
     * of the distance to it, so the interval ends there with h(lo) < 0 on the continued side
     * and h(hi) > 0 by sqrt(eps) on the other: h at the boundary is h(lo) < 0, the root on
     * the side where the front holds, so hi's state is the turn. With hi on the continued
     * side the root is too: no turn. */
    return ax_done(q, ax_trial(q, isfinite(hi.h) ? hi.d : lo.d, &h));
}

int kcs_sweep__eval_near(state *st, const model *md, double A, double U, int want_peak,
                         const state *hint)
{
    if (md->tx.fxf == 0.0) {
        const double df[2] = {0.0, 0.0};
        st->delta = 0.0;
        return kcs_sweep__eval_forces(st, md, A, U, want_peak, hint, df);
    }
    const double a = fabs(A), sg = A < 0.0 ? -1.0 : 1.0;
    /* delta toward the turn of A; a held (left-turn) curvature keeps its sign through A = 0 */
    const double lk = md->tx.kappa_hold >= 0.0 ? sg * md->L * md->tx.kappa_hold
                      : U > 0.0 ? md->L * a / (U * U) : 0.0;
    ax_solve q = {st, md, A, U, lk, sg, want_peak, hint, KCS_OK, 0.0};
    ax_end lo = {0.0, 0.0, 0}, hi = {0.0, 0.0, 0};
    /* The iteration from delta = 0: where it converges, the root (h is monotone). */
    double delta = 0.0, h;
    int side = ax_trial(&q, 0.0, &h);
    for (int it = 0; it < 60 && side == 0; it++) {
        ax_keep(&lo, &hi, delta, h);
        const double dn = q.g;
        if (it > 0 && fabs(dn - delta) <= 1e-15 * fabs(dn) + 1e-300)
            return KCS_OK;
        delta = dn;
        side = ax_trial(&q, delta, &h);
    }
    if (md->tx.fxf < 0.0 || side == 2)
        return q.rc; /* braking: the iteration's own result, as before */
    if (side != 0)
        ax_keep(&lo, &hi, delta, h);
    return ax_bracket(&q, lo, hi);
}
