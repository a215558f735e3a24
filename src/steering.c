/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: steering-system statics — assist pressure from the valve curve (Steffen
 * interpolation, odd in the torque, clamped at the relief pressure, linear in speed across
 * a family), the rack force balance solved for the torsion-bar torque (the left side
 * T/r_p + A_p P(T) is strictly increasing, so a bracketed Newton iteration converges), and
 * the compliance steer with the wheel held (include/kcsteer/steering.h); friction for a
 * direction of steering, the steady-turn quantities at an ay, the standstill parking effort
 * and the power-steering curve set (docs/steering.md).
 */
#include <math.h>
#include <string.h>

#include <kcsteer/budget.h>
#include <kcsteer/steering.h>

#include "error_priv.h"
#include "roots_priv.h"

double kcs_steering_ratio(const kcs_steering *s)
{
    if (s->ratio > 0.0)
        return s->ratio;
    if (s->steering_arm_m > 0.0 && s->rack_gain_m_per_rad > 0.0)
        return s->steering_arm_m / s->rack_gain_m_per_rad;
    return 0.0;
}

double kcs_steering_arm(const kcs_steering *s)
{
    if (s->steering_arm_m > 0.0)
        return s->steering_arm_m;
    /* The ratio through its accessor: the one reader of the field (tests/cli/ratio_access.py). */
    return kcs_steering_ratio(s) * s->rack_gain_m_per_rad;
}

int kcs_steering_assisted(const kcs_steering *s)
{
    return (s->valve_curve.n >= 2 || s->valve_family_n >= 2) && s->rack_piston_area_m2 > 0.0 &&
           s->rack_gain_m_per_rad > 0.0;
}

static double clamp_relief(const kcs_steering *s, double p, double *dp)
{
    if (s->relief_pressure_pa > 0.0 && fabs(p) > s->relief_pressure_pa) {
        if (dp)
            *dp = 0.0;
        return copysign(s->relief_pressure_pa, p);
    }
    return p;
}

double kcs_steering_assist_pressure(const kcs_steering *s, double torque, double speed, double *dp_dt)
{
    double dp = 0.0, p = 0.0;
    if (s->valve_family_n >= 2) {
        size_t n = s->valve_family_n, k = 0;
        const double *u = s->valve_family_speed_mps;
        if (speed <= u[0] || speed >= u[n - 1]) {
            k = speed <= u[0] ? 0 : n - 1;
            p = kcs_curve_eval_odd(&s->valve_family[k], torque, &dp);
        } else {
            while (k + 2 < n && speed >= u[k + 1])
                k++;
            double w = (speed - u[k]) / (u[k + 1] - u[k]), d0, d1;
            double p0 = kcs_curve_eval_odd(&s->valve_family[k], torque, &d0);
            double p1 = kcs_curve_eval_odd(&s->valve_family[k + 1], torque, &d1);
            p = (1.0 - w) * p0 + w * p1;
            dp = (1.0 - w) * d0 + w * d1;
        }
    } else if (s->valve_curve.n >= 2) {
        p = kcs_curve_eval_odd(&s->valve_curve, torque, &dp);
    }
    p = clamp_relief(s, p, &dp);
    if (dp_dt)
        *dp_dt = dp;
    return p;
}

typedef struct balance {
    const kcs_steering *s;
    double speed, target;
} balance;

/* T/r_p + A_p P(T) - F and its slope. */
static double balance_residual(double t, double *df, void *params)
{
    const balance *b = params;
    const double rp = b->s->rack_gain_m_per_rad, ap = b->s->rack_piston_area_m2;
    double dp, p = kcs_steering_assist_pressure(b->s, t, b->speed, &dp);
    *df = 1.0 / rp + ap * dp;
    return t / rp + ap * p - b->target;
}

/* T/r_p + A_p P(T) = F for T, F >= 0: Newton safeguarded by bisection from T = F r_p (no
 * assist), so 100 steps reach the resolution of a double unless P is not a function
 * (NaN); returns 0 then. */
static int balance_torque(double *t_out, const kcs_steering *s, double rack_force, double speed)
{
    const double target = fabs(rack_force), hi = target * s->rack_gain_m_per_rad;
    if (!(target > 0.0)) {
        *t_out = copysign(hi, rack_force);
        return 1;
    }
    balance b = {s, speed, target};
    kcs_root r;
    int done = kcs_root__newton_bracketed(&r, balance_residual, &b, 0.0, hi, hi, 1e-13 * target,
                                          0.0, 100);
    *t_out = copysign(r.x, rack_force);
    return done || (isfinite(r.f) && r.hi - r.lo <= 1e-12 * r.hi);
}

/* +1 or -1: friction opposes the motion, which for winding on is along the load. A zero
 * load counts as positive so that winding on from centre meets friction at once. */
static double load_sign(double f)
{
    return f < 0.0 ? -1.0 : 1.0;
}

/* Values the loader accepts can still overflow in the steering (a ratio of 1e-306): an
 * error, so that no analysis goes on with an infinite force, torque or steer. */
static int no_finite_solution(kcs_error *err, double fyf, double ratio, double arm)
{
    return kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                         "the steering system has no finite solution at a front force of %g N "
                         "(steering ratio %g, steering arm %g m)", fyf, ratio, arm);
}

int kcs_steering_solve_dir(kcs_steering_point *out, const kcs_vehicle *v, double fyf, double speed,
                           int direction, kcs_error *err)
{
    if (!isfinite(fyf))
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "front force is not finite");
    if (direction < -1 || direction > 1)
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                             "steering direction must be -1, 0 or 1 (got %d)", direction);
    const kcs_steering *s = &v->steering;
    memset(out, 0, sizeof *out);
    out->front_force_n = fyf;
    out->speed_mps = speed;
    out->direction = direction;
    const double trail = v->front.pneumatic_trail_m + s->caster_trail_m;
    out->kingpin_moment_nm = fyf * trail;
    const double ratio = kcs_steering_ratio(s), arm = kcs_steering_arm(s);
    const double rp = s->rack_gain_m_per_rad, ktb = s->torsion_bar_stiffness_nm_per_rad;
    const double sigma = direction * load_sign(fyf);
    double dT_dF = 0.0, dF_rack = 0.0;
    if (arm > 0.0) {
        out->rack_force_n = out->kingpin_moment_nm / arm;
        dF_rack = trail / arm;
        /* Downstream friction acts on the rack, so it is fed through the valve with the load. */
        out->rack_friction_force_n = sigma * s->rack_friction_n;
    }
    if (arm > 0.0 && !isfinite(out->rack_force_n + out->rack_friction_force_n))
        return no_finite_solution(err, fyf, ratio, arm);
    if (kcs_steering_assisted(s) && arm > 0.0) {
        double t, dp;
        if (!balance_torque(&t, s, out->rack_force_n + out->rack_friction_force_n, speed))
            return kcs_error_set(err, KCS_ENOCONVERGE, (kcs_srcloc){0},
                                 "the rack force balance did not converge at %g N in 100 "
                                 "steps", out->rack_force_n + out->rack_friction_force_n);
        out->torsion_bar_torque_nm = t;
        out->assist_pressure_pa = kcs_steering_assist_pressure(s, t, speed, &dp);
        out->assist_force_n = s->rack_piston_area_m2 * out->assist_pressure_pa;
        out->manual_force_n = t / rp;
        dT_dF = dF_rack / (1.0 / rp + s->rack_piston_area_m2 * dp);
    } else if (ratio > 0.0) {
        /* Manual steering: the whole kingpin moment comes through the ratio. */
        out->torsion_bar_torque_nm = out->kingpin_moment_nm / ratio;
        if (rp > 0.0)
            out->torsion_bar_torque_nm += out->rack_friction_force_n * rp;
        else
            out->rack_friction_force_n = 0.0; /* no rack gain: no way to the pinion */
        out->manual_force_n = out->rack_force_n + out->rack_friction_force_n;
        dT_dF = trail / ratio;
    }
    /* Upstream friction is between the wheel and the torsion bar: it adds at the wheel only. */
    out->column_friction_torque_nm = sigma * s->column_friction_nm;
    out->steering_wheel_torque_nm = out->torsion_bar_torque_nm + out->column_friction_torque_nm;
    out->dtorque_dforce_m = dT_dF;
    const double t = out->torsion_bar_torque_nm;
    double twist = 0.0, dtwist = 0.0; /* pinion-side angle with the wheel held */
    if (ktb > 0.0) {
        out->valve_angle_rad = t / ktb;
        twist += t / ktb;
        dtwist += dT_dF / ktb;
    }
    if (s->column_stiffness_nm_per_rad > 0.0) {
        twist += t / s->column_stiffness_nm_per_rad;
        dtwist += dT_dF / s->column_stiffness_nm_per_rad;
    }
    out->wind_up_rad = twist;
    if (s->gear_stiffness_nm_per_rad > 0.0 && ratio > 0.0) {
        /* The gear carries the whole rack force, manual and assist, as a pinion torque. */
        double pinion = rp > 0.0 && arm > 0.0 ? out->rack_force_n * rp : t;
        double dpinion = rp > 0.0 && arm > 0.0 ? dF_rack * rp : dT_dF;
        twist += pinion / s->gear_stiffness_nm_per_rad;
        dtwist += dpinion / s->gear_stiffness_nm_per_rad;
    }
    if (s->kc_includes_steering_compliance) {
        out->compliance_steer_rad = 0.0;
        out->compliance_per_force_rad_per_n = 0.0;
    } else if (s->stiffness_nm_per_rad > 0.0) {
        out->compliance_steer_rad = out->kingpin_moment_nm / s->stiffness_nm_per_rad;
        out->compliance_per_force_rad_per_n = trail / s->stiffness_nm_per_rad;
    } else if (ratio > 0.0 && (ktb > 0.0 || s->column_stiffness_nm_per_rad > 0.0 ||
                               s->gear_stiffness_nm_per_rad > 0.0)) {
        out->compliance_steer_rad = twist / ratio;
        out->compliance_per_force_rad_per_n = dtwist / ratio;
    }
    if (!isfinite(out->steering_wheel_torque_nm) || !isfinite(out->dtorque_dforce_m) ||
        !isfinite(out->compliance_steer_rad) || !isfinite(out->compliance_per_force_rad_per_n) ||
        !isfinite(out->assist_force_n) || !isfinite(out->wind_up_rad))
        return no_finite_solution(err, fyf, ratio, arm);
    return KCS_OK;
}

int kcs_steering_solve(kcs_steering_point *out, const kcs_vehicle *v, double fyf, double speed,
                       kcs_error *err)
{
    return kcs_steering_solve_dir(out, v, fyf, speed, KCS_STEER_QUASI_STATIC, err);
}

double kcs_steering_front_force_per_ay(const kcs_vehicle *v)
{
    const double L = v->a_m + v->b_m, pf = v->front.pneumatic_trail_m, pr = v->rear.pneumatic_trail_m;
    return v->mass_kg * (v->b_m + pr) / (L + pr - pf);
}

int kcs_steering_at_ay(kcs_steering_ay *out, const kcs_vehicle *v, double ay, double speed,
                       double road_wheel, kcs_error *err)
{
    if (!isfinite(ay) || !isfinite(road_wheel))
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                             "lateral acceleration or road-wheel angle is not finite");
    memset(out, 0, sizeof *out);
    const double ff = kcs_steering_front_force_per_ay(v);
    int rc = kcs_steering_solve_dir(&out->point, v, ff * ay, speed, KCS_STEER_QUASI_STATIC, err);
    if (rc)
        return rc;
    kcs_steering_point branch;
    kcs_steering_solve_dir(&branch, v, ff * ay, speed, KCS_STEER_WINDING, NULL);
    out->steering_wheel_torque_winding_nm = branch.steering_wheel_torque_nm;
    kcs_steering_solve_dir(&branch, v, ff * ay, speed, KCS_STEER_RETURNING, NULL);
    out->steering_wheel_torque_returning_nm = branch.steering_wheel_torque_nm;
    const double L = v->a_m + v->b_m, mf = v->mass_kg * v->b_m / L;
    out->ay_mps2 = ay;
    out->road_wheel_angle_rad = road_wheel;
    /* The driver turns the wheel through the kinematic steer plus what the compliance gives
     * away: N (delta + compliance steer), i.e. N delta + wind-up + gear twist. */
    out->steering_wheel_angle_rad =
        kcs_steering_ratio(&v->steering) * (road_wheel + out->point.compliance_steer_rad);
    out->torque_gradient_nm_per_mps2 = out->point.dtorque_dforce_m * ff;
    /* The budget books the steering row on the static axle mass and the trail shift
     * (F_f - m_f) under aligning_torque_shift (budget.h); report both. */
    out->understeer_rad_per_mps2 = out->point.compliance_per_force_rad_per_n * mf;
    out->understeer_total_rad_per_mps2 = out->point.compliance_per_force_rad_per_n * ff;
    return KCS_OK;
}

int kcs_steering_torque_gradient(double *out, const kcs_vehicle *v, double ay, double speed,
                                 kcs_error *err)
{
    kcs_steering_ay a;
    *out = (double)NAN;
    int rc = kcs_steering_at_ay(&a, v, ay, speed, 0.0, err);
    if (!rc)
        *out = a.torque_gradient_nm_per_mps2;
    return rc;
}

double kcs_steering_lock(const kcs_steering *s)
{
    return s->lock_rad > 0.0 ? s->lock_rad : KCS_DEFAULT_LOCK_RAD;
}

int kcs_steering_parking(kcs_parking_point *out, const kcs_vehicle *v, double delta, kcs_error *err)
{
    const kcs_steering *s = &v->steering;
    if (!(delta >= 0.0) || !isfinite(delta))
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                             "parking road-wheel angle must be finite and >= 0");
    const double ratio = kcs_steering_ratio(s);
    if (!(ratio > 0.0)) {
        kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                      "parking effort needs steering.ratio (or steering_arm with rack_c_factor)");
        kcs_error_key(err, NULL, "steering.ratio", NULL);
        return KCS_EINVAL;
    }
    if (!(v->front.parking_torque_nm > 0.0)) {
        kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                      "parking effort needs front.tyre.parking_torque");
        kcs_error_key(err, NULL, "front.tyre.parking_torque", NULL);
        return KCS_EINVAL;
    }
    memset(out, 0, sizeof *out);
    out->road_wheel_angle_rad = delta;
    const double L = v->a_m + v->b_m, fz = 0.5 * v->mass_kg * v->b_m / L * KCS_G_MPS2;
    const double kpi = s->kingpin_inclination_rad;
    out->scrub_moment_nm = 2.0 * v->front.parking_torque_nm * tanh(delta / KCS_PARKING_BUILDUP_RAD);
    /* The tilted axis swings the contact point down by d sin(KPI) cos(KPI) (1 - cos delta),
     * lifting the car: Fz times the height rate, on both wheels. */
    out->kingpin_lift_moment_nm = 2.0 * fz * s->kingpin_offset_m * sin(kpi) * cos(kpi) * sin(delta);
    out->kingpin_moment_nm = out->scrub_moment_nm + out->kingpin_lift_moment_nm;
    const double arm = kcs_steering_arm(s), rp = s->rack_gain_m_per_rad;
    const double c = cos(delta);
    const double sigma = load_sign(out->kingpin_moment_nm);
    double t;
    if (arm > 0.0 && rp > 0.0) {
        /* Plan-view arm shortening (docs/steering.md): the rack moves d sin(delta), so the arm is
         * d cos(delta) and the rack force per kingpin moment grows towards lock. */
        out->effective_arm_m = arm * c;
        out->rack_force_n = out->kingpin_moment_nm / out->effective_arm_m;
        out->rack_friction_force_n = sigma * s->rack_friction_n;
        const double f = out->rack_force_n + out->rack_friction_force_n;
        if (kcs_steering_assisted(s)) {
            if (!balance_torque(&t, s, f, 0.0))
                return kcs_error_set(err, KCS_ENOCONVERGE, (kcs_srcloc){0},
                                     "the rack force balance did not converge at %g N in 100 "
                                     "steps", f);
            out->assist_pressure_pa = kcs_steering_assist_pressure(s, t, 0.0, NULL);
            out->assist_force_n = s->rack_piston_area_m2 * out->assist_pressure_pa;
        } else {
            t = f * rp;
        }
        out->manual_force_n = t / rp;
        out->steering_wheel_angle_rad = arm * sin(delta) / rp;
    } else {
        out->effective_arm_m = 0.0;
        t = out->kingpin_moment_nm / (ratio * c);
        out->steering_wheel_angle_rad = ratio * sin(delta);
    }
    out->torsion_bar_torque_nm = t;
    out->steering_wheel_torque_nm = t + sigma * s->column_friction_nm;
    if (s->torsion_bar_stiffness_nm_per_rad > 0.0)
        out->steering_wheel_angle_rad += t / s->torsion_bar_stiffness_nm_per_rad;
    if (s->column_stiffness_nm_per_rad > 0.0)
        out->steering_wheel_angle_rad += t / s->column_stiffness_nm_per_rad;
    return KCS_OK;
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
    memset(out, 0, sizeof *out);
    out->speed_mps = o.speed_mps;
    out->assisted = kcs_steering_assisted(s);

    if (out->assisted) {
        const double tend = valve_end_torque(s);
        out->valve_n = o.valve_n;
        for (size_t i = 0; i < o.valve_n; i++)
            valve_sample(&out->valve[i], s, tend * (double)i / (double)(o.valve_n - 1), o.speed_mps);
    }

    /* Road-wheel angle of the linear steady turn without the steering system's own share,
     * which kcs_steering_at_ay() adds back as the compliance steer at each ay. */
    kcs_budget b;
    int rc = kcs_budget_compute_at(&b, v, 0.0, o.speed_mps, err);
    if (rc)
        return rc;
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
        const double road_wheel = (L / U2 + k_rest) * ay;
        rc = isfinite(road_wheel) ? kcs_steering_at_ay(&out->ay[i], v, ay, o.speed_mps, road_wheel, err)
                                  : KCS_OK;
        if (rc)
            return rc;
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
    rc = kcs_steering_torque_gradient(&out->torque_gradient_0g_nm_per_mps2, v, 0.0, o.speed_mps, err);
    if (!rc)
        rc = kcs_steering_torque_gradient(&out->torque_gradient_01g_nm_per_mps2, v,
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
            if (pp->steering_wheel_torque_nm > out->parking_peak_torque_nm)
                out->parking_peak_torque_nm = pp->steering_wheel_torque_nm;
            if (pp->road_wheel_angle_rad >= 3.0 * KCS_PARKING_BUILDUP_RAD) {
                sum += pp->steering_wheel_torque_nm;
                lo = fmin(lo, pp->steering_wheel_torque_nm);
                hi = fmax(hi, pp->steering_wheel_torque_nm);
                n++;
            }
        }
        out->parking_plateau_torque_nm = n ? sum / (double)n : (double)NAN;
        out->parking_plateau_spread_nm = n ? hi - lo : (double)NAN;
    }
    return KCS_OK;
}
