/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: K&C values of a design taken from rig files, `{from: FILE, test: NAME, channel:
 * NAME, window: QUANTITY}` (docs/kc-data.md): the file is read and fitted while the design
 * loads, and the value keeps its source for the outputs.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/units.h>

#include "design_priv.h"
#include "../base/base.h"

/* Findings about a rig file outlive the loader (and the design, when it is refused): their
 * file names are kept for the process. Only failures add names, a handful per run. */
static const char *keep_name(const char *path)
{
    static char *names[32];
    static size_t n;
    for (size_t i = 0; i < n; i++)
        if (strcmp(names[i], path) == 0)
            return names[i];
    if (n == sizeof names / sizeof names[0])
        return "(K&C data file)";
    size_t len = strlen(path);
    char *c = malloc(len + 1);
    if (!c)
        return "(K&C data file)";
    memcpy(c, path, len + 1);
    names[n++] = c;
    return c;
}

/* "designs/../data/x.csv" -> "data/x.csv": the path as a user would write it from here. A
 * ".." after a symbolic link may differ from the lexical result, so the file is opened by
 * the joined path and only shown normalised. */
static void normalise(char *p)
{
    char *seg[64];
    size_t n = 0, lead = 0; /* leading ".." kept */
    int abs = p[0] == '/';
    char tmp[512];
    snprintf(tmp, sizeof tmp, "%s", p);
    char *save = NULL;
    for (char *t = strtok_r(tmp, "/", &save); t && n < 64; t = strtok_r(NULL, "/", &save)) {
        if (strcmp(t, ".") == 0)
            continue;
        if (strcmp(t, "..") == 0 && n > lead)
            n--;
        else if (strcmp(t, "..") == 0 && abs)
            continue;
        else {
            seg[n++] = t;
            if (strcmp(t, "..") == 0)
                lead = n;
        }
    }
    size_t len = 0;
    char out[512];
    out[0] = '\0';
    if (abs)
        out[len++] = '/', out[len] = '\0';
    for (size_t i = 0; i < n && len < sizeof out; i++)
        len += (size_t)snprintf(out + len, sizeof out - len, "%s%s", i ? "/" : "", seg[i]);
    snprintf(p, 512, "%s", n || abs ? out : ".");
}

static const char *leaf_of(const char *path)
{
    const char *dot = strrchr(path, '.');
    return dot ? dot + 1 : path;
}

/* The tests a key may come from, and its wheel quantity. */
static int key_tests(const char *leaf, kcs_kc_test t[2], const char **quantity)
{
    *quantity = strstr(leaf, "steer") ? "toe" : "camber";
    if (strncmp(leaf, "roll_", 5) == 0) {
        t[0] = t[1] = KCS_KC_ROLL;
    } else if (strncmp(leaf, "lateral_force_", 14) == 0) {
        t[0] = KCS_KC_LATERAL_PARALLEL;
        t[1] = KCS_KC_LATERAL_OPPOSED;
    } else if (strncmp(leaf, "aligning_torque_", 16) == 0) {
        t[0] = KCS_KC_ALIGNING_PARALLEL;
        t[1] = KCS_KC_ALIGNING_OPPOSED;
    } else {
        return 0;
    }
    return 1;
}

/* A finding of the rig file: located there, with a note at the design's value. */
static int data_finding(kcs_diag_list *diags, kcs_error *e, const char *key, kcs_srcloc at)
{
    e->where.file = keep_name(e->where.file ? e->where.file : "");
    if (!e->note[0])
        kcs_error_note(e, at, "read for %s here", key);
    return kcs_diag_push(diags, e);
}

static int find_test(const kcs_kcdata *data, const kcs_kc_ref *ref, const char *key,
                     const char *file, const kcs_kc_test want[2], size_t *test,
                     kcs_diag_list *diags)
{
    char list[160] = "";
    for (size_t t = 0; t < kcs_kcdata_test_count(data); t++) {
        size_t n = strlen(list);
        snprintf(list + n, sizeof list - n, "%s%s", n ? ", " : "", kcs_kcdata_test_label(data, t));
    }
    if (ref->test) {
        *test = kcs_kcdata_find_test(data, ref->test);
        if (*test == (size_t)-1)
            return kcs_diag_add(diags, KCS_ESCHEMA, ref->test_at, "%s: %s has no test '%s' (it has: %s)",
                                key, file, ref->test, list);
    } else {
        *test = (size_t)-1;
        for (size_t t = 0; t < kcs_kcdata_test_count(data); t++) {
            kcs_kc_test k = kcs_kcdata_test_kind(data, t);
            if ((k == want[0] || k == want[1]) && *test == (size_t)-1)
                *test = t;
        }
        if (*test == (size_t)-1)
            return kcs_diag_add(diags, KCS_ESCHEMA, ref->from_at,
                                "%s: %s has no %s test (it has: %s)", key, file,
                                kcs_kc_test_name(want[0]), list);
    }
    kcs_kc_test k = kcs_kcdata_test_kind(data, *test);
    if (k != want[0] && k != want[1])
        return kcs_diag_add(diags, KCS_ESCHEMA, ref->test ? ref->test_at : ref->from_at,
                            "%s: test '%s' is a %s test; %s needs a %s test", key,
                            kcs_kcdata_test_label(data, *test), kcs_kc_test_name(k), leaf_of(key),
                            want[0] == want[1] ? kcs_kc_test_name(want[0])
                            : want[0] == KCS_KC_LATERAL_PARALLEL ? "lateral_parallel or lateral_opposed"
                                                                 : "aligning_parallel or aligning_opposed");
    return KCS_OK;
}

static int parse_window(double *w, const kcs_kc_ref *ref, kcs_kc_test kind, const char *key,
                        kcs_diag_list *diags)
{
    static const char *const unit[] = {"mm", "deg", "kN", "kN", "N*m", "N*m"};
    if (!ref->window) {
        *w = kcs_kc_default_window(kind);
        return KCS_OK;
    }
    kcs_error e;
    size_t col = 0;
    if (kcs_quantity_parse_as(w, ref->window, unit[kind], &col, &e) != KCS_OK) {
        kcs_srcloc at = ref->window_at;
        at.column += col;
        return kcs_diag_add(diags, e.code, at, "%s.window: %s", key, e.message);
    }
    if (!(*w > 0.0))
        return kcs_diag_add(diags, KCS_ERANGE, ref->window_at, "%s.window must be > 0 (got %s)",
                            key, ref->window);
    return KCS_OK;
}

/* The table grid: KC_GRID points from 0 to the smaller stroke end, both directions averaged
 * and the odd part kept (the design's tables are odd-extended, docs/kc-data.md). */
#define KC_GRID 11
#define KC_MIN_STROKE_POINTS (2 * (KC_GRID - 1) + 1)

/* Mean of the samples of direction @p dir interpolated at @p x0; NAN when no segment of that
 * stroke crosses it. A turning point belongs to the stroke that reaches it. */
static double stroke_at(const double *x, const double *y, const int *st, size_t n, int dir, double x0)
{
    double sum = 0.0;
    size_t k = 0;
    for (size_t i = 1; i < n; i++) {
        if (st[i] != dir || st[i - 1] != dir)
            continue;
        double lo = fmin(x[i - 1], x[i]), hi = fmax(x[i - 1], x[i]);
        if (x0 < lo || x0 > hi || lo == hi)
            continue;
        sum += y[i - 1] + (y[i] - y[i - 1]) * (x0 - x[i - 1]) / (x[i] - x[i - 1]);
        k++;
    }
    return k ? sum / (double)k : (double)NAN;
}

/* One wheel's curve in kcsteer's convention on the grid @p gx, added to @p acc. The rig to
 * kcsteer conversion is affine in the slope (kcs_kc_to_kcsteer), so a point (x, y) of the
 * rig curve maps to a x + b y with a = conv(0), b = conv(1) - conv(0). */
static int wheel_curve(double *acc, const double *gx, const kcs_kcdata *data, size_t test,
                       const kcs_kc_source *src, int s, const char *key, const kcs_kc_ref *ref,
                       kcs_diag_list *diags)
{
    size_t n = kcs_kcdata_samples(data, test, src->chan[s], NULL, NULL, NULL, 0);
    double *x = malloc((n + 1) * sizeof *x), *y = malloc((n + 1) * sizeof *y);
    int *st = malloc((n + 1) * sizeof *st);
    int rc = KCS_OK;
    if (!x || !y || !st) {
        rc = kcs_diag_add(diags, KCS_ENOMEM, ref->at, "out of memory");
        goto out;
    }
    kcs_kcdata_samples(data, test, src->chan[s], x, y, st, n);
    size_t up = 0, down = 0;
    for (size_t i = 0; i < n; i++)
        up += st[i] > 0, down += st[i] < 0;
    if (up < KC_MIN_STROKE_POINTS || down < KC_MIN_STROKE_POINTS) {
        rc = kcs_diag_add(diags, KCS_ERANGE, ref->as_at,
                          "%s: too few points for a table: %s has %zu up and %zu down in test "
                          "'%s' (at least %d each, for the %d-point grid)", key, src->chan[s], up,
                          down, src->test, KC_MIN_STROKE_POINTS, KC_GRID);
        goto out;
    }
    kcs_kc_quantity q = strstr(src->chan[s], "toe") ? KCS_KC_TOE : KCS_KC_CAMBER;
    double a, b1;
    if (kcs_kc_to_kcsteer(&a, src->test_kind, q, (kcs_kc_side)s, 0.0) ||
        kcs_kc_to_kcsteer(&b1, src->test_kind, q, (kcs_kc_side)s, 1.0)) {
        rc = kcs_diag_add(diags, KCS_ESCHEMA, ref->at, "%s: no table for this test", key);
        goto out;
    }
    for (size_t k = 1; k < KC_GRID; k++) {
        double v = 0.0;
        for (int dir = 1; dir >= -1; dir -= 2) {
            double p = stroke_at(x, y, st, n, dir, gx[k]), m = stroke_at(x, y, st, n, dir, -gx[k]);
            if (isnan(p) || isnan(m)) {
                rc = kcs_diag_add(diags, KCS_ERANGE, ref->as_at,
                                  "%s: the %s stroke of %s does not reach +-%g in test '%s'", key,
                                  dir > 0 ? "up" : "down", src->chan[s], gx[k], src->test);
                goto out;
            }
            v += 0.25 * (p - m); /* odd part, mean of the two strokes */
        }
        acc[k] += a * gx[k] + (b1 - a) * v;
    }
out:
    free(x);
    free(y);
    free(st);
    return rc;
}

/* `as: table`: the whole curve as the design's table of key @p idx (schema nodes idx + 1,
 * idx + 2 are its x and y lists), the wheels averaged. */
static int kc_table(kcs_design *d, size_t idx, const kcs_kcdata *data, size_t test,
                    const kcs_kc_source *src, const kcs_kc_ref *ref, kcs_diag_list *diags)
{
    const char *key = kcs_schema[idx].path;
    size_t ix = idx + 1, iy = idx + 2;
    double end = INFINITY, gx[KC_GRID], acc[KC_GRID] = {0};
    int used = 0;
    for (int s = 0; s < 2; s++) {
        if (!src->chan[s][0])
            continue;
        size_t n = kcs_kcdata_samples(data, test, src->chan[s], NULL, NULL, NULL, 0);
        double *x = malloc((2 * n + 1) * sizeof *x);
        int *st = malloc((n + 1) * sizeof *st);
        if (!x || !st) {
            free(x);
            free(st);
            return kcs_diag_add(diags, KCS_ENOMEM, ref->at, "out of memory");
        }
        kcs_kcdata_samples(data, test, src->chan[s], x, x + n, st, n);
        /* the range both strokes cover on both sides of the design position */
        double lo[2] = {0.0, 0.0}, hi[2] = {0.0, 0.0};
        for (size_t i = 1; i < n; i++) {
            if (st[i] == 0 || st[i - 1] != st[i])
                continue;
            int j = st[i] > 0;
            lo[j] = fmin(lo[j], fmin(x[i], x[i - 1]));
            hi[j] = fmax(hi[j], fmax(x[i], x[i - 1]));
        }
        end = fmin(end, fmin(fmin(-lo[0], hi[0]), fmin(-lo[1], hi[1])));
        free(x);
        free(st);
    }
    if (!(end > 0.0))
        return kcs_diag_add(diags, KCS_ERANGE, ref->as_at,
                            "%s: test '%s' does not run both ways from the design position", key,
                            src->test);
    for (int k = 0; k < KC_GRID; k++)
        gx[k] = end * k / (KC_GRID - 1);
    for (int s = 0; s < 2; s++) {
        if (!src->chan[s][0])
            continue;
        int rc = wheel_curve(acc, gx, data, test, src, s, key, ref, diags);
        if (rc != KCS_OK)
            return rc;
        used++;
    }
    kcs_curve *c = (kcs_curve *)(void *)((char *)&d->v + kcs_schema[ix].offset);
    for (int k = 0; k < KC_GRID; k++) {
        c->x[k] = gx[k];
        c->y[k] = k ? acc[k] / used : 0.0;
    }
    d->list_n[ix] = d->list_n[iy] = KC_GRID;
    d->loc[ix] = d->key_loc[ix] = ref->at;
    d->loc[iy] = d->key_loc[iy] = ref->as_at;
    return KCS_OK;
}

int kcs_design__kc_resolve(kcs_design *d, size_t idx, const kcs_kc_ref *ref, double *value,
                           kcs_diag_list *diags)
{
    const char *key = kcs_schema[idx].path;
    kcs_kc_test want[2];
    const char *quantity;
    if (!key_tests(leaf_of(key), want, &quantity))
        return kcs_diag_add(diags, KCS_ESCHEMA, ref->at, "%s: no rig test measures it", key);
    char path[512];
    const char *slash = strrchr(d->path, '/');
    if (ref->from[0] == '/' || !slash)
        snprintf(path, sizeof path, "%s", ref->from);
    else
        snprintf(path, sizeof path, "%.*s/%s", (int)(slash - d->path), d->path, ref->from);
    kcs_kcdata *data;
    kcs_error e;
    int rc = kcs_kcdata_load_file(&data, path, &e);
    if (rc == KCS_EIO)
        return kcs_diag_add(diags, KCS_ESCHEMA, ref->from_at, "%s: cannot read %s: %s", key, path,
                            strstr(e.message, ": ") ? strstr(e.message, ": ") + 2 : e.message);
    if (rc)
        return data_finding(diags, &e, key, ref->from_at);
    size_t test;
    double w;
    rc = find_test(data, ref, key, ref->from, want, &test, diags);
    if (rc == KCS_OK)
        rc = parse_window(&w, ref, kcs_kcdata_test_kind(data, test), key, diags);
    const char *channel = ref->channel ? ref->channel : quantity;
    const char *base = channel;
    if (strncmp(base, "front_", 6) == 0 || strncmp(base, "rear_", 5) == 0)
        base = strchr(base, '_') + 1;
    if (rc == KCS_OK && strncmp(base, quantity, strlen(quantity)) != 0)
        rc = kcs_diag_add(diags, KCS_ESCHEMA, ref->channel_at,
                          "%s: channel '%s' does not measure it: give a %s channel (%s, %s_left "
                          "or %s_right)", key, channel, quantity, quantity, quantity, quantity);
    kcs_kc_source src;
    if (rc == KCS_OK) {
        const char *axle = strncmp(key, "front", 5) == 0 ? "front" : "rear";
        rc = kcs_kc_value(&src, data, test, axle, channel, w, &e);
        if (rc != KCS_OK) {
            /* A missing channel or a window the data cannot fill is the design's choice: say
             * so at the design's key, and point at the data. */
            kcs_srcloc mine = strstr(e.message, " has no channel ") ? ref->channel_at
                              : e.code == KCS_ERANGE && ref->window ? ref->window_at
                                                                    : (kcs_srcloc){0};
            if (!e.where.line && !mine.line)
                mine = ref->channel ? ref->channel_at : ref->from_at;
            if (mine.line) {
                kcs_srcloc data_at = e.where;
                e.where = mine;
                if (data_at.line)
                    kcs_error_note(&e, (kcs_srcloc){keep_name(data_at.file), data_at.line,
                                                    data_at.column},
                                   "%s", mine.line == ref->channel_at.line &&
                                                 mine.column == ref->channel_at.column
                                             ? "the rig file's header"
                                             : "the input column in the rig file");
                char msg[sizeof e.message + 80];
                snprintf(msg, sizeof msg, "%s: %s", key, e.message);
                size_t n = strlen(msg) < sizeof e.message ? strlen(msg) : sizeof e.message - 1;
                memcpy(e.message, msg, n);
                e.message[n] = '\0';
                kcs_diag_push(diags, &e);
            } else {
                data_finding(diags, &e, key, ref->from_at);
            }
        }
    }
    if (rc == KCS_OK && ref->as && strcmp(ref->as, "table") == 0)
        rc = kc_table(d, idx, data, test, &src, ref, diags);
    kcs_kcdata_free(data);
    if (rc != KCS_OK)
        return rc;
    snprintf(src.key, sizeof src.key, "%s", key);
    snprintf(src.file, sizeof src.file, "%s", ref->from);
    snprintf(src.path, sizeof src.path, "%s", path);
    normalise(src.path);
    if (d->kc_src_n < sizeof d->kc_src / sizeof d->kc_src[0])
        d->kc_src[d->kc_src_n++] = src;
    *value = src.value;
    return KCS_OK;
}

size_t kcs_design_kc_source_count(const kcs_design *d)
{
    return d->kc_src_n;
}

const kcs_kc_source *kcs_design_kc_source(const kcs_design *d, size_t i)
{
    return i < d->kc_src_n ? &d->kc_src[i] : NULL;
}
