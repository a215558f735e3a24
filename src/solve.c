/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the steady turn of the linear K&C model solved numerically (GSL hybrid
 * Powell), and the budget reconciliation built on it. Sign convention: ISO 8855, a
 * left turn with A > 0; effective slips and steer out of the turn are positive.
 * Unknowns are scaled to order one: beta, delta (rad), Fyf/(m g), Fyr/(m g); with hydraulic
 * assist the torsion-bar torque follows from the front force through the rack balance.
 */
#include <math.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>
#include <gsl/gsl_vector.h>

#include <kcsteer/solve.h>

#include "budget_priv.h"
#include "error_priv.h"

typedef struct problem {
    const kcs_vehicle *v;
    double A, R, kp;
    axle_work f, r;
    int torque_unknown; ///< the torsion-bar torque is a fifth unknown (hydraulic assist)
    double kss;         ///< fixed steering stiffness (0 = rigid or torque unknown)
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
    const kcs_steering *s = &v->steering;
    const double pf = F->pneumatic_trail_m, pr = Rr->pneumatic_trail_m;
    const double arm = pf + s->caster_trail_m;

    double steer_comp = 0.0;
    if (pb->torque_unknown) {
        /* The rack force balance is monotone in the torque: solve it inside the residual so the
         * outer system stays four smooth equations. */
        double t = kcs_budget__torsion_bar_torque(s, fyf * arm / (s->ratio * s->rack_gain_m_per_rad));
        steer_comp = t / (s->torsion_bar_stiffness_nm_per_rad * s->ratio);
    } else if (pb->kss > 0.0) {
        steer_comp = fyf * arm / pb->kss;
    }
    /* Steer and camber out of the turn, per axle (per-wheel compliances, half the axle force). */
    double sf = F->roll_steer * phi +
                0.5 * fyf * (F->lateral_force_steer_rad_per_n + pf * F->aligning_torque_steer_rad_per_nm) +
                steer_comp;
    double gf = F->roll_camber * phi +
                0.5 * fyf * (F->lateral_force_camber_rad_per_n + pf * F->aligning_torque_camber_rad_per_nm);
    double sr = Rr->roll_steer * phi +
                0.5 * fyr * (Rr->lateral_force_steer_rad_per_n + pr * Rr->aligning_torque_steer_rad_per_nm);
    double gr = Rr->roll_camber * phi +
                0.5 * fyr * (Rr->lateral_force_camber_rad_per_n + pr * Rr->aligning_torque_camber_rad_per_nm);
    double slip_f = delta - sf - beta - v->a_m / pb->R;
    double slip_r = -sr - beta + v->b_m / pb->R;
    gsl_vector_set(res, 0, (fyf + fyr - m * pb->A) / mg);
    gsl_vector_set(res, 1, ((v->a_m - pf) * fyf - (v->b_m + pr) * fyr) / (mg * L));
    gsl_vector_set(res, 2, (pb->f.ca * slip_f - pb->f.cgam * gf - fyf) / mg);
    gsl_vector_set(res, 3, (pb->r.ca * slip_r - pb->r.cgam * gr - fyr) / mg);
    for (size_t i = 0; i < res->size; i++)
        if (!isfinite(gsl_vector_get(res, i)))
            return GSL_EBADFUNC;
    return GSL_SUCCESS;
}

int kcs_steady_solve(kcs_steady_state *out, const kcs_vehicle *v, double A, double R,
                     kcs_error *err)
{
    if (!(R > 0.0) || !isfinite(A))
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "radius must be > 0");
    problem pb;
    memset(&pb, 0, sizeof pb);
    pb.v = v;
    pb.A = A;
    pb.R = R;
    pb.kp = kcs_vehicle_roll_gradient(v);
    const double L = v->a_m + v->b_m, m = v->mass_kg;
    double lf, lr;
    kcs_budget__load_transfer(v, pb.kp, &lf, &lr);
    /* Axle properties only (stiffness at |A|, camber stiffness); the forces are unknowns. */
    int rc = kcs_budget__axle_setup(&pb.f, &v->front, m * v->b_m / L, 0.0, lf, fabs(A), "front", err);
    if (!rc)
        rc = kcs_budget__axle_setup(&pb.r, &v->rear, m * v->a_m / L, 0.0, lr, fabs(A), "rear", err);
    if (rc)
        return rc;
    const kcs_steering *s = &v->steering;
    if (!s->kc_includes_steering_compliance) {
        if (s->stiffness_nm_per_rad > 0.0) {
            pb.kss = s->stiffness_nm_per_rad;
        } else if (s->torsion_bar_stiffness_nm_per_rad > 0.0 && s->ratio > 0.0) {
            if (s->valve_curve.n >= 2 && s->rack_gain_m_per_rad > 0.0 && s->rack_piston_area_m2 > 0.0)
                pb.torque_unknown = 1;
            else
                pb.kss = s->ratio * s->ratio * s->torsion_bar_stiffness_nm_per_rad;
        }
    }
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
        rc = kcs_error_set(err, KCS_ENUMERIC, (kcs_srcloc){0}, "steady-state solve: %s",
                           gsl_strerror(status));
        goto out;
    }
    /* Residuals scale with A (forces over m g): stop near rounding level, or when the step
     * no longer changes x; iterating past that lets the trust region collapse. */
    const double tol = 1e-13 * (fabs(A) / KCS_G_MPS2 + 1e-12);
    int iter = 0;
    for (; iter < 200; iter++) {
        if (gsl_multiroot_test_residual(solver->f, tol) == GSL_SUCCESS)
            break;
        status = gsl_multiroot_fsolver_iterate(solver);
        if (status == GSL_ENOPROG || status == GSL_ENOPROGJ)
            break;
        if (status) {
            rc = kcs_error_set(err, KCS_ENUMERIC, (kcs_srcloc){0}, "steady-state solve: %s",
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
    out->torsion_bar_torque_nm =
        pb.torque_unknown
            ? kcs_budget__torsion_bar_torque(s, out->front_force_n *
                                                    (v->front.pneumatic_trail_m + s->caster_trail_m) /
                                                    (s->ratio * s->rack_gain_m_per_rad))
            : 0.0;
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
static int slopes(double out[3], const kcs_vehicle *v, double A, double h, double R,
                  kcs_error *err)
{
    kcs_steady_state hi, lo;
    int rc = kcs_steady_solve(&hi, v, A + h, R, err);
    if (!rc)
        rc = kcs_steady_solve(&lo, v, A - h, R, err);
    if (rc)
        return rc;
    out[0] = (hi.steer_rad - lo.steer_rad) / (2.0 * h);
    out[1] = (hi.front_effective_slip_rad - lo.front_effective_slip_rad) / (2.0 * h);
    out[2] = (hi.rear_effective_slip_rad - lo.rear_effective_slip_rad) / (2.0 * h);
    return KCS_OK;
}

int kcs_budget_reconcile(kcs_reconcile *out, const kcs_vehicle *v, const kcs_budget *b,
                         double radius_m, kcs_error *err)
{
    const double A = b->reference_ay_mps2;
    /* Richardson extrapolation over h, h/2, h/4 removing the O(h) and O(h^2) error terms:
     * O(h) appears where a valve-curve knot or the odd extension at 0 breaks smoothness. */
    const double h = 0.01;
    double d1[3], d2[3], d3[3];
    int rc = slopes(d1, v, A, h, radius_m, err);
    if (!rc)
        rc = slopes(d2, v, A, 0.5 * h, radius_m, err);
    if (!rc)
        rc = slopes(d3, v, A, 0.25 * h, radius_m, err);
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
