/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the side-by-side comparison (src/study/compare.c).
 *
 * A design against itself differs by exactly zero in every row. Against a copy with one
 * K&C gradient changed, the expected change is derived here: the roll-steer row is
 * eps_f Kp (Kp the roll gradient, rad per m/s^2), so raising front roll steer by d_eps
 * moves front.roll_steer, Df and K by d_eps Kp and no other budget row; the
 * characteristic speed becomes sqrt(L / K') with K' in rad/(m/s^2).
 */
#include <math.h>
#include <string.h>

#include <kcsteer/kcsteer.h>

#include "hand_roll.h"
#include "kcstest.h"

#define G 9.80665
#define PI 3.14159265358979323846
#define DEG_PER_G_SI (G * 180.0 / PI)

static const kcs_compare_row *row(const kcs_compare_result *r, const char *name)
{
    for (size_t i = 0; i < r->n_rows; i++)
        if (strcmp(r->rows[i].name, name) == 0)
            return &r->rows[i];
    return NULL;
}

static void test_self_is_zero(void)
{
    LOAD_OR_RETURN(d, one, "designs/sedan-nonlinear.yaml");
    const kcs_vehicle *v[3] = {one, one, one};
    kcs_compare_result r;
    kcs_error e;
    CHECK_OK(kcs_compare_compute(&r, v, 3, NULL, &e), &e);
    CHECK(r.n_vehicles == 3);
    CHECK(r.n_rows == 2 * (size_t)KCS_ROW_COUNT + 3 + kcs_metric_count());
    for (size_t i = 0; i < r.n_rows; i++)
        for (size_t k = 0; k < 3; k++) {
            const kcs_compare_row *w = &r.rows[i];
            if (isfinite(w->values[0]))
                CHECK(w->diffs[k] == 0.0 && w->values[k] == w->values[0]);
            else
                CHECK(isnan(w->diffs[k]) && isnan(w->values[k]));
        }
    CHECK_STR(r.rows[0].name, "front.tyre");
    CHECK_STR(r.rows[KCS_ROW_COUNT].name, "rear.tyre");
    CHECK_STR(r.rows[2 * KCS_ROW_COUNT + 2].name, "K");
    CHECK_STR(r.rows[2 * KCS_ROW_COUNT + 3].name, kcs_metric_at(0)->name);
    CHECK(isnan(row(&r, "critical_speed_mps")->values[0]));
    kcs_compare_result_dispose(&r);
    kcs_design_free(d);
}

static void test_one_change(void)
{
    LOAD_OR_RETURN(d, a, "designs/sedan.yaml");
    kcs_vehicle b = *a;
    const double d_eps = 0.01; /* 4 % -> 5 % */
    b.front.roll_steer += d_eps;
    const double L = a->a_m + a->b_m;
    const double dk = d_eps * hand_roll_gradient(a) * DEG_PER_G_SI; /* Kp by hand */
    const kcs_vehicle *v[2] = {a, &b};
    kcs_compare_result r;
    kcs_error e;
    CHECK_OK(kcs_compare_compute(&r, v, 2, NULL, &e), &e);
    for (size_t i = 0; i < 2 * (size_t)KCS_ROW_COUNT; i++) {
        const kcs_compare_row *w = &r.rows[i];
        if (strcmp(w->name, "front.roll_steer") == 0)
            CHECK_REL(w->diffs[1], dk, 1e-9);
        else
            CHECK(w->diffs[1] == 0.0);
    }
    CHECK_REL(row(&r, "Df")->diffs[1], dk, 1e-9);
    CHECK_REL(row(&r, "K")->diffs[1], dk, 1e-9);
    CHECK_REL(row(&r, "K_deg_per_g")->diffs[1], dk, 1e-9);
    CHECK(row(&r, "Dr")->diffs[1] == 0.0);
    const double k_b = row(&r, "K")->values[1] / DEG_PER_G_SI; /* rad/(m/s^2) */
    CHECK_REL(row(&r, "characteristic_speed_mps")->values[1], sqrt(L / k_b), 1e-12);
    CHECK(row(&r, "characteristic_speed_mps")->diffs[1] < 0.0);
    CHECK_STR(row(&r, "characteristic_speed_mps")->unit, "m/s");
    CHECK(row(&r, "front.roll_steer")->kind == KCS_COMPARE_FRONT_ROW);
    kcs_compare_result_dispose(&r);
    kcs_design_free(d);
}

static void test_missing_metrics_are_nan(void)
{
    kcs_design *s = kcst_load_design("designs/sedan.yaml"), *bk = kcst_load_design("designs/buick-1949.yaml");
    CHECK(s && bk);
    if (!s || !bk)
        return;
    const kcs_vehicle *v[2] = {kcs_design_vehicle(s), kcs_design_vehicle(bk)};
    kcs_compare_result r;
    kcs_error e;
    CHECK_OK(kcs_compare_compute(&r, v, 2, NULL, &e), &e);
    const kcs_compare_row *oc = row(&r, "torque_gradient_0g_Nm_per_g");
    CHECK(oc && isfinite(oc->values[0]) && isnan(oc->values[1]) && isnan(oc->diffs[1]));
    CHECK(row(&r, "K")->values[1] > 0.0);
    kcs_compare_result_dispose(&r);
    kcs_design_free(s);
    kcs_design_free(bk);
}

static void test_errors(void)
{
    LOAD_OR_RETURN(d, a, "designs/sedan.yaml");
    kcs_vehicle b = *a;
    b.cg_height_m *= 1.2;
    const kcs_vehicle *v[2] = {a, &b};
    kcs_compare_result r;
    kcs_error e;
    CHECK_STATUS(kcs_compare_compute(&r, v, 1, NULL, &e), KCS_EINVAL, &e);
    CHECK(r.rows == NULL && r.n_rows == 0);
    kcs_compare_options opt = KCS_COMPARE_OPTIONS_INIT;
    opt.ay_mps2 = 1.1 * G; /* the higher CG lifts an inner wheel of vehicle 2 */
    CHECK_STATUS(kcs_compare_compute(&r, v, 2, &opt, &e), KCS_EINFEASIBLE, &e);
    CHECK(strstr(e.note, "vehicle 2") != NULL);
    CHECK(r.rows == NULL);
    opt.ay_mps2 = -1.0;
    CHECK_STATUS(kcs_compare_compute(&r, v, 2, &opt, &e), KCS_EINVAL, &e);
    opt = (kcs_compare_options)KCS_COMPARE_OPTIONS_INIT;
    opt.version = 0;
    CHECK_STATUS(kcs_compare_compute(&r, v, 2, &opt, &e), KCS_EINVAL, &e);
    kcs_compare_result_dispose(&r);
    kcs_compare_result_dispose(NULL);
    kcs_design_free(d);
}

static const kcst_case cases[] = {
    {"a design against itself differs by zero in every row", test_self_is_zero},
    {"one changed gradient moves exactly the expected rows by the hand amount", test_one_change},
    {"metrics that do not exist are NaN, and their differences", test_missing_metrics_are_nan},
    {"errors: one vehicle, a failing budget names the vehicle, bad options", test_errors},
    {NULL, NULL},
};

int main(void)
{
    return kcst_run(cases);
}
