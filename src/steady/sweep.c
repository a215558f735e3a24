/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: nonlinear quasi-static cornering per wheel, its tangent budget and the ISO
 * 4138 steady-state test procedures (include/kcsteer/sweep.h, docs/sweep.md).
 *
 * Sign convention: ISO 8855, a left turn with A >= 0; forces, slips and steer are
 * magnitudes toward the turn, K&C steer out of the turn and camber leaning out
 * positive; "outer" and "inner" wheels are relative to the turn. A < 0 is evaluated
 * by symmetry (every quantity is odd in A), which the central differences at 0 g use.
 *
 * Algorithm. With the tyre forces acting a constant pneumatic trail behind each axle,
 * the lateral and yaw balance fix the axle forces F_i A before any tyre is known, and
 * with them the roll angle, the wheel loads, the steering-system state (torsion bar,
 * assist, compliance steer) and every K&C steer and camber. What remains is one scalar
 * equation per axle for the shared slip alpha of its two wheels,
 *     S(alpha) = sum_w T(alpha, Fz_w) = F_i A + sum_w Cgam_w gamma_i,
 * closed form for the linear tyre, and for the Magic Formula monotone on [0, alpha*]
 * (alpha* the axle's peak, between the two wheels' peak slips), solved there by Newton's
 * method safeguarded by bisection. The 4x4 system of kcs_reconcile_solve_turn() (GSL hybrids)
 * decouples into these exactly; kcs_reconcile_solve_turn() stays the independent check (tests).
 * A target above S(alpha*) has no balance: that axle saturates. The tangent budget uses
 * the local stiffness dS/dalpha and the load sensitivity sum_w dT/dFz_w dFz_w/dA; the
 * rows are reconciled against Richardson-extrapolated central differences of the solve
 * at fixed speed, as kcs_reconcile_budget() does.
 *
 * Magic Formula (design.h, Pacejka): T = D sin(C atan(B a - E (B a - atan(B a)))),
 * D = mu(Fz) Fz, B = C(Fz)/(C D); its peak is at C atan(phi) = pi/2.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <kcsteer/roll.h>
#include <kcsteer/steering.h>
#include <kcsteer/sweep.h>

#include "../base/base.h"
#include "../model/model.h"

#include "sweep_priv.h"

static void model_setup(model *md, const kcs_vehicle *v)
{
    memset(md, 0, sizeof *md);
    md->v = v;
    md->m = v->mass_kg;
    md->L = v->a_m + v->b_m;
    const double pf = v->front.pneumatic_trail_m, pr = v->rear.pneumatic_trail_m;
    md->F[0] = md->m * (v->b_m + pr) / (md->L + pr - pf);
    md->F[1] = md->m * (v->a_m - pf) / (md->L + pr - pf);
    md->fz0[0] = 0.5 * md->m * v->b_m / md->L * KCS_G_MPS2;
    md->fz0[1] = 0.5 * md->m * v->a_m / md->L * KCS_G_MPS2;
    /* A failed roll solve leaves 0s here; each point's budget reports it at its key. */
    kcs_budget__roll(&md->kp, md->lambda, v, NULL);
    md->ratio = kcs_steering_ratio(&v->steering);
    md->speed_sensitive = v->steering.valve_family_n >= 2 && kcs_steering_assisted(&v->steering);
    kcs_sweep__ax_setup(&md->tx, v, 0.0, NULL);
    const kcs_axle *ax[2] = {&v->front, &v->rear};
    for (int i = 0; i < 2; i++) {
        tyre_model *t = &md->t[i];
        const kcs_magic_formula *mf = &ax[i]->magic_formula;
        t->ax = ax[i];
        t->mf = mf->enabled && mf->peak_friction > 0.0;
        t->C = mf->shape > 0.0 ? mf->shape : 1.3;
        t->E = mf->curvature;
        t->mu0 = mf->peak_friction;
        t->sens = mf->friction_load_sensitivity;
        t->fzn = mf->nominal_load_n > 0.0 ? mf->nominal_load_n : md->fz0[i];
        t->xpeak = t->mf ? kcs_sweep__mf_peak_x(t->C, t->E) : (double)INFINITY;
        t->g = t->gp = 1.0;
        md->any_mf |= t->mf;
    }
}

/* One axle at |A| = a with axle-force offset @p dforce and per-wheel aligning moments
 * mz[2] (kcsteer sign): the K&C steer (without the steering compliance) and camber, the
 * loads and the tyres. Returns KCS_OK or KCS_EINFEASIBLE. */
static int axle_at(axle_state *s, const model *md, int i, double a, double dforce, double phi,
                   const double mz[2], int want_peak, const axle_state *hint)
{
    const kcs_axle *ax = i ? &md->v->rear : &md->v->front;
    s->fail = AXLE_OK;
    s->force = md->F[i] * a + dforce;
    s->a_abs = a;
    /* The K&C tables are per wheel for parallel moments: the pair's mean is that part. */
    const double fw = 0.5 * s->force, mzm = 0.5 * (mz[0] + mz[1]);
    double d_;
    s->steer = kcs_budget__kc(ax->roll_steer, &ax->roll_steer_table, phi, &d_) +
               kcs_budget__kc(ax->lateral_force_steer_rad_per_n, &ax->lateral_force_steer_table, fw, &d_) +
               kcs_budget__kc(ax->aligning_torque_steer_rad_per_nm, &ax->aligning_torque_steer_table,
                              mzm, &d_);
    s->camber = kcs_budget__kc(ax->roll_camber, &ax->roll_camber_table, phi, &d_) +
                kcs_budget__kc(ax->lateral_force_camber_rad_per_n, &ax->lateral_force_camber_table, fw, &d_) +
                kcs_budget__kc(ax->aligning_torque_camber_rad_per_nm, &ax->aligning_torque_camber_table,
                               mzm, &d_);
    s->fz[0] = md->fz0[i] + md->tx.dfz[i] + md->lambda[i] * a;
    s->fz[1] = md->fz0[i] + md->tx.dfz[i] - md->lambda[i] * a;
    s->peak = (double)INFINITY;
    s->peak_slip = (double)NAN;
    s->grip = (double)INFINITY;
    s->mz[0] = mz[0];
    s->mz[1] = mz[1];
    if (!(s->fz[1] > 0.0)) {
        s->fail = AXLE_LIFT;
        return KCS_EINFEASIBLE;
    }
    /* camber thrust at the loads without the longitudinal transfer (docs/traction.md) */
    s->thrust[0] = kcs_sweep__camber_c(ax, s->fz[0] - md->tx.dfz[i]) * s->camber;
    s->thrust[1] = kcs_sweep__camber_c(ax, s->fz[1] - md->tx.dfz[i]) * s->camber;
    kcs_sweep__axle_tyres(s, &md->t[i], md->lambda[i], want_peak, hint);
    return s->fail ? KCS_EINFEASIBLE : KCS_OK;
}

/*
 * The steady state at ay A (any sign) and speed U, with axle-force offsets dforce (the
 * lateral part of a front longitudinal force). Returns KCS_OK, KCS_EINFEASIBLE (an axle's
 * fail is set; both axles are always evaluated) or KCS_ENUMERIC (steering).
 *
 * Without a property file each wheel's aligning moment is the constant trail (and the
 * tractive force's patch moment) times its share of the axle force. With one, it is the
 * file's Mz at the wheel's slip and load, which moves the camber (aligning-torque camber)
 * and so the slip: a fixed point, a contraction by the small aligning-torque camber
 * gradient, iterated to 1e-12 N*m.
 */
int kcs_sweep__eval_forces(state *st, const model *md, double A, double U, int want_peak,
                           const state *hint, const double dforce[2])
{
    const kcs_vehicle *v = md->v;
    const double a = fabs(A), sg = A < 0.0 ? -1.0 : 1.0;
    st->roll = md->kp * a;
    /* The driveshafts' moment on each front wheel (torque steer, docs/traction.md): its
     * change with roll only; the straight-running pull is not mirrored in |ay|. */
    const double mts = md->tx.fxf > 0.0 ? kcs_traction__shaft_moment(v, md->tx.fxf, st->roll) -
                                              kcs_traction__shaft_moment(v, md->tx.fxf, 0.0)
                                        : 0.0;
    int rc = KCS_OK;
    for (int i = 0; i < 2; i++) {
        const kcs_axle *ax = i ? &v->rear : &v->front;
        axle_state *s = &st->ax[i];
        const axle_state *h = hint ? &hint->ax[i] : NULL;
        const double mz0 = (ax->pneumatic_trail_m + md->tx.dmz[i]) * (0.5 * (md->F[i] * a + dforce[i]));
        const double mzs = i == 0 ? mts : 0.0;
        double mz[2] = {mz0 + mzs, mz0 + mzs};
        int r = axle_at(s, md, i, a, dforce[i], st->roll, mz, want_peak, h);
        for (int it = 0; ax->tyre_mf && !r && it < 50; it++) {
            double nz[2], dz = 0.0;
            for (int w = 0; w < 2; w++) {
                nz[w] = kcs_sweep__mf_mz(ax->tyre_mf, s->fz[w], s->slip) +
                        md->tx.dmz[i] * (0.5 * s->force) + mzs;
                dz = fmax(dz, fabs(nz[w] - mz[w]));
            }
            if (dz <= 1e-12 * (1.0 + fabs(nz[0]) + fabs(nz[1])))
                break;
            mz[0] = nz[0];
            mz[1] = nz[1];
            r = axle_at(s, md, i, a, dforce[i], st->roll, mz, want_peak, h);
        }
        if (r)
            rc = r;
    }
    /* The kingpin moment M = Mz_f + Fyf t_c; kcs_steering_solve() forms it as F (p_f + t_c),
     * so with the file's moments it gets the force that gives the same M. */
    const double yf = md->F[0] * a + dforce[0];
    const double arm = v->front.pneumatic_trail_m + v->steering.caster_trail_m;
    double rack = kcs_sweep__ax_rack_force(&md->tx, yf) + (arm > 0.0 ? 2.0 * mts / arm : 0.0);
    if (v->front.tyre_mf && st->ax[0].fail == AXLE_OK && arm != 0.0)
        rack = (st->ax[0].mz[0] + st->ax[0].mz[1] + yf * v->steering.caster_trail_m) / arm;
    if (kcs_steering_solve(&st->sp, v, rack, U, NULL) != KCS_OK)
        return KCS_ENUMERIC;
    st->ax[0].steer += st->sp.compliance_steer_rad;
    for (int i = 0; i < 2; i++) {
        axle_state *s = &st->ax[i];
        if (s->fail)
            continue;
        s->eff = s->slip + s->steer;
        if (sg < 0.0) {
            s->force = -s->force;
            s->steer = -s->steer;
            s->camber = -s->camber;
            s->slip = -s->slip;
            s->eff = -s->eff;
            for (int w = 0; w < 2; w++) {
                s->thrust[w] = -s->thrust[w];
                s->fy[w] = -s->fy[w];
                s->mz[w] = -s->mz[w];
            }
        }
    }
    if (sg < 0.0)
        st->roll = -st->roll;
    return rc;
}

static int eval(state *st, const model *md, double A, double U, int want_peak)
{
    return kcs_sweep__eval_near(st, md, A, U, want_peak, NULL);
}

void kcs_sweep__setup(model *md, const kcs_vehicle *v)
{
    model_setup(md, v);
}

int kcs_sweep__eval(state *st, const model *md, double A, double U)
{
    return eval(st, md, A, U, 0);
}

/* An error message for a failed axle. */
static int axle_error(kcs_error *err, const model *md, const state *st, double A)
{
    for (int i = 0; i < 2; i++) {
        const axle_state *s = &st->ax[i];
        const char *name = i ? "rear" : "front";
        switch (s->fail) {
        case AXLE_LIFT:
            return kcs_error_set(err, KCS_EINFEASIBLE, (kcs_srcloc){0},
                                 "the inner %s wheel is unloaded at %.3f g (load transfer %.0f N per "
                                 "g per wheel, static load %.0f N)",
                                 name, A / KCS_G_MPS2, md->lambda[i] * KCS_G_MPS2, md->fz0[i]);
        case AXLE_SATURATED:
            return kcs_error_set(err, KCS_EINFEASIBLE, (kcs_srcloc){0},
                                 "no steady state at %.3f g: the %s tyres cannot give the %.0f N the "
                                 "axle needs (at most %.0f N): %s",
                                 A / KCS_G_MPS2, name, s->force, s->peak,
                                 i ? "limit oversteer (spin)" : "limit understeer (plough)");
        case AXLE_BAD_TYRE:
            kcs_error_set(err, KCS_ENUMERIC, (kcs_srcloc){0},
                          "%s tyre cornering stiffness or peak force is not positive at %.3f g "
                          "(wheel loads %.0f N and %.0f N)",
                          name, A / KCS_G_MPS2, s->fz[0], s->fz[1]);
            /* At 0 g nothing but the design's tyre can be the cause: name it (bad input). */
            if (A == 0.0) {
                kcs_error_key(err, name, "tyre.cornering_stiffness", "vehicle.mass");
                if (err)
                    err->code = KCS_ERANGE;
                return KCS_ERANGE;
            }
            return KCS_ENUMERIC;
        default: break;
        }
    }
    return kcs_error_set(err, KCS_ENUMERIC, (kcs_srcloc){0},
                         "the steering system has no solution at %.3f g", A / KCS_G_MPS2);
}

/* Where the test puts the speed for an ay (for the K tangent along the test path). */
typedef struct path {
    kcs_sweep_test test;
    double radius, speed, delta;    ///< the test's fixed value
    double speed_max;
} path;

/* Constant steer: the speed at which delta(A, U) = L A / U^2 + g(A, U) equals p->delta.
 * Returns KCS_OK, KCS_EINFEASIBLE (tyres; st tells), KCS_ERANGE (no speed: steer stop),
 * KCS_ENOCONVERGE, KCS_ENUMERIC. */
static int steer_speed(double *u_out, state *st, const model *md, const path *p, double A,
                       double u_guess)
{
    double u = u_guess > 0.0 ? u_guess : KCS_REFERENCE_SPEED_MPS;
    for (int it = 0; it < 100; it++) {
        int rc = eval(st, md, A, u, 0);
        if (rc)
            return rc;
        const double den = p->delta - (st->ax[0].eff - st->ax[1].eff);
        if (!(den > 0.0))
            return KCS_ERANGE;
        const double un = sqrt(md->L * A / den);
        if (!md->speed_sensitive || fabs(un - u) <= 1e-13 * un || un > 10.0 * p->speed_max) {
            *u_out = un;
            return KCS_OK;
        }
        u = un;
    }
    return KCS_ENOCONVERGE;
}

static int path_speed(double *u, state *st, const model *md, const path *p, double A, double u_guess)
{
    switch (p->test) {
    case KCS_TEST_CONSTANT_RADIUS: *u = sqrt(fabs(A) * p->radius); return KCS_OK;
    case KCS_TEST_CONSTANT_SPEED: *u = p->speed; return KCS_OK;
    case KCS_TEST_CONSTANT_STEER:
    default: {
        if (A == 0.0) {
            *u = 0.0;
            return KCS_OK;
        }
        int rc = steer_speed(u, st, md, p, fabs(A), u_guess);
        return rc;
    }
    }
}

/* delta - L/R = e_f - e_r at A and speed U (U < 0: follow the test path). */
static int eff_diff(double *out, double ef_er[2], const model *md, const path *p, double A, double U,
                    double u_guess, const state *hint)
{
    state st;
    int rc;
    if (U < 0.0) {
        rc = path_speed(&U, &st, md, p, A, u_guess);
        if (rc)
            return rc;
    }
    rc = kcs_sweep__eval_near(&st, md, A, U, 0, hint);
    if (rc)
        return rc;
    if (ef_er) {
        ef_er[0] = st.ax[0].eff;
        ef_er[1] = st.ax[1].eff;
    }
    *out = st.ax[0].eff - st.ax[1].eff;
    return KCS_OK;
}

/* Richardson-extrapolated central differences (h, h/2, h/4) of e_f, e_r and e_f - e_r
 * at fixed speed U (U >= 0) or along the test path (U < 0). */
static int slopes(double out[3], const model *md, const path *p, double A, double U, double h,
                  double u_guess, const state *hint)
{
    double d[3][3];
    for (int k = 0; k < 3; k++) {
        const double hk = h / (double)(1 << k);
        double hi[2], lo[2], dh, dl;
        int rc = eff_diff(&dh, hi, md, p, A + hk, U, u_guess, hint);
        if (!rc)
            rc = eff_diff(&dl, lo, md, p, A - hk, U, u_guess, hint);
        if (rc)
            return rc;
        d[k][0] = (hi[0] - lo[0]) / (2.0 * hk);
        d[k][1] = (hi[1] - lo[1]) / (2.0 * hk);
        d[k][2] = (dh - dl) / (2.0 * hk);
    }
    /* The O(h) and O(h^2) terms: O(h) where a table knot or the odd extension at 0
     * breaks smoothness (see kcs_reconcile_budget()). */
    for (int i = 0; i < 3; i++) {
        double ra = 2.0 * d[1][i] - d[0][i], rb = 2.0 * d[2][i] - d[1][i];
        out[i] = (4.0 * rb - ra) / 3.0;
    }
    return KCS_OK;
}

/* One point: the solve, the budget, the reconciliation. @p p may be NULL (fixed speed). */
static int point_at(kcs_sweep_point *out, const model *md, const path *p, double A, double kappa,
                    double U, double h, kcs_error *err)
{
    const kcs_vehicle *v = md->v;
    /* At ax != 0 delta holds L kappa (the 0 g point of a constant-radius test is at U = 0),
     * and the budget is the constant-radius gradient: differences at that kappa. */
    model held = *md;
    held.tx.kappa_hold = kappa;
    state st;
    int rc = eval(&st, &held, A, U, 1);
    if (rc)
        return axle_error(err, md, &st, A);
    memset(out, 0, sizeof *out);
    out->ay_mps2 = A;
    out->speed_mps = U;
    out->curvature_per_m = kappa;
    out->radius_m = kappa > 0.0 ? 1.0 / kappa : (double)INFINITY;
    const double ef = st.ax[0].eff, er = st.ax[1].eff;
    out->ackermann_steer_rad = md->L * kappa;
    out->steer_rad = md->L * kappa + ef - er;
    out->handling_rad = out->ackermann_steer_rad - out->steer_rad;
    out->rack_steer_rad = out->steer_rad - st.sp.compliance_steer_rad;
    out->steering_wheel_angle_rad = md->ratio > 0.0 ? md->ratio * out->steer_rad : (double)NAN;
    out->sideslip_rad = v->b_m * kappa - er;
    out->roll_rad = st.roll;
    for (int i = 0; i < 2; i++) {
        const axle_state *s = &st.ax[i];
        for (int w = 0; w < 2; w++) {
            out->wheel_load_n[2 * i + w] = s->fz[w];
            out->wheel_force_n[2 * i + w] = s->fy[w];
        }
        out->axle_force_n[i] = s->force;
        out->peak_force_n[i] = s->peak;
        out->slip_rad[i] = s->slip;
        out->kc_steer_rad[i] = s->steer;
        out->camber_rad[i] = s->camber;
        out->effective_slip_rad[i] = s->eff;
        out->tangent_stiffness_n_per_rad[i] = s->ct;
    }
    out->torsion_bar_torque_nm = st.sp.torsion_bar_torque_nm;
    out->steering_wheel_torque_nm = st.sp.steering_wheel_torque_nm;
    out->assist_pressure_pa = st.sp.assist_pressure_pa;

    /* The tangent budget: the core calculator's own rows for linear tyres. */
    kcs_budget b, lin;
    if (md->any_mf) {
        const double ct[2] = {st.ax[0].ct, st.ax[1].ct}, xlt[2] = {st.ax[0].xlt, st.ax[1].xlt};
        /* at ax != 0 at the point's own steer, with the traction rows at this tangent */
        rc = kcs_budget__tangent_ax_turn(&b, v, A, md->tx.ax, out->steer_rad, U, ct, xlt, err);
        if (rc)
            return rc;
        /* The saturation: the tangent's load_transfer row beyond the linear tyre's, whose
         * load shift and combined slip (at ax) are rows of their own. */
        int lin_ok = kcs_budget__compute_ax_turn(&lin, v, A, md->tx.ax, out->steer_rad, U, 0,
                                                 NULL) == KCS_OK;
        for (int i = 0; i < 2; i++) {
            const double *row = i ? b.rear : b.front, *lrow = i ? lin.rear : lin.front;
            const double *lt = i ? lin.traction_rear : lin.traction_front;
            const double linear = lrow[KCS_ROW_LOAD_TRANSFER] +
                                  (md->tx.ax != 0.0 ? lt[KCS_TROW_LONGITUDINAL_LOAD_TRANSFER] +
                                                          lt[KCS_TROW_COMBINED_SLIP] : 0.0);
            out->saturation_rad_per_mps2[i] =
                !md->t[i].mf ? 0.0 : (lin_ok ? row[KCS_ROW_LOAD_TRANSFER] - linear : (double)NAN);
        }
    } else {
        /* at the point's own steer: the front force F_f A - k_f Fx_f delta (docs/traction.md) */
        rc = kcs_budget__compute_ax_turn(&b, v, A, md->tx.ax, out->steer_rad, U, 0, err);
        if (rc)
            return rc;
    }
    if (md->tx.ax != 0.0) {
        memcpy(out->traction_front, b.traction_front, sizeof out->traction_front);
        memcpy(out->traction_rear, b.traction_rear, sizeof out->traction_rear);
    }
    out->ax_mps2 = md->tx.ax;
    memcpy(out->front, b.front, sizeof out->front);
    memcpy(out->rear, b.rear, sizeof out->rear);
    out->df_rad_per_mps2 = b.df_rad_per_mps2;
    out->dr_rad_per_mps2 = b.dr_rad_per_mps2;
    out->k_rad_per_mps2 = b.k_rad_per_mps2;

    /* Reconciliation at fixed speed. Near the limit the slip grows like the square root
     * of the distance d to it, so the differences converge only for h << d: the step
     * shrinks until A + 16 h exists (h <= d/16). */
    state probe;
    for (int k = 0;
         k < 30 && kcs_sweep__eval_near(&probe, &held, A + 16.0 * h, U, 0, &st) != KCS_OK; k++)
        h *= 0.25;
    double num[3];
    rc = slopes(num, &held, p, A, U, h, U, &st);
    if (rc)
        return kcs_error_set(err, KCS_ENUMERIC, (kcs_srcloc){0},
                             "the central differences about %.4f g left the model", A / KCS_G_MPS2);
    out->df_numeric_rad_per_mps2 = num[0];
    out->dr_numeric_rad_per_mps2 = num[1];
    out->k_numeric_rad_per_mps2 = num[2];
    const double scale = fmax(fabs(b.df_rad_per_mps2), fabs(b.dr_rad_per_mps2));
    out->residual = fmax(fabs(num[0] - b.df_rad_per_mps2), fabs(num[1] - b.dr_rad_per_mps2)) / scale;
    /* K along the test path: differs from the fixed-speed slope only with a
     * speed-indexed assist in a test where the speed changes with ay. */
    out->k_tangent_rad_per_mps2 = num[2];
    /* At 0 g of a constant-radius test at ax != 0 the rack carries the front force of
     * Fx_f delta, so a speed-sensitive assist makes e(0, U) depend on U, and along the
     * test (U = sqrt(ay R)) the slope has (de/dU) R/(2U), unbounded as ay -> 0: no path
     * tangent exists there. The point keeps the fixed-speed gradient (U = 0), the budget's
     * K; the central difference about 0 g (equal speeds either side) is that gradient
     * plus rounding (docs/traction.md). */
    const int no_path_tangent = A == 0.0 && md->tx.fxf != 0.0 && p &&
                                p->test == KCS_TEST_CONSTANT_RADIUS;
    if (p && !no_path_tangent &&
        ((md->speed_sensitive && p->test != KCS_TEST_CONSTANT_SPEED) ||
         (md->tx.fxf != 0.0 && p->test != KCS_TEST_CONSTANT_RADIUS))) {
        /* On the constant-radius path the curvature is held too: with L/R free to follow
         * A/U^2, delta at A - h < 0 is the mirrored turn, whose e = e_f - e_r is not the
         * continuation of e(A) when e(0) != 0 under power (Fx_f delta), and the difference
         * about 0 g blew up. Held, delta stays L/R through A = 0 as in `held`. */
        const model *pm = p->test == KCS_TEST_CONSTANT_RADIUS ? &held : md;
        double pathk[3];
        if (slopes(pathk, pm, p, A, p->test == KCS_TEST_CONSTANT_SPEED ? U : -1.0, h, U, &st) == KCS_OK)
            out->k_tangent_rad_per_mps2 = pathk[2];
    }
    /* (delta - L/R)/ay has no value at 0 g when delta(0) != L/R (under power: Fx_f delta
     * needs a front slip with no ay): NaN, printed as undefined. */
    out->k_secant_rad_per_mps2 = A > 0.0          ? (ef - er) / A
                                 : ef - er == 0.0 ? out->k_tangent_rad_per_mps2
                                                  : (double)NAN;
    out->speed_gradient_rad_per_mps2 =
        U > 0.0 ? md->L / (U * U) + out->k_tangent_rad_per_mps2 : (double)INFINITY;
    return KCS_OK;
}

const char *kcs_sweep_test_name(kcs_sweep_test test)
{
    switch (test) {
    case KCS_TEST_CONSTANT_RADIUS: return "constant-radius";
    case KCS_TEST_CONSTANT_SPEED: return "constant-speed";
    case KCS_TEST_CONSTANT_STEER: return "constant-steer";
    default: return "unknown";
    }
}

const char *kcs_sweep_stop_name(kcs_sweep_stop stop)
{
    static const char *const names[] = {"ay-max", "saturation", "wheel-lift", "steer",
                                        "speed",  "domain",     "capacity"};
    return (unsigned)stop < sizeof names / sizeof names[0] ? names[stop] : "unknown";
}

int kcs_sweep_saturating(const kcs_vehicle *v)
{
    return (v->front.magic_formula.enabled && v->front.magic_formula.peak_friction > 0.0) ||
           (v->rear.magic_formula.enabled && v->rear.magic_formula.peak_friction > 0.0);
}

static double resolved_ay_max(const kcs_vehicle *v, const kcs_sweep_options *o)
{
    if (o->ay_max_mps2 > 0.0)
        return o->ay_max_mps2;
    return (kcs_sweep_saturating(v) ? 1.5 : 0.8) * KCS_G_MPS2;
}

static size_t grid_points(double ay_max, double step)
{
    const double n = floor(ay_max / step * (1.0 + 1e-12));
    return n < 1e7 ? (size_t)n + 1 : 0;
}

size_t kcs_sweep_capacity(const kcs_vehicle *v, const kcs_sweep_options *opt)
{
    if (!v || !opt || !(opt->ay_step_mps2 > 0.0) || !isfinite(opt->ay_max_mps2))
        return 0;
    return grid_points(resolved_ay_max(v, opt), opt->ay_step_mps2);
}

int kcs_sweep_point_compute(kcs_sweep_point *out, const kcs_vehicle *v, double A, double R,
                            double U, double h, kcs_error *err)
{
    if (!out || !v)
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "invalid argument: NULL");
    if (!(A >= 0.0) || !isfinite(A) || !(R > 0.0) || !(U >= 0.0) || !isfinite(U))
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                             "need ay >= 0, radius > 0 and speed >= 0 (got %g m/s^2, %g m, %g m/s)",
                             A, R, U);
    model md;
    model_setup(&md, v);
    return point_at(out, &md, NULL, A, 1.0 / R, U, h > 0.0 ? h : 0.002, err);
}

int kcs_sweep_point_compute_ax(kcs_sweep_point *out, const kcs_vehicle *v, double A, double ax,
                               double R, double U, double h, kcs_error *err)
{
    if (!out || !v || !(A >= 0.0) || !isfinite(A) || !(R > 0.0) || !(U >= 0.0) || !isfinite(U))
        return kcs_sweep_point_compute(out, v, A, R, U, h, err);
    model md;
    model_setup(&md, v);
    int rc = kcs_sweep__ax_setup(&md.tx, v, ax, err);
    if (rc)
        return rc;
    md.t[0].g = md.tx.g[0];
    md.t[1].g = md.tx.g[1];
    md.t[0].gp = md.tx.gp[0];
    md.t[1].gp = md.tx.gp[1];
    return point_at(out, &md, NULL, A, 1.0 / R, U, h > 0.0 ? h : 0.002, err);
}

/* Largest A in [lo, hi] where ok() holds, ok(lo) true and ok(hi) false. */
typedef struct limit_probe {
    const model *md;
    const path *p;
    double u;              ///< speed for the constant-steer condition
    int axle;              ///< -1: both axles and the steer condition; 0/1: that axle only
} limit_probe;

static int probe_ok(const limit_probe *q, double A)
{
    state st;
    int rc = eval(&st, q->md, A, q->u, 0);
    if (q->axle >= 0)
        return st.ax[q->axle].fail == AXLE_OK;
    if (rc)
        return 0;
    if (q->p->test == KCS_TEST_CONSTANT_STEER)
        return q->p->delta - (st.ax[0].eff - st.ax[1].eff) > 0.0;
    return 1;
}

static double bisect_limit(const limit_probe *q, double lo, double hi)
{
    for (int it = 0; it < 200 && hi - lo > 1e-13 * hi; it++) {
        double mid = 0.5 * (lo + hi);
        if (probe_ok(q, mid))
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/* The sweep ended physically between A_prev (ok) and A (not): find where and why. */
static void find_limit(kcs_sweep_summary *sum, const model *md, const path *p, double a_prev,
                       double A, double u)
{
    limit_probe q = {md, p, u, -1};
    state st;
    eval(&st, md, A, u, 0);
    double best = (double)INFINITY;
    int axle = -1, kind = AXLE_OK;
    for (int i = 0; i < 2; i++) {
        if (st.ax[i].fail == AXLE_OK)
            continue;
        q.axle = i;
        double lim = bisect_limit(&q, a_prev, A);
        if (lim < best) {
            best = lim;
            axle = i;
            state s2;
            eval(&s2, md, fmin(A, lim * (1.0 + 1e-9) + 1e-12), u, 0);
            kind = s2.ax[i].fail != AXLE_OK ? s2.ax[i].fail : st.ax[i].fail;
        }
    }
    if (p->test == KCS_TEST_CONSTANT_STEER) {
        q.axle = -1;
        double lim = bisect_limit(&q, a_prev, fmin(A, best));
        if (lim < best * (1.0 - 1e-9) || axle < 0) {
            best = lim;
            axle = -1;
            kind = AXLE_OK;
        }
    }
    sum->limit_ay_mps2 = best;
    sum->limiting_axle = axle;
    const char *name = axle == 1 ? "rear" : "front";
    if (axle < 0) {
        sum->stop = KCS_SWEEP_STOP_STEER;
        snprintf(sum->message, sizeof sum->message,
                 "a steering-wheel angle of %.2f deg holds at most %.4f g at any speed (the "
                 "speed needed grows without bound toward it: understeer)",
                 p->delta * md->ratio * KCS_DEG_PER_RAD, best / KCS_G_MPS2);
    } else if (kind == AXLE_LIFT) {
        sum->stop = KCS_SWEEP_STOP_WHEEL_LIFT;
        snprintf(sum->message, sizeof sum->message,
                 "the inner %s wheel unloads at %.4f g (load transfer %.0f N per g per wheel, "
                 "static load %.0f N)%s",
                 name, best / KCS_G_MPS2, md->lambda[axle] * KCS_G_MPS2, md->fz0[axle],
                 md->t[axle].mf ? "" : "; the linear tyres have no grip limit of their own");
    } else if (kind == AXLE_SATURATED) {
        sum->stop = KCS_SWEEP_STOP_SATURATION;
        snprintf(sum->message, sizeof sum->message,
                 "the %s axle saturates first, at %.4f g: %s", name, best / KCS_G_MPS2,
                 axle == 0 ? "limit understeer (plough): the front tyres cannot give more force"
                           : "limit oversteer (spin): the rear tyres cannot give more force");
    } else {
        sum->stop = KCS_SWEEP_STOP_DOMAIN;
        snprintf(sum->message, sizeof sum->message,
                 "the %s tyre model leaves its domain at %.4f g (stiffness or peak force not "
                 "positive)",
                 name, best / KCS_G_MPS2);
    }
}

int kcs_sweep_compute(kcs_sweep_point *points, size_t cap, kcs_sweep_summary *sum,
                      const kcs_vehicle *v, const kcs_sweep_options *o, kcs_error *err)
{
    if (!points || !sum || !v || !o || cap == 0)
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                             "invalid argument: NULL pointer or no room for points");
    if (o->version != 1)
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                             "sweep options version %d (expected 1: use KCS_SWEEP_OPTIONS_INIT)",
                             o->version);
    if (!(o->ay_step_mps2 > 0.0) || !(o->ay_max_mps2 >= 0.0) || !isfinite(o->ay_max_mps2) ||
        !(o->speed_max_mps > 0.0) || !(o->diff_step_mps2 >= 0.0))
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                             "need ay step > 0, ay max >= 0, maximum speed > 0");
    model md;
    model_setup(&md, v);
    int arc = kcs_sweep__ax_setup(&md.tx, v, o->ax_mps2, err);
    if (arc)
        return arc;
    md.t[0].g = md.tx.g[0];
    md.t[1].g = md.tx.g[1];
    md.t[0].gp = md.tx.gp[0];
    md.t[1].gp = md.tx.gp[1];
    memset(sum, 0, sizeof *sum);
    sum->test = o->test;
    sum->limiting_axle = -1;
    sum->limit_ay_mps2 = (double)NAN;
    sum->radius_m = sum->speed_mps = sum->steering_wheel_angle_rad = (double)NAN;
    sum->ay_max_mps2 = resolved_ay_max(v, o);
    sum->ay_step_mps2 = o->ay_step_mps2;
    path p = {o->test, o->radius_m, o->speed_mps, 0.0, o->speed_max_mps};
    switch (o->test) {
    case KCS_TEST_CONSTANT_RADIUS:
        if (!(o->radius_m > 0.0) || !isfinite(o->radius_m))
            return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "radius must be > 0 (got %g m)",
                                 o->radius_m);
        sum->radius_m = o->radius_m;
        break;
    case KCS_TEST_CONSTANT_SPEED:
        if (!(o->speed_mps > 0.0) || !isfinite(o->speed_mps))
            return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "speed must be > 0 (got %g m/s)",
                                 o->speed_mps);
        sum->speed_mps = o->speed_mps;
        break;
    case KCS_TEST_CONSTANT_STEER:
        if (!(md.ratio > 0.0))
            return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                                 "the constant-steer test needs the steering ratio (steering.ratio)");
        if (o->steering_wheel_angle_rad > 0.0) {
            p.delta = o->steering_wheel_angle_rad / md.ratio;
        } else {
            if (!(o->radius_m > 0.0) || !isfinite(o->radius_m))
                return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                                     "need a steering-wheel angle > 0 or a radius > 0");
            p.delta = md.L / o->radius_m;
        }
        sum->steering_wheel_angle_rad = p.delta * md.ratio;
        break;
    default:
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "unknown test %d", (int)o->test);
    }
    const double h = o->diff_step_mps2 > 0.0 ? o->diff_step_mps2 : 0.002;
    const size_t n_grid = grid_points(sum->ay_max_mps2, o->ay_step_mps2);
    if (n_grid == 0)
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "too many sweep points");
    sum->stop = KCS_SWEEP_STOP_AY_MAX;
    double u_prev = 0.0, a_prev = 0.0;
    size_t n = 0;
    for (size_t k = 0; k < n_grid; k++) {
        const double A = (double)k * o->ay_step_mps2;
        if (kcs__check_stop(err)) /* a load through a pointer: poll at every point */
            return KCS_EINTR;
        if (n == cap) {
            sum->stop = KCS_SWEEP_STOP_CAPACITY;
            snprintf(sum->message, sizeof sum->message,
                     "the point array is full after %zu points (%.4f g)", n, a_prev / KCS_G_MPS2);
            break;
        }
        double U = 0.0, kappa = 0.0;
        state st;
        int rc = KCS_OK;
        switch (o->test) {
        case KCS_TEST_CONSTANT_RADIUS:
            kappa = 1.0 / o->radius_m;
            U = sqrt(A * o->radius_m);
            break;
        case KCS_TEST_CONSTANT_SPEED:
            U = o->speed_mps;
            kappa = A / (U * U);
            break;
        case KCS_TEST_CONSTANT_STEER:
        default:
            if (k == 0) {
                kappa = p.delta / md.L;
                break;
            }
            rc = steer_speed(&U, &st, &md, &p, A, u_prev);
            kappa = rc == KCS_OK && U > 0.0 ? A / (U * U) : 0.0;
            break;
        }
        if (rc == KCS_EINFEASIBLE || rc == KCS_ERANGE) {
            if (k == 0)
                return axle_error(err, &md, &st, A);
            find_limit(sum, &md, &p, a_prev, A, u_prev);
            break;
        }
        if (rc == KCS_OK && U > o->speed_max_mps) {
            sum->stop = KCS_SWEEP_STOP_SPEED;
            snprintf(sum->message, sizeof sum->message,
                     "the test needs more than %.1f m/s (%.0f km/h) beyond %.4f g", o->speed_max_mps,
                     o->speed_max_mps * 3.6, a_prev / KCS_G_MPS2);
            break;
        }
        kcs_error e2;
        if (rc == KCS_OK) {
            rc = point_at(&points[n], &md, &p, A, kappa, U, h, &e2);
            if (rc == KCS_EINFEASIBLE && k > 0) {
                find_limit(sum, &md, &p, a_prev, A, u_prev);
                break;
            }
        } else
            rc = kcs_error_set(&e2, rc, (kcs_srcloc){0},
                               "the constant-steer speed iteration did not converge at %.4f g",
                               A / KCS_G_MPS2);
        if (rc) {
            if (k == 0) {
                if (err)
                    *err = e2;
                return rc;
            }
            sum->stop = KCS_SWEEP_STOP_DOMAIN;
            snprintf(sum->message, sizeof sum->message, "%s", e2.message);
            break;
        }
        if (points[n].residual > sum->max_residual || !isfinite(points[n].residual))
            sum->max_residual = points[n].residual;
        n++;
        a_prev = A;
        u_prev = U;
    }
    sum->n_points = n;
    if (sum->stop == KCS_SWEEP_STOP_AY_MAX)
        snprintf(sum->message, sizeof sum->message,
                 "reached the last lateral acceleration asked for (%.4f g)", a_prev / KCS_G_MPS2);
    return KCS_OK;
}
