/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the traction rows (src/budget_traction.c), the steady solve at ax != 0
 * (src/solve.c) and the g-g diagram (src/traction_gg.c). The rows are derived by hand
 * here for vehicles simple enough to write the whole compliance down (docs/traction.md);
 * the bundled designs are checked against the numerical solve and for the signs the
 * texts give (FWD ploughs under power, RWD loosens, front-biased braking loosens the rear).
 */
#include <math.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include <kcsteer/kcsteer.h>

#include "kcstest.h"

#define G 9.80665
#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define U_DEG_G (180.0 / PI * G) /* rad/(m/s^2) -> deg/g */

/* Two load-independent axles, no trail, no K&C, no steering: Df = m_f/C_f exactly. */
static kcs_vehicle simple_vehicle(kcs_drive_layout layout)
{
    kcs_vehicle v;
    memset(&v, 0, sizeof v);
    v.mass_kg = 1000.0;
    v.yaw_inertia_kgm2 = 1500.0;
    v.a_m = 1.35;
    v.b_m = 1.15;
    v.cg_height_m = 0.5;
    v.roll.gradient_rad_per_mps2 = -1.0;
    v.roll.stiffness_distribution_front = -1.0;
    v.front.axle_cornering_stiffness_n_per_rad = 53000.0;
    v.rear.axle_cornering_stiffness_n_per_rad = 60000.0;
    v.drive.layout = layout;
    v.drive.brake_front_share = 0.7;
    return v;
}

/*
 * FWD at ax = 0.2 g, mu = 1 (the default). By hand:
 *   W_f = m g b/L - m ax h/L = 4511.059 - 392.266 = 4118.793 N, Fx_f = m ax = 1961.33 N,
 *   g_f = sqrt(1 - (Fx_f/W_f)^2); a constant stiffness feels no load transfer (row 0);
 *   combined_slip = m_f/(g_f C_f) - m_f/C_f (m_f = m b/L = 460 kg);
 *   the front tyres give m_f ay - Fx_f delta, so at constant radius
 *   K = (m_f/(g_f C_f) - m_r/C_r)/(1 + Fx_f/(g_f C_f)), tractive_lateral = -Fx_f K/(g_f C_f).
 */
static void test_fwd_by_hand(void)
{
    kcs_vehicle v = simple_vehicle(KCS_DRIVE_FWD);
    const double ax = 0.2 * G, m = 1000.0, mf = 460.0, mr = 540.0;
    const double wf = m * G * 1.15 / 2.5 - m * ax * 0.5 / 2.5, fx = m * ax;
    CHECK_REL(wf, 4118.793, 1e-6);
    const double gf = sqrt(1.0 - (fx / wf) * (fx / wf));
    const double cf = 53000.0 * gf, cr = 60000.0;
    const double k = (mf / cf - mr / cr) / (1.0 + fx / cf);
    kcs_budget b;
    kcs_error e;
    CHECK_OK(kcs_budget_compute_ax(&b, &v, 0.0, ax, KCS_REFERENCE_SPEED_MPS, &e), &e);
    CHECK_ABS(b.traction_front[KCS_TROW_LONGITUDINAL_LOAD_TRANSFER], 0.0, 1e-18);
    CHECK_REL(b.traction_front[KCS_TROW_COMBINED_SLIP], mf / cf - mf / 53000.0, 1e-12);
    CHECK_ABS(b.traction_rear[KCS_TROW_COMBINED_SLIP], 0.0, 1e-18);
    CHECK_REL(b.traction_front[KCS_TROW_TRACTIVE_LATERAL], -fx * k / cf, 1e-12);
    CHECK_ABS(b.traction_rear[KCS_TROW_TRACTIVE_LATERAL], 0.0, 1e-18);
    CHECK_REL(b.k_rad_per_mps2, k, 1e-12);
    /* The ten rows do not move with ax. */
    kcs_budget b0;
    CHECK_OK(kcs_budget_compute_ax(&b0, &v, 0.0, 0.0, KCS_REFERENCE_SPEED_MPS, &e), &e);
    CHECK(memcmp(b.front, b0.front, sizeof b.front) == 0);
    CHECK(memcmp(b.rear, b0.rear, sizeof b.rear) == 0);
    kcs_reconcile rc;
    CHECK_OK(kcs_reconcile_budget(&rc, &v, &b, 100.0, &e), &e);
    CHECK(rc.residual < 1e-9);
    CHECK_REL(rc.k_numeric_rad_per_mps2, k, 1e-8);
}

/*
 * RWD with C(Fz) = 2 (c1 Fz + c2 Fz^2) per axle, at ax = 0.3 g, ay = 0:
 *   longitudinal_transfer_i = m_i/C(W_i'/2) - m_i/C(W_i/2),
 *   combined_slip_r = m_r/(g_r C(W_r'/2)) - m_r/C(W_r'/2), g_r = sqrt(1 - (m ax/(mu W_r'))^2),
 *   no front force, no tractive_lateral.
 * Braking at -0.3 g with 70 % front: both axles get an ellipse loss and the front
 * tractive_lateral K/(1 + Fx_f/C_f) with Fx_f = -0.7 m 0.3 g < 0.
 */
static void test_rwd_load_sensitive_by_hand(void)
{
    kcs_vehicle v = simple_vehicle(KCS_DRIVE_RWD);
    const double c1 = 0.28 / DEG, c2 = -1.2e-5 / DEG;
    kcs_axle *ax2[2] = {&v.front, &v.rear};
    for (int i = 0; i < 2; i++) {
        ax2[i]->axle_cornering_stiffness_n_per_rad = 0.0;
        ax2[i]->stiffness_model = KCS_STIFFNESS_COEFF;
        ax2[i]->cornering_c1_per_rad = c1;
        ax2[i]->cornering_c2_per_rad_n = c2;
        ax2[i]->friction = 1.1;
    }
    const double m = 1000.0, mi[2] = {460.0, 540.0}, L = 2.5;
#define C_AXLE(w) (2.0 * (c1 * 0.5 * (w) + c2 * 0.25 * (w) * (w)))
    for (int sgn = 1; sgn >= -1; sgn -= 2) {
        const double ax = sgn * 0.3 * G;
        const double w0[2] = {m * G * 1.15 / L, m * G * 1.35 / L};
        const double dw = m * ax * 0.5 / L, w[2] = {w0[0] - dw, w0[1] + dw};
        const double share = sgn > 0 ? 0.0 : 0.7;
        const double fx[2] = {share * m * ax, (1.0 - share) * m * ax};
        kcs_budget b;
        kcs_error e;
        CHECK_OK(kcs_budget_compute_ax(&b, &v, 0.0, ax, KCS_REFERENCE_SPEED_MPS, &e), &e);
        const double *rows[2] = {b.traction_front, b.traction_rear};
        double d[2];
        for (int i = 0; i < 2; i++) {
            const double c = C_AXLE(w[i]), g = sqrt(1.0 - pow(fx[i] / (1.1 * w[i]), 2));
            CHECK_REL(rows[i][KCS_TROW_LONGITUDINAL_LOAD_TRANSFER], mi[i] / c - mi[i] / C_AXLE(w0[i]),
                      1e-11);
            if (fx[i] == 0.0)
                CHECK_ABS(rows[i][KCS_TROW_COMBINED_SLIP], 0.0, 1e-18);
            else
                CHECK_REL(rows[i][KCS_TROW_COMBINED_SLIP], mi[i] / (g * c) - mi[i] / c, 1e-11);
            d[i] = mi[i] / (g * c);
        }
        const double cf = C_AXLE(w[0]) * sqrt(1.0 - pow(fx[0] / (1.1 * w[0]), 2));
        const double k = (d[0] - d[1]) / (1.0 + fx[0] / cf);
        CHECK_REL(b.k_rad_per_mps2, k, 1e-11);
        CHECK_REL(b.traction_front[KCS_TROW_TRACTIVE_LATERAL] + 1.0, 1.0 - fx[0] * k / cf, 1e-14);
    }
#undef C_AXLE
}

/*
 * The patch moment: each front wheel's Fx_f/2 acts on the patch moved (Y/2)/k_lat, so the
 * rack sees 2 (Fx_f/2)(Y/2)/k_lat = Fx_f Y/(2 k_lat) and the wheels steer out of the turn
 * by that over the steering stiffness K_ss: with dY/dA = m_f the row is
 * Fx_f m_f/(2 k_lat K_ss). k_lat 190 N/mm, K_ss 416 N*m/deg, FWD at 0.1 g.
 */
static void test_aligning_by_hand(void)
{
    kcs_vehicle v = simple_vehicle(KCS_DRIVE_FWD);
    v.front.tyre_lateral_stiffness_n_per_m = 190e3;
    v.steering.stiffness_nm_per_rad = 416.0 / DEG;
    v.steering.caster_trail_m = 0.02;
    const double fx = 1000.0 * 0.1 * G, kss = 416.0 / DEG;
    kcs_budget b;
    kcs_error e;
    CHECK_OK(kcs_budget_compute_ax(&b, &v, 0.0, 0.1 * G, KCS_REFERENCE_SPEED_MPS, &e), &e);
    const double want = fx * 460.0 / (2.0 * 190e3 * kss);
    CHECK_REL(b.traction_front[KCS_TROW_TRACTIVE_ALIGNING], want, 1e-12);
    CHECK(want * U_DEG_G > 0.005 && want * U_DEG_G < 0.05); /* understeer, a few 0.01 deg/g */
    kcs_reconcile rc;
    CHECK_OK(kcs_reconcile_budget(&rc, &v, &b, 100.0, &e), &e);
    CHECK(rc.residual < 1e-9);
}

/* ax = 0 is today's budget, bit for bit, on every bundled design with a drive. */
static void test_ax_zero_is_today(void)
{
    const char *files[] = {"designs/sedan.yaml", "designs/coupe-rwd.yaml", "designs/sedan-nonlinear.yaml"};
    for (size_t i = 0; i < 3; i++) {
        LOAD_OR_RETURN(d, v, files[i]);
        for (double ay = 0.0; ay < 0.45 * G; ay += 0.2 * G) {
            kcs_budget a, b;
            kcs_error e;
            memset(&a, 0x5a, sizeof a);
            CHECK_OK(kcs_budget_compute_at(&a, v, ay, 20.0, &e), &e);
            CHECK_OK(kcs_budget_compute_ax(&b, v, ay, 0.0, 20.0, &e), &e);
            CHECK(memcmp(&a, &b, sizeof a) == 0);
        }
        kcs_design_free(d);
    }
}

/* Against the numerical solve at A = 0 on a long radius (docs/traction.md), both signs.
 * kcs_budget_compute_ax() evaluates at F_i A, steer 0: the sedan's driveshafts pull the
 * straight-running state off it (the assist is steep about zero torque), so here the sedan
 * runs without them; with them the rows at the solve's steer reconcile
 * (test_torque_steer_reconcile_sedan). */
static void test_reconcile_designs(void)
{
    const char *files[] = {"designs/sedan.yaml", "designs/coupe-rwd.yaml"};
    for (size_t i = 0; i < 2; i++) {
        LOAD_OR_RETURN(d, v0, files[i]);
        kcs_vehicle plain = *v0;
        plain.drive.shaft_length_left_m = plain.drive.shaft_length_right_m = 0.0;
        const kcs_vehicle *v = &plain;
        for (int k = -3; k <= 3; k++) {
            if (k == 0)
                continue;
            kcs_budget b;
            kcs_reconcile rc;
            kcs_error e;
            CHECK_OK(kcs_budget_compute_ax(&b, v, 0.0, 0.1 * k * G, KCS_REFERENCE_SPEED_MPS, &e), &e);
            CHECK_OK(kcs_reconcile_budget(&rc, v, &b, 1e4, &e), &e);
            CHECK(rc.residual < 1e-6);
            CHECK(rc.residual_df < 1e-6 && rc.residual_dr < 1e-6);
        }
        kcs_design_free(d);
    }
}

/* The turn at (@p ay, @p ax) on radius @p R solved at the reference speed, its budget at the
 * solve's steer and that budget reconciled; a check (at @p file:@p line) for each step. */
static void reconcile_turn_at(kcs_budget *b, kcs_reconcile *rc, const kcs_vehicle *v, double ay,
                              double ax, double R, const char *file, int line)
{
    kcs_reconcile_turn t;
    kcs_error e;
    const double u = KCS_REFERENCE_SPEED_MPS;
    kcst_check_status(kcs_reconcile_solve_turn_ax(&t, v, ay, ax, R, u, &e), KCS_OK, &e, file,
                      line, "kcs_reconcile_solve_turn_ax");
    kcst_check_status(kcs_budget_compute_ax_turn(b, v, ay, ax, t.steer_rad, u, &e), KCS_OK, &e,
                      file, line, "kcs_budget_compute_ax_turn");
    kcst_check_status(kcs_reconcile_budget(rc, v, b, R, &e), KCS_OK, &e, file, line,
                      "kcs_reconcile_budget");
}
#define RECONCILE_TURN(b, rc, v, ay, ax, R) \
    reconcile_turn_at((b), (rc), (v), (ay), (ax), (R), __FILE__, __LINE__)

/* At ay > 0 with Fx_f != 0: the rows at the solve's own axle forces (F_f A - kf Fx_f delta)
 * reconcile to the ax = 0 standard; sedan FWD under power and braking, 0.1 to 0.5 g. */
static void test_reconcile_turn_ay(void)
{
    LOAD_OR_RETURN(d, v, "designs/sedan.yaml");
    const double axs[2] = {0.2 * G, -0.3 * G}, R = 1e4;
    for (int i = 0; i < 2; i++)
        for (int k = 1; k <= 5; k++) {
            const double ay = 0.1 * k * G;
            kcs_budget b;
            kcs_reconcile rc;
            RECONCILE_TURN(&b, &rc, v, ay, axs[i], R);
            kcst_note("ax %.1f g ay %.1f g: residual %.3g (df %.3g, dr %.3g)", axs[i] / G, ay / G,
                      rc.residual, rc.residual_df, rc.residual_dr);
            CHECK(rc.residual < 1e-9);
            CHECK(rc.residual_df < 1e-9 && rc.residual_dr < 1e-9);
        }
    kcs_design_free(d);
}

static double k_at(const kcs_vehicle *v, double ax, kcs_budget *b)
{
    kcs_error e;
    CHECK_OK(kcs_budget_compute_ax(b, v, 0.0, ax, KCS_REFERENCE_SPEED_MPS, &e), &e);
    return b->k_rad_per_mps2;
}

/* The layout's own rows: everything but the longitudinal load transfer (all layouts) and
 * the driveshafts' torque steer (a row of the shafts, not of the layout). */
static double layout_share(const kcs_budget *b)
{
    double s = 0.0;
    for (int r = KCS_TROW_COMBINED_SLIP; r < KCS_TROW_TORQUE_STEER; r++)
        s += b->traction_front[r] - b->traction_rear[r];
    return s;
}

static void test_signs_bundled(void)
{
    kcs_budget b0, b;
    {
        LOAD_OR_RETURN(d, v, "designs/sedan.yaml");
        CHECK(v->drive.layout == KCS_DRIVE_FWD);
        const double k0 = k_at(v, 0.0, &b0);
        for (int k = 1; k <= 3; k++) {
            CHECK(k_at(v, 0.1 * k * G, &b) > k0); /* FWD: more understeer under power */
            CHECK(layout_share(&b) > 0.0);
            CHECK(b.traction_front[KCS_TROW_TRACTIVE_LATERAL] < 0.0); /* Fx delta: oversteer */
        }
        k_at(v, -0.3 * G, &b); /* braking, 70 % front: the rear loosens */
        CHECK(b.dr_rad_per_mps2 > b0.dr_rad_per_mps2);
        CHECK(b.k_rad_per_mps2 < b0.k_rad_per_mps2);
        kcs_design_free(d);
    }
    {
        LOAD_OR_RETURN(d, v, "designs/coupe-rwd.yaml");
        CHECK(v->drive.layout == KCS_DRIVE_RWD);
        const double k0 = k_at(v, 0.0, &b0);
        for (int k = 1; k <= 3; k++) {
            k_at(v, 0.1 * k * G, &b);
            CHECK(layout_share(&b) < 0.0); /* RWD: the rear's stiffness loss loosens it */
            CHECK(b.traction_front[KCS_TROW_COMBINED_SLIP] == 0.0);
        }
        CHECK(k_at(v, 0.3 * G, &b) < k0); /* net of the load transfer too, at 0.3 g */
        k_at(v, -0.3 * G, &b);
        CHECK(b.dr_rad_per_mps2 > b0.dr_rad_per_mps2);
        kcs_design_free(d);
    }
}

static void test_missing_inputs(void)
{
    kcs_vehicle v = simple_vehicle(KCS_DRIVE_NONE);
    v.drive.brake_front_share = 0.0;
    kcs_budget b;
    kcs_error e;
    CHECK_STATUS(kcs_budget_compute_ax(&b, &v, 0.0, 0.1 * G, 20.0, &e), KCS_ESCHEMA, &e);
    CHECK_STR(e.key[0], "drive");
    CHECK_STATUS(kcs_budget_compute_ax(&b, &v, 0.0, -0.1 * G, 20.0, &e), KCS_ESCHEMA, &e);
    CHECK_STR(e.key[0], "brakes");
    v.drive.layout = KCS_DRIVE_FWD;
    v.cg_height_m = 0.0;
    CHECK_STATUS(kcs_budget_compute_ax(&b, &v, 0.0, 0.1 * G, 20.0, &e), KCS_ESCHEMA, &e);
    CHECK_STR(e.key[0], "vehicle.cg_height");
    /* More than the front can transmit: m 0.5 g on W_f' < 4.5 kN with mu 1. */
    v.cg_height_m = 0.5;
    CHECK_STATUS(kcs_budget_compute_ax(&b, &v, 0.0, 0.5 * G, 20.0, &e), KCS_EINFEASIBLE, &e);
}

/* simple_vehicle(@p drive) on 1.5 m tracks with roll stiffnesses 1300 (front) and @p rear_roll
 * N*m/deg and Magic-Formula tyres of shape 1.3 with a cornering coefficient (0.2 front,
 * @p rear_c1 rear, 1/deg), peak friction 1 front and @p rear_mu rear, and the pneumatic
 * trails @p trail_f and @p trail_r (m). */
static kcs_vehicle mf_vehicle(kcs_drive_layout drive, double rear_roll, double rear_c1,
                              double rear_mu, double trail_f, double trail_r)
{
    kcs_vehicle v = simple_vehicle(drive);
    v.front.track_m = v.rear.track_m = 1.5;
    v.front.roll_stiffness_nm_per_rad = 1300.0 / DEG;
    v.rear.roll_stiffness_nm_per_rad = rear_roll / DEG;
    kcs_axle *axes[2] = {&v.front, &v.rear};
    for (int i = 0; i < 2; i++) {
        axes[i]->axle_cornering_stiffness_n_per_rad = 0.0;
        axes[i]->stiffness_model = KCS_STIFFNESS_COEFF;
        axes[i]->cornering_c1_per_rad = (i ? rear_c1 : 0.2) / DEG;
        axes[i]->magic_formula.enabled = 1;
        axes[i]->magic_formula.peak_friction = i ? rear_mu : 1.0;
        axes[i]->pneumatic_trail_m = i ? trail_r : trail_f;
        axes[i]->magic_formula.shape = 1.3;
    }
    return v;
}

/*
 * g-g of the simple vehicle with the sweep's saturating tyres (Magic Formula, cornering
 * stiffness proportional to the load, load-independent mu = 1, no camber thrust) and no
 * trails, by hand (the g-g is the envelope of the sweep's steady states, docs/traction.md):
 *   pure ay:    each axle needs m_i ay and has sum_w mu Fz_w = mu m_i g: ay = mu g (both);
 *   pure ax:    a straight line (the path's curvature ay/U^2 is 0): no lateral force, so
 *               the limit is where the driven or braked axle cannot transmit its Fx_i:
 *   FWD power:  m ax = mu (m g b/L - m ax h/L)  =>  ax = mu g (b/L)/(1 + mu h/L);
 *   braking:    front 0.7 m |ax| = mu (W_f + m |ax| h/L) => |ax| = mu g (b/L)/(0.7 - mu h/L),
 *               rear 0.3 m |ax| = mu (W_r - m |ax| h/L)  => |ax| = mu g (a/L)/(0.3 + mu h/L);
 *               the smaller limits: the front, 0.92 g against 1.08 g for the rear.
 */
static void test_gg_by_hand(void)
{
    kcs_vehicle v = mf_vehicle(KCS_DRIVE_FWD, 800.0, 0.2, 1.0, 0.0, 0.0);
    kcs_gg_point p[72];
    kcs_error e;
    CHECK_OK(kcs_gg_compute(p, 72, &v, &e), &e);
    CHECK_REL(p[18].ay_mps2, G, 1e-9);
    CHECK_ABS(p[18].ax_mps2, 0.0, 1e-12);
    CHECK_REL(p[0].ax_mps2, G * (1.15 / 2.5) / (1.0 + 0.5 / 2.5), 1e-9);
    CHECK(p[0].limiting_axle == 0);
    const double bf = G * (1.15 / 2.5) / (0.7 - 0.5 / 2.5), br = G * (1.35 / 2.5) / (0.3 + 0.5 / 2.5);
    CHECK_REL(-p[36].ax_mps2, fmin(bf, br), 1e-9);
    CHECK(p[36].limiting_axle == (bf < br ? 0 : 1));
    for (int k = 0; k < 72; k++) /* inside the point-mass bound mu g */
        CHECK(hypot(p[k].ax_mps2, p[k].ay_mps2) <= G * (1.0 + 1e-9));
    double ay;
    int axle;
    CHECK_OK(kcs_gg_limit_ay(&ay, &axle, &v, 0.0, &e), &e);
    CHECK_REL(ay, p[18].ay_mps2, 1e-12);
    /* Under power the limit ay falls below mu g, and the driven front saturates. */
    CHECK_OK(kcs_gg_limit_ay(&ay, &axle, &v, 0.2 * G, &e), &e);
    CHECK(ay < 0.99 * G && axle == 0);
}

/*
 * The pure-ay point is the sweep's limit where the constructions coincide: a Magic Formula
 * tyre with a cornering coefficient (C proportional to Fz, so both wheels of an axle peak
 * at the same slip), load-independent mu and no camber thrust. Then the axle's peak force
 * is sum mu Fz_w on either model; the trails make the front's share of m ay differ from m_f.
 */
static void test_gg_matches_sweep(void)
{
    kcs_vehicle v = mf_vehicle(KCS_DRIVE_RWD, 700.0, 0.24, 1.1, 0.03, 0.02);
    v.cg_height_m = 0.35; /* low enough that an axle saturates before a wheel lifts */
    kcs_sweep_options opt = KCS_SWEEP_OPTIONS_INIT;
    opt.ay_step_mps2 = 0.05 * G;
    kcs_sweep_point pts[64];
    kcs_sweep_summary sum;
    kcs_error e;
    CHECK_OK(kcs_sweep_compute(pts, 64, &sum, &v, &opt, &e), &e);
    kcst_note("sweep stop: %s", sum.message);
    CHECK(sum.stop == KCS_SWEEP_STOP_SATURATION);
    kcs_gg_point p[8];
    CHECK_OK(kcs_gg_compute(p, 8, &v, &e), &e);
    kcst_note("sweep limit %.6f g, g-g pure ay %.6f g", sum.limit_ay_mps2 / G, p[2].ay_mps2 / G);
    CHECK_REL(p[2].ay_mps2, sum.limit_ay_mps2, 1e-6);
    /* By hand: the front needs m (b + p_r)/(L + p_r - p_f) ay and has mu_f m g b/L. */
    CHECK_REL(p[2].ay_mps2, G * 1.15 / 2.5 * (2.5 + 0.02 - 0.03) / (1.15 + 0.02), 1e-9);
    CHECK(p[2].limiting_axle == sum.limiting_axle);
}

/* The simple FWD vehicle with driveshafts 3 deg left, 7 deg right (450, 650 mm), a 300 mm
 * wheel radius, a 1.5 m front track, a given roll gradient of 4 deg/g and a steering of
 * 416 N*m/deg (ratio 16, 20 mm caster trail, no assist, no K&C). */
static kcs_vehicle shaft_vehicle(double left_deg, double right_deg)
{
    kcs_vehicle v = simple_vehicle(KCS_DRIVE_FWD);
    v.front.track_m = 1.5;
    v.roll.gradient_rad_per_mps2 = 4.0 * DEG / G;
    v.steering.stiffness_nm_per_rad = 416.0 / DEG;
    v.steering.caster_trail_m = 0.02;
    v.steering.ratio = 16.0;
    v.drive.shaft_angle_left_rad = left_deg * DEG;
    v.drive.shaft_angle_right_rad = right_deg * DEG;
    v.drive.shaft_length_left_m = 0.45;
    v.drive.shaft_length_right_m = 0.65;
    v.drive.drive_wheel_radius_m = 0.30;
    return v;
}

/*
 * Torque steer by hand, FWD at 0.2 g, reference ay 0. Fx_f = m ax = 1961.33 N, so the
 * drive torque per wheel is T = (Fx_f/2) r = 294.1995 N*m. Each shaft at theta gives
 * T sin(theta) about its kingpin; the open differential makes the torques equal, so the
 * rack sees M = T (sin 7 - sin 3) = 294.1995 (0.1218693 - 0.0523360) = 20.4566 N*m toward
 * the right (the larger angle). With the wheel held the road wheels turn M / K_ss =
 * 20.4566 / 23835.5 = 8.5824e-4 rad = 0.04917 deg to the right, and the driver holds
 * M / ratio = 1.2785 N*m (manual steering). In a left turn the body rolls phi = kp ay to
 * the right: the right wheel end rises z = phi t/2 (its angle falls by z/l_R), the left
 * falls (its angle grows by z/l_L), so dM/day = -T kp (t/2) (cos 7/0.65 + cos 3/0.45),
 * and the steer out of the turn is dM/day / K_ss (negative: into the turn, oversteer):
 * kp = 4 deg/g = 7.1190e-3 rad/(m/s^2), dM/day = -294.2 * 7.1190e-3 * 0.75 * (1.52700 +
 * 2.21918) = -5.8845 N*m per m/s^2, row = -5.8845 / 23835.5 = -2.4688e-4 rad/(m/s^2)
 * = -0.13872 deg/g.
 */
static void test_torque_steer_by_hand(void)
{
    kcs_vehicle v = shaft_vehicle(3.0, 7.0);
    const double ax = 0.2 * G, fx = 1000.0 * ax, T = 0.5 * fx * 0.30, kss = 416.0 / DEG;
    CHECK_REL(T, 294.1995, 1e-6);
    const double m0 = T * (sin(7.0 * DEG) - sin(3.0 * DEG));
    CHECK_REL(m0, 20.4566, 1e-5);
    const double kp = 4.0 * DEG / G;
    const double dm = -T * kp * 0.75 * (cos(7.0 * DEG) / 0.65 + cos(3.0 * DEG) / 0.45);
    const double row = dm / kss;
    kcs_budget b, b0;
    kcs_error e;
    CHECK_OK(kcs_budget_compute_ax(&b, &v, 0.0, ax, KCS_REFERENCE_SPEED_MPS, &e), &e);
    CHECK(b.torque_steer_given);
    CHECK_REL(b.traction_front[KCS_TROW_TORQUE_STEER], row, 1e-12);
    /* the numbers above */
    CHECK_REL(b.traction_front[KCS_TROW_TORQUE_STEER] * U_DEG_G, -0.13872, 1e-4);
    CHECK_REL(b.torque_steer_pull_rad, -m0 / kss, 1e-9);
    CHECK_REL(b.torque_steer_pull_rad / DEG, -0.04917, 1e-3);
    CHECK_REL(b.torque_steer_pull_torque_nm, m0 / 16.0, 1e-9);
    /* The row joins Df before the tractive-lateral division: K (1 + S) grows by the row,
     * S = Fx_f (1/(g_f C_f) + arm/K_ss) (the steering compliance per N of front force). */
    kcs_vehicle plain = v;
    plain.drive.shaft_length_left_m = plain.drive.shaft_length_right_m = 0.0;
    CHECK_OK(kcs_budget_compute_ax(&b0, &plain, 0.0, ax, KCS_REFERENCE_SPEED_MPS, &e), &e);
    CHECK(!b0.torque_steer_given && b0.traction_front[KCS_TROW_TORQUE_STEER] == 0.0);
    const double wf = 1000.0 * G * 1.15 / 2.5 - 1000.0 * ax * 0.5 / 2.5;
    const double gf = sqrt(1.0 - (fx / wf) * (fx / wf));
    const double S = fx * (1.0 / (53000.0 * gf) + 0.02 / kss);
    CHECK_REL((b.k_rad_per_mps2 - b0.k_rad_per_mps2) * (1.0 + S), row, 1e-9);
    /* The same model solved numerically agrees. */
    kcs_reconcile rc;
    CHECK_OK(kcs_reconcile_budget(&rc, &v, &b, 100.0, &e), &e);
    kcst_note("torque steer %.5f deg/g, pull %.5f deg, residual %.3g", row * U_DEG_G,
              b.torque_steer_pull_rad / DEG, rc.residual);
    CHECK(rc.residual < 1e-9);
}

/* Signs and absences: the pull goes to the side of the larger joint angle; equal angles
 * and equal lengths give no pull and no row; ax = 0 and braking give neither. */
static void test_torque_steer_signs(void)
{
    kcs_budget b;
    kcs_error e;
    kcs_vehicle v = shaft_vehicle(7.0, 3.0); /* mirror: the left angle is the larger */
    CHECK_OK(kcs_budget_compute_ax(&b, &v, 0.0, 0.2 * G, KCS_REFERENCE_SPEED_MPS, &e), &e);
    CHECK(b.torque_steer_pull_rad > 0.0); /* to the left */
    v = shaft_vehicle(5.0, 5.0);
    v.drive.shaft_length_right_m = 0.45;
    CHECK_OK(kcs_budget_compute_ax(&b, &v, 0.0, 0.2 * G, KCS_REFERENCE_SPEED_MPS, &e), &e);
    CHECK_ABS(b.torque_steer_pull_rad, 0.0, 1e-15);
    /* Equal shafts still steer in roll: both angles move the same way in the moment. */
    CHECK(b.traction_front[KCS_TROW_TORQUE_STEER] < 0.0);
    v = shaft_vehicle(3.0, 7.0);
    CHECK_OK(kcs_budget_compute_ax(&b, &v, 0.0, 0.0, KCS_REFERENCE_SPEED_MPS, &e), &e);
    CHECK(!b.torque_steer_given && b.traction_front[KCS_TROW_TORQUE_STEER] == 0.0 &&
          b.torque_steer_pull_rad == 0.0);
    CHECK_OK(kcs_budget_compute_ax(&b, &v, 0.0, -0.2 * G, KCS_REFERENCE_SPEED_MPS, &e), &e);
    CHECK(!b.torque_steer_given && b.traction_front[KCS_TROW_TORQUE_STEER] == 0.0);
}

/*
 * kcs_budget_compute_ax() takes the K&C slopes at the front wheels' real aligning moment,
 * the driveshafts' moment included. By hand, FWD at ax 0.2 g, reference ay A = 0.3 g, front
 * pneumatic trail p = 10 mm: F_f = m (b + p_r)/(L + p_r - p_f) = 1000 1.15/2.49 kg, each
 * wheel carries F_f A / 2 and the moment p F_f A/2 + M_w, with M_w = (T/2)(sin(7 deg -
 * z/0.65) - sin(3 deg + z/0.45)), T = (Fx_f/2) r, z = kp A t/2 (the wheel ends in roll).
 * A tabulated aligning-torque steer (curved: its slope changes with the moment) makes the
 * aligning_torque_steer row En(mz) p m_f / 2 with En the table's slope at that moment.
 */
static void test_budget_ax_shaft_operating_point(void)
{
    kcs_vehicle v = shaft_vehicle(3.0, 7.0);
    v.front.pneumatic_trail_m = 0.01;
    kcs_curve *c = &v.front.aligning_torque_steer_table;
    const double xs[4] = {0.0, 4.0, 10.0, 40.0}, ys[4] = {0.0, 0.01, 0.07, 0.5};
    c->n = 4;
    for (int k = 0; k < 4; k++) {
        c->x[k] = xs[k];
        c->y[k] = ys[k] * DEG;
    }
    kcs_curve_prepare(c);
    const double ax = 0.2 * G, A = 0.3 * G, fx = 1000.0 * ax, T = 0.5 * fx * 0.30;
    const double kp = 4.0 * DEG / G, z = 0.5 * kp * A * 1.5;
    const double mw = 0.5 * T * (sin(7.0 * DEG - z / 0.65) - sin(3.0 * DEG + z / 0.45));
    const double ff = 1000.0 * 1.15 / 2.49, mf = 1000.0 * 1.15 / 2.5;
    const double mz = 0.01 * 0.5 * ff * A + mw;
    double en, en_old;
    kcs_curve_eval_odd(c, mz, &en);
    kcs_curve_eval_odd(c, 0.01 * 0.5 * ff * A, &en_old);
    kcst_note("wheel moment %.3f N*m (shaft %.3f N*m): slope %.5g against %.5g rad/(N*m)", mz,
              mw, en, en_old);
    CHECK(fabs(en - en_old) > 0.05 * fabs(en)); /* the test can tell the two apart */
    kcs_budget b;
    kcs_error e;
    CHECK_OK(kcs_budget_compute_ax(&b, &v, A, ax, KCS_REFERENCE_SPEED_MPS, &e), &e);
    CHECK_REL(b.front[KCS_ROW_ALIGNING_TORQUE_STEER], 0.5 * en * 0.01 * mf, 1e-12);
}

/* The sedan with driveshafts, in the turn: the rows at the solve's operating point (the
 * shaft moment at A moves the assist's operating point) reconcile to the ax = 0 standard. */
static void test_torque_steer_reconcile_sedan(void)
{
    LOAD_OR_RETURN(d, v0, "designs/sedan.yaml");
    kcs_vehicle vv = *v0;
    kcs_vehicle *v = &vv;
    v->drive.shaft_angle_left_rad = 3.0 * DEG;
    v->drive.shaft_angle_right_rad = 7.0 * DEG;
    v->drive.shaft_length_left_m = 0.45;
    v->drive.shaft_length_right_m = 0.65;
    v->drive.drive_wheel_radius_m = 0.31;
    const double R = 1e4;
    for (int k = 0; k <= 5; k++) {
        const double ay = 0.1 * k * G;
        kcs_budget b;
        kcs_reconcile rc;
        RECONCILE_TURN(&b, &rc, v, ay, 0.2 * G, R);
        kcst_note("ay %.1f g: torque steer %.4f deg/g, residual %.3g", ay / G,
                  b.traction_front[KCS_TROW_TORQUE_STEER] * U_DEG_G, rc.residual);
        CHECK(b.traction_front[KCS_TROW_TORQUE_STEER] < 0.0);
        CHECK(rc.residual < 1e-9);
    }
    kcs_design_free(d);
}

/* The wheel's kappa by bisection of the pure Fx0 between 0 and the peak side (written here,
 * independent of kcs_tyre_mf_kappa_of_fx()). */
static double kappa_by_bisection(const kcs_tyre_mf *t, double fz, double fx)
{
    double lo = fx > 0.0 ? -0.01 : -0.06, hi = fx > 0.0 ? 0.06 : 0.01;
    for (int i = 0; i < 200; i++) {
        const double mid = 0.5 * (lo + hi);
        if (kcs_tyre_mf_fx(t, fz, mid, 0.0) < fx)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/*
 * designs/sedan-measured.yaml (property file on both axles, FWD, 70 % front brakes): the
 * combined_slip factor is the combined Fy's slope over the pure one at each wheel's load
 * W_i'/2 and kappa (Fx0(kappa) = Fx_i/2), here by a central difference of Gyk Fy0; the
 * rows reconcile with the numerical solve; the signs the texts give.
 */
static void test_mf_combined_sedan_measured(void)
{
    LOAD_OR_RETURN(d, v, "designs/sedan-measured.yaml");
    CHECK(v->drive.layout == KCS_DRIVE_FWD && v->front.tyre_mf && v->rear.tyre_mf);
    const double m = 1600.0, a = 1.050, L = 2.775, h = 0.55;
    const double axs[2] = {0.2 * G, -0.2 * G}, share[2] = {1.0, 0.7};
    kcs_budget b0, b;
    const double k0 = k_at(v, 0.0, &b0);
    for (int j = 0; j < 2; j++) {
        kcs_traction_state ts;
        kcs_error e;
        CHECK_OK(kcs_traction_state_compute(&ts, v, axs[j], &e), &e);
        const double w[2] = {m * G * (L - a) / L - m * axs[j] * h / L, m * G * a / L + m * axs[j] * h / L};
        const double fx[2] = {share[j] * m * axs[j], (1.0 - share[j]) * m * axs[j]};
        for (int i = 0; i < 2; i++) {
            const kcs_tyre_mf *t = i ? v->rear.tyre_mf : v->front.tyre_mf;
            const double fz = 0.5 * w[i];
            if (fx[i] == 0.0) {
                CHECK(ts.ellipse[i] == 1.0 && ts.peak[i] == 1.0); /* the undriven rear under power */
                continue;
            }
            const double kappa = kappa_by_bisection(t, fz, 0.5 * fx[i]);
            const double da = 1e-5;
            const double fd = (kcs_tyre_mf_gyk(t, fz, da, kappa, 0.0) * kcs_tyre_mf_fy(t, fz, da, 0.0) -
                               kcs_tyre_mf_gyk(t, fz, -da, kappa, 0.0) * kcs_tyre_mf_fy(t, fz, -da, 0.0));
            const double fd0 = kcs_tyre_mf_fy(t, fz, da, 0.0) - kcs_tyre_mf_fy(t, fz, -da, 0.0);
            kcst_note("ax %.1f g axle %d: kappa %.5f, factor %.6f (ellipse %.6f)", axs[j] / G, i,
                      kappa, fd / fd0, sqrt(1.0 - pow(fx[i] / (ts.friction[i] * w[i]), 2)));
            CHECK_REL(ts.kappa[i], kappa, 1e-9);
            CHECK_REL(ts.ellipse[i], fd / fd0, 1e-7);
            /* the sweep's lateral peak: the ellipse of the longitudinal peak mu_x Fz */
            const double u = 0.5 * fx[i] / (kcs_tyre_mf_peak_mu_x(t, fz) * fz);
            CHECK_REL(ts.peak[i], sqrt(1.0 - u * u), 1e-12);
            /* the MF's initial slope falls far less with Fx than the ellipse's */
            CHECK(ts.ellipse[i] > sqrt(1.0 - pow(fx[i] / (ts.friction[i] * w[i]), 2)));
        }
        kcs_reconcile rc;
        CHECK_OK(kcs_budget_compute_ax(&b, v, 0.0, axs[j], KCS_REFERENCE_SPEED_MPS, &e), &e);
        CHECK_OK(kcs_reconcile_budget(&rc, v, &b, 1e4, &e), &e);
        CHECK(rc.residual < 1e-9);
        if (j == 0) {
            CHECK(b.k_rad_per_mps2 > k0); /* FWD: more understeer under power */
            CHECK(b.traction_front[KCS_TROW_COMBINED_SLIP] > 0.0);
            CHECK(b.traction_rear[KCS_TROW_COMBINED_SLIP] == 0.0);
        } else {
            CHECK(b.dr_rad_per_mps2 > b0.dr_rad_per_mps2); /* braking: the rear loosens */
            CHECK(b.k_rad_per_mps2 < k0);
        }
    }
    /* The sweep's front curve at +0.2 g, 0 g: its peak is the ellipse of the longitudinal
     * peak times mu(Fz) Fz of each wheel (at W_f'/2); 1e-3 for the small camber the 0 g
     * front force (Fx_f delta) gives, whose thrust the axle peak is net of. The slope's
     * factor would put it 5 % higher. */
    {
        kcs_sweep_point p;
        kcs_traction_state ts;
        kcs_error e;
        CHECK_OK(kcs_traction_state_compute(&ts, v, 0.2 * G, &e), &e);
        CHECK_OK(kcs_sweep_point_compute_ax(&p, v, 0.0, 0.2 * G, 100.0, 0.0, 0.0, &e), &e);
        const kcs_magic_formula *mf = &v->front.magic_formula;
        const double fz = 0.5 * (m * G * (L - a) / L - m * 0.2 * G * h / L);
        const double mu = mf->peak_friction * (1.0 + mf->friction_load_sensitivity *
                                               (fz - mf->nominal_load_n) / mf->nominal_load_n);
        const double u = 0.5 * 0.2 * G * m / (kcs_tyre_mf_peak_mu_x(v->front.tyre_mf, fz) * fz);
        CHECK_REL(p.peak_force_n[0], 2.0 * mu * fz * sqrt(1.0 - u * u), 1e-3);
    }
    /* at ay > 0, the rows at the solve's own steer reconcile as on the sedan */
    for (int j = 0; j < 2; j++)
        for (int k = 1; k <= 5; k++) {
            const double ay = 0.1 * k * G, R = 1e4;
            kcs_reconcile_turn t;
            kcs_reconcile rc;
            kcs_error e;
            CHECK_OK(kcs_reconcile_solve_turn_ax(&t, v, ay, axs[j], R, KCS_REFERENCE_SPEED_MPS, &e), &e);
            CHECK_OK(kcs_budget_compute_ax_turn(&b, v, ay, axs[j], t.steer_rad, KCS_REFERENCE_SPEED_MPS, &e), &e);
            CHECK_OK(kcs_reconcile_budget(&rc, v, &b, R, &e), &e);
            CHECK(rc.residual < 1e-9);
        }
    kcs_design_free(d);
}

int main(void)
{
    gsl_set_error_handler_off();
    static const kcst_case cases[] = {
        {"FWD rows by hand, ten rows unchanged, solve agrees", test_fwd_by_hand},
        {"RWD and braking with load-sensitive tyres by hand", test_rwd_load_sensitive_by_hand},
        {"tractive aligning moment by hand", test_aligning_by_hand},
        {"ax = 0 is today's budget exactly", test_ax_zero_is_today},
        {"bundled designs reconcile at +-0.1..0.3 g", test_reconcile_designs},
        {"sedan reconciles at ay 0.1..0.5 g, ax +0.2/-0.3 g", test_reconcile_turn_ay},
        {"signs on the bundled designs", test_signs_bundled},
        {"missing drive, brakes, cg height; traction limit", test_missing_inputs},
        {"g-g diagram by hand", test_gg_by_hand},
        {"g-g pure-ay point equals the sweep's limit", test_gg_matches_sweep},
        {"torque steer row and pull by hand", test_torque_steer_by_hand},
        {"torque steer signs; none at ax <= 0", test_torque_steer_signs},
        {"torque steer reconciles on the sedan, 0..0.5 g", test_torque_steer_reconcile_sedan},
        {"the budget at ax takes the shaft moment in its operating point",
         test_budget_ax_shaft_operating_point},
        {"Magic Formula combined slip on sedan-measured: factor, reconciliation, signs",
         test_mf_combined_sedan_measured},
        {NULL, NULL},
    };
    return kcst_run(cases);
}
