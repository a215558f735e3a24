/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: report charts through PLplot's SVG device (the only file that includes
 * <plplot.h>). Each chart is one plinit()/plend() cycle: PLplot's state is global.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <plplot/plplot.h>

#include "../base/base.h"
#include "plot_priv.h"

/* Page in SVG points: 900 x 500 reads well at a laptop's width. */
enum { PAGE_W = 900, PAGE_H = 500 };

/* Colour map 0: 0 background, 1 ink, 2 grid, 3.. the series (a colour-blind-safe set). */
static const PLINT pal_r[] = {255, 0, 221, 0, 213, 0, 230, 204, 86, 240, 120};
static const PLINT pal_g[] = {255, 0, 221, 114, 94, 158, 159, 121, 180, 228, 120};
static const PLINT pal_b[] = {255, 0, 221, 178, 0, 115, 0, 167, 233, 66, 120};
enum { COL_BG = 0, COL_INK = 1, COL_GRID = 2, COL_SERIES = 3, N_COLOURS = 11 };

static PLINT series_colour(size_t i)
{
    return (PLINT)(COL_SERIES + i % (N_COLOURS - COL_SERIES));
}

/* PLplot reads '#' as an escape; "##" prints one. */
static void plain_text(char *out, size_t size, const char *s)
{
    size_t k = 0;
    for (; s && *s && k + 2 < size; s++) {
        if (*s == '#')
            out[k++] = '#';
        out[k++] = *s;
    }
    out[k] = '\0';
}

static int begin(const char *path, kcs_error *err)
{
    FILE *probe = fopen(path, "w"); /* PLplot exits the process on an unwritable file */
    if (!probe)
        return kcs_error_set(err, KCS_EIO, NOLOC, "cannot write %s", path);
    fclose(probe);
    plsdev("svg");
    plsfnam(path);
    plspage(0.0, 0.0, PAGE_W, PAGE_H, 0, 0);
    plscmap0n(N_COLOURS);
    plscmap0(pal_r, pal_g, pal_b, N_COLOURS);
    plinit();
    pladv(0);
    plschr(0.0, 0.85);
    return KCS_OK;
}

static void title_and_labels(const char *title, const char *xlabel, const char *ylabel)
{
    char t[256], x[256], y[256];
    plain_text(t, sizeof t, title);
    plain_text(x, sizeof x, xlabel);
    plain_text(y, sizeof y, ylabel);
    plcol0(COL_INK);
    plmtex("t", 1.6, 0.5, 0.5, t);
    plmtex("b", 3.0, 0.5, 0.5, x);
    if (ylabel)
        plmtex("l", 4.6, 0.5, 0.5, y);
}

/* The range an axis shows: the data's, a twentieth wider each side. A degenerate one (all
 * values equal to 1e-4 of their size, which would label every tick alike: "24.54", "24.54")
 * is centred on the value, 10 % of it (or 1) each side, so the ticks are distinct. */
static void pad_range(double *lo, double *hi, int log)
{
    double mid = 0.5 * (*lo + *hi), size = fmax(fabs(*lo), fabs(*hi));
    if (!(*hi - *lo > 1e-4 * size) || !(*hi > *lo)) {
        double w = log ? 0.5 : (size > 0.0 ? 0.1 * size : 1.0);
        *lo = mid - w;
        *hi = mid + w;
        return;
    }
    if (!log) {
        double w = 0.05 * (*hi - *lo);
        *lo -= w;
        *hi += w;
    }
}

/* Text sizes at begin()'s character scale, in page points (measured on the SVG as a
 * browser draws it: sans-serif, about 6.6 pt a character on average). */
#define CHAR_W_PT 6.9
#define TEXT_H_PT 12.0

/* The viewport of a line chart: the legend to the right gets the width its longest label
 * needs (70 pt of sample line and offset before the text), the plot the rest. */
static double plot_right(const kcs_plot *p, int legend)
{
    if (!legend)
        return 0.96;
    size_t longest = 0;
    for (size_t s = 0; s < p->n_series && s < KCS_PLOT_MAX_SERIES; s++)
        if (p->series[s].label && strlen(p->series[s].label) > longest)
            longest = strlen(p->series[s].label);
    double w = (70.0 + CHAR_W_PT * (double)longest + 30.0) / PAGE_W; /* sample, text, air */
    return fmin(0.80, fmax(0.45, 1.0 - w));
}

typedef struct box { double x0, x1, y0, y1; } box;

/* Whether the segment (x0, y0)-(x1, y1) meets box @p b (Liang-Barsky clipping). */
static int segment_hits(double x0, double y0, double x1, double y1, const box *b)
{
    double t0 = 0.0, t1 = 1.0, dx = x1 - x0, dy = y1 - y0;
    const double pq[4][2] = {{-dx, x0 - b->x0}, {dx, b->x1 - x0}, {-dy, y0 - b->y0}, {dy, b->y1 - y0}};
    for (int i = 0; i < 4; i++) {
        double pp = pq[i][0], q = pq[i][1];
        if (pp == 0.0) {
            if (q < 0.0)
                return 0;
            continue;
        }
        double t = q / pp;
        if (pp < 0.0)
            t0 = fmax(t0, t);
        else
            t1 = fmin(t1, t);
        if (t0 > t1)
            return 0;
    }
    return 1;
}

static double axis_x(const kcs_plot *p, double x);

/* Whether box @p b is clear of every curve and marker of @p p by @p mx and @p my (axis
 * units: a marker's radius, a little air), of the marker lines and of @p n_used boxes. */
static int box_free(const kcs_plot *p, const box *b, double mx, double my, const box *used,
                    size_t n_used)
{
    for (size_t k = 0; k < n_used; k++) /* another label, with the same margin as a curve */
        if (b->x0 - mx < used[k].x1 && used[k].x0 < b->x1 + mx && b->y0 - my < used[k].y1 &&
            used[k].y0 < b->y1 + my)
            return 0;
    for (size_t k = 0; k < p->n_vlines; k++) { /* nor across a marker line */
        double x = axis_x(p, p->vline[k].x);
        if (x > b->x0 - 0.5 * mx && x < b->x1 + 0.5 * mx)
            return 0;
    }
    for (size_t s = 0; s < p->n_series && s < KCS_PLOT_MAX_SERIES; s++) {
        const kcs_plot_series *sr = &p->series[s];
        const int style = (int)sr->style & KCS_PLOT_STYLE_MASK; /* without the colour bits */
        int lines = style != KCS_PLOT_POINTS, points = style >= KCS_PLOT_POINTS;
        for (size_t i = 0; i < sr->n; i++) {
            double x = axis_x(p, sr->x[i]), y = sr->y[i];
            if (!isfinite(x) || !isfinite(y))
                continue;
            box grown = {b->x0 - mx, b->x1 + mx, b->y0 - my, b->y1 + my};
            if (points && x >= grown.x0 && x <= grown.x1 && y >= grown.y0 && y <= grown.y1)
                return 0;
            if (lines && i + 1 < sr->n) {
                double x1 = axis_x(p, sr->x[i + 1]), y1 = sr->y[i + 1];
                if (isfinite(x1) && isfinite(y1) && segment_hits(x, y, x1, y1, &grown))
                    return 0;
            }
        }
    }
    return 1;
}

/* Draw the marker lines and place each label beside its line where it crosses no curve
 * and no other label: from the top down, right of the line first, then left. */
static void draw_vlines(const kcs_plot *p, const double win[4], const double vp[4])
{
    const double wx = (win[1] - win[0]) / ((vp[1] - vp[0]) * PAGE_W); /* axis units per pt */
    const double wy = (win[3] - win[2]) / ((vp[3] - vp[2]) * PAGE_H);
    box used[KCS_PLOT_MAX_VLINES];
    size_t n_used = 0;
    for (size_t k = 0; k < p->n_vlines; k++) {
        double x = axis_x(p, p->vline[k].x);
        if (!isfinite(x) || x < win[0] || x > win[1])
            continue;
        char label[128];
        plain_text(label, sizeof label, p->vline[k].label);
        plcol0(COL_INK);
        pllsty(3);
        pljoin(x, win[2], x, win[3]);
        pllsty(1);
        double w = CHAR_W_PT * (double)strlen(p->vline[k].label) * wx, h = TEXT_H_PT * wy;
        double gap = 4.0 * wx, pad = 4.0 * wy;
        box pick = {x + gap, x + gap + w, win[3] - pad - h, win[3] - pad};
        int found = 0;
        for (double top = win[3] - pad; !found && top - h >= win[2] + pad; top -= 0.5 * h)
            for (int side = 0; side < 2 && !found; side++) {
                box b = side ? (box){x - gap - w, x - gap, top - h, top}
                             : (box){x + gap, x + gap + w, top - h, top};
                if (b.x0 < win[0] || b.x1 > win[1])
                    continue;
                if (box_free(p, &b, 5.0 * wx, 5.0 * wy, used, n_used))
                    pick = b, found = 1;
            }
        if (!found && pick.x1 > win[1]) /* no room right of a line near the edge */
            pick = (box){x - gap - w, x - gap, pick.y0, pick.y1};
        used[n_used++] = pick;
        plptex(pick.x0, 0.5 * (pick.y0 + pick.y1), 1.0, 0.0, 0.0, label);
    }
}

static double axis_x(const kcs_plot *p, double x)
{
    return p->log_x ? (x > 0.0 ? log10(x) : (double)NAN) : x;
}

/* Drawing tolerance in points: a curve point within it of the line through its kept
 * neighbours is dropped (Douglas-Peucker). A quarter point under a 2 pt line cannot be
 * seen; it keeps dense curves (Bode, step, sweeps) to what the chart can show, and the
 * data files keep every point. */
#define THIN_TOL_PT 0.25

/* A dashed series is drawn solid at this width, which kcs_plot__compact_svg() turns into a 2 pt line
 * with an SVG dash array: PLplot's own dashes are one path segment per dash. */
#define DASH_WIDTH 2.0001

/* Markers (about 5 pt across) closer than this to the last one drawn are not drawn. */
#define MARK_GAP_PT 3.0

/* Keep, in place and in order, the points of the run (xs, ys)[0..m) that Douglas-Peucker
 * needs at THIN_TOL_PT in page points; the ends are kept. @return the count kept. */
/* Page points per world unit of the current window, along x and y. */
static void page_scale(double *sx, double *sy)
{
    PLFLT vx0, vx1, vy0, vy1, wx0, wx1, wy0, wy1;
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    plgvpw(&wx0, &wx1, &wy0, &wy1);
    *sx = (vx1 - vx0) * PAGE_W / (wx1 - wx0);
    *sy = (vy1 - vy0) * PAGE_H / (wy1 - wy0);
}

static PLINT thin(PLFLT *xs, PLFLT *ys, PLINT m)
{
    double sx, sy;
    page_scale(&sx, &sy);
    if (m < 3 || !isfinite(sx) || !isfinite(sy))
        return m;
    unsigned char keep[512] = {0};
    PLINT stack[2 * 512], top = 0;
    keep[0] = keep[m - 1] = 1;
    stack[top++] = 0, stack[top++] = m - 1;
    while (top > 0) {
        PLINT b = stack[--top], a = stack[--top];
        double ax = xs[a] * sx, ay = ys[a] * sy, dx = xs[b] * sx - ax, dy = ys[b] * sy - ay;
        double len = hypot(dx, dy), worst = -1.0;
        PLINT at = -1;
        for (PLINT k = a + 1; k < b; k++) {
            double px = xs[k] * sx - ax, py = ys[k] * sy - ay;
            double dist = len > 0.0 ? fabs(px * dy - py * dx) / len : hypot(px, py);
            if (dist > worst)
                worst = dist, at = k;
        }
        if (at >= 0 && worst > THIN_TOL_PT) {
            keep[at] = 1;
            stack[top++] = a, stack[top++] = at;
            stack[top++] = at, stack[top++] = b;
        }
    }
    PLINT n = 0;
    for (PLINT k = 0; k < m; k++)
        if (keep[k])
            xs[n] = xs[k], ys[n] = ys[k], n++;
    return n;
}

int kcs_plot_lines_svg(const char *path, const kcs_plot *p, kcs_error *err)
{
    double xlo = HUGE_VAL, xhi = -HUGE_VAL, ylo = HUGE_VAL, yhi = -HUGE_VAL;
    for (size_t s = 0; s < p->n_series; s++)
        for (size_t i = 0; i < p->series[s].n; i++) {
            double x = axis_x(p, p->series[s].x[i]), y = p->series[s].y[i];
            if (!isfinite(x) || !isfinite(y))
                continue;
            xlo = fmin(xlo, x), xhi = fmax(xhi, x);
            ylo = fmin(ylo, y), yhi = fmax(yhi, y);
        }
    if (!(xlo <= xhi))
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "chart '%s' has no finite points", p->title);
    if (p->zero_y)
        ylo = fmin(ylo, 0.0), yhi = fmax(yhi, 0.0);
    if (p->clip_y && isfinite(p->y_top) && p->y_top > ylo)
        yhi = fmin(yhi, p->y_top); /* PLplot cuts what runs above at the frame */
    pad_range(&xlo, &xhi, p->log_x);
    pad_range(&ylo, &yhi, 0);
    if (p->equal_xy) {
        double lo = fmin(xlo, ylo), hi = fmax(xhi, yhi);
        xlo = ylo = lo, xhi = yhi = hi;
    }
    int rc = begin(path, err);
    if (rc)
        return rc;
    int legend = p->n_series > 1 || (p->n_series == 1 && p->series[0].label);
    const double vp[4] = {0.09, plot_right(p, legend), 0.14, 0.90};
    plvpor(vp[0], vp[1], vp[2], vp[3]);
    plwind(xlo, xhi, ylo, yhi);
    plcol0(COL_GRID);
    plbox(p->log_x ? "gl" : "g", 0.0, 0, "g", 0.0, 0);
    plcol0(COL_INK);
    plbox(p->log_x ? "bcnstl" : "bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    if (ylo < 0.0 && yhi > 0.0) {
        plcol0(COL_GRID);
        pljoin(xlo, 0.0, xhi, 0.0);
    }
    draw_vlines(p, (const double[4]){xlo, xhi, ylo, yhi}, vp);
    PLINT opt[KCS_PLOT_MAX_SERIES], cols[KCS_PLOT_MAX_SERIES], sty[KCS_PLOT_MAX_SERIES];
    PLINT tcol[KCS_PLOT_MAX_SERIES], symn[KCS_PLOT_MAX_SERIES];
    PLFLT lw[KCS_PLOT_MAX_SERIES], syms[KCS_PLOT_MAX_SERIES];
    char text_buf[KCS_PLOT_MAX_SERIES][128];
    const char *text[KCS_PLOT_MAX_SERIES], *symbol[KCS_PLOT_MAX_SERIES];
    for (size_t s = 0; s < p->n_series && s < KCS_PLOT_MAX_SERIES; s++) {
        const kcs_plot_series *sr = &p->series[s];
        int style = (int)sr->style & KCS_PLOT_STYLE_MASK, colour = (int)sr->style >> 4;
        PLINT col = series_colour(colour > 0 ? (size_t)(colour - 1) : s);
        int lines = style != KCS_PLOT_POINTS, points = style >= KCS_PLOT_POINTS;
        plcol0(col);
        plwidth(style == KCS_PLOT_DASHED ? DASH_WIDTH : 2.0); /* kcs_plot__compact_svg() dashes it */
        /* A non-finite value ends a run of the line. */
        size_t i = 0;
        while (lines && i < sr->n) {
            PLFLT xs[512], ys[512];
            PLINT m = 0;
            while (i < sr->n && m < 512) {
                double x = axis_x(p, sr->x[i]), y = sr->y[i];
                if (!isfinite(x) || !isfinite(y)) {
                    i++;
                    break;
                }
                xs[m] = x, ys[m] = y, m++, i++;
            }
            if (m > 1)
                plline(thin(xs, ys, m), xs, ys);
            if (m == 512 && i < sr->n)
                i--; /* overlap one point so the pieces join */
        }
        pllsty(1);
        plwidth(1.0);
        plssym(0.0, 1.5);
        if (points) {
            /* A marker over the last one drawn (closer than MARK_GAP_PT) cannot be told
             * apart from it: it is left out of the chart (not of the data). */
            double sx, sy, lx = (double)NAN, ly = (double)NAN;
            page_scale(&sx, &sy);
            for (size_t j = 0; j < sr->n; j++) {
                PLFLT x = axis_x(p, sr->x[j]), y = sr->y[j];
                if (!isfinite(x) || !isfinite(y) || hypot((x - lx) * sx, (y - ly) * sy) < MARK_GAP_PT)
                    continue;
                plpoin(1, &x, &y, 4);
                lx = x, ly = y;
            }
        }
        plain_text(text_buf[s], sizeof text_buf[s], sr->label ? sr->label : "");
        text[s] = text_buf[s];
        opt[s] = (lines ? PL_LEGEND_LINE : 0) | (points ? PL_LEGEND_SYMBOL : 0);
        cols[s] = tcol[s] = col;
        sty[s] = 1;
        lw[s] = style == KCS_PLOT_DASHED ? DASH_WIDTH : 2.0;
        syms[s] = 1.0;
        symn[s] = 1;
        symbol[s] = "#(850)";
    }
    if (legend) {
        PLFLT w, h;
        PLINT n = (PLINT)(p->n_series < KCS_PLOT_MAX_SERIES ? p->n_series : KCS_PLOT_MAX_SERIES);
        /* No frame: PLplot sizes it by its own (wider) text metrics, so a long label's
         * frame ran off the page; plot_right() leaves the room the text needs.
         * Long entries ("sedan-nonlinear: 120 km/h" and longer design names) are set
         * smaller, so that the legend stays on the page: about 24 characters fit at 0.8. */
        size_t longest = 0;
        for (PLINT s = 0; s < n; s++) {
            size_t chars = 0;
            for (const char *c = text[s]; *c; c++)
                chars += ((unsigned char)*c & 0xC0) != 0x80;
            longest = chars > longest ? chars : longest;
        }
        PLFLT scale = longest > 24 ? fmax(0.55, 0.8 * 24.0 / (double)longest) : 0.8;
        pllegend(&w, &h, PL_LEGEND_BACKGROUND,
                 PL_POSITION_RIGHT | PL_POSITION_OUTSIDE, 0.02, 0.0, 0.06,
                 COL_BG, COL_GRID, 1, 0, 0, n, opt, 0.8, scale, 2.0, 0.0, tcol, text, NULL, NULL,
                 NULL, NULL, cols, sty, lw, cols, syms, symn, symbol);
    }
    title_and_labels(p->title, p->xlabel, p->ylabel);
    plend();
    return kcs_plot__compact_svg(path, err);
}

int kcs_plot_bars_svg(const char *path, const kcs_bar_chart *c, kcs_error *err)
{
    double lo = 0.0, hi = 0.0;
    for (size_t g = 0; g < c->n_groups; g++)
        for (size_t i = 0; i < c->n_cats; i++) {
            double a = c->start[g] ? c->start[g][i] : 0.0, b = c->end[g][i];
            if (isfinite(a))
                lo = fmin(lo, a), hi = fmax(hi, a);
            if (isfinite(b))
                lo = fmin(lo, b), hi = fmax(hi, b);
        }
    if (c->n_cats == 0)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "chart '%s' has no bars", c->title);
    pad_range(&lo, &hi, 0);
    int rc = begin(path, err);
    if (rc)
        return rc;
    double n = (double)c->n_cats;
    int legend = c->n_groups > 1;
    plvpor(0.28, legend ? 0.72 : 0.96, 0.14, 0.90);
    plwind(lo, hi, 0.0, n);
    plcol0(COL_GRID);
    plbox("g", 0.0, 0, "", 0.0, 0);
    double band = 0.8 / (double)(c->n_groups ? c->n_groups : 1);
    for (size_t g = 0; g < c->n_groups; g++) {
        plcol0(series_colour(g));
        for (size_t i = 0; i < c->n_cats; i++) {
            double a = c->start[g] ? c->start[g][i] : 0.0, b = c->end[g][i];
            if (!isfinite(a) || !isfinite(b))
                continue;
            double top = n - (double)i - 0.1 - band * (double)g, bot = top - band;
            PLFLT xs[4] = {a, b, b, a}, ys[4] = {bot, bot, top, top};
            plfill(4, xs, ys);
        }
    }
    plcol0(COL_INK);
    plbox("bcnst", 0.0, 0, "bc", 0.0, 0);
    pljoin(0.0, 0.0, 0.0, n);
    for (size_t i = 0; i < c->n_cats; i++) {
        char label[128];
        plain_text(label, sizeof label, c->cats[i]);
        plmtex("lv", 0.8, (n - (double)i - 0.5) / n, 1.0, label);
    }
    if (legend) {
        PLFLT w, h;
        PLINT opt[KCS_PLOT_MAX_BAR_GROUPS], cols[KCS_PLOT_MAX_BAR_GROUPS],
            pat[KCS_PLOT_MAX_BAR_GROUPS];
        PLFLT scale[KCS_PLOT_MAX_BAR_GROUPS];
        char text_buf[KCS_PLOT_MAX_BAR_GROUPS][128];
        const char *text[KCS_PLOT_MAX_BAR_GROUPS];
        PLINT ng = (PLINT)c->n_groups;
        for (PLINT g = 0; g < ng; g++) {
            opt[g] = PL_LEGEND_COLOR_BOX;
            cols[g] = series_colour((size_t)g);
            pat[g] = 0;
            scale[g] = 0.8;
            plain_text(text_buf[g], sizeof text_buf[g], c->group_label[g]);
            text[g] = text_buf[g];
        }
        PLFLT lwid[KCS_PLOT_MAX_BAR_GROUPS] = {1.0, 1.0, 1.0};
        plcol0(COL_INK);
        pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
                 PL_POSITION_RIGHT | PL_POSITION_OUTSIDE, 0.02, 0.0, 0.05,
                 COL_BG, COL_GRID, 1, 0, 0, ng, opt, 0.8, 0.8, 2.0, 0.0, cols, text, cols, pat,
                 scale, lwid, NULL, NULL, NULL, NULL, NULL, NULL, NULL);
    }
    title_and_labels(c->title, c->xlabel, NULL);
    plend();
    return kcs_plot__compact_svg(path, err);
}
