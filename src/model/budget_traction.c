/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the budget at a longitudinal acceleration (include/kcsteer/traction.h,
 * docs/traction.md). The ten rows of kcs_budget_compute_at() do not change with ax;
 * the traction rows are added one effect at a time, each the change of D_i it makes,
 * so they sum exactly to the model's D_i (kcs_reconcile_solve_turn_ax() is the same model
 * solved numerically). All arithmetic: the budget benchmark's hot path.
 */
#include <math.h>
#include <string.h>

#include <kcsteer/steering.h>
#include <kcsteer/traction.h>
#include <kcsteer/tyre_mf.h>

#include "../base/base.h"
#include "model.h"
#include "steering_priv.h"

static const char *const trow_names[KCS_TROW_COUNT] = {
    "longitudinal_transfer",
    "combined_slip",
    "tractive_aligning",
    "tractive_lateral",
    "torque_steer",
};

const char *kcs_traction_row_name(kcs_traction_row row)
{
    return (unsigned)row < KCS_TROW_COUNT ? trow_names[row] : "unknown";
}

int kcs_traction_row_count(const kcs_vehicle *v, double ax)
{
    if (ax == 0.0)
        return 0;
    const kcs_drive *d = &v->drive;
    const int front_driven = d->layout == KCS_DRIVE_FWD ||
                             (d->layout == KCS_DRIVE_AWD && d->front_torque_share > 0.0);
    return ax > 0.0 && front_driven && d->shaft_length_left_m > 0.0 ? KCS_TROW_COUNT
                                                                    : KCS_TROW_TORQUE_STEER;
}

const char *kcs_drive_layout_name(kcs_drive_layout layout)
{
    static const char *const names[] = {"none", "FWD", "RWD", "AWD"};
    return (unsigned)layout < 4 ? names[layout] : "none";
}

double kcs_traction__friction(const kcs_axle *ax, double fz, double fz_static)
{
    const kcs_magic_formula *mf = &ax->magic_formula;
    if (ax->friction > 0.0)
        return ax->friction;
    if (!mf->enabled)
        return 1.0;
    const double nom = mf->nominal_load_n > 0.0 ? mf->nominal_load_n : fz_static;
    return mf->peak_friction * (1.0 + mf->friction_load_sensitivity * (fz - nom) / nom);
}

double kcs_traction__stiffness_shift(const kcs_axle *ax, double w_static, double w)
{
    if (ax->stiffness_model != KCS_STIFFNESS_COEFF)
        return 0.0; /* a constant stiffness does not feel the load */
    const double f0 = 0.5 * w_static, f1 = 0.5 * w;
    return 2.0 * (ax->cornering_c1_per_rad * (f1 - f0) +
                  ax->cornering_c2_per_rad_n * (f1 * f1 - f0 * f0));
}

/* A property file's combined slip (Pacejka ch. 4): each wheel's kappa from its share of
 * the axle force on the pure Fx0, and the stiffness factor of the combined Fy at that
 * kappa, d(Gyk Fy0 + SVyk)/d alpha over dFy0/d alpha at alpha = 0 and the shifted load.
 * The sweep's lateral peak takes the ellipse of the longitudinal peak (Gxa is not
 * modelled: the force is given, not the slip). */
static int mf_combined(kcs_traction_state *out, const kcs_tyre_mf *t, int i, const char *name,
                       kcs_error *err)
{
    const double fz = 0.5 * out->load_n[i], fx = 0.5 * out->fx_n[i];
    double kappa, pure;
    const double mux = kcs_tyre_mf_peak_mu_x(t, fz), u = fx / (mux * fz);
    /* the friction ellipse of the longitudinal peak bounds the lateral one (the sweep) */
    if (!(fabs(u) < 1.0) || kcs_tyre_mf_kappa_of_fx(t, fz, fx, 0.0, &kappa)) {
        out->friction[i] = mux;
        return kcs_error_set(err, KCS_EINFEASIBLE, (kcs_srcloc){0},
                             "the %s axle cannot transmit %.4g N of %s force on %.4g N of load "
                             "(longitudinal peak friction %.3g of its property file) at "
                             "ax = %.3f g", name, fabs(out->fx_n[i]),
                             fx > 0.0 ? "tractive" : "braking", out->load_n[i], mux,
                             out->ax_mps2 / KCS_G_MPS2);
    }
    const double comb = kcs_tyre_mf_combined_slope(t, fz, kappa, &pure);
    out->kappa[i] = kappa;
    out->ellipse[i] = pure > 0.0 ? comb / pure : 1.0;
    out->peak[i] = sqrt(1.0 - u * u);
    return KCS_OK;
}

int kcs_traction_state_compute(kcs_traction_state *out, const kcs_vehicle *v, double ax,
                               kcs_error *err)
{
    memset(out, 0, sizeof *out);
    out->ax_mps2 = ax;
    out->ellipse[0] = out->ellipse[1] = 1.0;
    out->peak[0] = out->peak[1] = 1.0;
    const double L = v->a_m + v->b_m, m = v->mass_kg, g = KCS_G_MPS2;
    const double w0[2] = {m * g * v->b_m / L, m * g * v->a_m / L};
    if (!isfinite(ax))
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                             "longitudinal acceleration must be a finite number");
    const kcs_drive *d = &v->drive;
    if (ax > 0.0 && d->layout == KCS_DRIVE_NONE) {
        kcs_error_set(err, KCS_ESCHEMA, (kcs_srcloc){0},
                      "an analysis under power (ax > 0) needs the drive layout: add "
                      "drive: {layout: FWD, RWD or AWD} to the design");
        kcs_error_key(err, NULL, "drive", NULL);
        return KCS_ESCHEMA;
    }
    if (ax < 0.0 && !(d->brake_front_share > 0.0)) {
        kcs_error_set(err, KCS_ESCHEMA, (kcs_srcloc){0},
                      "an analysis under braking (ax < 0) needs the brake balance: add "
                      "brakes: {front_share: ...} to the design");
        kcs_error_key(err, NULL, "brakes", NULL);
        return KCS_ESCHEMA;
    }
    if (ax != 0.0 && !(v->cg_height_m > 0.0)) {
        kcs_error_set(err, KCS_ESCHEMA, (kcs_srcloc){0},
                      "an analysis at ax != 0 needs vehicle.cg_height for the longitudinal "
                      "load transfer");
        kcs_error_key(err, NULL, "vehicle.cg_height", NULL);
        return KCS_ESCHEMA;
    }
    double share = 0.0;
    if (ax > 0.0)
        share = d->layout == KCS_DRIVE_FWD ? 1.0
                : d->layout == KCS_DRIVE_RWD ? 0.0 : d->front_torque_share;
    else if (ax < 0.0)
        share = d->brake_front_share;
    out->front_share = share;
    const double dw = m * ax * v->cg_height_m / L;
    out->fx_n[0] = share * m * ax;
    out->fx_n[1] = (1.0 - share) * m * ax;
    out->load_n[0] = w0[0] - dw;
    out->load_n[1] = w0[1] + dw;
    const kcs_axle *axes[2] = {&v->front, &v->rear};
    int rc;
    for (int i = 0; i < 2; i++) {
        const char *name = i ? "rear" : "front";
        if (!(out->load_n[i] > 0.0)) {
            kcs_error_set(err, KCS_EINFEASIBLE, (kcs_srcloc){0},
                          "the %s axle lifts at ax = %.3f g: longitudinal load transfer %.4g N "
                          "against a static load of %.4g N", name, ax / g, fabs(dw), w0[i]);
            return KCS_EINFEASIBLE;
        }
        const double mu = kcs_traction__friction(axes[i], 0.5 * out->load_n[i], 0.5 * w0[i]);
        const double u = out->fx_n[i] / (mu * out->load_n[i]);
        out->friction[i] = mu;
        if (axes[i]->tyre_mf && out->fx_n[i] != 0.0) {
            if ((rc = mf_combined(out, axes[i]->tyre_mf, i, name, err)))
                return rc;
            continue;
        }
        if (!(fabs(u) < 1.0)) {
            kcs_error_set(err, KCS_EINFEASIBLE, (kcs_srcloc){0},
                          "the %s axle cannot transmit %.4g N of %s force on %.4g N of load "
                          "(friction %.3g) at ax = %.3f g", name, fabs(out->fx_n[i]),
                          ax > 0.0 ? "tractive" : "braking", out->load_n[i], mu, ax / g);
            return KCS_EINFEASIBLE;
        }
        out->ellipse[i] = out->peak[i] = sqrt(1.0 - u * u);
    }
    return KCS_OK;
}

/* kc() inline: ten of them per budget at ax, on the benchmark's path. */
static inline double kc(double gradient, const kcs_curve *table, double x, double *slope)
{
    if (table->n >= 2)
        return kcs_curve_eval_odd(table, x, slope);
    *slope = gradient;
    return gradient * x;
}

/* The parts of an axle's effective slip E(Y, A) that the traction rows change:
 * S = (F + Cgam gamma')/C - (F A + Cgam gamma) C'/C^2 (the stiffness part of D_i) and
 * dE/dY = (1 + Cgam hy)/C + rest. */
typedef struct trac_axle {
    axle_work w;
    double gam, dgam;    ///< camber at A and its slope with A
    double hy;           ///< d(camber)/d(tyre force Y)
    double rest;         ///< d(steer)/dY: K&C steer and the steering compliance
    double mz_steer;     ///< steer per aligning moment of one wheel (K&C, steering)
    double mz_camber;    ///< camber per aligning moment of one wheel
} trac_axle;

/* With @p ic = 1/C: one division per stiffness, not two per term (the benchmark's path). */
static double stiff_part(const trac_axle *t, double A, double ic, double dc)
{
    const axle_work *w = &t->w;
    return ((w->F + w->cgam * t->dgam) - (w->F * A + w->yoff + w->cgam * t->gam) * dc * ic) * ic;
}

/* From the budget just computed: its roll gradient, load transfer, stiffnesses and steering
 * stiffness, so the rows cost no second roll or steering solve (the benchmark's 1.5x). */
static void trac_setup(trac_axle t[2], const kcs_vehicle *v, const kcs_budget *b,
                       const double yoff[2], const double dmz[2], double mz_front)
{
    const double A = b->reference_ay_mps2, kp = b->roll_gradient_rad_per_mps2;
    const double arm = v->front.pneumatic_trail_m + v->steering.caster_trail_m;
    const double kss = b->steering_stiffness_nm_per_rad;
    const double spf = kss > 0.0 && !b->steering_compliance_skipped ? arm / kss : 0.0;
    const kcs_axle *axes[2] = {&v->front, &v->rear};
    const kcs_axle_props *pr[2] = {&b->front_axle, &b->rear_axle};
    for (int i = 0; i < 2; i++) {
        const kcs_axle *ax = axes[i];
        axle_work *w = &t[i].w;
        w->m = pr[i]->mass_kg;
        w->F = pr[i]->lateral_force_per_ay_kg;
        w->c0 = pr[i]->cornering_stiffness_n_per_rad;
        w->ca = pr[i]->cornering_stiffness_ref_n_per_rad;
        w->cgam = pr[i]->camber_stiffness_n_per_rad;
        w->lambda = pr[i]->load_transfer_n_per_mps2;
        w->yoff = yoff ? yoff[i] : 0.0;
        w->dmz = yoff ? dmz[i] : 0.0;
        /* d C(A)/dA of kcs_budget__axle_setup(): C0 + 2 c2 (lambda A)^2 */
        w->dca = ax->stiffness_model == KCS_STIFFNESS_COEFF
                     ? 4.0 * ax->cornering_c2_per_rad_n * w->lambda * w->lambda * A : 0.0;
        const double p = ax->pneumatic_trail_m, phi = kp * A, fw = 0.5 * (w->F * A + w->yoff);
        const double mz = p * fw + w->dmz * 2.0 * fw + (i == 0 ? mz_front : 0.0);
        double d_, gp, ey, gy, en, gn;
        double gam = kc(ax->roll_camber, &ax->roll_camber_table, phi, &gp);
        kc(ax->lateral_force_steer_rad_per_n, &ax->lateral_force_steer_table, fw, &ey);
        gam += kc(ax->lateral_force_camber_rad_per_n, &ax->lateral_force_camber_table, fw, &gy);
        kc(ax->aligning_torque_steer_rad_per_nm, &ax->aligning_torque_steer_table, mz, &en);
        gam += kc(ax->aligning_torque_camber_rad_per_nm, &ax->aligning_torque_camber_table, mz, &gn);
        (void)d_;
        const double steer_c = i == 0 ? spf : 0.0;
        t[i].gam = gam;
        t[i].dgam = gp * kp + 0.5 * w->F * (gy + p * gn);
        t[i].hy = 0.5 * (gy + p * gn);
        t[i].rest = 0.5 * (ey + p * en) + steer_c;
        /* Both wheels' moments act on the rack: 2 Mz over the steering stiffness arm / spf. */
        t[i].mz_steer = en + (i == 0 && arm > 0.0 ? 2.0 * spf / arm : 0.0);
        t[i].mz_camber = gn;
    }
}

/* Each wheel's Fx_i/2 acts at the patch moved (Y/2)/k_lat: dMz/dY = Fx_i/(4 k_lat). */
static void patch_moment(double dmz[2], const kcs_vehicle *v, const kcs_traction_state *ts)
{
    const kcs_axle *axes[2] = {&v->front, &v->rear};
    for (int i = 0; i < 2; i++) {
        const double klat = axes[i]->tyre_lateral_stiffness_n_per_m;
        dmz[i] = klat > 0.0 ? ts->fx_n[i] / (4.0 * klat) : 0.0;
    }
}

double kcs_traction__shaft_moment(const kcs_vehicle *v, double fx_front, double phi)
{
    const kcs_drive *d = &v->drive;
    if (!(d->shaft_length_left_m > 0.0) || fx_front == 0.0)
        return 0.0;
    const double t = 0.5 * fx_front * d->drive_wheel_radius_m, z = 0.5 * phi * v->front.track_m;
    return 0.5 * t * (sin(d->shaft_angle_right_rad - z / d->shaft_length_right_m) -
                      sin(d->shaft_angle_left_rad + z / d->shaft_length_left_m));
}

/* The shaft moment at the reference ay @p A (roll gradient @p kp) as
 * kcs_traction__shaft_moment() gives it, and its slope d/dA per unit roll gradient in
 * *dm_kp: M = (t/2)(sin(thR - z/lR) - sin(thL + z/lL)), z = kp A track/2, so dM/dA =
 * -kp (t/4) track (cos(thR - z/lR)/lR + cos(thL + z/lL)/lL). The sine and cosine of each
 * angle together (one sincos each, where the compiler has it). At A = 0 z is 0 whatever
 * kp is (a caller that has not solved the roll passes 0). */
static double shaft_moment_slope(const kcs_vehicle *v, double fx_front, double kp, double A,
                                 double *dm_kp)
{
    const kcs_drive *d = &v->drive;
    const double t = 0.5 * fx_front * d->drive_wheel_radius_m, z = 0.5 * kp * A * v->front.track_m;
    const double lr = d->shaft_length_right_m, ll = d->shaft_length_left_m;
    const double ar = d->shaft_angle_right_rad - z / lr, al = d->shaft_angle_left_rad + z / ll;
    *dm_kp = -0.25 * t * v->front.track_m * (cos(ar) / lr + cos(al) / ll);
    return 0.5 * t * (sin(ar) - sin(al));
}

/* Torque steer: the row (the ay-slope of the shaft moment through the path of the
 * tractive_aligning row) and the pull at ay = 0 with the steering wheel held. @p dm_known:
 * that slope per unit roll gradient when the caller has it (shaft_moment_slope()), else
 * NaN. */
static double torque_steer(kcs_budget *out, const kcs_vehicle *v, const trac_axle *tf,
                           double icc, double fx_front, double m0_known, double dm_known,
                           const kcs_steering_point *solved)
{
    const kcs_drive *d = &v->drive;
    if (!(d->shaft_length_left_m > 0.0) || !(fx_front > 0.0))
        return 0.0;
    const double A = out->reference_ay_mps2, kp = out->roll_gradient_rad_per_mps2;
    double dm = dm_known;
    if (isnan(dm))
        shaft_moment_slope(v, fx_front, kp, A, &dm);
    dm *= kp;
    const double m0 = isnan(m0_known) ? kcs_traction__shaft_moment(v, fx_front, 0.0) : m0_known;
    out->torque_steer_given = 1;
    /* The pull: the straight-running state (ay = 0), so the K&C value and the steering
     * solve at m0, not the slopes of the reference ay. */
    const kcs_axle *f = &v->front;
    double slope, steer = kc(f->aligning_torque_steer_rad_per_nm,
                                         &f->aligning_torque_steer_table, m0, &slope);
    out->torque_steer_pull_torque_nm = NAN;
    const double arm = f->pneumatic_trail_m + v->steering.caster_trail_m;
    kcs_steering_point own;
    const kcs_steering_point *sp = &own;
    int rc = KCS_ENOCONVERGE;
    if (arm > 0.0 && !v->steering.kc_includes_steering_compliance) {
        /* At A = 0 the budget's operating point is this very solve (same force, same
         * speed, bit for bit): reuse it, a Newton solve on the valve curve the fewer. */
        const double force = 2.0 * m0 / arm;
        if (solved && memcmp(&solved->front_force_n, &force, sizeof force) == 0 &&
            memcmp(&solved->speed_mps, &out->speed_mps, sizeof force) == 0 &&
            solved->direction == KCS_STEER_QUASI_STATIC)
            sp = solved, rc = KCS_OK;
        else
            rc = kcs_steering__solve_direct(&own, v, force, out->speed_mps, NULL);
    }
    if (rc == KCS_OK) {
        steer += sp->compliance_steer_rad;
        if (kcs_steering_ratio(&v->steering) > 0.0)
            out->torque_steer_pull_torque_nm = fabs(sp->torsion_bar_torque_nm);
    }
    out->torque_steer_given = 1;
    out->torque_steer_pull_rad = -steer; /* + left: m0 > 0 steers to the right */
    return dm * (tf->mz_steer + tf->w.cgam * tf->mz_camber * icc);
}

int kcs_traction__rows(kcs_budget *out, const kcs_vehicle *v, double ax, const double yoff[2],
                       double mz_front, double m0_known, double dm_known,
                       const kcs_traction_state *given, const kcs_steering_point *solved,
                       kcs_error *err)
{
    kcs_traction_state ts;
    int rc = given ? KCS_OK : kcs_traction_state_compute(&ts, v, ax, err);
    if (rc)
        return rc;
    if (given)
        ts = *given;
    const double A = out->reference_ay_mps2;
    trac_axle t[2];
    double dmzs[2];
    patch_moment(dmzs, v, &ts);
    trac_setup(t, v, out, yoff, dmzs, mz_front);
    out->longitudinal_accel_mps2 = ax;
    const double L = v->a_m + v->b_m, m = v->mass_kg, g = KCS_G_MPS2;
    const double pf = v->front.pneumatic_trail_m, pr = v->rear.pneumatic_trail_m;
    const double w0[2] = {m * g * v->b_m / L, m * g * v->a_m / L};
    const kcs_axle *axes[2] = {&v->front, &v->rear};
    double *rows[2] = {out->traction_front, out->traction_rear};
    double d[2] = {out->df_rad_per_mps2, out->dr_rad_per_mps2}, c[2];
    for (int i = 0; i < 2; i++) {
        const axle_work *w = &t[i].w;
        double *r = rows[i];
        const double cd = w->ca + kcs_traction__stiffness_shift(axes[i], w0[i], ts.load_n[i]);
        const double ge = ts.ellipse[i], icd = 1.0 / cd, icc = 1.0 / (ge * cd);
        const double s0 = stiff_part(&t[i], A, 1.0 / w->ca, w->dca);
        const double sd = stiff_part(&t[i], A, icd, w->dca);
        r[KCS_TROW_LONGITUDINAL_LOAD_TRANSFER] = sd - s0;
        r[KCS_TROW_COMBINED_SLIP] = stiff_part(&t[i], A, icc, ge * w->dca) - sd;
        const double dmz = dmzs[i];
        const double dc = dmz * (t[i].mz_steer + w->cgam * t[i].mz_camber * icc);
        r[KCS_TROW_TRACTIVE_ALIGNING] = dc * w->F;
        c[i] = (1.0 + w->cgam * t[i].hy) * icc + t[i].rest + dc;
        for (int k = 0; k < KCS_TROW_TRACTIVE_LATERAL; k++)
            d[i] += r[k];
        if (i == 0)
            d[0] += r[KCS_TROW_TORQUE_STEER] = torque_steer(out, v, &t[0], icc, ts.fx_n[0], m0_known,
                                                               dm_known, solved);
    }
    /* Fx_f delta acts at the front axle: the tyres give F_f A - kf T, the rear F_r A + kr T. */
    const double iden = 1.0 / (L + pr - pf), kf = (L + pr) * iden, kr = pf * iden;
    const double fxf = ts.fx_n[0];
    const double k = (d[0] - d[1]) / (1.0 + fxf * (kf * c[0] + kr * c[1]));
    out->traction_front[KCS_TROW_TRACTIVE_LATERAL] = -c[0] * kf * fxf * k;
    out->traction_rear[KCS_TROW_TRACTIVE_LATERAL] = c[1] * kr * fxf * k;
    double sums[2] = {out->df_rad_per_mps2, out->dr_rad_per_mps2};
    for (int i = 0; i < 2; i++)
        for (int r = 0; r < KCS_TROW_COUNT; r++)
            sums[i] += rows[i][r];
    if (!(sums[0] > 0.0) || !(sums[1] > 0.0) || !isfinite(sums[0]) || !isfinite(sums[1]))
        return kcs_error_set(err, KCS_EINFEASIBLE, (kcs_srcloc){0},
                             "the %s cornering compliance is not positive at ax = %.3f g: the "
                             "model has no steady turn there", sums[0] > 0.0 ? "rear" : "front",
                             ax / g);
    out->df_rad_per_mps2 = sums[0];
    out->dr_rad_per_mps2 = sums[1];
    out->k_rad_per_mps2 = sums[0] - sums[1];
    out->front_axle.effective_stiffness_n_per_rad = out->front_axle.mass_kg / sums[0];
    out->rear_axle.effective_stiffness_n_per_rad = out->rear_axle.mass_kg / sums[1];
    kcs_budget__margins(out, v);
    return KCS_OK;
}

int kcs_budget_compute_ax(kcs_budget *out, const kcs_vehicle *v, double A, double ax,
                          double speed, kcs_error *err)
{
    if (ax == 0.0 || kcs_traction_row_count(v, ax) < KCS_TROW_COUNT) {
        int rc = kcs_budget_compute_at(out, v, A, speed, err);
        return rc || ax == 0.0 ? rc
                               : kcs_traction__rows(out, v, ax, NULL, 0.0, (double)NAN,
                                                    (double)NAN, NULL, NULL, err);
    }
    /* The driveshafts' moment at A (with the pull: the wheels' real moment) is part of the
     * front wheels' aligning moment, so the K&C slopes and the steering compliance are
     * taken there, as kcs_budget_compute_ax_turn() does. */
    kcs_traction_state ts;
    int rc = kcs_traction_state_compute(&ts, v, ax, err);
    double kp = 0.0, lambda[2]; /* the roll moves the shaft angles only at A > 0 */
    if (rc || (A != 0.0 && (rc = kcs_budget__roll(&kp, lambda, v, err))))
        return rc;
    const double zero[2] = {0.0, 0.0};
    double dm; /* the torque-steer row's slope per kp, from the same sines and cosines */
    const double mz_front = shaft_moment_slope(v, ts.fx_n[0], kp, A, &dm);
    kcs_steering_point sp;
    rc = kcs_budget__compute_shifted(out, v, A, speed, zero, zero, mz_front, &sp, err);
    /* At A = 0 (no roll) the moment at A is the pull's moment at ay = 0, bit for bit. */
    const double m0 = A == 0.0 ? mz_front : (double)NAN;
    return rc ? rc : kcs_traction__rows(out, v, ax, NULL, mz_front, m0, dm, &ts, &sp, err);
}

int kcs_budget_compute_ax_turn(kcs_budget *out, const kcs_vehicle *v, double A, double ax,
                               double steer_rad, double speed, kcs_error *err)
{
    return kcs_budget__compute_ax_turn(out, v, A, ax, steer_rad, speed, 1, err);
}

/* Shared by the linear (ct NULL) and the tangent budget at a turn's steer. */
static int ax_turn(kcs_budget *out, const kcs_vehicle *v, double A, double ax, double steer_rad,
                   double speed, int with_pull, const double ct[2], const double xlt[2],
                   kcs_error *err)
{
    kcs_traction_state ts;
    int rc = kcs_traction_state_compute(&ts, v, ax, err);
    if (rc)
        return rc;
    /* Fx_f delta at the front axle: the tyres give F_f A - kf T, the rear F_r A + kr T. */
    const double L = v->a_m + v->b_m, pf = v->front.pneumatic_trail_m;
    const double pr = v->rear.pneumatic_trail_m, t = ts.fx_n[0] * steer_rad;
    const double yoff[2] = {-(L + pr) / (L + pr - pf) * t, pf / (L + pr - pf) * t};
    double dmz[2];
    patch_moment(dmz, v, &ts);
    /* The driveshaft moment at A moves the K&C and steering operating point too. */
    double kp = 0.0, lambda[2], mz_front = 0.0;
    if (v->drive.shaft_length_left_m > 0.0 && ts.fx_n[0] > 0.0) {
        if ((rc = kcs_budget__roll(&kp, lambda, v, err)))
            return rc;
        mz_front = kcs_traction__shaft_moment(v, ts.fx_n[0], kp * A) -
                   (with_pull ? 0.0 : kcs_traction__shaft_moment(v, ts.fx_n[0], 0.0));
    }
    kcs_steering_point sp;
    rc = ct ? kcs_budget__compute_tangent_shifted(out, v, A, speed, ct, xlt, yoff, dmz, mz_front,
                                                  &sp, err)
            : kcs_budget__compute_shifted(out, v, A, speed, yoff, dmz, mz_front, &sp, err);
    if (ct) {
        /* The tangent stiffness already carries the load shift and the combined slip: the
         * rows' stiffness at the static load with factor 1 makes those two rows 0. */
        const double mg = v->mass_kg * KCS_G_MPS2;
        ts.load_n[0] = mg * v->b_m / L, ts.load_n[1] = mg * v->a_m / L;
        ts.ellipse[0] = ts.ellipse[1] = 1.0;
    }
    const double m0 = with_pull && A == 0.0 && mz_front != 0.0 ? mz_front : (double)NAN;
    return rc ? rc : kcs_traction__rows(out, v, ax, yoff, mz_front, m0, (double)NAN, &ts, &sp,
                                        err);
}

int kcs_budget__compute_ax_turn(kcs_budget *out, const kcs_vehicle *v, double A, double ax,
                                double steer_rad, double speed, int with_pull, kcs_error *err)
{
    if (ax == 0.0)
        return kcs_budget_compute_at(out, v, A, speed, err);
    return ax_turn(out, v, A, ax, steer_rad, speed, with_pull, NULL, NULL, err);
}

int kcs_budget__tangent_ax_turn(kcs_budget *out, const kcs_vehicle *v, double A, double ax,
                                double steer_rad, double speed, const double ct[2],
                                const double xlt[2], kcs_error *err)
{
    if (ax == 0.0)
        return kcs_budget__compute_tangent(out, v, A, speed, ct, xlt, err);
    return ax_turn(out, v, A, ax, steer_rad, speed, 0, ct, xlt, err);
}
