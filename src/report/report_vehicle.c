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

/* The constant-radius curves of one design, in report units. */
enum { SW_AY, SW_KT, SW_KS, SW_KB, SW_SWA, SW_ACK, SW_HD, SW_ROLL, SW_FZ, SW_N = SW_FZ + 4 };
typedef struct sweep_curves {
    size_t n;
    double *c[SW_N];
    kcs_sweep_summary sum;
    int has_ratio;
} sweep_curves;

/* KCS_OK, or the sweep's error (then nothing is left allocated). */
static int sweep_curves_compute(sweep_curves *out, const kcs_vehicle *v, kcs_error *e)
{
    kcs_sweep_options so = KCS_SWEEP_OPTIONS_INIT;
    size_t cap = kcs_sweep_capacity(v, &so);
    kcs_sweep_point *pt = cap ? malloc(cap * sizeof *pt) : NULL;
    double *buf = cap ? malloc(SW_N * cap * sizeof *buf) : NULL;
    *out = (sweep_curves){0};
    if (!pt || !buf) {
        free(pt), free(buf);
        return kcs_error_set(e, KCS_ENOMEM, NOLOC, "out of memory");
    }
    int rc = kcs_sweep_compute(pt, cap, &out->sum, v, &so, e);
    if (rc != KCS_OK) {
        free(pt), free(buf);
        return rc;
    }
    for (int k = 0; k < SW_N; k++)
        out->c[k] = buf + (size_t)k * cap;
    double ratio = kcs_steering_ratio(&v->steering);
    out->has_ratio = ratio > 0.0;
    double N = out->has_ratio ? ratio : 1.0;
    out->n = out->sum.n_points;
    for (size_t i = 0; i < out->n; i++) {
        out->c[SW_AY][i] = pt[i].ay_mps2 / G;
        out->c[SW_KT][i] = pt[i].k_tangent_rad_per_mps2 * DEG_PER_G;
        /* The sweep's own secant: the tangent at 0 g when delta(0) = L/R (ax = 0), NaN (a
         * gap in the chart) when it has no value there (ax != 0: Fx_f delta at 0 g). */
        out->c[SW_KS][i] = pt[i].k_secant_rad_per_mps2 * DEG_PER_G;
        out->c[SW_KB][i] = pt[i].k_rad_per_mps2 * DEG_PER_G;
        out->c[SW_SWA][i] = N * pt[i].steer_rad * DEG;
        out->c[SW_ACK][i] = N * pt[i].ackermann_steer_rad * DEG;
        out->c[SW_HD][i] = pt[i].handling_rad * DEG;
        out->c[SW_ROLL][i] = pt[i].roll_rad * DEG;
        for (int w = 0; w < 4; w++)
            out->c[SW_FZ + w][i] = pt[i].wheel_load_n[w];
    }
    free(pt);
    return KCS_OK;
}

/* One series per design of curve @p y against @p x ("sedan", "sedan-nonlinear"). */
static void per_design(kcs_plot *p, const rep *r, const sweep_curves *sc, size_t nd, int x, int y,
                       kcs_plot_style style)
{
    for (size_t j = 0; j < nd && p->n_series < KCS_PLOT_MAX_SERIES; j++)
        if (sc[j].n)
            p->series[p->n_series++] = (kcs_plot_series){r->name[j], sc[j].c[x], sc[j].c[y],
                                                         sc[j].n, style | KCS_PLOT_COLOUR(j)};
}

/* K runs away as an axle saturates: where a design stops at its limit, show the range up to
 * 80 % of the limit with room above (1.5 times the largest K there), and mark the limit. */
static void k_axis_to_limit(kcs_plot *p, char *cap, size_t size, char (*label)[96], const rep *r,
                            const sweep_curves *sc, size_t nd)
{
    double kmax = 0.0, first_lim = (double)NAN;
    int axle = 0, any = 0;
    for (size_t j = 0; j < nd; j++) {
        const sweep_curves *s = &sc[j];
        int sat = s->sum.stop == KCS_SWEEP_STOP_SATURATION && isfinite(s->sum.limit_ay_mps2) && s->n > 1;
        double lim = sat ? s->sum.limit_ay_mps2 / G : (double)INFINITY;
        for (size_t i = 0; i < s->n && s->c[SW_AY][i] <= 0.8 * lim; i++) {
            kmax = fmax(kmax, fabs(s->c[SW_KT][i]));
            if (!r->n_over)
                kmax = fmax(kmax, fmax(fabs(s->c[SW_KS][i]), fabs(s->c[SW_KB][i])));
        }
        if (!sat || p->n_vlines >= KCS_PLOT_MAX_VLINES)
            continue;
        if (!any)
            first_lim = lim, axle = s->sum.limiting_axle;
        any = 1;
        snprintf(label[j], sizeof label[j], "%s%slimit %.3g g (%s axle)", r->n_over ? r->name[j] : "",
                 r->n_over ? ": " : "", lim, s->sum.limiting_axle == 1 ? "rear" : "front");
        p->vline[p->n_vlines++] = (kcs_plot_vline){lim, label[j]};
    }
    if (!any || !(kmax > 0.0))
        return;
    p->clip_y = 1;
    p->y_top = 1.5 * kmax;
    char top[32];
    size_t len = strlen(cap);
    if (r->n_over)
        snprintf(cap + len, size - len, " K grows without bound as an axle saturates at a design's "
                                        "limit (marked): the axis stops at %s deg/g, 1.5 times the "
                                        "largest K up to 80 %% of the limits.",
                 rfmt(top, sizeof top, p->y_top, 3));
    else
        snprintf(cap + len, size - len, " K grows without bound as the %s axle saturates at the "
                                        "limit (%.3g g, marked): the axis stops at %s deg/g, 1.5 "
                                        "times the largest K up to 80 %% of the limit.",
                 axle == 1 ? "rear" : "front", first_lim, rfmt(top, sizeof top, p->y_top, 3));
}

static void sweep_charts(rep *r, const sweep_curves *sc, size_t nd)
{
    rdoc *d = &r->doc;
    const sweep_curves *s0 = &sc[0];
    double *ay = s0->c[SW_AY];
    size_t n = s0->n;
    kcs_plot p = {.title = "Understeer gradient vs lateral acceleration",
                  .xlabel = "lateral acceleration (g)", .ylabel = "understeer gradient K (deg/g)",
                  .zero_y = 1};
    if (r->n_over) {
        per_design(&p, r, sc, nd, SW_AY, SW_KT, KCS_PLOT_LINE);
    } else {
        p.n_series = 3;
        p.series[0] = (kcs_plot_series){"K tangent d(delta - L/R)/d(ay)", ay, s0->c[SW_KT], n, KCS_PLOT_LINE};
        p.series[1] = (kcs_plot_series){"K secant (delta - L/R)/ay", ay, s0->c[SW_KS], n, KCS_PLOT_DASHED};
        p.series[2] = (kcs_plot_series){"K from the budget rows", ay, s0->c[SW_KB], n, KCS_PLOT_POINTS};
    }
    char kcap[512];
    snprintf(kcap, sizeof kcap, "%s", r->n_over ? "K tangent d(delta - L/R)/d(ay) of each design "
                                                  "along the constant-radius test."
                                                : "K along the constant-radius test: tangent, "
                                                  "secant, and the sum of the budget rows at each point.");
    char limit_label[KCS_REPORT_MAX_COMPARE + 1][96];
    k_axis_to_limit(&p, kcap, sizeof kcap, limit_label, r, sc, nd);
    rdoc_figure(d, "k-vs-ay", &p, kcap);
    int ratio = s0->has_ratio;
    kcs_plot s = {.title = ratio ? "Steering-wheel angle vs lateral acceleration"
                                 : "Road-wheel steer vs lateral acceleration",
                  .xlabel = "lateral acceleration (g)",
                  .ylabel = ratio ? "steering-wheel angle (deg)" : "road-wheel steer (deg)",
                  .zero_y = 1};
    if (r->n_over) { /* one axis: steering-wheel angles, or road-wheel steer, not both */
        sweep_curves same[KCS_REPORT_MAX_COMPARE + 1];
        for (size_t j = 0; j < nd; j++)
            same[j] = sc[j], same[j].n = sc[j].has_ratio == ratio ? sc[j].n : 0;
        per_design(&s, r, same, nd, SW_AY, SW_SWA, KCS_PLOT_LINE);
    } else {
        s.n_series = 2;
        s.series[0] = (kcs_plot_series){"steady state", ay, s0->c[SW_SWA], n, KCS_PLOT_LINE};
        s.series[1] = (kcs_plot_series){"Ackermann (L/R)", ay, s0->c[SW_ACK], n, KCS_PLOT_DASHED};
    }
    rdoc_figure(d, "swa-vs-ay", &s, r->n_over ? (ratio ? "Constant-radius test, each design "
                                                         "with its own steering ratio (one without "
                                                         "a ratio is left out)."
                                                       : "Constant-radius test: road-wheel steer "
                                                         "of the designs without a steering ratio.")
                                              : "Constant-radius test: the slope above the "
                                                "Ackermann line is the understeer (times the "
                                                "steering ratio).");
    kcs_plot h = {.title = "Handling diagram", .xlabel = "L/R - delta (deg)",
                  .ylabel = "lateral acceleration (g)", .zero_y = 1};
    if (r->n_over)
        per_design(&h, r, sc, nd, SW_HD, SW_AY, KCS_PLOT_LINE);
    else
        h.n_series = 1, h.series[0] = (kcs_plot_series){NULL, s0->c[SW_HD], ay, n, KCS_PLOT_LINE};
    rdoc_figure(d, "handling-diagram", &h, "Handling diagram (Pacejka ch. 1): lateral acceleration "
                                           "against L/R - delta; leaning left is understeer.");
    kcs_plot ro = {.title = "Body roll angle vs lateral acceleration",
                   .xlabel = "lateral acceleration (g)", .ylabel = "roll angle (deg)", .zero_y = 1};
    if (r->n_over)
        per_design(&ro, r, sc, nd, SW_AY, SW_ROLL, KCS_PLOT_LINE);
    else
        ro.n_series = 1, ro.series[0] = (kcs_plot_series){NULL, ay, s0->c[SW_ROLL], n, KCS_PLOT_LINE};
    rdoc_figure(d, "roll-vs-ay", &ro, "Body roll toward the outside of the turn along the "
                                      "constant-radius test; its slope at 0 g is the roll gradient.");
    static const char *const wheel[4] = {"front outer", "front inner", "rear outer", "rear inner"};
    kcs_plot wl = {.title = "Wheel loads vs lateral acceleration", .xlabel = "lateral acceleration (g)",
                   .ylabel = "vertical wheel load Fz (N)", .zero_y = 1, .n_series = 4};
    for (int w = 0; w < 4; w++)
        wl.series[w] = (kcs_plot_series){wheel[w], ay, s0->c[SW_FZ + w], n,
                                         w % 2 ? KCS_PLOT_DASHED : KCS_PLOT_LINE};
    char wcap[256];
    snprintf(wcap, sizeof wcap, "The four wheel loads along the constant-radius test (lateral load "
                                "transfer from the roll stiffness distribution and roll centres)%s%s.",
             r->n_over ? ", of " : "", r->n_over ? r->name[0] : "");
    rdoc_figure(d, "wheel-loads-vs-ay", &wl, wcap);
}

void kcs_report__sweep(rep *r, const kcs_vehicle *v)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "cornering", "Steady-state cornering (ISO 4138 constant radius)");
    sweep_curves sc[KCS_REPORT_MAX_COMPARE + 1];
    size_t nd = 1 + r->n_over;
    kcs_error e = {0};
    int rc = sweep_curves_compute(&sc[0], v, &e);
    if (rc == KCS_ENOMEM) {
        r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
        return;
    }
    if (rc != KCS_OK) {
        note_error(r, "The sweep", &e);
        return;
    }
    rdoc_para(d, "Radius %.4g m, lateral acceleration from 0 g in steps of %.3g g: %s. Largest "
                 "reconciliation residual between the budget rows and the numerical solve: %.2g.",
              sc[0].sum.radius_m, sc[0].sum.ay_step_mps2 / G, sc[0].sum.message, sc[0].sum.max_residual);
    for (size_t j = 1; j < nd; j++) {
        kcs_error ej = {0};
        if (sweep_curves_compute(&sc[j], r->over[j - 1], &ej) != KCS_OK)
            rdoc_callout(d, "note", "The sweep of %s could not be computed: %s", r->name[j], ej.message);
    }
    sweep_charts(r, sc, nd);
    for (size_t j = 0; j < nd; j++)
        free(sc[j].c[0]);
}

/* ---- on-centre ---- */

/* The weave's last cycle in report units: SWA (deg), torque (N*m), ay (g); NULL on no memory. */
static double *weave_loop(const kcs_oncentre_result *o, size_t *count)
{
    size_t n = 0;
    const kcs_oncentre_sample *loop = kcs_oncentre_result_loop(o, &n);
    double *buf = malloc(3 * (n ? n : 1) * sizeof *buf);
    for (size_t i = 0; buf && i < n; i++) {
        buf[i] = loop[i].steering_wheel_angle_rad * DEG;
        buf[n + i] = loop[i].steering_wheel_torque_nm;
        buf[2 * n + i] = loop[i].lateral_acceleration_mps2 / G;
    }
    *count = buf ? n : 0;
    return buf;
}

/* The three loops of @p o0 (the report's design) and of each overlaid design with steering. */
static void weave_charts(rep *r, const kcs_oncentre_result *o0)
{
    rdoc *d = &r->doc;
    size_t n[KCS_REPORT_MAX_COMPARE + 1] = {0};
    double *loop[KCS_REPORT_MAX_COMPARE + 1] = {weave_loop(o0, &n[0])};
    kcs_oncentre_result *o = r->n_over ? kcs_oncentre_result_new() : NULL;
    for (size_t j = 1; o && j <= r->n_over; j++) {
        kcs_error e = {0};
        if (!(kcs_steering_ratio(&r->over[j - 1]->steering) > 0.0) ||
            kcs_oncentre_compute(o, r->over[j - 1], NULL, &e) != KCS_OK) {
            if (rdoc_stopped(d))
                break;
            continue;
        }
        loop[j] = weave_loop(o, &n[j]);
    }
    kcs_oncentre_result_free(o);
    if (!loop[0] || (r->n_over && !o)) {
        r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
    } else {
        static const struct { const char *id, *title, *xlabel, *ylabel, *caption; int x, y; } fig[3] = {
            {"weave-torque-ay", "Weave: steering-wheel torque vs lateral acceleration",
             "lateral acceleration (g)", "steering-wheel torque (N*m)",
             "Torque against lateral acceleration: the loop width at 0 g is the torque at 0 g, at "
             "0 N*m the ay deadband.", 2, 1},
            {"weave-torque-swa", "Weave: steering-wheel torque vs steering-wheel angle",
             "steering-wheel angle (deg)", "steering-wheel torque (N*m)",
             "Torque against steering-wheel angle: the loop width at 0 N*m is the torque deadband.",
             0, 1},
            {"weave-ay-swa", "Weave: lateral acceleration vs steering-wheel angle",
             "steering-wheel angle (deg)", "lateral acceleration (g)",
             "Lateral acceleration against steering-wheel angle: the loop width at 0 g is the "
             "hysteresis.", 0, 2},
        };
        for (int k = 0; k < 3; k++) {
            kcs_plot p = {.title = fig[k].title, .xlabel = fig[k].xlabel, .ylabel = fig[k].ylabel};
            for (size_t j = 0; j <= r->n_over; j++)
                if (loop[j])
                    p.series[p.n_series++] = (kcs_plot_series){
                        r->n_over ? r->name[j] : NULL, loop[j] + (size_t)fig[k].x * n[j],
                        loop[j] + (size_t)fig[k].y * n[j], n[j], KCS_PLOT_LINE | KCS_PLOT_COLOUR(j)};
            rdoc_figure(d, fig[k].id, &p, fig[k].caption);
        }
    }
    for (size_t j = 0; j <= r->n_over; j++)
        free(loop[j]);
}

void kcs_report__oncentre(rep *r, const kcs_vehicle *v)
{
    rdoc *d = &r->doc;
    if (steering_section(r, v, "oncentre", "On-centre steering",
                         "The design gives no steering ratio: no on-centre metrics."))
        return;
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
    /* Each row a registered metric: its name and unit as every table of the report shows
     * them (kcsteer oncentre's JSON and CSV keep the keys); width: a loop width, where a
     * negative value is a loop opened the other way, not a band. */
    struct { const char *metric; size_t off; double scale; int width; } rows[] = {
#define OC(m, k, s, w) {k, offsetof(kcs_oncentre_metrics, m), s, w}
        OC(sensitivity_0g_mps2_per_rad, "steering_sensitivity_0g_g_per_100deg", sens, 0),
        OC(sensitivity_01g_mps2_per_rad, "steering_sensitivity_0_1g_g_per_100deg", sens, 0),
        OC(min_sensitivity_mps2_per_rad, "minimum_steering_sensitivity_g_per_100deg", sens, 0),
        OC(torque_gradient_0g_nm_per_mps2, "torque_gradient_0g_Nm_per_g", G, 0),
        OC(torque_gradient_01g_nm_per_mps2, "torque_gradient_0_1g_Nm_per_g", G, 0),
        OC(torque_01g_nm, "torque_at_0_1g_Nm", 1.0, 0),
        OC(steering_stiffness_nm_per_rad, "steering_stiffness_Nm_per_deg", 1.0 / DEG, 0),
        OC(yaw_gain_per_s, "yaw_rate_gain_deg_per_s_per_deg", 1.0, 0),
        OC(torque_at_0g_nm, "torque_at_0g_Nm", 1.0, 1),
        OC(ay_deadband_mps2, "lateral_acceleration_deadband_g", 1.0 / G, 1),
        OC(torque_deadband_rad, "torque_deadband_deg", DEG, 1),
        OC(hysteresis_rad, "steering_hysteresis_deg", DEG, 1),
#undef OC
    };
    /* Without friction a negative width is the tyre's lag alone: there is no band. */
    const int no_friction = kcs_report__frictionless(v);
    const char *hdr[] = {"metric", "unit", "quasi-static", "weave"};
    rdoc_table_begin(d, 4, hdr);
    char reversed[640] = ""; /* at most the 4 widths x 2 columns, ~60 characters each */
    size_t nrev = 0;
    for (size_t i = 0; i < N_(rows); i++) {
        const kcs_metric *m = NULL;
        kcs_metric_lookup(&m, rows[i].metric, NULL);
        const char *name = kcs_report__metric_label(rows[i].metric);
        const char *unit = kcs_report__unit_label(m ? m->unit : "");
        double v2[2] = {*(const double *)((const char *)&o->quasi_static + rows[i].off) * rows[i].scale,
                        *(const double *)((const char *)&o->weave + rows[i].off) * rows[i].scale};
        char cell[2][48];
        for (int c = 0; c < 2; c++) {
            if (rows[i].width && v2[c] < 0.0 && no_friction) {
                snprintf(cell[c], sizeof cell[c], "none (no friction)");
            } else if (rows[i].width && v2[c] < 0.0) { /* "none", and the signed value below */
                snprintf(cell[c], sizeof cell[c], "none (see below)");
                char sv[32];
                nrev += (size_t)snprintf(reversed + nrev, nrev < sizeof reversed ? sizeof reversed - nrev : 0,
                                         "%s%s %s %s (%s)", nrev ? "; " : "", name,
                                         rfmt(sv, sizeof sv, v2[c], 4), unit,
                                         c ? "weave" : "quasi-static");
            } else {
                rfmt(cell[c], sizeof cell[c], v2[c], 4);
            }
        }
        rdoc_table_row(d, (const char *[]){name, unit, cell[0], cell[1]});
    }
    rdoc_table_end(d);
    if (no_friction)
        rdoc_para(d, "The design has no steering friction (`steering.column_friction` and "
                     "`steering.rack_friction` are 0): the quasi-static loops close, and a weave "
                     "loop that opens at all does so because the torque follows the front tyre "
                     "force, which lags the steering-wheel angle. That lag opens the torque-angle "
                     "loop the other way round, so it has no deadband: \"none (no friction)\" "
                     "(docs/oncentre.md).");
    else if (nrev)
        rdoc_para(d, "none: the loop opens the other way, so it has no band to measure. "
                     "The torque follows the front tyre force, which lags the steering-wheel "
                     "angle in the weave and opens the loop backward; friction opens it forward, "
                     "and here the lag is the larger (docs/oncentre.md). Signed widths, as "
                     "`kcsteer oncentre` prints them: %s.", reversed);
    weave_charts(r, res);
    kcs_oncentre_result_free(res);
}
