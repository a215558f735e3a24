/* SPDX-License-Identifier: MIT */
/*
 * kcsteer report: the K&C values a design took from rig files — a table of their sources
 * and, per value, the measured curves of the left and right wheels with their fitted lines
 * over the window (docs/kc-data.md).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/design.h>
#include <kcsteer/kcdata.h>

#include "report_priv.h"

/* Display units of a test's input: SI per unit, and its name. */
static double input_unit(kcs_kc_test t, const char **name)
{
    switch (t) {
    case KCS_KC_BUMP: *name = "mm"; return 1e-3;
    case KCS_KC_ROLL: *name = "deg"; return 1.0 / KCS_DEG_PER_RAD;
    case KCS_KC_LATERAL_PARALLEL:
    case KCS_KC_LATERAL_OPPOSED: *name = "kN"; return 1e3;
    default: *name = "N*m"; return 1.0;
    }
}

static void kc_table(rdoc *d, const kcs_design *design)
{
    static const char *const hdr[] = {"key", "value", "file", "test", "channel", "window",
                                      "residual (RMS)", "hysteresis"};
    rdoc_table_begin(d, 8, hdr);
    for (size_t i = 0; i < kcs_design_kc_source_count(design); i++) {
        const kcs_kc_source *s = kcs_design_kc_source(design, i);
        const char *u, *iu;
        double per = input_unit(s->test_kind, &iu);
        kcs_kc_quantity q = strstr(s->key, "steer") ? KCS_KC_TOE : KCS_KC_CAMBER;
        char val[64], win[48], res[48], hy[48], b[32];
        double v = kcs_kc_display(s->value, s->test_kind, q, &u);
        snprintf(val, sizeof val, "%s %s", rfmt(b, sizeof b, v, 4), u);
        snprintf(win, sizeof win, "+-%g %s", s->window / per, iu);
        snprintf(res, sizeof res, "%s deg", rfmt(b, sizeof b, s->residual * KCS_DEG_PER_RAD, 3));
        if (isnan(s->hysteresis))
            snprintf(hy, sizeof hy, "one stroke");
        else
            snprintf(hy, sizeof hy, "%s deg", rfmt(b, sizeof b, s->hysteresis * KCS_DEG_PER_RAD, 3));
        const char *row[] = {s->key, val, s->path, s->test, s->channel, win, res, hy};
        rdoc_table_row(d, row);
    }
    rdoc_table_end(d);
}

/* One chart: both wheels' samples (deg against the input) and their fitted lines. */
/* The chart draws at most this many samples per wheel (every k-th; the fit used them all),
 * which keeps a report of rig files small. */
#define KC_CHART_POINTS 60

/* Keep every k-th of the @p n points (and the last); returns the count kept and k. */
static size_t thin(double *x, double *y, size_t n, size_t *stride)
{
    size_t k = (n + KC_CHART_POINTS - 1) / KC_CHART_POINTS, m = 0;
    if (k < 2) {
        *stride = 1;
        return n;
    }
    for (size_t i = 0; i < n; i += k, m++)
        x[m] = x[i], y[m] = y[i];
    if ((n - 1) % k)
        x[m] = x[n - 1], y[m] = y[n - 1], m++;
    *stride = k;
    return m;
}

static void kc_figure(rdoc *d, const kcs_kc_source *s)
{
    kcs_kcdata *data;
    kcs_error e;
    if (kcs_kcdata_load_file(&data, s->path, &e) != KCS_OK) {
        rdoc_para(d, "%s: the rig file %s could not be read again for its chart (%s).", s->key,
                  s->path, e.message);
        return;
    }
    size_t t = kcs_kcdata_find_test(data, s->test);
    const char *iu;
    double per = input_unit(s->test_kind, &iu);
    kcs_plot p = {.zero_y = 0};
    double *buf[2][2] = {{NULL, NULL}, {NULL, NULL}};
    double fx[2][2], fy[2][2];
    static const char *const side[] = {"left", "right"};
    char labels[2][2][80];
    size_t stride = 1, total = 0;
    for (int w = 0; w < 2 && t != (size_t)-1; w++) {
        if (!s->chan[w][0])
            continue;
        size_t n = kcs_kcdata_samples(data, t, s->chan[w], NULL, NULL, NULL, 0);
        buf[w][0] = malloc((n ? n : 1) * sizeof(double));
        buf[w][1] = malloc((n ? n : 1) * sizeof(double));
        if (!buf[w][0] || !buf[w][1])
            continue;
        kcs_kcdata_samples(data, t, s->chan[w], buf[w][0], buf[w][1], NULL, n);
        for (size_t i = 0; i < n; i++) {
            buf[w][0][i] /= per;
            buf[w][1][i] *= KCS_DEG_PER_RAD;
        }
        total = n;
        n = thin(buf[w][0], buf[w][1], n, &stride);
        snprintf(labels[w][0], sizeof labels[w][0], "%s, measured", s->chan[w]);
        p.series[p.n_series++] = (kcs_plot_series){labels[w][0], buf[w][0], buf[w][1], n,
                                                   KCS_PLOT_LINE};
        for (int k = 0; k < 2; k++) {
            double x = (k ? 1.0 : -1.0) * s->window;
            fx[w][k] = x / per;
            fy[w][k] = (s->rig_intercept[w] + s->rig_slope[w] * x) * KCS_DEG_PER_RAD;
        }
        snprintf(labels[w][1], sizeof labels[w][1], "%s, fit over the window", side[w]);
        p.series[p.n_series++] = (kcs_plot_series){labels[w][1], fx[w], fy[w], 2, KCS_PLOT_DASHED};
    }
    char title[200], xl[64], yl[64], id[96], cap[900];
    snprintf(title, sizeof title, "%s: %s test, %s", s->key, s->test, s->channel);
    snprintf(xl, sizeof xl, "%s (%s)", kcs_kc_test_input(s->test_kind), iu);
    snprintf(yl, sizeof yl, "%s, rig convention (deg)", strstr(s->key, "steer") ? "toe-in" : "camber top-out");
    snprintf(id, sizeof id, "kc-%s", s->key);
    for (char *c = id; *c; c++)
        if (*c == '.')
            *c = '-';
    p.title = title;
    p.xlabel = xl;
    p.ylabel = yl;
    p.n_vlines = 2;
    p.vline[0] = (kcs_plot_vline){-s->window / per, "window"};
    p.vline[1] = (kcs_plot_vline){s->window / per, "window"};
    snprintf(cap, sizeof cap, "%s from %s: both wheels as measured (rig convention: toe-in, "
                              "camber top-out to the body) and the least-squares lines over the "
                              "window, up and down strokes averaged.", s->key, s->path);
    if (stride > 1) {
        size_t used = strlen(cap);
        snprintf(cap + used, sizeof cap - used, " Every %zu-th of the %zu samples per wheel is "
                 "drawn; the fit used them all.", stride, total);
    }
    if (p.n_series)
        rdoc_figure(d, id, &p, cap);
    for (int w = 0; w < 2; w++) {
        free(buf[w][0]);
        free(buf[w][1]);
    }
    kcs_kcdata_free(data);
}

void kcs_report__kc(rdoc *d, const kcs_design *design)
{
    size_t n = kcs_design_kc_source_count(design);
    if (n == 0 || rdoc_stopped(d))
        return;
    rdoc_heading(d, 2, "kc-data", "K&C from rig data");
    rdoc_para(d, "These K&C values were not typed: the design takes them from rig files "
                 "(`{from: ...}`, docs/kc-data.md). Each is a least-squares line over the window "
                 "around the design position, the up and down strokes fitted apart and averaged, "
                 "converted from the rig's convention (toe-in, camber top-out) to kcsteer's "
                 "(steer out of the turn, camber to the ground leaning out) and averaged over the "
                 "wheels used; the residual is the RMS scatter about the lines, the hysteresis "
                 "the gap between the strokes at the design position.");
    kc_table(d, design);
    for (size_t i = 0; i < n && !rdoc_stopped(d); i++)
        kc_figure(d, kcs_design_kc_source(design, i));
}
