/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the registry of named scalar metrics (over the budget, the 2-DOF model and the
 * quasi-static on-centre metrics). Definitions in docs/metrics.md.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/bicycle.h>
#include <kcsteer/budget.h>
#include <kcsteer/metrics.h>
#include <kcsteer/traction.h>
#include <kcsteer/oncentre.h>
#include <kcsteer/steering.h>
#include <kcsteer/sweep.h>
#include <kcsteer/units.h>

#include "../base/base.h"
#include "metrics_priv.h"

/* ---- did-you-mean ---------------------------------------------------------------------- */

/* ---- metrics ------------------------------------------------------------------------------ */

/* Where a metric's value comes from. */
typedef enum metric_source {
    SRC_BUDGET,    /* kcs_budget at (ay, speed) */
    SRC_MODES,     /* kcs_modes of the budget's 2-DOF model at speed */
    SRC_GAINS,     /* kcs_gains of the same, per road-wheel angle */
    SRC_GAINS_SWA, /* kcs_gains per steering-wheel angle (divided by the ratio) */
    SRC_ONCENTRE,  /* kcs_oncentre_metrics, quasi-static, at speed */
    SRC_ROW,       /* one budget row: offset = side * KCS_ROW_COUNT + row */
    SRC_ROW_SHARE, /* that row's signed share of K */
    SRC_LLTD,      /* front share of the lateral load transfer */
    SRC_SWEEP,     /* the constant-speed sweep's limit: ay (offset 0) or the axle (1) */
    SRC_STEP,      /* kcs_step_result of the budget's 2-DOF model at speed */
    SRC_RATES,     /* front share of the corner spring (offset 0) or wheel (1) rates */
    SRC_SWA_GRAD,  /* steering-wheel angle gradient N (L/U^2 + K) of the budget at (ay, speed) */
    SRC_SW_TORQUE, /* steady-state steering-wheel torque at ay (kcs_steering_at_ay) */
    SRC_PHASE,     /* phase lag of yaw rate (offset 0) or ay (1) per steer at the frequency */
    SRC_STEER,     /* the steering system directly (steer_value(): offset selects) */
} metric_source;

typedef struct metric_def {
    kcs_metric pub;        /* first: kcs_metric_at() hands out &pub */
    metric_source source;
    size_t offset;         /* of a double in the source struct */
    double scale;          /* SI -> the unit of the name */
} metric_def;

#define G KCS_G_MPS2
#define R2D KCS_DEG_PER_RAD
#define DEG_PER_G (R2D * G)              /* rad/(m/s^2) -> deg/g */
#define SENS (100.0 / (G * R2D))         /* (m/s^2)/rad -> g/100 deg */
#define AY KCS_METRIC_ARG_AY
#define SPD KCS_METRIC_ARG_SPEED
#define AX KCS_METRIC_ARG_AX
#define FRQ KCS_METRIC_ARG_FREQUENCY

#define BUD(name, unit, member, scale, desc) \
    {{name, unit, AY | SPD | AX, desc}, SRC_BUDGET, offsetof(kcs_budget, member), scale}
#define MOD(name, unit, member, scale, desc) \
    {{name, unit, AY | SPD | AX, desc}, SRC_MODES, offsetof(kcs_modes, member), scale}
#define GAIN(src, name, unit, member, scale, desc) \
    {{name, unit, AY | SPD | AX, desc}, src, offsetof(kcs_gains, member), scale}
#define OC(name, unit, member, scale, desc) \
    {{name, unit, SPD, desc}, SRC_ONCENTRE, offsetof(kcs_oncentre_metrics, member), scale}

static const metric_def defs[] = {
    BUD("K_deg_per_g", "deg/g", k_rad_per_mps2, DEG_PER_G,
        "understeer gradient K = Df - Dr (tangent, at the reference ay)"),
    BUD("Df_deg_per_g", "deg/g", df_rad_per_mps2, DEG_PER_G,
        "front cornering compliance: the sum of the front budget rows"),
    BUD("Dr_deg_per_g", "deg/g", dr_rad_per_mps2, DEG_PER_G,
        "rear cornering compliance: the sum of the rear budget rows"),
    BUD("characteristic_speed_mps", "m/s", characteristic_speed_mps, 1.0,
        "sqrt(L/K): the speed of the greatest yaw-rate gain; none unless K > 0"),
    BUD("critical_speed_mps", "m/s", critical_speed_mps, 1.0,
        "sqrt(-L/K): the 2-DOF model is unstable above it; none unless K < 0"),
    BUD("stability_margin_Nm_per_rad", "N*m/rad", stability_margin_nm_per_rad, 1.0,
        "b Cr - a Cf with the effective axle stiffnesses; > 0 is understeer"),
    BUD("static_margin", "", static_margin, 1.0,
        "(b Cr - a Cf)/(L (Cf + Cr)): neutral steer point behind the CG per wheelbase"),
    BUD("neutral_steer_point_m", "m", neutral_steer_point_m, 1.0,
        "distance of the neutral steer point behind the front axle, L Cr/(Cf + Cr)"),
    BUD("roll_gradient_deg_per_g", "deg/g", roll_gradient_rad_per_mps2, DEG_PER_G,
        "body roll per lateral acceleration, given or derived (0 when neither)"),
    MOD("yaw_damping_ratio", "", damping_ratio, 1.0,
        "damping ratio of the 2-DOF yaw/sideslip mode; none when unstable"),
    MOD("yaw_natural_frequency_hz", "Hz", natural_frequency_hz, 1.0,
        "undamped natural frequency of the 2-DOF mode; none when unstable"),
    MOD("yaw_damped_frequency_hz", "Hz", damped_frequency_hz, 1.0,
        "damped frequency of the 2-DOF mode; 0 when not oscillatory"),
    GAIN(SRC_GAINS, "yaw_rate_gain_per_s", "1/s", yaw_rate_gain_per_s, 1.0,
         "steady yaw rate per road-wheel angle, U/(L + K U^2), (rad/s)/rad"),
    GAIN(SRC_GAINS, "lateral_acceleration_gain_mps2_per_rad", "(m/s^2)/rad",
         lateral_acceleration_gain_mps2_per_rad, 1.0,
         "steady lateral acceleration per road-wheel angle, U^2/(L + K U^2)"),
    GAIN(SRC_GAINS, "curvature_gain_per_m_rad", "1/(m*rad)", curvature_gain_per_m_rad, 1.0,
         "steady path curvature per road-wheel angle, 1/(L + K U^2)"),
    GAIN(SRC_GAINS, "sideslip_gain", "rad/rad", sideslip_gain, 1.0,
         "steady sideslip at the CG per road-wheel angle"),
    GAIN(SRC_GAINS_SWA, "yaw_rate_gain_deg_per_s_per_deg_swa", "(deg/s)/deg",
         yaw_rate_gain_per_s, 1.0,
         "2-DOF steady yaw rate per steering-wheel angle: yaw_rate_gain_per_s / ratio"),
    GAIN(SRC_GAINS_SWA, "steering_sensitivity_g_per_100deg_swa", "g/100deg",
         lateral_acceleration_gain_mps2_per_rad, SENS,
         "2-DOF steady lateral acceleration per steering-wheel angle (linear, at the "
         "reference ay)"),
    OC("steering_sensitivity_0g_g_per_100deg", "g/100deg", sensitivity_0g_mps2_per_rad, SENS,
       "on-centre: slope of ay vs steering-wheel angle at 0 g"),
    OC("steering_sensitivity_0_1g_g_per_100deg", "g/100deg", sensitivity_01g_mps2_per_rad, SENS,
       "on-centre: slope of ay vs steering-wheel angle at 0.1 g"),
    OC("minimum_steering_sensitivity_g_per_100deg", "g/100deg", min_sensitivity_mps2_per_rad,
       SENS, "on-centre: least steering sensitivity from 0 to 0.15 g"),
    OC("torque_gradient_0g_Nm_per_g", "N*m/g", torque_gradient_0g_nm_per_mps2, G,
       "on-centre: slope of steering-wheel torque vs ay at 0 g"),
    OC("torque_gradient_0_1g_Nm_per_g", "N*m/g", torque_gradient_01g_nm_per_mps2, G,
       "on-centre: slope of steering-wheel torque vs ay at 0.1 g"),
    OC("torque_at_0_1g_Nm", "N*m", torque_01g_nm, 1.0,
       "on-centre: steering-wheel torque at 0.1 g (mean of winding and returning)"),
    OC("steering_stiffness_Nm_per_deg", "N*m/deg", steering_stiffness_nm_per_rad, 1.0 / R2D,
       "on-centre: slope of steering-wheel torque vs steering-wheel angle at 0 g"),
    OC("yaw_rate_gain_deg_per_s_per_deg", "(deg/s)/deg", yaw_gain_per_s, 1.0,
       "on-centre: slope of yaw rate vs steering-wheel angle at 0 g"),
    OC("torque_at_0g_Nm", "N*m", torque_at_0g_nm, 1.0,
       "on-centre: half-width of the torque-ay loop at 0 g (friction)"),
    OC("lateral_acceleration_deadband_g", "g", ay_deadband_mps2, 1.0 / G,
       "on-centre: ay width of the torque-ay loop at zero torque (friction)"),
    OC("torque_deadband_deg", "deg", torque_deadband_rad, R2D,
       "on-centre: steering-wheel angle width of the torque-angle loop at zero torque"),
    OC("steering_hysteresis_deg", "deg", hysteresis_rad, R2D,
       "on-centre: steering-wheel angle width of the ay-angle loop at 0 g"),
    {{"load_transfer_distribution_front_pct", "%", AY | SPD,
      "front axle's share of the total lateral load transfer at the reference ay"},
     SRC_LLTD, 0, 100.0},
    {{"spring_rate_distribution_front_pct", "%", 0,
      "front share of the corner spring rates, kf/(kf + kr); none unless both are given"},
     SRC_RATES, 0, 100.0},
    {{"wheel_rate_distribution_front_pct", "%", 0,
      "front share of the wheel rates k MR^2 (MR: spring per wheel travel); none unless both "
      "springs are given"},
     SRC_RATES, 1, 100.0},
    {{"yaw_rate_response_time_s", "s", AY | SPD,
      "2-DOF step steer: first time the yaw rate reaches 90 % of its steady value; none "
      "when unstable"},
     SRC_STEP, offsetof(kcs_step_result, yaw_rate_response_time_s), 1.0},
    {{"lateral_acceleration_response_time_s", "s", AY | SPD,
      "2-DOF step steer: first time ay reaches 90 % of its steady value; none when unstable"},
     SRC_STEP, offsetof(kcs_step_result, lateral_acceleration_response_time_s), 1.0},
    {{"yaw_rate_overshoot_pct", "%", AY | SPD,
      "2-DOF step steer: peak yaw rate above its steady value, per steady value; 0 without "
      "overshoot, none when unstable"},
     SRC_STEP, offsetof(kcs_step_result, yaw_rate_overshoot), 100.0},
    {{"torque_gradient_at_ay_Nm_per_g", "N*m/g", AY | SPD,
      "slope of the frictionless steering-wheel torque vs ay at the reference ay"},
     SRC_STEER, 0, G},
    {{"parking_effort_Nm", "N*m", 0,
      "steering-wheel torque at standstill at full lock, winding on (needs front parking_torque)"},
     SRC_STEER, 2, 1.0},
    {{"valve_curve_end_pressure_MPa", "MPa", 0,
      "highest last-knot pressure of the design's valve curves (0 without assist)"},
     SRC_STEER, 3, 1e-6},
    {{"limit_ay_g", "g", SPD,
      "limit lateral acceleration of the constant-speed sweep, where an axle saturates; none "
      "without a saturating tyre or below 1.5 g"},
     SRC_SWEEP, 0, 1.0 / G},
    {{"limit_axle", "", SPD,
      "the axle that saturates first in that sweep: 0 front (plough), 1 rear (spin); none "
      "when there is no limit"},
     SRC_SWEEP, 1, 1.0},
    /* Steering-system and frequency-response metrics: their own sources, below. */
    {{"swa_gradient_deg_per_g", "deg/g", AY | SPD,
      "steering-wheel angle gradient at constant speed, ratio (L/U^2 + K), K tangent at the "
      "reference ay"},
     SRC_SWA_GRAD, 0, DEG_PER_G},
    {{"steering_wheel_torque_Nm", "N*m", AY | SPD,
      "steady-state steering-wheel torque at the reference ay (frictionless, as `steering`)"},
     SRC_SW_TORQUE, 0, 1.0},
    {{"yaw_rate_phase_lag_deg", "deg", AY | SPD | FRQ,
      "2-DOF frequency response: lag of the yaw rate behind the steer at the frequency; none "
      "when unstable"},
     SRC_PHASE, 0, 1.0},
    {{"lateral_acceleration_phase_lag_deg", "deg", AY | SPD | FRQ,
      "2-DOF frequency response: lag of ay behind the steer at the frequency; none when "
      "unstable"},
     SRC_PHASE, 1, 1.0},
};

/* The budget rows as metrics: looked up by name and evaluated like the table above, but not
 * listed by kcs_metric_at() (compare and sensitivity show the rows already). */
#define ROW(side, s, row, r)                                                                   \
    {{"budget_" side "_" r "_deg_per_g", "deg/g", AY | SPD, side " budget row " r},          \
     SRC_ROW, (size_t)(s) * KCS_ROW_COUNT + (row), DEG_PER_G},                                \
    {{"budget_" side "_" r "_share_pct", "%", AY | SPD,                                        \
      "share of K of the " side " budget row " r " (rear rows count negative)"},             \
     SRC_ROW_SHARE, (size_t)(s) * KCS_ROW_COUNT + (row), 100.0}
#define ROWS(row, r) ROW("front", 0, row, r), ROW("rear", 1, row, r)

static const metric_def row_defs[] = {
    ROWS(KCS_ROW_TYRE, "tyre"),
    ROWS(KCS_ROW_LOAD_TRANSFER, "load_transfer"),
    ROWS(KCS_ROW_ROLL_STEER, "roll_steer"),
    ROWS(KCS_ROW_ROLL_CAMBER, "roll_camber"),
    ROWS(KCS_ROW_LATERAL_FORCE_STEER, "lateral_force_steer"),
    ROWS(KCS_ROW_LATERAL_FORCE_CAMBER, "lateral_force_camber"),
    ROWS(KCS_ROW_ALIGNING_TORQUE_SHIFT, "aligning_torque_shift"),
    ROWS(KCS_ROW_ALIGNING_TORQUE_STEER, "aligning_torque_steer"),
    ROWS(KCS_ROW_ALIGNING_TORQUE_CAMBER, "aligning_torque_camber"),
    ROWS(KCS_ROW_STEERING_COMPLIANCE, "steering_compliance"),
};

#define N_ROW_DEFS (sizeof row_defs / sizeof row_defs[0])

#define N_DEFS (sizeof defs / sizeof defs[0])

size_t kcs_metric_count(void)
{
    return N_DEFS;
}

const kcs_metric *kcs_metric_at(size_t i)
{
    return i < N_DEFS ? &defs[i].pub : NULL;
}

/* Metric j of both tables: defs first, then row_defs. */
static const metric_def *def_at(size_t j)
{
    return j < N_DEFS ? &defs[j] : j < N_DEFS + N_ROW_DEFS ? &row_defs[j - N_DEFS] : NULL;
}

static const metric_def *find_def(const kcs_metric *m)
{
    for (size_t j = 0; j < N_DEFS + N_ROW_DEFS; j++)
        if (m == &def_at(j)->pub)
            return def_at(j);
    return NULL;
}

/* The quasi-static part (oncentre.h) an on-centre metric is computed in; 0 (all) for a
 * member not listed, so a new one is never left NaN. */
static unsigned oc_part(size_t offset)
{
#define OCP(member, part) \
    if (offset == offsetof(kcs_oncentre_metrics, member)) \
        return part;
    OCP(sensitivity_0g_mps2_per_rad, KCS_ONCENTRE_QS_SENSITIVITY)
    OCP(sensitivity_01g_mps2_per_rad, KCS_ONCENTRE_QS_SENSITIVITY)
    OCP(yaw_gain_per_s, KCS_ONCENTRE_QS_SENSITIVITY)
    OCP(min_sensitivity_mps2_per_rad, KCS_ONCENTRE_QS_MIN_SENSITIVITY)
    OCP(min_sensitivity_ay_mps2, KCS_ONCENTRE_QS_MIN_SENSITIVITY)
    OCP(torque_gradient_0g_nm_per_mps2, KCS_ONCENTRE_QS_TORQUE)
    OCP(torque_gradient_01g_nm_per_mps2, KCS_ONCENTRE_QS_TORQUE)
    OCP(torque_01g_nm, KCS_ONCENTRE_QS_TORQUE)
    OCP(steering_stiffness_nm_per_rad, KCS_ONCENTRE_QS_TORQUE)
    OCP(torque_at_0g_nm, KCS_ONCENTRE_QS_FRICTION)
    OCP(ay_deadband_mps2, KCS_ONCENTRE_QS_FRICTION)
    OCP(torque_deadband_rad, KCS_ONCENTRE_QS_FRICTION)
    OCP(hysteresis_rad, KCS_ONCENTRE_QS_FRICTION)
#undef OCP
    return 0;
}

/* The quasi-static parts the on-centre metrics of a set need (0: none or all). */
static unsigned oc_parts(const kcs_metric *const *ms, size_t n)
{
    unsigned parts = 0;
    for (size_t k = 0; k < n; k++) {
        const metric_def *d = find_def(ms[k]);
        if (d && d->source == SRC_ONCENTRE) {
            const unsigned p = oc_part(d->offset);
            if (!p)
                return 0;
            parts |= p;
        }
    }
    return parts;
}

int kcs_metric__known(const kcs_metric *m)
{
    return m && find_def(m) != NULL;
}

int kcs_metric_lookup(const kcs_metric **out, const char *name, kcs_error *err)
{
    if (out)
        *out = NULL;
    if (!out || !name)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "no metric name given");
    const size_t n_all = N_DEFS + N_ROW_DEFS;
    size_t best = 99, best_i = 0;
    for (size_t i = 0; i < n_all; i++) {
        if (strcmp(def_at(i)->pub.name, name) == 0) {
            *out = &def_at(i)->pub;
            return KCS_OK;
        }
        size_t d = kcs_edit_distance(name, def_at(i)->pub.name, 0);
        if (d < best) {
            best = d;
            best_i = i;
        }
    }
    size_t nl = strlen(name);
    if (best > kcs_edit_limit(nl)) {
        /* The name without its unit suffix: "critical_speed" for "critical_speed_mps". */
        best_i = n_all;
        for (size_t i = 0; i < n_all && best_i == n_all; i++)
            if (nl && strncmp(def_at(i)->pub.name, name, nl) == 0 && def_at(i)->pub.name[nl] == '_')
                best_i = i;
    }
    if (best_i < n_all)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "unknown metric '%.80s'; did you mean '%s'?",
                             name, def_at(best_i)->pub.name);
    return kcs_error_set(err, KCS_EINVAL, NOLOC, "unknown metric '%.80s'", name);
}

static double member(const void *base, size_t offset)
{
    double x;
    memcpy(&x, (const char *)base + offset, sizeof x);
    return x;
}

/* A budget-derived metric (SRC_BUDGET, SRC_ROW, SRC_ROW_SHARE, SRC_LLTD) from @p b. */
static double budget_value(const metric_def *d, const kcs_budget *b)
{
    if (d->source == SRC_BUDGET)
        return member(b, d->offset) * d->scale;
    if (d->source == SRC_LLTD) {
        /* Per-wheel load transfer per ay; the wheel count is the same front and rear. */
        double f = b->front_axle.load_transfer_n_per_mps2, r = b->rear_axle.load_transfer_n_per_mps2;
        return f + r > 0.0 ? d->scale * f / (f + r) : (double)NAN;
    }
    size_t row = d->offset % KCS_ROW_COUNT;
    int rear = d->offset >= KCS_ROW_COUNT;
    double x = rear ? b->rear[row] : b->front[row];
    if (d->source == SRC_ROW)
        return x * d->scale;
    /* K = Df - Dr: a rear row adds -x to K. No share of a zero K. */
    double k = b->k_rad_per_mps2;
    return k != 0.0 ? d->scale * (rear ? -x : x) / k : (double)NAN;
}

/* The limit of the constant-speed sweep at @p speed: out[0] ay in m/s^2, out[1] the axle
 * (0, 1), both NaN when the sweep ends elsewhere (linear tyres, ay max, wheel lift). */
static int sweep_limit(double out[2], const kcs_vehicle *v, double speed, kcs_error *err)
{
    out[0] = out[1] = NAN;
    kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
    o.test = KCS_TEST_CONSTANT_SPEED;
    o.speed_mps = speed;
    size_t cap = kcs_sweep_capacity(v, &o);
    kcs_sweep_point *pts = cap ? malloc(cap * sizeof *pts) : NULL;
    if (!pts)
        return kcs_error_set(err, KCS_ENOMEM, NOLOC, "limit: out of memory");
    kcs_sweep_summary sum;
    int rc = kcs_sweep_compute(pts, cap, &sum, v, &o, err);
    free(pts);
    if (rc == KCS_OK && sum.stop == KCS_SWEEP_STOP_SATURATION && sum.limiting_axle >= 0) {
        out[0] = sum.limit_ay_mps2;
        out[1] = sum.limiting_axle;
    }
    return rc;
}

/* The step steer of @p bike at @p speed: 1 deg of road-wheel steer (the model is linear), 5 s
 * as `kcsteer response`, sampled every 1 ms. An unstable speed has no step metrics (NaN). */
static int step_metrics(kcs_step_result *out, const kcs_bicycle *bike, double speed,
                        kcs_error *err)
{
    kcs_modes md;
    kcs_bicycle_modes(&md, bike, speed);
    if (!(md.damping_ratio > 0.0)) {
        memset(out, 0, sizeof *out);
        out->yaw_rate_response_time_s = out->lateral_acceleration_response_time_s = NAN;
        out->yaw_rate_overshoot = NAN;
        return KCS_OK;
    }
    return kcs_bicycle_step_response(out, bike, speed, 1.0 / R2D, 5.0, 1e-3, NULL, NULL, NULL,
                                     NULL, 0, err);
}

/* SRC_RATES: straight from the design, no computation shared. */
static double rate_value(const metric_def *d, const kcs_vehicle *v)
{
    double k[2];
    const kcs_axle *ax[2] = {&v->front, &v->rear};
    for (int i = 0; i < 2; i++) {
        double mr = ax[i]->spring_motion_ratio > 0.0 ? ax[i]->spring_motion_ratio : 1.0;
        k[i] = ax[i]->spring_rate_n_per_m * (d->offset ? mr * mr : 1.0);
        if (!(k[i] > 0.0))
            return (double)NAN;
    }
    return d->scale * k[0] / (k[0] + k[1]);
}

/* ---- steering-system and frequency-response metrics ---------------------------------- */

/* Which of these sources need an overall steering ratio. */
static int needs_ratio(metric_source s)
{
    return s == SRC_GAINS_SWA || s == SRC_SWA_GRAD || s == SRC_SW_TORQUE;
}

static int no_ratio(kcs_error *err, const kcs_metric *m)
{
    kcs_error_set(err, KCS_EINVAL, NOLOC,
                  "%s needs a steering ratio (steering.ratio, or steering_arm with rack_c_factor)",
                  m->name);
    kcs_error_key(err, NULL, "steering.ratio", NULL);
    return KCS_EINVAL;
}

/* SRC_SWA_GRAD: at constant speed delta = (L/U^2 + K) ay to first order about the reference
 * ay, K the budget's tangent; the driver turns the wheel N times that (the steering
 * compliance is a budget row of K). */
static double swa_gradient(const metric_def *d, const kcs_vehicle *v, const kcs_budget *b,
                           double speed)
{
    const double L = kcs_vehicle_wheelbase(v);
    return d->scale * kcs_steering_ratio(&v->steering) * (L / (speed * speed) + b->k_rad_per_mps2);
}

/* SRC_SW_TORQUE: the quasi-static (frictionless) torque of the steady turn at ay, the
 * `steering` command's torque curve; the road-wheel angle does not change the torque. */
static int sw_torque(double *out, const metric_def *d, const kcs_vehicle *v, double ay,
                     double speed, kcs_error *err)
{
    kcs_steering_ay sa;
    int rc = kcs_steering_at_ay(&sa, v, ay, speed, 0.0, err);
    if (rc == KCS_OK)
        *out = d->scale * sa.point.steering_wheel_torque_nm;
    return rc;
}

/* SRC_PHASE: -arg(H(j 2 pi f)) of the budget's 2-DOF model; an unstable model has no
 * steady sinusoidal response, so no lag (NaN). */
static double phase_lag(const metric_def *d, const kcs_bicycle *bike, double speed, double f)
{
    kcs_modes md;
    kcs_bicycle_modes(&md, bike, speed);
    if (!(md.damping_ratio > 0.0))
        return (double)NAN;
    kcs_freq_point fp;
    kcs_bicycle_frequency_response(&fp, bike, speed, &f, 1);
    return -d->scale * (d->offset ? fp.lateral_acceleration_phase_deg : fp.yaw_rate_phase_deg);
}

/* The frequency argument: 0 is the default; a negative or NaN one stays so, to be refused. */
static double frequency_of(const kcs_metric_args *args)
{
    const double f = args ? args->frequency_hz : 0.0;
    return f == 0.0 ? KCS_METRIC_DEFAULT_FREQUENCY_HZ : isnan(f) || f < 0.0 ? -1.0 : f;
}

/* SRC_STEER: the steering system at (ay, speed), without the budget: the torque gradient
 * (offset 0), parking effort (2), the valve curves' end pressure (3). The torque itself is
 * SRC_SW_TORQUE. */
static int steer_value(double *out, const metric_def *d, const kcs_vehicle *v, double ay,
                       double speed, kcs_error *err)
{
    const kcs_steering *s = &v->steering;
    if (d->offset == 3) {
        double p = 0.0;
        for (int c = -1; c < (int)KCS_VALVE_FAMILY_MAX; c++) {
            const kcs_curve *cv = kcs_vehicle_valve_curve(v, c);
            if (cv)
                p = fmax(p, cv->y[cv->n - 1]);
        }
        *out = p * d->scale;
        return KCS_OK;
    }
    if (d->offset == 2) {
        kcs_parking_point pp;
        int rc = kcs_steering_parking(&pp, v, kcs_steering_lock(s), err);
        if (rc == KCS_OK)
            *out = pp.steering_wheel_torque_nm * d->scale;
        return rc;
    }
    double g;
    int rc = kcs_steering_torque_gradient(&g, v, ay, speed, err);
    if (rc == KCS_OK)
        *out = g * d->scale;
    return rc;
}

static int from_budget(metric_source s)
{
    return s == SRC_BUDGET || s == SRC_ROW || s == SRC_ROW_SHARE || s == SRC_LLTD;
}

int kcs_metric_eval(double *out, const kcs_metric *m, const kcs_vehicle *v,
                    const kcs_metric_args *args, kcs_error *err)
{
    const metric_def *d = find_def(m);
    if (!out || !d || !v)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "not a metric of kcs_metric_at()");
    double ay = args ? args->ay_mps2 : 0.0, speed = args ? args->speed_mps : 0.0;
    if (!(ay >= 0.0 && ay < HUGE_VAL))
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "%s: the reference ay must be >= 0 and finite",
                             m->name);
    if (!(speed >= 0.0 && speed < HUGE_VAL))
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "%s: the speed must be >= 0 and finite",
                             m->name);
    const double ax = args ? args->ax_mps2 : 0.0;
    if (!isfinite(ax))
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "%s: the longitudinal acceleration must be finite",
                             m->name);
    const double freq = frequency_of(args);
    if (!(freq > 0.0 && freq < HUGE_VAL))
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "%s: the frequency must be >= 0 and finite",
                             m->name);
    if (speed == 0.0)
        speed = KCS_REFERENCE_SPEED_MPS;

    if (d->source == SRC_RATES) {
        *out = rate_value(d, v);
        return KCS_OK;
    }
    if (d->source == SRC_STEER)
        return steer_value(out, d, v, ay, speed, err);
    if (d->source == SRC_SWEEP) {
        double lim[2];
        int rc = sweep_limit(lim, v, speed, err);
        if (rc == KCS_OK)
            *out = lim[d->offset] * d->scale;
        return rc;
    }
    if (d->source == SRC_ONCENTRE) {
        kcs_oncentre_opts o = {.speed_mps = speed, .quasi_static_parts = oc_part(d->offset)};
        kcs_oncentre_metrics om;
        int rc = kcs_oncentre_quasi_static(&om, v, &o, err);
        if (rc != KCS_OK)
            return rc;
        *out = member(&om, d->offset) * d->scale;
        return KCS_OK;
    }
    if (needs_ratio(d->source) && !(kcs_steering_ratio(&v->steering) > 0.0))
        return no_ratio(err, m);
    if (d->source == SRC_SW_TORQUE)
        return sw_torque(out, d, v, ay, speed, err);
    kcs_budget b;
    int rc = kcs_budget_compute_ax(&b, v, ay, ax, speed, err);
    if (rc != KCS_OK)
        return rc;
    if (from_budget(d->source)) {
        *out = budget_value(d, &b);
        return KCS_OK;
    }
    if (d->source == SRC_SWA_GRAD) {
        *out = swa_gradient(d, v, &b, speed);
        return KCS_OK;
    }
    kcs_bicycle bike;
    kcs_budget_bicycle(&bike, v, &b);
    if (d->source == SRC_PHASE) {
        *out = phase_lag(d, &bike, speed, freq);
        return KCS_OK;
    }
    if (d->source == SRC_MODES) {
        kcs_modes md;
        kcs_bicycle_modes(&md, &bike, speed);
        *out = member(&md, d->offset) * d->scale;
        return KCS_OK;
    }
    if (d->source == SRC_STEP) {
        kcs_step_result sr;
        rc = step_metrics(&sr, &bike, speed, err);
        if (rc == KCS_OK)
            *out = member(&sr, d->offset) * d->scale;
        return rc;
    }
    kcs_gains g;
    kcs_bicycle_gains(&g, &bike, speed);
    double x = member(&g, d->offset) * d->scale;
    *out = d->source == SRC_GAINS_SWA ? x / kcs_steering_ratio(&v->steering) : x;
    return KCS_OK;
}

size_t kcs_metric__eval_set(double *out, const kcs_metric *const *ms, size_t n,
                            const kcs_vehicle *v, const kcs_metric_args *args, kcs_error *err)
{
    return kcs_metric__eval_state(out, NULL, ms, n, v, args, NULL, err);
}

size_t kcs_metric__eval_state(double *out, int *status, const kcs_metric *const *ms, size_t n,
                              const kcs_vehicle *v, const kcs_metric_args *args,
                              const kcs_budget_state *st, kcs_error *err)
{
    double ay = args ? args->ay_mps2 : 0.0, speed = args ? args->speed_mps : 0.0;
    if (speed == 0.0)
        speed = KCS_REFERENCE_SPEED_MPS;
    const double ax = args ? args->ax_mps2 : 0.0;
    const double freq = frequency_of(args);
    int args_ok = ay >= 0.0 && ay < HUGE_VAL && speed > 0.0 && speed < HUGE_VAL && isfinite(ax) &&
                  freq > 0.0 && freq < HUGE_VAL;
    /* Each source is computed on first use; 0 = not yet, 1 = done, -1 = failed. */
    int have_b = 0, have_oc = 0, have_md = 0, have_g = 0, have_sw = 0, have_st = 0;
    kcs_step_result sr;
    double lim[2];
    kcs_budget b;
    kcs_bicycle bike;
    kcs_modes md;
    kcs_gains g;
    kcs_oncentre_metrics om;
    size_t failed = 0;
    kcs_error first, scratch;
    int have_first = 0;
    for (size_t k = 0; k < n; k++) {
        out[k] = NAN;
        const metric_def *d = find_def(ms[k]);
        kcs_error *e = have_first ? &scratch : &first;
        int rc = KCS_OK, wrote = 1; /* wrote: e holds this failure's message */
        if (!d || !v || !args_ok) {
            /* kcs_metric_eval() gives the exact message. */
            double x;
            rc = kcs_metric_eval(&x, ms[k], v, args, e);
            if (rc == KCS_OK)
                rc = kcs_error_set(e, KCS_EINVAL, NOLOC, "not a metric of kcs_metric_at()");
        } else if (d->source == SRC_RATES) {
            out[k] = rate_value(d, v);
        } else if (d->source == SRC_STEER) {
            rc = steer_value(&out[k], d, v, ay, speed, e);
        } else if (d->source == SRC_SWEEP) {
            /* One sweep for both limit metrics of the set. */
            if (have_sw == 0) {
                have_sw = sweep_limit(lim, v, speed, e) == KCS_OK ? 1 : -1;
                rc = have_sw > 0 ? KCS_OK : e->code;
            } else if (have_sw < 0) {
                rc = KCS_ERROR;
                wrote = 0;
            }
            if (have_sw > 0)
                out[k] = lim[d->offset] * d->scale;
        } else if (d->source == SRC_ONCENTRE) {
            if (have_oc == 0) {
                kcs_oncentre_opts o = {.speed_mps = speed, .quasi_static_parts = oc_parts(ms, n)};
                have_oc = kcs_oncentre_quasi_static(&om, v, &o, e) == KCS_OK ? 1 : -1;
                rc = have_oc > 0 ? KCS_OK : e->code;
            } else if (have_oc < 0) {
                rc = KCS_ERROR; /* reported with the first metric of this source */
                wrote = 0;
            }
            if (have_oc > 0)
                out[k] = member(&om, d->offset) * d->scale;
        } else if (needs_ratio(d->source) && !(kcs_steering_ratio(&v->steering) > 0.0)) {
            rc = no_ratio(e, ms[k]);
        } else if (d->source == SRC_SW_TORQUE) {
            rc = sw_torque(&out[k], d, v, ay, speed, e);
        } else {
            if (have_b == 0) {
                /* The hoisted state is the budget at ax = 0; at ax != 0 it is computed whole. */
                have_b = (st && ax == 0.0 ? kcs_budget_compute_state(&b, v, st, e)
                                          : kcs_budget_compute_ax(&b, v, ay, ax, speed, e)) == KCS_OK
                             ? 1
                             : -1;
                rc = have_b > 0 ? KCS_OK : e->code;
                if (have_b > 0)
                    kcs_budget_bicycle(&bike, v, &b);
            } else if (have_b < 0) {
                rc = KCS_ERROR;
                wrote = 0;
            }
            if (have_b > 0) {
                if (from_budget(d->source)) {
                    out[k] = budget_value(d, &b);
                } else if (d->source == SRC_SWA_GRAD) {
                    out[k] = swa_gradient(d, v, &b, speed);
                } else if (d->source == SRC_PHASE) {
                    out[k] = phase_lag(d, &bike, speed, freq);
                } else if (d->source == SRC_MODES) {
                    if (!have_md) {
                        kcs_bicycle_modes(&md, &bike, speed);
                        have_md = 1;
                    }
                    out[k] = member(&md, d->offset) * d->scale;
                } else if (d->source == SRC_STEP) {
                    if (have_st == 0)
                        have_st = step_metrics(&sr, &bike, speed, e) == KCS_OK ? 1 : -1;
                    else if (have_st < 0)
                        wrote = 0;
                    if (have_st > 0)
                        out[k] = member(&sr, d->offset) * d->scale;
                    else
                        rc = wrote ? e->code : KCS_ERROR;
                } else {
                    if (!have_g) {
                        kcs_bicycle_gains(&g, &bike, speed);
                        have_g = 1;
                    }
                    double x = member(&g, d->offset) * d->scale;
                    out[k] = d->source == SRC_GAINS_SWA ? x / kcs_steering_ratio(&v->steering) : x;
                }
            }
        }
        if (status)
            status[k] = rc;
        if (rc != KCS_OK) {
            out[k] = NAN;
            failed++;
            if (wrote)
                have_first = 1;
        }
    }
    if (err && have_first)
        *err = first;
    return failed;
}
