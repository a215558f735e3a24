/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the on-centre metrics (src/steady/oncentre.c).
 *
 * Expected values come from hand calculations written here (closed-form steering
 * sensitivity, torque through the ratio, friction referred through the rack) or from an
 * independent method: the weave's loops of a linear design are predicted from the 2-DOF
 * transfer functions of kcs_bicycle_frequency_response() (closed form, PHYSICS.md 3.5)
 * with the budget's effective stiffnesses, while the module integrates the equations of
 * motion with the steering compliance solved dynamically. For a sinusoid through a linear
 * system, x = X sin(th), y = Y sin(th + psi) with H = y/x = |H| e^{j psi}: the mean of
 * the two branches at x = c is Re(H) c and the y width at x = 0 is 2 X |Im H|. Those two
 * identities give every frictionless weave metric of a linear design.
 */
#include <complex.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include <kcsteer/kcsteer.h>

#include "kcstest.h"

#define G 9.80665
#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
/* I is a float complex; a double one keeps -Wdouble-promotion quiet. */
#define J ((double complex)I)

/* A linear design: axle stiffnesses, no K&C, manual steering, zero pneumatic trails
 * (then the tyre force is the 2-DOF axle force, so the folded 2-DOF is exact). */
static kcs_vehicle linear_vehicle(void)
{
    kcs_vehicle v = kcst_chassis(1587.3, 2611.9, 1.0731, 1.6842, 0.5437);
    v.roll.gradient_rad_per_mps2 = 0.0;
    v.roll.stiffness_distribution_front = 0.5;
    v.front.stiffness_model = KCS_STIFFNESS_AXLE;
    v.front.axle_cornering_stiffness_n_per_rad = 2113.7 / DEG;
    v.rear.stiffness_model = KCS_STIFFNESS_AXLE;
    v.rear.axle_cornering_stiffness_n_per_rad = 1598.3 / DEG;
    v.steering.ratio = 15.37;
    v.steering.caster_trail_m = 0.0213;
    return v;
}

/* The linear design with a compliant manual steering: torsion bar, column, gear. */
static kcs_vehicle compliant_vehicle(void)
{
    kcs_vehicle v = linear_vehicle();
    v.steering.torsion_bar_stiffness_nm_per_rad = 1.513 / DEG;
    v.steering.column_stiffness_nm_per_rad = 7.37 / DEG;
    v.steering.gear_stiffness_nm_per_rad = 11.9 / DEG;
    v.steering.rack_gain_m_per_rad = 0.0487 / (2.0 * PI);
    return v;
}

/* An assisted design (as test_budget.c's) with load-insensitive tyres, so that the
 * 2-DOF vehicle is linear and all nonlinearity is the valve curve. */
static kcs_vehicle assisted_vehicle(void)
{
    kcs_vehicle v = linear_vehicle();
    v.front.pneumatic_trail_m = 0.0271;
    v.rear.pneumatic_trail_m = 0.0243;
    v.front.lateral_force_steer_rad_per_n = 0.0337 * DEG / 1000.0;
    v.front.aligning_torque_steer_rad_per_nm = 0.2683 * DEG / 100.0;
    v.rear.lateral_force_steer_rad_per_n = -0.0231 * DEG / 1000.0;
    kcs_steering *s = &v.steering;
    s->torsion_bar_stiffness_nm_per_rad = 1.513 / DEG;
    s->rack_gain_m_per_rad = 0.0487 / (2.0 * PI);
    s->rack_piston_area_m2 = 797e-6;
    kcst_sedan_valve(&s->valve_curve);
    kcs_curve_prepare_odd(&s->valve_curve); /* as the loader prepares a valve curve */
    return v;
}

/* The scalars of @p r. */
static const kcs_oncentre_summary *summ(const kcs_oncentre_result *r)
{
    return kcs_oncentre_result_summary(r);
}

static kcs_oncentre_result *run(const kcs_vehicle *v, const kcs_oncentre_opts *o)
{
    kcs_oncentre_result *r = kcs_oncentre_result_new();
    kcs_error e;
    CHECK(r != NULL);
    if (r)
        CHECK_OK(kcs_oncentre_compute(r, v, o, &e), &e);
    return r;
}

/* Closed form: SS = 100 (pi/180) U^2 / (g N (L + K1 U^2)), K1 = m (b Cr - a Cf)/(L Cf Cr). */
static void test_closed_form(void)
{
    const kcs_vehicle v = linear_vehicle();
    const double U = 100.0 / 3.6, m = 1587.3, a = 1.0731, b = 1.6842, L = a + b, N = 15.37;
    const double cf = 2113.7 / DEG, cr = 1598.3 / DEG;
    const double k1 = m * (b * cr - a * cf) / (L * cf * cr);
    const double ss = 100.0 * DEG * U * U / (G * N * (L + k1 * U * U)); /* g/100 deg */
    kcs_oncentre_metrics q;
    kcs_error e;
    CHECK_OK(kcs_oncentre_quasi_static(&q, &v, NULL, &e), &e);
    const double to_ss = 100.0 / (G / DEG); /* (m/s^2)/rad -> g/100 deg */
    CHECK_REL(q.sensitivity_0g_mps2_per_rad * to_ss, ss, 1e-12);
    CHECK_REL(q.sensitivity_01g_mps2_per_rad * to_ss, ss, 1e-12);
    CHECK_REL(q.min_sensitivity_mps2_per_rad * to_ss, ss, 1e-12);
    /* Yaw gain (r/delta)/N = U/(L + K1 U^2)/N. */
    CHECK_REL(q.yaw_gain_per_s, U / (L + k1 * U * U) / N, 1e-12);
    /* Manual, rigid: T = Fyf t_c / N with Fyf = m b/L ay (no pneumatic trail). */
    const double tg = m * b / L * 0.0213 / N; /* N*m per m/s^2 */
    CHECK_REL(q.torque_gradient_0g_nm_per_mps2, tg, 1e-12);
    CHECK_REL(q.torque_gradient_01g_nm_per_mps2, tg, 1e-12);
    CHECK_REL(q.torque_01g_nm, tg * 0.1 * G, 1e-12);
    /* dT/dSWA = (dT/day) (day/dSWA). */
    CHECK_REL(q.steering_stiffness_nm_per_rad, tg * ss / to_ss, 1e-12);
    CHECK_ABS(q.torque_at_0g_nm, 0.0, 1e-15);
    CHECK_ABS(q.hysteresis_rad, 0.0, 1e-15);
    CHECK_ABS(q.ay_deadband_mps2, 0.0, 1e-15);
    CHECK_ABS(q.torque_deadband_rad, 0.0, 1e-15);
}

/* With pneumatic trails the axle forces shift: F_f = m (b + p_r)/(L + p_r - p_f) and
 * D_i = F_i/C_i (the tyre row plus the aligning-torque shift). */
static void test_pneumatic_trail(void)
{
    kcs_vehicle v = linear_vehicle();
    v.front.pneumatic_trail_m = 0.0271;
    v.rear.pneumatic_trail_m = 0.0243;
    const double U = 24.7, m = 1587.3, a = 1.0731, b = 1.6842, L = a + b, N = 15.37;
    const double pf = 0.0271, pr = 0.0243, cf = 2113.7 / DEG, cr = 1598.3 / DEG;
    const double ff = m * (b + pr) / (L + pr - pf), fr = m * (a - pf) / (L + pr - pf);
    const double k = ff / cf - fr / cr;
    kcs_oncentre_opts o = {.speed_mps = U};
    kcs_oncentre_metrics q;
    kcs_error e;
    CHECK_OK(kcs_oncentre_quasi_static(&q, &v, &o, &e), &e);
    CHECK_REL(q.sensitivity_01g_mps2_per_rad, 1.0 / (N * (L / (U * U) + k)), 1e-12);
    CHECK_REL(q.torque_gradient_0g_nm_per_mps2, ff * (pf + 0.0213) / N, 1e-12);
}

/* The weave of a linear design against the 2-DOF frequency response. */
typedef struct predicted {
    double amp_swa, peak_ay, lag_s;
    double sens, tg, t0, ay_db, t_db, hyst, stiff, yaw;
} predicted;

static predicted predict(const kcs_vehicle *v, double U, double f, double peak)
{
    kcs_budget b;
    kcs_bicycle bike;
    kcs_error e;
    CHECK_OK(kcs_budget_compute_at(&b, v, 0.0, U, &e), &e);
    kcs_budget_bicycle(&bike, v, &b);
    kcs_freq_point fp;
    kcs_bicycle_frequency_response(&fp, &bike, U, &f, 1);
    const double N = v->steering.ratio, L = v->a_m + v->b_m, w = 2.0 * PI * f;
    const double complex gay = fp.lateral_acceleration_gain_mps2_per_rad *
                               cexp(J * fp.lateral_acceleration_phase_deg * DEG);
    const double complex gr = fp.yaw_rate_gain_per_s * cexp(J * fp.yaw_rate_phase_deg * DEG);
    /* Torque: manual, T = Fyf t_c / N, Fyf = (m b ay + Iz r_dot)/L. */
    const double kt = v->steering.caster_trail_m / N;
    const double complex h =
        kt * (v->mass_kg * v->b_m + v->yaw_inertia_kgm2 * J * w * gr / gay) / L;
    predicted p;
    p.amp_swa = N * (L / (U * U) + b.k_rad_per_mps2) * peak; /* steady SWA at the peak */
    const double complex ay_swa = gay / N, t_swa = h * gay / N;
    const double X = p.amp_swa, Y = cabs(ay_swa) * X;
    p.peak_ay = Y;
    p.lag_s = -carg(gay) / w;
    p.sens = 1.0 / creal(1.0 / ay_swa);   /* levels in ay, mean SWA */
    p.tg = creal(h);                       /* levels in ay, mean T */
    /* Signed widths (oncentre.h): rising minus falling branch, friction sense > 0. */
    p.t0 = Y * cimag(h);                   /* (T at ay rising - at ay falling)/2 */
    p.ay_db = 2.0 * Y * sin(carg(h));      /* ay at T falling - at T rising */
    p.t_db = 2.0 * X * sin(carg(t_swa));   /* SWA at T falling - at T rising: < 0, T lags */
    p.hyst = -2.0 * X * sin(carg(ay_swa)); /* SWA at ay rising - at ay falling */
    p.stiff = creal(t_swa);                /* levels in SWA, mean T */
    p.yaw = creal(gr / N);
    return p;
}

static void check_weave_linear(const kcs_vehicle *v, double U, double f)
{
    const double peak = 0.2 * G;
    kcs_oncentre_opts o = {.speed_mps = U, .frequency_hz = f};
    kcs_oncentre_result *r = run(v, &o);
    if (!r)
        return;
    const predicted p = predict(v, U, f, peak);
    const kcs_oncentre_metrics *w = &summ(r)->weave;
    /* Sampling 360 per cycle with linear interpolation: the chord error at a crossing
     * or at the sampled peak is ~ (2 pi/360)^2/8 = 4e-5 of the amplitude (observed
     * 3e-5 on the peak and the widths, 1e-4 on a slope read across +-0.01 g at 0.1 g,
     * where the samples are sparser in ay); the ODE tolerance (1e-9) is far below. */
    const double tol = 2e-4;
    CHECK_REL(summ(r)->swa_amplitude_rad, p.amp_swa, 1e-12);
    CHECK_REL(summ(r)->weave_peak_ay_mps2, p.peak_ay, tol);
    CHECK_REL(summ(r)->weave_ay_lag_s, p.lag_s, tol);
    CHECK_REL(w->sensitivity_0g_mps2_per_rad, p.sens, tol);
    CHECK_REL(w->sensitivity_01g_mps2_per_rad, p.sens, tol);
    CHECK_REL(w->torque_gradient_0g_nm_per_mps2, p.tg, tol);
    CHECK_REL(w->torque_gradient_01g_nm_per_mps2, p.tg, tol);
    CHECK_REL(w->torque_01g_nm, p.tg * 0.1 * G, tol);
    CHECK_REL(w->torque_at_0g_nm, p.t0, 2.0 * tol);
    CHECK_REL(w->ay_deadband_mps2, p.ay_db, 2.0 * tol);
    CHECK_REL(w->torque_deadband_rad, p.t_db, 2.0 * tol);
    CHECK_REL(w->hysteresis_rad, p.hyst, 2.0 * tol);
    CHECK_REL(w->steering_stiffness_nm_per_rad, p.stiff, tol);
    CHECK_REL(w->yaw_gain_per_s, p.yaw, tol);
    kcst_note("f %.3g Hz: lag %.4f s, hysteresis %.3f deg, SS %.4f vs steady %.4f g/100deg",
              f, summ(r)->weave_ay_lag_s, w->hysteresis_rad / DEG,
              w->sensitivity_0g_mps2_per_rad * DEG / G * 100.0,
              summ(r)->quasi_static.sensitivity_0g_mps2_per_rad * DEG / G * 100.0);
    kcs_oncentre_result_free(r);
}

static void test_weave_rigid(void)
{
    kcs_vehicle v = linear_vehicle();
    check_weave_linear(&v, 100.0 / 3.6, 0.2);
    check_weave_linear(&v, 31.3, 0.47);
}

/* The steering compliance solved dynamically equals the budget's folded stiffness. */
static void test_weave_compliant(void)
{
    kcs_vehicle v = compliant_vehicle();
    check_weave_linear(&v, 100.0 / 3.6, 0.2);
    v.steering.kc_includes_steering_compliance = 1;
    check_weave_linear(&v, 100.0 / 3.6, 0.2);
}

/* Frictionless assisted design: at a slow weave the weave equals the quasi-static
 * metrics; the tolerance is the linear model's own dynamic departure at that frequency
 * (from the frequency response) plus the sampling error. */
static void test_weave_equals_quasi_static(void)
{
    const kcs_vehicle v = assisted_vehicle();
    const double U = 100.0 / 3.6, f = 0.02;
    kcs_oncentre_opts o = {.speed_mps = U, .frequency_hz = f};
    kcs_oncentre_result *r = run(&v, &o);
    if (!r)
        return;
    kcs_budget b;
    kcs_bicycle bike;
    kcs_error e;
    CHECK_OK(kcs_budget_compute_at(&b, &v, 0.0, U, &e), &e);
    kcs_budget_bicycle(&bike, &v, &b);
    kcs_freq_point fp;
    kcs_bicycle_frequency_response(&fp, &bike, U, &f, 1);
    kcs_gains gn;
    kcs_bicycle_gains(&gn, &bike, U);
    const double phi = -fp.lateral_acceleration_phase_deg * DEG;
    const double dyn = fabs(fp.lateral_acceleration_gain_mps2_per_rad /
                            (gn.lateral_acceleration_gain_mps2_per_rad * cos(phi)) - 1.0);
    /* Beyond the linear dynamics: sampling (<= 4e-4 here, halved at 1440 samples per
     * cycle) and the lag smearing the branches of the curved valve characteristic across
     * the +-0.01 g band: 2e-3. The quasi-static 0 g torque gradient is the tangent; on the
     * valve curve's straight centre (curve.h) it is the band slope. */
    const double tol = dyn + 2e-3;
    kcst_note("dynamic part at %.3g Hz: %.2e; phase %.3f deg", f, dyn, phi / DEG);
    const kcs_oncentre_metrics *q = &summ(r)->quasi_static, *w = &summ(r)->weave;
    CHECK(q->torque_gradient_0g_nm_per_mps2 > q->torque_gradient_01g_nm_per_mps2);
    CHECK_REL(w->sensitivity_0g_mps2_per_rad, q->sensitivity_0g_mps2_per_rad, tol);
    CHECK_REL(w->sensitivity_01g_mps2_per_rad, q->sensitivity_01g_mps2_per_rad, tol);
    CHECK_REL(w->min_sensitivity_mps2_per_rad, q->min_sensitivity_mps2_per_rad, tol);
    CHECK_REL(w->torque_gradient_0g_nm_per_mps2, q->torque_gradient_0g_nm_per_mps2, tol);
    CHECK_REL(w->torque_gradient_01g_nm_per_mps2, q->torque_gradient_01g_nm_per_mps2, tol);
    CHECK_REL(w->torque_01g_nm, q->torque_01g_nm, tol);
    CHECK_REL(w->steering_stiffness_nm_per_rad, q->steering_stiffness_nm_per_rad, tol);
    CHECK_REL(w->yaw_gain_per_s, q->yaw_gain_per_s, tol);
    /* The loops collapse: their widths come from the phase lags, which grow with the
     * frequency (about in proportion), so the 0.02 Hz loops are a tenth of 0.2 Hz's. */
    kcs_oncentre_opts o2 = {.speed_mps = U, .frequency_hz = 0.2};
    kcs_oncentre_result *r2 = run(&v, &o2);
    if (r2) {
        const kcs_oncentre_metrics *w2 = &summ(r2)->weave;
        CHECK(fabs(w->hysteresis_rad) < 0.15 * fabs(w2->hysteresis_rad));
        CHECK(fabs(w->torque_at_0g_nm) < 0.15 * fabs(w2->torque_at_0g_nm));
        CHECK(fabs(w->ay_deadband_mps2) < 0.15 * fabs(w2->ay_deadband_mps2));
        CHECK(fabs(w->torque_deadband_rad) < 0.15 * fabs(w2->torque_deadband_rad));
        CHECK(w->hysteresis_rad < 1.05 * 2.0 * summ(r)->swa_amplitude_rad * sin(phi));
        kcs_oncentre_result_free(r2);
    }
    kcs_oncentre_result_free(r);
}

/* Column friction does not move the vehicle: it adds exactly T_col to the half-width. */
static void test_column_friction(void)
{
    kcs_vehicle v = compliant_vehicle();
    const double U = 100.0 / 3.6;
    kcs_oncentre_opts o = {.speed_mps = U};
    kcs_oncentre_result *r0 = run(&v, &o);
    v.steering.column_friction_nm = 0.6173;
    kcs_oncentre_result *r1 = run(&v, &o);
    if (!r0 || !r1)
        goto out;
    CHECK_REL(summ(r1)->quasi_static.torque_at_0g_nm, 0.6173, 1e-12);
    CHECK_ABS(summ(r1)->quasi_static.hysteresis_rad, 0.0, 1e-15);
    /* Frictionless weave: T leads ay (the yaw-acceleration share of the front force),
     * the way friction opens the loop, so friction adds to the half-width. */
    CHECK(summ(r0)->weave.torque_at_0g_nm > 0.0);
    CHECK_ABS(summ(r1)->weave.torque_at_0g_nm, summ(r0)->weave.torque_at_0g_nm + 0.6173, 1e-9);
    CHECK_REL(summ(r1)->weave.hysteresis_rad, summ(r0)->weave.hysteresis_rad, 1e-9);
    CHECK_REL(summ(r1)->weave.sensitivity_0g_mps2_per_rad, summ(r0)->weave.sensitivity_0g_mps2_per_rad,
              1e-9);
    CHECK_REL(summ(r1)->weave.torque_gradient_0g_nm_per_mps2,
              summ(r0)->weave.torque_gradient_0g_nm_per_mps2, 1e-6);
    /* ay deadband: the two branches, T_0 apart, cross zero 2 T_0 / (dT/day) apart. */
    const double tg = summ(r1)->quasi_static.torque_gradient_0g_nm_per_mps2;
    CHECK_REL(summ(r1)->quasi_static.ay_deadband_mps2, 2.0 * 0.6173 / tg, 1e-9);
out:
    kcs_oncentre_result_free(r0);
    kcs_oncentre_result_free(r1);
}

/* Rack friction through a manual compliant steering, by hand. */
static void test_rack_friction(void)
{
    kcs_vehicle v = compliant_vehicle();
    const double U = 100.0 / 3.6, F = 211.3;
    const double N = 15.37, rp = 0.0487 / (2.0 * PI), tc = 0.0213;
    const double m = 1587.3, a = 1.0731, b = 1.6842, L = a + b;
    const double cf = 2113.7 / DEG, cr = 1598.3 / DEG;
    kcs_oncentre_opts o = {.speed_mps = U};
    kcs_oncentre_result *r0 = run(&v, &o);
    v.steering.rack_friction_n = F;
    kcs_oncentre_result *r1 = run(&v, &o);
    if (!r0 || !r1)
        goto out;
    /* At the wheel, manual: F r_p (arm = N r_p, T = F arm / N). */
    CHECK_REL(summ(r1)->rack_friction_torque_nm, F * rp, 1e-12);
    CHECK_REL(summ(r1)->quasi_static.torque_at_0g_nm, F * rp, 1e-12);
    /* Hysteresis: the friction torque twists bar and column, its rack force the gear. */
    const double twist = F * rp * (DEG / 1.513 + DEG / 7.37 + DEG / 11.9);
    CHECK_REL(summ(r1)->quasi_static.hysteresis_rad, 2.0 * twist, 1e-9);
    /* ay deadband: zero torque where F_f ay t_c = -F arm, F_f = m b / L. */
    const double ay0 = F * N * rp / (m * b / L * tc);
    CHECK_REL(summ(r1)->quasi_static.ay_deadband_mps2, 2.0 * ay0, 1e-9);
    /* There the equivalent force and the compliance steer vanish: SWA = N k_rest ay0. */
    const double k_rest = L / (U * U) + m * b / L / cf - m * a / L / cr;
    CHECK_REL(summ(r1)->quasi_static.torque_deadband_rad, 2.0 * N * k_rest * ay0, 1e-9);
    /* The weave adds its dynamic lag. Both effects are lags and add; the friction's
     * square wave excites a transient at each reversal that has decayed by the ay = 0
     * crossing a quarter cycle later (e^{-zeta wn 1.25 s} < 1e-2 here): 2 %. */
    CHECK_REL(summ(r1)->weave.hysteresis_rad, summ(r0)->weave.hysteresis_rad + 2.0 * twist, 0.02);
    CHECK_REL(summ(r1)->weave.torque_at_0g_nm, summ(r0)->weave.torque_at_0g_nm + F * rp, 0.02);
out:
    kcs_oncentre_result_free(r0);
    kcs_oncentre_result_free(r1);
}

/* The loops widen as the friction grows. */
static void test_friction_monotone(void)
{
    kcs_vehicle v = assisted_vehicle();
    double prev[4] = {-1.0, -1.0, -1.0, -1.0};
    const double scale[] = {0.0, 0.5, 1.0, 2.0};
    for (size_t k = 0; k < 4; k++) {
        v.steering.column_friction_nm = 0.41 * scale[k];
        v.steering.rack_friction_n = 143.0 * scale[k];
        kcs_oncentre_result *r = run(&v, NULL);
        if (!r)
            return;
        const double now[4] = {summ(r)->weave.torque_at_0g_nm, summ(r)->weave.ay_deadband_mps2,
                               summ(r)->weave.torque_deadband_rad, summ(r)->weave.hysteresis_rad};
        kcst_note("friction x%.1f: T0 %.4f N*m, ay deadband %.4f g, torque deadband %.3f deg, "
                  "hysteresis %.3f deg", scale[k], now[0], now[1] / G, now[2] / DEG, now[3] / DEG);
        for (size_t i = 0; i < 4; i++)
            CHECK(now[i] > prev[i]);
        memcpy(prev, now, sizeof prev);
        if (k == 2) {
            /* Torque at 0 g: the friction at the wheel plus the frictionless weave's
             * dynamic half-width, within the assist's change over the branches. */
            CHECK(summ(r)->weave.torque_at_0g_nm > 0.41 + summ(r)->rack_friction_torque_nm);
            CHECK(summ(r)->quasi_static.torque_at_0g_nm > 0.41);
        }
        kcs_oncentre_result_free(r);
    }
}

/* Crossings of a square loop are exact under linear interpolation. */
static void test_loop_cross(void)
{
    const double x[] = {0.0, 1.0, 1.0, 0.0}, y[] = {0.0, 0.0, 1.0, 1.0};
    double c[3];
    CHECK(kcs_oncentre_loop_cross(c, 3, x, y, 1, 4, 0.25) == 2);
    CHECK_ABS(c[0], 0.0, 1e-15);
    CHECK_ABS(c[1], 1.0, 1e-15);
    CHECK(kcs_oncentre_loop_cross(c, 3, y, x, 1, 4, 0.75) == 2); /* closes 3 -> 0 */
    CHECK_ABS(c[0], 1.0, 1e-15);
    CHECK_ABS(c[1], 0.0, 1e-15);
    CHECK(kcs_oncentre_loop_cross(c, 3, x, y, 1, 4, 2.0) == 0);
    const double xy[] = {0.0, 5.0, 1.0, 7.0, 0.0, 9.0}; /* x, y interleaved */
    CHECK(kcs_oncentre_loop_cross(c, 3, xy, xy + 1, 2, 3, 0.5) == 2);
    CHECK_ABS(c[0], 6.0, 1e-15);
    CHECK_ABS(c[1], 8.0, 1e-15);
}

/* @p body on a fresh result object, the vehicle @p v (its copy, the body's to change) and an
 * error record, the object freed after; a failed check when the object cannot be allocated. */
static void with_result(kcs_vehicle v, void (*body)(kcs_oncentre_result *r, kcs_vehicle *v, kcs_error *e))
{
    kcs_oncentre_result *r = kcs_oncentre_result_new();
    CHECK(r != NULL);
    if (!r)
        return;
    kcs_error e;
    body(r, &v, &e);
    kcs_oncentre_result_free(r);
}

static void errors(kcs_oncentre_result *r, kcs_vehicle *v, kcs_error *e)
{
    kcs_oncentre_opts o = {.cycles = 1};
    CHECK_STATUS(kcs_oncentre_compute(r, v, &o, e), KCS_EINVAL, e);
    o = (kcs_oncentre_opts){.samples_per_cycle = 10};
    CHECK_STATUS(kcs_oncentre_compute(r, v, &o, e), KCS_EINVAL, e);
    o = (kcs_oncentre_opts){.speed_mps = -3.0};
    CHECK_STATUS(kcs_oncentre_compute(r, v, &o, e), KCS_EINVAL, e);
    v->steering.ratio = 0.0;
    CHECK_STATUS(kcs_oncentre_compute(r, v, NULL, e), KCS_EINVAL, e);
    /* Oversteer beyond the critical speed: no periodic weave. */
    *v = linear_vehicle();
    v->front.axle_cornering_stiffness_n_per_rad = 2113.7 / DEG;
    v->rear.axle_cornering_stiffness_n_per_rad = 1100.0 / DEG;
    o = (kcs_oncentre_opts){.speed_mps = 60.0};
    CHECK_STATUS(kcs_oncentre_compute(r, v, &o, e), KCS_EINVAL, e);
}

static void test_errors(void) { with_result(linear_vehicle(), errors); }

/* The weave's default evaluation budget (oncentre.h), by hand: 20000 + 20 x cycles x
 * samples + 200 x cycles x period x |fastest eigenvalue| of the 2-DOF state matrix. */
static void test_budget_default(void)
{
    kcs_vehicle v = linear_vehicle();
    kcs_oncentre_result *r = run(&v, NULL);
    if (!r)
        return;
    const double U = 100.0 / 3.6, m = 1587.3, iz = 2611.9, a = 1.0731, b = 1.6842;
    const double cf = 2113.7 / DEG, cr = 1598.3 / DEG;
    const double a11 = -(cf + cr) / (m * U), a12 = (b * cr - a * cf) / (m * U) - U;
    const double a21 = (b * cr - a * cf) / (iz * U), a22 = -(a * a * cf + b * b * cr) / (iz * U);
    const double tr = a11 + a22, det = a11 * a22 - a12 * a21, disc = tr * tr - 4.0 * det;
    /* A complex pair has |lambda| = sqrt(det); real roots the larger magnitude. */
    const double lambda = disc < 0.0 ? sqrt(det) : (fabs(tr) + sqrt(disc)) / 2.0;
    const double want = 20000.0 + 20.0 * 3.0 * 360.0 + 200.0 * 3.0 * 5.0 * lambda;
    kcst_note("budget %zu evaluations for %zu used (|lambda| %.4f 1/s)", summ(r)->max_evaluations,
              summ(r)->rhs_evaluations, lambda);
    CHECK_ABS((double)summ(r)->max_evaluations, floor(want), 1.0);
    CHECK(summ(r)->rhs_evaluations < summ(r)->max_evaluations / 4);
    kcs_oncentre_result_free(r);
}

/* The evaluation bound: a weave held to 500 evaluations stops at exactly 500. */
static void step_limit(kcs_oncentre_result *r, kcs_vehicle *v, kcs_error *e)
{
    kcs_oncentre_opts o = {.max_evaluations = 500};
    CHECK_STATUS(kcs_oncentre_compute(r, v, &o, e), KCS_ENOCONVERGE, e);
    CHECK(summ(r)->rhs_evaluations == 500);
    CHECK(strstr(e->message, "weave integration stopped at t = ") == e->message);
    CHECK(strstr(e->message, " s of 15 s: it needs more than 500 evaluations (its dynamics are "
                            "too fast for the weave: check the steering's frictions and "
                            "stiffnesses and the vehicle's inertia)"));
}

static void test_step_limit(void) { with_result(assisted_vehicle(), step_limit); }

/* The compliant design with a 1e20 N rack friction through the weave under @p o: it must
 * stop short (KCS_ENOCONVERGE). */
static void stiff_weave(kcs_oncentre_result *r, kcs_vehicle *v, const kcs_oncentre_opts *o,
                        kcs_error *e)
{
    v->steering.rack_friction_n = 1e20;
    CHECK_STATUS(kcs_oncentre_compute(r, v, o, e), KCS_ENOCONVERGE, e);
}

/* An absurd rack friction makes the weave stiff beyond any step (the friction force
 * swings by 2e20 N within the tanh's smoothing): the step collapses at once and the
 * default least step, 1e-9 of the 5 s period, ends the run instead of hours of work. */
static void min_step(kcs_oncentre_result *r, kcs_vehicle *v, kcs_error *e)
{
    stiff_weave(r, v, NULL, e);
    CHECK(strstr(e->message, "weave integration stopped at t = ") == e->message);
    CHECK(strstr(e->message, " s of 15 s: its step fell below 5e-09 s (the steering makes it "
                             "too stiff to integrate; check its frictions and stiffnesses)"));
    CHECK(summ(r)->rhs_evaluations < summ(r)->max_evaluations);
    kcst_note("%s (%zu evaluations)", e->message, summ(r)->rhs_evaluations);
}

static void test_min_step(void) { with_result(compliant_vehicle(), min_step); }

/* Without a least step the same weave is held by its evaluation budget instead. */
static void huge_friction(kcs_oncentre_result *r, kcs_vehicle *v, kcs_error *e)
{
    const kcs_oncentre_opts o = {.min_step_s = 1e-300};
    stiff_weave(r, v, &o, e);
    CHECK(summ(r)->max_evaluations > 20000 && summ(r)->rhs_evaluations == summ(r)->max_evaluations);
    char want[128];
    snprintf(want, sizeof want, "it needs more than %zu evaluations", summ(r)->max_evaluations);
    CHECK(strstr(e->message, want));
}

static void test_huge_friction(void) { with_result(compliant_vehicle(), huge_friction); }

/* The stop flag abandons the weave at its first evaluation, and only while it is set. */
static void test_stop_flag(void)
{
    kcs_vehicle v = assisted_vehicle();
    kcs_oncentre_result *r = kcs_oncentre_result_new();
    kcs_error e;
    static volatile sig_atomic_t flag;
    if (!r)
        return;
    kcs_stop_flag_set(&flag);
    flag = 1;
    CHECK(kcs_stop_requested() == 1);
    CHECK_STATUS(kcs_oncentre_compute(r, &v, NULL, &e), KCS_EINTR, &e);
    CHECK_STR(e.message, "interrupted");
    CHECK(summ(r)->rhs_evaluations == 0);
    flag = 0;
    CHECK_OK(kcs_oncentre_compute(r, &v, NULL, &e), &e);
    kcs_stop_flag_set(NULL);
    flag = 1;
    CHECK(kcs_stop_requested() == 0);
    kcs_oncentre_result_free(r);
}

/* The weave's frequency and speed ranges (oncentre.h), with the value in the message. */
static void ranges(kcs_oncentre_result *r, kcs_vehicle *v, kcs_error *e)
{
    kcs_oncentre_opts o = {.frequency_hz = 1e-6};
    CHECK_STATUS(kcs_oncentre_compute(r, v, &o, e), KCS_EINVAL, e);
    CHECK_STR(e->message, "weave frequency must be between 0.01 and 10 Hz (got 1e-06)");
    o = (kcs_oncentre_opts){.frequency_hz = 10.5};
    CHECK_STATUS(kcs_oncentre_compute(r, v, &o, e), KCS_EINVAL, e);
    o = (kcs_oncentre_opts){.speed_mps = 0.5};
    CHECK_STATUS(kcs_oncentre_compute(r, v, &o, e), KCS_EINVAL, e);
    CHECK_STR(e->message, "weave speed must be between 1 and 100 m/s (got 0.5)");
    o = (kcs_oncentre_opts){.speed_mps = 0.5};
    kcs_oncentre_metrics q;
    CHECK_OK(kcs_oncentre_quasi_static(&q, v, &o, e), e); /* no integration: no range */
    o = (kcs_oncentre_opts){.frequency_hz = 0.01, .speed_mps = 1.0};
    CHECK_OK(kcs_oncentre_compute(r, v, &o, e), e); /* the range's ends are in it */
}

static void test_ranges(void) { with_result(linear_vehicle(), ranges); }

/* A design whose dynamics are far faster than the weave (found by fuzz_physics: the sedan
 * with a yaw inertia of 0.5 kg m^2 took seconds) stops at the capped evaluation budget,
 * 20000 + 20 x 3 cycles x 360 samples + 3 cycles x 5 s x 10000 1/s = 191600 (oncentre.h), with an error; the
 * quasi-static metrics, which need no integration, still come. */
static void weave_work_bound(kcs_oncentre_result *r, kcs_vehicle *v, kcs_error *e)
{
    v->yaw_inertia_kgm2 = 0.5;
    CHECK_STATUS(kcs_oncentre_compute(r, v, NULL, e), KCS_ENOCONVERGE, e);
    CHECK(summ(r)->max_evaluations == 191600 && summ(r)->rhs_evaluations == 191600);
    CHECK(strstr(e->message, "weave integration stopped at t = ") == e->message);
    CHECK(strstr(e->message, " s of 15 s: it needs more than 191600 evaluations (its dynamics are "
                             "too fast for the weave: check the steering's frictions and "
                             "stiffnesses and the vehicle's inertia)") != NULL);
    kcst_note("%s", e->message);
    kcs_oncentre_metrics q;
    CHECK_OK(kcs_oncentre_quasi_static(&q, v, NULL, e), e);
}

static void test_weave_work_bound(void) { with_result(assisted_vehicle(), weave_work_bound); }

/* A finite but absurd understeer gradient (fuzz_physics: lateral_force_steer 1.7e308 deg/kN)
 * gives a weave amplitude that overflows in degrees: an error, not inf. */
static void amplitude_overflow(kcs_oncentre_result *r, kcs_vehicle *v, kcs_error *e)
{
    v->front.lateral_force_steer_rad_per_n = 3e303;
    CHECK_STATUS(kcs_oncentre_compute(r, v, NULL, e), KCS_ERANGE, e);
    CHECK_STR(e->message, "the weave's steering-wheel amplitude overflows: the understeer gradient is out of range");
}

static void test_amplitude_overflow(void) { with_result(assisted_vehicle(), amplitude_overflow); }

/* A quasi-static part alone gives exactly what the whole computation gives for its metrics
 * (the same operations), and NaN for the rest; column friction makes the friction part
 * non-zero. */
static void test_quasi_static_parts(void)
{
    kcs_vehicle v = compliant_vehicle();
    v.steering.column_friction_nm = 0.6173;
    kcs_oncentre_opts o = {.speed_mps = 100.0 / 3.6};
    kcs_oncentre_metrics all, part;
    kcs_error e;
    CHECK_OK(kcs_oncentre_quasi_static(&all, &v, &o, &e), &e);
    const double *pa = &all.sensitivity_0g_mps2_per_rad, *pp = &part.sensitivity_0g_mps2_per_rad;
    const size_t nm = sizeof all / sizeof(double);
    for (size_t i = 0; i < nm; i++)
        CHECK(isfinite(pa[i]));
    /* Members of each part, in struct order (oncentre.h). */
    static const unsigned member_part[13] = {
        KCS_ONCENTRE_QS_SENSITIVITY, KCS_ONCENTRE_QS_SENSITIVITY,
        KCS_ONCENTRE_QS_MIN_SENSITIVITY, KCS_ONCENTRE_QS_MIN_SENSITIVITY,
        KCS_ONCENTRE_QS_TORQUE, KCS_ONCENTRE_QS_TORQUE, KCS_ONCENTRE_QS_TORQUE,
        KCS_ONCENTRE_QS_TORQUE, KCS_ONCENTRE_QS_SENSITIVITY, KCS_ONCENTRE_QS_FRICTION,
        KCS_ONCENTRE_QS_FRICTION, KCS_ONCENTRE_QS_FRICTION, KCS_ONCENTRE_QS_FRICTION,
    };
    CHECK(nm == 13);
    for (unsigned parts = 1; parts < 16 && nm == 13; parts++) {
        o.quasi_static_parts = parts;
        CHECK_OK(kcs_oncentre_quasi_static(&part, &v, &o, &e), &e);
        for (size_t i = 0; i < nm; i++) {
            /* The torque part needs the 0 g sensitivity, so it comes with it. */
            const int wanted = (member_part[i] & parts) ||
                               (i == 0 && (parts & KCS_ONCENTRE_QS_TORQUE));
            if (wanted)
                CHECK(pp[i] == pa[i]);
            else
                CHECK(isnan(pp[i]));
        }
    }
}

int main(void)
{
    gsl_set_error_handler_off();
    static const kcst_case cases[] = {
        {"closed-form sensitivity, yaw gain, manual torque", test_closed_form},
        {"pneumatic-trail force shift by hand", test_pneumatic_trail},
        {"rigid weave against the frequency response", test_weave_rigid},
        {"compliant weave against the folded 2-DOF", test_weave_compliant},
        {"frictionless weave equals quasi-static", test_weave_equals_quasi_static},
        {"column friction adds T_col", test_column_friction},
        {"rack friction by hand", test_rack_friction},
        {"loops widen with friction", test_friction_monotone},
        {"loop crossings", test_loop_cross},
        {"errors", test_errors},
        {"default evaluation budget by hand", test_budget_default},
        {"evaluation bound", test_step_limit},
        {"huge rack friction: the least step", test_min_step},
        {"huge rack friction: the evaluation budget", test_huge_friction},
        {"stop flag", test_stop_flag},
        {"frequency and speed ranges", test_ranges},
        {"a weave too stiff to integrate stops at the work bound", test_weave_work_bound},
        {"a weave amplitude that overflows is an error", test_amplitude_overflow},
        {"quasi-static parts equal the whole", test_quasi_static_parts},
        {NULL, NULL},
    };
    return kcst_run(cases);
}
