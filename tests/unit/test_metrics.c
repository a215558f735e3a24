/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of field addressing (src/design/design_field.c) and the metric registry
 * (src/study/metrics.c).
 *
 * Field scales are worked out here from the unit definitions (1 deg = pi/180 rad,
 * 1 g = 9.80665 m/s^2, 1 rev = 2 pi rad). Budget and 2-DOF metrics of seed 000's Buick
 * are computed by hand from the closed forms of PHYSICS.md 3 (a seed-style design:
 * axle stiffnesses only, so Df = m_f/Cf, Dr = m_r/Cr exactly); the on-centre metrics
 * and the metrics of a K&C design are compared with the module APIs called directly,
 * converted to the names' units here. The last case checks the budget row
 * roll_steer = eps Kp through a finite difference of K.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <kcsteer/kcsteer.h>

#include "hand_roll.h"
#include "metrics_priv.h"
#include "kcstest.h"

#define G 9.80665
#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* The harness sedan less the camber compliances and the rear aligning-torque steer, with
 * column friction. */
static kcs_vehicle sedan(void)
{
    kcs_vehicle v = kcst_sedan();
    v.front.lateral_force_camber_rad_per_n = v.front.aligning_torque_camber_rad_per_nm = 0.0;
    v.rear.lateral_force_camber_rad_per_n = v.rear.aligning_torque_camber_rad_per_nm = 0.0;
    v.rear.aligning_torque_steer_rad_per_nm = 0.0;
    v.steering.column_friction_nm = 0.31;
    return v;
}

static double metric(const kcs_vehicle *v, const char *name, double ay_mps2, double speed_mps)
{
    const kcs_metric *m;
    kcs_error e;
    double x = (double)NAN;
    CHECK_OK(kcs_metric_lookup(&m, name, &e), &e);
    if (!m)
        return x;
    kcs_metric_args a = {ay_mps2, speed_mps, 0.0, 0.0};
    CHECK_OK(kcs_metric_eval(&x, m, v, &a, &e), &e);
    return x;
}

static void test_field_lookup_good(void)
{
    static const struct {
        const char *path;
        size_t offset;
        const char *si, *unit;
        double scale, lo, hi;
    } t[] = {
        {"front.roll_steer", offsetof(kcs_vehicle, front.roll_steer), "rad/rad", "", 1.0, -1.0, 1.0},
        {"steering.stiffness", offsetof(kcs_vehicle, steering.stiffness_nm_per_rad), "N*m/rad",
         "N*m/deg", 180.0 / PI, 0.0, HUGE_VAL},
        {"rear.lateral_force_steer", offsetof(kcs_vehicle, rear.lateral_force_steer_rad_per_n),
         "rad/N", "deg/kN", DEG / 1000.0, -HUGE_VAL, HUGE_VAL},
        {"front.aligning_torque_steer",
         offsetof(kcs_vehicle, front.aligning_torque_steer_rad_per_nm), "rad/(N*m)", "deg/100Nm",
         DEG / 100.0, -HUGE_VAL, HUGE_VAL},
        {"roll.gradient", offsetof(kcs_vehicle, roll.gradient_rad_per_mps2), "rad/(m/s^2)",
         "deg/g", DEG / G, 0.0, HUGE_VAL},
        {"front.tyre.cornering_stiffness", offsetof(kcs_vehicle, front.tyre_cornering_stiffness_n_per_rad),
         "N/rad", "N/rad", 1.0, 0.0, HUGE_VAL},
        {"rear.tyre.cornering_stiffness.c2", offsetof(kcs_vehicle, rear.cornering_c2_per_rad_n),
         "1/(rad*N)", "1/(deg*N)", 180.0 / PI, -HUGE_VAL, 0.0},
        {"rear.tyre.camber_stiffness", offsetof(kcs_vehicle, rear.camber_stiffness_n_per_rad),
         "N/rad", "N/rad", 1.0, 0.0, HUGE_VAL},
        {"steering.rack_c_factor", offsetof(kcs_vehicle, steering.rack_gain_m_per_rad), "m/rad",
         "mm/rev", 0.001 / (2.0 * PI), 0.0, HUGE_VAL},
        {"front.anti_roll_bar.shear_modulus",
         offsetof(kcs_vehicle, front.anti_roll_bar.shear_modulus_pa), "Pa", "GPa", 1e9, 0.0,
         HUGE_VAL},
        {"vehicle.cg_to_front_axle", offsetof(kcs_vehicle, a_m), "m", "m", 1.0, 0.0, HUGE_VAL},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        kcs_field_ref f;
        kcs_error e;
        CHECK_OK(kcs_vehicle_field_lookup(&f, t[i].path, &e), &e);
        CHECK_STR(f.path, t[i].path);
        CHECK(f.offset == t[i].offset);
        CHECK_STR(f.si_unit, t[i].si);
        CHECK_STR(f.default_unit, t[i].unit);
        CHECK_REL(f.default_scale, t[i].scale, 1e-14);
        CHECK(f.lo == t[i].lo);
        CHECK(f.hi == t[i].hi);
    }
    kcs_field_ref f;
    CHECK_OK(kcs_vehicle_field_lookup(&f, "steering.ratio", NULL), NULL);
    /* 1 to 100, closed (KCS_RATIO_MIN/MAX): a ratio outside means nothing to the model. */
    CHECK(f.lo_open == 0 && f.hi_open == 0 && f.lo == 1.0 && f.hi == 100.0);
    CHECK_STR(f.range, "1 to 100");
}

static void test_field_lookup_bad(void)
{
    static const char *const t[][2] = {
        {"steering.valve_curve", "steering.valve_curve names a table, not a number"},
        {"front.roll_steer.roll", "front.roll_steer.roll names a list, not a number"},
        {"front", "front names a mapping, not a number"},
        {"steering.valve_curves", "steering.valve_curves names a list of tables, not a number"},
        {"steering.valve_curves.speed",
         "steering.valve_curves.speed is one value per valve curve, not a number"},
        {"steering.kc_includes_steering_compliance",
         "steering.kc_includes_steering_compliance names a boolean, not a number"},
        {"description", "description names text, not a number"},
        {"vehicle.wheelbase", "vehicle.wheelbase is a + b, not stored: address "
                              "vehicle.cg_to_front_axle or vehicle.cg_to_rear_axle"},
        {"front.rol_steer", "unknown design field 'front.rol_steer'; did you mean 'front.roll_steer'?"},
        {"steering.stifness",
         "unknown design field 'steering.stifness'; did you mean 'steering.stiffness'?"},
        {"roll_steer", "unknown design field 'roll_steer'; did you mean 'front.roll_steer'?"},
        {"xyzzy", "unknown design field 'xyzzy' (`kcsteer schema` lists them)"},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        kcs_field_ref f = {0};
        kcs_error e;
        CHECK_STATUS(kcs_vehicle_field_lookup(&f, t[i][0], &e), KCS_EINVAL, NULL);
        CHECK_STR(e.message, t[i][1]);
        CHECK(f.path == NULL);
    }
}

/* Each field stores exactly its own member, in SI. */
static void test_field_round_trip(void)
{
    kcs_vehicle v = sedan();
    struct {
        const char *path;
        double *member;
    } t[] = {
        {"vehicle.mass", &v.mass_kg},
        {"vehicle.yaw_inertia", &v.yaw_inertia_kgm2},
        {"vehicle.cg_height", &v.cg_height_m},
        {"front.roll_steer", &v.front.roll_steer},
        {"rear.roll_camber", &v.rear.roll_camber},
        {"front.lateral_force_camber", &v.front.lateral_force_camber_rad_per_n},
        {"rear.aligning_torque_camber", &v.rear.aligning_torque_camber_rad_per_nm},
        {"front.tyre.cornering_stiffness.c1", &v.front.cornering_c1_per_rad},
        {"front.tyre.pneumatic_trail", &v.front.pneumatic_trail_m},
        {"rear.roll_stiffness", &v.rear.roll_stiffness_nm_per_rad},
        {"front.anti_roll_bar.diameter", &v.front.anti_roll_bar.diameter_m},
        {"rear.tyre.magic_formula.peak_friction", &v.rear.magic_formula.peak_friction},
        {"roll.stiffness_distribution_front", &v.roll.stiffness_distribution_front},
        {"steering.torsion_bar_stiffness", &v.steering.torsion_bar_stiffness_nm_per_rad},
        {"steering.kingpin_offset", &v.steering.kingpin_offset_m},
        {"steering.rack_friction", &v.steering.rack_friction_n},
        {"steering.lock", &v.steering.lock_rad},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        kcs_field_ref f;
        kcs_error e;
        CHECK_OK(kcs_vehicle_field_lookup(&f, t[i].path, &e), &e);
        kcs_vehicle before = v;
        double x = 0.0137 * (double)(i + 1);
        kcs_vehicle_field_set(&v, &f, x);
        CHECK(*t[i].member == x);
        CHECK(kcs_vehicle_field_get(&v, &f) == x);
        *t[i].member = *(const double *)((const char *)&before + f.offset);
        CHECK(memcmp(&v, &before, sizeof v) == 0); /* nothing else moved */
    }
    /* a and b are independent: setting a keeps b, so the wheelbase changes. */
    kcs_field_ref fa;
    CHECK_OK(kcs_vehicle_field_lookup(&fa, "vehicle.cg_to_front_axle", NULL), NULL);
    kcs_vehicle_field_set(&v, &fa, 1.2);
    CHECK(v.a_m == 1.2 && v.b_m == 1.6842);
    CHECK_REL(kcs_vehicle_wheelbase(&v), 2.8842, 1e-15);
}

static void test_metric_listing(void)
{
    size_t n = kcs_metric_count();
    CHECK(n >= 19);
    CHECK(kcs_metric_at(n) == NULL);
    for (size_t i = 0; i < n; i++) {
        const kcs_metric *m = kcs_metric_at(i), *found;
        /* Only the rate distributions, read from the design, the parking effort (at
         * standstill) and the valve curves' end pressure take no argument. */
        CHECK(m && m->name[0] && m->description[0] &&
              (m->args != 0 || strstr(m->name, "_rate_distribution_front_pct") ||
               strcmp(m->name, "parking_effort_Nm") == 0 ||
               strcmp(m->name, "valve_curve_end_pressure_MPa") == 0));
        CHECK_OK(kcs_metric_lookup(&found, m->name, NULL), NULL);
        CHECK(found == m);
        for (size_t j = 0; j < i; j++)
            CHECK(strcmp(kcs_metric_at(j)->name, m->name) != 0);
    }
    const kcs_metric *m;
    CHECK_OK(kcs_metric_lookup(&m, "K_deg_per_g", NULL), NULL);
    CHECK_STR(m->unit, "deg/g");
    CHECK(m->args == (KCS_METRIC_ARG_AY | KCS_METRIC_ARG_SPEED | KCS_METRIC_ARG_AX));
    CHECK_OK(kcs_metric_lookup(&m, "torque_at_0_1g_Nm", NULL), NULL);
    CHECK(m->args == KCS_METRIC_ARG_SPEED);
}

static void test_metric_unknown(void)
{
    static const char *const t[][2] = {
        {"K_deg_per", "unknown metric 'K_deg_per'; did you mean 'K_deg_per_g'?"},
        {"yaw_damping_ratoi", "unknown metric 'yaw_damping_ratoi'; did you mean 'yaw_damping_ratio'?"},
        {"critical_speed", "unknown metric 'critical_speed'; did you mean 'critical_speed_mps'?"},
        {"understeer", "unknown metric 'understeer'"},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        const kcs_metric *m = kcs_metric_at(0);
        kcs_error e;
        CHECK_STATUS(kcs_metric_lookup(&m, t[i][0], &e), KCS_EINVAL, NULL);
        CHECK_STR(e.message, t[i][1]);
        CHECK(m == NULL);
    }
    /* A metric not from the table, and bad arguments. */
    kcs_vehicle v = kcst_buick();
    kcs_metric fake = *kcs_metric_at(0);
    double x;
    kcs_error e;
    CHECK_STATUS(kcs_metric_eval(&x, &fake, &v, NULL, &e), KCS_EINVAL, NULL);
    const kcs_metric *m;
    CHECK_OK(kcs_metric_lookup(&m, "K_deg_per_g", NULL), NULL);
    kcs_metric_args a = {-1.0, 0.0, 0.0, 0.0};
    CHECK_STATUS(kcs_metric_eval(&x, m, &v, &a, &e), KCS_EINVAL, NULL);
    CHECK_STR(e.message, "K_deg_per_g: the reference ay must be >= 0 and finite");
    a = (kcs_metric_args){0.0, (double)NAN, 0.0, 0.0};
    CHECK_STATUS(kcs_metric_eval(&x, m, &v, &a, &e), KCS_EINVAL, NULL);
    /* Steering-wheel metrics need a ratio. */
    CHECK_OK(kcs_metric_lookup(&m, "yaw_rate_gain_deg_per_s_per_deg_swa", NULL), NULL);
    CHECK_STATUS(kcs_metric_eval(&x, m, &v, NULL, &e), KCS_EINVAL, NULL);
    CHECK_STR(e.message, "yaw_rate_gain_deg_per_s_per_deg_swa needs a steering ratio (steering.ratio, "
                         "or steering_arm with rack_c_factor)");
    /* The on-centre errors are passed through. */
    CHECK_OK(kcs_metric_lookup(&m, "torque_at_0_1g_Nm", NULL), NULL);
    CHECK_STATUS(kcs_metric_eval(&x, m, &v, NULL, &e), KCS_EINVAL, NULL);
}

/* Seed 000's Buick by hand: K = m (b Cr - a Cf)/(L Cf Cr) and the 2-DOF closed forms. */
static void test_buick_by_hand(void)
{
    kcs_vehicle v = kcst_buick();
    const double m = 2045.0, iz = 5428.0, a = 1.488, b = 1.712, L = a + b;
    const double cf = 77850.0, cr = 76510.0;
    const double k = m * (b * cr - a * cf) / (L * cf * cr); /* rad/(m/s^2) */
    const double k_deg_g = k / DEG * G;
    CHECK_REL(metric(&v, "K_deg_per_g", 0.0, 0.0), k_deg_g, 1e-12);
    CHECK_PRINTED(metric(&v, "K_deg_per_g", 0.0, 0.0), 0.91, 0.01, 0.0); /* seed 000 */
    CHECK_REL(metric(&v, "Df_deg_per_g", 0.0, 0.0), m * b / L / cf / DEG * G, 1e-12);
    CHECK_REL(metric(&v, "Dr_deg_per_g", 0.0, 0.0), m * a / L / cr / DEG * G, 1e-12);
    CHECK_REL(metric(&v, "characteristic_speed_mps", 0.0, 0.0), sqrt(L / k), 1e-12);
    CHECK(isnan(metric(&v, "critical_speed_mps", 0.0, 0.0))); /* understeer: none */
    CHECK_REL(metric(&v, "stability_margin_Nm_per_rad", 0.0, 0.0), b * cr - a * cf, 1e-12);
    /* seed 000 prints 15.15 kN*m/rad for b Cr - a Cf = 15.144: rounded up, not to nearest */
    CHECK_ABS(metric(&v, "stability_margin_Nm_per_rad", 0.0, 0.0) / 1000.0, 15.15, 0.01);
    CHECK_REL(metric(&v, "static_margin", 0.0, 0.0), (b * cr - a * cf) / (L * (cf + cr)), 1e-12);
    CHECK_REL(metric(&v, "neutral_steer_point_m", 0.0, 0.0), L * cr / (cf + cr), 1e-12);
    CHECK(metric(&v, "roll_gradient_deg_per_g", 0.0, 0.0) == 0.0);

    /* s^2 + c1 s + c0 = 0 at U; the default speed is 100 km/h. */
    const double speeds[] = {100.0 / 3.6, 17.3, 41.9};
    const double arg[] = {0.0, 17.3, 41.9};
    for (size_t i = 0; i < 3; i++) {
        double U = speeds[i];
        double c1 = (cf + cr) / (m * U) + (a * a * cf + b * b * cr) / (iz * U);
        double c0 = cf * cr * L * L / (m * iz * U * U) + (b * cr - a * cf) / iz;
        double wn = sqrt(c0), zeta = c1 / (2.0 * wn);
        CHECK_REL(metric(&v, "yaw_natural_frequency_hz", 0.0, arg[i]), wn / (2.0 * PI), 1e-12);
        CHECK_REL(metric(&v, "yaw_damping_ratio", 0.0, arg[i]), zeta, 1e-12);
        double fd = zeta < 1.0 ? wn * sqrt(1.0 - zeta * zeta) / (2.0 * PI) : 0.0;
        CHECK_ABS(metric(&v, "yaw_damped_frequency_hz", 0.0, arg[i]), fd, 1e-12);
        double den = L + k * U * U;
        CHECK_REL(metric(&v, "yaw_rate_gain_per_s", 0.0, arg[i]), U / den, 1e-12);
        CHECK_REL(metric(&v, "lateral_acceleration_gain_mps2_per_rad", 0.0, arg[i]), U * U / den,
                  1e-12);
        CHECK_REL(metric(&v, "curvature_gain_per_m_rad", 0.0, arg[i]), 1.0 / den, 1e-12);
        CHECK_REL(metric(&v, "sideslip_gain", 0.0, arg[i]),
                  (b - m * a * U * U / (L * cr)) / den, 1e-12);
        /* Per steering-wheel angle with a ratio of 18.5: (deg/s)/deg and g per 100 deg. */
        kcs_vehicle w = v;
        w.steering.ratio = 18.5;
        CHECK_REL(metric(&w, "yaw_rate_gain_deg_per_s_per_deg_swa", 0.0, arg[i]),
                  U / den / 18.5, 1e-12);
        CHECK_REL(metric(&w, "steering_sensitivity_g_per_100deg_swa", 0.0, arg[i]),
                  U * U / den / 18.5 / G * DEG * 100.0, 1e-12);
    }
}

/* The Buick mirrored front to rear oversteers: a critical speed, no characteristic speed,
 * and no natural frequency above the critical speed. */
static void test_oversteer(void)
{
    kcs_vehicle v = kcst_buick();
    v.a_m = 1.712;
    v.b_m = 1.488;
    const double m = 2045.0, a = 1.712, b = 1.488, L = a + b, cf = 77850.0, cr = 76510.0;
    const double k = m * (b * cr - a * cf) / (L * cf * cr);
    CHECK(k < 0.0);
    double vcrit = sqrt(-L / k);
    CHECK_REL(metric(&v, "critical_speed_mps", 0.0, 0.0), vcrit, 1e-12);
    CHECK(isnan(metric(&v, "characteristic_speed_mps", 0.0, 0.0)));
    CHECK(metric(&v, "yaw_natural_frequency_hz", 0.0, 0.95 * vcrit) > 0.0);
    CHECK(isnan(metric(&v, "yaw_natural_frequency_hz", 0.0, 1.05 * vcrit)));
    CHECK(isnan(metric(&v, "yaw_damping_ratio", 0.0, 1.05 * vcrit)));
}

/* A K&C design: every budget and 2-DOF metric equals the module's own numbers. */
static void test_sedan_budget_and_modes(void)
{
    kcs_vehicle v = sedan();
    const double ays[] = {0.0, 0.3 * G};
    for (size_t i = 0; i < 2; i++) {
        kcs_budget bud;
        kcs_error e;
        CHECK_OK(kcs_budget_compute_at(&bud, &v, ays[i], 100.0 / 3.6, &e), &e);
        CHECK_REL(metric(&v, "K_deg_per_g", ays[i], 0.0), bud.k_rad_per_mps2 / DEG * G, 1e-14);
        CHECK_REL(metric(&v, "Df_deg_per_g", ays[i], 0.0), bud.df_rad_per_mps2 / DEG * G, 1e-14);
        CHECK_REL(metric(&v, "Dr_deg_per_g", ays[i], 0.0), bud.dr_rad_per_mps2 / DEG * G, 1e-14);
        CHECK_REL(metric(&v, "roll_gradient_deg_per_g", ays[i], 0.0),
                  bud.roll_gradient_rad_per_mps2 / DEG * G, 1e-14);
        CHECK_REL(metric(&v, "stability_margin_Nm_per_rad", ays[i], 0.0),
                  bud.stability_margin_nm_per_rad, 1e-14);
        kcs_bicycle bike;
        kcs_budget_bicycle(&bike, &v, &bud);
        kcs_modes md;
        kcs_bicycle_modes(&md, &bike, 100.0 / 3.6);
        CHECK_REL(metric(&v, "yaw_damping_ratio", ays[i], 0.0), md.damping_ratio, 1e-14);
        CHECK_REL(metric(&v, "yaw_natural_frequency_hz", ays[i], 0.0), md.natural_frequency_hz,
                  1e-14);
        kcs_gains g;
        kcs_bicycle_gains(&g, &bike, 100.0 / 3.6);
        CHECK_REL(metric(&v, "yaw_rate_gain_deg_per_s_per_deg_swa", ays[i], 0.0),
                  g.yaw_rate_gain_per_s / 15.37, 1e-14);
    }
}

/* On-centre metrics are kcs_oncentre_quasi_static()'s, in the names' units. */
static void test_sedan_oncentre(void)
{
    kcs_vehicle v = sedan();
    const double speeds[] = {100.0 / 3.6, 23.7};
    for (size_t i = 0; i < 2; i++) {
        kcs_oncentre_opts o = {.speed_mps = speeds[i]};
        kcs_oncentre_metrics q;
        kcs_error e;
        CHECK_OK(kcs_oncentre_quasi_static(&q, &v, i ? &o : NULL, &e), &e);
        double arg = i ? speeds[i] : 0.0;
        const double sens = 100.0 * DEG / G; /* (m/s^2)/rad -> g per 100 deg */
        CHECK_REL(metric(&v, "steering_sensitivity_0g_g_per_100deg", 0.0, arg),
                  q.sensitivity_0g_mps2_per_rad * sens, 1e-14);
        CHECK_REL(metric(&v, "steering_sensitivity_0_1g_g_per_100deg", 0.0, arg),
                  q.sensitivity_01g_mps2_per_rad * sens, 1e-14);
        CHECK_REL(metric(&v, "minimum_steering_sensitivity_g_per_100deg", 0.0, arg),
                  q.min_sensitivity_mps2_per_rad * sens, 1e-14);
        CHECK_REL(metric(&v, "torque_gradient_0g_Nm_per_g", 0.0, arg),
                  q.torque_gradient_0g_nm_per_mps2 * G, 1e-14);
        CHECK_REL(metric(&v, "torque_gradient_0_1g_Nm_per_g", 0.0, arg),
                  q.torque_gradient_01g_nm_per_mps2 * G, 1e-14);
        CHECK_REL(metric(&v, "torque_at_0_1g_Nm", 0.0, arg), q.torque_01g_nm, 1e-14);
        CHECK_REL(metric(&v, "steering_stiffness_Nm_per_deg", 0.0, arg),
                  q.steering_stiffness_nm_per_rad * DEG, 1e-14);
        CHECK_REL(metric(&v, "yaw_rate_gain_deg_per_s_per_deg", 0.0, arg), q.yaw_gain_per_s,
                  1e-14);
        CHECK_REL(metric(&v, "torque_at_0g_Nm", 0.0, arg), q.torque_at_0g_nm, 1e-14);
        CHECK_REL(metric(&v, "lateral_acceleration_deadband_g", 0.0, arg),
                  q.ay_deadband_mps2 / G, 1e-14);
        CHECK_REL(metric(&v, "torque_deadband_deg", 0.0, arg), q.torque_deadband_rad / DEG,
                  1e-14);
        CHECK_REL(metric(&v, "steering_hysteresis_deg", 0.0, arg), q.hysteresis_rad / DEG, 1e-14);
        CHECK(q.torque_01g_nm > 0.0 && q.torque_at_0g_nm > 0.0); /* the values are live */
    }
    /* A linear design by hand: the Buick with a ratio of 18.5 has the 2-DOF sensitivity
     * ay/SWA = U^2/((L + K U^2) N) at every ay, with K = m (b Cr - a Cf)/(L Cf Cr). */
    kcs_vehicle w = kcst_buick();
    w.steering.ratio = 18.5;
    const double m = 2045.0, a = 1.488, b = 1.712, L = a + b, cf = 77850.0, cr = 76510.0;
    const double k = m * (b * cr - a * cf) / (L * cf * cr), U = 100.0 / 3.6;
    const double want = U * U / ((L + k * U * U) * 18.5) / G * DEG * 100.0;
    CHECK_REL(metric(&w, "steering_sensitivity_0g_g_per_100deg", 0.0, 0.0), want, 1e-9);
    CHECK_REL(metric(&w, "steering_sensitivity_0_1g_g_per_100deg", 0.0, 0.0), want, 1e-9);
    CHECK_REL(metric(&w, "yaw_rate_gain_deg_per_s_per_deg", 0.0, 0.0), U / ((L + k * U * U) * 18.5),
              1e-9);
}

/* Budget row roll_steer = eps_f Kp (front) and eps_r Kp (rear), K = Df - Dr: so
 * dK/d(eps_f) = Kp and dK/d(eps_r) = -Kp. With K in deg/g and eps in rad/rad, Kp comes
 * out in deg/g: the roll gradient metric. Kp itself does not depend on eps. */
static void test_roll_steer_derivative(void)
{
    static const char *const paths[] = {"front.roll_steer", "rear.roll_steer"};
    const double ays[] = {0.0, 0.3 * G};
    for (size_t i = 0; i < 2; i++) {
        kcs_field_ref f;
        kcs_error e;
        CHECK_OK(kcs_vehicle_field_lookup(&f, paths[i], &e), &e);
        for (size_t j = 0; j < 2; j++) {
            kcs_vehicle v = sedan();
            double eps = kcs_vehicle_field_get(&v, &f), h = 1e-3;
            kcs_vehicle_field_set(&v, &f, eps + h);
            double kp = metric(&v, "K_deg_per_g", ays[j], 0.0);
            kcs_vehicle_field_set(&v, &f, eps - h);
            double km = metric(&v, "K_deg_per_g", ays[j], 0.0);
            double roll = metric(&v, "roll_gradient_deg_per_g", ays[j], 0.0);
            CHECK(roll > 1.0);
            CHECK_REL((kp - km) / (2.0 * h), i == 0 ? roll : -roll, 1e-7);
        }
    }
}

/* The budget rows as metrics, by hand. Seed 000's Buick has axle stiffnesses only, so its
 * only rows are the tyre rows m_f/Cf and m_r/Cr (m_f = m b/L): front share Df/K, rear
 * share -Dr/K. The sedan's roll steer rows are eps_i Kp with Kp from hand_roll.h; the
 * signed shares of all rows add up to K, 100 %. */
static void test_budget_row_metrics(void)
{
    kcs_vehicle v = kcst_buick();
    const double m = 2045.0, a = 1.488, b = 1.712, L = a + b, cf = 77850.0, cr = 76510.0;
    const double df = m * b / L / cf, dr = m * a / L / cr, k = df - dr;
    CHECK_REL(metric(&v, "budget_front_tyre_deg_per_g", 0.0, 0.0), df / DEG * G, 1e-12);
    CHECK_REL(metric(&v, "budget_rear_tyre_deg_per_g", 0.0, 0.0), dr / DEG * G, 1e-12);
    CHECK_REL(metric(&v, "budget_front_tyre_share_pct", 0.0, 0.0), 100.0 * df / k, 1e-12);
    CHECK_REL(metric(&v, "budget_rear_tyre_share_pct", 0.0, 0.0), -100.0 * dr / k, 1e-12);
    CHECK(metric(&v, "budget_front_roll_steer_deg_per_g", 0.0, 0.0) == 0.0);

    kcs_vehicle s = sedan();
    const double kp = hand_roll_gradient(&s) / DEG * G; /* deg/g */
    const double kd = metric(&s, "K_deg_per_g", 0.0, 0.0);
    CHECK_REL(metric(&s, "budget_front_roll_steer_deg_per_g", 0.0, 0.0), 0.0417 * kp, 1e-9);
    CHECK_REL(metric(&s, "budget_rear_roll_steer_deg_per_g", 0.0, 0.0), -0.0483 * kp, 1e-9);
    CHECK_REL(metric(&s, "budget_front_roll_steer_share_pct", 0.0, 0.0), 100.0 * 0.0417 * kp / kd,
              1e-9);
    /* rear roll steer -eps_r Kp adds to K: a positive share */
    CHECK_REL(metric(&s, "budget_rear_roll_steer_share_pct", 0.0, 0.0), 100.0 * 0.0483 * kp / kd,
              1e-9);
    static const char *const rows[] = {
        "tyre", "load_transfer", "roll_steer", "roll_camber", "lateral_force_steer",
        "lateral_force_camber", "aligning_torque_shift", "aligning_torque_steer",
        "aligning_torque_camber", "steering_compliance"};
    for (size_t j = 0; j < 2; j++) {
        const double ay = j ? 0.4 * G : 0.0;
        double sum = 0.0;
        for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++)
            for (int rear = 0; rear < 2; rear++) {
                char name[96];
                snprintf(name, sizeof name, "budget_%s_%s_share_pct", rear ? "rear" : "front", rows[i]);
                sum += metric(&s, name, ay, 0.0);
            }
        CHECK_REL(sum, 100.0, 1e-9);
    }
    /* Listed: no (compare shows the rows); known to lookup, with did-you-mean. */
    for (size_t i = 0; i < kcs_metric_count(); i++)
        CHECK(strncmp(kcs_metric_at(i)->name, "budget_", 7) != 0);
    const kcs_metric *mm;
    kcs_error e;
    CHECK_STATUS(kcs_metric_lookup(&mm, "budget_front_roll_stear_deg_per_g", &e), KCS_EINVAL, NULL);
    CHECK_STR(e.message, "unknown metric 'budget_front_roll_stear_deg_per_g'; did you mean "
                         "'budget_front_roll_steer_deg_per_g'?");
}

/* Lateral load transfer distribution of the sedan at 0 g, by hand (no unsprung masses):
 * per wheel, axle i carries (Kphi_i Kp + m_i h_i) ay / t_i, elastic through its roll
 * stiffness and geometric through its roll centre; LLTD = front / (front + rear) on the
 * force basis (per wheel: the two axles have two wheels each). */
static void test_load_transfer_distribution(void)
{
    kcs_vehicle v = sedan();
    const double kp = hand_roll_gradient(&v), L = v.a_m + v.b_m;
    const double mf = v.mass_kg * v.b_m / L, mr = v.mass_kg * v.a_m / L;
    const double f = (v.front.roll_stiffness_nm_per_rad * kp + mf * v.front.roll_centre_height_m) /
                     v.front.track_m;
    const double r = (v.rear.roll_stiffness_nm_per_rad * kp + mr * v.rear.roll_centre_height_m) /
                     v.rear.track_m;
    CHECK_REL(metric(&v, "load_transfer_distribution_front_pct", 0.0, 0.0), 100.0 * f / (f + r),
              1e-9);
    /* Buick: no track, no load transfer, so no distribution (NaN, KCS_OK). */
    kcs_vehicle b = kcst_buick();
    CHECK(isnan(metric(&b, "load_transfer_distribution_front_pct", 0.0, 0.0)));
}

/* The harness's Magic-Formula vehicle: axle stiffness C = c1 Fz and a load-independent
 * mu, so both wheels of an axle peak at the same slip and the axle gives exactly mu m_i g:
 * the limit ay is min(mu_f, mu_r) g, on the axle with the lower mu. The axle stiffnesses
 * of the plain vehicle are cleared, as this test has always had them. */
static kcs_vehicle mf_plain(double mu_f, double mu_r)
{
    kcs_vehicle v = kcst_mf_plain(mu_f, mu_r);
    v.front.axle_cornering_stiffness_n_per_rad = 0.0;
    v.rear.axle_cornering_stiffness_n_per_rad = 0.0;
    return v;
}

static void test_limit_metrics(void)
{
    kcs_vehicle v = mf_plain(0.873, 0.931);
    CHECK_REL(metric(&v, "limit_ay_g", 0.0, 100.0 / 3.6), 0.873, 1e-9);
    CHECK(metric(&v, "limit_axle", 0.0, 100.0 / 3.6) == 0.0); /* front: plough */
    v = mf_plain(0.947, 0.911);
    CHECK_REL(metric(&v, "limit_ay_g", 0.0, 60.0 / 3.6), 0.911, 1e-9);
    CHECK(metric(&v, "limit_axle", 0.0, 60.0 / 3.6) == 1.0); /* rear: spin */
    /* Both from one sweep in a set, as kcs_spec_eval asks for them. */
    const kcs_metric *ms[2];
    CHECK_OK(kcs_metric_lookup(&ms[0], "limit_ay_g", NULL), NULL);
    CHECK_OK(kcs_metric_lookup(&ms[1], "limit_axle", NULL), NULL);
    double x[2];
    kcs_metric_args a = {0.0, 0.0, 0.0, 0.0};
    CHECK(kcs_metric__eval_set(x, ms, 2, &v, &a, NULL) == 0);
    CHECK_REL(x[0], 0.911, 1e-9);
    CHECK(x[1] == 1.0);
    /* Linear tyres: no limit, none (NaN), not an error. */
    kcs_vehicle b = kcst_buick();
    CHECK(isnan(metric(&b, "limit_ay_g", 0.0, 0.0)));
    CHECK(isnan(metric(&b, "limit_axle", 0.0, 0.0)));
}

/* The step steer of seed 000's Buick, integrated here by classical RK4 (dt 0.1 ms) from the
 * 2-DOF equations with its axle stiffnesses:
 *   m (v' + U r) = Ff + Fr,  Iz r' = a Ff - b Fr,
 *   Ff = Cf (delta - (v + a r)/U),  Fr = Cr (b r - v)/U,  ay = v' + U r,
 * the 90 % times interpolated linearly, the overshoot from the largest sampled r. */
static void hand_step(double U, double out[3])
{
    const double m = 2045.0, iz = 5428.0, a = 1.488, b = 1.712, cf = 77850.0, cr = 76510.0;
    const double L = a + b, K = m * (b * cr - a * cf) / (L * cf * cr), delta = 1.0 * DEG;
    const double r_ss = U / (L + K * U * U) * delta, ay_ss = U * r_ss;
    double x[2] = {0.0, 0.0}, t = 0.0, h = 1e-4, r_max = 0.0;
    double t_r = (double)NAN, t_ay = (double)NAN, prev_r = 0.0, prev_ay = 0.0;
    for (int i = 0; i < 50000; i++) {
        double k[4][2], y[2];
        for (int j = 0; j < 4; j++) {
            const double c = j == 0 ? 0.0 : j == 3 ? 1.0 : 0.5;
            y[0] = x[0] + (j ? c * h * k[j - 1][0] : 0.0);
            y[1] = x[1] + (j ? c * h * k[j - 1][1] : 0.0);
            double ff = cf * (delta - (y[0] + a * y[1]) / U), fr = cr * (b * y[1] - y[0]) / U;
            k[j][0] = (ff + fr) / m - U * y[1];
            k[j][1] = (a * ff - b * fr) / iz;
        }
        x[0] += h / 6.0 * (k[0][0] + 2.0 * k[1][0] + 2.0 * k[2][0] + k[3][0]);
        x[1] += h / 6.0 * (k[0][1] + 2.0 * k[1][1] + 2.0 * k[2][1] + k[3][1]);
        t += h;
        double ff = cf * (delta - (x[0] + a * x[1]) / U), fr = cr * (b * x[1] - x[0]) / U;
        double r = x[1], ay = (ff + fr) / m;
        if (isnan(t_r) && r >= 0.9 * r_ss)
            t_r = t - h * (r - 0.9 * r_ss) / (r - prev_r);
        if (isnan(t_ay) && ay >= 0.9 * ay_ss)
            t_ay = t - h * (ay - 0.9 * ay_ss) / (ay - prev_ay);
        r_max = r > r_max ? r : r_max;
        prev_r = r;
        prev_ay = ay;
    }
    out[0] = t_r;
    out[1] = t_ay;
    out[2] = r_max > r_ss ? 100.0 * (r_max - r_ss) / r_ss : 0.0;
}

static void test_step_metrics(void)
{
    kcs_vehicle v = kcst_buick();
    const double speeds[] = {20.0, 35.0};
    for (size_t i = 0; i < 2; i++) {
        double want[3];
        hand_step(speeds[i], want);
        CHECK(want[2] > 0.0);
        CHECK_ABS(metric(&v, "yaw_rate_response_time_s", 0.0, speeds[i]), want[0], 2e-3);
        CHECK_ABS(metric(&v, "lateral_acceleration_response_time_s", 0.0, speeds[i]), want[1], 2e-3);
        CHECK_ABS(metric(&v, "yaw_rate_overshoot_pct", 0.0, speeds[i]), want[2], 0.05);
    }
    /* Above the critical speed of an oversteering car there is no step response: none. */
    v.rear.axle_cornering_stiffness_n_per_rad = 50000.0;
    CHECK(isnan(metric(&v, "yaw_rate_overshoot_pct", 0.0, 60.0)));
}

/* The steering-system and frequency-response metrics: the set evaluation (kcs_spec_eval's
 * path) gives what kcs_metric_eval gives, the frequency is an argument (0 = 1 Hz), and the
 * SWA gradient of the K&C sedan is N (L/U^2 + K) with K the budget metric. */
static void test_steer_and_phase_metrics(void)
{
    kcs_vehicle v = sedan();
    static const char *const names[] = {"swa_gradient_deg_per_g", "steering_wheel_torque_Nm",
                                        "yaw_rate_phase_lag_deg",
                                        "lateral_acceleration_phase_lag_deg", "K_deg_per_g"};
    const kcs_metric *ms[5];
    for (size_t i = 0; i < 5; i++)
        CHECK_OK(kcs_metric_lookup(&ms[i], names[i], NULL), NULL);
    const double U = 30.0, ay = 0.3 * G;
    kcs_metric_args a = {ay, U, 0.0, 2.0};
    double set[5], one;
    CHECK(kcs_metric__eval_set(set, ms, 5, &v, &a, NULL) == 0);
    for (size_t i = 0; i < 5; i++) {
        CHECK_OK(kcs_metric_eval(&one, ms[i], &v, &a, NULL), NULL);
        CHECK(one == set[i]);
        CHECK(isfinite(one));
    }
    const double L = v.a_m + v.b_m;
    CHECK_REL(set[0], v.steering.ratio * (L / (U * U) * (180.0 / PI) * G + set[4]), 1e-12);
    /* The torque rises with ay and is 0 at 0 g; a lag at 2 Hz exceeds the one at 1 Hz. */
    CHECK(set[1] > 0.0 && metric(&v, "steering_wheel_torque_Nm", 0.0, U) == 0.0);
    double lag1;
    a.frequency_hz = 0.0;
    CHECK_OK(kcs_metric_eval(&lag1, ms[2], &v, &a, NULL), NULL);
    a.frequency_hz = 1.0;
    CHECK_OK(kcs_metric_eval(&one, ms[2], &v, &a, NULL), NULL);
    CHECK(lag1 == one && lag1 > 0.0 && lag1 < set[2]);
    kcs_error e;
    a.frequency_hz = -1.0;
    CHECK(kcs_metric_eval(&one, ms[2], &v, &a, &e) == KCS_EINVAL);
    CHECK_STR(e.message, "yaw_rate_phase_lag_deg: the frequency must be >= 0 and finite");
    CHECK(kcs_metric__eval_set(set, ms, 5, &v, &a, NULL) == 5);
    /* Without a steering ratio the steering-wheel metrics are errors at steering.ratio. */
    kcs_vehicle b = kcst_buick();
    b.steering.ratio = 0.0;
    b.steering.rack_gain_m_per_rad = 0.0;
    CHECK(kcs_metric_eval(&one, ms[0], &b, NULL, &e) == KCS_EINVAL);
    CHECK_STR(e.message, "swa_gradient_deg_per_g needs a steering ratio (steering.ratio, or "
                         "steering_arm with rack_c_factor)");
    CHECK(kcs_metric_eval(&one, ms[1], &b, NULL, &e) == KCS_EINVAL);
}

/*
 * Valve-curve knots as fields, by hand on the curve p = [0, 0.05, 0.3, 1.0, 2.6, 5.4, 8.6]
 * MPa at 0..6 N*m (h = 1 N*m). Increments: knot 2's is 0.25 MPa; setting it to 0.35 raises
 * knots 2..6 by 0.1. Convex rises: knot 3's is (1.0 - 0.3) - (0.3 - 0.05) = 0.45 MPa; setting
 * it to 0.65 raises knot j >= 3 by 0.2 (j - 2): 1.2, 3.0, 6.0, 9.4. The others keep their
 * values whatever the order of setting.
 */
static void test_valve_fields(void)
{
    kcs_vehicle v;
    memset(&v, 0, sizeof v);
    const double p0[] = {0, 0.05, 0.3, 1.0, 2.6, 5.4, 8.6};
    kcs_curve *c = &v.steering.valve_curve;
    c->n = 7;
    for (size_t k = 0; k < 7; k++) {
        c->x[k] = (double)k;
        c->y[k] = p0[k] * 1e6;
    }
    kcs_curve_prepare_odd(c);
    kcs_field_ref f2, f3, g3, g5;
    kcs_error e;
    CHECK_OK(kcs_vehicle_valve_field(&f2, &v, -1, 2, KCS_FIELD_VALVE_INCREMENT, &e), &e);
    CHECK_OK(kcs_vehicle_valve_field(&f3, &v, -1, 3, KCS_FIELD_VALVE_INCREMENT, &e), &e);
    CHECK_OK(kcs_vehicle_valve_field(&g3, &v, -1, 3, KCS_FIELD_VALVE_CONVEX, &e), &e);
    CHECK_OK(kcs_vehicle_valve_field(&g5, &v, -1, 5, KCS_FIELD_VALVE_CONVEX, &e), &e);
    CHECK_STR(f2.path, "steering.valve_curve.pressure");
    CHECK_REL(kcs_vehicle_field_get(&v, &f2), 0.25e6, 1e-12);
    CHECK_REL(kcs_vehicle_field_get(&v, &g3), 0.45e6, 1e-12);
    kcs_vehicle w = v;
    kcs_vehicle_field_set(&w, &f2, 0.35e6);
    for (size_t k = 0; k < 7; k++)
        CHECK_ABS(w.steering.valve_curve.y[k], (p0[k] + (k >= 2 ? 0.1 : 0.0)) * 1e6, 1e-6);
    CHECK_REL(kcs_vehicle_field_get(&w, &f3), 0.7e6, 1e-12);
    CHECK_REL(kcs_curve_eval_odd(&w.steering.valve_curve, 2.0, NULL), 0.4e6, 1e-12);
    w = v;
    const double g5_before = kcs_vehicle_field_get(&w, &g5);
    kcs_vehicle_field_set(&w, &g3, 0.65e6);
    const double want[] = {0, 0.05, 0.3, 1.2, 3.0, 6.0, 9.4};
    for (size_t k = 0; k < 7; k++)
        CHECK_ABS(w.steering.valve_curve.y[k], want[k] * 1e6, 1e-6);
    CHECK_REL(kcs_vehicle_field_get(&w, &g5), g5_before, 1e-9);
    CHECK(kcs_vehicle_valve_field(&f2, &v, -1, 7, KCS_FIELD_VALVE_INCREMENT, &e) == KCS_EINVAL);
    CHECK_STR(e.message, "knot 7 of a 7-point valve curve does not exist (1 to 6)");
    CHECK(kcs_vehicle_valve_field(&f2, &v, 0, 1, KCS_FIELD_VALVE_INCREMENT, &e) == KCS_EINVAL);
    CHECK_STR(e.message, "steering.valve_curves[0] does not exist: the design gives no steering.valve_curves");
}

int main(void)
{
    static const kcst_case cases[] = {
        {"valve-curve knots as fields: increments and convex rises, by hand", test_valve_fields},
        {"field lookup: scalar keys, units, scales, ranges", test_field_lookup_good},
        {"field lookup: non-numeric and unknown paths (exact messages)", test_field_lookup_bad},
        {"field get/set: SI round trip, one member each; a keeps b", test_field_round_trip},
        {"metric table: listing and lookup", test_metric_listing},
        {"metric lookup: did-you-mean; eval argument errors", test_metric_unknown},
        {"seed 000 Buick: budget and 2-DOF metrics by hand", test_buick_by_hand},
        {"oversteer: critical speed, NaN where a metric does not exist", test_oversteer},
        {"K&C sedan: budget and 2-DOF metrics equal the modules'", test_sedan_budget_and_modes},
        {"K&C sedan: on-centre metrics equal kcs_oncentre_quasi_static's", test_sedan_oncentre},
        {"dK/d roll_steer = +-roll gradient (finite difference)", test_roll_steer_derivative},
        {"budget rows and their shares of K by hand", test_budget_row_metrics},
        {"lateral load transfer distribution by hand", test_load_transfer_distribution},
        {"step steer: response times and overshoot vs an RK4 integration", test_step_metrics},
        {"limit ay and limiting axle: min(mu_f, mu_r) g closed form", test_limit_metrics},
        {"swa gradient, torque, phase lags: set = single, frequency argument", test_steer_and_phase_metrics},
        {NULL, NULL},
    };
    return kcst_run(cases);
}
