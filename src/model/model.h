/* SPDX-License-Identifier: MIT */
/*
 * kcsteer internal: the model layer's interface for the layers above (docs/architecture.md):
 * the axle properties and K&C terms the budget shares with the reconciliation, the sweep
 * and the batch kernel, and the bounded ODE step the on-centre weave uses.
 */
#ifndef KCS_MODEL_H
#define KCS_MODEL_H

#include <math.h>

#include <gsl/gsl_odeiv2.h>

#include <kcsteer/bicycle.h>
#include <kcsteer/budget.h>
#include <kcsteer/steering.h>
#include <kcsteer/traction.h>

/** One axle at a lateral acceleration A (both tyres). */
typedef struct axle_work {
    double m;      ///< axle mass share, kg
    double F;      ///< axle lateral force per unit ay, kg
    double c0;     ///< cornering stiffness at static load, N/rad
    double ca;     ///< cornering stiffness at A (load transfer), N/rad
    double dca;    ///< dC/dA at A
    double cgam;   ///< camber stiffness, N/rad
    double cg;     ///< cgam / c0
    double lambda; ///< per-wheel load transfer per unit ay, N/(m/s^2)
    double yoff;   ///< axle force at A minus F A (the tractive force's lateral part), N
    double dmz;    ///< wheel aligning moment per N of axle force from Fx (m)
    double mzoff;  ///< wheel moment at A not from the tyre force: the driveshafts', N*m
} axle_work;

int kcs_budget__axle_setup(axle_work *w, const kcs_axle *ax, double m, double F, double lambda,
                           double A, const char *name, kcs_error *err);
/** The roll gradient @p kp and the per-wheel load transfer @p lambda (front, rear) of one
 *  roll solve; its error, located at the responsible key, when it fails (0s then). */
int kcs_budget__roll(double *kp, double lambda[2], const kcs_vehicle *v, kcs_error *err);
/** A K&C term: the table (odd-extended) when it has points, else gradient * x; *slope set. */
double kcs_budget__kc(double gradient, const kcs_curve *table, double x, double *slope);
/** The 2-DOF figures of a budget whose effective stiffnesses and K are set: stability
 *  margin, static margin, neutral steer point, characteristic and critical speeds (inline:
 *  the budget benchmark's inner loop). */
static inline void kcs_budget__margins(kcs_budget *out, const kcs_vehicle *v)
{
    const double L = v->a_m + v->b_m;
    const double cf = out->front_axle.effective_stiffness_n_per_rad;
    const double cr = out->rear_axle.effective_stiffness_n_per_rad;
    out->stability_margin_nm_per_rad = v->b_m * cr - v->a_m * cf;
    out->static_margin = out->stability_margin_nm_per_rad / (L * (cf + cr));
    out->neutral_steer_point_m = L * cr / (cf + cr);
    const double k = out->k_rad_per_mps2;
    out->characteristic_speed_mps = k > 0.0 ? sqrt(L / k) : (double)NAN;
    out->critical_speed_mps = k < 0.0 ? sqrt(-L / k) : (double)NAN;
}

/**
 * The budget at @p A with each axle's tyre state given instead of the linear C(Fz): the
 * tangent axle stiffness ct[i] (N/rad, both tyres, d(tyre force)/d(slip) at the operating
 * slip) and the load-transfer sensitivity xlt[i] = sum_w dT/dFz_w * dFz_w/dA (N per m/s^2,
 * the change of the tyre force at fixed slip as load transfers). The rows keep the
 * static stiffness C0 of the linear budget; the load_transfer row takes the rest:
 *   (F + Cgam gamma') (1/ct - 1/C0) - xlt/ct
 * (with ct = C(A) and xlt = alpha C'(A) this is kcs_budget_compute_at()'s row exactly).
 * For the Magic Formula it therefore also carries the tyre's saturation.
 */
int kcs_budget__compute_tangent(kcs_budget *out, const kcs_vehicle *v, double A, double speed,
                                const double ct[2], const double xlt[2], kcs_error *err);

/**
 * gsl_odeiv2_driver_apply() from *t to @p t1 (> *t) with a least step: fails with
 * GSL_ENOPROG when an accepted step that does not end at t1 is shorter than @p hmin.
 * (The driver's own hmin does not fail: it clamps the step and accepts its error.)
 * The step-count bound is the caller's, in its right-hand side.
 */
int kcs_bicycle__ode_advance(gsl_odeiv2_driver *d, double *t, double t1, double y[],
                             double hmin);

/** The words of an integration's failure (kcs_bicycle__ode_failed()). */
typedef struct kcs_ode_words {
    const char *name;      ///< "weave", "step-response"
    const char *rhs_hint;  ///< after "it needs more than N evaluations" ("" or " (...)")
    const char *step_hint; ///< after "its step fell below H s"
    int t_digits;          ///< significant digits of t in "failed at t = ... s"
} kcs_ode_words;

/**
 * Why kcs_bicycle__ode_advance() stopped at @p t of @p t_end, set in @p err: @p status is
 * the right-hand side's (KCS_EINTR: the stop flag; KCS_ENOCONVERGE: past @p max_rhs
 * evaluations), else @p st is GSL's (GSL_ENOPROG: a step below @p hmin; else a failure,
 * told by @p why, or gsl_strerror(st) when @p why is NULL). err->backend_status is @p st
 * unless interrupted. @return the status set.
 */
int kcs_bicycle__ode_failed(kcs_error *err, const kcs_ode_words *w, int status, int st, double t,
                            double t_end, size_t max_rhs, double hmin, const char *why);

/* The traction model (budget_traction.c, docs/traction.md), shared by the budget rows, the
 * reconciliation's solve and the g-g diagram. */
/** mu of @p ax's tyre at wheel load @p fz (drive/tyre.friction, else the Magic Formula's
 *  mu(Fz), else 1); @p fz_static is the default nominal load. */
double kcs_traction__friction(const kcs_axle *ax, double fz, double fz_static);

/** Change of the axle cornering stiffness (both tyres) when the axle load moves from
 *  @p w_static to @p w (N): 0 unless C(Fz) = c1 Fz + c2 Fz^2. */
double kcs_traction__stiffness_shift(const kcs_axle *ax, double w_static, double w);

/* FWD torque steer: the driveshaft moment per front wheel, toward the right (out of a
 * left turn), at axle tractive force fx_front and body roll phi (docs/traction.md). */
double kcs_traction__shaft_moment(const kcs_vehicle *v, double fx_front, double phi);

/** Add the traction rows at @p ax to @p out, a budget of kcs_budget_compute_at() or of
 *  kcs_budget__compute_shifted() with the same @p yoff (axle force offsets, or NULL) and
 *  front wheel moment @p mz_front (0 with NULL yoff). @p m0_known: the driveshaft moment
 *  at ay = 0 (the pull's) when known, else NaN; @p dm_known its slope with the reference
 *  ay at the reference ay per unit roll gradient (the torque-steer row's) when known,
 *  else NaN. @p ts: the traction state at @p ax
 *  when already computed, else NULL; @p sp: the steering point that budget solved (or
 *  NULL), reused by the torque-steer pull when its front force is the same. */
int kcs_traction__rows(kcs_budget *out, const kcs_vehicle *v, double ax, const double yoff[2],
                       double mz_front, double m0_known, double dm_known,
                       const kcs_traction_state *ts, const kcs_steering_point *sp,
                       kcs_error *err);
/** kcs_budget_compute_ax_turn(); without @p with_pull the operating point has only the
 *  driveshaft moment's change with roll (the sweep, which mirrors the turn in |ay|). */
int kcs_budget__compute_ax_turn(kcs_budget *out, const kcs_vehicle *v, double A, double ax,
                                double steer_rad, double speed, int with_pull, kcs_error *err);
/** kcs_budget_compute_at() with each axle's force F A + yoff[i], the wheel moment
 *  (p/2 + dmz[i]) times it, plus @p mz_front on each front wheel (torque steer): the rows
 *  at the numerical solve's operating point. @p sp (or NULL) receives the steering point
 *  solved there. */
int kcs_budget__compute_shifted(kcs_budget *out, const kcs_vehicle *v, double A, double speed,
                                const double yoff[2], const double dmz[2], double mz_front,
                                kcs_steering_point *sp, kcs_error *err);
/** kcs_budget__compute_tangent() at the operating point of kcs_budget__compute_shifted(). */
int kcs_budget__compute_tangent_shifted(kcs_budget *out, const kcs_vehicle *v, double A,
                                        double speed, const double ct[2], const double xlt[2],
                                        const double yoff[2], const double dmz[2],
                                        double mz_front, kcs_steering_point *sp, kcs_error *err);
/** The sweep's budget at ax with a saturating tyre: the tangent budget (ct, xlt: the
 *  sweep's tangent stiffness at the shifted loads with the combined-slip factor, so the
 *  longitudinal_transfer and combined_slip rows are in its tyre and load_transfer rows,
 *  and 0) at the turn's steer @p steer_rad, with the tractive_aligning, tractive_lateral
 *  and torque_steer rows at that tangent stiffness. */
int kcs_budget__tangent_ax_turn(kcs_budget *out, const kcs_vehicle *v, double A, double ax,
                                double steer_rad, double speed, const double ct[2],
                                const double xlt[2], kcs_error *err);

#endif
