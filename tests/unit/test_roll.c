/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of roll stiffness and load transfer (src/model/roll.c), against hand calculations
 * written here: spring and bar roll stiffness from first principles (wheel moving
 * +/- t/2 phi), the roll gradient with the gravity term, geometric and elastic transfer.
 */
#include <math.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include <kcsteer/kcsteer.h>

#include "kcstest.h"

#define G 9.80665
#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static kcs_vehicle base(void)
{
    kcs_vehicle v = kcst_chassis(1612.7, 2703.1, 1.0813, 1.7022, 0.5571);
    v.front.track_m = 1.5731;
    v.rear.track_m = 1.5492;
    v.front.roll_centre_height_m = 0.0617;
    v.rear.roll_centre_height_m = -0.0213; /* below ground: valid */
    v.front.axle_cornering_stiffness_n_per_rad = 160000.0;
    v.rear.axle_cornering_stiffness_n_per_rad = 150000.0;
    return v;
}

/* base() with the axles' roll stiffnesses given in N*m/deg. */
static kcs_vehicle base_with_roll(double front_nm_per_deg, double rear_nm_per_deg)
{
    kcs_vehicle v = base();
    v.front.roll_stiffness_nm_per_rad = front_nm_per_deg / DEG;
    v.rear.roll_stiffness_nm_per_rad = rear_nm_per_deg / DEG;
    return v;
}

/* Springs: each wheel moves t/2 phi, the spring MR t/2 phi; the force at the wheel is
 * k MR^2 (t/2 phi) and the two wheels' forces make a couple of arm t. Bar: the ends
 * rotate MR (t/2 phi)/lever each, in opposite senses, so the twist is MR t phi/lever;
 * the bar torque G J/l times that twist acts at each end as a force torque/lever*MR at
 * the wheel, a couple of arm t. */
static double spring_hand(double k, double mr, double t)
{
    double phi = 1e-3;
    double force = k * mr * mr * (t / 2.0 * phi);
    return force * t / phi;
}

static double bar_hand(double D, double d, double l, double lever, double mr, double G_pa, double t)
{
    double phi = 1e-3;
    double J = PI * (pow(D, 4) - pow(d, 4)) / 32.0;
    double twist = mr * t * phi / lever;
    double torque = G_pa * J / l * twist;
    double force_at_wheel = torque / lever * mr;
    return force_at_wheel * t / phi;
}

static void test_springs_and_bars(void)
{
    kcs_vehicle v = base();
    v.front.spring_rate_n_per_m = 31700.0;
    v.front.spring_motion_ratio = 0.93;
    v.front.anti_roll_bar = (kcs_anti_roll_bar){0.0231, 0.0, 0.781, 0.187, 0.61, 79.3e9};
    v.rear.spring_rate_n_per_m = 27300.0;
    v.rear.spring_motion_ratio = 0.71;
    v.rear.anti_roll_bar = (kcs_anti_roll_bar){0.0192, 0.0131, 0.912, 0.173, 0.83, 80.1e9};
    kcs_roll_props rp;
    kcs_error e;
    CHECK_OK(kcs_roll_compute(&rp, &v, &e), &e);
    double ksf = spring_hand(31700.0, 0.93, 1.5731), kbf = bar_hand(0.0231, 0.0, 0.781, 0.187, 0.61, 79.3e9, 1.5731);
    double ksr = spring_hand(27300.0, 0.71, 1.5492), kbr = bar_hand(0.0192, 0.0131, 0.912, 0.173, 0.83, 80.1e9, 1.5492);
    CHECK_REL(rp.front.spring_stiffness_nm_per_rad, ksf, 1e-9);
    CHECK_REL(rp.front.bar_stiffness_nm_per_rad, kbf, 1e-9);
    CHECK_REL(rp.rear.spring_stiffness_nm_per_rad, ksr, 1e-9);
    CHECK_REL(rp.rear.bar_stiffness_nm_per_rad, kbr, 1e-9);
    CHECK_REL(rp.front.stiffness_nm_per_rad, ksf + kbf, 1e-9);
    CHECK_REL(rp.stiffness_distribution_front, (ksf + kbf) / (ksf + kbf + ksr + kbr), 1e-9);
    /* Plausibility in engineering units: a few hundred to a few thousand N*m/deg. */
    CHECK(rp.total_stiffness_nm_per_rad * DEG > 300.0 && rp.total_stiffness_nm_per_rad * DEG < 5000.0);
    kcst_note("front %.0f + %.0f, rear %.0f + %.0f N*m/deg", ksf * DEG, kbf * DEG, ksr * DEG, kbr * DEG);
}

static void test_gradient_and_transfer(void)
{
    kcs_vehicle v = base_with_roll(1287.3, 771.9);
    kcs_roll_props rp;
    kcs_error e;
    CHECK_OK(kcs_roll_compute(&rp, &v, &e), &e);
    const double L = 1.0813 + 1.7022, m = 1612.7, W = m * G;
    const double mf = m * 1.7022 / L, mr = m * 1.0813 / L;
    const double h_axis = (1.7022 * 0.0617 + 1.0813 * -0.0213) / L;
    const double h1 = 0.5571 - h_axis;
    CHECK_REL(rp.roll_axis_height_m, h_axis, 1e-12);
    CHECK_REL(rp.roll_arm_m, h1, 1e-12);
    /* phi = m h1 (ay + g phi) / Kphi  =>  phi/ay = m h1/(Kphi - m g h1), per rad. */
    double kphi = (1287.3 + 771.9) / DEG;
    double kp = m * h1 / (kphi - W * h1);
    CHECK_REL(rp.gradient_rad_per_mps2, kp, 1e-12);
    CHECK(!rp.gradient_given);
    /* deg/g by the same route in engineering units: W h1/(Kphi[N*m/deg] - W h1 pi/180). */
    CHECK_REL(rp.gradient_rad_per_mps2 * G / DEG, W * h1 / ((1287.3 + 771.9) - W * h1 * DEG), 1e-12);
    /* Transfer per wheel per unit ay: geometric m_i h_rc/t; elastic RSD m h1 (1 + g Kp)/t. */
    double rsd = 1287.3 / (1287.3 + 771.9);
    double moment = m * h1 * (1.0 + G * kp);
    CHECK_REL(rp.front.geometric_transfer_n_per_mps2, mf * 0.0617 / 1.5731, 1e-12);
    CHECK_REL(rp.rear.geometric_transfer_n_per_mps2, mr * -0.0213 / 1.5492, 1e-12);
    CHECK(rp.rear.geometric_transfer_n_per_mps2 < 0.0); /* roll centre below ground */
    CHECK_REL(rp.front.elastic_transfer_n_per_mps2, rsd * moment / 1.5731, 1e-12);
    CHECK_REL(rp.rear.elastic_transfer_n_per_mps2, (1.0 - rsd) * moment / 1.5492, 1e-12);
    /* The transfers balance the overturning moment m h ay: sum of dFz t over the axles. */
    double overturning = m * 0.5571; /* m h per unit ay */
    double transferred = rp.front.load_transfer_n_per_mps2 * 1.5731 + rp.rear.load_transfer_n_per_mps2 * 1.5492;
    /* With the gravity term the lateral CG shift h1 phi adds m g h1 Kp. */
    CHECK_REL(transferred, overturning + m * G * h1 * kp, 1e-12);
    double lf = rp.front.load_transfer_n_per_mps2, lr = rp.rear.load_transfer_n_per_mps2;
    CHECK_REL(rp.lltd_front, lf / (lf + lr), 1e-15);
    /* A given gradient is used as is; the derived one is still reported. */
    v.roll.gradient_rad_per_mps2 = 3.1 * DEG / G;
    CHECK_OK(kcs_roll_compute(&rp, &v, &e), &e);
    CHECK(rp.gradient_given);
    CHECK_REL(rp.gradient_rad_per_mps2, 3.1 * DEG / G, 1e-15);
    CHECK_REL(rp.gradient_derived_rad_per_mps2, kp, 1e-12);
}

static void test_given_equals_built(void)
{
    /* A roll stiffness given directly and the same stiffness from a spring alone give the
     * same budget. */
    kcs_vehicle a = base(), b = base();
    b.front.spring_rate_n_per_m = 40000.0;
    b.front.spring_motion_ratio = 0.9;
    b.rear.spring_rate_n_per_m = 30000.0;
    b.rear.spring_motion_ratio = 0.8;
    a.front.roll_stiffness_nm_per_rad = spring_hand(40000.0, 0.9, 1.5731);
    a.rear.roll_stiffness_nm_per_rad = spring_hand(30000.0, 0.8, 1.5492);
    a.front.roll_steer = b.front.roll_steer = 0.047;
    kcs_budget ba, bb;
    kcs_error e;
    CHECK_OK(kcs_budget_compute(&ba, &a, 0.0, &e), &e);
    CHECK_OK(kcs_budget_compute(&bb, &b, 0.0, &e), &e);
    CHECK_REL(bb.k_rad_per_mps2, ba.k_rad_per_mps2, 1e-12);
    CHECK_REL(bb.front[KCS_ROW_ROLL_STEER], ba.front[KCS_ROW_ROLL_STEER], 1e-12);
}

static void test_roll_over(void)
{
    kcs_vehicle v = base_with_roll(40.0, 30.0);
    kcs_roll_props rp;
    kcs_error e;
    CHECK_STATUS(kcs_roll_compute(&rp, &v, &e), KCS_ERANGE, &e);
    CHECK(strstr(e.message, "roll over") != NULL);
}

static void test_unknown(void)
{
    /* No roll stiffness: the gradient is unknown (0), the split falls back to 50 %. */
    kcs_vehicle v = base();
    kcs_roll_props rp;
    kcs_error e;
    CHECK_OK(kcs_roll_compute(&rp, &v, &e), &e);
    CHECK(isnan(rp.gradient_derived_rad_per_mps2));
    CHECK_ABS(rp.gradient_rad_per_mps2, 0.0, 0.0);
    CHECK_REL(rp.stiffness_distribution_front, 0.5, 0.0);
    v.roll.stiffness_distribution_front = 0.63;
    CHECK_OK(kcs_roll_compute(&rp, &v, &e), &e);
    CHECK_REL(rp.stiffness_distribution_front, 0.63, 0.0);
}

int main(void)
{
    gsl_set_error_handler_off();
    static const kcst_case cases[] = {
        {"springs and anti-roll bars (solid and tubular) by hand", test_springs_and_bars},
        {"roll gradient with gravity term, geometric and elastic transfer", test_gradient_and_transfer},
        {"given roll stiffness equals the same from springs", test_given_equals_built},
        {"too soft to hold the body: an error", test_roll_over},
        {"without roll stiffness", test_unknown},
        {NULL, NULL},
    };
    return kcst_run(cases);
}
