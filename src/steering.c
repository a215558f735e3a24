/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: steering-system statics — assist pressure from the valve curve (Steffen
 * interpolation, odd in the torque, clamped at the relief pressure, linear in speed across
 * a family), the rack force balance solved for the torsion-bar torque (the left side
 * T/r_p + A_p P(T) is strictly increasing, so a bracketed Newton iteration converges), and
 * the compliance steer with the wheel held (include/kcsteer/steering.h).
 */
#include <math.h>
#include <string.h>

#include <kcsteer/steering.h>

#include "error_priv.h"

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
    if (s->ratio > 0.0 && s->rack_gain_m_per_rad > 0.0)
        return s->ratio * s->rack_gain_m_per_rad;
    return 0.0;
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

/* T/r_p + A_p P(T) = F for T, F >= 0. */
static double balance_torque(const kcs_steering *s, double rack_force, double speed)
{
    const double rp = s->rack_gain_m_per_rad, ap = s->rack_piston_area_m2;
    const double target = fabs(rack_force);
    double lo = 0.0, hi = target * rp, t = hi;
    for (int i = 0; i < 100 && target > 0.0; i++) {
        double dp, p = kcs_steering_assist_pressure(s, t, speed, &dp);
        double f = t / rp + ap * p - target;
        if (fabs(f) <= 1e-13 * target)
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

int kcs_steering_solve(kcs_steering_point *out, const kcs_vehicle *v, double fyf, double speed,
                       kcs_error *err)
{
    if (!isfinite(fyf))
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "front force is not finite");
    const kcs_steering *s = &v->steering;
    memset(out, 0, sizeof *out);
    out->front_force_n = fyf;
    out->speed_mps = speed;
    const double trail = v->front.pneumatic_trail_m + s->caster_trail_m;
    out->kingpin_moment_nm = fyf * trail;
    const double ratio = kcs_steering_ratio(s), arm = kcs_steering_arm(s);
    const double rp = s->rack_gain_m_per_rad, ktb = s->torsion_bar_stiffness_nm_per_rad;
    double dT_dF = 0.0, dF_rack = 0.0;
    if (arm > 0.0) {
        out->rack_force_n = out->kingpin_moment_nm / arm;
        dF_rack = trail / arm;
    }
    if (kcs_steering_assisted(s) && arm > 0.0) {
        double t = balance_torque(s, out->rack_force_n, speed), dp;
        out->torsion_bar_torque_nm = t;
        out->assist_pressure_pa = kcs_steering_assist_pressure(s, t, speed, &dp);
        out->assist_force_n = s->rack_piston_area_m2 * out->assist_pressure_pa;
        out->manual_force_n = t / rp;
        dT_dF = dF_rack / (1.0 / rp + s->rack_piston_area_m2 * dp);
    } else if (ratio > 0.0) {
        /* Manual steering: the whole kingpin moment comes through the ratio. */
        out->torsion_bar_torque_nm = out->kingpin_moment_nm / ratio;
        out->manual_force_n = out->rack_force_n;
        dT_dF = trail / ratio;
    }
    out->steering_wheel_torque_nm = out->torsion_bar_torque_nm;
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
    return KCS_OK;
}
