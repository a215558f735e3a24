/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: steering-system statics — assist pressure from the valve curve (Steffen
 * interpolation, odd in the torque, clamped at the relief pressure, linear in speed across
 * a family), the rack force balance solved for the torsion-bar torque (the left side
 * T/r_p + A_p P(T) is strictly increasing, so a bracketed Newton iteration converges), and
 * the compliance steer with the wheel held (include/kcsteer/steering.h); friction for a
 * direction of steering, the steady-turn quantities at an ay and the standstill parking
 * effort (docs/steering.md). The power-steering curve set, which needs the budget, is in
 * src/steady/steering_curves.c.
 */
#include <math.h>
#include <string.h>

#include <kcsteer/steering.h>

#include "../base/base.h"
#include "steering_priv.h"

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

/* The root T >= 0 of the balance on the one valve curve in closed form (curve.c), with the
 * pressure and its slope there: NaN when there is none (a family of curves between two
 * speeds; a root beyond the relief pressure, which Newton's method finds). */
static double direct_root(const kcs_steering *s, double target, double speed, double *p,
                          double *dp)
{
    const kcs_curve *c = &s->valve_curve;
    if (s->valve_family_n >= 2) {
        const double *u = s->valve_family_speed_mps;
        const size_t n = s->valve_family_n;
        if (speed > u[0] && speed < u[n - 1])
            return (double)NAN;
        c = &s->valve_family[speed <= u[0] ? 0 : n - 1];
    }
    const double t = kcs_curve__solve_affine(c, 1.0 / s->rack_gain_m_per_rad,
                                             s->rack_piston_area_m2, target, p, dp);
    return s->relief_pressure_pa > 0.0 && !(*p <= s->relief_pressure_pa) ? (double)NAN : t;
}

/* T/r_p + A_p P(T) = F for T, F >= 0: Newton safeguarded by bisection from T = F r_p (no
 * assist), so 100 steps reach the resolution of a double unless P is not a function
 * (NaN); returns 0 then. With @p direct the closed-form root when there is one instead.
 * *p_out and *dp_out: the assist pressure and its slope at the torque. */
static int balance_torque(double *t_out, double *p_out, double *dp_out, const kcs_steering *s,
                          double rack_force, double speed, int direct)
{
    const double target = fabs(rack_force), hi = target * s->rack_gain_m_per_rad;
    if (!(target > 0.0)) {
        *t_out = copysign(hi, rack_force);
        *p_out = kcs_steering_assist_pressure(s, *t_out, speed, dp_out);
        return 1;
    }
    if (direct) {
        double p, dp;
        const double t = direct_root(s, target, speed, &p, &dp);
        if (t >= 0.0 && t <= hi && isfinite(p) && isfinite(dp)) {
            *t_out = copysign(t, rack_force);
            *p_out = rack_force < 0.0 ? -p : p; /* the odd extension */
            *dp_out = dp;
            return 1;
        }
    }
    balance b = {s, speed, target};
    kcs_root r;
    int done = kcs_root__newton_bracketed(&r, balance_residual, &b, 0.0, hi, hi, 1e-13 * target,
                                          0.0, 100);
    *t_out = copysign(r.x, rack_force);
    *p_out = kcs_steering_assist_pressure(s, *t_out, speed, dp_out);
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

/* kcs_steering_solve_dir(); @p direct: Newton from the closed-form root (steering_priv.h). */
static int solve_dir(kcs_steering_point *out, const kcs_vehicle *v, double fyf, double speed,
                     int direction, int direct, kcs_error *err)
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
        double t, p, dp;
        if (!balance_torque(&t, &p, &dp, s, out->rack_force_n + out->rack_friction_force_n, speed,
                            direct))
            return kcs_error_set(err, KCS_ENOCONVERGE, (kcs_srcloc){0},
                                 "the rack force balance did not converge at %g N in 100 "
                                 "steps", out->rack_force_n + out->rack_friction_force_n);
        out->torsion_bar_torque_nm = t;
        out->assist_pressure_pa = p;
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

int kcs_steering_solve_dir(kcs_steering_point *out, const kcs_vehicle *v, double fyf, double speed,
                           int direction, kcs_error *err)
{
    return solve_dir(out, v, fyf, speed, direction, 0, err);
}

int kcs_steering__solve_direct(kcs_steering_point *out, const kcs_vehicle *v, double fyf,
                               double speed, kcs_error *err)
{
    return solve_dir(out, v, fyf, speed, KCS_STEER_QUASI_STATIC, 1, err);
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
            double p, dp;
            if (!balance_torque(&t, &p, &dp, s, f, 0.0, 0))
                return kcs_error_set(err, KCS_ENOCONVERGE, (kcs_srcloc){0},
                                     "the rack force balance did not converge at %g N in 100 "
                                     "steps", f);
            out->assist_pressure_pa = p;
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
