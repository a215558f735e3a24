/* SPDX-License-Identifier: MIT */
/* kcsteer internal: the sweep's model and state (sweep.c), and the tyres of an axle at its
 * loads (sweep_tyres.c). */
#ifndef KCS_SWEEP_PRIV_H
#define KCS_SWEEP_PRIV_H

#include <kcsteer/design.h>
#include <kcsteer/steering.h>
#include <kcsteer/sweep.h>

#define PI 3.14159265358979323846
#define HALF_PI (0.5 * PI)

/* The longitudinal state of a constant-ax sweep (docs/traction.md): what the per-wheel
 * model adds at ax != 0 (sweep_ax.c). All zero / one at ax = 0. */
typedef struct sweep_ax {
    double ax;              ///< m/s^2
    double g[2];            ///< friction-ellipse factor of each axle's lateral characteristic
                            ///< (its initial slope; property file: the combined-slip factor)
    double gp[2];           ///< the factor of its peak (the ellipse; = g for typed tyres)
    double dfz[2];          ///< per-wheel static load change from the longitudinal transfer, N
    double fxf;             ///< front axle longitudinal force, N (its lateral component Fx_f delta)
    double kf, kr;          ///< share of Fx_f delta taken off the front, added to the rear tyres
    double dmz[2];          ///< patch moment per wheel per unit wheel lateral force, m
    double arm;             ///< front pneumatic + caster trail (the moment on the rack), m
    double kappa_hold;      ///< >= 0: curvature held in delta (constant-radius differences); < 0: A/U^2
} sweep_ax;

/** The state at @p ax (kcs_traction_state_compute()'s errors). ax = 0 sets the neutral state. */
int kcs_sweep__ax_setup(sweep_ax *s, const kcs_vehicle *v, double ax, kcs_error *err);

/** Tyre-force offsets of the two axles (magnitudes toward the turn) for road-wheel steer @p delta. */
void kcs_sweep__ax_forces(double out[2], const sweep_ax *s, double delta);

/** The equivalent front force on the rack of tyre force @p yf with the patch moments. */
double kcs_sweep__ax_rack_force(const sweep_ax *s, double yf);

/* Failure kinds of one axle at one ay. */
enum { AXLE_OK = 0, AXLE_SATURATED = 1, AXLE_LIFT = 2, AXLE_BAD_TYRE = 3 };

typedef struct tyre_model {
    const kcs_axle *ax;
    int mf;                 ///< Magic Formula on
    double C, E, mu0, sens, fzn;
    double xpeak;           ///< B alpha at a single tyre's peak; +inf when the curve has none
    double g;               ///< friction-ellipse scale of the characteristic (1 at ax = 0)
    double gp;              ///< scale of its peak (= g but with a property file)
} tyre_model;

typedef struct model {
    const kcs_vehicle *v;
    double m, L;
    double F[2];            ///< axle force per unit ay, kg
    double fz0[2];          ///< static wheel load, N
    double lambda[2];       ///< per-wheel load transfer per unit ay, N/(m/s^2)
    double kp;              ///< roll gradient, rad/(m/s^2)
    double ratio;           ///< overall steering ratio; 0 unknown
    tyre_model t[2];
    int any_mf;
    int speed_sensitive;    ///< a speed-indexed valve family: the state depends on U
    sweep_ax tx;            ///< the longitudinal state (sweep_ax.c)
} model;

typedef struct axle_state {
    double force;           ///< F_i A
    double fz[2], thrust[2], fy[2];
    double mz[2];           ///< aligning moment per wheel (kcsteer sign: resists the turn)
    double steer, camber, slip, eff;
    double ct, xlt, peak;
    double peak_slip;       ///< |slip| at the axle's peak, set when it saturates
    double grip;            ///< the tyres' peak S(alpha*) that target is held to; +inf
                            ///< unless computed (want_peak, a saturating or linear axle)
    double target;          ///< |F A + camber thrust|: what the tyres must give
    double a_abs;           ///< |A| of this state
    int fail;               ///< AXLE_*
} axle_state;

typedef struct state {
    double roll;
    double delta;           ///< road-wheel steer of Fx_f delta (magnitude toward the turn), rad
    axle_state ax[2];
    kcs_steering_point sp;
} state;

/* sweep.c, for the g-g (sweep_gg.c) */
/** The model of @p v at ax = 0 (set tx with kcs_sweep__ax_setup() and t[i].g for ax). */
void kcs_sweep__setup(model *md, const kcs_vehicle *v);
/** The steady state at ay @p A and speed @p U: KCS_OK, KCS_EINFEASIBLE (an axle's fail
 *  is set) or KCS_ENUMERIC. */
int kcs_sweep__eval(state *st, const model *md, double A, double U);

/** The state at @p A and @p U with axle-force offsets @p dforce (no Fx_f delta fixed point):
 *  KCS_OK, KCS_EINFEASIBLE (an axle's fail is set) or KCS_ENUMERIC (sweep.c). */
int kcs_sweep__eval_forces(state *st, const model *md, double A, double U, int want_peak,
                           const state *hint, const double dforce[2]);
/** The state with Fx_f delta at its converged steer (sweep_ax.c): the codes of
 *  kcs_sweep__eval_forces(); KCS_EINFEASIBLE when no steer gives a steady turn. */
int kcs_sweep__eval_near(state *st, const model *md, double A, double U, int want_peak,
                         const state *hint);

/* sweep_tyres.c */
/** Camber stiffness of one tyre at load @p fz. */
double kcs_sweep__camber_c(const kcs_axle *ax, double fz);
/** B alpha at the peak of a Magic Formula curve of shape @p C and curvature @p E (+inf
 *  when the curve has none). */
double kcs_sweep__mf_peak_x(double C, double E);
/** One wheel's aligning moment (N*m, kcsteer sign: > 0 resists a turn taken with slip
 *  @p slip > 0) from the property file at load @p fz and zero inclination: the part of
 *  Mz odd in the slip, so that it vanishes at 0 g as the constant trail's does. */
double kcs_sweep__mf_mz(const struct kcs_tyre_mf *t, double fz, double slip);
/** Solve one axle's tyres at its loads for target = F A + camber thrust (>= 0 or < 0). */
void kcs_sweep__axle_tyres(axle_state *s, const tyre_model *t, double lambda, int want_peak,
                           const axle_state *hint);

#endif
