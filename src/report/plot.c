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

/* Runs of two-point polylines with the same attributes (PLplot draws dashes, ticks and
 * grid lines so) become one path, a third of the size. @p out may alias @p in: the
 * output never runs ahead of the input. Lines are elements, as compact() leaves them. */
static size_t merge_segments(char *out, const char *in)
{
    size_t k = 0;
    const char *key = NULL;
    size_t key_len = 0;
    for (const char *line = in; *line;) {
        const char *end = strchr(line, '\n');
        size_t len = end ? (size_t)(end - line) + 1 : strlen(line);
        const char *pts = NULL;
        if (strncmp(line, "<polyline ", 10) == 0 && (pts = strstr(line, " points=\"")) &&
            pts < line + len && strstr(line, "fill=\"none\"") < pts) {
            const char *a = pts + 9, *q = memchr(a, '"', len - (size_t)(a - line));
            const char *sp = q ? memchr(a, ' ', (size_t)(q - a)) : NULL;
            if (q && sp && !memchr(sp + 1, ' ', (size_t)(q - sp - 1)) && strncmp(q, "\"/>", 3) == 0) {
                size_t klen = (size_t)(pts - (line + 10));
                char seg[128];
                int n = snprintf(seg, sizeof seg, "M%.*sL%.*s", (int)(sp - a), a, (int)(q - sp - 1), sp + 1);
                if (n > 0 && (size_t)n < sizeof seg) {
                    if (key && klen == key_len && memcmp(key, line + 10, klen) == 0) {
                        k--; /* reopen the path: drop its closing '"' kept below */
                        memcpy(out + k, seg, (size_t)n);
                        k += (size_t)n;
                    } else {
                        if (key)
                            k += (size_t)sprintf(out + k, "/>\n");
                        /* "<path " + attributes + " d=\"" fits where "<polyline " was */
                        memmove(out + k, "<path ", 6);
                        memmove(out + k + 6, line + 10, klen);
                        key = out + k + 6, key_len = klen;
                        k += 6 + klen;
                        memcpy(out + k, " d=\"", 4);
                        k += 4;
                        memcpy(out + k, seg, (size_t)n);
                        k += (size_t)n;
                    }
                    out[k++] = '"';
                    line += len;
                    continue;
                }
            }
        }
        if (key) {
            k += (size_t)sprintf(out + k, "/>\n");
            key = NULL;
        }
        memmove(out + k, line, len);
        k += len;
        line += len;
    }
    if (key)
        k += (size_t)sprintf(out + k, "/>\n");
    out[k] = '\0';
    return k;
}

/* The UTF-8 bytes of code point @p cp in @p out (at most 4); 0 for none. */
static size_t utf8(char *out, unsigned long cp)
{
    if (cp < 0x80) {
        out[0] = (char)cp;
        return 1;
    }
    if (cp < 0x800) {
        out[0] = (char)(0xC0 | (cp >> 6)), out[1] = (char)(0x80 | (cp & 0x3F));
        return 2;
    }
    if (cp < 0x10000) {
        out[0] = (char)(0xE0 | (cp >> 12)), out[1] = (char)(0x80 | ((cp >> 6) & 0x3F));
        out[2] = (char)(0x80 | (cp & 0x3F));
        return 3;
    }
    if (cp < 0x110000) {
        out[0] = (char)(0xF0 | (cp >> 18)), out[1] = (char)(0x80 | ((cp >> 12) & 0x3F));
        out[2] = (char)(0x80 | ((cp >> 6) & 0x3F)), out[3] = (char)(0x80 | (cp & 0x3F));
        return 4;
    }
    return 0;
}

/* A "%f" number (six decimals) at @p p, as in PLplot's text positions: its length, or 0. */
static size_t fixed6(const char *p)
{
    size_t i = *p == '-';
    size_t d = 0;
    while (p[i] >= '0' && p[i] <= '9')
        i++, d++;
    if (!d || p[i] != '.')
        return 0;
    for (size_t j = 1; j <= 6; j++)
        if (p[i + j] < '0' || p[i + j] > '9')
            return 0;
    return p[i + 7] >= '0' && p[i + 7] <= '9' ? 0 : i + 7;
}

/* Whether the text element from @p p to @p end needs xml:space="preserve": its characters
 * (markup aside) begin or end with a space or hold two in a row, which SVG would squeeze. */
static int keeps_spaces(const char *p, const char *end)
{
    int in_tag = 0, any = 0;
    char prev = '\0';
    for (; p < end; p++) {
        if (*p == '<' || *p == '>') {
            in_tag = *p == '<';
            continue;
        }
        if (in_tag)
            continue;
        char c = *p;
        if (strncmp(p, "&#x20;", 6) == 0) /* PLplot writes every character so */
            c = ' ', p += 5;
        else if (strncmp(p, "&#x9;", 5) == 0 || strncmp(p, "&#xa;", 5) == 0)
            return 1;
        if (c == '\t' || c == '\n' || (c == ' ' && (!any || prev == ' ')))
            return 1;
        any = 1, prev = c;
    }
    return prev == ' ';
}

/* PLplot spells text out: every character as "&#x..;", positions to 1e-6 pt, default
 * attributes. Characters become UTF-8 (the markup ones stay escaped), positions keep 0.1
 * pt, defaults go: text is two thirds of a chart otherwise. In place: output <= input. */
static size_t compact_text(char *s)
{
    static const char *const drop[] = {" dominant-baseline=\"no-change\"", " x=\"0.000000\"",
                                       " x=\"-0.000000\"", " font-style=\"normal\"",
                                       " font-weight=\"normal\"", " font-family=\"sans-serif\""};
    size_t k = 0;
    const char *p = s;
    while (*p) {
        if (strncmp(p, "<text ", 6) != 0) {
            s[k++] = *p++;
            continue;
        }
        const char *end = strstr(p, "</text>");
        if (!end) {
            while (*p)
                s[k++] = *p++;
            break;
        }
        int in_tag = 0, spaces = keeps_spaces(p, end);
        while (p < end) {
            size_t n = 0;
            int hit = 0;
            for (size_t i = 0; i < sizeof drop / sizeof *drop && !hit; i++)
                if (strncmp(p, drop[i], (n = strlen(drop[i]))) == 0)
                    p += n, hit = 1;
            if (!hit && !spaces && strncmp(p, " xml:space=\"preserve\"", 21) == 0)
                p += 21, hit = 1;
            if (hit)
                continue;
            if (*p == '<')
                in_tag = 1;
            else if (*p == '>')
                in_tag = 0;
            if (in_tag && (p[-1] == ' ' || p[-1] == '(' || p[-1] == '"') && (n = fixed6(p))) {
                char num[64];
                snprintf(num, sizeof num, "%.1f", strtod(p, NULL));
                size_t m = strlen(num);
                while (num[m - 1] == '0')
                    m--;
                if (num[m - 1] == '.')
                    m--;
                num[m] = '\0';
                if (strcmp(num, "-0") == 0)
                    strcpy(num, "0"), m = 1;
                memcpy(s + k, num, m);
                k += m, p += n;
                continue;
            }
            if (!in_tag && strncmp(p, "&#x", 3) == 0) {
                char *q;
                unsigned long cp = strtoul(p + 3, &q, 16);
                if (*q == ';' && q > p + 3 && cp != '<' && cp != '>' && cp != '&' && cp >= 0x20) {
                    size_t m = utf8(s + k, cp);
                    if (m) {
                        k += m, p = q + 1;
                        continue;
                    }
                }
            }
            s[k++] = *p++;
        }
    }
    s[k] = '\0';
    return k;
}

/* Path and polyline coordinates to 0.1 pt (PLplot writes 0.01 pt; 0.1 pt is a seventh of
 * a pixel on a 900 pt chart shown 1200 px wide). In place: output <= input. */
static size_t round_coordinates(char *s)
{
    size_t k = 0;
    const char *p = s;
    while (*p) {
        int attr = strncmp(p, " d=\"", 4) == 0 ? 4 : strncmp(p, " points=\"", 9) == 0 ? 9 : 0;
        if (!attr) {
            s[k++] = *p++;
            continue;
        }
        memmove(s + k, p, (size_t)attr);
        k += (size_t)attr, p += attr;
        while (*p && *p != '"') {
            char *q = (char *)p;
            double v = (*p == '-' || (*p >= '0' && *p <= '9')) ? strtod(p, &q) : 0.0;
            if (q == p) { /* not a number: copied as it is */
                s[k++] = *p++;
                continue;
            }
            char num[64];
            int m = snprintf(num, sizeof num, "%.1f", v);
            if (m > 2 && num[m - 1] == '0' && num[m - 2] == '.')
                m -= 2;
            num[m] = '\0';
            if (strcmp(num, "-0") == 0)
                strcpy(num, "0"), m = 1;
            if ((size_t)m <= (size_t)(q - p)) {
                memcpy(s + k, num, (size_t)m);
                k += (size_t)m;
            } else { /* never longer than what it replaces */
                memmove(s + k, p, (size_t)(q - p));
                k += (size_t)(q - p);
            }
            p = q;
        }
    }
    s[k] = '\0';
    return k;
}

/* Consecutive texts each in its own group with the same clip path ("</g>" then the same
 * "<g clip-path=...>" again) share one group. Lines are elements; in place. */
static size_t merge_clip_groups(char *s)
{
    size_t k = 0;
    const char *open = NULL; /* the clip group line the output is inside of, if any */
    size_t open_len = 0;
    for (const char *line = s; *line;) {
        const char *end = strchr(line, '\n');
        size_t len = end ? (size_t)(end - line) + 1 : strlen(line);
        if (open && strncmp(line, "</g>\n", 5) == 0 && strncmp(line + 5, open, open_len) == 0) {
            line += 5 + open_len; /* the group closes and reopens: keep it open */
            continue;
        }
        int is_clip = strncmp(line, "<g clip-path=", 13) == 0 && line[len - 2] == '>';
        int is_text = strncmp(line, "<text ", 6) == 0; /* before memmove overwrites it */
        memmove(s + k, line, len);
        if (is_clip)
            open = s + k, open_len = len;
        else if (!is_text)
            open = NULL;
        k += len;
        line += len;
    }
    s[k] = '\0';
    return k;
}

/* The lines drawn at DASH_WIDTH become 2 pt dashed lines (a new buffer: it grows). */
static char *dash_lines(const char *in, size_t len, size_t *out_len)
{
    static const char from[] = "stroke-width=\"2.000100e+00\"";
    static const char to[] = "stroke-width=\"2\" stroke-dasharray=\"6 4\"";
    size_t n = 0;
    for (const char *p = in; (p = strstr(p, from)); p += sizeof from - 1)
        n++;
    char *out = malloc(len + n * (sizeof to - sizeof from) + 1);
    if (!out)
        return NULL;
    size_t k = 0;
    for (const char *p = in; *p;) {
        if (strncmp(p, from, sizeof from - 1) == 0) {
            memcpy(out + k, to, sizeof to - 1);
            k += sizeof to - 1, p += sizeof from - 1;
        } else {
            out[k++] = *p++;
        }
    }
    out[k] = '\0';
    *out_len = k;
    return out;
}

/* What each text repeats goes: black fill and start anchor (SVG's defaults), the chart's
 * 15 pt font size (set once on the root), the tspan that wraps all of a text. Lines are
 * elements; in place: output <= input. */
static size_t compact_text_attrs(char *s)
{
    static const char *const drop[] = {" fill=\"#000000\"", " font-size=\"15\"",
                                       " text-anchor=\"start\""};
    size_t k = 0;
    for (const char *line = s; *line;) {
        const char *end = strchr(line, '\n');
        size_t len = end ? (size_t)(end - line) + 1 : strlen(line);
        const char *open_end = memchr(line, '>', len);
        static const char close[] = "</tspan></text>\n";
        if (strncmp(line, "<text ", 6) != 0 || !open_end) {
            memmove(s + k, line, len);
            k += len, line += len;
            continue;
        }
        for (const char *p = line; p < open_end;) { /* the open tag less its defaults */
            size_t n = 0;
            for (size_t i = 0; i < sizeof drop / sizeof *drop && !n; i++)
                if (strncmp(p, drop[i], strlen(drop[i])) == 0)
                    n = strlen(drop[i]);
            if (n)
                p += n;
            else
                s[k++] = *p++;
        }
        const char *body = open_end + 1, *stop = line + len;
        size_t cl = sizeof close - 1;
        if (strncmp(body, "<tspan>", 7) == 0 && len >= cl && strncmp(stop - cl, close, cl) == 0) {
            s[k++] = '>';
            memmove(s + k, body + 7, (size_t)(stop - cl - body - 7));
            k += (size_t)(stop - cl - body - 7);
            memcpy(s + k, "</text>\n", 8);
            k += 8;
        } else {
            memmove(s + k, open_end, (size_t)(stop - open_end));
            k += (size_t)(stop - open_end);
        }
        line = stop;
    }
    s[k] = '\0';
    return k;
}

/* PLplot's SVG is verbose (one attribute a line, opacities of 1 spelt out): squeeze it
 * to about half, which matters for reports kept in the repository. */
static int compact(const char *path, kcs_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return kcs_error_set(err, KCS_EIO, NOLOC, "cannot read back %s", path);
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    rewind(f);
    char *in = size > 0 ? malloc((size_t)size + 1) : NULL;
    if (!in || fread(in, 1, (size_t)size, f) != (size_t)size) {
        fclose(f);
        free(in);
        return kcs_error_set(err, KCS_EIO, NOLOC, "cannot read back %s", path);
    }
    fclose(f);
    in[size] = '\0';
    static const char *const drop[] = {"stroke-opacity=\"1.000000\"", "fill-opacity=\"1.000000\""};
    static const char *const from[] = {"stroke-width=\"1.000000e+00\"", "stroke-width=\"2.000000e+00\""};
    static const char *const to[] = {"stroke-width=\"1\"", "stroke-width=\"2\""};
    size_t k = 0;
    for (const char *p = in; *p;) {
        if (*p == '\n') { /* a newline and its indentation: one space, or none before '>' */
            while (*p == '\n' || *p == ' ')
                p++;
            if (*p != '>' && *p != '/' && k > 0 && in[k - 1] != '>' && in[k - 1] != ' ')
                in[k++] = ' ';
            else if (k > 0 && in[k - 1] == '>')
                in[k++] = '\n';
            continue;
        }
        int hit = 0;
        for (size_t i = 0; i < 2 && !hit; i++) {
            size_t n = strlen(drop[i]);
            if (strncmp(p, drop[i], n) == 0) {
                p += n, hit = 1;
                while (*p == ' ')
                    p++;
            }
        }
        for (size_t i = 0; i < 2 && !hit; i++) {
            size_t n = strlen(from[i]);
            if (strncmp(p, from[i], n) == 0) {
                memcpy(in + k, to[i], strlen(to[i]));
                k += strlen(to[i]), p += n, hit = 1;
            }
        }
        if (!hit)
            in[k++] = *p++;
    }
    in[k] = '\0';
    /* the font family, dropped from each text, is set once on the root element */
    k = compact_text(in);
    k = merge_clip_groups(in);
    k = compact_text_attrs(in);
    char *root = strstr(in, "<svg ");
    static const char font[] = "font-family=\"sans-serif\" font-size=\"15\" ";
    if (root && k + sizeof font < (size_t)size) {
        memmove(root + 5 + strlen(font), root + 5, k - (size_t)(root + 5 - in) + 1);
        memcpy(root + 5, font, strlen(font));
    }
    k = merge_segments(in, in);
    k = round_coordinates(in);
    char *out = dash_lines(in, k, &k);
    free(in);
    if (!out)
        return kcs_error_set(err, KCS_ENOMEM, NOLOC, "out of memory");
    in = out;
    f = fopen(path, "wb");
    int ok = f && fwrite(in, 1, k, f) == k;
    if (f)
        ok &= fclose(f) == 0;
    free(in);
    return ok ? KCS_OK : kcs_error_set(err, KCS_EIO, NOLOC, "cannot write %s", path);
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
    for (size_t k = 0; k < n_used; k++)
        if (b->x0 < used[k].x1 && used[k].x0 < b->x1 && b->y0 < used[k].y1 && used[k].y0 < b->y1)
            return 0;
    for (size_t k = 0; k < p->n_vlines; k++) { /* nor across a marker line */
        double x = axis_x(p, p->vline[k].x);
        if (x > b->x0 - 0.5 * mx && x < b->x1 + 0.5 * mx)
            return 0;
    }
    for (size_t s = 0; s < p->n_series && s < KCS_PLOT_MAX_SERIES; s++) {
        const kcs_plot_series *sr = &p->series[s];
        int lines = sr->style != KCS_PLOT_POINTS, points = sr->style >= KCS_PLOT_POINTS;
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

/* A dashed series is drawn solid at this width, which compact() turns into a 2 pt line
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
        plwidth(style == KCS_PLOT_DASHED ? DASH_WIDTH : 2.0); /* compact() dashes it */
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
    return compact(path, err);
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
    return compact(path, err);
}
