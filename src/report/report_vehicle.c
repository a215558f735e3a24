/* SPDX-License-Identifier: MIT */
/* kcsteer: the report sections on one vehicle: the understeer budget, steady-state
 * cornering, the steering system, 2-DOF dynamics and on-centre (docs/report.md). */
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

#include "report_section_priv.h"

/* ---- the understeer budget ---- */

/* The 0 g budget section; @p out gets the budget the dynamics sections build on. */
int kcs_report__budget(rep *r, const kcs_vehicle *v, kcs_budget *out)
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

void kcs_report__sweep(rep *r, const kcs_vehicle *v)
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

void kcs_report__steering(rep *r, const kcs_vehicle *v)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "steering", "Steering system");
    if (!(kcs_steering_ratio(&v->steering) > 0.0)) {
        rdoc_callout(d, "note", "The design gives no steering ratio (`steering.ratio`, or a rack c-factor and steering arm): no steering-system curves.");
        return;
    }
    kcs_steering_curves *res = kcs_steering_curves_new();
    double *buf = malloc(12 * KCS_STEERING_CURVE_MAX * sizeof *buf);
    kcs_error e = {0};
    if (!res || !buf) {
        kcs_steering_curves_free(res), free(buf);
        r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
        return;
    }
    if (kcs_steering_curves_compute(res, v, NULL, &e) != KCS_OK) {
        note_error(r, "The steering curves", &e);
        kcs_steering_curves_free(res), free(buf);
        return;
    }
    const kcs_steering_curve_summary *c = kcs_steering_curves_summary(res);
    size_t nay, nval;
    const kcs_steering_ay *cay = kcs_steering_curves_ay(res, &nay);
    const kcs_valve_sample *cval = kcs_steering_curves_valve(res, &nval);
    enum { M = KCS_STEERING_CURVE_MAX };
    double *ay = buf, *tq = buf + M, *tw = buf + 2 * M, *tr = buf + 3 * M, *us = buf + 4 * M,
           *ust = buf + 5 * M;
    for (size_t i = 0; i < nay; i++) {
        ay[i] = cay[i].ay_mps2 / G;
        tq[i] = cay[i].point.steering_wheel_torque_nm;
        tw[i] = cay[i].steering_wheel_torque_winding_nm;
        tr[i] = cay[i].steering_wheel_torque_returning_nm;
        us[i] = cay[i].understeer_rad_per_mps2 * DEG_PER_G;
        ust[i] = cay[i].understeer_total_rad_per_mps2 * DEG_PER_G;
    }
    rdoc_para(d, "At %.4g km/h. Steering-wheel torque gradient %.4g N*m/g at 0 g and %.4g N*m/g "
                 "at 0.1 g (frictionless).",
              c->speed_mps * KMH, c->torque_gradient_0g_nm_per_mps2 * G,
              c->torque_gradient_01g_nm_per_mps2 * G);
    kcs_plot t = {.title = "Steering-wheel torque vs lateral acceleration",
                  .xlabel = "lateral acceleration (g)", .ylabel = "steering-wheel torque (N*m)",
                  .zero_y = 1, .n_series = 3,
                  .series = {{"quasi-static, no friction", ay, tq, nay, KCS_PLOT_LINE},
                             {"winding on (with friction)", ay, tw, nay, KCS_PLOT_DASHED},
                             {"returning (with friction)", ay, tr, nay, KCS_PLOT_DASHED}}};
    rdoc_figure(d, "torque-vs-ay", &t, "Steering-wheel torque; friction splits it into a winding "
                                       "and a returning branch.");
    kcs_plot u = {.title = "Steering-system understeer vs lateral acceleration",
                  .xlabel = "lateral acceleration (g)", .ylabel = "steering-system understeer (deg/g)",
                  .zero_y = 1, .n_series = 2,
                  .series = {{"budget row (compliance x m_f)", ay, us, nay, KCS_PLOT_LINE},
                             {"whole steer gradient (compliance x F_f)", ay, ust, nay,
                              KCS_PLOT_DASHED}}};
    rdoc_figure(d, "steering-understeer", &u, "Tangent steering-system understeer: it falls as "
                                              "the assist stiffens the system (docs/steering.md).");
    if (nval > 0) {
        double *vt = buf + 6 * M, *va = buf + 7 * M, *vp = buf + 8 * M;
        double *ot = buf + 9 * M, *oa = buf + 10 * M, *op = buf + 11 * M;
        for (size_t i = 0; i < nval; i++) {
            vt[i] = cval[i].torsion_bar_torque_nm;
            va[i] = cval[i].valve_angle_rad * DEG;
            vp[i] = cval[i].assist_pressure_pa / 1e5;
        }
        /* Operating points at 0.1 g steps up to 0.6 g. */
        size_t no = 0;
        for (size_t i = 0; i < nay && no < 6; i++) {
            double level = 0.1 * (double)(no + 1);
            if (fabs(ay[i] - level) < 1e-9) {
                ot[no] = cay[i].point.torsion_bar_torque_nm;
                oa[no] = cay[i].point.valve_angle_rad * DEG;
                op[no] = cay[i].point.assist_pressure_pa / 1e5;
                no++;
            }
        }
        char at_speed[64];
        snprintf(at_speed, sizeof at_speed, "valve curve at %.4g km/h", c->speed_mps * KMH);
        kcs_plot vp1 = {.title = "Valve curve: assist pressure vs torsion-bar torque",
                        .xlabel = "torsion-bar torque (N*m)", .ylabel = "assist pressure (bar)",
                        .zero_y = 1, .n_series = 2,
                        .series = {{at_speed, vt, vp, nval, KCS_PLOT_LINE},
                                   {"operating points 0.1 g ... 0.6 g", ot, op, no, KCS_PLOT_POINTS}}};
        /* A speed-indexed family: each of its curves too (up to six), dashed. */
        enum { FAM = KCS_PLOT_MAX_SERIES - 2 };
        double *fam = malloc(FAM * nval * sizeof *fam);
        char fam_label[FAM][64];
        const kcs_steering *st = &v->steering;
        for (size_t k = 0; fam && k < st->valve_family_n && k < FAM; k++) {
            double uk = st->valve_family_speed_mps[k];
            for (size_t i = 0; i < nval; i++)
                fam[k * nval + i] = kcs_steering_assist_pressure(st, vt[i], uk, NULL) / 1e5;
            snprintf(fam_label[k], sizeof fam_label[k], "family curve at %.4g km/h", uk * KMH);
            vp1.series[vp1.n_series++] =
                (kcs_plot_series){fam_label[k], vt, fam + k * nval, nval, KCS_PLOT_DASHED};
        }
        rdoc_figure(d, "valve-torque", &vp1, "Assist pressure against torsion-bar torque, with the "
                                             "cornering operating points marked.");
        free(fam);
        kcs_plot vp2 = {.title = "Valve curve: assist pressure vs valve angle",
                        .xlabel = "valve angle (deg)", .ylabel = "assist pressure (bar)",
                        .zero_y = 1, .n_series = 2,
                        .series = {{at_speed, va, vp, nval, KCS_PLOT_LINE},
                                   {"operating points 0.1 g ... 0.6 g", oa, op, no, KCS_PLOT_POINTS}}};
        rdoc_figure(d, "valve-angle", &vp2, "Assist pressure against valve (torsion-bar) angle, "
                                            "with the same operating points.");
    } else {
        rdoc_para(d, "Manual steering: no valve curve.");
    }
    kcs_steering_curves_free(res), free(buf);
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

void kcs_report__dynamics(rep *r, const kcs_vehicle *v, const kcs_budget *b)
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

void kcs_report__oncentre(rep *r, const kcs_vehicle *v)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "oncentre", "On-centre steering");
    if (!(kcs_steering_ratio(&v->steering) > 0.0)) {
        rdoc_callout(d, "note", "The design gives no steering ratio: no on-centre metrics.");
        return;
    }
    kcs_oncentre_result *res = kcs_oncentre_result_new();
    kcs_error e = {0};
    if (!res) {
        r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
        return;
    }
    if (kcs_oncentre_compute(res, v, NULL, &e) != KCS_OK) {
        if (!rdoc_stopped(d)) /* an interrupted weave abandons the report */
            note_error(r, "The on-centre weave", &e);
        kcs_oncentre_result_free(res);
        return;
    }
    const kcs_oncentre_summary *o = kcs_oncentre_result_summary(res);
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
    size_t n;
    const kcs_oncentre_sample *loop = kcs_oncentre_result_loop(res, &n);
    double *buf = malloc(3 * n * sizeof *buf);
    if (!buf) {
        kcs_oncentre_result_free(res);
        r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
        return;
    }
    double *swa = buf, *tq = buf + n, *ay = buf + 2 * n;
    for (size_t i = 0; i < n; i++) {
        swa[i] = loop[i].steering_wheel_angle_rad * DEG;
        tq[i] = loop[i].steering_wheel_torque_nm;
        ay[i] = loop[i].lateral_acceleration_mps2 / G;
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
    kcs_oncentre_result_free(res);
}
