/* SPDX-License-Identifier: MIT */
/* kcsteer: the gradients of a K&C rig file — least squares per stroke over a window around
 * the design position (docs/kc-data.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/kcdata.h>

#include "../base/base.h"
#include "kcdata_priv.h"

static const column *find_col(const kcs_kcdata *d, const char *channel)
{
    for (size_t k = 0; k < d->ncols; k++)
        if (strcmp(d->cols[k].channel, channel) == 0)
            return &d->cols[k];
    return NULL;
}

int kcs_kcdata_has_channel(const kcs_kcdata *d, const char *channel)
{
    return find_col(d, channel) != NULL;
}

/* Edit distance, for "did you mean". */
size_t kcs_kcdata__distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b), row_[80];
    if (la >= 79 || lb >= 79)
        return (size_t)-1;
    for (size_t j = 0; j <= lb; j++)
        row_[j] = j;
    for (size_t i = 1; i <= la; i++) {
        size_t prev = row_[0];
        row_[0] = i;
        for (size_t j = 1; j <= lb; j++) {
            size_t cur = row_[j];
            size_t best = prev + (a[i - 1] != b[j - 1]);
            if (row_[j] + 1 < best)
                best = row_[j] + 1;
            if (row_[j - 1] + 1 < best)
                best = row_[j - 1] + 1;
            row_[j] = best;
            prev = cur;
        }
    }
    return row_[lb];
}

static int missing_channel(const kcs_kcdata *d, size_t test, const char *what, const char *channel,
                           kcs_error *err)
{
    const column *best = NULL;
    size_t bd = (size_t)-1;
    for (size_t k = 0; k < d->ncols; k++) {
        size_t dd = kcs_kcdata__distance(channel, d->cols[k].channel);
        if (dd < bd) {
            bd = dd;
            best = &d->cols[k];
        }
    }
    char hint[128] = "";
    if (best && bd <= 3) {
        snprintf(hint, sizeof hint, " (did you mean '%s'?)", best->channel);
    } else {
        size_t n = (size_t)snprintf(hint, sizeof hint, " (channels:");
        for (size_t k = 0; k < d->ncols && n + strlen(d->cols[k].channel) + 8 < sizeof hint; k++)
            n += (size_t)snprintf(hint + n, sizeof hint - n, " %s", d->cols[k].channel);
        snprintf(hint + n, sizeof hint - n, ")");
    }
    return kcs_error_set(err, KCS_ESCHEMA, (kcs_srcloc){d->name, d->header_line, 1},
                         "test '%s' has no %s '%s'%s", d->test_label[test], what, channel, hint);
}

/* The character column of cell @p k (0-based, header order) in row @p r. */
static size_t cell_col(const kcs_kcdata *d, size_t r, const column *c)
{
    size_t k = (size_t)(c - d->cols);
    if (d->test_col >= 0 && (long)k >= d->test_col)
        k++;
    const char *p = d->buf + d->row_off[r];
    size_t col = 1;
    for (size_t i = 0; i < k && p[col - 1] && p[col - 1] != '\n'; col++)
        if (p[col - 1] == ',')
            i++;
    while (p[col - 1] == ' ' || p[col - 1] == '\t')
        col++;
    return col;
}

/* The input column of @p channel in this file: "front_body_roll" when the channel is
 * "front_..." and the file has it, else "body_roll". */
static const column *input_col(const kcs_kcdata *d, kcs_kc_test kind, const char *channel,
                               char *name, size_t size)
{
    const char *in = kcs_kc_test_input(kind);
    const char *prefixes[] = {"front_", "rear_"};
    for (size_t i = 0; i < 2; i++)
        if (strncmp(channel, prefixes[i], strlen(prefixes[i])) == 0) {
            snprintf(name, size, "%s%s", prefixes[i], in);
            const column *c = find_col(d, name);
            if (c)
                return c;
        }
    snprintf(name, size, "%s", in);
    return find_col(d, name);
}

typedef struct stroke_fit { size_t n; double sx, sy, sxx, sxy, ssr, slope, icpt; } stroke_fit;
typedef struct pt { double x, y; int dir; } pt;

static void fit_line(stroke_fit *f, const pt *p, size_t np, int dir)
{
    memset(f, 0, sizeof *f);
    for (size_t i = 0; i < np; i++)
        if (p[i].dir == dir) {
            f->n++;
            f->sx += p[i].x;
            f->sy += p[i].y;
        }
    if (f->n == 0)
        return;
    double mx = f->sx / (double)f->n, my = f->sy / (double)f->n;
    for (size_t i = 0; i < np; i++)
        if (p[i].dir == dir) {
            f->sxx += (p[i].x - mx) * (p[i].x - mx);
            f->sxy += (p[i].x - mx) * (p[i].y - my);
        }
    f->slope = f->sxx > 0.0 ? f->sxy / f->sxx : KC_NAN;
    f->icpt = my - f->slope * mx;
    for (size_t i = 0; i < np; i++)
        if (p[i].dir == dir) {
            double r = p[i].y - (f->icpt + f->slope * p[i].x);
            f->ssr += r * r;
        }
}

/* The test's rows in the window, with their stroke direction; checks empty cells and
 * turning points. Returns the point count or a negative status. */
static long window_points(const kcs_kcdata *d, size_t test, const column *xc, const column *yc,
                          double w, pt *p, kcs_error *err)
{
    long np = 0;
    int dir = 0;
    double prev = KC_NAN;
    size_t prev_r = 0;
    const double tol = 1e-9 * w;
    for (size_t r = 0; r < d->nrows; r++) {
        if (d->row_test[r] != test)
            continue;
        const column *cs[2] = {xc, yc};
        for (int k = 0; k < 2; k++)
            if (isnan(cs[k]->v[r]))
                return kcs_error_set(err, KCS_ESCHEMA,
                                     (kcs_srcloc){d->name, d->row_line[r], cell_col(d, r, cs[k])},
                                     "empty cell in column '%s' of test '%s' (every row of the "
                                     "test needs a value)", cs[k]->name, d->test_label[test]);
        double x = xc->v[r];
        if (!isnan(prev) && x != prev) {
            int nd = x > prev ? 1 : -1;
            if (dir != 0 && nd != dir && fabs(prev) < w - tol)
                return kcs_error_set(err, KCS_ERANGE,
                                     (kcs_srcloc){d->name, d->row_line[prev_r], cell_col(d, prev_r, xc)},
                                     "%s turns back at %g %s, inside the window (+-%g %s): each "
                                     "stroke must run through the window", xc->name,
                                     prev / xc->scale, xc->unit, w / xc->scale, xc->unit);
            if (dir == 0) /* the rows before the first move belong to its stroke */
                for (long i = 0; i < np; i++)
                    p[i].dir = nd;
            dir = nd;
        }
        if (fabs(x) <= w + tol)
            p[np++] = (pt){x, yc->v[r], dir};
        prev = x;
        prev_r = r;
    }
    return np;
}

int kcs_kcdata_fit(kcs_kc_fit *out, const kcs_kcdata *d, size_t test, const char *channel,
                   double window, kcs_error *err)
{
    memset(out, 0, sizeof *out);
    kcs_srcloc head = {d->name, d->header_line, 1};
    if (test >= d->ntests || !(window > 0.0))
        return kcs_error_set(err, KCS_EINVAL, head, "no such test or a window not > 0");
    const column *yc = find_col(d, channel);
    if (!yc)
        return missing_channel(d, test, "channel", channel, err);
    char in[80];
    const column *xc = input_col(d, d->test_kind[test], channel, in, sizeof in);
    if (!xc)
        return missing_channel(d, test, "input channel", in, err);
    snprintf(out->input, sizeof out->input, "%s", xc->name);
    snprintf(out->column, sizeof out->column, "%s", yc->name);
    out->at = (kcs_srcloc){d->name, d->header_line, yc->col};
    size_t rows = 0;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (size_t r = 0; r < d->nrows; r++)
        if (d->row_test[r] == test && !isnan(xc->v[r])) {
            rows++;
            lo = fmin(lo, xc->v[r]);
            hi = fmax(hi, xc->v[r]);
        }
    out->x_min = lo;
    out->x_max = hi;
    out->window = window;
    kcs_srcloc at_in = {d->name, d->header_line, xc->col};
    const double tol = 1e-9 * window;
    if (rows && (-window < lo - tol || window > hi + tol))
        return kcs_error_set(err, KCS_ERANGE, at_in,
                             "window +-%g %s is wider than the data: %s runs from %g to %g %s in "
                             "test '%s'", window / xc->scale, xc->unit, xc->name, lo / xc->scale,
                             hi / xc->scale, xc->unit, d->test_label[test]);
    pt *p = malloc((rows ? rows : 1) * sizeof *p);
    if (!p)
        return kcs_error_set(err, KCS_ENOMEM, head, "out of memory");
    long np = window_points(d, test, xc, yc, window, p, err);
    if (np < 0) {
        free(p);
        return (int)np;
    }
    stroke_fit up, dn;
    fit_line(&up, p, (size_t)np, 1);
    fit_line(&dn, p, (size_t)np, -1);
    stroke_fit one;
    fit_line(&one, p, (size_t)np, 0); /* a file whose input never moves */
    free(p);
    if ((up.n > 0 && up.n < 3) || (dn.n > 0 && dn.n < 3) || up.n + dn.n < 3 || one.n ||
        (up.n && !(up.sxx > 0.0)) || (dn.n && !(dn.sxx > 0.0)))
        return kcs_error_set(err, KCS_ERANGE, at_in,
                             "too few points in the window: %zu up and %zu down of %s within +-%g "
                             "%s in test '%s' (at least 3 per stroke)", up.n, dn.n, xc->name,
                             window / xc->scale, xc->unit, d->test_label[test]);
    out->slope_up = up.n ? up.slope : KC_NAN;
    out->slope_down = dn.n ? dn.slope : KC_NAN;
    out->points = up.n + dn.n;
    if (up.n && dn.n) {
        out->slope = 0.5 * (up.slope + dn.slope);
        out->intercept = 0.5 * (up.icpt + dn.icpt);
        out->hysteresis = fabs(up.icpt - dn.icpt);
    } else {
        const stroke_fit *f = up.n ? &up : &dn;
        out->slope = f->slope;
        out->intercept = f->icpt;
        out->hysteresis = KC_NAN;
    }
    out->residual = sqrt((up.ssr + dn.ssr) / (double)out->points);
    return KCS_OK;
}

size_t kcs_kcdata_samples(const kcs_kcdata *d, size_t test, const char *channel, double *x,
                          double *y, int *stroke, size_t cap)
{
    const column *yc = find_col(d, channel);
    char in[80];
    const column *xc = yc && test < d->ntests
                           ? input_col(d, d->test_kind[test], channel, in, sizeof in) : NULL;
    if (!xc)
        return 0;
    size_t n = 0;
    double prev = KC_NAN;
    int dir = 0;
    for (size_t r = 0; r < d->nrows; r++) {
        if (d->row_test[r] != test || isnan(xc->v[r]) || isnan(yc->v[r]))
            continue;
        if (!isnan(prev) && xc->v[r] != prev)
            dir = xc->v[r] > prev ? 1 : -1;
        prev = xc->v[r];
        if (n < cap) {
            x[n] = xc->v[r];
            y[n] = yc->v[r];
            if (stroke)
                stroke[n] = dir;
        }
        n++;
    }
    return n;
}
