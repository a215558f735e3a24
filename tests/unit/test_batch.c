/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the batch API (src/study/batch.c, src/study/batch_kernel.c).
 *
 * 1. A seed-style vehicle (axle stiffnesses only, no roll gradient) against the closed
 *    forms worked out here: Df = m b/(L Cf), Dr = m a/(L Cr), K = Df - Dr, including an
 *    exactly neutral design (a = b, Cf = Cr: K = 0, neither speed exists) and oversteer.
 * 2. Random batches of the bundled designs and of variants (direct steering stiffness,
 *    tyre-value stiffness, K&C compliance measured with the wheel held, a given roll
 *    gradient) against the scalar path: the base vehicle with the free fields set through
 *    kcs_vehicle_field_set(), then kcs_metric_eval() per metric. Values agree to 1e-12
 *    relative, NaN where the scalar value is NaN, and the design's status where the scalar
 *    path fails; every instruction set this CPU runs; batch sizes that end in a partial block.
 * 3. The plan's refusals, with their exact messages.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/kcsteer.h>

#include "kcstest.h"

#define G 9.80665
#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define DEG_PER_G (G / DEG)

static uint64_t rng_state = 0x9e3779b97f4a7c15u;

static double uniform(double lo, double hi)
{
    rng_state = rng_state * 6364136223846793005u + 1442695040888963407u;
    return lo + (hi - lo) * (double)(rng_state >> 11) / 9007199254740992.0;
}

static const kcs_metric *metric(const char *name)
{
    const kcs_metric *m = NULL;
    kcs_metric_lookup(&m, name, NULL);
    CHECK(m != NULL);
    return m;
}

static void test_closed_form(void)
{
    kcs_vehicle v = kcst_buick();
    const char *fields[] = {"vehicle.cg_to_front_axle", "vehicle.cg_to_rear_axle",
                            "front.axle_cornering_stiffness", "rear.axle_cornering_stiffness"};
    const kcs_metric *ms[] = {metric("K_deg_per_g"), metric("Df_deg_per_g"), metric("Dr_deg_per_g"),
                              metric("characteristic_speed_mps"), metric("critical_speed_mps"),
                              metric("static_margin")};
    kcs_batch *b = NULL;
    kcs_error err;
    CHECK_OK(kcs_batch_create(&b, &v, fields, 4, ms, 6, NULL, &err), &err);
    if (!b)
        return;
    /* The Buick; neutral (a = b, Cf = Cr); oversteer (Cf > Cr by far, a small). */
    const double a[3] = {1.488, 1.6, 1.2}, bb[3] = {1.712, 1.6, 2.0};
    const double cf[3] = {77850.0, 70000.0, 90000.0}, cr[3] = {76510.0, 70000.0, 40000.0};
    const double *in[4] = {a, bb, cf, cr};
    double o[6][3];
    double *out[6] = {o[0], o[1], o[2], o[3], o[4], o[5]};
    int st[3] = {-99, -99, -99};
    CHECK_OK(kcs_batch_eval(out, st, b, in, 3, &err), &err);
    const double m = 2045.0;
    for (int i = 0; i < 3; i++) {
        const double L = a[i] + bb[i];
        const double df = m * bb[i] / (L * cf[i]), dr = m * a[i] / (L * cr[i]), k = df - dr;
        CHECK(st[i] == KCS_OK);
        CHECK_REL(o[1][i], df * DEG_PER_G, 1e-13);
        CHECK_REL(o[2][i], dr * DEG_PER_G, 1e-13);
        if (i == 1) {
            CHECK(o[0][i] == 0.0); /* mf/Cf and mr/Cr are the same numbers */
            CHECK(isnan(o[3][i]) && isnan(o[4][i]));
            CHECK(o[5][i] == 0.0);
        } else {
            CHECK_REL(o[0][i], k * DEG_PER_G, 1e-12);
        }
        /* Static margin (b Cr - a Cf)/(L (Cf + Cr)) with the effective stiffnesses = given. */
        if (i != 1)
            CHECK_REL(o[5][i], (bb[i] * cr[i] - a[i] * cf[i]) / (L * (cf[i] + cr[i])), 1e-12);
    }
    CHECK_REL(o[3][0], sqrt((a[0] + bb[0]) / (m * bb[0] / ((a[0] + bb[0]) * cf[0]) -
                                               m * a[0] / ((a[0] + bb[0]) * cr[0]))), 1e-12);
    CHECK(isnan(o[4][0]));
    CHECK(isnan(o[3][2]) && o[4][2] > 0.0);
    /* Oversteer: Ucrit = sqrt(-L/K). */
    {
        const double L = a[2] + bb[2];
        const double k = m * bb[2] / (L * cf[2]) - m * a[2] / (L * cr[2]);
        CHECK(k < 0.0);
        CHECK_REL(o[4][2], sqrt(-L / k), 1e-12);
    }
    kcs_batch_free(b);
}

/* ---- against the scalar path ------------------------------------------------------------- */

static const char *const candidate_fields[] = {
    "vehicle.mass", "vehicle.yaw_inertia", "vehicle.cg_to_front_axle", "vehicle.cg_to_rear_axle",
    "vehicle.cg_height", "roll.gradient", "steering.stiffness",
    "front.axle_cornering_stiffness", "front.tyre.cornering_stiffness",
    "front.tyre.cornering_stiffness.c1", "front.tyre.cornering_stiffness.c2",
    "front.tyre.camber_stiffness", "front.tyre.pneumatic_trail", "front.roll_centre_height",
    "front.roll_stiffness", "front.roll_steer", "front.roll_camber", "front.lateral_force_steer",
    "front.lateral_force_camber", "front.aligning_torque_steer", "front.aligning_torque_camber",
    "rear.axle_cornering_stiffness", "rear.tyre.cornering_stiffness",
    "rear.tyre.cornering_stiffness.c1", "rear.tyre.cornering_stiffness.c2",
    "rear.tyre.camber_stiffness", "rear.tyre.pneumatic_trail", "rear.roll_centre_height",
    "rear.roll_stiffness", "rear.roll_steer", "rear.roll_camber", "rear.lateral_force_steer",
    "rear.lateral_force_camber", "rear.aligning_torque_steer", "rear.aligning_torque_camber",
};
#define N_CAND (sizeof candidate_fields / sizeof candidate_fields[0])

static const char *const batch_metrics[] = {
    "K_deg_per_g", "Df_deg_per_g", "Dr_deg_per_g", "characteristic_speed_mps",
    "critical_speed_mps", "stability_margin_Nm_per_rad", "static_margin",
    "neutral_steer_point_m", "roll_gradient_deg_per_g", "yaw_damping_ratio",
    "yaw_natural_frequency_hz", "yaw_damped_frequency_hz", "yaw_rate_gain_per_s",
    "lateral_acceleration_gain_mps2_per_rad", "curvature_gain_per_m_rad", "sideslip_gain",
    "yaw_rate_gain_deg_per_s_per_deg_swa", "steering_sensitivity_g_per_100deg_swa",
};
#define N_MET (sizeof batch_metrics / sizeof batch_metrics[0])

typedef struct tally {
    size_t designs, failed, values, nan, identical;
    double worst;
} tally;

/* A value for field @p f near @p base: K&C terms may change sign (some designs then fail),
 * "not given" markers (0, roll.gradient < 0) are kept half of the time, and a roll stiffness
 * may be too small to hold the body (the scalar path then fails unless a gradient is given). */
static int draw_extremes; /* per mille of the values drawn from extremes[] */
static const double extremes[] = {
    0.0, -0.0, 1e-320, -1e-320, 1e-170, 1e-160, 1e-40, 1e19, 1e21, -1e21, 1e40, 1e100,
    1e155, -1e155, 1e200, 1e300, -1e300, 1.7e308, HUGE_VAL, -HUGE_VAL, NAN,
};

static double draw(const char *f, double base)
{
    if (draw_extremes && uniform(0, 1000) < draw_extremes) {
        const size_t k = (size_t)uniform(0, (double)(sizeof extremes / sizeof extremes[0]));
        const double x = extremes[k < sizeof extremes / sizeof extremes[0] ? k : 0];
        /* Alone, or scaling the base value (a huge or tiny mass, stiffness, ...). */
        return uniform(0, 1) < 0.5 || base == 0.0 ? x : base * x;
    }
    const int kc = strstr(f, "steer") || strstr(f, "camber") || strstr(f, "centre");
    if (strcmp(f, "roll.gradient") == 0)
        return uniform(0, 1) < 0.5 ? base : uniform(0.0, 8.0) * DEG / G;
    if (strstr(f, "roll_stiffness") && uniform(0, 1) < 0.3)
        return base * 0.02; /* under m g h1 with the other axle: the roll solve fails */
    if (strcmp(f, "steering.stiffness") == 0)
        return uniform(0, 1) < 0.3 ? base : uniform(100.0, 900.0) / DEG;
    if (base == 0.0)
        return uniform(0, 1) < 0.5 ? 0.0 : uniform(0.0, kc ? 0.001 : 1.0);
    return base * (kc ? uniform(-3.0, 4.0) : uniform(0.7, 1.3));
}

/* One random batch of @p n designs around @p v with @p nf of the fields, every ISA. */
static void compare_batch(tally *t, const kcs_vehicle *v, size_t n, size_t nf, double speed)
{
    const char *fields[N_CAND];
    kcs_field_ref refs[N_CAND];
    size_t k = 0;
    int used[N_CAND] = {0};
    while (k < nf) {
        size_t j = (size_t)uniform(0, (double)N_CAND);
        if (j >= N_CAND || used[j])
            continue;
        used[j] = 1;
        fields[k] = candidate_fields[j];
        CHECK_OK(kcs_vehicle_field_lookup(&refs[k], fields[k], NULL), NULL);
        k++;
    }
    const kcs_metric *ms[N_MET];
    size_t nm = 0;
    /* Every metric, or a random selection (the optional stages are then skipped). */
    const int some = uniform(0, 1) < 0.5;
    for (size_t j = 0; j < N_MET; j++)
        if ((kcs_steering_ratio(&v->steering) > 0.0 || !strstr(batch_metrics[j], "swa")) &&
            (!some || uniform(0, 1) < 0.4 || (j == N_MET - 1 && nm == 0)))
            ms[nm++] = metric(batch_metrics[j]);
    if (nm == 0)
        ms[nm++] = metric("yaw_natural_frequency_hz");
    kcs_metric_args args = {.ay_mps2 = 0.0, .speed_mps = speed};
    kcs_batch *b = NULL;
    kcs_error err;
    int rc = kcs_batch_create(&b, v, fields, nf, ms, nm, &args, &err);
    if (rc == KCS_EINVAL && strstr(err.message, "pneumatic_trail")) {
        /* Refused by design (tested below): drop the front trail. */
        size_t w = 0;
        for (size_t j = 0; j < nf; j++)
            if (strcmp(fields[j], "front.tyre.pneumatic_trail") != 0) {
                fields[w] = fields[j];
                refs[w++] = refs[j];
            }
        nf = w;
        rc = kcs_batch_create(&b, v, fields, nf, ms, nm, &args, &err);
    }
    CHECK_OK(rc, &err);
    if (!b)
        return;
    double *in[N_CAND], *out[N_MET];
    for (size_t j = 0; j < nf; j++) {
        in[j] = malloc(n * sizeof(double));
        const double base = kcs_vehicle_field_get(v, &refs[j]);
        for (size_t i = 0; i < n; i++)
            in[j][i] = draw(fields[j], base);
    }
    for (size_t j = 0; j < nm; j++)
        out[j] = malloc(n * sizeof(double));
    int *st = malloc(n * sizeof(int));
    double *want = malloc(n * nm * sizeof(double));
    int *want_rc = malloc(n * sizeof(int));
    kcs_vehicle *w = malloc(sizeof *w);
    for (size_t i = 0; i < n; i++) {
        *w = *v;
        for (size_t j = 0; j < nf; j++)
            kcs_vehicle_field_set(w, &refs[j], in[j][i]);
        want_rc[i] = KCS_OK;
        for (size_t j = 0; j < nm && want_rc[i] == KCS_OK; j++)
            want_rc[i] = kcs_metric_eval(&want[i * nm + j], ms[j], w, &args, NULL);
    }
    for (int isa = KCS_BATCH_ISA_BASELINE; isa <= KCS_BATCH_ISA_AVX512; isa++) {
        if (!kcs_batch_isa_supported((kcs_batch_isa)isa))
            continue;
        CHECK_OK(kcs_batch_set_isa(b, (kcs_batch_isa)isa, &err), &err);
        for (size_t j = 0; j < nm; j++)
            for (size_t i = 0; i < n; i++)
                out[j][i] = -12345.0;
        CHECK_OK(kcs_batch_eval(out, st, b, (const double *const *)in, n, &err), &err);
        size_t bad = 0;
        for (size_t i = 0; i < n; i++) {
            t->designs++;
            if (st[i] != want_rc[i]) {
                if (bad++ < 3)
                    kcst_note("%s design %zu: status %d, scalar %d", kcs_batch_isa_name(isa), i,
                              st[i], want_rc[i]);
                CHECK(st[i] == want_rc[i]);
                continue;
            }
            if (want_rc[i] != KCS_OK) {
                t->failed++;
                for (size_t j = 0; j < nm; j++)
                    CHECK(isnan(out[j][i]));
                continue;
            }
            for (size_t j = 0; j < nm; j++) {
                const double x = out[j][i], y = want[i * nm + j];
                t->values++;
                if (isnan(y)) {
                    t->nan++;
                    if (!isnan(x) && bad++ < 3)
                        kcst_note("%s %s design %zu: %.17g, scalar NaN", kcs_batch_isa_name(isa),
                                  ms[j]->name, i, x);
                    CHECK(isnan(x));
                    continue;
                }
                if (x == y) {
                    t->identical++;
                    continue;
                }
                const double rel = fabs(x - y) / fmax(fabs(x), fabs(y));
                if (!(rel <= t->worst))
                    t->worst = rel;
                if (!(rel <= 1e-12) && bad++ < 3)
                    kcst_note("%s %s design %zu: %.17g, scalar %.17g", kcs_batch_isa_name(isa),
                              ms[j]->name, i, x, y);
                CHECK(rel <= 1e-12);
            }
        }
    }
    for (size_t j = 0; j < nf; j++)
        free(in[j]);
    for (size_t j = 0; j < nm; j++)
        free(out[j]);
    free(st);
    free(want);
    free(want_rc);
    free(w);
    kcs_batch_free(b);
}

static void compare_design(tally *t, const kcs_vehicle *v)
{
    static const size_t sizes[] = {1, 63, 64, 65, 1000};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++)
        for (size_t nf = 1; nf <= N_CAND; nf += 7)
            compare_batch(t, v, sizes[s], nf, s % 2 ? 40.0 : 0.0);
    compare_batch(t, v, 200, 0, 0.0);
    compare_batch(t, v, 300, N_CAND, 45.0);
}

static void report(const tally *t, const char *what)
{
    kcst_note("%s: %zu designs (%zu fail in both paths), %zu values (%zu NaN in both), %zu "
              "bit-identical, worst relative difference %.3g",
              what, t->designs, t->failed, t->values, t->nan, t->identical, t->worst);
    CHECK(t->values > 0);
}

/* A bundled design, batch against scalar. */
static void compare_one(kcs_design *d, const char *path, const char *name, void *ctx)
{
    (void)name, (void)ctx;
    tally t = {0};
    compare_design(&t, kcs_design_vehicle(d));
    report(&t, path);
}

static void test_bundled_designs(void)
{
    static const char *const files[] = {"designs/sedan.yaml", "designs/sedan-nonlinear.yaml",
                                        "designs/arbitrary-neutral.yaml",
                                        "designs/arbitrary-oversteer.yaml",
                                        "designs/arbitrary-understeer.yaml",
                                        "designs/buick-1949.yaml", "designs/ferrari-monza.yaml"};
    KCST_EACH_LISTED(files, compare_one, NULL);
}

static void test_variants(void)
{
    kcs_design *d = kcst_load_design("designs/sedan.yaml");
    CHECK(d != NULL);
    if (!d)
        return;
    kcs_vehicle *v = malloc(sizeof *v);
    const kcs_vehicle *base = kcs_design_vehicle(d);
    tally t = {0};
    /* steering.stiffness given: the front trail may vary. */
    *v = *base;
    v->steering.stiffness_nm_per_rad = 450.0 / DEG;
    compare_design(&t, v);
    /* K&C steer measured with the wheel held; a given roll gradient; tyre-value stiffness
     * in front, axle value behind, no camber thrust behind. */
    *v = *base;
    v->steering.kc_includes_steering_compliance = 1;
    v->roll.gradient_rad_per_mps2 = 3.5 * DEG / G;
    v->front.stiffness_model = KCS_STIFFNESS_TYRE;
    v->front.tyre_cornering_stiffness_n_per_rad = 1080.0 / DEG;
    v->rear.stiffness_model = KCS_STIFFNESS_AXLE;
    v->rear.axle_cornering_stiffness_n_per_rad = 1450.0 / DEG;
    v->rear.camber_model = KCS_CAMBER_NONE;
    compare_design(&t, v);
    /* Oversteer well inside the speed range: the 2-DOF modes do not exist above Ucrit. */
    *v = *base;
    v->front.roll_steer = -0.25;
    compare_design(&t, v);
    report(&t, "sedan variants");
    free(v);
    kcs_design_free(d);
}

/* Blocks of draws of one design with values at the edges mixed in, batch against scalar. */
static void extremes_one(kcs_design *d, const char *path, const char *name, void *ctx)
{
    (void)name, (void)ctx;
    tally t = {0};
    for (int pm = 2; pm <= 50; pm *= 5) {
        draw_extremes = pm;
        for (size_t nf = 1; nf <= N_CAND; nf += 5)
            compare_batch(&t, kcs_design_vehicle(d), 640, nf, nf % 2 ? 40.0 : 0.0);
        compare_batch(&t, kcs_design_vehicle(d), 640, N_CAND, 0.0);
    }
    draw_extremes = 0;
    report(&t, path);
    CHECK(t.failed > 0 && t.failed < t.designs);
}

/* Values at the edges of the double range (0, -0, subnormal, tiny, huge, inf, NaN), a few
 * per block among ordinary ones: the designs they touch must get the scalar path's status
 * and values whichever way the kernel takes (docs/batch.md "Speed"), and the ordinary
 * designs of the same block theirs. */
static void test_extremes(void)
{
    static const char *const files[] = {"designs/sedan.yaml", "designs/buick-1949.yaml",
                                        "designs/arbitrary-oversteer.yaml"};
    KCST_EACH_LISTED(files, extremes_one, NULL);
}

/* Designs that pass every check of the scalar path but one, each in a block of ordinary
 * designs (one such design per block of 64): the kernel's fast test must send the block to the checked path and so give each
 * design its status (docs/batch.md "Speed"). The seed-style Buick with a CG height, derived
 * roll gradient and c1/c2 tyres in front; tracks of 1 mm, so the load transfer per unit ay
 * is about m_f h_rc / t = 1000 x 0.1 / 1e-3 = 1e5 N/(m/s^2), far above F_z0 = m_f g / 2
 * (about 5e3 N). No trails: F_f = m_f, and Df = m_f / C0 (no K&C terms).
 *  0: the base, KCS_OK;
 *  1: c1 = 1e-172: C0 = 2 c1 F_z0 ~ 1e-168, Df ~ 1e171 finite and positive, but C0^2
 *     underflows to 0 and the load-transfer row is 0/0: KCS_ERANGE;
 *  2: c2 = 1e299: C0 = 2 c2 F_z0^2 ~ 5e306 finite, but k = 2 c2 lambda^2 ~ 2e309 is not:
 *     KCS_ERANGE;
 *  3: h_rc = 1e307 in front: m_f h_rc / t overflows, the load transfer is not finite:
 *     KCS_ERANGE;
 *  4: h_rc = 1e25 in front: outside the fast path's range, every result finite: KCS_OK. */
static void test_fast_fallback(void)
{
    kcs_vehicle v = kcst_buick();
    v.cg_height_m = 0.5;
    v.front.track_m = v.rear.track_m = 1e-3;
    v.front.roll_stiffness_nm_per_rad = v.rear.roll_stiffness_nm_per_rad = 5e4;
    v.front.roll_centre_height_m = 0.1;
    v.front.stiffness_model = KCS_STIFFNESS_COEFF;
    v.front.cornering_c1_per_rad = 7.8;
    const char *fields[] = {"front.tyre.cornering_stiffness.c1", "front.tyre.cornering_stiffness.c2",
                            "front.roll_centre_height"};
    const kcs_metric *ms[] = {metric("K_deg_per_g"), metric("Df_deg_per_g"),
                              metric("yaw_natural_frequency_hz"), metric("critical_speed_mps")};
    kcs_batch *b = NULL;
    kcs_error err;
    CHECK_OK(kcs_batch_create(&b, &v, fields, 3, ms, 4, NULL, &err), &err);
    if (!b)
        return;
    enum { N = 7 * 64 };
    double c1[N], c2[N], hrc[N], o[4][N];
    double *out[4] = {o[0], o[1], o[2], o[3]};
    int st[N];
    const double sc1[5] = {7.8, 1e-172, 7.8, 7.8, 7.8}, sc2[5] = {0.0, 0.0, 1e299, 0.0, 0.0};
    const double shrc[5] = {0.1, 0.1, 0.1, 1e307, 1e25};
    const int want[5] = {KCS_OK, KCS_ERANGE, KCS_ERANGE, KCS_ERANGE, KCS_OK};
    for (int i = 0; i < N; i++) {
        c1[i] = 7.8 * uniform(0.9, 1.1);
        c2[i] = 0.0;
        hrc[i] = uniform(0.0, 0.2);
    }
    /* Special design k alone among ordinary ones in block k + 1 (64 designs); blocks 0 and 6
     * are all ordinary. */
    for (int k = 0; k < 5; k++) {
        c1[64 * (k + 1) + 7] = sc1[k];
        c2[64 * (k + 1) + 7] = sc2[k];
        hrc[64 * (k + 1) + 7] = shrc[k];
    }
    const double *in[3] = {c1, c2, hrc};
    kcs_field_ref refs[3];
    for (int j = 0; j < 3; j++)
        CHECK_OK(kcs_vehicle_field_lookup(&refs[j], fields[j], NULL), NULL);
    for (int isa = KCS_BATCH_ISA_BASELINE; isa <= KCS_BATCH_ISA_AVX512; isa++) {
        if (!kcs_batch_isa_supported((kcs_batch_isa)isa))
            continue;
        CHECK_OK(kcs_batch_set_isa(b, (kcs_batch_isa)isa, &err), &err);
        CHECK_OK(kcs_batch_eval(out, st, b, in, N, &err), &err);
        for (int i = 0; i < N; i++) {
            kcs_vehicle w = v;
            for (int j = 0; j < 3; j++)
                kcs_vehicle_field_set(&w, &refs[j], in[j][i]);
            const int k = i / 64 - 1, wst = i % 64 == 7 && k >= 0 && k < 5 ? want[k] : KCS_OK;
            CHECK(st[i] == wst);
            for (int j = 0; j < 4; j++) {
                double x;
                CHECK(kcs_metric_eval(&x, ms[j], &w, NULL, NULL) == wst);
                if (wst != KCS_OK || isnan(x))
                    CHECK(isnan(o[j][i]));
                else
                    CHECK(o[j][i] == x);
            }
        }
    }
    kcs_batch_free(b);
}

/* The statuses of designs the scalar path refuses, one of each. */
static void test_statuses(void)
{
    LOAD_OR_RETURN(d, base, "designs/sedan.yaml");
    kcs_vehicle *v = malloc(sizeof *v);
    *v = *base;
    v->steering.stiffness_nm_per_rad = 450.0 / DEG; /* so the front trail may vary */
    const char *fields[] = {"front.tyre.pneumatic_trail", "front.roll_steer",
                            "rear.tyre.cornering_stiffness.c1"};
    const kcs_metric *ms[1] = {metric("K_deg_per_g")};
    kcs_batch *b = NULL;
    kcs_error err;
    CHECK_OK(kcs_batch_create(&b, v, fields, 3, ms, 1, NULL, &err), &err);
    if (!b) {
        free(v);
        kcs_design_free(d);
        return;
    }
    const double L = v->a_m + v->b_m, pr = v->rear.pneumatic_trail_m;
    const double pf0 = v->front.pneumatic_trail_m, eps0 = v->front.roll_steer;
    const double c10 = v->rear.cornering_c1_per_rad;
    /* 0: the base; 1: pf = L + pr puts the axle forces' lever at 0, F_f = m (b + pr)/0 is
     * infinite (KCS_EINVAL from the steering solve); 2: roll steer -3 rad/rad makes
     * eps Kp = -3 x 0.0064 rad/(m/s^2) (3.61 deg/g) outweigh Df = 0.0115 (Df < 0, KCS_ERANGE);
     * 3: c1 = 0 behind: C0 = 0 (KCS_ERANGE); 4: both 1 and 3: the axle comes first. */
    const double pf[5] = {pf0, L + pr, pf0, pf0, L + pr};
    const double eps[5] = {eps0, eps0, -3.0, eps0, eps0};
    const double c1[5] = {c10, c10, c10, 0.0, 0.0};
    const int want[5] = {KCS_OK, KCS_EINVAL, KCS_ERANGE, KCS_ERANGE, KCS_ERANGE};
    const double *in[3] = {pf, eps, c1};
    double o[5];
    double *out[1] = {o};
    int st[5];
    CHECK_OK(kcs_batch_eval(out, st, b, in, 5, &err), &err);
    kcs_field_ref refs[3];
    for (int j = 0; j < 3; j++)
        CHECK_OK(kcs_vehicle_field_lookup(&refs[j], fields[j], NULL), NULL);
    for (int i = 0; i < 5; i++) {
        kcs_vehicle w = *v;
        for (int j = 0; j < 3; j++)
            kcs_vehicle_field_set(&w, &refs[j], in[j][i]);
        double x;
        CHECK(st[i] == want[i]);
        CHECK(kcs_metric_eval(&x, ms[0], &w, NULL, NULL) == want[i]);
        CHECK(want[i] == KCS_OK ? isfinite(o[i]) : isnan(o[i]));
    }
    kcs_batch_free(b);
    free(v);
    kcs_design_free(d);
}

/* ---- refusals ------------------------------------------------------------------------------ */

static void expect_refusal(const kcs_vehicle *v, const char *field, const char *mname,
                           const kcs_metric_args *args, const char *message)
{
    const char *fields[2] = {field, field};
    const kcs_metric *ms[1] = {metric(mname)};
    kcs_batch *b = (kcs_batch *)&b;
    kcs_error err;
    const size_t nf = strcmp(field, "twice") == 0 ? 2 : 1;
    if (nf == 2)
        fields[0] = fields[1] = "vehicle.mass";
    CHECK_STATUS(kcs_batch_create(&b, v, fields, nf, ms, 1, args, &err), KCS_EINVAL, &err);
    CHECK(b == NULL);
    CHECK_STR(err.message, message);
}

static void test_refusals(void)
{
    LOAD_OR_RETURN(d, v, "designs/sedan.yaml");
    expect_refusal(v, "front.track", "K_deg_per_g", NULL,
                   "the batch path cannot vary 'front.track' (it needs a per-design roll or "
                   "steering-system solve); evaluate such designs one at a time");
    expect_refusal(v, "front.rol_steer", "K_deg_per_g", NULL,
                   "unknown design field 'front.rol_steer'; did you mean 'front.roll_steer'?");
    expect_refusal(v, "twice", "K_deg_per_g", NULL, "field 'vehicle.mass' is given twice");
    expect_refusal(v, "front.tyre.pneumatic_trail", "K_deg_per_g", NULL,
                   "the batch path cannot vary front.tyre.pneumatic_trail when the steering "
                   "compliance comes from the torsion bar, column and gear (steering.stiffness "
                   "not given)");
    expect_refusal(v, "vehicle.mass", "torque_gradient_0g_Nm_per_g", NULL,
                   "metric 'torque_gradient_0g_Nm_per_g' is not available in the batch path "
                   "(budget, mode and gain metrics are)");
    kcs_metric_args ay = {.ay_mps2 = 3.0};
    expect_refusal(v, "vehicle.mass", "K_deg_per_g", &ay,
                   "the batch path evaluates the budget at ay = 0 only (got 3 m/s^2)");
    kcs_metric_args fast = {.speed_mps = -1.0};
    expect_refusal(v, "vehicle.mass", "K_deg_per_g", &fast, "the speed must be >= 0 and finite");
    kcs_vehicle bu = kcst_buick();
    expect_refusal(&bu, "vehicle.mass", "steering_sensitivity_g_per_100deg_swa", NULL,
                   "steering_sensitivity_g_per_100deg_swa needs a steering ratio "
                   "(steering.ratio, or steering_arm with rack_c_factor)");
    /* A field the base vehicle does not read is accepted and, as in the scalar path, ignored:
     * the sedan's roll stiffness is given, so its camber model decides; here a gradient whose
     * table is absent changes K, one under a table would not (sedan-nonlinear below). */
    kcs_design *nl = kcst_load_design("designs/sedan-nonlinear.yaml");
    CHECK(nl != NULL);
    if (nl) {
        const kcs_vehicle *w = kcs_design_vehicle(nl);
        const char *f[1] = {"front.roll_steer"};
        const kcs_metric *ms[1] = {metric("K_deg_per_g")};
        kcs_batch *b = NULL;
        kcs_error err;
        CHECK(w->front.roll_steer_table.n >= 2);
        CHECK_OK(kcs_batch_create(&b, w, f, 1, ms, 1, NULL, &err), &err);
        double x[2] = {0.0, 0.5}, o[2];
        const double *in[1] = {x};
        double *out[1] = {o};
        CHECK_OK(kcs_batch_eval(out, NULL, b, in, 2, &err), &err);
        CHECK(o[0] == o[1]);
        kcs_batch_free(b);
        kcs_design_free(nl);
    }
    /* Arrays missing. */
    {
        const char *f[1] = {"vehicle.mass"};
        const kcs_metric *ms[1] = {metric("K_deg_per_g")};
        kcs_batch *b = NULL;
        kcs_error err;
        CHECK_OK(kcs_batch_create(&b, v, f, 1, ms, 1, NULL, &err), &err);
        double o[1];
        double *out[1] = {o};
        const double *in[1] = {NULL};
        CHECK_STATUS(kcs_batch_eval(out, NULL, b, in, 1, &err), KCS_EINVAL, &err);
        CHECK_STR(err.message, "no array for field 0");
        CHECK_OK(kcs_batch_eval(out, NULL, b, in, 0, &err), &err); /* n = 0 reads nothing */
        CHECK(kcs_batch_get_isa(b) != KCS_BATCH_ISA_AUTO);
        kcs_batch_free(b);
    }
    kcs_design_free(d);
}

int main(void)
{
    static const kcst_case cases[] = {
        {"closed_form", test_closed_form},
        {"bundled_designs", test_bundled_designs},
        {"variants", test_variants},
        {"extremes", test_extremes},
        {"fast_fallback", test_fast_fallback},
        {"statuses", test_statuses},
        {"refusals", test_refusals},
        {NULL, NULL},
    };
    return kcst_run(cases);
}
