/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: target-setting reports (docs/report.md). Each section runs the calculator
 * through the public API and writes tables and charts through the document writer.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/budget.h>
#include <kcsteer/metrics.h>
#include <kcsteer/oncentre.h>
#include <kcsteer/report.h>
#include <kcsteer/steering.h>
#include <kcsteer/steering_curves.h>
#include <kcsteer/sweep.h>

#include "report_dir_priv.h"
#include "report_priv.h"

#define NOLOC ((kcs_srcloc){0})
#define DEG KCS_DEG_PER_RAD
#define G KCS_G_MPS2
#define DEG_PER_G (KCS_DEG_PER_RAD * KCS_G_MPS2) /* rad/(m/s^2) -> deg/g */
#define KMH 3.6

typedef struct rep {
    rdoc doc;
    const kcs_report_options *opt;
    kcs_error *err;
} rep;

static void progress(rep *r, const char *what)
{
    if (r->opt->progress && !rdoc_stopped(&r->doc))
        fprintf(stderr, "kcsteer report: %s\n", what);
}

static void note_error(rep *r, const char *what, const kcs_error *e)
{
    rdoc_callout(&r->doc, "note", "%s could not be computed: %s", what, e->message);
}

#define N_(a) (sizeof(a) / sizeof((a)[0]))

/* A design value in its file unit: "2045 kg". */
static void field_text(char *buf, size_t size, const kcs_field_ref *f, double si)
{
    char num[32];
    rfmt(num, sizeof num, si / f->default_scale, 5);
    snprintf(buf, size, "%s%s%s", num, f->default_unit[0] ? " " : "", f->default_unit);
}

/* ---- design summary and conventions ---- */

/* @p optimised: NULL for a design as its file gives it; else what the vehicle is, the
 * spec's result ("optimised" or "best compromise"), named after the spec. */
static void section_summary(rep *r, const kcs_vehicle *v, const char *name, const char *file,
                            const char *optimised, const char *spec_name, const char *spec_path)
{
    rdoc *d = &r->doc;
    static const char *const paths[] = {
        "vehicle.mass", "vehicle.yaw_inertia", "vehicle.cg_to_front_axle",
        "vehicle.cg_to_rear_axle", "vehicle.cg_height", "front.axle_cornering_stiffness",
        "rear.axle_cornering_stiffness", "front.tyre.cornering_stiffness",
        "rear.tyre.cornering_stiffness", "roll.gradient", "front.roll_steer", "rear.roll_steer",
        "front.roll_camber", "rear.roll_camber", "steering.ratio", "steering.stiffness",
        "steering.torsion_bar_stiffness", "steering.caster_trail",
    };
    rdoc_heading(d, 2, "design", "Design summary");
    if (optimised)
        rdoc_para(d, "Design `%s, %s`: the base design `%s` from `%s` with the free parameters "
                     "of `%s` at the values the optimiser found (\"Baseline and optimised "
                     "parameters\" above). The values below are this design's, in the base "
                     "file's default units; a blank (not given) value is derived or unused.",
                  spec_name, optimised, name, file, spec_path);
    else
        rdoc_para(d, "Design `%s` from `%s`. The values below are the file's, in its default "
                     "units; a blank (not given) value is derived or unused. The whole file is "
                     "the input of record.", name, file);
    const char *hdr[] = {"parameter", "value"};
    rdoc_table_begin(d, 2, hdr);
    char val[64];
    double L = kcs_vehicle_wheelbase(v);
    snprintf(val, sizeof val, "%.5g m", L);
    rdoc_table_row(d, (const char *[]){"wheelbase a + b", val});
    snprintf(val, sizeof val, "%.4g %%", 100.0 * v->b_m / L);
    rdoc_table_row(d, (const char *[]){"static front load share b / L", val});
    for (size_t i = 0; i < N_(paths); i++) {
        kcs_field_ref f;
        if (kcs_vehicle_field_lookup(&f, paths[i], NULL) != KCS_OK)
            continue;
        double si = kcs_vehicle_field_get(v, &f);
        if (si == 0.0 || (strcmp(paths[i], "roll.gradient") == 0 && si < 0.0))
            continue;
        char key[96];
        snprintf(key, sizeof key, "`%s`", paths[i]);
        field_text(val, sizeof val, &f, si);
        rdoc_table_row(d, (const char *[]){key, val});
    }
    rdoc_table_end(d);
}

static void section_conventions(rep *r)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "conventions", "Sign and unit conventions");
    rdoc_list_item(d, "SI inside, angles in radians; g = 9.80665 m/s^2. Degrees and g appear only "
                      "at input and output; every number here carries its unit.");
    rdoc_list_item(d, "K = Df - Dr in deg/g: K > 0 understeer, K < 0 oversteer. Each budget row is "
                      "a cornering compliance (deg of axle slip or steer per g of lateral "
                      "acceleration) of the front axle (Df) or the rear (Dr).");
    rdoc_list_item(d, "Steer is positive out of the turn on both axles (so front roll steer "
                      "out of the turn adds understeer, rear roll steer out of the turn adds "
                      "oversteer); camber is positive leaning out of the turn.");
    rdoc_list_item(d, "Roll steer and roll camber are per degree of body roll; lateral-force "
                      "and aligning-torque compliances are per wheel, from the parallel (both "
                      "wheels) K&C load case.");
    rdoc_list_item(d, "Lateral acceleration, yaw rate and steer follow ISO 8855 for a left turn; "
                      "magnitudes toward the turn are positive. Steering-wheel angle = overall "
                      "ratio x road-wheel angle.");
    rdoc_list_item(d, "Characteristic speed sqrt(L/K) for K > 0, critical speed sqrt(-L/K) for K < 0 "
                      "(K in rad/(m/s^2)); the 2-DOF model uses the budget's effective axle "
                      "stiffnesses C_eff = m_i / D_i.");
    rdoc_list_end(d);
}

/* ---- the understeer budget ---- */

/* The 0 g budget section; @p out gets the budget the dynamics sections build on. */
static int section_budget(rep *r, const kcs_vehicle *v, kcs_budget *out)
{
    rdoc *d = &r->doc;
    kcs_error e = {0};
    rdoc_heading(d, 2, "budget", "Understeer budget at 0 g");
    if (kcs_budget_compute(out, v, 0.0, &e) != KCS_OK) {
        note_error(r, "The budget", &e);
        return 0;
    }
    const kcs_budget b = *out;
    rdoc_para(d, "Each row's contribution to the front (Df) and rear (Dr) cornering compliance, "
                 "and its share of K = Df - Dr, as tangent gradients at 0 g.");
    const char *hdr[] = {"row", "front Df (deg/g)", "rear Dr (deg/g)", "share of K (deg/g)"};
    rdoc_table_begin(d, 4, hdr);
    const char *cats[KCS_ROW_COUNT + 1];
    double fr[KCS_ROW_COUNT + 1], re[KCS_ROW_COUNT + 1], sh[KCS_ROW_COUNT + 1];
    char c1[32], c2[32], c3[32], name[64], row_text[KCS_ROW_COUNT][48];
    for (int i = 0; i < KCS_ROW_COUNT; i++) { /* rows in words; `kcsteer budget` keeps the keys */
        cats[i] = kcs_report__key_label(row_text[i], sizeof row_text[i],
                                        kcs_budget_row_name((kcs_budget_row)i));
        fr[i] = b.front[i] * DEG_PER_G;
        re[i] = b.rear[i] * DEG_PER_G;
        sh[i] = fr[i] - re[i];
        snprintf(name, sizeof name, "%s", cats[i]);
        rdoc_table_row(d, (const char *[]){name, rfmt(c1, sizeof c1, fr[i], 5),
                                           rfmt(c2, sizeof c2, re[i], 5), rfmt(c3, sizeof c3, sh[i], 5)});
    }
    cats[KCS_ROW_COUNT] = "total: Df, Dr, K";
    fr[KCS_ROW_COUNT] = b.df_rad_per_mps2 * DEG_PER_G;
    re[KCS_ROW_COUNT] = b.dr_rad_per_mps2 * DEG_PER_G;
    sh[KCS_ROW_COUNT] = b.k_rad_per_mps2 * DEG_PER_G;
    rdoc_table_row(d, (const char *[]){"total: Df, Dr, K", rfmt(c1, sizeof c1, fr[KCS_ROW_COUNT], 5),
                                       rfmt(c2, sizeof c2, re[KCS_ROW_COUNT], 5),
                                       rfmt(c3, sizeof c3, sh[KCS_ROW_COUNT], 5)});
    rdoc_table_end(d);
    char k2[32], vs[96];
    if (isfinite(b.characteristic_speed_mps))
        snprintf(vs, sizeof vs, "characteristic speed %.4g km/h (%.4g m/s)",
                 b.characteristic_speed_mps * KMH, b.characteristic_speed_mps);
    else if (isfinite(b.critical_speed_mps))
        snprintf(vs, sizeof vs, "critical speed %.4g km/h (%.4g m/s)", b.critical_speed_mps * KMH,
                 b.critical_speed_mps);
    else
        snprintf(vs, sizeof vs, "neutral steer: neither a characteristic nor a critical speed");
    rdoc_para(d, "K = %s deg/g = %.5g rad/(m/s^2): %s; %s. Stability margin b Cr - a Cf = %.5g "
                 "kN*m/rad, static margin %.4g %% of the wheelbase, neutral steer point %.4g m "
                 "behind the front axle.",
              rfmt(k2, sizeof k2, sh[KCS_ROW_COUNT], 5), b.k_rad_per_mps2,
              b.k_rad_per_mps2 > 0 ? "understeer" : b.k_rad_per_mps2 < 0 ? "oversteer" : "neutral",
              vs, b.stability_margin_nm_per_rad / 1000.0, 100.0 * b.static_margin,
              b.neutral_steer_point_m);
    kcs_bar_chart c = {.title = "Understeer budget at 0 g", .xlabel = "compliance (deg/g)",
                       .n_cats = KCS_ROW_COUNT + 1, .cats = cats, .n_groups = 3,
                       .group_label = {"front (Df)", "rear (Dr)", "share of K (Df - Dr)"},
                       .end = {fr, re, sh}};
    rdoc_bars(d, "budget", &c, "Budget rows, front and rear, and each row's share of K; "
                               "the last bars are Df, Dr and K.");
    return 1;
}

/* ---- nonlinear steady-state cornering ---- */

static void section_sweep(rep *r, const kcs_vehicle *v)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "cornering", "Steady-state cornering (ISO 4138 constant radius)");
    kcs_sweep_options so = KCS_SWEEP_OPTIONS_INIT;
    size_t cap = kcs_sweep_capacity(v, &so);
    kcs_sweep_point *pt = cap ? malloc(cap * sizeof *pt) : NULL;
    double *buf = cap ? malloc(8 * cap * sizeof *buf) : NULL;
    kcs_sweep_summary sum;
    kcs_error e = {0};
    if (!pt || !buf) {
        free(pt), free(buf);
        r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
        return;
    }
    if (kcs_sweep_compute(pt, cap, &sum, v, &so, &e) != KCS_OK) {
        note_error(r, "The sweep", &e);
        free(pt), free(buf);
        return;
    }
    size_t n = sum.n_points;
    double *ay = buf, *kt = buf + cap, *ks = buf + 2 * cap, *kb = buf + 3 * cap;
    double *swa = buf + 4 * cap, *ack = buf + 5 * cap, *hd = buf + 6 * cap;
    double ratio = kcs_steering_ratio(&v->steering);
    int has_ratio = ratio > 0.0;
    double N = has_ratio ? ratio : 1.0;
    for (size_t i = 0; i < n; i++) {
        ay[i] = pt[i].ay_mps2 / G;
        kt[i] = pt[i].k_tangent_rad_per_mps2 * DEG_PER_G;
        ks[i] = i ? pt[i].k_secant_rad_per_mps2 * DEG_PER_G : kt[i];
        kb[i] = pt[i].k_rad_per_mps2 * DEG_PER_G;
        swa[i] = N * pt[i].steer_rad * DEG;
        ack[i] = N * pt[i].ackermann_steer_rad * DEG;
        hd[i] = pt[i].handling_rad * DEG;
    }
    rdoc_para(d, "Radius %.4g m, lateral acceleration from 0 g in steps of %.3g g: %s. Largest "
                 "reconciliation residual between the budget rows and the numerical solve: %.2g.",
              sum.radius_m, sum.ay_step_mps2 / G, sum.message, sum.max_residual);
    kcs_plot p = {.title = "Understeer gradient vs lateral acceleration",
                  .xlabel = "lateral acceleration (g)", .ylabel = "understeer gradient K (deg/g)",
                  .zero_y = 1, .n_series = 3,
                  .series = {{"K tangent d(delta - L/R)/d(ay)", ay, kt, n, KCS_PLOT_LINE},
                             {"K secant (delta - L/R)/ay", ay, ks, n, KCS_PLOT_DASHED},
                             {"K from the budget rows", ay, kb, n, KCS_PLOT_POINTS}}};
    rdoc_figure(d, "k-vs-ay", &p, "K along the constant-radius test: tangent, secant, and the sum "
                                  "of the budget rows at each point.");
    kcs_plot s = {.title = has_ratio ? "Steering-wheel angle vs lateral acceleration"
                                     : "Road-wheel steer vs lateral acceleration",
                  .xlabel = "lateral acceleration (g)",
                  .ylabel = has_ratio ? "steering-wheel angle (deg)" : "road-wheel steer (deg)",
                  .zero_y = 1, .n_series = 2,
                  .series = {{"steady state", ay, swa, n, KCS_PLOT_LINE},
                             {"Ackermann (L/R)", ay, ack, n, KCS_PLOT_DASHED}}};
    rdoc_figure(d, "swa-vs-ay", &s, "Constant-radius test: the slope above the Ackermann line is "
                                    "the understeer (times the steering ratio).");
    kcs_plot h = {.title = "Handling diagram", .xlabel = "L/R - delta (deg)",
                  .ylabel = "lateral acceleration (g)", .zero_y = 1, .n_series = 1,
                  .series = {{NULL, hd, ay, n, KCS_PLOT_LINE}}};
    rdoc_figure(d, "handling-diagram", &h, "Handling diagram (Pacejka ch. 1): lateral acceleration "
                                           "against L/R - delta; leaning left is understeer.");
    free(pt), free(buf);
}

/* ---- the steering system ---- */

static void section_steering(rep *r, const kcs_vehicle *v)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "steering", "Steering system");
    if (!(kcs_steering_ratio(&v->steering) > 0.0)) {
        rdoc_callout(d, "note", "The design gives no steering ratio (`steering.ratio`, or a rack c-factor and steering arm): no steering-system curves.");
        return;
    }
    kcs_steering_curves *c = malloc(sizeof *c);
    double *buf = malloc(12 * KCS_STEERING_CURVE_MAX * sizeof *buf);
    kcs_error e = {0};
    if (!c || !buf) {
        free(c), free(buf);
        r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
        return;
    }
    if (kcs_steering_curves_compute(c, v, NULL, &e) != KCS_OK) {
        note_error(r, "The steering curves", &e);
        free(c), free(buf);
        return;
    }
    enum { M = KCS_STEERING_CURVE_MAX };
    double *ay = buf, *tq = buf + M, *tw = buf + 2 * M, *tr = buf + 3 * M, *us = buf + 4 * M,
           *ust = buf + 5 * M;
    for (size_t i = 0; i < c->ay_n; i++) {
        ay[i] = c->ay[i].ay_mps2 / G;
        tq[i] = c->ay[i].point.steering_wheel_torque_nm;
        tw[i] = c->ay[i].steering_wheel_torque_winding_nm;
        tr[i] = c->ay[i].steering_wheel_torque_returning_nm;
        us[i] = c->ay[i].understeer_rad_per_mps2 * DEG_PER_G;
        ust[i] = c->ay[i].understeer_total_rad_per_mps2 * DEG_PER_G;
    }
    rdoc_para(d, "At %.4g km/h. Steering-wheel torque gradient %.4g N*m/g at 0 g and %.4g N*m/g "
                 "at 0.1 g (frictionless).",
              c->speed_mps * KMH, c->torque_gradient_0g_nm_per_mps2 * G,
              c->torque_gradient_01g_nm_per_mps2 * G);
    kcs_plot t = {.title = "Steering-wheel torque vs lateral acceleration",
                  .xlabel = "lateral acceleration (g)", .ylabel = "steering-wheel torque (N*m)",
                  .zero_y = 1, .n_series = 3,
                  .series = {{"quasi-static, no friction", ay, tq, c->ay_n, KCS_PLOT_LINE},
                             {"winding on (with friction)", ay, tw, c->ay_n, KCS_PLOT_DASHED},
                             {"returning (with friction)", ay, tr, c->ay_n, KCS_PLOT_DASHED}}};
    rdoc_figure(d, "torque-vs-ay", &t, "Steering-wheel torque; friction splits it into a winding "
                                       "and a returning branch.");
    kcs_plot u = {.title = "Steering-system understeer vs lateral acceleration",
                  .xlabel = "lateral acceleration (g)", .ylabel = "steering-system understeer (deg/g)",
                  .zero_y = 1, .n_series = 2,
                  .series = {{"budget row (compliance x m_f)", ay, us, c->ay_n, KCS_PLOT_LINE},
                             {"whole steer gradient (compliance x F_f)", ay, ust, c->ay_n,
                              KCS_PLOT_DASHED}}};
    rdoc_figure(d, "steering-understeer", &u, "Tangent steering-system understeer: it falls as "
                                              "the assist stiffens the system (docs/steering.md).");
    if (c->valve_n > 0) {
        double *vt = buf + 6 * M, *va = buf + 7 * M, *vp = buf + 8 * M;
        double *ot = buf + 9 * M, *oa = buf + 10 * M, *op = buf + 11 * M;
        for (size_t i = 0; i < c->valve_n; i++) {
            vt[i] = c->valve[i].torsion_bar_torque_nm;
            va[i] = c->valve[i].valve_angle_rad * DEG;
            vp[i] = c->valve[i].assist_pressure_pa / 1e5;
        }
        /* Operating points at 0.1 g steps up to 0.6 g. */
        size_t no = 0;
        for (size_t i = 0; i < c->ay_n && no < 6; i++) {
            double level = 0.1 * (double)(no + 1);
            if (fabs(ay[i] - level) < 1e-9) {
                ot[no] = c->ay[i].point.torsion_bar_torque_nm;
                oa[no] = c->ay[i].point.valve_angle_rad * DEG;
                op[no] = c->ay[i].point.assist_pressure_pa / 1e5;
                no++;
            }
        }
        char at_speed[64];
        snprintf(at_speed, sizeof at_speed, "valve curve at %.4g km/h", c->speed_mps * KMH);
        kcs_plot vp1 = {.title = "Valve curve: assist pressure vs torsion-bar torque",
                        .xlabel = "torsion-bar torque (N*m)", .ylabel = "assist pressure (bar)",
                        .zero_y = 1, .n_series = 2,
                        .series = {{at_speed, vt, vp, c->valve_n, KCS_PLOT_LINE},
                                   {"operating points 0.1 g ... 0.6 g", ot, op, no, KCS_PLOT_POINTS}}};
        /* A speed-indexed family: each of its curves too (up to six), dashed. */
        enum { FAM = KCS_PLOT_MAX_SERIES - 2 };
        double *fam = malloc(FAM * c->valve_n * sizeof *fam);
        char fam_label[FAM][64];
        const kcs_steering *st = &v->steering;
        for (size_t k = 0; fam && k < st->valve_family_n && k < FAM; k++) {
            double uk = st->valve_family_speed_mps[k];
            for (size_t i = 0; i < c->valve_n; i++)
                fam[k * c->valve_n + i] = kcs_steering_assist_pressure(st, vt[i], uk, NULL) / 1e5;
            snprintf(fam_label[k], sizeof fam_label[k], "family curve at %.4g km/h", uk * KMH);
            vp1.series[vp1.n_series++] =
                (kcs_plot_series){fam_label[k], vt, fam + k * c->valve_n, c->valve_n, KCS_PLOT_DASHED};
        }
        rdoc_figure(d, "valve-torque", &vp1, "Assist pressure against torsion-bar torque, with the "
                                             "cornering operating points marked.");
        free(fam);
        kcs_plot vp2 = {.title = "Valve curve: assist pressure vs valve angle",
                        .xlabel = "valve angle (deg)", .ylabel = "assist pressure (bar)",
                        .zero_y = 1, .n_series = 2,
                        .series = {{at_speed, va, vp, c->valve_n, KCS_PLOT_LINE},
                                   {"operating points 0.1 g ... 0.6 g", oa, op, no, KCS_PLOT_POINTS}}};
        rdoc_figure(d, "valve-angle", &vp2, "Assist pressure against valve (torsion-bar) angle, "
                                            "with the same operating points.");
    } else {
        rdoc_para(d, "Manual steering: no valve curve.");
    }
    free(c), free(buf);
}

/* ---- 2-DOF dynamics ---- */

typedef struct dyn_ctx {
    kcs_budget b;
    kcs_bicycle bike;
    double vmax;        ///< highest speed shown, m/s
} dyn_ctx;

static void speed_marks(kcs_plot *p, const kcs_budget *b, double scale)
{
    if (isfinite(b->characteristic_speed_mps)) {
        p->vline[p->n_vlines++] = (kcs_plot_vline){b->characteristic_speed_mps * scale,
                                                    "characteristic speed"};
    }
    if (isfinite(b->critical_speed_mps))
        p->vline[p->n_vlines++] = (kcs_plot_vline){b->critical_speed_mps * scale, "critical speed"};
}

static void section_gains(rep *r, const dyn_ctx *x)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "gains", "Steady-state gains vs speed");
    enum { NS = 80 };
    double u[NS], yaw[NS], lat[NS];
    for (int i = 0; i < NS; i++) {
        double U = x->vmax * (double)(i + 1) / NS;
        kcs_gains gn;
        kcs_bicycle_gains(&gn, &x->bike, U);
        u[i] = U * KMH;
        int beyond = isfinite(x->b.critical_speed_mps) && U > 0.97 * x->b.critical_speed_mps;
        yaw[i] = beyond ? (double)NAN : gn.yaw_rate_gain_per_s;
        lat[i] = beyond ? (double)NAN : gn.lateral_acceleration_gain_mps2_per_rad / G / DEG;
    }
    rdoc_para(d, "Gains per road-wheel angle of the 2-DOF model with the budget's effective "
                 "axle stiffnesses; the yaw-rate gain peaks at the characteristic speed. Near "
                 "and beyond a critical speed the gains are not drawn.");
    kcs_plot p = {.title = "Yaw-rate gain vs speed", .xlabel = "speed (km/h)",
                  .ylabel = "yaw-rate gain r/delta (1/s)", .zero_y = 1, .n_series = 1,
                  .series = {{"r/delta", u, yaw, NS, KCS_PLOT_LINE}}};
    speed_marks(&p, &x->b, KMH);
    rdoc_figure(d, "yaw-gain", &p, "Steady-state yaw-rate gain per road-wheel angle.");
    kcs_plot q = {.title = "Lateral-acceleration gain vs speed", .xlabel = "speed (km/h)",
                  .ylabel = "lateral-acceleration gain ay/delta (g/deg)", .zero_y = 1,
                  .n_series = 1, .series = {{"ay/delta", u, lat, NS, KCS_PLOT_LINE}}};
    speed_marks(&q, &x->b, KMH);
    rdoc_figure(d, "ay-gain", &q, "Steady-state lateral-acceleration gain per road-wheel angle.");
}

static void section_modes(rep *r, const dyn_ctx *x)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "modes", "Eigenvalues vs speed");
    enum { NS = 60 };
    double re0[NS], im0[NS], re1[NS], im1[NS];
    double lo = 20.0 / KMH;
    for (int i = 0; i < NS; i++) {
        double U = lo + (x->vmax - lo) * (double)i / (NS - 1);
        kcs_modes m;
        kcs_bicycle_modes(&m, &x->bike, U);
        re0[i] = m.eig_re[0], im0[i] = m.eig_im[0];
        re1[i] = m.eig_re[1], im1[i] = m.eig_im[1];
    }
    kcs_plot p = {.title = "Root locus, 20 km/h to the top speed",
                  .xlabel = "real part (1/s)", .ylabel = "imaginary part (rad/s)", .n_series = 2,
                  .series = {{"eigenvalue 1", re0, im0, NS, KCS_PLOT_LINE_POINTS},
                             {"eigenvalue 2", re1, im1, NS, KCS_PLOT_LINE_POINTS}}};
    char cap[160];
    snprintf(cap, sizeof cap, "Eigenvalues of the 2-DOF state matrix from 20 to %.0f km/h; a real "
                              "part above 0 is unstable.", x->vmax * KMH);
    rdoc_figure(d, "root-locus", &p, cap);
    const char *hdr[] = {"speed (km/h)", "eigenvalues (1/s)", "natural frequency (Hz)",
                         "damping ratio (1)", "stable"};
    rdoc_table_begin(d, 5, hdr);
    static const double speeds[] = {40, 80, 120, 160};
    for (size_t i = 0; i < N_(speeds); i++) {
        kcs_modes m;
        kcs_bicycle_modes(&m, &x->bike, speeds[i] / KMH);
        char s[16], ev[96], fn[32], z[32];
        snprintf(s, sizeof s, "%.0f", speeds[i]);
        if (m.oscillatory)
            snprintf(ev, sizeof ev, "%.4g +/- %.4gj", m.eig_re[0], m.eig_im[0]);
        else
            snprintf(ev, sizeof ev, "%.4g, %.4g", m.eig_re[0], m.eig_re[1]);
        rdoc_table_row(d, (const char *[]){s, ev, rfmt(fn, sizeof fn, m.natural_frequency_hz, 4),
                                           rfmt(z, sizeof z, m.damping_ratio, 4),
                                           m.stable ? "yes" : "no"});
    }
    rdoc_table_end(d);
}

static void section_bode(rep *r, const dyn_ctx *x)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "frequency-response", "Frequency response");
    double sp[2] = {60.0 / KMH, 120.0 / KMH};
    if (isfinite(x->b.critical_speed_mps) && x->b.critical_speed_mps < 130.0 / KMH)
        sp[0] = 0.4 * x->b.critical_speed_mps, sp[1] = 0.8 * x->b.critical_speed_mps;
    enum { NF = 100 };
    double f[NF], ym[2][NF], yp[2][NF], am[2][NF], ap[2][NF];
    for (int i = 0; i < NF; i++)
        f[i] = 0.05 * pow(100.0, (double)i / (NF - 1)); /* 0.05 to 5 Hz */
    char lab[2][48];
    for (int k = 0; k < 2; k++) {
        kcs_freq_point fp[NF];
        kcs_bicycle_frequency_response(fp, &x->bike, sp[k], f, NF);
        for (int i = 0; i < NF; i++) {
            ym[k][i] = fp[i].yaw_rate_gain_per_s;
            yp[k][i] = fp[i].yaw_rate_phase_deg;
            am[k][i] = fp[i].lateral_acceleration_gain_mps2_per_rad / G / DEG;
            ap[k][i] = fp[i].lateral_acceleration_phase_deg;
        }
        snprintf(lab[k], sizeof lab[k], "%.0f km/h", sp[k] * KMH);
    }
    rdoc_para(d, "Per road-wheel angle, at %s and %s, 0.05 to 5 Hz.", lab[0], lab[1]);
    struct { const char *id, *title, *ylabel; double (*y)[NF]; } figs[] = {
        {"bode-yaw-gain", "Yaw-rate response: gain", "yaw-rate gain |r/delta| (1/s)", ym},
        {"bode-yaw-phase", "Yaw-rate response: phase", "yaw-rate phase (deg)", yp},
        {"bode-ay-gain", "Lateral-acceleration response: gain", "lateral-acceleration gain |ay/delta| (g/deg)", am},
        {"bode-ay-phase", "Lateral-acceleration response: phase", "lateral-acceleration phase (deg)", ap},
    };
    for (size_t i = 0; i < N_(figs); i++) {
        kcs_plot p = {.title = figs[i].title, .xlabel = "frequency (Hz)", .ylabel = figs[i].ylabel,
                      .log_x = 1, .n_series = 2,
                      .series = {{lab[0], f, figs[i].y[0], NF, KCS_PLOT_LINE},
                                 {lab[1], f, figs[i].y[1], NF, KCS_PLOT_DASHED}}};
        rdoc_figure(d, figs[i].id, &p, figs[i].title);
    }
}

static void section_step(rep *r, const dyn_ctx *x)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "step-steer", "Step-steer response");
    double U = 100.0 / KMH;
    if (isfinite(x->b.critical_speed_mps) && x->b.critical_speed_mps < 125.0 / KMH)
        U = 0.8 * x->b.critical_speed_mps;
    enum { NT = 301 };
    double t[NT], yr[NT], ay[NT], nr[NT], na[NT];
    kcs_step_result s;
    kcs_error e = {0};
    double steer = 1.0 / DEG;
    if (kcs_bicycle_step_response(&s, &x->bike, U, steer, 3.0, 0.01, t, yr, ay, NULL, NT, &e)) {
        note_error(r, "The step response", &e);
        return;
    }
    for (size_t i = 0; i < s.n; i++) {
        nr[i] = yr[i] / s.steady_yaw_rate_radps;
        na[i] = ay[i] / s.steady_lateral_acceleration_mps2;
    }
    char a[32], b2[32], c[32], dd[32];
    rdoc_para(d, "An ideal 1 deg road-wheel step at t = 0 from straight running at %.4g km/h "
                 "(2-DOF model, GSL rkf45). Steady state: yaw rate %.4g deg/s, lateral "
                 "acceleration %.4g g. 90 %% response time: yaw rate %s s, lateral acceleration "
                 "%s s; yaw-rate peak at %s s, overshoot %s %%.",
              U * KMH, s.steady_yaw_rate_radps * DEG, s.steady_lateral_acceleration_mps2 / G,
              rfmt(a, sizeof a, s.yaw_rate_response_time_s, 4),
              rfmt(b2, sizeof b2, s.lateral_acceleration_response_time_s, 4),
              rfmt(c, sizeof c, s.yaw_rate_peak_time_s, 4),
              rfmt(dd, sizeof dd, 100.0 * s.yaw_rate_overshoot, 4));
    kcs_plot p = {.title = "Step-steer response", .xlabel = "time (s)",
                  .ylabel = "response / steady-state value (1)", .zero_y = 1, .n_series = 2,
                  .series = {{"yaw rate", t, nr, s.n, KCS_PLOT_LINE},
                             {"lateral acceleration", t, na, s.n, KCS_PLOT_DASHED}}};
    rdoc_figure(d, "step", &p, "Yaw rate and lateral acceleration after the step, each over its "
                               "steady-state value.");
}

static void section_dynamics(rep *r, const kcs_vehicle *v, const kcs_budget *b)
{
    dyn_ctx x = {.b = *b};
    kcs_budget_bicycle(&x.bike, v, &x.b);
    x.vmax = 200.0 / KMH;
    if (isfinite(x.b.critical_speed_mps) && x.b.critical_speed_mps < 0.9 * x.vmax)
        x.vmax = 1.2 * x.b.critical_speed_mps;
    progress(r, "gains and eigenvalues");
    section_gains(r, &x);
    section_modes(r, &x);
    progress(r, "frequency and step response");
    section_bode(r, &x);
    section_step(r, &x);
}

/* ---- on-centre ---- */

static void section_oncentre(rep *r, const kcs_vehicle *v)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "oncentre", "On-centre steering");
    if (!(kcs_steering_ratio(&v->steering) > 0.0)) {
        rdoc_callout(d, "note", "The design gives no steering ratio: no on-centre metrics.");
        return;
    }
    kcs_oncentre_result *o = malloc(sizeof *o);
    kcs_error e = {0};
    if (!o) {
        r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
        return;
    }
    if (kcs_oncentre_compute(o, v, NULL, &e) != KCS_OK) {
        if (!rdoc_stopped(d)) /* an interrupted weave abandons the report */
            note_error(r, "The on-centre weave", &e);
        free(o);
        return;
    }
    rdoc_para(d, "A %.3g Hz weave at %.4g km/h to %.3g g (steering-wheel amplitude %.4g deg), "
                 "%u cycles; the loops are the last cycle. Quasi-static values are the slopes of "
                 "the steady curves (docs/oncentre.md).",
              o->frequency_hz, o->speed_mps * KMH, o->peak_ay_mps2 / G, o->swa_amplitude_rad * DEG,
              o->cycles);
    const double sens = 100.0 / (G * DEG); /* (m/s^2)/rad -> g/(100 deg) */
    /* Names a person reads (kcsteer oncentre's JSON and CSV keep the keys); width: a loop
     * width, where a negative value is a loop opened the other way, not a band. */
    struct { const char *name, *unit; size_t off; double scale; int width; } rows[] = {
#define OC(m, n, u, s, w) {n, u, offsetof(kcs_oncentre_metrics, m), s, w}
        OC(sensitivity_0g_mps2_per_rad, "steering sensitivity at 0 g", "g/100 deg", sens, 0),
        OC(sensitivity_01g_mps2_per_rad, "steering sensitivity at 0.1 g", "g/100 deg", sens, 0),
        OC(min_sensitivity_mps2_per_rad, "minimum steering sensitivity", "g/100 deg", sens, 0),
        OC(torque_gradient_0g_nm_per_mps2, "torque gradient at 0 g", "N*m/g", G, 0),
        OC(torque_gradient_01g_nm_per_mps2, "torque gradient at 0.1 g", "N*m/g", G, 0),
        OC(torque_01g_nm, "steering-wheel torque at 0.1 g", "N*m", 1.0, 0),
        OC(steering_stiffness_nm_per_rad, "steering stiffness", "N*m/deg", 1.0 / DEG, 0),
        OC(yaw_gain_per_s, "yaw-rate gain", "(deg/s)/deg", 1.0, 0),
        OC(torque_at_0g_nm, "torque at 0 g", "N*m", 1.0, 1),
        OC(ay_deadband_mps2, "lateral-acceleration deadband", "g", 1.0 / G, 1),
        OC(torque_deadband_rad, "torque deadband", "deg", DEG, 1),
        OC(hysteresis_rad, "steering hysteresis", "deg", DEG, 1),
#undef OC
    };
    const char *hdr[] = {"metric", "unit", "quasi-static", "weave"};
    rdoc_table_begin(d, 4, hdr);
    char reversed[640] = ""; /* at most the 4 widths x 2 columns, ~60 characters each */
    size_t nrev = 0;
    for (size_t i = 0; i < N_(rows); i++) {
        double v2[2] = {*(const double *)((const char *)&o->quasi_static + rows[i].off) * rows[i].scale,
                        *(const double *)((const char *)&o->weave + rows[i].off) * rows[i].scale};
        char cell[2][48];
        for (int c = 0; c < 2; c++) {
            if (rows[i].width && v2[c] < 0.0) { /* "none", and the signed value below */
                snprintf(cell[c], sizeof cell[c], "none (see below)");
                char sv[32];
                nrev += (size_t)snprintf(reversed + nrev, nrev < sizeof reversed ? sizeof reversed - nrev : 0,
                                         "%s%s %s %s (%s)", nrev ? "; " : "", rows[i].name,
                                         rfmt(sv, sizeof sv, v2[c], 4), rows[i].unit,
                                         c ? "weave" : "quasi-static");
            } else {
                rfmt(cell[c], sizeof cell[c], v2[c], 4);
            }
        }
        rdoc_table_row(d, (const char *[]){rows[i].name, rows[i].unit, cell[0], cell[1]});
    }
    rdoc_table_end(d);
    if (nrev)
        rdoc_para(d, "none: the loop opens the other way, so it has no band to measure. "
                     "The torque follows the front tyre force, which lags the steering-wheel "
                     "angle in the weave and opens the loop backward; friction opens it forward, "
                     "and here the lag is the larger (docs/oncentre.md). Signed widths, as "
                     "`kcsteer oncentre` prints them: %s.", reversed);
    size_t n = o->n;
    double *buf = malloc(3 * n * sizeof *buf);
    if (!buf) {
        free(o);
        r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
        return;
    }
    double *swa = buf, *tq = buf + n, *ay = buf + 2 * n;
    for (size_t i = 0; i < n; i++) {
        swa[i] = o->loop[i].steering_wheel_angle_rad * DEG;
        tq[i] = o->loop[i].steering_wheel_torque_nm;
        ay[i] = o->loop[i].lateral_acceleration_mps2 / G;
    }
    kcs_plot p1 = {.title = "Weave: steering-wheel torque vs lateral acceleration",
                   .xlabel = "lateral acceleration (g)", .ylabel = "steering-wheel torque (N*m)",
                   .n_series = 1, .series = {{NULL, ay, tq, n, KCS_PLOT_LINE}}};
    rdoc_figure(d, "weave-torque-ay", &p1, "Torque against lateral acceleration: the loop width "
                                           "at 0 g is the torque at 0 g, at 0 N*m the ay deadband.");
    kcs_plot p2 = {.title = "Weave: steering-wheel torque vs steering-wheel angle",
                   .xlabel = "steering-wheel angle (deg)", .ylabel = "steering-wheel torque (N*m)",
                   .n_series = 1, .series = {{NULL, swa, tq, n, KCS_PLOT_LINE}}};
    rdoc_figure(d, "weave-torque-swa", &p2, "Torque against steering-wheel angle: the loop width "
                                            "at 0 N*m is the torque deadband.");
    kcs_plot p3 = {.title = "Weave: lateral acceleration vs steering-wheel angle",
                   .xlabel = "steering-wheel angle (deg)", .ylabel = "lateral acceleration (g)",
                   .n_series = 1, .series = {{NULL, swa, ay, n, KCS_PLOT_LINE}}};
    rdoc_figure(d, "weave-ay-swa", &p3, "Lateral acceleration against steering-wheel angle: the "
                                        "loop width at 0 g is the hysteresis.");
    free(buf);
    free(o);
}

/* ---- the whole vehicle ---- */

static void vehicle_sections(rep *r, const kcs_vehicle *v, const kcs_spec *spec)
{
    progress(r, "budget");
    kcs_budget b;
    int ok = section_budget(r, v, &b);
    progress(r, "steady-state cornering");
    section_sweep(r, v);
    progress(r, "steering system");
    section_steering(r, v);
    if (ok)
        section_dynamics(r, v, &b);  /* after the budget section has said why not */
    kcs_report__traction(&r->doc, v, r->opt->ax_mps2);
    progress(r, "on-centre weave");
    section_oncentre(r, v);
    progress(r, "sensitivities");
    kcs_report__sensitivity(&r->doc, v, spec, r->opt->swing_fraction);
}

static void report_head(rep *r)
{
    if (r->opt->command)
        rdoc_para(&r->doc, "Made by `%s` with kcsteer %s. Regenerate it with the same command (and `-o DIR`); "
                           "every chart's series are in `data/` as CSV and JSON.",
                  r->opt->command, KCS_VERSION_STRING);
    else
        rdoc_para(&r->doc, "Made with kcsteer %s; every chart's series are in `data/` as CSV and "
                           "JSON.", KCS_VERSION_STRING);
}

static const kcs_report_options default_opts = KCS_REPORT_OPTIONS_INIT;

/* "designs/sedan.yaml" -> "sedan". */
static const char *file_stem(char *buf, size_t size, const char *path)
{
    const char *slash = strrchr(path, '/');
    snprintf(buf, size, "%s", slash ? slash + 1 : path);
    size_t len = strlen(buf);
    if (len > 5 && strcmp(buf + len - 5, ".yaml") == 0)
        buf[len - 5] = '\0';
    return buf;
}

int kcs_report_design(kcs_report_outcome *out, const char *dir, const kcs_design *design,
                      const kcs_report_options *opts, kcs_error *err)
{
    if (!dir || !design)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "no report directory or design");
    rep r = {.opt = opts ? opts : &default_opts, .err = err};
    kcs_report_input inputs[KCS_REPORT_MAX_COMPARE + 1] = {
        {kcs_design_path(design), "input design"}};
    size_t n_in = 1;
    for (size_t i = 0; i < r.opt->n_compare && i < KCS_REPORT_MAX_COMPARE; i++)
        inputs[n_in++] = (kcs_report_input){kcs_design_path(r.opt->compare[i]), "input design"};
    kcs_report_dir tmp;
    int rc = kcs_report_dir_begin(&tmp, dir, inputs, n_in, err);
    if (rc)
        return rc;
    const kcs_vehicle *v = kcs_design_vehicle(design);
    char title[256];
    snprintf(title, sizeof title, "kcsteer report: %s", kcs_design_name(design));
    if (rdoc_open(&r.doc, tmp.path, title, err) == KCS_OK) {
        r.doc.stop = r.opt->stop;
        report_head(&r);
        section_summary(&r, v, kcs_design_name(design), kcs_design_path(design), NULL, NULL, NULL);
        section_conventions(&r);
        if (r.opt->n_compare > 0) {
            /* Columns are headed by file names: design names are sentences. */
            const kcs_vehicle *vs[KCS_REPORT_MAX_COMPARE + 1] = {v};
            char stems[KCS_REPORT_MAX_COMPARE + 1][128];
            const char *names[KCS_REPORT_MAX_COMPARE + 1];
            size_t n = r.opt->n_compare < KCS_REPORT_MAX_COMPARE ? r.opt->n_compare
                                                                 : KCS_REPORT_MAX_COMPARE;
            for (size_t i = 0; i <= n; i++) {
                const kcs_design *di = i ? r.opt->compare[i - 1] : design;
                vs[i] = kcs_design_vehicle(di);
                names[i] = file_stem(stems[i], sizeof stems[i], kcs_design_path(di));
            }
            kcs_report__compare(&r.doc, "compare", "Side by side", n + 1, vs, names);
        }
        vehicle_sections(&r, v, NULL);
    }
    rc = rdoc_close(&r.doc);
    if (out)
        *out = (kcs_report_outcome){1, 0, r.doc.n_figures};
    return kcs_report_dir_end(&tmp, rc, err);
}

/* ---- spec reports ---- */

static void target_range_text(char *buf, size_t size, const kcs_spec_target *t)
{
    const char *u = t->metric->unit[0] ? t->metric->unit : "1";
    if (t->has_value)
        snprintf(buf, size, "%.6g +/- %.6g %s", t->value, t->tolerance, u);
    else if (isfinite(t->min) && isfinite(t->max))
        snprintf(buf, size, "%.6g to %.6g %s", t->min, t->max, u);
    else if (isfinite(t->min))
        snprintf(buf, size, ">= %.6g %s", t->min, u);
    else
        snprintf(buf, size, "<= %.6g %s", t->max, u);
}

static void section_outcome(rep *r, const kcs_spec *s, const kcs_target_result *res)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "outcome", "Outcome");
    if (res->status == KCS_OK) {
        rdoc_callout(d, "pass", "Every target is met: %s", res->message);
        return;
    }
    rdoc_callout(d, "fail", "The targets are not met: %s", res->message);
    if (!res->elastic)
        return;
    rdoc_para(d, "Diagnosis: the targets conflict within the bounds. The point reported is the "
                 "elastic problem's, the smallest total violation (each target weighed by its "
                 "width); each violated target, by how much and what holds it back:");
    for (size_t j = 0; j < s->n_targets; j++) {
        const kcs_target_outcome *o = &res->target[j];
        if (o->met)
            continue;
        char range[96];
        target_range_text(range, sizeof range, &s->targets[j]);
        rdoc_list_item(d, "`%s`: achieved %.5g %s against %s, %.4g %s outside%s%s",
                       s->targets[j].name, o->achieved, s->targets[j].metric->unit, range,
                       o->violation, s->targets[j].metric->unit, o->limited_by[0] ? "; limited by " : "",
                       o->limited_by);
    }
    rdoc_list_end(d);
}

static void section_parameters(rep *r, const kcs_spec *s, const kcs_target_result *res)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "parameters", "Baseline and optimised parameters");
    rdoc_para(d, "Free parameters in their design-file units. A bound multiplier is Ipopt's z: "
                 "the objective's rate of change per unit of that bound (SI) while the bound is "
                 "active.");
    const char *hdr[] = {"parameter", "lower", "baseline", "optimised", "upper", "change",
                         "active bound", "bound multiplier"};
    rdoc_table_begin(d, 8, hdr);
    for (size_t i = 0; i < s->n_free; i++) {
        const kcs_spec_param *p = &s->free[i];
        const kcs_target_param *q = &res->param[i];
        char name[96], lo[48], base[48], opt[48], hi[48], ch[48], mult[32];
        snprintf(name, sizeof name, "`%s`", p->path);
        field_text(lo, sizeof lo, &p->field, p->lower);
        field_text(base, sizeof base, &p->field, q->base);
        field_text(opt, sizeof opt, &p->field, q->optimum);
        field_text(hi, sizeof hi, &p->field, p->upper);
        if (fabs(q->optimum - q->base) <= 1e-9 * (p->upper - p->lower))
            snprintf(ch, sizeof ch, "~0");
        else
            field_text(ch, sizeof ch, &p->field, q->optimum - q->base);
        const char *active = q->at_lower ? "lower" : q->at_upper ? "upper" : "-";
        rfmt(mult, sizeof mult, q->at_lower ? q->mult_lower : q->at_upper ? q->mult_upper : (double)NAN, 4);
        if (!q->at_lower && !q->at_upper)
            snprintf(mult, sizeof mult, "-");
        rdoc_table_row(d, (const char *[]){name, lo, base, opt, hi, ch, active, mult});
    }
    rdoc_table_end(d);
}

static void section_targets(rep *r, const kcs_spec *s, const kcs_target_result *res)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "targets", "Targets");
    const char *hdr[] = {"metric", "target", "baseline", "achieved", "margin", "result",
                         "multiplier"};
    rdoc_table_begin(d, 7, hdr);
    for (size_t j = 0; j < s->n_targets; j++) {
        const kcs_spec_target *t = &s->targets[j];
        const kcs_target_outcome *o = &res->target[j];
        char name[96], range[96], base[32], ach[32], mar[32], mult[32];
        snprintf(name, sizeof name, "`%s`", t->name);
        target_range_text(range, sizeof range, t);
        rdoc_table_row(d, (const char *[]){name, range, rfmt(base, sizeof base, o->base_value, 5),
                                           rfmt(ach, sizeof ach, o->achieved, 5),
                                           rfmt(mar, sizeof mar, o->margin, 4),
                                           o->met ? "pass" : "FAIL",
                                           rfmt(mult, sizeof mult, o->multiplier, 4)});
    }
    rdoc_table_end(d);
    if (res->elastic)
        return;
    rdoc_para(d, "What each target costs: moving an active limit by one unit of its metric "
                 "changes the optimal objective (%s) by minus its multiplier. A target with a "
                 "multiplier near 0 is not what sets the design.",
              kcs_spec_objective_name(s->objective));
    for (size_t j = 0; j < s->n_targets; j++) {
        const kcs_spec_target *t = &s->targets[j];
        double lam = res->target[j].multiplier;
        /* Active: on its limit (margin ~ 0) with a multiplier that is not round-off. */
        double size = fmax(1.0, fabs(res->target[j].achieved));
        if (!isfinite(lam) || fabs(lam) < 1e-7 || res->target[j].margin > 1e-5 * size) {
            rdoc_list_item(d, "`%s`: inactive (multiplier %.2g); it costs nothing at the optimum.",
                           t->name, lam);
            continue;
        }
        const char *limit = lam > 0 ? "upper" : "lower";
        rdoc_list_item(d, "`%s`: the %s limit is active; raising it by 1 %s changes the objective "
                          "by %+.4g (objective at the optimum %.4g).",
                       t->name, limit, t->metric->unit[0] ? t->metric->unit : "(1)", -lam,
                       res->run.objective);
    }
    rdoc_list_end(d);
}

static void section_history(rep *r, const kcs_target_result *res)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "history", "Iteration history");
    size_t n = res->run.history_len;
    rdoc_para(d, "Ipopt: %s (%s), %zu iterations, objective %.6g%s; %zu objective and %zu "
                 "constraint evaluations (finite differences included).",
              res->run.message, res->run.backend_status_name, res->run.iterations,
              res->run.objective, res->elastic ? " (elastic problem)" : "", res->run.f_evals,
              res->run.g_evals);
    if (n == 0)
        return;
    double *buf = malloc(4 * n * sizeof *buf);
    if (!buf) {
        r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
        return;
    }
    double *k = buf, *f = buf + n, *pr = buf + 2 * n, *du = buf + 3 * n;
    const char *hdr[] = {"iteration", "objective", "primal infeasibility", "dual infeasibility"};
    rdoc_table_begin(d, 4, hdr);
    for (size_t i = 0; i < n; i++) {
        const kcs_optim_iter *it = &res->run.history[i];
        k[i] = (double)i;
        f[i] = it->objective > 0 ? log10(it->objective) : (double)NAN;
        pr[i] = it->infeasibility > 0 ? log10(it->infeasibility) : (double)NAN;
        du[i] = it->dual_infeasibility > 0 ? log10(it->dual_infeasibility) : (double)NAN;
        char a[32], b[32], c[32], e[32];
        snprintf(a, sizeof a, "%zu%s", i, it->restoration ? "r" : "");
        rdoc_table_row(d, (const char *[]){a, rfmt(b, sizeof b, it->objective, 6),
                                           rfmt(c, sizeof c, it->infeasibility, 3),
                                           rfmt(e, sizeof e, it->dual_infeasibility, 3)});
    }
    rdoc_table_end(d);
    kcs_plot p = {.title = "Convergence", .xlabel = "iteration (1)",
                  .ylabel = "log10 of the value (1)", .n_series = 3,
                  .series = {{"objective", k, f, n, KCS_PLOT_LINE_POINTS},
                             {"primal infeasibility", k, pr, n, KCS_PLOT_LINE_POINTS},
                             {"dual infeasibility", k, du, n, KCS_PLOT_DASHED}}};
    rdoc_figure(d, "history", &p, "Ipopt's iterations: objective and the primal and dual "
                                  "infeasibilities (log scale; a zero is not drawn).");
    free(buf);
}

static const char *method_name(kcs_explore_method m)
{
    static const char *const names[] = {"grid", "Sobol", "Latin hypercube", "tolerance Monte Carlo"};
    return names[m];
}

/* The explore statistics of each target as `kcsteer explore` keeps them: a pilot of the
 * first samples fixes each histogram's range (widened by a tenth on each side, values
 * beyond it counted at the edges), then every sample is added in constant memory. */
enum { EXPLORE_PILOT = 1000, EXPLORE_BINS = 20 };

static void stats_from_pilot(kcs_explore_stat *st, size_t m, const double *pilot, size_t n0)
{
    for (size_t j = 0; j < m; j++) {
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (size_t k = 0; k < n0; k++)
            if (isfinite(pilot[k * m + j]))
                lo = fmin(lo, pilot[k * m + j]), hi = fmax(hi, pilot[k * m + j]);
        double w = 0.1 * (hi - lo);
        kcs_explore_stat_init(&st[j], lo - w, hi + w, EXPLORE_BINS);
        for (size_t k = 0; k < n0; k++)
            kcs_explore_stat_add(&st[j], pilot[k * m + j]);
    }
}

static void section_explore(rep *r, const kcs_spec *s)
{
    rdoc *d = &r->doc;
    const kcs_report_options *o = r->opt;
    if (o->samples == 0)
        return;
    progress(r, "design-space exploration");
    rdoc_heading(d, 2, "explore", "Design space: %s", method_name(o->explore));
    kcs_explore_plan plan;
    kcs_error e = {0};
    if (kcs_explore_plan_init(&plan, s, o->explore, KCS_EXPLORE_NORMAL, o->samples, o->seed, &e)) {
        note_error(r, "The exploration", &e);
        return;
    }
    size_t n = (size_t)plan.n_samples, m = s->n_targets, nf = s->n_free;
    size_t n0 = n < EXPLORE_PILOT ? n : EXPLORE_PILOT;
    double *x = malloc(KCS_EXPLORE_BLOCK * nf * sizeof *x);
    double *pilot = malloc(n0 * m * sizeof *pilot);
    kcs_explore_stat *st = malloc(m * sizeof *st);
    kcs_vehicle *w = malloc(sizeof *w);
    if (!x || !pilot || !st || !w) {
        free(x), free(pilot), free(st), free(w);
        r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
        return;
    }
    const kcs_vehicle *base = kcs_design_vehicle(s->base);
    size_t all_met = 0, failed = 0, met[KCS_SPEC_MAX_TARGETS] = {0};
    size_t next_tenth = 1;
    for (size_t first = 0; first < n; first += KCS_EXPLORE_BLOCK) {
        size_t count = n - first < KCS_EXPLORE_BLOCK ? n - first : KCS_EXPLORE_BLOCK;
        if (rdoc_stopped(d))
            goto out;
        /* After the first block (the run has started), then every tenth. */
        if (o->progress && first > 0 && (first == KCS_EXPLORE_BLOCK || first * 10 >= next_tenth * n)) {
            fprintf(stderr, "kcsteer report: design space: %zu of %zu samples\n", first, n);
            next_tenth = first * 10 / n + 1;
        }
        if (kcs_explore_samples(&plan, first, count, x, &e)) {
            note_error(r, "The exploration", &e);
            goto out;
        }
        for (size_t k = 0; k < count; k++) {
            size_t i = first + k;
            *w = *base;
            for (size_t p = 0; p < nf; p++)
                kcs_vehicle_field_set(w, &s->free[p].field, x[k * nf + p]);
            int all = 1;
            for (size_t j = 0; j < m; j++) {
                double y = NAN;
                if (kcs_metric_eval(&y, s->targets[j].metric, w, &s->targets[j].args, NULL))
                    y = NAN, failed++;
                int ok = kcs_explore_margin(&s->targets[j], y) >= 0.0;
                met[j] += (size_t)ok, all &= ok;
                if (i < n0)
                    pilot[i * m + j] = y;
                else
                    kcs_explore_stat_add(&st[j], y);
            }
            all_met += (size_t)all;
            if (i + 1 == n0)
                stats_from_pilot(st, m, pilot, n0);
        }
    }
    if (o->explore == KCS_EXPLORE_MONTECARLO)
        rdoc_para(d, "%zu samples, each free parameter normal about its baseline with sigma = "
                     "(upper - lower)/6 (seed %llu): the bounds are read as +/- 3 sigma "
                     "tolerances.", n, (unsigned long long)o->seed);
    else
        rdoc_para(d, "%zu samples of the free parameters' box (%s).", n, method_name(o->explore));
    rdoc_para(d, "Probability of meeting every target: %.4g %% (%zu of %zu samples)%s. "
                 "Percentiles come from fine histograms, as `kcsteer explore` gives them.",
              100.0 * (double)all_met / (double)n, all_met, n,
              failed ? "; a metric that could not be computed counts as a miss" : "");
    const char *hdr[] = {"metric", "target", "P(met)", "min", "P5", "P50", "P95", "max"};
    rdoc_table_begin(d, 8, hdr);
    for (size_t j = 0; j < m; j++) {
        const kcs_spec_target *t = &s->targets[j];
        char name[96], range[96], pm[32], q[5][32];
        snprintf(name, sizeof name, "`%s`", t->name);
        target_range_text(range, sizeof range, t);
        snprintf(pm, sizeof pm, "%.4g %%", 100.0 * (double)met[j] / (double)n);
        int any = st[j].n > 0;
        rfmt(q[0], sizeof q[0], any ? st[j].min : (double)NAN, 5);
        rfmt(q[1], sizeof q[1], any ? kcs_explore_stat_quantile(&st[j], 0.05) : (double)NAN, 5);
        rfmt(q[2], sizeof q[2], any ? kcs_explore_stat_quantile(&st[j], 0.50) : (double)NAN, 5);
        rfmt(q[3], sizeof q[3], any ? kcs_explore_stat_quantile(&st[j], 0.95) : (double)NAN, 5);
        rfmt(q[4], sizeof q[4], any ? st[j].max : (double)NAN, 5);
        rdoc_table_row(d, (const char *[]){name, range, pm, q[0], q[1], q[2], q[3], q[4]});
    }
    rdoc_table_end(d);
    /* Histograms drawn as steps, the target's limits marked. */
    for (size_t j = 0; j < m && d->status == KCS_OK; j++) {
        const kcs_spec_target *t = &s->targets[j];
        if (st[j].n == 0)
            continue;
        double hx[2 * EXPLORE_BINS + 2], hy[2 * EXPLORE_BINS + 2];
        double lo = st[j].lo, bw = (st[j].hi - st[j].lo) / EXPLORE_BINS;
        hx[0] = lo, hy[0] = 0.0;
        for (unsigned b = 0; b < EXPLORE_BINS; b++) {
            double share = 100.0 * (double)kcs_explore_stat_bin(&st[j], b) / (double)n;
            hx[1 + 2 * b] = lo + bw * b, hy[1 + 2 * b] = share;
            hx[2 + 2 * b] = lo + bw * (b + 1), hy[2 + 2 * b] = share;
        }
        hx[2 * EXPLORE_BINS + 1] = st[j].hi, hy[2 * EXPLORE_BINS + 1] = 0.0;
        char xl[128], title[160], id[96], cap[256];
        const char *label = strcmp(t->name, t->metric->name) == 0
                                ? kcs_report__metric_label(t->metric->name) : t->name;
        snprintf(xl, sizeof xl, "%s (%s)", label, kcs_report__unit_label(t->metric->unit));
        snprintf(title, sizeof title, "Distribution of the %s", label);
        snprintf(id, sizeof id, "hist-%zu", j);
        kcs_plot p = {.title = title, .xlabel = xl, .ylabel = "share of samples per bin (%)",
                      .zero_y = 1, .n_series = 1,
                      .series = {{"samples", hx, hy, 2 * EXPLORE_BINS + 2, KCS_PLOT_LINE}}};
        if (isfinite(t->min))
            p.vline[p.n_vlines++] = (kcs_plot_vline){t->min, "target min"};
        if (isfinite(t->max))
            p.vline[p.n_vlines++] = (kcs_plot_vline){t->max, "target max"};
        snprintf(cap, sizeof cap, "Histogram of the %s (target `%s`) over the samples, 20 bins "
                                  "(values beyond the range in the edge bins); the dotted lines are "
                                  "the target's limits.", label, t->name);
        rdoc_figure(d, id, &p, cap);
    }
out:
    free(x), free(pilot), free(st), free(w);
}

int kcs_report_spec(kcs_report_outcome *out, const char *dir, const kcs_spec *spec,
                    const kcs_report_options *opts, kcs_error *err)
{
    if (!dir || !spec)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "no report directory or spec");
    rep r = {.opt = opts ? opts : &default_opts, .err = err};
    /* The destination is checked before the optimisation, which can take long. */
    kcs_report_dir tmp;
    const kcs_report_input inputs[] = {{spec->path, "spec"},
                                       {spec->design_path, "spec's base design"}};
    int rc = kcs_report_dir_begin(&tmp, dir, inputs, 2, err);
    if (rc)
        return rc;
    progress(&r, "optimising");
    kcs_target_options to = KCS_TARGET_OPTIONS_INIT;
    to.starts = r.opt->starts ? r.opt->starts : 1;
    to.jobs = r.opt->jobs ? r.opt->jobs : 1;
    to.stop = r.opt->stop;
    to.progress = 0;
    kcs_target_result res;
    kcs_target_result_init(&res);
    kcs_error te = {0};
    rc = kcs_target_optimise(&res, spec, &to, &te);
    if (res.interrupted || (r.opt->stop && *r.opt->stop)) {
        kcs_target_result_dispose(&res);
        return kcs_report_dir_end(&tmp, kcs_error_set(err, KCS_ERROR, NOLOC, "interrupted"), err);
    }
    if (rc != KCS_OK && rc != KCS_EINFEASIBLE && !res.optimum) {
        kcs_target_result_dispose(&res);
        if (err)
            *err = te;
        return kcs_report_dir_end(&tmp, rc, err);
    }
    const kcs_vehicle *base = kcs_design_vehicle(spec->base);
    const kcs_vehicle *best = res.optimum ? res.optimum : base;
    char title[256];
    snprintf(title, sizeof title, "kcsteer report: %s", spec->name);
    if (rdoc_open(&r.doc, tmp.path, title, err) == KCS_OK) {
        r.doc.stop = r.opt->stop;
        report_head(&r);
        rdoc_para(&r.doc, "Spec `%s` on the base design `%s`: %zu free parameters, %zu targets, "
                          "objective `%s`, %zu start%s.",
                  spec->path, spec->design_path, spec->n_free, spec->n_targets,
                  kcs_spec_objective_name(spec->objective), res.starts, res.starts == 1 ? "" : "s");
        section_outcome(&r, spec, &res);
        section_targets(&r, spec, &res);
        section_parameters(&r, spec, &res);
        kcs_report__compare(&r.doc, "compare", "Baseline against optimised", 2,
                            (const kcs_vehicle *const[]){base, best},
                            (const char *const[]){"baseline", "optimised"});
        section_history(&r, &res);
        section_explore(&r, spec);
        section_conventions(&r);
        const char *what = res.status == KCS_OK ? "optimised" : "best compromise";
        rdoc_heading(&r.doc, 1, "optimised", "The %s design", what);
        section_summary(&r, best, kcs_design_name(spec->base), spec->design_path,
                        res.optimum ? what : NULL, spec->name, spec->path);
        vehicle_sections(&r, best, spec);
    }
    rc = rdoc_close(&r.doc);
    if (out)
        *out = (kcs_report_outcome){res.status == KCS_OK, res.elastic, r.doc.n_figures};
    kcs_target_result_dispose(&res);
    return kcs_report_dir_end(&tmp, rc, err);
}
