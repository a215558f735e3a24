/* SPDX-License-Identifier: MIT */
/* kcsteer: closed-form linear 2-DOF (bicycle) model: K, trim, gains, modes, FRF. */

/*
 * Model: docs/physics.md section 3 (Gillespie ch. 6). ISO 8855 axes (x forward, y left, z up),
 * state x = [v, r], input delta (road wheel), axle stiffnesses C > 0 with
 *
 *     alpha_f = (v + a r)/U - delta,  alpha_r = (v - b r)/U,  Fy = -C alpha,
 *     m (v_dot + U r) = Fyf + Fyr,    Iz r_dot = a Fyf - b Fyr.            (3.1)
 *
 *     K1 = m (b Cr - a Cf)/(L Cf Cr)                                       (3.2)
 *     delta = L/R + K1 ay,  r/delta = U/(L + K1 U^2)                       (3.3)
 *     s^2 + 2 zeta wn s + wn^2,
 *         2 zeta wn = (Cf + Cr)/(m U) + (a^2 Cf + b^2 Cr)/(Iz U),
 *         wn^2 = (Cf Cr L^2/(m U^2) + b Cr - a Cf)/Iz                      (3.4)
 *     r/delta  = ((a Cf/Iz) s + Cf Cr L/(m Iz U)) / D(s)
 *     ay/delta = ((Cf/m) s^2 + (Cf Cr L b/(m Iz U)) s + Cf Cr L/(m Iz)) / D(s)  (3.5)
 *
 * Everything here is arithmetic on those formulas; the GSL cross-checks and the
 * time integration live in bicycle_numeric.c.
 */
#include <float.h>
#include <math.h>

#include <kcsteer/bicycle.h>

#include "../base/base.h"
#include "bicycle_priv.h"

static const double two_pi = 6.283185307179586476925286766559;

double kcs_bicycle_stability_margin(const kcs_bicycle *v)
{
    return v->b_m * v->cr_n_per_rad - v->a_m * v->cf_n_per_rad;
}

double kcs_bicycle_understeer_gradient(const kcs_bicycle *v)
{
    const double L = v->a_m + v->b_m;
    return v->mass_kg * kcs_bicycle_stability_margin(v)
           / (L * v->cf_n_per_rad * v->cr_n_per_rad);
}

/* The trim uses m, a, b, Cf, Cr; Iz does not enter a steady turn. */
static int check_steady_model(const kcs_bicycle *v, kcs_error *err)
{
    const kcs_srcloc nowhere = {0};
    if (!(isfinite(v->mass_kg) && v->mass_kg > 0))
        return kcs_error_set(err, KCS_EINVAL, nowhere, "mass must be positive, got %g kg",
                             v->mass_kg);
    if (!(isfinite(v->a_m) && isfinite(v->b_m) && v->a_m + v->b_m > 0))
        return kcs_error_set(err, KCS_EINVAL, nowhere,
                             "wheelbase a + b must be positive, got %g m", v->a_m + v->b_m);
    if (!(isfinite(v->cf_n_per_rad) && v->cf_n_per_rad > 0
          && isfinite(v->cr_n_per_rad) && v->cr_n_per_rad > 0))
        return kcs_error_set(err, KCS_EINVAL, nowhere,
                             "axle cornering stiffnesses must be positive, got %g and %g N/rad",
                             v->cf_n_per_rad, v->cr_n_per_rad);
    return KCS_OK;
}

int kcs_bicycle_trim(kcs_trim *out, const kcs_bicycle *v, double speed_mps,
                     kcs_trim_input input, double value, kcs_error *err)
{
    const kcs_srcloc nowhere = {0};
    int rc = check_steady_model(v, err);
    if (rc != KCS_OK)
        return rc;
    if (!(isfinite(speed_mps) && speed_mps > 0))
        return kcs_error_set(err, KCS_EINVAL, nowhere, "speed must be positive, got %g m/s",
                             speed_mps);
    if (!isfinite(value))
        return kcs_error_set(err, KCS_EINVAL, nowhere, "trim value must be finite, got %g",
                             value);

    const double U = speed_mps, m = v->mass_kg, a = v->a_m, b = v->b_m;
    const double L = a + b, cf = v->cf_n_per_rad, cr = v->cr_n_per_rad;
    const double k1 = kcs_bicycle_understeer_gradient(v);
    double r;

    switch (input) {
    case KCS_TRIM_LATERAL_ACCELERATION:
        r = value / U;
        break;
    case KCS_TRIM_RADIUS:
        /* A negative radius is a right turn, as the sign of r; only 0 has no turn. */
        if (value == 0)
            return kcs_error_set(err, KCS_EINVAL, nowhere, "radius must be non-zero");
        r = U / value;
        break;
    case KCS_TRIM_STEER: {
        /*
         * At the critical speed L + K1 U^2 vanishes and any yaw rate is steady at
         * zero steer; "~0" is a few rounding errors of the two terms.
         */
        const double den = L + k1 * U * U;
        if (fabs(den) <= 8 * DBL_EPSILON * (L + fabs(k1) * U * U))
            return kcs_error_set(err, KCS_EINFEASIBLE, nowhere,
                                 "no steady turn at the critical speed %g m/s", U);
        r = value * U / den;
        break;
    }
    default:
        return kcs_error_set(err, KCS_EINVAL, nowhere, "unknown trim input %d", (int)input);
    }

    const double ay = input == KCS_TRIM_LATERAL_ACCELERATION ? value : U * r;
    /* Steady state: r_dot = 0 splits m ay between the axles by moments about the CG. */
    const double fyf = m * ay * b / L;
    const double fyr = m * ay * a / L;
    const double alpha_f = -fyf / cf;
    const double alpha_r = -fyr / cr;
    const double lat_v = alpha_r * U + b * r;

    out->speed_mps = U;
    out->lateral_acceleration_mps2 = ay;
    out->yaw_rate_radps = r;
    out->radius_m = input == KCS_TRIM_RADIUS ? value : (r == 0 ? (double)INFINITY : U / r);
    out->curvature_per_m = r / U;
    out->lateral_velocity_mps = lat_v;
    out->sideslip_rad = lat_v / U;
    out->steer_rad = input == KCS_TRIM_STEER ? value : (lat_v + a * r) / U - alpha_f;
    out->front_slip_rad = alpha_f;
    out->rear_slip_rad = alpha_r;
    out->front_force_n = fyf;
    out->rear_force_n = fyr;
    return KCS_OK;
}

void kcs_bicycle_gains(kcs_gains *out, const kcs_bicycle *v, double speed_mps)
{
    const double U = speed_mps, L = v->a_m + v->b_m;
    const double den = L + kcs_bicycle_understeer_gradient(v) * U * U;
    const double curv = 1.0 / den;

    out->speed_mps = U;
    out->curvature_gain_per_m_rad = curv;
    out->yaw_rate_gain_per_s = U * curv;
    out->lateral_acceleration_gain_mps2_per_rad = U * U * curv;
    out->sideslip_gain = (v->b_m - v->mass_kg * v->a_m * U * U / (L * v->cr_n_per_rad)) * curv;
}

/* Coefficients of D(s) = s^2 + c1 s + c0 (docs/physics.md 3.4). */
static inline void char_poly(const kcs_bicycle *v, double U, double *c1, double *c0)
{
    const double m = v->mass_kg, iz = v->yaw_inertia_kgm2, a = v->a_m, b = v->b_m;
    const double cf = v->cf_n_per_rad, cr = v->cr_n_per_rad, L = a + b;
    *c1 = (cf + cr) / (m * U) + (a * a * cf + b * b * cr) / (iz * U);
    *c0 = (cf * cr * L * L / (m * U * U) + (b * cr - a * cf)) / iz;
}

/* Inline in kcs_bicycle_modes(): at -O2 the call would keep its two square roots from
 * overlapping the eigenvalues' (the budget benchmark's inner loop). */
static inline void derive_modes(kcs_modes *out, double wn2, double two_zeta_wn)
{
    out->stable = out->eig_re[0] < 0 && out->eig_re[1] < 0;
    if (wn2 > 0) {
        const double wn = sqrt(wn2);
        out->natural_frequency_hz = wn / two_pi;
        out->damping_ratio = two_zeta_wn / (2 * wn);
    } else {
        out->natural_frequency_hz = (double)NAN;
        out->damping_ratio = (double)NAN;
    }
    /* For a complex pair wn sqrt(1 - zeta^2) is the imaginary part itself. */
    out->damped_frequency_hz = out->oscillatory ? out->eig_im[0] / two_pi : 0.0;
}

void kcs_bicycle_modes(kcs_modes *out, const kcs_bicycle *v, double speed_mps)
{
    double two_zeta_wn, wn2;
    char_poly(v, speed_mps, &two_zeta_wn, &wn2);
    const double h = 0.5 * two_zeta_wn;
    const double disc = h * h - wn2;

    out->speed_mps = speed_mps;
    if (disc < 0) {
        const double w = sqrt(-disc);
        out->eig_re[0] = out->eig_re[1] = -h;
        out->eig_im[0] = w;
        out->eig_im[1] = -w;
    } else {
        /*
         * Real roots: take the larger-magnitude one from -h - sign(h) sqrt(disc) and
         * the other from the product wn^2, so that a small root (near the critical
         * speed) does not lose its digits to cancellation.
         */
        const double q = -(h + copysign(sqrt(disc), h));
        const double s1 = q, s2 = q != 0 ? wn2 / q : 0.0;
        out->eig_re[0] = fmax(s1, s2);
        out->eig_re[1] = fmin(s1, s2);
        out->eig_im[0] = out->eig_im[1] = 0.0;
    }
    out->oscillatory = disc < 0;
    derive_modes(out, wn2, two_zeta_wn);
}

void kcs_bicycle__derive_modes(kcs_modes *out, double wn2, double two_zeta_wn)
{
    derive_modes(out, wn2, two_zeta_wn);
}

/*
 * Phase of c0 + c1 s + c2 s^2 at s = j w, continuous in w from w = 0+. The
 * imaginary part c1 w keeps one sign for all w > 0, so atan2 never crosses its
 * branch cut and needs no unwrapping, however sparse the frequencies; this holds
 * for every polynomial of 3.5 when m, Iz, a, b, Cf, Cr, U > 0 (c1 > 0).
 */
static double poly_phase(double c0, double c1, double c2, double w, double *mag)
{
    const double re = c0 - c2 * w * w, im = c1 * w;
    *mag = hypot(re, im);
    return atan2(im, re);
}

void kcs_bicycle_frequency_response(kcs_freq_point *out, const kcs_bicycle *v,
                                    double speed_mps, const double *frequency_hz, size_t n)
{
    const double U = speed_mps, m = v->mass_kg, iz = v->yaw_inertia_kgm2;
    const double a = v->a_m, b = v->b_m, cf = v->cf_n_per_rad, cr = v->cr_n_per_rad;
    const double L = a + b;
    double d1, d0;
    char_poly(v, U, &d1, &d0);
    const double r1 = a * cf / iz, r0 = cf * cr * L / (m * iz * U);
    const double y2 = cf / m, y1 = cf * cr * L * b / (m * iz * U), y0 = cf * cr * L / (m * iz);

    for (size_t i = 0; i < n; i++) {
        const double w = two_pi * frequency_hz[i];
        double dmag, rmag, ymag;
        const double dph = poly_phase(d0, d1, 1.0, w, &dmag);
        const double rph = poly_phase(r0, r1, 0.0, w, &rmag);
        const double yph = poly_phase(y0, y1, y2, w, &ymag);
        out[i].frequency_hz = frequency_hz[i];
        out[i].yaw_rate_gain_per_s = rmag / dmag;
        out[i].yaw_rate_phase_deg = (rph - dph) * KCS_DEG_PER_RAD;
        out[i].lateral_acceleration_gain_mps2_per_rad = ymag / dmag;
        out[i].lateral_acceleration_phase_deg = (yph - dph) * KCS_DEG_PER_RAD;
    }
}
