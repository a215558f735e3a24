/* SPDX-License-Identifier: MIT */
/* K&C rig data: the sign conversion case by case (each derived from the conventions in
 * docs/kc-data.md), the fit on noiseless files against hand values. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <unistd.h>

#include <kcsteer/design.h>
#include <kcsteer/kcdata.h>

#include "kcstest.h"

static const double DEG = 1.0 / KCS_DEG_PER_RAD;

static double to_kcs(kcs_kc_test t, kcs_kc_quantity q, kcs_kc_side s, double rig)
{
    double out = NAN;
    kcs_kc_to_kcsteer(&out, t, q, s, rig);
    return out;
}

static double to_rig(kcs_kc_test t, kcs_kc_quantity q, kcs_kc_side s, double v)
{
    double out = NAN;
    kcs_kc_to_rig(&out, t, q, s, v);
    return out;
}

/* Each case: what the wheel does on the rig, in words, and what kcsteer must call it. Body
 * roll + = right wheel in jounce = a left turn, whose outside is the right (-y) side. */
static void test_signs_roll(void)
{
    /* Right (outer, jounce) wheel toes OUT 0.04 deg per deg: it points right, out of the
     * left turn: roll steer +0.04 (front roll understeer). */
    CHECK_REL(to_kcs(KCS_KC_ROLL, KCS_KC_TOE, KCS_KC_RIGHT, -0.04), 0.04, 1e-15);
    /* Left (inner, rebound) wheel toes IN 0.04 deg per deg: it too points right: +0.04. */
    CHECK_REL(to_kcs(KCS_KC_ROLL, KCS_KC_TOE, KCS_KC_LEFT, 0.04), 0.04, 1e-15);
    /* A rear outer wheel that toes IN in jounce points left, into the turn: -0.05. */
    CHECK_REL(to_kcs(KCS_KC_ROLL, KCS_KC_TOE, KCS_KC_RIGHT, 0.05), -0.05, 1e-15);
    /* Right wheel loses 0.15 deg of top-out camber to the body per deg of roll: the body
     * leans it out by 1 deg, so it leans out 0.85 deg to the ground: 85 %. */
    CHECK_REL(to_kcs(KCS_KC_ROLL, KCS_KC_CAMBER, KCS_KC_RIGHT, -0.15), 0.85, 1e-15);
    /* Left wheel gains 0.15 deg top-out (its top moves left, toward the inside): it leans
     * toward the outside by 1 - 0.15. */
    CHECK_REL(to_kcs(KCS_KC_ROLL, KCS_KC_CAMBER, KCS_KC_LEFT, 0.15), 0.85, 1e-15);
    /* Bump stays in the rig convention on both wheels. */
    CHECK_REL(to_kcs(KCS_KC_BUMP, KCS_KC_TOE, KCS_KC_LEFT, -0.05), -0.05, 0.0);
    CHECK_REL(to_kcs(KCS_KC_BUMP, KCS_KC_TOE, KCS_KC_RIGHT, -0.05), -0.05, 0.0);
}

static void test_signs_lateral(void)
{
    const double k = 0.03 * DEG / 1e3; /* 0.03 deg/kN */
    /* Parallel, +y at both wheels (toward the centre of a left turn). The right wheel toes
     * out (points right, out of the turn): +k. The left wheel toes out (points left, into
     * the turn): -k. */
    CHECK_REL(to_kcs(KCS_KC_LATERAL_PARALLEL, KCS_KC_TOE, KCS_KC_RIGHT, -k), k, 1e-15);
    CHECK_REL(to_kcs(KCS_KC_LATERAL_PARALLEL, KCS_KC_TOE, KCS_KC_LEFT, -k), -k, 1e-15);
    /* The ground force to +y leans both wheels' tops to -y (right): the left wheel's camber
     * top-out falls, the right's rises; both lean toward the outside: +0.25 deg/kN. */
    const double c = 0.25 * DEG / 1e3;
    CHECK_REL(to_kcs(KCS_KC_LATERAL_PARALLEL, KCS_KC_CAMBER, KCS_KC_LEFT, -c), c, 1e-15);
    CHECK_REL(to_kcs(KCS_KC_LATERAL_PARALLEL, KCS_KC_CAMBER, KCS_KC_RIGHT, c), c, 1e-15);
    /* Opposed: the right wheel's force is -y (outward for it). Mirrored, it is a left wheel
     * under +y: its toe-in change per F counts like the left wheel's. Right wheel toes out
     * 0.03 deg/kN of outward force = a left wheel toeing out under +y: -k. */
    CHECK_REL(to_kcs(KCS_KC_LATERAL_OPPOSED, KCS_KC_TOE, KCS_KC_RIGHT, -k), -k, 1e-15);
    CHECK_REL(to_kcs(KCS_KC_LATERAL_OPPOSED, KCS_KC_TOE, KCS_KC_LEFT, -k), -k, 1e-15);
    /* ... and its top leans outward (+ top-out) like the left wheel's top leaning in under
     * +y... mirrored: top-out + of the right = top-out + of a mirrored left: leaning in, -c. */
    CHECK_REL(to_kcs(KCS_KC_LATERAL_OPPOSED, KCS_KC_CAMBER, KCS_KC_RIGHT, c), -c, 1e-15);
    /* Lateral compliance: +y force moves both wheel centres +y (parallel); the right wheel
     * moves -y under its -y force (opposed). Both are 0.6 mm/kN of compliance. */
    CHECK_REL(to_kcs(KCS_KC_LATERAL_PARALLEL, KCS_KC_LATERAL_DISP, KCS_KC_RIGHT, 0.6e-6), 0.6e-6, 1e-15);
    CHECK_REL(to_kcs(KCS_KC_LATERAL_OPPOSED, KCS_KC_LATERAL_DISP, KCS_KC_RIGHT, -0.6e-6), 0.6e-6, 1e-15);
}

static void test_signs_aligning(void)
{
    const double k = 0.25 * DEG / 100.0;
    /* In a left turn the aligning torque is -z (it steers the wheels back, to the right).
     * A compliant steering: +z torque steers each wheel left by k per N*m. Left wheel: left
     * = toe-out, d(toe-in)/dM = -k; right wheel: left = toe-in, +k. Under the turn's -z
     * torque both steer right, out of the turn: +k on both. */
    CHECK_REL(to_kcs(KCS_KC_ALIGNING_PARALLEL, KCS_KC_TOE, KCS_KC_LEFT, -k), k, 1e-15);
    CHECK_REL(to_kcs(KCS_KC_ALIGNING_PARALLEL, KCS_KC_TOE, KCS_KC_RIGHT, k), k, 1e-15);
    /* Opposed: the right wheel gets -M and steers right, toe-out: d(toe-in right)/dM = -k;
     * the same compliance: +k. */
    CHECK_REL(to_kcs(KCS_KC_ALIGNING_OPPOSED, KCS_KC_TOE, KCS_KC_RIGHT, -k), k, 1e-15);
    /* No combination without a meaning converts. */
    double out = 7.0;
    CHECK(kcs_kc_to_kcsteer(&out, KCS_KC_ROLL, KCS_KC_LATERAL_DISP, KCS_KC_LEFT, 1.0) == KCS_EINVAL);
    CHECK(out == 7.0);
}

/* The inverse is the inverse, for every case that converts. */
static void test_round_trip(void)
{
    size_t n = 0;
    for (int t = 0; t < KCS_KC_TEST_COUNT; t++)
        for (int q = 0; q < 3; q++)
            for (int s = 0; s < 2; s++) {
                double v;
                if (kcs_kc_to_kcsteer(&v, (kcs_kc_test)t, (kcs_kc_quantity)q, (kcs_kc_side)s, 0.0123))
                    continue;
                n++;
                CHECK_REL(to_rig((kcs_kc_test)t, (kcs_kc_quantity)q, (kcs_kc_side)s, v), 0.0123, 1e-14);
                CHECK_REL(to_kcs((kcs_kc_test)t, (kcs_kc_quantity)q, (kcs_kc_side)s,
                                 to_rig((kcs_kc_test)t, (kcs_kc_quantity)q, (kcs_kc_side)s, 0.7)),
                          0.7, 1e-14);
            }
    /* toe and camber in all 6 tests, lateral displacement in bump (track change) and the two
     * lateral tests, each on 2 wheels: (12 + 3) x 2 */
    CHECK(n == 30);
}

/* A roll sweep 0 -> +3 -> -3 -> 0 deg in 0.1 deg steps, as a rig runs one cycle. */
static char *roll_file(double gl, double gr, double c3, double hyst)
{
    size_t cap = 1 << 16, len = 0;
    char *buf = malloc(cap);
    len += (size_t)snprintf(buf + len, cap - len,
                            "# noiseless roll test\n# test: roll\nbody_roll_deg, toe_left_deg, "
                            "toe_right_deg,camber_left_deg\n");
    int k[4] = {0, 30, -30, 0};
    for (int seg = 0; seg < 3; seg++) {
        int step = k[seg + 1] > k[seg] ? 1 : -1;
        for (int i = k[seg] + (seg ? step : 0); i != k[seg + 1] + step; i += step) {
            double x = i / 10.0;
            double half = step > 0 ? 0.5 * hyst : -0.5 * hyst;
            len += (size_t)snprintf(buf + len, cap - len, "%.17g,%.17g,%.17g,%.17g\n", x,
                                    gl * x + 0.02, gr * x, gl * x + c3 * x * x * x + half);
        }
    }
    return buf;
}

/* roll_file(@p gl, @p gr, @p c3, @p hyst) parsed as roll.csv, with a check that it parses;
 * NULL when it does not. */
static kcs_kcdata *roll_data(double gl, double gr, double c3, double hyst)
{
    char *buf = roll_file(gl, gr, c3, hyst);
    kcs_kcdata *d = NULL;
    kcs_error e;
    CHECK_OK(kcs_kcdata_parse(&d, buf, strlen(buf), "roll.csv", &e), &e);
    free(buf);
    return d;
}

static void test_fit_noiseless(void)
{
    kcs_kcdata *d = roll_data(0.041, -0.039, 0.0, 0.0);
    if (!d)
        return;
    kcs_error e;
    CHECK(kcs_kcdata_test_count(d) == 1 && kcs_kcdata_row_count(d) == 121);
    size_t t = kcs_kcdata_find_test(d, "roll");
    kcs_kc_fit f;
    CHECK_OK(kcs_kcdata_fit(&f, d, t, "toe_left", 1.0 * DEG, &e), &e);
    CHECK_REL(f.slope, 0.041, 1e-12);
    CHECK_REL(f.slope_up, 0.041, 1e-12);
    CHECK_REL(f.slope_down, 0.041, 1e-12);
    CHECK_REL(f.intercept, 0.02 * DEG, 1e-12);
    CHECK_ABS(f.residual, 0.0, 1e-15);
    CHECK_ABS(f.hysteresis, 0.0, 1e-15);
    /* Window +-1 deg: 0..1 and -1..0 up (22 rows, 0 twice) and 1..-1 down (21). */
    CHECK(f.points == 43);
    CHECK_STR(f.input, "body_roll_deg");
    /* Both wheels: left +0.041 (toe-in of the inner wheel), right -(-0.039): mean 0.040. */
    kcs_kc_source s;
    CHECK_OK(kcs_kc_value(&s, d, t, "front", "toe", 1.0 * DEG, &e), &e);
    CHECK_REL(s.value_left, 0.041, 1e-12);
    CHECK_REL(s.value_right, 0.039, 1e-12);
    CHECK_REL(s.value, 0.040, 1e-12);
    kcs_kcdata_free(d);
}

/* y = g x + c3 x^3 + (+h/2 up, -h/2 down). Each stroke's window points are symmetric about
 * 0, so its least-squares slope is g + c3 S4/S2 (S4 = sum x^4, S2 = sum x^2: the x^3 term
 * projects on x by S4/S2, the constant by sum x = 0) and its intercept +-h/2. */
static void test_fit_nonlinear_hysteresis(void)
{
    const double g = 0.5, c3 = 0.01, h = 0.03;
    kcs_kcdata *d = roll_data(g, -g, c3, h);
    if (!d)
        return;
    kcs_error e;
    kcs_kc_fit f;
    CHECK_OK(kcs_kcdata_fit(&f, d, 0, "camber_left", 1.5 * DEG, &e), &e);
    /* Down stroke: x = 1.5, 1.4, ..., -1.5 deg; up: the same set with 0 twice (no effect). */
    double s2 = 0.0, s4 = 0.0;
    for (int i = -15; i <= 15; i++) {
        double x = i / 10.0 * DEG;
        s2 += x * x;
        s4 += x * x * x * x;
    }
    /* The file is in degrees: c3 deg/deg^3 is c3 / DEG^2 in rad/rad^3. */
    double want = g + c3 / (DEG * DEG) * s4 / s2;
    CHECK_REL(f.slope_down, want, 1e-12);
    CHECK_REL(f.slope_up, want, 1e-12);
    CHECK_REL(f.hysteresis, h * DEG, 1e-10);
    kcs_kcdata_free(d);
}

/* `as: table` on a noiseless roll file with a cubic, an offset and hysteresis (deg):
 * toe_left = 0.05 x + 0.002 x^3 + 0.01 +- h/2, toe_right = -0.03 x - 0.002 x^3,
 * camber_left = 0.1 x + 0.001 x^3, camber_right = -0.2 x - 0.001 x^3, x from 0 to 3.05, to
 * -3.05, to 0 by 0.05 (both strokes cover +-3 deg: the grid ends there). By hand (docs/kc-data.md signs, as in test_signs_roll): roll steer left =
 * toe_left, right = -toe_right, axle 0.04 x + 0.002 x^3; ground camber left = x -
 * camber_left, right = x + camber_right, axle 0.85 x - 0.001 x^3. The offset and the
 * hysteresis drop out (odd part, strokes averaged); the grid 0, 0.3, ..., 3 deg holds
 * samples, so linear interpolation is exact. */
static void test_table_from_file(void)
{
    char dir[] = "/tmp/kcs-kctable-XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char csv[64], yaml[64];
    snprintf(csv, sizeof csv, "%s/roll.csv", dir);
    snprintf(yaml, sizeof yaml, "%s/d.yaml", dir);
    FILE *f = fopen(csv, "w");
    CHECK(f != NULL);
    if (!f)
        return;
    fprintf(f, "# test: roll\nbody_roll_deg,toe_left_deg,toe_right_deg,camber_left_deg,camber_right_deg\n");
    int k[4] = {0, 61, -61, 0};
    for (int seg = 0; seg < 3; seg++) {
        int step = k[seg + 1] > k[seg] ? 1 : -1;
        for (int i = k[seg] + (seg ? step : 0); i != k[seg + 1] + step; i += step) {
            double x = i / 20.0, x3 = x * x * x, h = step > 0 ? 0.005 : -0.005;
            fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g\n", x, 0.05 * x + 0.002 * x3 + 0.01 + h,
                    -0.03 * x - 0.002 * x3, 0.1 * x + 0.001 * x3, -0.2 * x - 0.001 * x3);
        }
    }
    fclose(f);
    f = fopen(yaml, "w");
    CHECK(f != NULL);
    if (!f)
        return;
    fprintf(f, "vehicle: {mass: 1600 kg, yaw_inertia: 2650 kg*m^2, cg_to_front_axle: 1.05 m, "
               "wheelbase: 2.775 m}\nroll: {gradient: 3.6 deg/g}\n"
               "front:\n  axle_cornering_stiffness: 150 kN/rad\n"
               "  tyre: {pneumatic_trail: 28 mm, camber_stiffness: 50 N/deg}\n"
               "  roll_steer: {from: roll.csv, test: roll, channel: toe, as: table}\n"
               "  roll_camber: {from: roll.csv, channel: camber, as: table}\n"
               "rear:\n  axle_cornering_stiffness: 100 kN/rad\n"
               "  tyre: {pneumatic_trail: 25 mm, camber_stiffness: 40 N/deg}\n");
    fclose(f);
    kcs_diag_list diags;
    kcs_diag_init(&diags);
    kcs_design *d = NULL;
    int rc = kcs_design_load_file(&d, yaml, &diags);
    for (size_t i = 0; i < diags.count; i++)
        kcst_note("%s", diags.items[i].message);
    kcs_diag_dispose(&diags);
    CHECK(rc == KCS_OK && d);
    if (d) {
        const kcs_curve *st = &kcs_design_vehicle(d)->front.roll_steer_table;
        const kcs_curve *cb = &kcs_design_vehicle(d)->front.roll_camber_table;
        CHECK(st->n == 11 && cb->n == 11);
        for (size_t i = 0; i < st->n && i < 11; i++) {
            double x = 0.3 * (double)i;
            CHECK_REL(st->x[i] + 1e-300, x * DEG + 1e-300, 1e-12);
            CHECK_ABS(st->y[i], (0.04 * x + 0.002 * x * x * x) * DEG, 1e-14);
            CHECK_ABS(cb->y[i], (0.85 * x - 0.001 * x * x * x) * DEG, 1e-14);
        }
        kcs_design_free(d);
    }
    remove(csv);
    remove(yaml);
    rmdir(dir);
}

int main(void)
{
    static const kcst_case cases[] = {
        {"rig to kcsteer signs: roll, left and right wheels", test_signs_roll},
        {"rig to kcsteer signs: lateral force, parallel and opposed", test_signs_lateral},
        {"rig to kcsteer signs: aligning torque, parallel and opposed", test_signs_aligning},
        {"kcsteer to rig is the inverse", test_round_trip},
        {"noiseless file: the hand gradients to 1e-12", test_fit_noiseless},
        {"cubic nonlinearity and hysteresis: least-squares closed form", test_fit_nonlinear_hysteresis},
        {"as: table: the up/down-averaged odd curve on the grid, by hand", test_table_from_file},
        {NULL, NULL},
    };
    return kcst_run(cases);
}
