/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of parameter sensitivities (src/study/sensitivity.c) and of the shared metric
 * evaluation behind them (kcs_metric__eval_set in src/study/metrics.c).
 *
 * Expected values come from outside the module: finite differences of the calculator
 * taken here (kcs_vehicle_field_set on a copy, then kcs_budget_compute or
 * kcs_metric_eval, with a step ten times smaller than the module's), and closed forms
 * derived in the comments from the vehicle's own numbers:
 *  - the roll-steer row of the budget is eps_f Kp, so dK/d(front.roll_steer) = Kp, the
 *    roll gradient, with Kp = m h1 / (Kphi_f + Kphi_r - m g h1) worked out here;
 *  - a seed-style design has K = m_f/Cf - m_r/Cr (m_f = m b/L), so dK/dCf = -m_f/Cf^2
 *    and the elasticity of K with respect to the mass is exactly 1.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/kcsteer.h>

#include "hand_roll.h"
#include "kcstest.h"
#include "metrics_priv.h"

#define G 9.80665
#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define DEG_PER_G_SI (G / DEG) /* rad/(m/s^2) -> deg/g */

static const kcs_metric *metric(const char *name)
{
    const kcs_metric *m = NULL;
    kcs_metric_lookup(&m, name, NULL);
    return m;
}

/* Sensitivities of @p v (or @p spec) for the metrics named in @p names, at @p ay_g with a
 * design swing of @p swing; checks that the run succeeds. */
static void compute(kcs_sensitivity_result *r, const kcs_vehicle *v, const kcs_spec *spec,
                    const char *const *names, size_t n, double ay_g, double swing)
{
    const kcs_metric *list[8];
    for (size_t i = 0; i < n && i < 8; i++)
        list[i] = metric(names[i]);
    kcs_sensitivity_options opt = KCS_SENSITIVITY_OPTIONS_INIT;
    opt.metrics = list;
    opt.n_metrics = n;
    opt.ay_mps2 = ay_g * G;
    opt.swing_fraction = swing;
    kcs_error e;
    CHECK_OK(kcs_sensitivity_compute(r, v, spec, &opt, &e), &e);
}

/* Row of parameter @p path in @p r, or SIZE_MAX. */
static size_t row_of(const kcs_sensitivity_result *r, const char *path)
{
    for (size_t i = 0; i < r->n_params; i++)
        if (strcmp(r->params[i].field.path, path) == 0)
            return i;
    return (size_t)-1;
}

static int listed(const char *const *list, size_t n, const char *path)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(list[i], path) == 0)
            return 1;
    return 0;
}

/* K in deg/g of @p v with field @p path set to @p x (SI), by the budget directly. */
static double k_with(const kcs_vehicle *v, const char *path, double x)
{
    kcs_vehicle w = *v;
    kcs_field_ref f;
    kcs_vehicle_field_lookup(&f, path, NULL);
    kcs_vehicle_field_set(&w, &f, x);
    kcs_budget b;
    if (kcs_budget_compute(&b, &w, 0.0, NULL) != KCS_OK)
        return NAN;
    return b.k_rad_per_mps2 * DEG_PER_G_SI;
}

/* Metric @p m of @p v with field @p path set to @p x, by kcs_metric_eval directly. */
static double metric_with(const kcs_vehicle *v, const kcs_metric *m, const char *path, double x)
{
    kcs_vehicle w = *v;
    kcs_field_ref f;
    kcs_vehicle_field_lookup(&f, path, NULL);
    kcs_vehicle_field_set(&w, &f, x);
    double out;
    if (kcs_metric_eval(&out, m, &w, NULL, NULL) != KCS_OK)
        return NAN;
    return out;
}

static void test_eval_set_matches_eval(void)
{
    static const char *const designs[] = {"designs/sedan.yaml", "designs/sedan-nonlinear.yaml",
                                          "designs/buick-1949.yaml", "designs/ferrari-monza.yaml",
                                          "designs/arbitrary-oversteer.yaml"};
    const size_t n = kcs_metric_count();
    const kcs_metric *ms[64];
    double got[64];
    CHECK(n <= 64);
    for (size_t i = 0; i < n; i++)
        ms[i] = kcs_metric_at(i);
    const kcs_metric_args args = {0.2 * G, 20.0, 0.0, 0.0};
    for (size_t k = 0; k < sizeof designs / sizeof designs[0]; k++) {
        kcs_design *d = kcst_load_design(designs[k]);
        CHECK(d != NULL);
        if (!d)
            continue;
        const kcs_vehicle *v = kcs_design_vehicle(d);
        size_t failed = kcs_metric__eval_set(got, ms, n, v, &args, NULL);
        size_t want_failed = 0;
        for (size_t i = 0; i < n; i++) {
            double want;
            if (kcs_metric_eval(&want, ms[i], v, &args, NULL) != KCS_OK) {
                want_failed++;
                CHECK(isnan(got[i]));
            } else if (isnan(want)) {
                CHECK(isnan(got[i]));
            } else {
                CHECK(got[i] == want);
            }
        }
        CHECK(failed == want_failed);
        kcs_design_free(d);
    }
}

/* Derivatives of K and of an on-centre metric against finite differences taken here. */
static void test_derivatives_match_finite_differences(void)
{
    LOAD_OR_RETURN(d, v, "designs/sedan.yaml");
    static const char *const names[] = {"K_deg_per_g", "torque_gradient_0g_Nm_per_g"};
    const kcs_metric *mt = metric(names[1]);
    kcs_sensitivity_result r;
    compute(&r, v, NULL, names, 2, 0.0, 0.1);
    static const char *const paths[] = {"front.roll_steer", "vehicle.mass",
                                        "front.tyre.cornering_stiffness.c1",
                                        "steering.torsion_bar_stiffness",
                                        "front.tyre.pneumatic_trail", "rear.lateral_force_steer",
                                        "vehicle.cg_height"};
    for (size_t k = 0; k < sizeof paths / sizeof paths[0]; k++) {
        size_t i = row_of(&r, paths[k]);
        CHECK(i != (size_t)-1);
        if (i == (size_t)-1)
            continue;
        kcs_field_ref f;
        kcs_vehicle_field_lookup(&f, paths[k], NULL);
        const double p = kcs_vehicle_field_get(v, &f), h = 1e-4 * fabs(p);
        const double dk = (k_with(v, paths[k], p + h) - k_with(v, paths[k], p - h)) / (2 * h);
        const kcs_sensitivity_entry *ek = kcs_sensitivity_at(&r, i, 0), *et = kcs_sensitivity_at(&r, i, 1);
        kcst_note("%s: dK/dp %.9g (module) %.9g (here)", paths[k], ek->derivative, dk);
        CHECK_REL(ek->derivative, dk, 1e-5);
        CHECK_REL(ek->derivative_per_unit, dk * f.default_scale, 1e-5);
        CHECK_REL(ek->elasticity, dk * p / k_with(v, paths[k], p), 1e-5);
        const double dt = (metric_with(v, mt, paths[k], p + h) -
                           metric_with(v, mt, paths[k], p - h)) / (2 * h);
        if (fabs(dt) > 1e-9 * fabs(et->base / p))
            CHECK_REL(et->derivative, dt, 1e-4);
        else
            CHECK(fabs(et->derivative) <= 1e-6 * fabs(et->base / p));
        /* Swing: M(p (1 + 0.1)) - M(p (1 - 0.1)), evaluated here. */
        const double lo = p - 0.1 * fabs(p), hi = p + 0.1 * fabs(p);
        CHECK_REL(r.params[i].lo, lo, 1e-15);
        CHECK_REL(r.params[i].hi, hi, 1e-15);
        CHECK_REL(ek->swing, k_with(v, paths[k], hi) - k_with(v, paths[k], lo), 1e-12);
        CHECK_REL(et->swing, metric_with(v, mt, paths[k], hi) - metric_with(v, mt, paths[k], lo),
                  1e-9);
    }
    kcs_sensitivity_result_dispose(&r);
    kcs_design_free(d);
}

/* dK/d(front.roll_steer) = +Kp and dK/d(rear.roll_steer) = -Kp (K = Df - Dr, the roll
 * steer row eps_i Kp in each), Kp the roll gradient derived by hand from the roll
 * stiffnesses (hand_roll.h; x 180/pi x g for deg/g).
 * Roll steer is dimensionless (rad/rad = deg/deg), so the derivative in deg/g per unit is
 * Kp in deg/g. */
static void test_roll_steer_closed_form(void)
{
    LOAD_OR_RETURN(d, v, "designs/sedan.yaml");
    const double kp_deg_per_g = hand_roll_gradient(v) * DEG_PER_G_SI;
    kcst_note("hand roll gradient %.6f deg/g", kp_deg_per_g);
    CHECK_REL(kp_deg_per_g, 3.6061, 1e-4); /* the design file's own hand check: 3.61 */
    static const char *const names[] = {"K_deg_per_g", "Df_deg_per_g", "Dr_deg_per_g"};
    kcs_sensitivity_result r;
    compute(&r, v, NULL, names, 3, 0.0, 0.1);
    size_t f = row_of(&r, "front.roll_steer"), rr = row_of(&r, "rear.roll_steer");
    CHECK(f != (size_t)-1 && rr != (size_t)-1);
    if (f != (size_t)-1 && rr != (size_t)-1) {
        CHECK_REL(kcs_sensitivity_at(&r, f, 0)->derivative_per_unit, kp_deg_per_g, 1e-9);
        CHECK_REL(kcs_sensitivity_at(&r, f, 1)->derivative_per_unit, kp_deg_per_g, 1e-9);
        CHECK_ABS(kcs_sensitivity_at(&r, f, 2)->derivative_per_unit, 0.0, 1e-12);
        CHECK_REL(kcs_sensitivity_at(&r, rr, 0)->derivative_per_unit, -kp_deg_per_g, 1e-9);
        CHECK_REL(kcs_sensitivity_at(&r, rr, 2)->derivative_per_unit, kp_deg_per_g, 1e-9);
        /* K is linear in roll steer: the swing over +-10 % is exactly 0.2 eps Kp. */
        CHECK_REL(kcs_sensitivity_at(&r, f, 0)->swing, 0.2 * 0.04 * kp_deg_per_g, 1e-9);
        CHECK(r.params[f].one_sided == 0);
    }
    kcs_sensitivity_result_dispose(&r);
    kcs_design_free(d);
}

/* Seed-style Buick: K = (m b/L)/Cf - (m a/L)/Cr in rad/(m/s^2), so
 *   dK/dCf = -(m b/L)/Cf^2,   dK/dm = K/m (elasticity 1). */
static void test_axle_stiffness_closed_form(void)
{
    LOAD_OR_RETURN(d, v, "designs/buick-1949.yaml");
    const double m = 2045.0, a = 1.488, b = 1.712, cf = 77850.0, cr = 76510.0, L = a + b;
    CHECK_REL(v->front.axle_cornering_stiffness_n_per_rad, cf, 1e-12);
    static const char *const names[] = {"K_deg_per_g"};
    kcs_sensitivity_result r;
    compute(&r, v, NULL, names, 1, 0.0, 0.1);
    size_t i = row_of(&r, "front.axle_cornering_stiffness");
    size_t im = row_of(&r, "vehicle.mass");
    CHECK(i != (size_t)-1 && im != (size_t)-1);
    if (i != (size_t)-1 && im != (size_t)-1) {
        const double want = -(m * b / L) / (cf * cf) * DEG_PER_G_SI; /* deg/g per N/rad */
        /* Central differences of 1/Cf with h = 1e-3 Cf are off by (h/Cf)^2 = 1e-6
         * relative (Taylor: f'''h^2/6 over f', f = 1/C): allow 2e-6. */
        CHECK_REL(kcs_sensitivity_at(&r, i, 0)->derivative, want, 2e-6);
        CHECK_REL(kcs_sensitivity_at(&r, i, 0)->base, (m * b / L / cf - m * a / L / cr) * DEG_PER_G_SI,
                  1e-12);
        CHECK_REL(kcs_sensitivity_at(&r, im, 0)->elasticity, 1.0, 1e-9);
        /* Swing over Cf (1 -+ 0.1): m_f/Cf at both ends, by hand. */
        const double swing = (m * b / L) * (1.0 / (1.1 * cf) - 1.0 / (0.9 * cf)) * DEG_PER_G_SI;
        CHECK_REL(kcs_sensitivity_at(&r, i, 0)->swing, swing, 1e-12);
    }
    /* The seed design has zero K&C gradients: they get a derivative, no swing. */
    size_t z = row_of(&r, "front.lateral_force_steer");
    CHECK(z != (size_t)-1);
    if (z != (size_t)-1) {
        CHECK(r.params[z].range == KCS_SENSITIVITY_RANGE_NONE);
        CHECK(isnan(kcs_sensitivity_at(&r, z, 0)->swing));
        CHECK(isnan(kcs_sensitivity_at(&r, z, 0)->elasticity));
        CHECK(kcs_sensitivity_at(&r, z, 0)->derivative > 0.0);
    }
    kcs_sensitivity_result_dispose(&r);
    kcs_design_free(d);
}

static void test_inert_unset_and_order(void)
{
    LOAD_OR_RETURN(d, v, "designs/sedan.yaml");
    kcs_sensitivity_result r;
    kcs_error e;
    CHECK_OK(kcs_sensitivity_compute(&r, v, NULL, NULL, &e), &e);
    /* Default metrics: 5 budget metrics and the on-centre ones. */
    CHECK(r.n_metrics == kcs_sensitivity_default_metrics(NULL, 0));
    CHECK_STR(r.metrics[0]->name, "K_deg_per_g");
    CHECK_STR(r.metrics[4]->name, "critical_speed_mps");
    for (size_t j = 5; j < r.n_metrics; j++)
        CHECK(strncmp(r.metrics[j]->description, "on-centre", 9) == 0);
    /* Yaw inertia enters no steady-state metric; the sedan uses c1/c2 tyres, so the axle
     * stiffness is a "not given" 0; roll.gradient < 0 means derive. */
    CHECK(listed(r.inert, r.n_inert, "vehicle.yaw_inertia"));
    CHECK(row_of(&r, "vehicle.yaw_inertia") == (size_t)-1);
    CHECK(listed(r.unset, r.n_unset, "front.axle_cornering_stiffness"));
    CHECK(listed(r.unset, r.n_unset, "roll.gradient"));
    CHECK(row_of(&r, "front.roll_steer") != (size_t)-1);
    CHECK(r.n_failed == 0);
    /* Critical speed does not exist for this understeering car: NaN throughout. */
    CHECK(isnan(r.base[4]));
    size_t *idx = malloc(r.n_params * sizeof *idx);
    CHECK_OK(kcs_sensitivity_order(idx, &r, 0), NULL);
    for (size_t k = 1; k < r.n_params; k++) {
        double a = fabs(kcs_sensitivity_at(&r, idx[k - 1], 0)->swing);
        double b = fabs(kcs_sensitivity_at(&r, idx[k], 0)->swing);
        CHECK(isnan(b) || a >= b);
        if (isnan(a))
            CHECK(isnan(b));
    }
    CHECK_STR(r.params[idx[0]].field.path, "front.tyre.cornering_stiffness.c1");
    CHECK_STATUS(kcs_sensitivity_order(idx, &r, r.n_metrics), KCS_EINVAL, NULL);
    free(idx);
    kcs_sensitivity_result_dispose(&r);
    kcs_design_free(d);
}

/* With a spec: its free parameters only, over their bounds. */
static void test_spec_ranges(void)
{
    kcs_spec *s = kcst_load_spec("specs/sedan-tolerance.yaml");
    CHECK(s != NULL);
    if (!s)
        return;
    static const char *const names[] = {"K_deg_per_g"};
    kcs_sensitivity_result r;
    compute(&r, NULL, s, names, 1, 0.0, 0.1);
    CHECK(r.n_params + r.n_inert == s->n_free);
    CHECK(r.n_params == s->n_free);
    const kcs_vehicle *v = kcs_design_vehicle(s->base);
    for (size_t i = 0; i < r.n_params && i < s->n_free; i++) {
        CHECK_STR(r.params[i].field.path, s->free[i].path);
        CHECK(r.params[i].range == KCS_SENSITIVITY_RANGE_SPEC);
        CHECK(r.params[i].lo == s->free[i].lower && r.params[i].hi == s->free[i].upper);
        const double want = k_with(v, s->free[i].path, s->free[i].upper) -
                            k_with(v, s->free[i].path, s->free[i].lower);
        CHECK_REL(kcs_sensitivity_at(&r, i, 0)->swing, want, 1e-12);
    }
    kcs_sensitivity_result_dispose(&r);
    kcs_spec_free(s);
}

/* A perturbed design out of the model's domain is NaN, not the end of the run: at 1.1 g
 * a 20 % higher CG lifts an inner wheel (the budget's KCS_ERANGE). */
static void test_failed_evaluation_is_nan(void)
{
    LOAD_OR_RETURN(d, v, "designs/sedan.yaml");
    kcs_field_ref f;
    kcs_vehicle_field_lookup(&f, "vehicle.cg_height", NULL);
    kcs_vehicle w = *v;
    kcs_vehicle_field_set(&w, &f, 1.2 * kcs_vehicle_field_get(v, &f));
    kcs_budget b;
    /* No result at that ay (the design itself analyses at 0 g): KCS_EINFEASIBLE. */
    CHECK_STATUS(kcs_budget_compute(&b, &w, 1.1 * G, NULL), KCS_EINFEASIBLE, NULL);
    static const char *const names[] = {"K_deg_per_g"};
    kcs_sensitivity_result r;
    compute(&r, v, NULL, names, 1, 1.1, 0.2);
    size_t i = row_of(&r, "vehicle.cg_height");
    CHECK(i != (size_t)-1);
    CHECK(r.n_failed >= 1);
    if (i != (size_t)-1) {
        CHECK(isnan(kcs_sensitivity_at(&r, i, 0)->at_hi));
        CHECK(isnan(kcs_sensitivity_at(&r, i, 0)->swing));
        CHECK(isfinite(kcs_sensitivity_at(&r, i, 0)->at_lo));
        CHECK(isfinite(kcs_sensitivity_at(&r, i, 0)->derivative));
    }
    kcs_sensitivity_result_dispose(&r);
    kcs_design_free(d);
}

static void test_bad_arguments(void)
{
    LOAD_OR_RETURN(d, v, "designs/sedan.yaml");
    kcs_sensitivity_result r;
    kcs_error e;
    kcs_sensitivity_options opt = KCS_SENSITIVITY_OPTIONS_INIT;
    opt.version = 99;
    CHECK_STATUS(kcs_sensitivity_compute(&r, v, NULL, &opt, &e), KCS_EINVAL, &e);
    CHECK(r.n_params == 0 && r.entries == NULL);
    opt = (kcs_sensitivity_options)KCS_SENSITIVITY_OPTIONS_INIT;
    opt.swing_fraction = 0.0;
    CHECK_STATUS(kcs_sensitivity_compute(&r, v, NULL, &opt, &e), KCS_EINVAL, &e);
    opt = (kcs_sensitivity_options)KCS_SENSITIVITY_OPTIONS_INIT;
    kcs_metric fake = {"fake", "", 0, "not registered"};
    const kcs_metric *list[] = {&fake};
    opt.metrics = list;
    opt.n_metrics = 1;
    CHECK_STATUS(kcs_sensitivity_compute(&r, v, NULL, &opt, &e), KCS_EINVAL, &e);
    CHECK_STATUS(kcs_sensitivity_compute(&r, NULL, NULL, NULL, &e), KCS_EINVAL, &e);
    kcs_sensitivity_result_dispose(&r);
    kcs_sensitivity_result_dispose(NULL);
    kcs_design_free(d);
}

static const kcst_case cases[] = {
    {"eval_set matches kcs_metric_eval on every bundled design", test_eval_set_matches_eval},
    {"derivatives and swings agree with finite differences of the calculator",
     test_derivatives_match_finite_differences},
    {"dK/d(roll steer) is the hand-derived roll gradient", test_roll_steer_closed_form},
    {"dK/dCf = -m_f/Cf^2 and mass elasticity 1 on the Buick", test_axle_stiffness_closed_form},
    {"inert and not-set fields, default metrics, tornado order", test_inert_unset_and_order},
    {"a spec's free parameters over their bounds", test_spec_ranges},
    {"a failed evaluation is NaN and the run goes on", test_failed_evaluation_is_nan},
    {"bad arguments", test_bad_arguments},
    {NULL, NULL},
};

int main(void)
{
    return kcst_run(cases);
}
