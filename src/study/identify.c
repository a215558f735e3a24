/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: reading a steady-state vehicle test (CSV with named, unit-suffixed columns and
 * `# key: value` metadata lines) into channels in SI units. The fitting is in
 * identify_fit.c; the method and the file format are in include/kcsteer/identify.h and
 * docs/identify.md. Every problem is located at FILE:LINE:COL (1-based, bytes).
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/fileio.h>
#include <kcsteer/identify.h>
#include <kcsteer/steering.h>
#include <kcsteer/units.h>

#include "../base/base.h"
#include "identify_priv.h"

/* Largest test file read (a 100 Hz, 10-channel test of an hour is about 40 MB). */
#define MAX_FILE_BYTES ((size_t)256 << 20)

typedef struct unit_def {
    const char *suffix;
    double scale; /* SI per unit */
} unit_def;

typedef struct channel_def {
    const char *name;
    int required;
    unit_def units[3];
} channel_def;

#define DEG (1.0 / KCS_DEG_PER_RAD)
static const channel_def channels[KCS_CH_COUNT] = {
    {"time", 1, {{"s", 1.0}, {"ms", 1e-3}, {NULL, 0}}},
    {"speed", 1, {{"kmh", 1.0 / 3.6}, {"m_s", 1.0}, {"mps", 1.0}}},
    {"steering_wheel_angle", 1, {{"deg", DEG}, {"rad", 1.0}, {NULL, 0}}},
    {"yaw_rate", 1, {{"deg_s", DEG}, {"rad_s", 1.0}, {NULL, 0}}},
    {"lateral_acceleration", 1, {{"g", 9.80665}, {"m_s2", 1.0}, {"mps2", 1.0}}},
    {"sideslip", 0, {{"deg", DEG}, {"rad", 1.0}, {NULL, 0}}},
};

const char *kcs_test_method_name(kcs_test_method m)
{
    switch (m) {
    case KCS_TEST_CONSTANT_RADIUS: return "constant_radius";
    case KCS_TEST_CONSTANT_SPEED: return "constant_speed";
    case KCS_TEST_CONSTANT_STEER: return "constant_steer";
    default: return "unknown";
    }
}

static kcs_srcloc at(const char *file, size_t line, size_t col)
{
    kcs_srcloc w = {file, line, col};
    return w;
}

/* Levenshtein distance (small strings only). */
static size_t edit_distance(const char *a, size_t la, const char *b)
{
    size_t lb = strlen(b);
    if (la > 40 || lb > 40)
        return (size_t)-1;
    size_t d[41][41];
    for (size_t i = 0; i <= la; i++)
        d[i][0] = i;
    for (size_t j = 0; j <= lb; j++)
        d[0][j] = j;
    for (size_t i = 1; i <= la; i++)
        for (size_t j = 1; j <= lb; j++) {
            size_t best = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            if (d[i - 1][j] + 1 < best)
                best = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < best)
                best = d[i][j - 1] + 1;
            d[i][j] = best;
        }
    return d[la][lb];
}

/* One line of the buffer: [s, e) without the newline (and a trailing CR). */
typedef struct line_view {
    const char *s, *e;
    size_t no;
} line_view;

static int next_line(line_view *l, const char **p, const char *end)
{
    if (*p >= end)
        return 0;
    l->s = *p;
    const char *nl = memchr(*p, '\n', (size_t)(end - *p));
    l->e = nl ? nl : end;
    *p = nl ? nl + 1 : end;
    if (l->e > l->s && l->e[-1] == '\r')
        l->e--;
    l->no++;
    return 1;
}

static int blank(const line_view *l)
{
    for (const char *c = l->s; c < l->e; c++)
        if (!isspace((unsigned char)*c))
            return 0;
    return 1;
}

/* "# key: value" metadata: returns 1 and fills the key and value views when the line is one. */
static int meta_line(const line_view *l, const char **k, size_t *kl, const char **v, size_t *vl)
{
    const char *c = l->s + 1;
    while (c < l->e && *c == ' ')
        c++;
    const char *ks = c;
    while (c < l->e && (islower((unsigned char)*c) || *c == '_'))
        c++;
    if (c == ks || c >= l->e || *c != ':')
        return 0;
    *k = ks;
    *kl = (size_t)(c - ks);
    c++;
    while (c < l->e && *c == ' ')
        c++;
    const char *ve = l->e;
    while (ve > c && isspace((unsigned char)ve[-1]))
        ve--;
    *v = c;
    *vl = (size_t)(ve - c);
    return 1;
}

static int key_is(const char *k, size_t kl, const char *name)
{
    return strlen(name) == kl && memcmp(k, name, kl) == 0;
}

static int parse_meta(kcs_test_data *t, const line_view *l, const char *file, kcs_error *err)
{
    const char *k, *v;
    size_t kl, vl;
    if (!meta_line(l, &k, &kl, &v, &vl))
        return KCS_OK;
    size_t col = (size_t)(v - l->s) + 1;
    char text[128];
    if (vl >= sizeof text)
        vl = sizeof text - 1;
    memcpy(text, v, vl);
    text[vl] = '\0';
    if (key_is(k, kl, "method")) {
        for (int m = 0; m <= 2; m++)
            if (strcmp(text, kcs_test_method_name((kcs_test_method)m)) == 0) {
                t->method = (kcs_test_method)m;
                return KCS_OK;
            }
        return kcs_error_set(err, KCS_ESCHEMA, at(file, l->no, col),
                             "unknown test method '%s' (constant_radius, constant_speed or "
                             "constant_steer)", text);
    }
    static const struct { const char *key, *unit; size_t off; } q[] = {
        {"wheelbase", "m", offsetof(kcs_test_data, wheelbase_m)},
        {"cg_to_rear_axle", "m", offsetof(kcs_test_data, cg_to_rear_axle_m)},
        {"steering_ratio", NULL, offsetof(kcs_test_data, steering_ratio)},
        {"sideslip_sensor_ahead_of_cg", "m", offsetof(kcs_test_data, sensor_ahead_m)},
    };
    for (size_t i = 0; i < sizeof q / sizeof q[0]; i++) {
        if (!key_is(k, kl, q[i].key))
            continue;
        double si;
        size_t ecol = 0;
        kcs_error e;
        int rc = KCS_OK;
        if (q[i].unit) {
            rc = kcs_quantity_parse_as(&si, text, q[i].unit, &ecol, &e);
        } else { /* a ratio: a plain number, no unit */
            char *end = NULL;
            errno = 0;
            si = strtod(text, &end);
            if (end == text || *end != '\0' || !isfinite(si) || errno == ERANGE ||
                strpbrk(text, "xX"))
                rc = kcs_error_set(&e, KCS_ESCHEMA, at(NULL, 0, 0), "expected a plain number");
        }
        if (rc != KCS_OK)
            return kcs_error_set(err, rc, at(file, l->no, col + ecol), "%s: %s", q[i].key,
                                 e.message);
        int positive = strcmp(q[i].key, "sideslip_sensor_ahead_of_cg") != 0;
        if (positive && !(si > 0.0))
            return kcs_error_set(err, KCS_ERANGE, at(file, l->no, col),
                                 "%s must be > 0 (got '%s')", q[i].key, text);
        *(double *)(void *)((char *)t + q[i].off) = si;
        t->meta_line[i] = l->no;
        return KCS_OK;
    }
    return KCS_OK; /* any other comment */
}

/* 1 when the rest of a column name after a channel's prefix is another channel with a unit
 * ("steering_wheel_angle_rate_deg_s": "rate_deg_s"), not an unknown unit of this one. */
static int other_channel(const char *u, size_t ul)
{
    for (int ch = 0; ch < KCS_CH_COUNT; ch++)
        for (int k = 0; k < 3 && channels[ch].units[k].suffix; k++) {
            size_t sl = strlen(channels[ch].units[k].suffix);
            if (ul > sl + 1 && u[ul - sl - 1] == '_' &&
                memcmp(u + ul - sl, channels[ch].units[k].suffix, sl) == 0)
                return 1;
        }
    return 0;
}

/* Map the header's cells to channels. */
static int parse_header(kcs_test_data *t, const line_view *l, const char *file, kcs_error *err)
{
    size_t cell = 0;
    const char *c = l->s;
    const char *cell_s[KCS_TEST_MAX_COLUMNS];
    size_t cell_l[KCS_TEST_MAX_COLUMNS];
    for (int ch = 0; ch < KCS_CH_COUNT; ch++)
        t->column[ch] = -1;
    for (;;) {
        const char *e = c;
        while (e < l->e && *e != ',')
            e++;
        const char *s = c;
        while (s < e && *s == ' ')
            s++;
        const char *q = e;
        while (q > s && q[-1] == ' ')
            q--;
        if (cell == KCS_TEST_MAX_COLUMNS)
            return kcs_error_set(err, KCS_ESCHEMA, at(file, l->no, (size_t)(s - l->s) + 1),
                                 "more than %d columns", KCS_TEST_MAX_COLUMNS);
        cell_s[cell] = s;
        cell_l[cell] = (size_t)(q - s);
        size_t col = (size_t)(s - l->s) + 1;
        for (int ch = 0; ch < KCS_CH_COUNT; ch++) {
            size_t nl = strlen(channels[ch].name);
            if (cell_l[cell] <= nl + 1 || memcmp(s, channels[ch].name, nl) != 0 || s[nl] != '_')
                continue;
            const char *u = s + nl + 1;
            size_t ul = cell_l[cell] - nl - 1;
            {
                int found = -1;
                for (int k = 0; k < 3 && channels[ch].units[k].suffix; k++)
                    if (key_is(u, ul, channels[ch].units[k].suffix))
                        found = k;
                if (found < 0 && other_channel(u, ul))
                    continue;
                if (found < 0) {
                    char list[64] = "";
                    for (int k = 0; k < 3 && channels[ch].units[k].suffix; k++)
                        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s",
                                 k ? ", " : "", channels[ch].units[k].suffix);
                    return kcs_error_set(err, KCS_ESCHEMA, at(file, l->no, col + nl + 1),
                                         "column '%.*s': unknown unit '%.*s' for %s (%s)",
                                         (int)cell_l[cell], s, (int)ul, u, channels[ch].name,
                                         list);
                }
                if (t->column[ch] >= 0)
                    return kcs_error_set(err, KCS_ESCHEMA, at(file, l->no, col),
                                         "second %s column '%.*s'", channels[ch].name,
                                         (int)cell_l[cell], s);
                t->column[ch] = (int)cell;
                t->scale[ch] = channels[ch].units[found].scale;
                t->column_col[ch] = col;
            }
        }
        cell++;
        if (e >= l->e)
            break;
        c = e + 1;
    }
    t->columns = cell;
    for (int ch = 0; ch < KCS_CH_COUNT; ch++) {
        if (t->column[ch] >= 0 || !channels[ch].required)
            continue;
        /* did you mean: the header cell nearest to one of the channel's spellings */
        size_t best = (size_t)-1, bi = 0, bcol = 1;
        for (size_t i = 0; i < cell; i++)
            for (int k = 0; k < 3 && channels[ch].units[k].suffix; k++) {
                char full[64];
                snprintf(full, sizeof full, "%s_%s", channels[ch].name,
                         channels[ch].units[k].suffix);
                size_t d = edit_distance(cell_s[i], cell_l[i], full);
                if (d < best) {
                    best = d;
                    bi = i;
                    bcol = (size_t)(cell_s[i] - l->s) + 1;
                }
            }
        if (best <= 3)
            return kcs_error_set(err, KCS_ESCHEMA, at(file, l->no, bcol),
                                 "missing column %s_<unit>; did you mean '%.*s'?",
                                 channels[ch].name, (int)cell_l[bi], cell_s[bi]);
        return kcs_error_set(err, KCS_ESCHEMA, at(file, l->no, 1),
                             "missing column %s_<unit> (%s_%s, for example)", channels[ch].name,
                             channels[ch].name, channels[ch].units[0].suffix);
    }
    return KCS_OK;
}

static int push_row(kcs_test_data *t, const double v[KCS_CH_COUNT])
{
    if (t->n == t->cap) {
        size_t cap = t->cap ? 2 * t->cap : 1024;
        for (int ch = 0; ch < KCS_CH_COUNT; ch++) {
            double *p = realloc(t->x[ch], cap * sizeof *p);
            if (!p)
                return KCS_ENOMEM;
            t->x[ch] = p;
        }
        size_t *lp = realloc(t->line, cap * sizeof *lp);
        if (!lp)
            return KCS_ENOMEM;
        t->line = lp;
        t->cap = cap;
    }
    for (int ch = 0; ch < KCS_CH_COUNT; ch++)
        t->x[ch][t->n] = v[ch];
    t->n++;
    return KCS_OK;
}

static int parse_row(kcs_test_data *t, const line_view *l, const char *file, kcs_error *err)
{
    double v[KCS_CH_COUNT] = {0};
    size_t cell = 0, tcol = 1;
    const char *c = l->s;
    for (;;) {
        const char *e = c;
        while (e < l->e && *e != ',')
            e++;
        for (int ch = 0; ch < KCS_CH_COUNT; ch++) {
            if (t->column[ch] != (int)cell)
                continue;
            const char *s = c;
            while (s < e && *s == ' ')
                s++;
            if (ch == KCS_CH_TIME)
                tcol = (size_t)(s - l->s) + 1;
            char buf[64];
            size_t len = (size_t)(e - s);
            while (len > 0 && s[len - 1] == ' ')
                len--;
            int ok = len > 0 && len < sizeof buf;
            char *end = NULL;
            if (ok) {
                memcpy(buf, s, len);
                buf[len] = '\0';
                errno = 0;
                v[ch] = strtod(buf, &end);
                ok = *end == '\0' && isfinite(v[ch]) && errno != ERANGE &&
                     !strpbrk(buf, "xX");
            }
            if (!ok)
                return kcs_error_set(err, KCS_ERANGE, at(file, l->no, (size_t)(s - l->s) + 1),
                                     "column '%s_%s': '%.*s' is not a finite number",
                                     channels[ch].name, t->unit_name[ch], (int)(len > 40 ? 40 : len), s);
            v[ch] *= t->scale[ch];
        }
        cell++;
        if (e >= l->e)
            break;
        c = e + 1;
    }
    if (cell != t->columns)
        return kcs_error_set(err, KCS_ESCHEMA, at(file, l->no, 1),
                             "row has %zu cells, the header has %zu", cell, t->columns);
    if (t->n > 0 && !(v[KCS_CH_TIME] > t->x[KCS_CH_TIME][t->n - 1]))
        return kcs_error_set(err, KCS_ERANGE,
                             at(file, l->no, tcol),
                             "time does not increase: %g s after %g s", v[KCS_CH_TIME],
                             t->x[KCS_CH_TIME][t->n - 1]);
    if (push_row(t, v) != KCS_OK)
        return kcs_error_set(err, KCS_ENOMEM, at(file, 0, 0), "out of memory");
    t->line[t->n - 1] = l->no;
    return KCS_OK;
}

void kcs_identify__data_dispose(kcs_test_data *t)
{
    for (int ch = 0; ch < KCS_CH_COUNT; ch++)
        free(t->x[ch]);
    free(t->line);
    memset(t, 0, sizeof *t);
}

int kcs_identify__read(kcs_test_data *t, const char *buf, size_t len, const char *file,
                       kcs_error *err)
{
    memset(t, 0, sizeof *t);
    t->method = KCS_TEST_METHOD_UNKNOWN;
    t->wheelbase_m = t->cg_to_rear_axle_m = t->steering_ratio = NAN;
    const char *p = buf, *end = buf + len;
    line_view l = {NULL, NULL, 0};
    int have_header = 0, rc = KCS_OK;
    if (memchr(buf, '\0', len))
        return kcs_error_set(err, KCS_ESCHEMA, at(file, 0, 0), "not a text file (NUL byte)");
    while (rc == KCS_OK && next_line(&l, &p, end)) {
        if (blank(&l))
            continue;
        if (*l.s == '#') {
            if (!have_header)
                rc = parse_meta(t, &l, file, err);
            continue;
        }
        if (!have_header) {
            rc = parse_header(t, &l, file, err);
            have_header = 1;
            t->header_line = l.no;
            for (int ch = 0; ch < KCS_CH_COUNT && rc == KCS_OK; ch++)
                if (t->column[ch] >= 0)
                    for (int k = 0; k < 3 && channels[ch].units[k].suffix; k++)
                        if (channels[ch].units[k].scale == t->scale[ch])
                            t->unit_name[ch] = channels[ch].units[k].suffix;
            continue;
        }
        rc = parse_row(t, &l, file, err);
    }
    if (rc == KCS_OK && !have_header)
        rc = kcs_error_set(err, KCS_ESCHEMA, at(file, l.no ? l.no : 1, 1),
                           "no header row (time_s,speed_kmh,steering_wheel_angle_deg,"
                           "yaw_rate_deg_s,lateral_acceleration_g[,sideslip_deg])");
    if (rc != KCS_OK)
        kcs_identify__data_dispose(t);
    return rc;
}

int kcs_identify_parse(kcs_identify_result *out, const char *buf, size_t len, const char *name,
                       const kcs_identify_options *opts, kcs_error *err)
{
    kcs_identify_options def = KCS_IDENTIFY_OPTIONS_INIT;
    if (!opts)
        opts = &def;
    kcs_test_data t;
    int rc = kcs_identify__read(&t, buf, len, name, err);
    if (rc != KCS_OK)
        return rc;
    rc = kcs_identify__fit(out, &t, opts, name, err);
    kcs_identify__data_dispose(&t);
    return rc;
}

int kcs_identify_load_file(kcs_identify_result *out, const char *path,
                           const kcs_identify_options *opts, kcs_error *err)
{
    FILE *f = NULL;
    int rc = kcs_fileio_open_input(&f, path, err);
    if (rc != KCS_OK)
        return rc;
    char *buf = NULL;
    size_t len = 0;
    rc = kcs_fileio__read_all(&buf, &len, f, MAX_FILE_BYTES);
    fclose(f);
    if (rc == KCS_ENOMEM)
        return kcs_error_set(err, KCS_ENOMEM, at(path, 0, 0), "out of memory");
    if (rc == KCS_EIO)
        return kcs_error_set(err, KCS_EIO, at(path, 0, 0), "cannot read: %s", strerror(EIO));
    if (len == MAX_FILE_BYTES)
        rc = kcs_error_set(err, KCS_EIO, at(path, 0, 0), "larger than %zu MiB", MAX_FILE_BYTES >> 20);
    else
        rc = kcs_identify_parse(out, buf, len, path, opts, err);
    free(buf);
    return rc;
}

void kcs_identify_options_from_vehicle(kcs_identify_options *opts, const kcs_vehicle *v)
{
    opts->wheelbase_m = kcs_vehicle_wheelbase(v);
    opts->cg_to_rear_axle_m = v->b_m;
    const double ratio = kcs_steering_ratio(&v->steering);
    if (ratio > 0.0)
        opts->steering_ratio = ratio;
}
