/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the steering system (src/model/steering.c): the rack force balance, manual
 * steering, the assist curve and its relief clamp, speed families, friction, the
 * steering-system understeer against the budget row, the parking effort and the seed 002
 * curve shapes. Expected numbers are worked out here from PHYSICS.md 7 and the Steffen
 * interpolant written out by hand; none is pasted from the program's output.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include <kcsteer/kcsteer.h>

#include "kcstest.h"
#include "steering_priv.h"

#define G 9.80665
#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define MPA 1e6

/* A curve set read through its accessors, under the names the checks below use. */
typedef struct curve_view {
    size_t valve_n, ay_n, parking_n;
    const kcs_valve_sample *valve;
    const kcs_steering_ay *ay;
    const kcs_parking_point *parking;
    double torque_gradient_0g_nm_per_mps2, torque_gradient_01g_nm_per_mps2;
    double parking_peak_torque_nm, parking_plateau_torque_nm, parking_plateau_spread_nm;
} curve_view;

static curve_view view(const kcs_steering_curves *r)
{
    const kcs_steering_curve_summary *s = kcs_steering_curves_summary(r);
    curve_view c = {0};
    c.valve = kcs_steering_curves_valve(r, &c.valve_n);
    c.ay = kcs_steering_curves_ay(r, &c.ay_n);
    c.parking = kcs_steering_curves_parking(r, &c.parking_n);
    c.torque_gradient_0g_nm_per_mps2 = s->torque_gradient_0g_nm_per_mps2;
    c.torque_gradient_01g_nm_per_mps2 = s->torque_gradient_01g_nm_per_mps2;
    c.parking_peak_torque_nm = s->parking_peak_torque_nm;
    c.parking_plateau_torque_nm = s->parking_plateau_torque_nm;
    c.parking_plateau_spread_nm = s->parking_plateau_spread_nm;
    return c;
}

/* The harness sedan without rear camber thrust, rear compliance steer or camber compliance. */
static kcs_vehicle test_vehicle(void)
{
    kcs_vehicle v = kcst_sedan();
    v.front.lateral_force_camber_rad_per_n = v.front.aligning_torque_camber_rad_per_nm = 0.0;
    v.rear.camber_model = KCS_CAMBER_NONE;
    v.rear.camber_stiffness_n_per_rad = 0.0;
    v.rear.lateral_force_steer_rad_per_n = v.rear.lateral_force_camber_rad_per_n = 0.0;
    v.rear.aligning_torque_steer_rad_per_nm = v.rear.aligning_torque_camber_rad_per_nm = 0.0;
    return v;
}

/* Hand quantities of test_vehicle(). */
#define TRAIL (0.0271 + 0.0213)
#define RP (0.0487 / (2.0 * PI))
#define ARM (15.37 * RP)
#define AP 797e-6
#define KTB (1.513 / DEG)
/* F_f = m (b + p_r)/(L + p_r - p_f) and m_f = m b/L (PHYSICS.md 5.7 (a)). */
#define FF_PER_AY (1587.3 * (1.6842 + 0.0243) / (2.7573 + 0.0243 - 0.0271))
#define MF (1587.3 * 1.6842 / 2.7573)

/* The Steffen interpolant of the 0..1 N*m segment written out: end slope = end secant
 * 0.05 MPa/(N*m); knot 1 slope (sign+sign) min(|0.05|, |0.25|, |0.15|/2) = 0.1; the
 * Hermite cubic through (0,0) and (1,0.05) with those slopes is 0.05 (t^3 - t^2 + t). */
static double p_first_segment_pa(double t)
{
    return 0.05 * MPA * (t * t * t - t * t + t);
}

static void test_balance_closes(void)
{
    kcs_vehicle v = test_vehicle();
    kcs_error e;
    int n = 0;
    for (double fyf = -12000.0; fyf <= 12000.0; fyf += 137.0, n++) {
        kcs_steering_point sp;
        CHECK_OK(kcs_steering_solve(&sp, &v, fyf, 25.0, &e), &e);
        /* The pieces: kingpin moment, rack force, then the balance with P(T) evaluated anew. */
        double m = fyf * TRAIL, f = m / ARM;
        CHECK_REL(sp.kingpin_moment_nm, m, 1e-14);
        CHECK_REL(sp.rack_force_n, f, 1e-14);
        double t = sp.torsion_bar_torque_nm;
        double p = kcs_curve_eval_odd(&v.steering.valve_curve, t, NULL);
        CHECK_ABS(t / RP + AP * p, f, 1e-9 * (1.0 + fabs(f)));
        CHECK_ABS(sp.manual_force_n + sp.assist_force_n, f, 1e-9 * (1.0 + fabs(f)));
        CHECK(t * fyf >= 0.0); /* the driver holds against the aligning moment */
    }
    CHECK(n > 150);
    /* In the first segment the cubic is known: T/r_p + A_p P(T) = F at T = 0.6 N*m. */
    double t = 0.6, f = t / RP + AP * p_first_segment_pa(t);
    kcs_steering_point sp;
    CHECK_OK(kcs_steering_solve(&sp, &v, f * ARM / TRAIL, 25.0, &e), &e);
    CHECK_REL(sp.torsion_bar_torque_nm, 0.6, 1e-11);
    CHECK_REL(sp.assist_pressure_pa, 0.05 * MPA * (0.216 - 0.36 + 0.6), 1e-11);
    CHECK_REL(sp.valve_angle_rad, 0.6 / KTB, 1e-11);
}

static void test_manual_closed_form(void)
{
    kcs_vehicle v = test_vehicle();
    v.steering.valve_curve.n = 0;
    v.steering.rack_piston_area_m2 = 0.0;
    kcs_error e;
    kcs_steering_point sp;
    CHECK_OK(kcs_steering_solve(&sp, &v, 3456.7, 25.0, &e), &e);
    CHECK_REL(sp.torsion_bar_torque_nm, 3456.7 * TRAIL / 15.37, 1e-14);
    CHECK_REL(sp.dtorque_dforce_m, TRAIL / 15.37, 1e-14);
    CHECK(sp.assist_force_n == 0.0);
    /* Compliance with the wheel held: T/K_tb through the ratio. */
    CHECK_REL(sp.compliance_steer_rad, 3456.7 * TRAIL / 15.37 / KTB / 15.37, 1e-13);
    /* Without a rack gain the rack force is unknown but the ratio still gives the torque. */
    v.steering.rack_gain_m_per_rad = 0.0;
    CHECK_OK(kcs_steering_solve(&sp, &v, 3456.7, 25.0, &e), &e);
    CHECK(sp.rack_force_n == 0.0);
    CHECK_REL(sp.torsion_bar_torque_nm, 3456.7 * TRAIL / 15.37, 1e-14);
}

static void test_assist_monotone(void)
{
    kcs_vehicle v = test_vehicle();
    double prev = -1.0;
    int ok = 1;
    for (int i = 0; i <= 8000; i++) {
        double t = 8.0 * i / 8000.0, dp;
        double p = kcs_steering_assist_pressure(&v.steering, t, 25.0, &dp);
        ok &= p >= prev && dp >= 0.0;
        if (t > 0.0 && t < 6.0)
            ok &= p > prev; /* strictly rising where the table rises */
        prev = p;
        /* Odd in the torque. */
        ok &= kcs_steering_assist_pressure(&v.steering, -t, 25.0, NULL) == -p;
    }
    CHECK(ok);
    CHECK_REL(kcs_steering_assist_pressure(&v.steering, 4.0, 25.0, NULL), 2.6 * MPA, 1e-15);
    CHECK_REL(kcs_steering_assist_pressure(&v.steering, 7.5, 25.0, NULL), 8.6 * MPA, 1e-15);
    /* The curve set's valve samples rise too, and total = manual + assist. */
    kcs_steering_curves *res = kcs_steering_curves_new();
    curve_view c = {0};
    kcs_error e;
    CHECK_OK(kcs_steering_curves_compute(res, &v, NULL, &e), &e);
    c = view(res);
    CHECK(c.valve_n == 61);
    ok = 1;
    for (size_t i = 1; i < c.valve_n; i++) {
        ok &= c.valve[i].assist_pressure_pa > c.valve[i - 1].assist_pressure_pa;
        ok &= c.valve[i].total_force_n == c.valve[i].assist_force_n + c.valve[i].manual_force_n;
    }
    CHECK(ok);
    CHECK_REL(c.valve[60].torsion_bar_torque_nm, 6.0, 1e-15);
    CHECK_REL(c.valve[60].valve_angle_rad, 6.0 / KTB, 1e-15);
    CHECK_REL(c.valve[60].assist_force_n, AP * 8.6 * MPA, 1e-15);
    CHECK_REL(c.valve[60].manual_force_n, 6.0 / RP, 1e-15);
    kcs_steering_curves_free(res);
}

static void test_torque_gradient_falls(void)
{
    kcs_vehicle v = test_vehicle();
    kcs_error e;
    kcs_steering_ay a0, a1, a3, a5;
    CHECK_OK(kcs_steering_at_ay(&a0, &v, 0.0, 25.0, 0.0, &e), &e);
    CHECK_OK(kcs_steering_at_ay(&a1, &v, 0.1 * G, 25.0, 0.0, &e), &e);
    CHECK_OK(kcs_steering_at_ay(&a3, &v, 0.3 * G, 25.0, 0.0, &e), &e);
    CHECK_OK(kcs_steering_at_ay(&a5, &v, 0.5 * G, 25.0, 0.0, &e), &e);
    /* At 0 g: dT/d(ay) = F_f trail/arm / (1/r_p + A_p P'(0)), P'(0) = 0.05 MPa/(N*m). */
    double g0 = FF_PER_AY * TRAIL / ARM / (1.0 / RP + AP * 0.05 * MPA);
    CHECK_REL(a0.torque_gradient_nm_per_mps2, g0, 1e-13);
    CHECK(a0.torque_gradient_nm_per_mps2 > a1.torque_gradient_nm_per_mps2);
    CHECK(a1.torque_gradient_nm_per_mps2 > a3.torque_gradient_nm_per_mps2);
    CHECK(a3.torque_gradient_nm_per_mps2 > a5.torque_gradient_nm_per_mps2);
    kcst_note("torque gradient 0 / 0.1 / 0.3 g: %.2f %.2f %.2f N*m/g",
              a0.torque_gradient_nm_per_mps2 * G, a1.torque_gradient_nm_per_mps2 * G,
              a3.torque_gradient_nm_per_mps2 * G);
    /* Seed 002 shapes over the sweep: torque and force rise, the gradient and the steering
     * understeer fall from 0.1 g on (the valve gain grows with torque). */
    kcs_steering_curves *res = kcs_steering_curves_new();
    curve_view c = {0};
    CHECK_OK(kcs_steering_curves_compute(res, &v, NULL, &e), &e);
    c = view(res);
    CHECK(c.ay_n == 101);
    CHECK_REL(c.ay[100].ay_mps2, G, 1e-15);
    int ok = 1;
    for (size_t i = 1; i < c.ay_n; i++) {
        const kcs_steering_ay *p = &c.ay[i - 1], *q = &c.ay[i];
        ok &= q->point.torsion_bar_torque_nm > p->point.torsion_bar_torque_nm;
        ok &= q->point.assist_force_n + q->point.manual_force_n > p->point.assist_force_n + p->point.manual_force_n;
        if (i > 10) {
            ok &= q->torque_gradient_nm_per_mps2 < p->torque_gradient_nm_per_mps2;
            ok &= q->understeer_rad_per_mps2 < p->understeer_rad_per_mps2;
        }
    }
    CHECK(ok);
    CHECK_REL(c.torque_gradient_0g_nm_per_mps2, g0, 1e-13);
    CHECK_REL(c.torque_gradient_01g_nm_per_mps2, a1.torque_gradient_nm_per_mps2, 1e-15);
    kcs_steering_curves_free(res);
}

static void test_relief_clamp(void)
{
    kcs_vehicle v = test_vehicle();
    v.steering.relief_pressure_pa = 5.0 * MPA;
    double dp;
    CHECK_REL(kcs_steering_assist_pressure(&v.steering, 5.5, 25.0, &dp), 5.0 * MPA, 1e-15);
    CHECK(dp == 0.0);
    CHECK_REL(kcs_steering_assist_pressure(&v.steering, -5.5, 25.0, NULL), -5.0 * MPA, 1e-15);
    /* Below the relief the curve is untouched. */
    CHECK_REL(kcs_steering_assist_pressure(&v.steering, 4.0, 25.0, NULL), 2.6 * MPA, 1e-15);
    /* Above it the driver carries the rest: T = (F - A_p P_relief) r_p. */
    kcs_error e;
    kcs_steering_point sp;
    double f = 8000.0;
    CHECK_OK(kcs_steering_solve(&sp, &v, f * ARM / TRAIL, 25.0, &e), &e);
    CHECK_REL(sp.torsion_bar_torque_nm, (f - AP * 5.0 * MPA) * RP, 1e-10);
    CHECK_REL(sp.assist_force_n, AP * 5.0 * MPA, 1e-15);
    CHECK_REL(sp.dtorque_dforce_m, TRAIL / ARM * RP, 1e-13);
}

/* Two solves of one balance agree to @p tol relative (absolute below 1e-300). */
static void check_same_point(const kcs_steering_point *a, const kcs_steering_point *b, double tol)
{
    const double x[] = {a->torsion_bar_torque_nm, a->assist_pressure_pa, a->assist_force_n,
                        a->manual_force_n, a->dtorque_dforce_m, a->valve_angle_rad,
                        a->wind_up_rad, a->compliance_steer_rad,
                        a->compliance_per_force_rad_per_n, a->steering_wheel_torque_nm};
    const double y[] = {b->torsion_bar_torque_nm, b->assist_pressure_pa, b->assist_force_n,
                        b->manual_force_n, b->dtorque_dforce_m, b->valve_angle_rad,
                        b->wind_up_rad, b->compliance_steer_rad,
                        b->compliance_per_force_rad_per_n, b->steering_wheel_torque_nm};
    for (size_t k = 0; k < sizeof x / sizeof x[0]; k++)
        CHECK_ABS(x[k], y[k], tol * fabs(y[k]) + 1e-300);
}

/*
 * kcs_steering__solve_direct() (the budget at ax != 0): the closed-form balance on a valve
 * curve of kcs_curve_prepare_odd() gives the point Newton's method gives, to 1e-12, across
 * both signs, every knot interval and beyond the table; with the relief pressure reached
 * or a family between two speeds it falls back to Newton. By hand, in the straight centre
 * of the odd curve (|T| <= 1/3 N*m, slope (3 x 0.05 - 0.1)/2 = 0.025 MPa/(N*m), curve.h):
 * T = F / (1/r_p + A_p 0.025 MPa/(N*m)).
 */
static void test_direct_balance(void)
{
    kcs_vehicle v = test_vehicle();
    kcs_curve_prepare_odd(&v.steering.valve_curve);
    kcs_error e;
    kcs_steering_point a, b;
    int n = 0;
    for (double fyf = -14000.0; fyf <= 14000.0; fyf += 97.0, n++) {
        CHECK_OK(kcs_steering__solve_direct(&a, &v, fyf, 25.0, &e), &e);
        CHECK_OK(kcs_steering_solve(&b, &v, fyf, 25.0, &e), &e);
        check_same_point(&a, &b, 1e-12);
        double p = kcs_curve_eval_odd(&v.steering.valve_curve, a.torsion_bar_torque_nm, NULL);
        CHECK_ABS(a.torsion_bar_torque_nm / RP + AP * p, a.rack_force_n,
                  1e-13 * fabs(a.rack_force_n));
    }
    CHECK(n > 250);
    const double f = 30.0;
    CHECK_OK(kcs_steering__solve_direct(&a, &v, f * ARM / TRAIL, 25.0, &e), &e);
    CHECK_REL(a.torsion_bar_torque_nm, f / (1.0 / RP + AP * 0.025 * MPA), 1e-13);
    CHECK(a.torsion_bar_torque_nm < 1.0 / 3.0);
    /* Beyond the relief: Newton's answer, (F - A_p P_relief) r_p. */
    v.steering.relief_pressure_pa = 5.0 * MPA;
    CHECK_OK(kcs_steering__solve_direct(&a, &v, 8000.0 * ARM / TRAIL, 25.0, &e), &e);
    CHECK_REL(a.torsion_bar_torque_nm, (8000.0 - AP * 5.0 * MPA) * RP, 1e-10);
    CHECK_OK(kcs_steering__solve_direct(&a, &v, 1500.0 * ARM / TRAIL, 25.0, &e), &e);
    CHECK_OK(kcs_steering_solve(&b, &v, 1500.0 * ARM / TRAIL, 25.0, &e), &e);
    check_same_point(&a, &b, 1e-12);
}

static void test_family_mix(void)
{
    kcs_vehicle v = test_vehicle();
    kcs_steering *s = &v.steering;
    s->valve_curve.n = 0;
    /* Two straight curves (n = 2): 2 MPa/(N*m) at 0 km/h, 1 MPa/(N*m) at 100 km/h. */
    s->valve_family_n = 2;
    s->valve_family_speed_mps[0] = 0.0;
    s->valve_family_speed_mps[1] = 100.0 / 3.6;
    for (int k = 0; k < 2; k++) {
        kcs_curve *c = &s->valve_family[k];
        c->n = 2;
        c->x[0] = 0.0;
        c->y[0] = 0.0;
        c->x[1] = 4.0;
        c->y[1] = (k == 0 ? 8.0 : 4.0) * MPA;
        kcs_curve_prepare(c);
    }
    /* 40 km/h: w = 0.4, P = 0.6 (2 T) + 0.4 (1 T) MPa = 1.6 T MPa. */
    double u = 40.0 / 3.6;
    CHECK_REL(kcs_steering_assist_pressure(s, 1.5, u, NULL), 2.4 * MPA, 1e-14);
    CHECK_REL(kcs_steering_assist_pressure(s, 1.5, 0.0, NULL), 3.0 * MPA, 1e-15);
    CHECK_REL(kcs_steering_assist_pressure(s, 1.5, 200.0, NULL), 1.5 * MPA, 1e-15);
    /* The balance is then linear: T = F / (1/r_p + A_p 1.6e6). */
    kcs_error e;
    kcs_steering_point sp;
    double f = 2000.0;
    CHECK_OK(kcs_steering_solve(&sp, &v, f * ARM / TRAIL, u, &e), &e);
    CHECK_REL(sp.torsion_bar_torque_nm, f / (1.0 / RP + AP * 1.6 * MPA), 1e-12);
    /* Between the family's speeds the direct solve is Newton's (no one curve). */
    CHECK_OK(kcs_steering__solve_direct(&sp, &v, f * ARM / TRAIL, u, &e), &e);
    CHECK_REL(sp.torsion_bar_torque_nm, f / (1.0 / RP + AP * 1.6 * MPA), 1e-12);
}

static void test_friction(void)
{
    kcs_vehicle v = test_vehicle();
    v.steering.column_friction_nm = 0.4;
    v.steering.rack_friction_n = 250.0;
    kcs_error e;
    kcs_steering_point q, w, r;
    const double fyf = 3000.0, f = fyf * TRAIL / ARM;
    CHECK_OK(kcs_steering_solve(&q, &v, fyf, 25.0, &e), &e);
    CHECK_OK(kcs_steering_solve_dir(&w, &v, fyf, 25.0, KCS_STEER_WINDING, &e), &e);
    CHECK_OK(kcs_steering_solve_dir(&r, &v, fyf, 25.0, KCS_STEER_RETURNING, &e), &e);
    /* Quasi-static: no friction at all, and kcs_steering_solve is direction 0. */
    kcs_steering_point z;
    CHECK_OK(kcs_steering_solve_dir(&z, &v, fyf, 25.0, KCS_STEER_QUASI_STATIC, &e), &e);
    CHECK(memcmp(&z, &q, sizeof z) == 0);
    CHECK(q.steering_wheel_torque_nm == q.torsion_bar_torque_nm);
    /* Winding on: the rack friction joins the load before the balance, the column
     * friction adds at the wheel. Returning: both change sign. */
    const kcs_curve *vc = &v.steering.valve_curve;
    CHECK_REL(w.rack_friction_force_n, 250.0, 1e-15);
    CHECK_REL(w.torsion_bar_torque_nm / RP + AP * kcs_curve_eval_odd(vc, w.torsion_bar_torque_nm, NULL),
              f + 250.0, 1e-10);
    CHECK_REL(w.steering_wheel_torque_nm, w.torsion_bar_torque_nm + 0.4, 1e-15);
    CHECK_REL(r.torsion_bar_torque_nm / RP + AP * kcs_curve_eval_odd(vc, r.torsion_bar_torque_nm, NULL),
              f - 250.0, 1e-10);
    CHECK_REL(r.steering_wheel_torque_nm, r.torsion_bar_torque_nm - 0.4, 1e-15);
    CHECK(w.steering_wheel_torque_nm > q.steering_wheel_torque_nm);
    CHECK(r.steering_wheel_torque_nm < q.steering_wheel_torque_nm);
    /* A right turn mirrors it: friction follows the sign of the load. */
    kcs_steering_point wm;
    CHECK_OK(kcs_steering_solve_dir(&wm, &v, -fyf, 25.0, KCS_STEER_WINDING, &e), &e);
    CHECK_REL(wm.steering_wheel_torque_nm, -w.steering_wheel_torque_nm, 1e-12);
    /* Manual: T = M/N +- F_fric r_p, T_sw = T +- T_fric, exactly. */
    v.steering.valve_curve.n = 0;
    v.steering.rack_piston_area_m2 = 0.0;
    CHECK_OK(kcs_steering_solve_dir(&w, &v, fyf, 25.0, KCS_STEER_WINDING, &e), &e);
    CHECK_REL(w.steering_wheel_torque_nm, fyf * TRAIL / 15.37 + 250.0 * RP + 0.4, 1e-14);
    CHECK_OK(kcs_steering_solve_dir(&r, &v, fyf, 25.0, KCS_STEER_RETURNING, &e), &e);
    CHECK_REL(r.steering_wheel_torque_nm, fyf * TRAIL / 15.37 - 250.0 * RP - 0.4, 1e-14);
    /* At centre, winding on meets the friction at once. */
    CHECK_OK(kcs_steering_solve_dir(&w, &v, 0.0, 25.0, KCS_STEER_WINDING, &e), &e);
    CHECK_REL(w.steering_wheel_torque_nm, 250.0 * RP + 0.4, 1e-14);
    /* The at-ay branches are the same solves. */
    kcs_steering_ay a;
    CHECK_OK(kcs_steering_at_ay(&a, &v, 0.2 * G, 25.0, 0.0, &e), &e);
    CHECK_REL(a.steering_wheel_torque_winding_nm, FF_PER_AY * 0.2 * G * TRAIL / 15.37 + 250.0 * RP + 0.4, 1e-13);
    CHECK_REL(a.steering_wheel_torque_returning_nm, FF_PER_AY * 0.2 * G * TRAIL / 15.37 - 250.0 * RP - 0.4, 1e-13);
    CHECK_STATUS(kcs_steering_solve_dir(&w, &v, fyf, 25.0, 2, &e), KCS_EINVAL, &e);
    CHECK_STATUS(kcs_steering_solve_dir(&w, &v, (double)NAN, 25.0, 1, &e), KCS_EINVAL, &e);
}

static void test_understeer_is_budget_row(void)
{
    kcs_vehicle v = test_vehicle();
    kcs_error e;
    const double ays[] = {0.0, 0.05 * G, 0.1 * G, 0.3 * G, 0.5 * G, 0.7 * G};
    for (size_t i = 0; i < sizeof ays / sizeof ays[0]; i++) {
        kcs_budget b;
        kcs_steering_ay a;
        CHECK_OK(kcs_budget_compute_at(&b, &v, ays[i], 20.0, &e), &e);
        CHECK_OK(kcs_steering_at_ay(&a, &v, ays[i], 20.0, 0.0, &e), &e);
        CHECK_REL(a.understeer_rad_per_mps2, b.front[KCS_ROW_STEERING_COMPLIANCE], 1e-14);
        /* The whole steer gradient uses F_f; the budget books F_f - m_f of it in the shift row. */
        CHECK_REL(a.understeer_total_rad_per_mps2, a.understeer_rad_per_mps2 * FF_PER_AY / MF, 1e-14);
    }
    /* At 0 g by hand: dT/dFyf = trail/arm/(1/r_p + A_p P'(0)); steer = dT/dFyf / (K_tb N). */
    kcs_steering_ay a;
    CHECK_OK(kcs_steering_at_ay(&a, &v, 0.0, 20.0, 0.0, &e), &e);
    double dtdf = TRAIL / ARM / (1.0 / RP + AP * 0.05 * MPA);
    CHECK_REL(a.understeer_rad_per_mps2, dtdf / KTB / 15.37 * MF, 1e-13);
    /* Measured with the wheel held: the row is skipped and so is the steering understeer. */
    v.steering.kc_includes_steering_compliance = 1;
    CHECK_OK(kcs_steering_at_ay(&a, &v, 0.3 * G, 20.0, 0.0, &e), &e);
    CHECK(a.understeer_rad_per_mps2 == 0.0);
}

static void test_steering_wheel_angle(void)
{
    kcs_vehicle v = test_vehicle();
    v.steering.column_stiffness_nm_per_rad = 40.0 / DEG;
    v.steering.gear_stiffness_nm_per_rad = 90.0 / DEG;
    kcs_error e;
    kcs_steering_ay a;
    const double ay = 0.4 * G, delta = 1.7 * DEG;
    CHECK_OK(kcs_steering_at_ay(&a, &v, ay, 25.0, delta, &e), &e);
    const double t = a.point.torsion_bar_torque_nm, fr = FF_PER_AY * ay * TRAIL / ARM;
    /* Wind-up = T (1/K_tb + 1/K_col); the gear twists by F r_p / K_gear on top. */
    CHECK_REL(a.point.wind_up_rad, t / KTB + t / (40.0 / DEG), 1e-13);
    CHECK_REL(a.steering_wheel_angle_rad, 15.37 * delta + t / KTB + t / (40.0 / DEG) + fr * RP / (90.0 / DEG),
              1e-13);
}

static void test_parking(void)
{
    kcs_vehicle v = test_vehicle();
    v.front.parking_torque_nm = 200.0;
    kcs_error e;
    kcs_parking_point p;
    /* Scrub build-up 2 M_p tanh(delta/2 deg); arm d cos(delta); SWA d sin(delta)/r_p + T/K_tb. */
    CHECK_OK(kcs_steering_parking(&p, &v, 1.0 * DEG, &e), &e);
    CHECK_REL(p.scrub_moment_nm, 400.0 * tanh(0.5), 1e-14);
    CHECK_REL(p.effective_arm_m, ARM * cos(1.0 * DEG), 1e-14);
    CHECK_REL(p.rack_force_n, 400.0 * tanh(0.5) / (ARM * cos(1.0 * DEG)), 1e-13);
    CHECK_REL(p.torsion_bar_torque_nm / RP + AP * kcs_curve_eval_odd(&v.steering.valve_curve, p.torsion_bar_torque_nm, NULL),
              p.rack_force_n, 1e-10);
    CHECK_REL(p.steering_wheel_angle_rad, ARM * sin(1.0 * DEG) / RP + p.torsion_bar_torque_nm / KTB, 1e-13);
    /* With assist: a plateau. Beyond 3 build-up angles the torque stays within 2-5 N*m
     * (seed 002) and varies by less than 15 %. */
    kcs_steering_curves *res = kcs_steering_curves_new();
    curve_view c = {0};
    CHECK_OK(kcs_steering_curves_compute(res, &v, NULL, &e), &e);
    c = view(res);
    CHECK(c.parking_n == 81);
    CHECK_REL(c.parking[80].road_wheel_angle_rad, 40.0 * DEG, 1e-14);
    CHECK(c.parking_plateau_torque_nm > 2.0 && c.parking_peak_torque_nm < 5.0);
    CHECK(c.parking_plateau_spread_nm < 0.15 * c.parking_plateau_torque_nm);
    kcst_note("assisted parking: plateau %.2f N*m, spread %.2f, peak %.2f", c.parking_plateau_torque_nm,
              c.parking_plateau_spread_nm, c.parking_peak_torque_nm);
    /* Manual: rises all the way to lock, T = 2 M_p tanh(delta/delta_0) / (N cos delta). */
    v.steering.valve_curve.n = 0;
    v.steering.rack_piston_area_m2 = 0.0;
    CHECK_OK(kcs_steering_curves_compute(res, &v, NULL, &e), &e);
    c = view(res);
    int ok = 1;
    for (size_t i = 1; i < c.parking_n; i++)
        ok &= c.parking[i].steering_wheel_torque_nm > c.parking[i - 1].steering_wheel_torque_nm;
    CHECK(ok);
    CHECK_REL(c.parking[80].steering_wheel_torque_nm, 400.0 * tanh(20.0) / (15.37 * cos(40.0 * DEG)), 1e-13);
    CHECK(c.parking_peak_torque_nm > 5.0 * 5.0);
    /* Kingpin inclination with offset lifts the car: 2 Fz d sin(KPI) cos(KPI) sin(delta). */
    v.steering.kingpin_inclination_rad = 12.0 * DEG;
    v.steering.kingpin_offset_m = 0.05;
    v.steering.lock_rad = 35.0 * DEG;
    CHECK(kcs_steering_lock(&v.steering) == 35.0 * DEG);
    CHECK_OK(kcs_steering_parking(&p, &v, 30.0 * DEG, &e), &e);
    double fz = 0.5 * MF * G;
    CHECK_REL(p.kingpin_lift_moment_nm, 2.0 * fz * 0.05 * sin(12.0 * DEG) * cos(12.0 * DEG) * sin(30.0 * DEG), 1e-13);
    CHECK_REL(p.steering_wheel_torque_nm, (400.0 * tanh(15.0) + p.kingpin_lift_moment_nm) / (15.37 * cos(30.0 * DEG)),
              1e-13);
    /* Errors: no parking torque, negative angle. */
    v.front.parking_torque_nm = 0.0;
    CHECK_STATUS(kcs_steering_parking(&p, &v, 0.1, &e), KCS_EINVAL, &e);
    v.front.parking_torque_nm = 200.0;
    CHECK_STATUS(kcs_steering_parking(&p, &v, -0.1, &e), KCS_EINVAL, &e);
    kcs_steering_curve_opts o = {0};
    o.parking_step_rad = 0.01 * DEG;
    CHECK_STATUS(kcs_steering_curves_compute(res, &v, &o, &e), KCS_EINVAL, &e);
    kcs_steering_curves_free(res);
}

/* A parking torque the loader accepts but no arithmetic survives (fuzz_physics: 1.7e308 N*m
 * made every parking torque inf or NaN) is an error, not a curve of non-finite numbers. */
static void test_parking_overflow(void)
{
    kcs_vehicle v = test_vehicle();
    v.front.parking_torque_nm = 1.7e308;
    kcs_steering_curves *res = kcs_steering_curves_new();
    kcs_error e;
    CHECK_STATUS(kcs_steering_curves_compute(res, &v, NULL, &e), KCS_ERANGE, &e);
    CHECK_STR(e.message, "the parking effort overflows at 0.0 deg road-wheel angle "
                         "(front.tyre.parking_torque 1.7e+308 N*m)");
    v.front.parking_torque_nm = 200.0;
    CHECK_OK(kcs_steering_curves_compute(res, &v, NULL, &e), &e);
    kcs_steering_curves_free(res);
}

/* A ratio the loader accepts (> 0) but whose steering arm underflows (fuzz_physics: 2.4e-306
 * gave an infinite compliance steer, which the sweep printed as inf): an error. */
static void test_non_finite_solution(void)
{
    kcs_vehicle v = test_vehicle();
    v.steering.ratio = 1e-306;
    v.steering.steering_arm_m = 0.0;
    kcs_steering_point p;
    kcs_error e;
    char want[256];
    snprintf(want, sizeof want,
             "the steering system has no finite solution at a front force of 1000 N "
             "(steering ratio 1e-306, steering arm %g m)", 1e-306 * v.steering.rack_gain_m_per_rad);
    CHECK_STATUS(kcs_steering_solve(&p, &v, 1000.0, 20.0, &e), KCS_ERANGE, &e);
    CHECK_STR(e.message, want);
    v.steering.ratio = 15.5;
    CHECK_OK(kcs_steering_solve(&p, &v, 1000.0, 20.0, &e), &e);
}

/* A finite but absurd understeer gradient (fuzz_physics: lateral_force_steer 1.7e308 deg/kN)
 * overflows the steering-wheel angle of the steering curves: an error, not inf. */
static void test_swa_overflow(void)
{
    kcs_vehicle v = test_vehicle();
    v.front.lateral_force_steer_rad_per_n = 1e305;
    kcs_steering_curves *res = kcs_steering_curves_new();
    kcs_error e;
    CHECK_STATUS(kcs_steering_curves_compute(res, &v, NULL, &e), KCS_ERANGE, &e);
    CHECK(strncmp(e.message, "the steering-wheel angle overflows at ", 38) == 0);
    CHECK(strstr(e.message, " g: the understeer gradient is out of range") != NULL);
    kcst_note("%s", e.message);
    /* Larger: the budget's lateral_force_steer row itself is not finite, and the budget says
     * so at that key before any steering-wheel angle is formed (inf x 0 at 0 g). */
    v.front.lateral_force_steer_rad_per_n = 1e306;
    CHECK(kcs_steering_curves_compute(res, &v, NULL, &e) != KCS_OK);
    CHECK_STR(e.message, "front cornering compliance cannot be computed: its lateral_force_steer "
                         "row is not a finite number (a value far outside the range of road vehicles)");
    CHECK_STR(e.key[0], "front.lateral_force_steer");
    kcs_steering_curves_free(res);
}

/* A lock the loader accepts (> 0) but the parking table cannot reach in its default 0.5 deg
 * steps (fuzz_physics) is the design's fault: named as such, not as a bad option. */
static void test_lock_beyond_table(void)
{
    kcs_vehicle v = test_vehicle();
    v.front.parking_torque_nm = 200.0;
    v.steering.lock_rad = 120.0 * DEG;
    kcs_steering_curves *res = kcs_steering_curves_new();
    kcs_error e;
    CHECK_STATUS(kcs_steering_curves_compute(res, &v, NULL, &e), KCS_ERANGE, &e);
    CHECK_STR(e.message, "steering.lock (120 deg) is beyond the parking table: at most 100 deg in 0.5 deg steps");
    v.steering.lock_rad = 100.0 * DEG;
    CHECK_OK(kcs_steering_curves_compute(res, &v, NULL, &e), &e);
    kcs_steering_curves_free(res);
}

/* A rack friction the loader accepts (1.7e308 N, fuzz_physics) gives torques that are finite
 * in N*m but not in every printed unit: an error naming the friction. */
static void test_friction_overflow(void)
{
    kcs_vehicle v = test_vehicle();
    v.steering.rack_friction_n = 1.7e308;
    kcs_steering_curves *res = kcs_steering_curves_new();
    kcs_error e;
    CHECK_STATUS(kcs_steering_curves_compute(res, &v, NULL, &e), KCS_ERANGE, &e);
    char want[160];
    snprintf(want, sizeof want, "the steering-wheel torque overflows at 0.00 g (steering.rack_friction "
             "1.7e+308 N, steering.column_friction %g N*m)", v.steering.column_friction_nm);
    CHECK_STR(e.message, want);
    kcs_steering_curves_free(res);
}

static void test_no_ratio(void)
{
    kcs_vehicle v = test_vehicle();
    v.steering.ratio = 0.0;
    v.steering.steering_arm_m = 0.0;
    kcs_steering_curves *res = kcs_steering_curves_new();
    kcs_error e;
    CHECK_STATUS(kcs_steering_curves_compute(res, &v, NULL, &e), KCS_EINVAL, &e);
    CHECK(strstr(e.message, "steering ratio") != NULL);
    /* A steering arm with the rack gain gives the ratio. */
    v.steering.steering_arm_m = 0.12;
    CHECK_REL(kcs_steering_ratio(&v.steering), 0.12 / RP, 1e-15);
    kcs_steering_curves_free(res);
}

static void test_sedan(void)
{
    kcs_design *d = LOAD_DESIGN("designs/sedan.yaml");
    if (!d)
        return;
    static kcs_vehicle v;
    v = *kcs_design_vehicle(d);
    kcs_design_free(d);
    /* By hand. Manual-equivalent 0 g gradient: F_f (p + t_c)/arm/(1/r_p + A_p P'(0)) with
     * F_f = 1600 (1.725 + 0.025)/(2.775 - 0.003), arm = 15.5 r_p, r_p = 48 mm/(2 pi),
     * P'(0) = (3 s - d)/2 = 0.025 MPa/(N*m), the centre slope of curve.h from the first
     * secant s = 0.05 and Steffen's slope at 1 N*m, d = 2 min(0.05, 0.25, 0.15/2) = 0.1. */
    double rp = 0.048 / (2.0 * PI), ff = 1600.0 * 1.75 / 2.772;
    double g0 = ff * 0.048 / (15.5 * rp) / (1.0 / rp + 804e-6 * 0.025 * MPA);
    kcs_error e;
    kcs_steering_ay a;
    CHECK_OK(kcs_steering_at_ay(&a, &v, 0.0, KCS_REFERENCE_SPEED_MPS, 0.0, &e), &e);
    CHECK_REL(a.torque_gradient_nm_per_mps2, g0, 1e-12);
    CHECK_ABS(a.torque_gradient_nm_per_mps2 * G, 26.6, 0.05);
    kcs_budget b;
    const double ays[] = {0.0, 0.1 * G, 0.3 * G};
    for (int i = 0; i < 3; i++) {
        CHECK_OK(kcs_budget_compute(&b, &v, ays[i], &e), &e);
        CHECK_OK(kcs_steering_at_ay(&a, &v, ays[i], KCS_REFERENCE_SPEED_MPS, 0.0, &e), &e);
        CHECK_REL(a.understeer_rad_per_mps2, b.front[KCS_ROW_STEERING_COMPLIANCE], 1e-14);
    }
    CHECK_OK(kcs_steering_at_ay(&a, &v, 0.0, KCS_REFERENCE_SPEED_MPS, 0.0, &e), &e);
    /* Row m_f (p + t_c)/K_ss, K_ss = N^2 K_tb (1 + r_p A_p P'(0)) (docs/design-format.md),
     * m_f = 1600 x 1.725/2.775: 1.126 deg/g. */
    const double kss = 15.5 * 15.5 * (1.5 / DEG) * (1.0 + rp * 804e-6 * 0.025 * MPA);
    CHECK_REL(a.understeer_rad_per_mps2, 1600.0 * 1.725 / 2.775 * 0.048 / kss, 1e-12);
    CHECK_ABS(a.understeer_rad_per_mps2 * G / DEG, 1.126, 0.0005);
    /* The proposed parking torque (200 N*m per tyre, docs/steering.md) gives the seed plateau. */
    v.front.parking_torque_nm = 200.0;
    kcs_steering_curves *res = kcs_steering_curves_new();
    curve_view c = {0};
    CHECK_OK(kcs_steering_curves_compute(res, &v, NULL, &e), &e);
    c = view(res);
    CHECK(c.parking_plateau_torque_nm > 2.0 && c.parking_peak_torque_nm < 5.0);
    CHECK(c.torque_gradient_0g_nm_per_mps2 > c.torque_gradient_01g_nm_per_mps2);
    kcs_steering_curves_free(res);
}

/* A valve curve that is not a function (a NaN pressure, which validation rejects in a
 * design file) cannot balance the rack: the bounded iteration says so instead of
 * returning a bisection point as if it were the balance. */
static void test_balance_not_converged(void)
{
    kcs_vehicle v = test_vehicle();
    for (size_t i = 1; i < v.steering.valve_curve.n; i++)
        v.steering.valve_curve.y[i] = (double)NAN;
    kcs_curve_prepare(&v.steering.valve_curve);
    kcs_steering_point sp;
    kcs_error e;
    CHECK_STATUS(kcs_steering_solve(&sp, &v, 2000.0, 27.0, &e), KCS_ENOCONVERGE, &e);
    CHECK(strstr(e.message, "the rack force balance did not converge at ") == e.message);
    CHECK(strstr(e.message, " N in 100 steps"));
}

/*
 * The sedan's steering_compliance row falls with ay (docs/conventions.md): assist stiffens
 * the steering as the torque grows, and a convex valve table has a rising slope
 * (curve.h). Sampled every 0.0005 g from 0 to 0.5 g through the budget; with the old
 * interpolant the row rose from 0.994 to 1.077 deg/g by 0.015 g.
 */
static void test_sedan_compliance_falls(void)
{
    kcs_design *d = kcst_load_design("designs/sedan.yaml");
    if (!d)
        return;
    const kcs_vehicle *v = kcs_design_vehicle(d);
    double prev = HUGE_VAL;
    size_t bad = 0;
    for (int i = 0; i <= 1000; i++) {
        const double ay = 0.0005 * i * G;
        kcs_budget b;
        kcs_error e;
        CHECK_OK(kcs_budget_compute_at(&b, v, ay, KCS_REFERENCE_SPEED_MPS, &e), &e);
        const double row = b.front[KCS_ROW_STEERING_COMPLIANCE];
        CHECK(row > 0.0 && row <= prev);
        if (!(row > 0.0 && row <= prev) && bad++ < 5)
            kcst_note("ay %.4f g: steering_compliance %.9f deg/g after %.9f", ay / G, row * G / DEG,
                      prev * G / DEG);
        prev = row;
    }
    kcs_design_free(d);
}

/* One 0 g torque gradient: `steering` and `oncentre` (quasi-static) both report
 * kcs_steering_torque_gradient(), so the numbers are the same double. */
static void test_torque_gradient_shared(void)
{
    const char *designs[] = {"designs/sedan.yaml", "designs/sedan-nonlinear.yaml"};
    for (size_t k = 0; k < 2; k++) {
        kcs_design *d = kcst_load_design(designs[k]);
        if (!d)
            continue;
        const kcs_vehicle *v = kcs_design_vehicle(d);
        kcs_steering_curves *res = kcs_steering_curves_new();
        curve_view c = {0};
        kcs_oncentre_metrics q;
        kcs_error e;
        double g = NAN;
        CHECK_OK(kcs_steering_curves_compute(res, v, NULL, &e), &e);
        c = view(res);
        CHECK_OK(kcs_oncentre_quasi_static(&q, v, NULL, &e), &e);
        CHECK_OK(kcs_steering_torque_gradient(&g, v, 0.0, KCS_REFERENCE_SPEED_MPS, &e), &e);
        CHECK(c.torque_gradient_0g_nm_per_mps2 == q.torque_gradient_0g_nm_per_mps2);
        CHECK(g == c.torque_gradient_0g_nm_per_mps2);
        if (c.torque_gradient_0g_nm_per_mps2 != q.torque_gradient_0g_nm_per_mps2)
            kcst_note("%s: steering %.17g, oncentre %.17g N*m/g", designs[k],
                      c.torque_gradient_0g_nm_per_mps2 * G, q.torque_gradient_0g_nm_per_mps2 * G);
        /* The tangent is also the slope over the oncentre band +-0.01 g: the valve curve is
         * straight near the centre. */
        kcs_steering_ay lo, hi;
        CHECK_OK(kcs_steering_at_ay(&lo, v, -0.01 * G, KCS_REFERENCE_SPEED_MPS, 0.0, &e), &e);
        CHECK_OK(kcs_steering_at_ay(&hi, v, 0.01 * G, KCS_REFERENCE_SPEED_MPS, 0.0, &e), &e);
        CHECK_REL((hi.point.steering_wheel_torque_nm - lo.point.steering_wheel_torque_nm) / (0.02 * G), g,
                  1e-9);
        kcs_steering_curves_free(res);
        kcs_design_free(d);
    }
}

int main(void)
{
    gsl_set_error_handler_off();
    static const kcst_case cases[] = {
        {"rack force balance closes to rounding", test_balance_closes},
        {"sedan: steering_compliance row falls with ay, 0 to 0.5 g", test_sedan_compliance_falls},
        {"a parking effort that overflows is an error", test_parking_overflow},
        {"a steering solution that overflows is an error", test_non_finite_solution},
        {"a steering-wheel angle that overflows is an error", test_swa_overflow},
        {"a lock beyond the parking table names steering.lock", test_lock_beyond_table},
        {"a friction torque that overflows is an error", test_friction_overflow},
        {"one 0 g torque gradient for steering and oncentre", test_torque_gradient_shared},
        {"manual steering closed form", test_manual_closed_form},
        {"assist rises monotonically with torque, odd", test_assist_monotone},
        {"torque gradient falls as assist builds", test_torque_gradient_falls},
        {"relief pressure clamp", test_relief_clamp},
        {"closed-form balance on an odd valve curve equals Newton's; relief and family fall back", test_direct_balance},
        {"speed family: hand-weighted mix", test_family_mix},
        {"friction adds winding on, subtracts returning", test_friction},
        {"steering understeer equals the budget row", test_understeer_is_budget_row},
        {"steering-wheel angle with wind-up and gear twist", test_steering_wheel_angle},
        {"parking: assisted plateau, manual rise, kingpin lift", test_parking},
        {"no steering ratio", test_no_ratio},
        {"bundled sedan", test_sedan},
        {"rack balance not converged", test_balance_not_converged},
        {NULL, NULL},
    };
    return kcst_run(cases);
}
