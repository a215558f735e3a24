/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of test identification through the library API (src/identify*.c).
 *
 * A noise-free constant-speed ramp written here from the steady-state 2-DOF relations
 * (small angles): at speed U, road-wheel steer delta = (L/U^2 + K) A, yaw rate r = A/U,
 * sideslip beta = b r/U - Dr A. The fit must return K and Dr to the 6 printed digits, and
 * the steering-wheel angle gradient N (L/U^2 + K). The correlation of a two-row budget has
 * the closed form of the least-norm problem: with one row per axle, each row takes its
 * axle's whole difference.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/kcsteer.h>

#include "kcstest.h"

#define G 9.80665
#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static const double L = 2.7, B = 1.6, N = 16.0, U = 25.0;
static const double K = 3.0 * DEG / G, DR = 4.0 * DEG / G; /* rad/(m/s^2) */

/* The CSV of a 40 s ramp from -0.5 g to +0.5 g at 50 Hz (malloc'd). */
static char *ramp(size_t *len)
{
    size_t cap = 1 << 20, n = 0;
    char *buf = malloc(cap);
    if (!buf)
        return NULL;
    n += (size_t)snprintf(buf + n, cap - n,
                          "# method: constant_speed\n# wheelbase: %g m\n# cg_to_rear_axle: %g m\n"
                          "# steering_ratio: %g\n"
                          "time_s,speed_m_s,steering_wheel_angle_rad,yaw_rate_rad_s,"
                          "lateral_acceleration_m_s2,sideslip_rad,roll_angle_deg\n",
                          L, B, N);
    for (int i = 0; i <= 2000; i++) {
        double t = i / 50.0, a = (-1.0 + 2.0 * i / 2000.0) * 0.5 * G;
        double delta = (L / (U * U) + K) * a, r = a / U, beta = B * r / U - DR * a;
        n += (size_t)snprintf(buf + n, cap - n, "%.4f,%.6f,%.12e,%.12e,%.12e,%.12e,1.0\n", t, U,
                              N * delta, r, a, beta);
    }
    *len = n;
    return buf;
}

static void test_exact_ramp(void)
{
    size_t len = 0;
    char *buf = ramp(&len);
    CHECK(buf != NULL);
    if (!buf)
        return;
    kcs_identify_result r;
    kcs_error e;
    CHECK_OK(kcs_identify_parse(&r, buf, len, "ramp.csv", NULL, &e), &e);
    CHECK(r.method == KCS_TEST_CONSTANT_SPEED);
    CHECK(r.rows == 2001);
    CHECK_REL(r.sample_rate_hz, 50.0, 1e-9);
    CHECK_REL(r.k_rad_per_mps2.value, K, 1e-6);
    CHECK_REL(r.dr_rad_per_mps2.value, DR, 1e-6);
    CHECK_REL(r.df_rad_per_mps2.value, K + DR, 1e-6);
    CHECK_REL(r.swa_gradient_rad_per_mps2.value, N * (L / (U * U) + K), 1e-6);
    CHECK_REL(r.steering_sensitivity_per_rad, 1.0 / (N * (L / (U * U) + K) * G), 1e-6);
    CHECK(isnan(r.linear_range_mps2));
    CHECK(r.k_rad_per_mps2.ci95 >= 0.0 && r.k_rad_per_mps2.ci95 < 1e-6 * K);
    CHECK_REL(r.speed_mean_mps, U, 1e-9);

    /* the correlation: one row per axle, so each takes its axle's whole difference */
    kcs_budget b;
    memset(&b, 0, sizeof b);
    b.front[KCS_ROW_TYRE] = 2.0 * DEG / G;
    b.rear[KCS_ROW_TYRE] = 3.0 * DEG / G;
    b.df_rad_per_mps2 = b.front[KCS_ROW_TYRE];
    b.dr_rad_per_mps2 = b.rear[KCS_ROW_TYRE];
    b.k_rad_per_mps2 = b.df_rad_per_mps2 - b.dr_rad_per_mps2;
    kcs_correlation c;
    CHECK_OK(kcs_identify_correlate(&c, &b, &r, &e), &e);
    CHECK(c.uses_sideslip == 1 && c.n == 2);
    for (size_t i = 0; i < c.n; i++) {
        double want = c.rows[i].rear ? r.dr_rad_per_mps2.value - b.dr_rad_per_mps2
                                     : r.df_rad_per_mps2.value - b.df_rad_per_mps2;
        CHECK_REL(c.rows[i].change_rad_per_mps2, want, 1e-6);
    }
    /* without rear rows the Df/Dr match is impossible */
    b.rear[KCS_ROW_TYRE] = 0.0;
    CHECK_STATUS(kcs_identify_correlate(&c, &b, &r, &e), KCS_EINFEASIBLE, &e);
    CHECK_STR(e.message, "the model's budget has no non-zero row on the rear axle to move");
    free(buf);
}

static void test_errors(void)
{
    const char text[] = "# method: constant_speed\n# wheelbase: 2.7 m\n# steering_ratio: 16\n"
                        "time_s,speed_kmh,steering_wheel_angle_deg,yaw_rate_deg_s\n0,80,1,1\n";
    kcs_identify_result r;
    kcs_error e;
    CHECK_STATUS(kcs_identify_parse(&r, text, sizeof text - 1, "x.csv", NULL, &e), KCS_ESCHEMA, &e);
    CHECK_STR(e.message, "missing column lateral_acceleration_<unit> (lateral_acceleration_g, "
                         "for example)");
    CHECK(e.where.line == 4 && e.where.column == 1);
    CHECK_STATUS(kcs_identify_load_file(&r, "no/such/test.csv", NULL, &e), KCS_EIO, &e);
}

static const kcst_case cases[] = {
    {"a noise-free ramp gives K, Dr, Df, the SWA gradient and the correlation exactly", test_exact_ramp},
    {"errors: a missing column located, a missing file", test_errors},
    {NULL, NULL},
};

int main(void)
{
    return kcst_run(cases);
}
