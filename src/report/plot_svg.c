/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the report charts' SVG made compact after PLplot writes it: text segments merged,
 * coordinates rounded, clip groups merged, dashes as one line with a dash array, repeated
 * text attributes dropped (docs/report.md). Output looks the same; files are smaller.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../base/base.h"
#include "plot_priv.h"

/* Runs of two-point polylines with the same attributes (PLplot draws dashes, ticks and
 * grid lines so) become one path, a third of the size. @p out may alias @p in: the
 * output never runs ahead of the input. Lines are elements, as kcs_plot__compact_svg() leaves them. */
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
/* @p t tenths of a point as the shortest decimal ("-12.5", "40"). */
static int tenths_text(char *out, long t)
{
    long a = t < 0 ? -t : t;
    if (a % 10)
        return sprintf(out, "%s%ld.%ld", t < 0 ? "-" : "", a / 10, a % 10);
    return sprintf(out, "%ld", t / 10);
}

/* One step of a path from (px, py) to (x, y), tenths: "h..", "v..", "l..", or the absolute
 * "L.." where that is shorter. */
static int path_step(char *out, long px, long py, long x, long y)
{
    char a[64], b[64], rel[130], abs_[130];
    int n;
    if (y == py) {
        tenths_text(a, x - px);
        n = sprintf(rel, "h%s", a);
    } else if (x == px) {
        tenths_text(a, y - py);
        n = sprintf(rel, "v%s", a);
    } else {
        tenths_text(a, x - px);
        tenths_text(b, y - py);
        n = sprintf(rel, "l%s%s%s", a, b[0] == '-' ? "" : ",", b);
    }
    tenths_text(a, x);
    tenths_text(b, y);
    int m = sprintf(abs_, "L%s,%s", a, b);
    memcpy(out, m < n ? abs_ : rel, (size_t)(m < n ? m : n));
    return m < n ? m : n;
}

/* Parse "x,y" at @p p into tenths; the end, or NULL when it is not a coordinate pair. */
static const char *pair_tenths(const char *p, long *x, long *y)
{
    char *q;
    double vx = strtod(p, &q);
    if (q == p || *q != ',')
        return NULL;
    const char *r = q + 1;
    double vy = strtod(r, &q);
    if (q == r)
        return NULL;
    *x = lround(vx * 10.0), *y = lround(vy * 10.0);
    return q;
}

/* Paths and unfilled polylines in relative form: after the first point each step is h, v
 * or l by its difference (or the absolute L where that is shorter), exact to the 0.1 pt
 * the coordinates were rounded to; a polyline becomes the path it draws. An element that
 * does not parse as plain M/L steps is copied as it is. @p out has room for @p in: the
 * result is never longer. */
static size_t relative_paths(char *out, const char *in)
{
    size_t k = 0;
    const char *p = in;
    while (*p) {
        const char *d = NULL, *attr = NULL, *gt = NULL;
        int poly = 0;
        if (*p == '<') {
            gt = strchr(p, '>');
            if (strncmp(p, "<path ", 6) == 0)
                d = strstr(p, " d=\""), attr = d ? d + 4 : NULL;
            else if (strncmp(p, "<polyline ", 10) == 0 && (d = strstr(p, " points=\"")))
                attr = d + 9, poly = 1;
            const char *fill = poly ? strstr(p, "fill=\"none\"") : NULL;
            if (!gt || !attr || attr > gt || (poly && (!fill || fill > gt)))
                attr = NULL;
        }
        if (!attr) {
            out[k++] = *p++;
            continue;
        }
        size_t k0 = k;
        if (poly) {
            memcpy(out + k, "<path ", 6);
            k += 6;
            memcpy(out + k, p + 10, (size_t)(d - (p + 10)));
            k += (size_t)(d - (p + 10));
            memcpy(out + k, " d=\"", 4);
            k += 4;
        } else {
            memcpy(out + k, p, (size_t)(attr - p));
            k += (size_t)(attr - p);
        }
        const char *q = attr;
        long px = 0, py = 0;
        int ok = 1, first = 1;
        while (ok && *q && *q != '"') {
            char cmd = poly ? (first ? 'M' : 'L') : *q;
            if (!poly) {
                ok = cmd == 'M' || cmd == 'L';
                q++;
            } else {
                while (*q == ' ')
                    q++;
                if (*q == '"') /* PLplot ends the list with a space */
                    break;
            }
            long x, y;
            const char *e = ok ? pair_tenths(q, &x, &y) : NULL;
            char buf[160];
            int n = 0;
            if (!e) {
                ok = 0;
            } else if (cmd == 'M') {
                char a[64], b[64];
                tenths_text(a, x), tenths_text(b, y);
                n = sprintf(buf, "M%s,%s", a, b);
            } else {
                n = path_step(buf, px, py, x, y);
            }
            if (ok && k + (size_t)n > (size_t)(e - in)) /* never longer than the input */
                ok = 0;
            if (ok) {
                memcpy(out + k, buf, (size_t)n);
                k += (size_t)n;
                px = x, py = y, first = 0;
                q = e;
            }
        }
        if (!ok || *q != '"') {
            k = k0;
            memcpy(out + k, p, (size_t)(gt + 1 - p));
            k += (size_t)(gt + 1 - p);
            p = gt + 1;
            continue;
        }
        p = q; /* the closing quote and the rest are copied as they are */
    }
    out[k] = '\0';
    return k;
}

int kcs_plot__compact_svg(const char *path, kcs_error *err)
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
    out = malloc(k + 1);
    if (!out) {
        free(in);
        return kcs_error_set(err, KCS_ENOMEM, NOLOC, "out of memory");
    }
    k = relative_paths(out, in);
    free(in);
    in = out;
    /* No DOCTYPE: SVG needs none, and it is a tenth of a small chart's file. */
    char *dt = strstr(in, "<!DOCTYPE svg");
    char *dt_end = dt ? strchr(dt, '>') : NULL;
    if (dt_end) {
        dt_end += dt_end[1] == '\n' ? 2 : 1;
        memmove(dt, dt_end, k - (size_t)(dt_end - in) + 1);
        k -= (size_t)(dt_end - dt);
    }
    f = fopen(path, "wb");
    int ok = f && fwrite(in, 1, k, f) == k;
    if (f)
        ok &= fclose(f) == 0;
    free(in);
    return ok ? KCS_OK : kcs_error_set(err, KCS_EIO, NOLOC, "cannot write %s", path);
}
