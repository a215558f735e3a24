/* SPDX-License-Identifier: MIT */
/* kcsteer: the report's 2-DOF sections: steady-state gains vs speed, eigenvalues, the
 * frequency response (and normalised), the step steer; every design of an overlay at the
 * same speeds (docs/report.md). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

#include <kcsteer/bicycle.h>
#include <kcsteer/budget.h>

#include "report_section_priv.h"

enum { ND = KCS_REPORT_MAX_COMPARE + 1 };

typedef struct dyn_ctx {
    size_t nd;               ///< designs: [0] the report's, then the overlaid ones
    int ok[ND];              ///< its budget could be computed
    kcs_budget b[ND];
    kcs_bicycle bike[ND];
    double vmax;             ///< highest speed shown, m/s
    double vcrit;            ///< the lowest critical speed of the designs, or +inf
} dyn_ctx;

static void speed_marks(kcs_plot *p, const kcs_budget *b, double scale)
{
    static char text[2][64]; /* one chart at a time */
    if (isfinite(b->characteristic_speed_mps)) {
        snprintf(text[0], sizeof text[0], "characteristic speed %.4g km/h", b->characteristic_speed_mps * KMH);
        p->vline[p->n_vlines++] = (kcs_plot_vline){b->characteristic_speed_mps * scale, text[0]};
    }
    if (isfinite(b->critical_speed_mps)) {
        snprintf(text[1], sizeof text[1], "critical speed %.4g km/h", b->critical_speed_mps * KMH);
        p->vline[p->n_vlines++] = (kcs_plot_vline){b->critical_speed_mps * scale, text[1]};
    }
}

static void section_gains(rep *r, const dyn_ctx *x)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "gains", "Steady-state gains vs speed");
    enum { NS = 80, NG = 4 };
    static double u[NS], g[ND][NG][NS];
    for (int i = 0; i < NS; i++)
        u[i] = x->vmax * (double)(i + 1) / NS * KMH;
    for (size_t j = 0; j < x->nd; j++)
        for (int i = 0; i < NS && x->ok[j]; i++) {
            double U = u[i] / KMH;
            kcs_gains gn;
            kcs_bicycle_gains(&gn, &x->bike[j], U);
            int beyond = isfinite(x->b[j].critical_speed_mps) && U > 0.97 * x->b[j].critical_speed_mps;
            g[j][0][i] = beyond ? (double)NAN : gn.yaw_rate_gain_per_s;
            g[j][1][i] = beyond ? (double)NAN : gn.lateral_acceleration_gain_mps2_per_rad / G / DEG;
            g[j][2][i] = beyond ? (double)NAN : gn.curvature_gain_per_m_rad;
            g[j][3][i] = beyond ? (double)NAN : gn.sideslip_gain;
        }
    rdoc_para(d, "Gains per road-wheel angle of the 2-DOF model with the budget's effective "
                 "axle stiffnesses; the yaw-rate gain peaks at the characteristic speed. Near "
                 "and beyond a critical speed the gains are not drawn.%s",
              r->n_over ? " Each design's characteristic or critical speed is in the side-by-side "
                          "table." : "");
    static const struct { const char *id, *title, *ylabel, *label, *caption; } fig[NG] = {
        {"yaw-gain", "Yaw-rate gain vs speed", "yaw-rate gain r/delta (1/s)", "r/delta",
         "Steady-state yaw-rate gain per road-wheel angle."},
        {"ay-gain", "Lateral-acceleration gain vs speed", "lateral-acceleration gain ay/delta (g/deg)",
         "ay/delta", "Steady-state lateral-acceleration gain per road-wheel angle."},
        {"curvature-gain", "Curvature gain vs speed", "curvature gain (1/R)/delta (1/m per rad)",
         "(1/R)/delta", "Steady-state path-curvature gain per road-wheel angle, 1/(L + K U^2): "
         "1/L at walking pace, falling with speed for an understeering car."},
        {"sideslip-gain", "Sideslip gain vs speed", "sideslip gain beta/delta (deg/deg)", "beta/delta",
         "Steady-state sideslip at the centre of gravity per road-wheel angle (ISO sign): it "
         "changes sign at the speed where the car points along its path."},
    };
    for (int k = 0; k < NG; k++) {
        kcs_plot p = {.title = fig[k].title, .xlabel = "speed (km/h)", .ylabel = fig[k].ylabel,
                      .zero_y = 1};
        char lab[ND][128];
        for (size_t j = 0; j < x->nd; j++)
            if (x->ok[j])
                p.series[p.n_series++] = (kcs_plot_series){
                    rep_label(lab[j], sizeof lab[j], r, j, r->n_over ? NULL : fig[k].label), u,
                    g[j][k], NS, KCS_PLOT_LINE | KCS_PLOT_COLOUR(j)};
        if (!r->n_over)
            speed_marks(&p, &x->b[0], KMH);
        rdoc_figure(d, fig[k].id, &p, fig[k].caption);
    }
}

static void section_modes(rep *r, const dyn_ctx *x)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "modes", "Eigenvalues vs speed");
    enum { NS = 60 };
    static double re[ND][2][NS], im[ND][2][NS];
    double lo = 20.0 / KMH;
    kcs_plot p = {.title = "Root locus, 20 km/h to the top speed",
                  .xlabel = "real part (1/s)", .ylabel = "imaginary part (rad/s)"};
    char lab[ND][2][128];
    for (size_t j = 0; j < x->nd; j++) {
        if (!x->ok[j])
            continue;
        for (int i = 0; i < NS; i++) {
            double U = lo + (x->vmax - lo) * (double)i / (NS - 1);
            kcs_modes m;
            kcs_bicycle_modes(&m, &x->bike[j], U);
            re[j][0][i] = m.eig_re[0], im[j][0][i] = m.eig_im[0];
            re[j][1][i] = m.eig_re[1], im[j][1][i] = m.eig_im[1];
        }
        for (int k = 0; k < 2; k++)
            p.series[p.n_series++] = (kcs_plot_series){
                rep_label(lab[j][k], sizeof lab[j][k], r, j,
                          r->n_over ? (k ? "mode 2" : "mode 1") : k ? "eigenvalue 2" : "eigenvalue 1"),
                re[j][k], im[j][k], NS,
                (r->n_over ? (k ? KCS_PLOT_DASHED : KCS_PLOT_LINE) : KCS_PLOT_LINE_POINTS) |
                    (r->n_over ? KCS_PLOT_COLOUR(j) : 0)};
    }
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
        kcs_bicycle_modes(&m, &x->bike[0], speeds[i] / KMH);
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

enum { NF = 100 };

/* The Bode data of every design at two speeds. */
typedef struct bode_data {
    double sp[2];
    double f[NF];
    double y[ND][2][6][NF]; ///< yaw gain, yaw phase, ay gain, ay phase, yaw and ay gain / steady
    char lab[ND][2][128];
} bode_data;

static void bode_compute(bode_data *bd, const rep *r, const dyn_ctx *x)
{
    bd->sp[0] = 60.0 / KMH, bd->sp[1] = 120.0 / KMH;
    if (x->vcrit < 130.0 / KMH)
        bd->sp[0] = 0.4 * x->vcrit, bd->sp[1] = 0.8 * x->vcrit;
    for (int i = 0; i < NF; i++)
        bd->f[i] = 0.05 * pow(100.0, (double)i / (NF - 1)); /* 0.05 to 5 Hz */
    for (size_t j = 0; j < x->nd; j++)
        for (int k = 0; k < 2 && x->ok[j]; k++) {
            kcs_freq_point fp[NF];
            kcs_gains gn;
            kcs_bicycle_frequency_response(fp, &x->bike[j], bd->sp[k], bd->f, NF);
            kcs_bicycle_gains(&gn, &x->bike[j], bd->sp[k]);
            for (int i = 0; i < NF; i++) {
                bd->y[j][k][0][i] = fp[i].yaw_rate_gain_per_s;
                bd->y[j][k][1][i] = fp[i].yaw_rate_phase_deg;
                bd->y[j][k][2][i] = fp[i].lateral_acceleration_gain_mps2_per_rad / G / DEG;
                bd->y[j][k][3][i] = fp[i].lateral_acceleration_phase_deg;
                bd->y[j][k][4][i] = fp[i].yaw_rate_gain_per_s / gn.yaw_rate_gain_per_s;
                bd->y[j][k][5][i] = fp[i].lateral_acceleration_gain_mps2_per_rad /
                                    gn.lateral_acceleration_gain_mps2_per_rad;
            }
            char sp[32];
            snprintf(sp, sizeof sp, "%.0f km/h", bd->sp[k] * KMH);
            rep_label(bd->lab[j][k], sizeof bd->lab[j][k], r, j, sp);
            if (!r->n_over)
                snprintf(bd->lab[j][k], sizeof bd->lab[j][k], "%s", sp);
        }
}

/* The normalised response: gain over the steady-state gain at the same speed. */
static void bode_normalised(rep *r, const dyn_ctx *x, const bode_data *bd)
{
    kcs_plot p = {.title = "Normalised frequency response", .xlabel = "frequency (Hz)",
                  .ylabel = "gain / steady-state gain (1)", .log_x = 1};
    char lab[ND][2][160];
    for (size_t j = 0; j < x->nd; j++)
        for (int q = 0; q < 2 && x->ok[j]; q++)     /* yaw rate, lateral acceleration */
            for (int k = r->n_over ? 1 : 0; k < 2; k++) {
                const char *what = q ? "ay" : "yaw rate";
                if (r->n_over)
                    snprintf(lab[j][q], sizeof lab[j][q], "%s: %s", r->name[j], what);
                else
                    snprintf(lab[j][q], sizeof lab[j][q], "%s", what);
                /* alone: both speeds, one colour per curve; overlaid: the higher speed */
                char *l = r->n_over ? lab[j][q] : NULL;
                static char alone[4][64];
                if (!l) {
                    snprintf(alone[2 * q + k], sizeof alone[0], "%s, %s", what, bd->lab[j][k]);
                    l = alone[2 * q + k];
                }
                p.series[p.n_series++] = (kcs_plot_series){
                    l, bd->f, bd->y[j][k][4 + q], NF,
                    (q ? KCS_PLOT_DASHED : KCS_PLOT_LINE) | (r->n_over ? KCS_PLOT_COLOUR(j) : 0)};
            }
    char cap[256], at[48] = "each speed";
    if (r->n_over)
        snprintf(at, sizeof at, "%.0f km/h", bd->sp[1] * KMH);
    snprintf(cap, sizeof cap, "Yaw-rate and lateral-acceleration (dashed) gain over their "
                              "steady-state gains at the same speed (%s): 1 at low frequency; a "
                              "rise above 1 is a resonance, the fall sets the response bandwidth.",
             at);
    rdoc_figure(&r->doc, "bode-normalised", &p, cap);
}

static void section_bode(rep *r, const dyn_ctx *x)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "frequency-response", "Frequency response");
    bode_data *bd = malloc(sizeof *bd);
    if (!bd) {
        r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
        return;
    }
    bode_compute(bd, r, x);
    char l0[32], l1[32];
    snprintf(l0, sizeof l0, "%.0f km/h", bd->sp[0] * KMH);
    snprintf(l1, sizeof l1, "%.0f km/h", bd->sp[1] * KMH);
    rdoc_para(d, "Per road-wheel angle, at %s and %s (dashed), 0.05 to 5 Hz.", l0, l1);
    static const struct { const char *id, *title, *ylabel, *caption; } figs[] = {
        {"bode-yaw-gain", "Yaw-rate response: gain", "yaw-rate gain |r/delta| (1/s)",
         "Yaw-rate response: gain per road-wheel angle against steering frequency."},
        {"bode-yaw-phase", "Yaw-rate response: phase", "yaw-rate phase (deg)",
         "Yaw-rate response: phase against steering frequency."},
        {"bode-ay-gain", "Lateral-acceleration response: gain", "lateral-acceleration gain |ay/delta| (g/deg)",
         "Lateral-acceleration response: gain per road-wheel angle against steering frequency."},
        {"bode-ay-phase", "Lateral-acceleration response: phase", "lateral-acceleration phase (deg)",
         "Lateral-acceleration response: phase against steering frequency."},
    };
    for (size_t i = 0; i < N_(figs); i++) {
        kcs_plot p = {.title = figs[i].title, .xlabel = "frequency (Hz)", .ylabel = figs[i].ylabel,
                      .log_x = 1};
        for (size_t j = 0; j < x->nd; j++)
            for (int k = 0; k < 2 && x->ok[j]; k++)
                p.series[p.n_series++] = (kcs_plot_series){
                    bd->lab[j][k], bd->f, bd->y[j][k][i], NF,
                    (k ? KCS_PLOT_DASHED : KCS_PLOT_LINE) | (r->n_over ? KCS_PLOT_COLOUR(j) : 0)};
        rdoc_figure(d, figs[i].id, &p, figs[i].caption);
    }
    bode_normalised(r, x, bd);
    free(bd);
}

static void section_step(rep *r, const dyn_ctx *x)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "step-steer", "Step-steer response");
    double U = 100.0 / KMH;
    if (x->vcrit < 125.0 / KMH)
        U = 0.8 * x->vcrit;
    enum { NT = 301 };
    static double t[ND][NT], yr[NT], ay[NT], nr[ND][NT], na[ND][NT];
    size_t n[ND] = {0};
    kcs_step_result s0 = {0};
    double steer = 1.0 / DEG;
    kcs_plot p = {.title = "Step-steer response", .xlabel = "time (s)",
                  .ylabel = "response / steady-state value (1)", .zero_y = 1};
    char lab[ND][2][128];
    for (size_t j = 0; j < x->nd; j++) {
        kcs_step_result s;
        kcs_error e = {0};
        if (!x->ok[j])
            continue;
        if (kcs_bicycle_step_response(&s, &x->bike[j], U, steer, 3.0, 0.01, t[j], yr, ay, NULL, NT, &e)) {
            if (j == 0) {
                note_error(r, "The step response", &e);
                return;
            }
            continue;
        }
        if (j == 0)
            s0 = s;
        n[j] = s.n;
        for (size_t i = 0; i < s.n; i++) {
            nr[j][i] = yr[i] / s.steady_yaw_rate_radps;
            na[j][i] = ay[i] / s.steady_lateral_acceleration_mps2;
        }
        kcs_plot_style c = r->n_over ? KCS_PLOT_COLOUR(j) : 0;
        p.series[p.n_series++] = (kcs_plot_series){rep_label(lab[j][0], sizeof lab[j][0], r, j, "yaw rate"),
                                                   t[j], nr[j], n[j], KCS_PLOT_LINE | c};
        p.series[p.n_series++] = (kcs_plot_series){
            rep_label(lab[j][1], sizeof lab[j][1], r, j, r->n_over ? "ay" : "lateral acceleration"), t[j], na[j], n[j],
            KCS_PLOT_DASHED | c};
    }
    char a[32], b2[32], c[32], dd[32];
    rdoc_para(d, "An ideal 1 deg road-wheel step at t = 0 from straight running at %.4g km/h "
                 "(2-DOF model, GSL rkf45). Steady state: yaw rate %.4g deg/s, lateral "
                 "acceleration %.4g g. 90 %% response time: yaw rate %s s, lateral acceleration "
                 "%s s; yaw-rate peak at %s s, overshoot %s %%.",
              U * KMH, s0.steady_yaw_rate_radps * DEG, s0.steady_lateral_acceleration_mps2 / G,
              rfmt(a, sizeof a, s0.yaw_rate_response_time_s, 4),
              rfmt(b2, sizeof b2, s0.lateral_acceleration_response_time_s, 4),
              rfmt(c, sizeof c, s0.yaw_rate_peak_time_s, 4),
              rfmt(dd, sizeof dd, 100.0 * s0.yaw_rate_overshoot, 4));
    rdoc_figure(d, "step", &p, "Yaw rate and lateral acceleration (dashed) after the step, each "
                               "over its steady-state value.");
}

void kcs_report__dynamics(rep *r, const kcs_vehicle *v, const kcs_budget *b)
{
    dyn_ctx *x = calloc(1, sizeof *x);
    if (!x) {
        r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
        return;
    }
    x->nd = 1 + r->n_over;
    x->vcrit = (double)INFINITY;
    for (size_t j = 0; j < x->nd; j++) {
        kcs_error e = {0};
        x->ok[j] = j == 0 || kcs_budget_compute(&x->b[j], r->over[j - 1], 0.0, &e) == KCS_OK;
        if (j == 0)
            x->b[0] = *b;
        if (!x->ok[j])
            continue;
        kcs_budget_bicycle(&x->bike[j], rep_design(r, v, j), &x->b[j]);
        if (isfinite(x->b[j].critical_speed_mps))
            x->vcrit = fmin(x->vcrit, x->b[j].critical_speed_mps);
    }
    x->vmax = 200.0 / KMH;
    if (x->vcrit < 0.9 * x->vmax)
        x->vmax = 1.2 * x->vcrit;
    progress(r, "gains and eigenvalues");
    section_gains(r, x);
    section_modes(r, x);
    progress(r, "frequency and step response");
    section_bode(r, x);
    section_step(r, x);
    free(x);
}
