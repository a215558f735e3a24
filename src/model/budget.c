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
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <kcsteer/budget.h>
#include <kcsteer/roll.h>
#include <kcsteer/steering.h>

#include "../base/base.h"
#include "model.h"
#include "steering_priv.h"

/* The row builder's pieces, inlined at -O2 too: the budget benchmark's inner loop. */
#define HOT static inline __attribute__((always_inline))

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

/* The design key (relative to the axle, or absolute) behind each row: an analysis that
 * fails because of a row names it, and the design turns the name into a file location. */
static const char *stiffness_key(const kcs_axle *ax)
{
    switch (ax->stiffness_model) {
    case KCS_STIFFNESS_AXLE: return "axle_cornering_stiffness";
    case KCS_STIFFNESS_TYRE: return "tyre.cornering_stiffness";
    default: return "tyre.cornering_stiffness.c1";
    }
}

static const char *row_key(const kcs_axle *ax, int row)
{
    static const char *const keys[KCS_ROW_COUNT] = {
        NULL, NULL, "roll_steer", "roll_camber", "lateral_force_steer", "lateral_force_camber",
        "tyre.pneumatic_trail", "aligning_torque_steer", "aligning_torque_camber",
        "steering.torsion_bar_stiffness"};
    if (row == KCS_ROW_LOAD_TRANSFER && ax->stiffness_model == KCS_STIFFNESS_COEFF)
        return "tyre.cornering_stiffness.c2";
    return keys[row] ? keys[row] : stiffness_key(ax);
}

/*
 * A cornering compliance that is not positive, or not a number: blame the row that makes
 * it so (a row that is not finite, else the most negative row against the tyres), at its
 * design key, with the tyres' key second. Never prints a value that is not finite.
 */
static int compliance_error(kcs_error *err, const kcs_axle *ax, const char *name,
                            const double r[KCS_ROW_COUNT], double sum, double A,
                            int gradient_given)
{
    const double u = KCS_DEG_PER_RAD * KCS_G_MPS2;
    char at[32] = "";
    if (A > 0.0)
        snprintf(at, sizeof at, " at %.3f g", A / KCS_G_MPS2);
    int worst = -1;
    for (int k = 0; k < KCS_ROW_COUNT && worst < 0; k++)
        if (!isfinite(r[k]))
            worst = k;
    if (worst >= 0 || !isfinite(sum)) {
        if (worst < 0) /* finite rows whose sum overflows: the largest one */
            for (int k = 0; k < KCS_ROW_COUNT; k++)
                if (worst < 0 || fabs(r[k]) > fabs(r[worst]))
                    worst = k;
        kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                      "%s cornering compliance cannot be computed%s: its %s row is not a finite "
                      "number (a value far outside the range of road vehicles)",
                      name, at, row_names[worst]);
        kcs_error_key(err, name, row_key(ax, worst), worst ? stiffness_key(ax) : "vehicle.mass");
        return KCS_ERANGE;
    }
    worst = KCS_ROW_TYRE;
    for (int k = 0; k < KCS_ROW_COUNT; k++)
        if (r[k] < r[worst])
            worst = k;
    if (worst == KCS_ROW_TYRE || !(r[worst] < 0.0))
        kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                      "%s cornering compliance is %.4g deg/g%s, not positive: the tyres give "
                      "%.4g deg/g", name, sum * u, at, r[KCS_ROW_TYRE] * u);
    else
        kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                      "%s cornering compliance is %.4g deg/g%s, not positive: the %s row "
                      "(%.4g deg/g) outweighs the tyres (%.4g deg/g)",
                      name, sum * u, at, row_names[worst], r[worst] * u, r[KCS_ROW_TYRE] * u);
    /* The roll rows scale with the roll gradient: when it is given, it is the second key. */
    const int roll_row = worst == KCS_ROW_ROLL_STEER || worst == KCS_ROW_ROLL_CAMBER;
    kcs_error_key(err, name, row_key(ax, worst),
                  worst == KCS_ROW_TYRE ? "vehicle.mass"
                  : roll_row && gradient_given ? "roll.gradient" : stiffness_key(ax));
    return KCS_ERANGE;
}

const char *kcs_budget_row_name(kcs_budget_row row)
{
    return (unsigned)row < KCS_ROW_COUNT ? row_names[row] : "unknown";
}

double kcs_budget_roll_gradient(const kcs_vehicle *v)
{
    kcs_roll_props rp;
    return kcs_roll_compute(&rp, v, NULL) == KCS_OK ? rp.gradient_rad_per_mps2 : 0.0;
}

void kcs_budget_state_init(kcs_budget_state *st, double A, double speed)
{
    memset(st, 0, sizeof *st);
    st->reference_ay_mps2 = A;
    st->speed_mps = speed;
}

/* One roll solve gives the gradient and both axles' load transfer. */
static int solve_roll(kcs_budget_state *st, const kcs_vehicle *v, kcs_error *err)
{
    kcs_roll_props rp;
    int rc = kcs_roll_compute(&rp, v, err);
    if (rc)
        return rc;
    st->roll_gradient_rad_per_mps2 = rp.gradient_rad_per_mps2;
    st->load_transfer_n_per_mps2[0] = rp.front.load_transfer_n_per_mps2;
    st->load_transfer_n_per_mps2[1] = rp.rear.load_transfer_n_per_mps2;
    const double L = v->a_m + v->b_m, m = v->mass_kg;
    st->axle_mass_kg[0] = m * v->b_m / L;
    st->axle_mass_kg[1] = m * v->a_m / L;
    st->solved |= KCS_BUDGET_ROLL;
    return KCS_OK;
}

/* The axle forces per unit ay with the tyre forces a pneumatic trail behind each axle
 * (F_f is kcs_steering_front_force_per_ay()). */
static void axle_forces(double F[2], const kcs_vehicle *v)
{
    const double L = v->a_m + v->b_m, m = v->mass_kg;
    const double pf = v->front.pneumatic_trail_m, pr = v->rear.pneumatic_trail_m;
    F[0] = m * (v->b_m + pr) / (L + pr - pf);
    F[1] = m * (v->a_m - pf) / (L + pr - pf);
}

/* Steering compliance at the front force of the reference ay (include/kcsteer/steering.h). */
/* The solve's point goes to @p keep when given (the torque-steer pull reuses it); @p direct:
 * Newton from the closed-form root (steering_priv.h; the budget at ax != 0 only). */
static int solve_steering_at(kcs_budget_state *st, const kcs_vehicle *v, double force,
                             kcs_steering_point *keep, int direct, kcs_error *err)
{
    kcs_steering_point local, *sp = keep ? keep : &local;
    int rc = direct ? kcs_steering__solve_direct(sp, v, force, st->speed_mps, err)
                    : kcs_steering_solve(sp, v, force, st->speed_mps, err);
    if (rc)
        return rc;
    const double spf = sp->compliance_per_force_rad_per_n;
    st->steer_per_force_rad_per_n = spf;
    st->torsion_bar_torque_nm = sp->torsion_bar_torque_nm;
    st->steering_stiffness_nm_per_rad =
        spf > 0.0 ? (v->front.pneumatic_trail_m + v->steering.caster_trail_m) / spf : 0.0;
    st->solved |= KCS_BUDGET_STEERING;
    return KCS_OK;
}

static int solve_steering(kcs_budget_state *st, const kcs_vehicle *v, kcs_error *err)
{
    axle_forces(st->lateral_force_per_ay_kg, v);
    return solve_steering_at(st, v, st->lateral_force_per_ay_kg[0] * st->reference_ay_mps2, NULL,
                             0, err);
}

int kcs_budget_state_solve(kcs_budget_state *st, const kcs_vehicle *v, unsigned parts,
                           kcs_error *err)
{
    int rc = KCS_OK;
    if (parts & KCS_BUDGET_ROLL)
        rc = solve_roll(st, v, err);
    if (!rc && (parts & KCS_BUDGET_STEERING))
        rc = solve_steering(st, v, err);
    return rc;
}

int kcs_budget__roll(double *kp, double lambda[2], const kcs_vehicle *v, kcs_error *err)
{
    kcs_budget_state st;
    kcs_budget_state_init(&st, 0.0, KCS_REFERENCE_SPEED_MPS);
    int rc = solve_roll(&st, v, err);
    *kp = st.roll_gradient_rad_per_mps2;
    lambda[0] = st.load_transfer_n_per_mps2[0];
    lambda[1] = st.load_transfer_n_per_mps2[1];
    return rc;
}

/* The inner wheel unloaded: blame the larger part of the load transfer, geometric (the
 * roll centre) or elastic (the CG height's roll moment), with the track second. */
static int unloaded_error(kcs_error *err, const kcs_axle *ax, const char *name, double m,
                          double lambda, double A, double fz0)
{
    const double geometric = m * ax->roll_centre_height_m / ax->track_m;
    const char *key = !isfinite(geometric) || fabs(geometric) >= 0.5 * fabs(lambda)
                          ? "roll_centre_height" : "vehicle.cg_height";
    if (!isfinite(lambda * A) || !isfinite(fz0))
        kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                      "the %s load transfer cannot be computed: it is not a finite number (a "
                      "value far outside the range of road vehicles)", name);
    else
        kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                      "the inner %s wheel is unloaded at %.3f g: load transfer %.4g N per wheel "
                      "against a static load of %.4g N", name, A / KCS_G_MPS2, lambda * A, fz0);
    kcs_error_key(err, name, key, "track");
    return KCS_ERANGE;
}

/* An axle stiffness that is not positive: with C(Fz) = c1 Fz + c2 Fz^2 it is c2 against
 * the load; otherwise the stiffness (or the mass that loads it) is out of range. */
static int stiffness_error(kcs_error *err, const kcs_axle *ax, const char *name,
                           const axle_work *w, double A, double fz0)
{
    const int coeff = ax->stiffness_model == KCS_STIFFNESS_COEFF;
    if (!isfinite(w->c0) || !isfinite(w->ca) || !isfinite(fz0)) {
        kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                      "the %s axle cornering stiffness at the static load cannot be computed: it "
                      "is not a finite number (a value far outside the range of road vehicles)",
                      name);
        kcs_error_key(err, name, stiffness_key(ax), "vehicle.mass");
    } else if (!(w->c0 > 0.0)) {
        kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                      "the %s axle cornering stiffness is %.4g N/rad at the static load of %.4g N "
                      "per wheel, not positive%s",
                      name, w->c0, fz0, coeff ? ": c2 Fz^2 outweighs c1 Fz" : "");
        kcs_error_key(err, name, coeff ? "tyre.cornering_stiffness.c2" : stiffness_key(ax),
                      "vehicle.mass");
    } else {
        kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                      "the %s axle cornering stiffness falls to %.4g N/rad at %.3f g, not "
                      "positive: c2 with the load transfer outweighs c1",
                      name, w->ca, A / KCS_G_MPS2);
        kcs_error_key(err, name, "tyre.cornering_stiffness.c2", "roll_centre_height");
    }
    return KCS_ERANGE;
}

/*
 * Above 0 g a failure belongs to the reference ay asked for, not to the design (which
 * analyses at 0 g): no result there (KCS_EINFEASIBLE), and no key to blame.
 */
static int beyond_reference(int rc, double A, kcs_error *err)
{
    if (rc == KCS_ERANGE && A > 0.0) {
        if (err) {
            err->code = KCS_EINFEASIBLE;
            err->key[0][0] = err->key[1][0] = '\0';
        }
        return KCS_EINFEASIBLE;
    }
    return rc;
}

/* kcs_budget__axle_setup(), inline in the row builder (its hot path). */
HOT int axle_setup(axle_work *w, const kcs_axle *ax, double m, double F, double lambda,
                    double A, const char *name, kcs_error *err)
{
    double fz0 = 0.5 * m * KCS_G_MPS2;
    w->m = m;
    w->F = F;
    w->lambda = lambda;
    w->dca = 0.0;
    w->yoff = w->dmz = w->mzoff = 0.0;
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
            return beyond_reference(unloaded_error(err, ax, name, m, lambda, A, fz0), A, err);
        double k = 2.0 * ax->cornering_c2_per_rad_n * lambda * lambda;
        w->ca = w->c0 + k * A * A;
        w->dca = 2.0 * k * A;
    }
    if (!(w->c0 > 0.0) || !(w->ca > 0.0) || !isfinite(w->c0) || !isfinite(w->ca))
        return beyond_reference(stiffness_error(err, ax, name, w, A, fz0), A, err);
    switch (ax->camber_model) {
    case KCS_CAMBER_TYRE: w->cgam = 2.0 * ax->camber_stiffness_n_per_rad; break;
    case KCS_CAMBER_COEFF: w->cgam = ax->camber_coefficient_per_rad * 2.0 * fz0; break;
    case KCS_CAMBER_NONE:
    default: w->cgam = 0.0; break;
    }
    w->cg = w->cgam / w->c0;
    return KCS_OK;
}

int kcs_budget__axle_setup(axle_work *w, const kcs_axle *ax, double m, double F, double lambda,
                           double A, const char *name, kcs_error *err)
{
    return axle_setup(w, ax, m, F, lambda, A, name, err);
}

double kcs_budget__kc(double gradient, const kcs_curve *table, double x, double *slope)
{
    if (table->n >= 2)
        return kcs_curve_eval_odd(table, x, slope);
    *slope = gradient;
    return gradient * x;
}

int kcs_budget_compute(kcs_budget *out, const kcs_vehicle *v, double A, kcs_error *err)
{
    return kcs_budget_compute_at(out, v, A, KCS_REFERENCE_SPEED_MPS, err);
}

/* The tangent axle stiffnesses of kcs_budget__compute_tangent() must be positive. */
static int tangent_error(kcs_error *err, const kcs_vehicle *v, int i, double A)
{
    kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                  "the %s axle tangent cornering stiffness is not positive at %.3f g",
                  i ? "rear" : "front", A / KCS_G_MPS2);
    kcs_error_key(err, i ? "rear" : "front", stiffness_key(i ? &v->rear : &v->front),
                  "vehicle.mass");
    return beyond_reference(KCS_ERANGE, A, err);
}

/* The rows of one axle (docs/conventions.md); the load-transfer row takes the linear C(A)
 * (ct NULL) or the given tangent stiffness and load-transfer sensitivity. */
HOT double axle_rows(double r[KCS_ROW_COUNT], const kcs_axle *ax, const axle_work *w,
                     double kp, double A, double steer_c, const double *ct, const double *xlt)
{
    const double p = ax->pneumatic_trail_m;
    /* K&C terms: local slopes at this ay's roll angle, wheel force and wheel moment. */
    const double phi = kp * A, fw = 0.5 * (w->F * A + w->yoff), mz = p * fw + w->dmz * 2.0 * fw + w->mzoff;
    double eps, gp, ey, gy, en, gn;
    kcs_budget__kc(ax->roll_steer, &ax->roll_steer_table, phi, &eps);
    double gam = kcs_budget__kc(ax->roll_camber, &ax->roll_camber_table, phi, &gp);
    kcs_budget__kc(ax->lateral_force_steer_rad_per_n, &ax->lateral_force_steer_table, fw, &ey);
    gam += kcs_budget__kc(ax->lateral_force_camber_rad_per_n, &ax->lateral_force_camber_table, fw, &gy);
    kcs_budget__kc(ax->aligning_torque_steer_rad_per_nm, &ax->aligning_torque_steer_table, mz, &en);
    gam += kcs_budget__kc(ax->aligning_torque_camber_rad_per_nm, &ax->aligning_torque_camber_table, mz, &gn);
    /* All slip per unit axle force at static stiffness (rad/N). */
    const double c = 1.0 / w->c0 + 0.5 * (ey + w->cg * gy) + 0.5 * p * (en + w->cg * gn) + steer_c;
    /* Camber (leaning out) at A and its slope: the load-transfer row needs both. */
    const double dgam = gp * kp + 0.5 * w->F * (gy + p * gn);
    double lt;
    if (ct)
        lt = (w->F + w->cgam * dgam) * (1.0 / *ct - 1.0 / w->c0) - *xlt / *ct;
    else
        lt = (w->F + w->cgam * dgam) * (1.0 / w->ca - 1.0 / w->c0) -
             (w->F * A + w->yoff + w->cgam * gam) * w->dca / (w->ca * w->ca);
    const double row[KCS_ROW_COUNT] = {
        [KCS_ROW_TYRE] = w->m / w->c0,
        [KCS_ROW_LOAD_TRANSFER] = lt,
        [KCS_ROW_ROLL_STEER] = eps * kp,
        [KCS_ROW_ROLL_CAMBER] = w->cg * gp * kp,
        [KCS_ROW_LATERAL_FORCE_STEER] = 0.5 * ey * w->m,
        [KCS_ROW_LATERAL_FORCE_CAMBER] = 0.5 * w->cg * gy * w->m,
        [KCS_ROW_ALIGNING_TORQUE_SHIFT] = (w->F - w->m) * c,
        [KCS_ROW_ALIGNING_TORQUE_STEER] = 0.5 * en * p * w->m,
        [KCS_ROW_ALIGNING_TORQUE_CAMBER] = 0.5 * w->cg * gn * p * w->m,
        [KCS_ROW_STEERING_COMPLIANCE] = steer_c * w->m,
    };
    /* Summed in row order from the registers (not read back from @p r): the chain of ten
     * additions is the latency of the hot path. */
    double sum = 0.0;
    for (int k = 0; k < KCS_ROW_COUNT; k++) {
        r[k] = row[k];
        sum += row[k];
    }
    return sum;
}

/* The 2-DOF consequences of the compliances: effective stiffnesses, margins, speeds. */
HOT void finish(kcs_budget *out, const kcs_vehicle *v, axle_work *const ws[2],
                const double sums[2])
{
    kcs_axle_props *props[2] = {&out->front_axle, &out->rear_axle};
    for (int i = 0; i < 2; i++) {
        const axle_work *w = ws[i];
        *props[i] = (kcs_axle_props){w->m, w->F, w->c0, w->ca, w->cgam, w->cg, w->lambda,
                                     w->m / sums[i]};
    }
    kcs_budget__margins(out, v);
}


/*
 * build() writes every field of the budget but the traction and torque-steer ones (from
 * longitudinal_accel_mps2 on) and the padding after steering_compliance_skipped: those it
 * zeroes, as a memset of the whole would (budgets compare by their bytes), without that
 * memset per budget (a rep stos: a tenth of the hoisted budget's time). A new field must
 * be written or zeroed there: the size below is the reminder.
 */
_Static_assert(sizeof(kcs_budget) == 8 * (2 + 2 * KCS_ROW_COUNT + 1 + 6 + 16 + 5 + 1 +
                                          2 * KCS_TROW_COUNT + 1 + 2) &&
                   offsetof(kcs_budget, longitudinal_accel_mps2) ==
                       offsetof(kcs_budget, critical_speed_mps) + sizeof(double),
               "a new kcs_budget field: write it or zero it in build()");

static void zero_from(kcs_budget *out, size_t off)
{
    memset((char *)out + off, 0, sizeof *out - off);
}

/* A failure before the rows: the budget as zeroes with the reference, speed and (once the
 * roll is solved) its gradient, as build() has always left it. */
static int failed_early(kcs_budget *out, double A, double speed, double kp, int rc)
{
    memset(out, 0, sizeof *out);
    out->reference_ay_mps2 = A;
    out->speed_mps = speed;
    out->roll_gradient_rad_per_mps2 = kp;
    return rc;
}

/*
 * The one row builder of the linear (ct NULL) and the tangent budget, on the state @p st0:
 * the roll solve, the axle set-up, the tangent check, the steering solve, the rows. The
 * parts of the state already solved are not solved again.
 */
HOT int build(kcs_budget *out, const kcs_vehicle *v, const kcs_budget_state *st0,
              const double ct[2], const double xlt[2], const double sh[5],
              kcs_steering_point *sp, kcs_error *err)
{
    const double A = st0->reference_ay_mps2;
    if (!(A >= 0.0) || !isfinite(A))
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                             "reference lateral acceleration must be >= 0");
    kcs_budget_state st = *st0;
    int rc = st.solved & KCS_BUDGET_ROLL ? KCS_OK : solve_roll(&st, v, err);
    if (rc)
        return failed_early(out, A, st0->speed_mps, 0.0, rc);
    const double pf = v->front.pneumatic_trail_m;
    const double mf = st.axle_mass_kg[0], mr = st.axle_mass_kg[1];
    /* A solved steering part holds the forces (the shifted budget's state never has it). */
    if (!(st.solved & KCS_BUDGET_STEERING))
        axle_forces(st.lateral_force_per_ay_kg, v);
    const double Ff = st.lateral_force_per_ay_kg[0], Fr = st.lateral_force_per_ay_kg[1];
    const double kp = st.roll_gradient_rad_per_mps2;
    axle_work wf, wr;
    rc = axle_setup(&wf, &v->front, mf, Ff, st.load_transfer_n_per_mps2[0], A, "front", err);
    if (!rc)
        rc = axle_setup(&wr, &v->rear, mr, Fr, st.load_transfer_n_per_mps2[1], A, "rear", err);
    if (rc)
        return failed_early(out, A, st0->speed_mps, kp, rc);
    for (int i = 0; ct && i < 2; i++)
        if (!(ct[i] > 0.0) || !isfinite(xlt[i]))
            return failed_early(out, A, st0->speed_mps, kp, tangent_error(err, v, i, A));
    if (sh) {
        wf.yoff = sh[0], wr.yoff = sh[1], wf.dmz = sh[2], wr.dmz = sh[3], wf.mzoff = sh[4];
        /* As the solve: the moment of Fx as an equivalent force at the steering arm. */
        const double arm = pf + v->steering.caster_trail_m, yf = Ff * A + sh[0];
        if ((rc = solve_steering_at(&st, v, yf + (arm > 0.0 ? 2.0 * (sh[2] * yf + sh[4]) / arm : 0.0), sp, 1, err)))
            return failed_early(out, A, st0->speed_mps, kp, rc);
    } else if (!(st.solved & KCS_BUDGET_STEERING) && (rc = solve_steering_at(&st, v, Ff * A, NULL, 0, err)))
        return failed_early(out, A, st0->speed_mps, kp, rc);
    out->reference_ay_mps2 = A;
    out->speed_mps = st0->speed_mps;
    out->roll_gradient_rad_per_mps2 = kp;
    memset(&out->steering_compliance_skipped, 0,
           offsetof(kcs_budget, df_rad_per_mps2) - offsetof(kcs_budget, steering_compliance_skipped));
    out->steering_compliance_skipped = v->steering.kc_includes_steering_compliance;
    out->torsion_bar_torque_nm = st.torsion_bar_torque_nm;
    const double steer_per_force = st.steer_per_force_rad_per_n;
    out->steering_stiffness_nm_per_rad = st.steering_stiffness_nm_per_rad;

    const kcs_axle *axes[2] = {&v->front, &v->rear};
    axle_work *const ws[2] = {&wf, &wr};
    double *rows[2] = {out->front, out->rear};
    double sums[2];
    for (int i = 0; i < 2; i++) {
        sums[i] = axle_rows(rows[i], axes[i], ws[i], kp, A, i == 0 ? steer_per_force : 0.0,
                            ct ? &ct[i] : NULL, ct ? &xlt[i] : NULL);
        if (ct)
            ws[i]->ca = ct[i];
    }
    out->df_rad_per_mps2 = sums[0];
    out->dr_rad_per_mps2 = sums[1];
    out->k_rad_per_mps2 = sums[0] - sums[1];
    for (int i = 0; i < 2; i++)
        if (!(sums[i] > 0.0) || !isfinite(sums[i])) {
            zero_from(out, offsetof(kcs_budget, front_axle));
            return beyond_reference(
                compliance_error(err, axes[i], i ? "rear" : "front", rows[i], sums[i], A,
                                 v->roll.gradient_rad_per_mps2 >= 0.0),
                A, err);
        }
    finish(out, v, ws, sums);
    zero_from(out, offsetof(kcs_budget, longitudinal_accel_mps2));
    return KCS_OK;
}

/* The linear budget (no tangent, no shift): build() specialised, the hot path. */
static int build_linear(kcs_budget *out, const kcs_vehicle *v, const kcs_budget_state *st,
                        kcs_error *err)
{
    return build(out, v, st, NULL, NULL, NULL, NULL, err);
}

/* The tangent and the shifted budgets. */
static int build_general(kcs_budget *out, const kcs_vehicle *v, const kcs_budget_state *st,
                         const double ct[2], const double xlt[2], const double sh[5],
                         kcs_steering_point *sp, kcs_error *err)
{
    return build(out, v, st, ct, xlt, sh, sp, err);
}

int kcs_budget_compute_state(kcs_budget *out, const kcs_vehicle *v, const kcs_budget_state *st,
                             kcs_error *err)
{
    return build_linear(out, v, st, err);
}

int kcs_budget_compute_at(kcs_budget *out, const kcs_vehicle *v, double A, double speed,
                          kcs_error *err)
{
    kcs_budget_state st;
    kcs_budget_state_init(&st, A, speed);
    return build_linear(out, v, &st, err);
}

int kcs_budget__compute_shifted(kcs_budget *out, const kcs_vehicle *v, double A, double speed,
                                const double yoff[2], const double dmz[2], double mz_front,
                                kcs_steering_point *sp, kcs_error *err)
{
    kcs_budget_state st;
    kcs_budget_state_init(&st, A, speed);
    const double sh[5] = {yoff[0], yoff[1], dmz[0], dmz[1], mz_front};
    return build_general(out, v, &st, NULL, NULL, sh, sp, err);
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

int kcs_budget__compute_tangent(kcs_budget *out, const kcs_vehicle *v, double A, double speed,
                                const double ct[2], const double xlt[2], kcs_error *err)
{
    kcs_budget_state st;
    kcs_budget_state_init(&st, A, speed);
    return build_general(out, v, &st, ct, xlt, NULL, NULL, err);
}

int kcs_budget__compute_tangent_shifted(kcs_budget *out, const kcs_vehicle *v, double A,
                                        double speed, const double ct[2], const double xlt[2],
                                        const double yoff[2], const double dmz[2],
                                        double mz_front, kcs_steering_point *sp, kcs_error *err)
{
    kcs_budget_state st;
    kcs_budget_state_init(&st, A, speed);
    const double sh[5] = {yoff[0], yoff[1], dmz[0], dmz[1], mz_front};
    return build_general(out, v, &st, ct, xlt, sh, sp, err);
}
