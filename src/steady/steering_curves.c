/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the power-steering curve set (docs/steering.md) — the valve table, the
 * steering-wheel angle and torque against ay along the linear steady turn, and the parking
 * effort. It needs the budget as well as the steering statics, so it sits above both.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/budget.h>
#include <kcsteer/steering.h>
#include <kcsteer/steering_curves.h>
#include <kcsteer/sweep.h>
#include <kcsteer/traction.h>

#include "../base/base.h"
#include "sweep_priv.h"

/*
 * With a front tyre property file: the point at ay from the sweep's steady turn at this
 * speed, whose kingpin moment takes the file's Mz at each front wheel's load and slip
 * (docs/steering.md). Returns KCS_OK, KCS_EINFEASIBLE beyond the sweep's limit, or an error.
 */
static int mf_point(kcs_steering_ay *a, const kcs_vehicle *v, double ay, double speed)
{
    kcs_sweep_point pt;
    if (ay == 0.0)
        return KCS_OK;
    int rc = kcs_sweep_point_compute(&pt, v, ay, speed * speed / ay, speed, 0.0, NULL);
    if (rc)
        return rc;
    const double tc = v->steering.caster_trail_m, arm = v->front.pneumatic_trail_m + tc;
    if (arm == 0.0)
        return KCS_OK;
    const double mz = kcs_sweep__mf_mz(v->front.tyre_mf, pt.wheel_load_n[0], pt.slip_rad[0]) +
                      kcs_sweep__mf_mz(v->front.tyre_mf, pt.wheel_load_n[1], pt.slip_rad[0]);
    const double f = (mz + kcs_steering_front_force_per_ay(v) * ay * tc) / arm;
    kcs_steering_point branch;
    rc = kcs_steering_solve_dir(&a->point, v, f, speed, KCS_STEER_QUASI_STATIC, NULL);
    if (rc)
        return rc;
    kcs_steering_solve_dir(&branch, v, f, speed, KCS_STEER_WINDING, NULL);
    a->steering_wheel_torque_winding_nm = branch.steering_wheel_torque_nm;
    kcs_steering_solve_dir(&branch, v, f, speed, KCS_STEER_RETURNING, NULL);
    a->steering_wheel_torque_returning_nm = branch.steering_wheel_torque_nm;
    return KCS_OK;
}

struct kcs_steering_curves {
    kcs_steering_curve_summary s;
    size_t valve_n;                       /* 0 without assist */
    kcs_valve_sample valve[KCS_STEERING_CURVE_MAX];
    size_t ay_n;
    kcs_steering_ay ay[KCS_STEERING_CURVE_MAX];
    size_t parking_n;                     /* 0 without front parking_torque */
    kcs_parking_point parking[KCS_STEERING_CURVE_MAX];
};

kcs_steering_curves *kcs_steering_curves_new(void)
{
    return calloc(1, sizeof(kcs_steering_curves));
}

void kcs_steering_curves_free(kcs_steering_curves *c)
{
    free(c);
}

const kcs_steering_curve_summary *kcs_steering_curves_summary(const kcs_steering_curves *c)
{
    return &c->s;
}

const kcs_valve_sample *kcs_steering_curves_valve(const kcs_steering_curves *c, size_t *n)
{
    *n = c->valve_n;
    return c->valve;
}

const kcs_steering_ay *kcs_steering_curves_ay(const kcs_steering_curves *c, size_t *n)
{
    *n = c->ay_n;
    return c->ay;
}

const kcs_parking_point *kcs_steering_curves_parking(const kcs_steering_curves *c, size_t *n)
{
    *n = c->parking_n;
    return c->parking;
}

static void valve_sample(kcs_valve_sample *o, const kcs_steering *s, double t, double speed)
{
    o->torsion_bar_torque_nm = t;
    o->valve_angle_rad = s->torsion_bar_stiffness_nm_per_rad > 0.0 ? t / s->torsion_bar_stiffness_nm_per_rad : 0.0;
    o->assist_pressure_pa = kcs_steering_assist_pressure(s, t, speed, NULL);
    o->assist_force_n = s->rack_piston_area_m2 * o->assist_pressure_pa;
    o->manual_force_n = s->rack_gain_m_per_rad > 0.0 ? t / s->rack_gain_m_per_rad : 0.0;
    o->total_force_n = o->assist_force_n + o->manual_force_n;
}

/* Last tabulated torque over all curves, so the valve table shows every curve's end
 * (a family's curves may end at different torques). */
static double valve_end_torque(const kcs_steering *s)
{
    double t = 0.0;
    if (s->valve_family_n >= 2) {
        for (size_t k = 0; k < s->valve_family_n; k++)
            if (s->valve_family[k].n && s->valve_family[k].x[s->valve_family[k].n - 1] > t)
                t = s->valve_family[k].x[s->valve_family[k].n - 1];
    } else if (s->valve_curve.n >= 2) {
        t = s->valve_curve.x[s->valve_curve.n - 1];
    }
    return t;
}

/* Finite in any unit it is printed in: a value within 1e4 of overflow prints as inf. */
static int printable(double x)
{
    return isfinite(x * 1e4);
}

int kcs_steering_curves_compute(kcs_steering_curves *out, const kcs_vehicle *v,
                                const kcs_steering_curve_opts *opts, kcs_error *err)
{
    kcs_steering_curve_opts o = {0};
    if (opts)
        o = *opts;
    const kcs_steering *s = &v->steering;
    if (!(kcs_steering_ratio(s) > 0.0)) {
        kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                      "the design has no steering ratio: give steering.ratio, or "
                      "steering.steering_arm with steering.rack_c_factor");
        kcs_error_key(err, NULL, "steering.ratio", NULL);
        return KCS_EINVAL;
    }
    if (o.speed_mps == 0.0)
        o.speed_mps = KCS_REFERENCE_SPEED_MPS;
    if (o.ay_max_mps2 == 0.0)
        o.ay_max_mps2 = KCS_G_MPS2;
    if (o.ay_step_mps2 == 0.0)
        o.ay_step_mps2 = 0.01 * KCS_G_MPS2;
    if (o.valve_n == 0)
        o.valve_n = 61;
    if (o.parking_step_rad == 0.0)
        o.parking_step_rad = 0.5 / KCS_DEG_PER_RAD;
    if (!(o.speed_mps > 0.0) || !isfinite(o.speed_mps) || !(o.ay_max_mps2 > 0.0) ||
        !isfinite(o.ay_max_mps2) || !(o.ay_step_mps2 > 0.0) || o.valve_n < 2 ||
        o.valve_n > KCS_STEERING_CURVE_MAX || !(o.parking_step_rad > 0.0))
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                             "steering curves: speed, ay range and steps must be positive");
    /* Round to the nearest whole number of steps so 1 g in 0.01 g steps gives 101 points. */
    double steps = floor(o.ay_max_mps2 / o.ay_step_mps2 + 1e-9);
    if (steps + 1.0 > KCS_STEERING_CURVE_MAX)
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                             "steering curves: %.0f ay points, at most %d (use a larger step)",
                             steps + 1.0, KCS_STEERING_CURVE_MAX);
    double psteps = floor(kcs_steering_lock(s) / o.parking_step_rad + 1e-9);
    if (psteps + 1.0 > KCS_STEERING_CURVE_MAX && !(opts && opts->parking_step_rad > 0.0))
        return kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                             "steering.lock (%g deg) is beyond the parking table: at most %g deg "
                             "in %g deg steps", s->lock_rad * KCS_DEG_PER_RAD,
                             (KCS_STEERING_CURVE_MAX - 1) * o.parking_step_rad * KCS_DEG_PER_RAD,
                             o.parking_step_rad * KCS_DEG_PER_RAD);
    if (psteps + 1.0 > KCS_STEERING_CURVE_MAX)
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                             "steering curves: parking step too small for the lock angle");
    memset(&out->s, 0, sizeof out->s);
    out->valve_n = out->ay_n = out->parking_n = 0;
    out->s.speed_mps = o.speed_mps;
    out->s.assisted = kcs_steering_assisted(s);

    if (out->s.assisted) {
        const double tend = valve_end_torque(s);
        out->valve_n = o.valve_n;
        for (size_t i = 0; i < o.valve_n; i++)
            valve_sample(&out->valve[i], s, tend * (double)i / (double)(o.valve_n - 1), o.speed_mps);
    }

    /* Road-wheel angle of the linear steady turn without the steering system's own share,
     * which kcs_steering_at_ay() adds back as the compliance steer at each ay. */
    kcs_budget b;
    int rc = kcs_budget_compute_ax(&b, v, 0.0, o.ax_mps2, o.speed_mps, err);
    if (rc)
        return rc;
    /* Fx_f delta at constant speed: delta = (L/U^2 + K'') ay / (1 + S), K = K''/(1 + S) the
     * budget's constant-radius K; its tractive_lateral rows are -c_f k_f Fx_f K, +c_r k_r Fx_f K. */
    const double tl = b.traction_rear[KCS_TROW_TRACTIVE_LATERAL] -
                      b.traction_front[KCS_TROW_TRACTIVE_LATERAL];
    const double sfx = b.k_rad_per_mps2 != 0.0 ? tl / b.k_rad_per_mps2 : 0.0;
    kcs_steering_point p0;
    rc = kcs_steering_solve(&p0, v, 0.0, o.speed_mps, err);
    if (rc)
        return rc;
    const double L = v->a_m + v->b_m, ff = kcs_steering_front_force_per_ay(v);
    const double k_rest = b.k_rad_per_mps2 - p0.compliance_per_force_rad_per_n * ff;
    const double U2 = o.speed_mps * o.speed_mps;
    out->ay_n = (size_t)steps + 1;
    for (size_t i = 0; i < out->ay_n; i++) {
        const double ay = i == out->ay_n - 1 && fabs(steps * o.ay_step_mps2 - o.ay_max_mps2) < 1e-9 * o.ay_max_mps2
                              ? o.ay_max_mps2
                              : (double)i * o.ay_step_mps2;
        const double road_wheel = (L / (U2 * (1.0 + sfx)) + k_rest) * ay;
        rc = isfinite(road_wheel) ? kcs_steering_at_ay(&out->ay[i], v, ay, o.speed_mps, road_wheel, err)
                                  : KCS_OK;
        if (rc)
            return rc;
        if (v->front.tyre_mf && isfinite(road_wheel)) {
            rc = mf_point(&out->ay[i], v, ay, o.speed_mps);
            if (rc == KCS_EINFEASIBLE && i > 0) { /* beyond the limit: the curves end there */
                out->ay_n = i;
                break;
            }
            if (rc)
                return kcs_error_set(err, rc, (kcs_srcloc){0},
                                     "no steady turn at %.2f g and %.1f km/h for the tyre's aligning "
                                     "moment", ay / KCS_G_MPS2, o.speed_mps * 3.6);
        }
        if (!printable(road_wheel) || !printable(out->ay[i].steering_wheel_angle_rad))
            return kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                                 "the steering-wheel angle overflows at %.2f g: the understeer "
                                 "gradient is out of range", ay / KCS_G_MPS2);
        const kcs_steering_ay *a = &out->ay[i];
        if (!printable(a->steering_wheel_torque_winding_nm) || !printable(a->steering_wheel_torque_returning_nm) ||
            !printable(a->point.rack_force_n) || !printable(a->point.assist_force_n))
            return kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                                 "the steering-wheel torque overflows at %.2f g (steering.rack_friction "
                                 "%g N, steering.column_friction %g N*m)", ay / KCS_G_MPS2,
                                 s->rack_friction_n, s->column_friction_nm);
    }
    rc = kcs_steering_torque_gradient(&out->s.torque_gradient_0g_nm_per_mps2, v, 0.0, o.speed_mps, err);
    if (!rc)
        rc = kcs_steering_torque_gradient(&out->s.torque_gradient_01g_nm_per_mps2, v,
                                          0.1 * KCS_G_MPS2, o.speed_mps, err);
    if (rc)
        return rc;

    if (v->front.parking_torque_nm > 0.0) {
        out->parking_n = (size_t)psteps + 1;
        double sum = 0.0, lo = HUGE_VAL, hi = -HUGE_VAL;
        size_t n = 0;
        for (size_t i = 0; i < out->parking_n; i++) {
            kcs_parking_point *pp = &out->parking[i];
            rc = kcs_steering_parking(pp, v, (double)i * o.parking_step_rad, err);
            if (rc)
                return rc;
            if (!printable(pp->steering_wheel_torque_nm) || !printable(pp->steering_wheel_angle_rad) ||
                !printable(pp->rack_force_n))
                return kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                                     "the parking effort overflows at %.1f deg road-wheel angle "
                                     "(front.tyre.parking_torque %g N*m)",
                                     pp->road_wheel_angle_rad * KCS_DEG_PER_RAD, v->front.parking_torque_nm);
            if (pp->steering_wheel_torque_nm > out->s.parking_peak_torque_nm)
                out->s.parking_peak_torque_nm = pp->steering_wheel_torque_nm;
            if (pp->road_wheel_angle_rad >= 3.0 * KCS_PARKING_BUILDUP_RAD) {
                sum += pp->steering_wheel_torque_nm;
                lo = fmin(lo, pp->steering_wheel_torque_nm);
                hi = fmax(hi, pp->steering_wheel_torque_nm);
                n++;
            }
        }
        out->s.parking_plateau_torque_nm = n ? sum / (double)n : (double)NAN;
        out->s.parking_plateau_spread_nm = n ? hi - lo : (double)NAN;
    }
    return KCS_OK;
}
