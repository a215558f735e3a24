/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the linear understeer budget (Bundorf cornering compliances).
 *
 * Model (docs/conventions.md): the axle's effective slip per unit ay is
 *   alpha_eff,i = A (F_i + Cgam_i X_i)/C_i(A) + s_i,
 * with X_i the camber (leaning out) and s_i the steer out of the turn per unit ay:
 *   X_i = Gp Kp + F_i (Gy + p Gn)/2,  s_i = eps Kp + F_i (Ey + p En)/2 [+ steering].
 * F_i follows from the lateral and yaw balance with the tyre forces acting a pneumatic
 * trail p behind each axle: F_f = m (b + p_r)/(L + p_r - p_f), F_r = m (a - p_f)/(...).
 * C_i(A) = C0 + 2 c2 (lambda A)^2 for load-sensitive tyres (c2 <= 0). Each row of
 * budget.h is one term of d(alpha_eff,i)/dA; they sum to D_i exactly. All arithmetic,
 * no allocation: this is the hot path of the benchmark and the optimiser.
 */
#include <math.h>
#include <string.h>

#include <kcsteer/budget.h>

#include "budget_priv.h"
#include "error_priv.h"

static const char *const row_names[KCS_ROW_COUNT] = {
    "tyre",
    "load_transfer",
    "roll_steer",
    "roll_camber",
    "lateral_force_steer",
    "lateral_force_camber",
    "aligning_torque_shift",
    "aligning_torque_steer",
    "aligning_torque_camber",
    "steering_compliance",
};

const char *kcs_budget_row_name(kcs_budget_row row)
{
    return (unsigned)row < KCS_ROW_COUNT ? row_names[row] : "unknown";
}

/* Height of the CG above the roll axis, at the CG. */
static double roll_arm(const kcs_vehicle *v)
{
    double L = v->a_m + v->b_m;
    double h_axis = (v->b_m * v->front.roll_centre_height_m + v->a_m * v->rear.roll_centre_height_m) / L;
    return v->cg_height_m - h_axis;
}

double kcs_vehicle_roll_gradient(const kcs_vehicle *v)
{
    if (v->roll.gradient_rad_per_mps2 >= 0.0)
        return v->roll.gradient_rad_per_mps2;
    double kphi = v->front.roll_stiffness_nm_per_rad + v->rear.roll_stiffness_nm_per_rad;
    if (v->front.roll_stiffness_nm_per_rad > 0.0 && v->rear.roll_stiffness_nm_per_rad > 0.0 &&
        v->cg_height_m > 0.0) {
        double mh1 = v->mass_kg * roll_arm(v);
        double denom = kphi - mh1 * KCS_G_MPS2;
        return denom > 0.0 ? mh1 / denom : 0.0;
    }
    return 0.0;
}

/* Front share of the elastic roll moment. */
static double roll_distribution(const kcs_vehicle *v)
{
    double kf = v->front.roll_stiffness_nm_per_rad, kr = v->rear.roll_stiffness_nm_per_rad;
    if (kf > 0.0 && kr > 0.0)
        return kf / (kf + kr);
    if (v->roll.stiffness_distribution_front >= 0.0)
        return v->roll.stiffness_distribution_front;
    return 0.5;
}

/* Per-wheel load transfer per unit ay: geometric (roll-centre) plus elastic share of the
 * roll moment m h1 (ay + g phi) (the gravity term), PHYSICS.md 5.2. */
void kcs_budget__load_transfer(const kcs_vehicle *v, double kp, double *lf, double *lr)
{
    double L = v->a_m + v->b_m;
    double mf = v->mass_kg * v->b_m / L, mr = v->mass_kg * v->a_m / L;
    double moment = v->mass_kg * roll_arm(v) * (1.0 + KCS_G_MPS2 * kp);
    double rsd = roll_distribution(v);
    *lf = v->front.track_m > 0.0
              ? (mf * v->front.roll_centre_height_m + rsd * moment) / v->front.track_m
              : 0.0;
    *lr = v->rear.track_m > 0.0
              ? (mr * v->rear.roll_centre_height_m + (1.0 - rsd) * moment) / v->rear.track_m
              : 0.0;
    if (v->cg_height_m <= 0.0)
        *lf = *lr = 0.0;
}

int kcs_budget__axle_setup(axle_work *w, const kcs_axle *ax, double m, double F, double lambda,
                      double A, const char *name, kcs_error *err)
{
    double fz0 = 0.5 * m * KCS_G_MPS2;
    w->m = m;
    w->F = F;
    w->lambda = lambda;
    w->dca = 0.0;
    switch (ax->stiffness_model) {
    case KCS_STIFFNESS_AXLE: w->c0 = ax->axle_cornering_stiffness_n_per_rad; break;
    case KCS_STIFFNESS_TYRE: w->c0 = 2.0 * ax->tyre_cornering_stiffness_n_per_rad; break;
    case KCS_STIFFNESS_COEFF:
    default:
        w->c0 = 2.0 * (ax->cornering_c1_per_rad * fz0 + ax->cornering_c2_per_rad_n * fz0 * fz0);
        break;
    }
    w->ca = w->c0;
    if (ax->stiffness_model == KCS_STIFFNESS_COEFF && ax->cornering_c2_per_rad_n != 0.0) {
        double dfz = lambda * A;
        if (!(dfz < fz0))
            return kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                                 "the inner %s wheel is unloaded at %.3f g (load transfer %.0f N "
                                 "per wheel, static load %.0f N)",
                                 name, A / KCS_G_MPS2, dfz, fz0);
        double k = 2.0 * ax->cornering_c2_per_rad_n * lambda * lambda;
        w->ca = w->c0 + k * A * A;
        w->dca = 2.0 * k * A;
    }
    if (!(w->c0 > 0.0) || !(w->ca > 0.0))
        return kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                             "%s axle cornering stiffness is not positive", name);
    switch (ax->camber_model) {
    case KCS_CAMBER_TYRE: w->cgam = 2.0 * ax->camber_stiffness_n_per_rad; break;
    case KCS_CAMBER_COEFF: w->cgam = ax->camber_coefficient_per_rad * 2.0 * fz0; break;
    case KCS_CAMBER_NONE:
    default: w->cgam = 0.0; break;
    }
    w->cg = w->cgam / w->c0;
    return KCS_OK;
}

/* Torsion-bar torque at front axle force Fyf: T/r_p + A_p P(T) = Fyf (p + t)/(N r_p).
 * The left side is strictly increasing in T, so Newton steps kept inside a bracket
 * converge. */
double kcs_budget__torsion_bar_torque(const kcs_steering *s, double rack_force)
{
    double rp = s->rack_gain_m_per_rad, ap = s->rack_piston_area_m2;
    if (!(rp > 0.0) || !(ap > 0.0) || s->valve_curve.n < 2)
        return rp > 0.0 ? rack_force * rp : 0.0;
    double target = fabs(rack_force), lo = 0.0, hi = target * rp, t = hi;
    for (int i = 0; i < 100; i++) {
        double dp, p = kcs_curve_eval(&s->valve_curve, t, &dp);
        double f = t / rp + ap * p - target;
        if (fabs(f) <= 1e-13 * (target + 1.0))
            break;
        if (f > 0.0)
            hi = t;
        else
            lo = t;
        double step = t - f / (1.0 / rp + ap * dp);
        t = (step > lo && step < hi) ? step : 0.5 * (lo + hi);
    }
    return copysign(t, rack_force);
}

int kcs_budget_compute(kcs_budget *out, const kcs_vehicle *v, double A, kcs_error *err)
{
    if (!(A >= 0.0) || !isfinite(A))
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                             "reference lateral acceleration must be >= 0");
    memset(out, 0, sizeof *out);
    out->reference_ay_mps2 = A;
    const double L = v->a_m + v->b_m, m = v->mass_kg;
    const double pf = v->front.pneumatic_trail_m, pr = v->rear.pneumatic_trail_m;
    const double mf = m * v->b_m / L, mr = m * v->a_m / L;
    const double Ff = m * (v->b_m + pr) / (L + pr - pf), Fr = m * (v->a_m - pf) / (L + pr - pf);
    const double kp = kcs_vehicle_roll_gradient(v);
    out->roll_gradient_rad_per_mps2 = kp;

    double lf = 0.0, lr = 0.0;
    kcs_budget__load_transfer(v, kp, &lf, &lr);
    axle_work wf, wr;
    int rc = kcs_budget__axle_setup(&wf, &v->front, mf, Ff, lf, A, "front", err);
    if (!rc)
        rc = kcs_budget__axle_setup(&wr, &v->rear, mr, Fr, lr, A, "rear", err);
    if (rc)
        return rc;

    /* Steering-system stiffness at A (kingpin moment per road-wheel steer). */
    const kcs_steering *s = &v->steering;
    double kss = 0.0;
    double ratio = s->ratio;
    if (s->kc_includes_steering_compliance) {
        out->steering_compliance_skipped = 1;
    } else if (s->stiffness_nm_per_rad > 0.0) {
        kss = s->stiffness_nm_per_rad;
    } else if (s->torsion_bar_stiffness_nm_per_rad > 0.0 && ratio > 0.0) {
        double gain = 1.0;
        if (s->valve_curve.n >= 2 && s->rack_gain_m_per_rad > 0.0 && s->rack_piston_area_m2 > 0.0) {
            double rack_force = Ff * A * (pf + s->caster_trail_m) / (ratio * s->rack_gain_m_per_rad);
            double t = kcs_budget__torsion_bar_torque(s, rack_force), dp;
            kcs_curve_eval_odd(&s->valve_curve, t, &dp);
            gain += s->rack_gain_m_per_rad * s->rack_piston_area_m2 * dp;
            out->torsion_bar_torque_nm = t;
        } else {
            out->torsion_bar_torque_nm = Ff * A * (pf + s->caster_trail_m) / ratio;
        }
        kss = ratio * ratio * s->torsion_bar_stiffness_nm_per_rad * gain;
    }
    out->steering_stiffness_nm_per_rad = kss;
    const double steer_per_force = kss > 0.0 ? (pf + s->caster_trail_m) / kss : 0.0;

    const kcs_axle *axes[2] = {&v->front, &v->rear};
    axle_work *ws[2] = {&wf, &wr};
    double *rows[2] = {out->front, out->rear};
    double sums[2];
    for (int i = 0; i < 2; i++) {
        const kcs_axle *ax = axes[i];
        const axle_work *w = ws[i];
        double *r = rows[i];
        const double p = ax->pneumatic_trail_m;
        const double ey = ax->lateral_force_steer_rad_per_n, gy = ax->lateral_force_camber_rad_per_n;
        const double en = ax->aligning_torque_steer_rad_per_nm, gn = ax->aligning_torque_camber_rad_per_nm;
        const double steer_c = i == 0 ? steer_per_force : 0.0;
        /* All slip per unit axle force at static stiffness (rad/N). */
        const double c = 1.0 / w->c0 + 0.5 * (ey + w->cg * gy) + 0.5 * p * (en + w->cg * gn) + steer_c;
        const double X = ax->roll_camber * kp + 0.5 * w->F * (gy + p * gn);
        r[KCS_ROW_TYRE] = w->m / w->c0;
        r[KCS_ROW_LOAD_TRANSFER] =
            (w->F + w->cgam * X) * (1.0 / w->ca - A * w->dca / (w->ca * w->ca) - 1.0 / w->c0);
        r[KCS_ROW_ROLL_STEER] = ax->roll_steer * kp;
        r[KCS_ROW_ROLL_CAMBER] = w->cg * ax->roll_camber * kp;
        r[KCS_ROW_LATERAL_FORCE_STEER] = 0.5 * ey * w->m;
        r[KCS_ROW_LATERAL_FORCE_CAMBER] = 0.5 * w->cg * gy * w->m;
        r[KCS_ROW_ALIGNING_TORQUE_SHIFT] = (w->F - w->m) * c;
        r[KCS_ROW_ALIGNING_TORQUE_STEER] = 0.5 * en * p * w->m;
        r[KCS_ROW_ALIGNING_TORQUE_CAMBER] = 0.5 * w->cg * gn * p * w->m;
        r[KCS_ROW_STEERING_COMPLIANCE] = steer_c * w->m;
        double sum = 0.0;
        for (int k = 0; k < KCS_ROW_COUNT; k++)
            sum += r[k];
        sums[i] = sum;
    }
    out->df_rad_per_mps2 = sums[0];
    out->dr_rad_per_mps2 = sums[1];
    out->k_rad_per_mps2 = sums[0] - sums[1];
    if (!(sums[0] > 0.0) || !(sums[1] > 0.0))
        return kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                             "%s cornering compliance is not positive (%g deg/g): the K&C terms "
                             "outweigh the tyres",
                             sums[0] > 0.0 ? "rear" : "front",
                             (sums[0] > 0.0 ? sums[1] : sums[0]) * KCS_DEG_PER_RAD * KCS_G_MPS2);

    kcs_axle_props *props[2] = {&out->front_axle, &out->rear_axle};
    for (int i = 0; i < 2; i++) {
        const axle_work *w = ws[i];
        *props[i] = (kcs_axle_props){w->m, w->F, w->c0, w->ca, w->cgam, w->cg, w->lambda,
                                     w->m / sums[i]};
    }
    const double cf = out->front_axle.effective_stiffness_n_per_rad;
    const double cr = out->rear_axle.effective_stiffness_n_per_rad;
    out->stability_margin_nm_per_rad = v->b_m * cr - v->a_m * cf;
    out->static_margin = out->stability_margin_nm_per_rad / (L * (cf + cr));
    out->neutral_steer_point_m = L * cr / (cf + cr);
    const double k = out->k_rad_per_mps2;
    out->characteristic_speed_mps = k > 0.0 ? sqrt(L / k) : (double)NAN;
    out->critical_speed_mps = k < 0.0 ? sqrt(-L / k) : (double)NAN;
    return KCS_OK;
}

void kcs_budget_bicycle(kcs_bicycle *out, const kcs_vehicle *v, const kcs_budget *b)
{
    out->mass_kg = v->mass_kg;
    out->yaw_inertia_kgm2 = v->yaw_inertia_kgm2;
    out->a_m = v->a_m;
    out->b_m = v->b_m;
    out->cf_n_per_rad = b->front_axle.effective_stiffness_n_per_rad;
    out->cr_n_per_rad = b->rear_axle.effective_stiffness_n_per_rad;
}
