/* SPDX-License-Identifier: MIT */
/* kcsteer unit tests: the 2-DOF bicycle model against seed 000 and hand derivations. */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <signal.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include <kcsteer/bicycle.h>

#include "bicycle_priv.h"
#include "kcstest.h"

#define G KCS_G_MPS2
#define DEG KCS_DEG_PER_RAD
#define PI 3.14159265358979323846

/* Seed 000 p.34 (Buick, Ferrari) and p.24 (the "arbitrary vehicle" and its variants). */
static const kcs_bicycle buick = {2045, 5428, 1.488, 1.712, 77850, 76510};
static const kcs_bicycle ferrari = {1008, 1031, 1.234, 1.022, 117440, 144930};
static const kcs_bicycle arb_under = {1000, 1500, 1.15, 1.35, 53000, 53000};
static const kcs_bicycle arb_neutral = {1000, 1500, 1.25, 1.25, 53000, 53000};
static const kcs_bicycle arb_over = {1000, 1500, 1.35, 1.15, 53000, 53000};

/*
 * Half a unit of the last printed digit of each seed-000 input (p.34 prints
 * m 2.045 t, Iz 5.428 t m^2, a 1.488 m, b 1.712 m, Cf 77.85 kN/rad, ...).
 */
static const kcs_bicycle seed_half_digit = {0.5, 0.5, 0.0005, 0.0005, 5.0, 5.0};

/* Hand formulas, written here from PHYSICS.md 3.2-3.4 rather than taken from src/. */
static double hand_k1(const kcs_bicycle *v)
{
    const double L = v->a_m + v->b_m;
    return v->mass_kg * (v->b_m * v->cr_n_per_rad - v->a_m * v->cf_n_per_rad)
           / (L * v->cf_n_per_rad * v->cr_n_per_rad);
}

static double hand_margin_knm(const kcs_bicycle *v)
{
    return (v->b_m * v->cr_n_per_rad - v->a_m * v->cf_n_per_rad) / 1000;
}

/* Rear slip of the seed's 0.3 g turn: Fyr = m ay a/L, alpha_r = -Fyr/Cr. */
static double hand_rear_slip_deg(const kcs_bicycle *v)
{
    const double L = v->a_m + v->b_m;
    return -v->mass_kg * 0.3 * G * v->a_m / (L * v->cr_n_per_rad) * DEG;
}

static double *field(kcs_bicycle *v, int i)
{
    switch (i) {
    case 0: return &v->mass_kg;
    case 1: return &v->yaw_inertia_kgm2;
    case 2: return &v->a_m;
    case 3: return &v->b_m;
    case 4: return &v->cf_n_per_rad;
    default: return &v->cr_n_per_rad;
    }
}

/*
 * Input-rounding slack for CHECK_PRINTED: first-order propagation of the rounding
 * of the seed's printed inputs. Each input is moved by +/- half a unit of its last
 * printed digit and the larger change of @p q is summed over the inputs. The seed
 * computed its outputs from unrounded inputs, so a value computed from the printed
 * inputs may sit just outside half a unit of the printed output: the Buick's
 * b Cr - a Cf is 15.144 kN m/rad from the printed inputs, but p.34 prints 15.15.
 */
static double input_slack(double (*q)(const kcs_bicycle *), const kcs_bicycle *v,
                          const kcs_bicycle *half)
{
    const double q0 = q(v);
    double sum = 0;
    for (int i = 0; i < 6; i++) {
        kcs_bicycle hi = *v, lo = *v;
        kcs_bicycle h = *half;
        *field(&hi, i) += *field(&h, i);
        *field(&lo, i) -= *field(&h, i);
        sum += fmax(fabs(q(&hi) - q0), fabs(q(&lo) - q0));
    }
    return sum;
}

/* 1. Seed 000 p.34-37: parameters, steady cornering and eigenvalue tables. */

static void test_seed000_parameters(void)
{
    const double sm_slack = input_slack(hand_margin_knm, &buick, &seed_half_digit);
    kcst_note("Buick stability margin input-rounding slack %.4f kN m/rad", sm_slack);
    /* Matched without slack except the Buick margin (15.144 vs 15.15, see above). */
    CHECK_PRINTED(kcs_bicycle_stability_margin(&buick) / 1000, 15.15, 0.01, sm_slack);
    CHECK_PRINTED(kcs_bicycle_stability_margin(&ferrari) / 1000, 3.20, 0.01, 0);
    CHECK_PRINTED(kcs_bicycle_understeer_gradient(&buick) * G * DEG, 0.91, 0.01, 0);
    CHECK_PRINTED(kcs_bicycle_understeer_gradient(&ferrari) * G * DEG, 0.05, 0.01, 0);
    /* Exact identities: K1 formula of 3.2, margin b Cr - a Cf. */
    CHECK_REL(kcs_bicycle_understeer_gradient(&buick), hand_k1(&buick), 1e-14);
    CHECK_REL(kcs_bicycle_understeer_gradient(&ferrari), hand_k1(&ferrari), 1e-14);
    CHECK_REL(kcs_bicycle_stability_margin(&buick) / 1000, hand_margin_knm(&buick), 1e-14);
}

typedef struct trim_row {
    double v_mps, steer_deg, alpha_f_deg, alpha_r_deg, fyf_kn, fyr_kn, radius_m;
} trim_row;

static void check_seed_trim(const kcs_bicycle *veh, const trim_row *want, double rear_slack)
{
    kcs_error err;
    kcs_trim t;
    const double U = 20, ay = 0.3 * G;
    CHECK_OK(kcs_bicycle_trim(&t, veh, U, KCS_TRIM_LATERAL_ACCELERATION, ay, &err), &err);
    CHECK_PRINTED(t.lateral_velocity_mps, want->v_mps, 0.01, 0);
    CHECK_PRINTED(t.steer_rad * DEG, want->steer_deg, 0.01, 0);
    CHECK_PRINTED(t.front_slip_rad * DEG, want->alpha_f_deg, 0.01, 0);
    CHECK_PRINTED(t.rear_slip_rad * DEG, want->alpha_r_deg, 0.01, rear_slack);
    CHECK_PRINTED(t.front_force_n / 1000, want->fyf_kn, 0.01, 0);
    CHECK_PRINTED(t.rear_force_n / 1000, want->fyr_kn, 0.01, 0);
    CHECK_PRINTED(t.radius_m, want->radius_m, 1, 0);

    /* Hand identities of the same turn (3.1, 3.3). */
    const double L = veh->a_m + veh->b_m;
    CHECK_REL(t.radius_m, U * U / ay, 1e-14);
    CHECK_REL(t.yaw_rate_radps, ay / U, 1e-14);
    CHECK_REL(t.curvature_per_m, ay / (U * U), 1e-14);
    CHECK_REL(t.steer_rad, L / t.radius_m + hand_k1(veh) * ay, 1e-12);
    CHECK_REL(t.front_force_n + t.rear_force_n, veh->mass_kg * ay, 1e-14);
    CHECK_REL(veh->a_m * t.front_force_n, veh->b_m * t.rear_force_n, 1e-14);
    CHECK_REL(t.front_force_n, -veh->cf_n_per_rad * t.front_slip_rad, 1e-14);
    CHECK_REL(t.rear_force_n, -veh->cr_n_per_rad * t.rear_slip_rad, 1e-14);
    CHECK_REL(t.front_slip_rad,
              (t.lateral_velocity_mps + veh->a_m * t.yaw_rate_radps) / U - t.steer_rad, 1e-12);
    CHECK_REL(t.rear_slip_rad, (t.lateral_velocity_mps - veh->b_m * t.yaw_rate_radps) / U,
              1e-12);
    CHECK_REL(t.sideslip_rad, t.lateral_velocity_mps / U, 1e-14);
}

static void test_seed000_trim(void)
{
    /* Seed 000 p.35 and p.36: 0.3 g turn at 20 m/s. */
    const trim_row buick_row = {-0.48, 1.62, -2.37, -2.09, 3.22, 2.80, 136};
    const trim_row ferrari_row = {-0.07, 0.96, -0.66, -0.64, 1.34, 1.62, 136};
    /*
     * The Buick's alpha_r is -2.09504 deg from the printed inputs, 4e-5 deg past
     * half a digit of the printed -2.09; every other entry matches without slack.
     */
    const double rear_slack = input_slack(hand_rear_slip_deg, &buick, &seed_half_digit);
    kcst_note("Buick alpha_r input-rounding slack %.5f deg", rear_slack);
    check_seed_trim(&buick, &buick_row, rear_slack);
    check_seed_trim(&ferrari, &ferrari_row, 0);
}

typedef struct eig_row {
    double speed, re, im, fd_hz, zeta, re_ulp;
} eig_row;

static void check_eig_row(const kcs_bicycle *veh, const eig_row *row)
{
    kcs_modes md;
    kcs_bicycle_modes(&md, veh, row->speed);
    CHECK_PRINTED(md.eig_re[0], row->re, row->re_ulp, 0);
    CHECK_PRINTED(md.eig_re[1], row->re, row->re_ulp, 0);
    CHECK_PRINTED(md.eig_im[0], row->im, 0.01, 0);
    CHECK_PRINTED(md.eig_im[1], -row->im, 0.01, 0);
    CHECK_PRINTED(md.damped_frequency_hz, row->fd_hz, 0.01, 0);
    CHECK_PRINTED(md.damping_ratio, row->zeta, 0.01, 0);
    CHECK(md.oscillatory == 1);
    CHECK(md.stable == 1);
    CHECK_REL(md.speed_mps, row->speed, 0);
}

static void test_seed000_eigenvalues(void)
{
    /* Seed 000 p.37. */
    static const eig_row buick_rows[] = {
        {20, -3.71, 1.65, 0.26, 0.91, 0.01},
        {30, -2.48, 1.66, 0.26, 0.83, 0.01},
        {50, -1.49, 1.67, 0.27, 0.67, 0.01},
    };
    static const eig_row ferrari_rows[] = {
        {20, -14.5, 0.91, 0.14, 1.00, 0.1},
        {30, -9.68, 1.45, 0.23, 0.99, 0.01},
        {50, -5.81, 1.65, 0.26, 0.96, 0.01},
    };
    for (size_t i = 0; i < 3; i++) {
        check_eig_row(&buick, &buick_rows[i]);
        check_eig_row(&ferrari, &ferrari_rows[i]);
    }

    /* Hand form of 3.4 at one speed, to more digits than the table. */
    const double U = 30, m = buick.mass_kg, iz = buick.yaw_inertia_kgm2;
    const double a = buick.a_m, b = buick.b_m, cf = buick.cf_n_per_rad, cr = buick.cr_n_per_rad;
    const double L = a + b;
    const double tzw = (cf + cr) / (m * U) + (a * a * cf + b * b * cr) / (iz * U);
    const double wn2 = (cf * cr * L * L / (m * U * U) + b * cr - a * cf) / iz;
    kcs_modes md;
    kcs_bicycle_modes(&md, &buick, U);
    CHECK_REL(md.eig_re[0], -tzw / 2, 1e-14);
    CHECK_REL(md.eig_im[0], sqrt(wn2 - tzw * tzw / 4), 1e-12);
    CHECK_REL(md.natural_frequency_hz, sqrt(wn2) / (2 * PI), 1e-14);
    CHECK_REL(md.damping_ratio, tzw / (2 * sqrt(wn2)), 1e-14);
}

/* 2. Seed 000 p.24: the arbitrary vehicle and its neutral and oversteer variants. */

static void test_arbitrary_vehicle(void)
{
    CHECK_PRINTED(kcs_bicycle_stability_margin(&arb_under) / 1000, 10.6, 0.1, 0);
    CHECK_PRINTED(kcs_bicycle_understeer_gradient(&arb_under) * G * DEG, 0.85, 0.01, 0);

    /* a = b and Cf = Cr: b Cr - a Cf is exactly 0 in floating point too. */
    CHECK_ABS(kcs_bicycle_stability_margin(&arb_neutral), 0.0, 0.0);
    CHECK_ABS(kcs_bicycle_understeer_gradient(&arb_neutral), 0.0, 0.0);

    CHECK_PRINTED(kcs_bicycle_stability_margin(&arb_over) / 1000, -10.6, 0.1, 0);
    const double k1 = kcs_bicycle_understeer_gradient(&arb_over);
    CHECK_PRINTED(k1 * G * DEG, -0.85, 0.01, 0);
    CHECK(k1 < 0);
    CHECK_PRINTED(sqrt(-2.5 / k1), 41, 1, 0);
    CHECK_REL(k1, hand_k1(&arb_over), 1e-14);

    /* Mirror images: swapping a and b with Cf = Cr flips the sign of K exactly. */
    CHECK_REL(kcs_bicycle_understeer_gradient(&arb_over),
              -kcs_bicycle_understeer_gradient(&arb_under), 1e-15);
}

/* 3. Closed-form eigenvalues against GSL's nonsymmetric eigensolver. */

static void check_modes_agree(const kcs_bicycle *veh, double U)
{
    kcs_error err;
    kcs_modes cf, nm;
    kcs_bicycle_modes(&cf, veh, U);
    CHECK_OK(kcs_bicycle_modes_numeric(&nm, veh, U, &err), &err);
    const double scale = hypot(cf.eig_re[1], cf.eig_im[1]) + hypot(cf.eig_re[0], cf.eig_im[0]);
    for (int k = 0; k < 2; k++) {
        CHECK_ABS(nm.eig_re[k], cf.eig_re[k], 1e-9 * scale);
        CHECK_ABS(nm.eig_im[k], cf.eig_im[k], 1e-9 * scale);
    }
    CHECK(nm.stable == cf.stable);
    CHECK(nm.oscillatory == cf.oscillatory);
    CHECK(nm.eig_re[0] >= nm.eig_re[1]);
    CHECK(nm.eig_im[0] >= 0);
    CHECK_REL(nm.natural_frequency_hz, cf.natural_frequency_hz, 1e-9);
    CHECK_REL(nm.damping_ratio, cf.damping_ratio, 1e-9);
    CHECK_ABS(nm.damped_frequency_hz, cf.damped_frequency_hz, 1e-9 * scale);
    CHECK_REL(nm.speed_mps, U, 0);
}

static void test_modes_closed_vs_gsl(void)
{
    const kcs_bicycle *cars[] = {&buick, &ferrari, &arb_under, &arb_neutral, &arb_over};
    const double speeds[] = {5, 10, 20, 30, 50};
    for (size_t i = 0; i < sizeof cars / sizeof cars[0]; i++)
        for (size_t j = 0; j < sizeof speeds / sizeof speeds[0]; j++)
            check_modes_agree(cars[i], speeds[j]);

    /*
     * The oversteer car beyond Ucrit = sqrt(-L/K1) ~ 40.7 m/s: wn^2 < 0, so the
     * roots are real with product wn^2 < 0, one of them positive.
     */
    const double ucrit = sqrt(-2.5 / hand_k1(&arb_over));
    const double beyond[] = {1.01 * ucrit, 45, 60, 100};
    for (size_t j = 0; j < sizeof beyond / sizeof beyond[0]; j++) {
        kcs_modes md;
        kcs_bicycle_modes(&md, &arb_over, beyond[j]);
        CHECK(md.stable == 0);
        CHECK(md.oscillatory == 0);
        CHECK(md.eig_re[0] > 0 && md.eig_re[1] < 0);
        CHECK_ABS(md.eig_im[0], 0.0, 0.0);
        CHECK(isnan(md.natural_frequency_hz));
        CHECK(isnan(md.damping_ratio));
        CHECK_ABS(md.damped_frequency_hz, 0.0, 0.0);
        check_modes_agree(&arb_over, beyond[j]);
    }
    /* Below Ucrit but overdamped (3.4: zeta > 1 at 30 m/s for this car). */
    kcs_modes md;
    kcs_bicycle_modes(&md, &arb_over, 30);
    CHECK(md.stable == 1 && md.oscillatory == 0 && md.damping_ratio > 1);

    /* KCS_ENUMERIC rather than an abort when A is not finite. */
    kcs_error err;
    CHECK_STATUS(kcs_bicycle_modes_numeric(&md, &buick, 0.0, &err), KCS_ENUMERIC, &err);
}

/* 4. Steady-state gains (3.3) and the frequency response (3.5). */

static void test_gains(void)
{
    kcs_gains gn;
    const double L = buick.a_m + buick.b_m;
    kcs_bicycle_gains(&gn, &buick, 1e-5);
    CHECK_REL(gn.curvature_gain_per_m_rad, 1 / L, 1e-9);
    CHECK_REL(gn.sideslip_gain, buick.b_m / L, 1e-9);
    CHECK_REL(gn.yaw_rate_gain_per_s, 1e-5 / L, 1e-9);

    /* Neutral steer: r/delta = U/L, the Ackermann value, at every speed. */
    for (double U = 5; U <= 60; U += 5) {
        kcs_bicycle_gains(&gn, &arb_neutral, U);
        CHECK_REL(gn.yaw_rate_gain_per_s, U / 2.5, DBL_EPSILON);
        CHECK_REL(gn.lateral_acceleration_gain_mps2_per_rad, U * U / 2.5, 2 * DBL_EPSILON);
    }

    /* Understeer: the yaw gain peaks at Uchar = sqrt(L/K1) with value Uchar/(2 L). */
    const kcs_bicycle *under[] = {&buick, &arb_under};
    for (size_t i = 0; i < 2; i++) {
        const kcs_bicycle *v = under[i];
        const double Lv = v->a_m + v->b_m;
        const double uchar = sqrt(Lv / hand_k1(v));
        double best = -1, best_u = 0;
        for (int k = 1; k <= 100000; k++) {
            const double U = 0.001 * k;
            kcs_bicycle_gains(&gn, v, U);
            if (gn.yaw_rate_gain_per_s > best) {
                best = gn.yaw_rate_gain_per_s;
                best_u = U;
            }
        }
        CHECK_ABS(best_u, uchar, 0.001);
        CHECK_REL(best, uchar / (2 * Lv), 1e-9);
        /* ... where the steer is twice the Ackermann value (PHYSICS.md 3.3). */
        kcs_bicycle_gains(&gn, v, uchar);
        CHECK_REL(1 / gn.curvature_gain_per_m_rad, 2 * Lv, 1e-12);
    }

    /* Sideslip gain changes sign at the tangent speed sqrt(b L Cr/(m a)). */
    const double utan = sqrt(buick.b_m * L * buick.cr_n_per_rad / (buick.mass_kg * buick.a_m));
    kcs_bicycle_gains(&gn, &buick, utan);
    CHECK_ABS(gn.sideslip_gain, 0.0, 1e-12);

    /* Oversteer beyond Ucrit: the gains change sign, as the formulas say. */
    kcs_bicycle_gains(&gn, &arb_over, 50);
    CHECK(gn.yaw_rate_gain_per_s < 0);
}

static void test_frequency_response(void)
{
    const kcs_bicycle *cars[] = {&buick, &ferrari, &arb_under, &arb_over};
    for (size_t i = 0; i < 4; i++) {
        const kcs_bicycle *v = cars[i];
        const double U = 30;
        kcs_gains gn;
        kcs_bicycle_gains(&gn, v, U);

        const double f[] = {1e-6, 1e4};
        kcs_freq_point fr[2];
        kcs_bicycle_frequency_response(fr, v, U, f, 2);
        CHECK_REL(fr[0].frequency_hz, 1e-6, 0);
        CHECK_REL(fr[0].yaw_rate_gain_per_s, gn.yaw_rate_gain_per_s, 1e-9);
        CHECK_REL(fr[0].lateral_acceleration_gain_mps2_per_rad,
                  gn.lateral_acceleration_gain_mps2_per_rad, 1e-9);
        CHECK_ABS(fr[0].yaw_rate_phase_deg, 0.0, 1e-3);
        CHECK_ABS(fr[0].lateral_acceleration_phase_deg, 0.0, 1e-3);
        /*
         * High frequency: r/delta -> (a Cf/Iz)/s (phase -90 deg), ay/delta -> Cf/m
         * (phase 0, back from its lag), with nothing in between to unwrap from.
         */
        CHECK_ABS(fr[1].yaw_rate_phase_deg, -90.0, 0.01);
        CHECK_ABS(fr[1].lateral_acceleration_phase_deg, 0.0, 0.01);
        CHECK_REL(fr[1].lateral_acceleration_gain_mps2_per_rad, v->cf_n_per_rad / v->mass_kg,
                  1e-6);
        CHECK_REL(fr[1].yaw_rate_gain_per_s * 2 * PI * 1e4,
                  v->a_m * v->cf_n_per_rad / v->yaw_inertia_kgm2, 1e-6);
    }

    /*
     * Continuity: a dense reference evaluated here with <complex.h> and unwrapped
     * by the usual +/-180 deg rule from a first point near 0 Hz. The Buick at
     * 50 m/s has lightly damped ay zeros (zeta ~0.12 near 1.07 Hz), where the ay
     * phase climbs by ~180 deg within a few percent of frequency, and a small yaw
     * phase lead below 0.3 Hz (the yaw zero at 1.6 rad/s is slower than wn).
     */
    enum { N = 20001, SPARSE = 1000 };
    static double f[N], ref_r[N], ref_ay[N];
    static kcs_freq_point fr[N];
    {
        const kcs_bicycle *v = &buick;
        const double U = 50, m = v->mass_kg, iz = v->yaw_inertia_kgm2, a = v->a_m;
        const double b = v->b_m, cf = v->cf_n_per_rad, cr = v->cr_n_per_rad, L = a + b;
        const double d1 = (cf + cr) / (m * U) + (a * a * cf + b * b * cr) / (iz * U);
        const double d0 = (cf * cr * L * L / (m * U * U) + b * cr - a * cf) / iz;
        double prev_r = 0, prev_ay = 0;
        for (size_t k = 0; k < N; k++) {
            f[k] = 1e-3 * pow(10.0, 6.0 * (double)k / (N - 1));
            const double complex s = 2 * PI * f[k] * (double complex)I;
            const double complex den = s * s + d1 * s + d0;
            const double complex hr = (a * cf / iz * s + cf * cr * L / (m * iz * U)) / den;
            const double complex hay =
                (cf / m * s * s + cf * cr * L * b / (m * iz * U) * s + cf * cr * L / (m * iz))
                / den;
            double pr = carg(hr) * DEG, pay = carg(hay) * DEG;
            if (k > 0) {
                pr += 360 * round((prev_r - pr) / 360);
                pay += 360 * round((prev_ay - pay) / 360);
            }
            ref_r[k] = prev_r = pr;
            ref_ay[k] = prev_ay = pay;
        }
    }
    CHECK_ABS(ref_r[0], 0.0, 0.01);
    CHECK_ABS(ref_r[N - 1], -90.0, 0.05); // O(1/f) from -90 at 1 kHz
    kcs_bicycle_frequency_response(fr, &buick, 50, f, N);
    for (size_t k = 0; k < N; k++) {
        CHECK_ABS(fr[k].yaw_rate_phase_deg, ref_r[k], 1e-9);
        CHECK_ABS(fr[k].lateral_acceleration_phase_deg, ref_ay[k], 1e-9);
    }
    /* The same values from 21 sparse frequencies: no dependence on sampling density. */
    double fs[N / SPARSE + 1];
    kcs_freq_point frs[N / SPARSE + 1];
    for (size_t k = 0; k <= N / SPARSE; k++)
        fs[k] = f[k * SPARSE];
    kcs_bicycle_frequency_response(frs, &buick, 50, fs, N / SPARSE + 1);
    for (size_t k = 0; k <= N / SPARSE; k++) {
        CHECK_ABS(frs[k].yaw_rate_phase_deg, ref_r[k * SPARSE], 1e-9);
        CHECK_ABS(frs[k].lateral_acceleration_phase_deg, ref_ay[k * SPARSE], 1e-9);
    }

    /* Direct evaluation of 3.5 at 1 Hz, written out here in real arithmetic. */
    const kcs_bicycle *v = &buick;
    const double U = 50, m = v->mass_kg, iz = v->yaw_inertia_kgm2, a = v->a_m, b = v->b_m;
    const double cf = v->cf_n_per_rad, cr = v->cr_n_per_rad, L = a + b;
    const double w = 2 * PI;
    const double dre = (cf * cr * L * L / (m * U * U) + b * cr - a * cf) / iz - w * w;
    const double dim = ((cf + cr) / (m * U) + (a * a * cf + b * b * cr) / (iz * U)) * w;
    const double nre = cf * cr * L / (m * iz * U), nim = a * cf / iz * w;
    const double one_hz[] = {1.0};
    kcs_freq_point p;
    kcs_bicycle_frequency_response(&p, v, U, one_hz, 1);
    CHECK_REL(p.yaw_rate_gain_per_s, hypot(nre, nim) / hypot(dre, dim), 1e-12);
    CHECK_REL(p.yaw_rate_phase_deg, (atan2(nim, nre) - atan2(dim, dre)) * DEG, 1e-12);

    /* Beyond Ucrit the static gain is negative: the phase starts at -180 deg. */
    const double lo[] = {1e-6};
    kcs_bicycle_frequency_response(&p, &arb_over, 60, lo, 1);
    CHECK_ABS(p.yaw_rate_phase_deg, -180.0, 1e-3);
}

/* 5. Step steer against an independent fixed-step RK4 of 3.1 written here. */

typedef struct rk4_trace {
    double h;
    size_t n;
    double *r, *ay, *v;
} rk4_trace;

static void rk4_deriv(const double A[2][2], const double B[2], double delta, const double x[2],
                      double dx[2])
{
    dx[0] = A[0][0] * x[0] + A[0][1] * x[1] + B[0] * delta;
    dx[1] = A[1][0] * x[0] + A[1][1] * x[1] + B[1] * delta;
}

static int rk4_run(rk4_trace *tr, const kcs_bicycle *veh, double U, double delta, double t_end,
                   double h)
{
    const double m = veh->mass_kg, iz = veh->yaw_inertia_kgm2, a = veh->a_m, b = veh->b_m;
    const double cf = veh->cf_n_per_rad, cr = veh->cr_n_per_rad;
    const double A[2][2] = {
        {-(cf + cr) / (m * U), (b * cr - a * cf) / (m * U) - U},
        {(b * cr - a * cf) / (iz * U), -(a * a * cf + b * b * cr) / (iz * U)},
    };
    const double B[2] = {cf / m, a * cf / iz};
    tr->h = h;
    tr->n = (size_t)llround(t_end / h) + 1;
    tr->r = malloc(tr->n * sizeof *tr->r);
    tr->ay = malloc(tr->n * sizeof *tr->ay);
    tr->v = malloc(tr->n * sizeof *tr->v);
    if (!tr->r || !tr->ay || !tr->v)
        return -1;
    double x[2] = {0, 0};
    for (size_t i = 0; i < tr->n; i++) {
        double k1[2], k2[2], k3[2], k4[2], xt[2];
        rk4_deriv(A, B, delta, x, k1);
        tr->r[i] = x[1];
        tr->v[i] = x[0];
        tr->ay[i] = k1[0] + U * x[1];
        for (int j = 0; j < 2; j++)
            xt[j] = x[j] + 0.5 * h * k1[j];
        rk4_deriv(A, B, delta, xt, k2);
        for (int j = 0; j < 2; j++)
            xt[j] = x[j] + 0.5 * h * k2[j];
        rk4_deriv(A, B, delta, xt, k3);
        for (int j = 0; j < 2; j++)
            xt[j] = x[j] + h * k3[j];
        rk4_deriv(A, B, delta, xt, k4);
        for (int j = 0; j < 2; j++)
            x[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
    return 0;
}

static void rk4_free(rk4_trace *tr)
{
    free(tr->r);
    free(tr->ay);
    free(tr->v);
}

/* First time y/ss reaches 0.9, linear between the fine RK4 samples. */
static double rk4_time_90(const double *y, size_t n, double h, double ss)
{
    for (size_t i = 1; i < n; i++) {
        const double y0 = y[i - 1] / ss, y1 = y[i] / ss;
        if (y1 >= 0.9)
            return h * ((double)(i - 1) + (0.9 - y0) / (y1 - y0));
    }
    return (double)NAN;
}

static void check_step_against_rk4(const kcs_bicycle *veh, double U, int expect_overshoot)
{
    const double L = veh->a_m + veh->b_m, k1 = hand_k1(veh);
    /* The seed's p.39 manoeuvre: a step that settles at 0.3 g. */
    const double ay_ss = 0.3 * G;
    const double delta = ay_ss * (L + k1 * U * U) / (U * U);
    const double r_ss = U * delta / (L + k1 * U * U);
    const double t_end = 20, dt = 0.01, h = 1e-4;
    enum { CAP = 2001 };
    static double ts[CAP], rs[CAP], ays[CAP], bs[CAP];
    kcs_error err;
    kcs_step_result res;

    CHECK_OK(kcs_bicycle_step_response(&res, veh, U, delta, t_end, dt, ts, rs, ays, bs, CAP,
                                       &err),
             &err);
    CHECK(res.n == CAP);
    CHECK_REL(res.steer_rad, delta, 0);
    CHECK_REL(res.steady_yaw_rate_radps, r_ss, 1e-12);
    CHECK_REL(res.steady_lateral_acceleration_mps2, ay_ss, 1e-12);
    CHECK_REL(ts[CAP - 1], t_end, 1e-12);
    /* Final value after 20 s (slowest decay 1.49/s: e^-30 left) equals the gain. */
    CHECK_REL(rs[CAP - 1], r_ss, 1e-6);
    CHECK_REL(ays[CAP - 1], ay_ss, 1e-6);
    const double beta_ss =
        (veh->b_m - veh->mass_kg * veh->a_m * U * U / (L * veh->cr_n_per_rad)) * r_ss / U;
    CHECK_ABS(bs[CAP - 1], beta_ss, 1e-6 * fabs(r_ss) * L / U);

    rk4_trace tr;
    if (rk4_run(&tr, veh, U, delta, t_end, h) != 0) {
        CHECK(!"rk4 allocation");
        rk4_free(&tr);
        return;
    }
    const size_t stride = (size_t)llround(dt / h);
    for (size_t i = 0; i < CAP; i++) {
        CHECK_ABS(rs[i], tr.r[i * stride], 1e-8 * r_ss);
        CHECK_ABS(ays[i], tr.ay[i * stride], 1e-8 * ay_ss);
        CHECK_ABS(bs[i], tr.v[i * stride] / U, 1e-8 * r_ss * L / U);
    }

    size_t ipk = 0;
    for (size_t i = 1; i < tr.n; i++)
        if (tr.r[i] > tr.r[ipk])
            ipk = i;
    const double overshoot = tr.r[ipk] / r_ss - 1;
    kcst_note("U %.0f m/s: RK4 overshoot %.6f at %.4f s; library %.6f at %.4f s", U, overshoot,
              (double)ipk * h, res.yaw_rate_overshoot, res.yaw_rate_peak_time_s);
    if (expect_overshoot) {
        CHECK(overshoot > 0.01);
        CHECK_ABS(res.yaw_rate_overshoot, overshoot, 1e-6);
        CHECK_ABS(res.yaw_rate_peak_time_s, (double)ipk * h, 1e-4);
    } else {
        CHECK(res.yaw_rate_overshoot < 0.01);
        CHECK_ABS(res.yaw_rate_overshoot, fmax(overshoot, 0.0), 1e-6);
    }
    CHECK_ABS(res.yaw_rate_response_time_s, rk4_time_90(tr.r, tr.n, h, r_ss), 1e-5);
    CHECK_ABS(res.lateral_acceleration_response_time_s, rk4_time_90(tr.ay, tr.n, h, ay_ss),
              1e-5);
    rk4_free(&tr);
}

static void test_step_response(void)
{
    /* Buick at 50 m/s: zeta 0.67, the yaw rate overshoots (seed p.39). */
    check_step_against_rk4(&buick, 50, 1);
    /* Ferrari at 20 m/s: zeta 1.00. */
    check_step_against_rk4(&ferrari, 20, 0);
    check_step_against_rk4(&ferrari, 50, 0);
}

static void test_step_response_edges(void)
{
    kcs_error err;
    kcs_step_result res;
    double r[10];

    /* A negative step mirrors a positive one. */
    kcs_step_result pos;
    CHECK_OK(kcs_bicycle_step_response(&pos, &buick, 30, 0.01, 5, 0.01, NULL, NULL, NULL, NULL,
                                       0, &err),
             &err);
    CHECK(pos.n == 0);
    CHECK_OK(kcs_bicycle_step_response(&res, &buick, 30, -0.01, 5, 0.01, NULL, r, NULL, NULL,
                                       10, &err),
             &err);
    CHECK(res.n == 10);
    CHECK_REL(res.yaw_rate_overshoot, pos.yaw_rate_overshoot, 1e-9);
    CHECK_REL(res.yaw_rate_response_time_s, pos.yaw_rate_response_time_s, 1e-9);
    CHECK_REL(res.steady_yaw_rate_radps, -pos.steady_yaw_rate_radps, 1e-15);

    CHECK_STATUS(kcs_bicycle_step_response(&res, &buick, 30, 0.01, 5, 0.0, NULL, NULL, NULL,
                                           NULL, 0, &err),
                 KCS_EINVAL, &err);
    CHECK_STATUS(kcs_bicycle_step_response(&res, &buick, 30, 0.01, -1, 0.01, NULL, NULL, NULL,
                                           NULL, 0, &err),
                 KCS_EINVAL, &err);
    CHECK_STATUS(kcs_bicycle_step_response(&res, &arb_over, 50, 0.01, 5, 0.01, NULL, NULL, NULL,
                                           NULL, 0, &err),
                 KCS_EINVAL, &err);
    /* Cf delta overflows in the right-hand side: GSL_EBADFUNC becomes KCS_ENUMERIC. */
    CHECK_STATUS(kcs_bicycle_step_response(&res, &buick, 30, 1e308, 5, 0.01, NULL, NULL, NULL,
                                           NULL, 0, &err),
                 KCS_ENUMERIC, &err);
    CHECK(err.backend_status == GSL_EBADFUNC);
}

/* The step response's work bounds (bicycle_priv.h) and the stop flag. */
static void test_step_response_bounds(void)
{
    kcs_error err;
    kcs_step_result res;
    /* An evaluation bound of 60 stops rkf45 (6 per step) within its tenth step. */
    CHECK_STATUS(kcs_bicycle__step_response_bounded(&res, &buick, 30, 0.01, 5, 0.01, NULL, NULL,
                                                    NULL, NULL, 0, 60, 0.0, &err),
                 KCS_ENOCONVERGE, &err);
    CHECK(strstr(err.message, "step-response integration stopped at t = ") == err.message);
    CHECK(strstr(err.message, " s of 5 s: it needs more than 60 evaluations"));
    /* A least step of 1 s: the controller must shrink the step below it (one 5 s sample,
     * so no sample time clips the step first). */
    CHECK_STATUS(kcs_bicycle__step_response_bounded(&res, &buick, 30, 0.01, 5, 5, NULL, NULL,
                                                    NULL, NULL, 0, 0, 1.0, &err),
                 KCS_ENOCONVERGE, &err);
    CHECK(strstr(err.message, " s of 5 s: its step fell below 1 s"));
    /* The defaults leave a normal response alone. */
    CHECK_OK(kcs_bicycle__step_response_bounded(&res, &buick, 30, 0.01, 5, 0.01, NULL, NULL,
                                                NULL, NULL, 0, 0, 0.0, &err),
             &err);
    static volatile sig_atomic_t flag = 1;
    kcs_stop_flag_set(&flag);
    CHECK_STATUS(kcs_bicycle_step_response(&res, &buick, 30, 0.01, 5, 0.01, NULL, NULL, NULL,
                                           NULL, 0, &err),
                 KCS_EINTR, &err);
    CHECK_STR(err.message, "interrupted");
    kcs_stop_flag_set(NULL);
}

/* 6. Trim by radius and by steer reproduce the trim by lateral acceleration. */

static void check_trims_agree(const kcs_trim *x, const kcs_trim *y)
{
    CHECK_REL(y->speed_mps, x->speed_mps, 0);
    CHECK_REL(y->lateral_acceleration_mps2, x->lateral_acceleration_mps2, 1e-12);
    CHECK_REL(y->yaw_rate_radps, x->yaw_rate_radps, 1e-12);
    CHECK_REL(y->radius_m, x->radius_m, 1e-12);
    CHECK_REL(y->curvature_per_m, x->curvature_per_m, 1e-12);
    CHECK_REL(y->lateral_velocity_mps, x->lateral_velocity_mps, 1e-12);
    CHECK_REL(y->sideslip_rad, x->sideslip_rad, 1e-12);
    CHECK_REL(y->steer_rad, x->steer_rad, 1e-12);
    CHECK_REL(y->front_slip_rad, x->front_slip_rad, 1e-12);
    CHECK_REL(y->rear_slip_rad, x->rear_slip_rad, 1e-12);
    CHECK_REL(y->front_force_n, x->front_force_n, 1e-12);
    CHECK_REL(y->rear_force_n, x->rear_force_n, 1e-12);
}

static void test_trim_inputs_agree(void)
{
    const kcs_bicycle *cars[] = {&buick, &ferrari, &arb_under, &arb_over};
    const double ays[] = {0.3 * G, -2.385};
    kcs_error err;
    for (size_t i = 0; i < 4; i++) {
        for (size_t j = 0; j < 2; j++) {
            kcs_trim by_ay, by_r, by_d;
            CHECK_OK(kcs_bicycle_trim(&by_ay, cars[i], 23.7, KCS_TRIM_LATERAL_ACCELERATION,
                                      ays[j], &err),
                     &err);
            CHECK_OK(kcs_bicycle_trim(&by_r, cars[i], 23.7, KCS_TRIM_RADIUS, by_ay.radius_m,
                                      &err),
                     &err);
            CHECK_OK(kcs_bicycle_trim(&by_d, cars[i], 23.7, KCS_TRIM_STEER, by_ay.steer_rad,
                                      &err),
                     &err);
            check_trims_agree(&by_ay, &by_r);
            check_trims_agree(&by_ay, &by_d);
        }
    }

    /* Straight running: no turn, infinite radius. */
    kcs_trim t;
    CHECK_OK(kcs_bicycle_trim(&t, &buick, 20, KCS_TRIM_STEER, 0.0, &err), &err);
    CHECK(isinf(t.radius_m));
    CHECK_ABS(t.lateral_acceleration_mps2, 0.0, 0.0);

    /* Errors: speed, radius, and a steer input at the critical speed. */
    CHECK_STATUS(kcs_bicycle_trim(&t, &buick, 0.0, KCS_TRIM_LATERAL_ACCELERATION, 1.0, &err),
                 KCS_EINVAL, &err);
    CHECK_STATUS(kcs_bicycle_trim(&t, &buick, -5.0, KCS_TRIM_RADIUS, 100.0, &err), KCS_EINVAL,
                 &err);
    CHECK_STATUS(kcs_bicycle_trim(&t, &buick, 20.0, KCS_TRIM_RADIUS, 0.0, &err), KCS_EINVAL,
                 &err);
    const double ucrit = sqrt(-(arb_over.a_m + arb_over.b_m) / hand_k1(&arb_over));
    CHECK_STATUS(kcs_bicycle_trim(&t, &arb_over, ucrit, KCS_TRIM_STEER, 0.01, &err),
                 KCS_EINFEASIBLE, &err);
    /* At the critical speed a turn still exists for a given ay: it needs no steer. */
    CHECK_OK(kcs_bicycle_trim(&t, &arb_over, ucrit, KCS_TRIM_LATERAL_ACCELERATION, 3.0, &err),
             &err);
    CHECK_ABS(t.steer_rad, 0.0, 1e-15);
}

static const kcst_case cases[] = {
    {"seed000_parameters", test_seed000_parameters},
    {"seed000_trim", test_seed000_trim},
    {"seed000_eigenvalues", test_seed000_eigenvalues},
    {"arbitrary_vehicle", test_arbitrary_vehicle},
    {"modes_closed_vs_gsl", test_modes_closed_vs_gsl},
    {"gains", test_gains},
    {"frequency_response", test_frequency_response},
    {"step_response", test_step_response},
    {"step_response_edges", test_step_response_edges},
    {"step_response_bounds", test_step_response_bounds},
    {"trim_inputs_agree", test_trim_inputs_agree},
    {NULL, NULL},
};

int main(void)
{
    gsl_set_error_handler_off();
    return kcst_run(cases);
}
