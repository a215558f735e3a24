/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the steady turn of the linear K&C model solved numerically (GSL hybrid
 * Powell), and the budget reconciliation built on it. Sign convention: ISO 8855, a
 * left turn with A > 0; effective slips and steer out of the turn are positive.
 * Unknowns are scaled to order one: beta, delta (rad), Fyf/(m g), Fyr/(m g); the steering
 * system (rack balance, torsion bar, column, gear) follows from the front force.
 */
#include <math.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>
#include <gsl/gsl_vector.h>

#include <kcsteer/reconcile.h>
#include <kcsteer/steering.h>

#include "../base/base.h"
#include "../model/model.h"

typedef struct problem {
    const kcs_vehicle *v;
    double A, R, kp;
    axle_work f, r;
    double speed;       ///< forward speed, for speed-sensitive assist
    double fxf;         ///< front axle longitudinal force (docs/traction.md), N
    double dmz[2];      ///< aligning moment per wheel per unit axle force from Fx (m)
} problem;

static int equations(const gsl_vector *x, void *params, gsl_vector *res)
{
    const problem *pb = params;
    const kcs_vehicle *v = pb->v;
    const double m = v->mass_kg, mg = m * KCS_G_MPS2, L = v->a_m + v->b_m;
    const double beta = gsl_vector_get(x, 0), delta = gsl_vector_get(x, 1);
    const double fyf = gsl_vector_get(x, 2) * mg, fyr = gsl_vector_get(x, 3) * mg;
    const double phi = pb->kp * pb->A;
    const kcs_axle *F = &v->front, *Rr = &v->rear;
    const double pf = F->pneumatic_trail_m, pr = Rr->pneumatic_trail_m;

    /* Steering compliance with the wheel held, at this front force (steering.h). */
    kcs_steering_point sp;
    const double arm = pf + v->steering.caster_trail_m; /* Fx's moment as an equivalent force */
    /* The driveshaft moment (torque steer) acts on both wheels and on the rack like Mz. */
    const double mts = pb->fxf > 0.0 ? kcs_traction__shaft_moment(v, pb->fxf, phi) : 0.0;
    const double fsteer = fyf + (arm > 0.0 ? 2.0 * (pb->dmz[0] * fyf + mts) / arm : 0.0);
    if (kcs_steering_solve(&sp, v, fsteer, pb->speed, NULL) != KCS_OK)
        return GSL_EBADFUNC;
    const double steer_comp = sp.compliance_steer_rad;
    /* Steer and camber out of the turn, per axle (per-wheel compliances, half the axle force). */
    double d_;
    const double fwf = 0.5 * fyf, fwr = 0.5 * fyr;
    const double mzf = pf * fwf + pb->dmz[0] * fyf + mts, mzr = pr * fwr + pb->dmz[1] * fyr;
    double sf = kcs_budget__kc(F->roll_steer, &F->roll_steer_table, phi, &d_) +
                kcs_budget__kc(F->lateral_force_steer_rad_per_n, &F->lateral_force_steer_table, fwf, &d_) +
                kcs_budget__kc(F->aligning_torque_steer_rad_per_nm, &F->aligning_torque_steer_table,
                               mzf, &d_) +
                steer_comp;
    double gf = kcs_budget__kc(F->roll_camber, &F->roll_camber_table, phi, &d_) +
                kcs_budget__kc(F->lateral_force_camber_rad_per_n, &F->lateral_force_camber_table, fwf, &d_) +
                kcs_budget__kc(F->aligning_torque_camber_rad_per_nm, &F->aligning_torque_camber_table,
                               mzf, &d_);
    double sr = kcs_budget__kc(Rr->roll_steer, &Rr->roll_steer_table, phi, &d_) +
                kcs_budget__kc(Rr->lateral_force_steer_rad_per_n, &Rr->lateral_force_steer_table, fwr, &d_) +
                kcs_budget__kc(Rr->aligning_torque_steer_rad_per_nm, &Rr->aligning_torque_steer_table,
                               mzr, &d_);
    double gr = kcs_budget__kc(Rr->roll_camber, &Rr->roll_camber_table, phi, &d_) +
                kcs_budget__kc(Rr->lateral_force_camber_rad_per_n, &Rr->lateral_force_camber_table, fwr, &d_) +
                kcs_budget__kc(Rr->aligning_torque_camber_rad_per_nm, &Rr->aligning_torque_camber_table,
                               mzr, &d_);
    double slip_f = delta - sf - beta - v->a_m / pb->R;
    double slip_r = -sr - beta + v->b_m / pb->R;
    const double t = pb->fxf * delta; /* lateral component of the front tractive force */
    gsl_vector_set(res, 0, (fyf + fyr + t - m * pb->A) / mg);
    gsl_vector_set(res, 1, ((v->a_m - pf) * fyf + v->a_m * t - (v->b_m + pr) * fyr) / (mg * L));
    gsl_vector_set(res, 2, (pb->f.ca * slip_f - pb->f.cgam * gf - fyf) / mg);
    gsl_vector_set(res, 3, (pb->r.ca * slip_r - pb->r.cgam * gr - fyr) / mg);
    for (size_t i = 0; i < res->size; i++)
        if (!isfinite(gsl_vector_get(res, i)))
            return GSL_EBADFUNC;
    return GSL_SUCCESS;
}

int kcs_reconcile_solve_turn(kcs_reconcile_turn *out, const kcs_vehicle *v, double A, double R,
                             double speed, kcs_error *err)
{
    return kcs_reconcile_solve_turn_ax(out, v, A, 0.0, R, speed, err);
}

/* The traction model of docs/traction.md on the axle work: the stiffness at the shifted
 * load times the ellipse, the patch moment, the front force. */
static int traction_setup(problem *pb, const kcs_vehicle *v, double ax, kcs_error *err)
{
    kcs_traction_state ts;
    int rc = kcs_traction_state_compute(&ts, v, ax, err);
    if (rc || ax == 0.0)
        return rc;
    const double L = v->a_m + v->b_m, mg = v->mass_kg * KCS_G_MPS2;
    const double w0[2] = {mg * v->b_m / L, mg * v->a_m / L};
    axle_work *w[2] = {&pb->f, &pb->r};
    const kcs_axle *axes[2] = {&v->front, &v->rear};
    for (int i = 0; i < 2; i++) {
        w[i]->ca = ts.ellipse[i] * (w[i]->ca + kcs_traction__stiffness_shift(axes[i], w0[i], ts.load_n[i]));
        const double k = axes[i]->tyre_lateral_stiffness_n_per_m;
        pb->dmz[i] = k > 0.0 ? ts.fx_n[i] / (4.0 * k) : 0.0;
    }
    pb->fxf = ts.fx_n[0];
    return KCS_OK;
}

int kcs_reconcile_solve_turn_ax(kcs_reconcile_turn *out, const kcs_vehicle *v, double A, double ax,
                        double R, double speed, kcs_error *err)
{
    if (!(R > 0.0) || !isfinite(A))
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "radius must be > 0");
    problem pb;
    memset(&pb, 0, sizeof pb);
    pb.v = v;
    pb.A = A;
    pb.R = R;
    pb.speed = speed;
    const double L = v->a_m + v->b_m, m = v->mass_kg;
    double lambda[2];
    int rc = kcs_budget__roll(&pb.kp, lambda, v, err);
    /* Axle properties only (stiffness at |A|, camber stiffness); the forces are unknowns. */
    if (!rc)
        rc = kcs_budget__axle_setup(&pb.f, &v->front, m * v->b_m / L, 0.0, lambda[0], fabs(A),
                                    "front", err);
    if (!rc)
        rc = kcs_budget__axle_setup(&pb.r, &v->rear, m * v->a_m / L, 0.0, lambda[1], fabs(A),
                                    "rear", err);
    if (!rc)
        rc = traction_setup(&pb, v, ax, err);
    if (rc)
        return rc;
    const size_t n = 4;
    gsl_multiroot_function fn = {equations, n, &pb};
    gsl_multiroot_fsolver *solver = gsl_multiroot_fsolver_alloc(gsl_multiroot_fsolver_hybrids, n);
    gsl_vector *x = gsl_vector_alloc(n);
    if (!solver || !x) {
        rc = kcs_error_set(err, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
        goto out;
    }
    gsl_vector_set(x, 0, 0.0);
    gsl_vector_set(x, 1, L / R);
    gsl_vector_set(x, 2, A * v->b_m / (L * KCS_G_MPS2));
    gsl_vector_set(x, 3, A * v->a_m / (L * KCS_G_MPS2));
    int status = gsl_multiroot_fsolver_set(solver, &fn, x);
    if (status) {
        rc = kcs_error_set(err, KCS_ENUMERIC, (kcs_srcloc){0},
                           "the numerical steady-state solve cannot start "
                           "at %.4f g on R = %g m (GSL: %s)", A / KCS_G_MPS2, R, gsl_strerror(status));
        goto out;
    }
    /* Residuals scale with A (forces over m g): stop near rounding level, or when the step
     * no longer changes x; iterating past that lets the trust region collapse. */
    /* At A = 0 the root is x = (0, L/R, 0, 0): allow rounding at the scale of the steer. */
    /* The slip rows are C alpha / (m g): their rounding grows with the stiffness per weight,
     * about 5 for a car; scale the tolerance for designs far stiffer than that. */
    const double stiff = fmax(1.0, (pb.f.ca + pb.r.ca) / (10.0 * m * KCS_G_MPS2));
    const double tol = stiff * (1e-13 * (fabs(A) / KCS_G_MPS2) + 1e-16 * L / R);
    int iter = 0;
    for (; iter < 200; iter++) {
        if (gsl_multiroot_test_residual(solver->f, tol) == GSL_SUCCESS)
            break;
        status = gsl_multiroot_fsolver_iterate(solver);
        if (status == GSL_ENOPROG || status == GSL_ENOPROGJ)
            break;
        if (status) {
            rc = kcs_error_set(err, KCS_ENUMERIC, (kcs_srcloc){0},
                               "the numerical steady-state solve failed "
                               "at %.4f g on R = %g m (GSL: %s)", A / KCS_G_MPS2, R,
                               gsl_strerror(status));
            goto out;
        }
        if (gsl_multiroot_test_delta(solver->dx, solver->x, 0.0, 1e-15) == GSL_SUCCESS)
            break;
    }
    if (gsl_multiroot_test_residual(solver->f, 1e2 * tol) != GSL_SUCCESS) {
        rc = kcs_error_set(err, KCS_ENOCONVERGE, (kcs_srcloc){0},
                           "steady-state solve did not converge at %.4f g on R = %g m",
                           A / KCS_G_MPS2, R);
        goto out;
    }
    const gsl_vector *r = solver->x;
    const double mg = m * KCS_G_MPS2;
    memset(out, 0, sizeof *out);
    out->lateral_acceleration_mps2 = A;
    out->radius_m = R;
    out->sideslip_rad = gsl_vector_get(r, 0);
    out->steer_rad = gsl_vector_get(r, 1);
    out->front_force_n = gsl_vector_get(r, 2) * mg;
    out->rear_force_n = gsl_vector_get(r, 3) * mg;
    kcs_steering_point sp;
    kcs_steering_solve(&sp, v, out->front_force_n, speed, NULL);
    out->torsion_bar_torque_nm = sp.torsion_bar_torque_nm;
    out->front_effective_slip_rad = out->steer_rad - out->sideslip_rad - v->a_m / R;
    out->rear_effective_slip_rad = v->b_m / R - out->sideslip_rad;
    out->iterations = iter;
    rc = KCS_OK;
out:
    gsl_vector_free(x);
    gsl_multiroot_fsolver_free(solver);
    return rc;
}

/* Central difference of the three slopes at A with step h. */
static int slopes(double out[3], const kcs_vehicle *v, double A, double ax, double h, double R,
                  double U, kcs_error *err)
{
    kcs_reconcile_turn hi, lo;
    int rc = kcs_reconcile_solve_turn_ax(&hi, v, A + h, ax, R, U, err);
    if (!rc)
        rc = kcs_reconcile_solve_turn_ax(&lo, v, A - h, ax, R, U, err);
    if (rc)
        return rc;
    out[0] = (hi.steer_rad - lo.steer_rad) / (2.0 * h);
    out[1] = (hi.front_effective_slip_rad - lo.front_effective_slip_rad) / (2.0 * h);
    out[2] = (hi.rear_effective_slip_rad - lo.rear_effective_slip_rad) / (2.0 * h);
    return KCS_OK;
}

int kcs_reconcile_budget(kcs_reconcile *out, const kcs_vehicle *v, const kcs_budget *b,
                         double radius_m, kcs_error *err)
{
    const double A = b->reference_ay_mps2;
    /* Richardson extrapolation over h, h/2, h/4 removing the O(h) and O(h^2) error terms:
     * O(h) appears where a valve-curve knot or the odd extension at 0 breaks smoothness. */
    const double h = 0.01;
    double d1[3], d2[3], d3[3];
    const double U = b->speed_mps, ax = b->longitudinal_accel_mps2;
    int rc = slopes(d1, v, A, ax, h, radius_m, U, err);
    if (!rc)
        rc = slopes(d2, v, A, ax, 0.5 * h, radius_m, U, err);
    if (!rc)
        rc = slopes(d3, v, A, ax, 0.25 * h, radius_m, U, err);
    if (rc)
        return rc;
    double e[3];
    for (int i = 0; i < 3; i++) {
        double ra = 2.0 * d2[i] - d1[i], rb = 2.0 * d3[i] - d2[i];
        e[i] = (4.0 * rb - ra) / 3.0;
    }
    out->radius_m = radius_m;
    out->reference_ay_mps2 = A;
    out->k_numeric_rad_per_mps2 = e[0];
    out->df_numeric_rad_per_mps2 = e[1];
    out->dr_numeric_rad_per_mps2 = e[2];
    const double scale = fmax(b->df_rad_per_mps2, b->dr_rad_per_mps2);
    out->residual = fabs(e[0] - b->k_rad_per_mps2) / scale;
    out->residual_df = fabs(e[1] - b->df_rad_per_mps2) / b->df_rad_per_mps2;
    out->residual_dr = fabs(e[2] - b->dr_rad_per_mps2) / b->dr_rad_per_mps2;
    return KCS_OK;
}

int kcs_reconcile_budget_ax(kcs_budget *out, const kcs_vehicle *v, double A, double ax, double speed,
                            kcs_error *err)
{
    int rc = kcs_budget_compute_ax(out, v, A, ax, speed, err);
    if (rc != KCS_OK || ax == 0.0)
        return rc;
    kcs_reconcile_turn t;
    rc = kcs_reconcile_solve_turn_ax(&t, v, A, ax, KCS_RECONCILE_TRACTION_RADIUS_M, speed, err);
    return rc != KCS_OK ? rc : kcs_budget_compute_ax_turn(out, v, A, ax, t.steer_rad, speed, err);
}
