/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: K&C rig CSV files and their gradients (docs/kc-data.md). The file is kept in
 * memory so that a finding about a cell can be located after the parse; the columns are
 * converted to SI once.
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/fileio.h>
#include <kcsteer/kcdata.h>

#include "../base/base.h"
#include "kcdata_priv.h"

/** Largest file accepted: a 100 000-row export of a dozen channels is ~10 MB. */
#define MAX_FILE_BYTES (256u << 20)

enum dimension { DIM_LENGTH, DIM_ANGLE, DIM_FORCE, DIM_MOMENT, DIM_TIME };

static const struct { const char *sym; double scale; enum dimension dim; } units[] = {
    {"mm", 1e-3, DIM_LENGTH}, {"m", 1.0, DIM_LENGTH},         {"deg", 1.0 / KCS_DEG_PER_RAD, DIM_ANGLE},
    {"rad", 1.0, DIM_ANGLE},  {"mrad", 1e-3, DIM_ANGLE},      {"N", 1.0, DIM_FORCE},
    {"kN", 1e3, DIM_FORCE},   {"Nm", 1.0, DIM_MOMENT},        {"kNm", 1e3, DIM_MOMENT},
    {"s", 1.0, DIM_TIME},
};
#define UNIT_LIST "mm, m, deg, rad, mrad, N, kN, Nm, kNm, s"

static const char *const dim_words[] = {"a length (mm, m)", "an angle (deg, rad, mrad)",
                                        "a force (N, kN)", "a moment (Nm, kNm)", "a time (s)"};

/* Channels with a known meaning, and their dimension. */
static const struct { const char *base; enum dimension dim; } known[] = {
    {"wheel_travel", DIM_LENGTH}, {"body_roll", DIM_ANGLE},   {"lateral_force", DIM_FORCE},
    {"aligning_torque", DIM_MOMENT}, {"toe", DIM_ANGLE},      {"camber", DIM_ANGLE},
    {"lateral_displacement", DIM_LENGTH}, {"time", DIM_TIME},
};

static const struct { const char *name; kcs_kc_test kind; } test_names[] = {
    {"bump", KCS_KC_BUMP},
    {"heave", KCS_KC_BUMP},
    {"bounce", KCS_KC_BUMP},
    {"roll", KCS_KC_ROLL},
    {"lateral_parallel", KCS_KC_LATERAL_PARALLEL},
    {"lateral_opposed", KCS_KC_LATERAL_OPPOSED},
    {"aligning_parallel", KCS_KC_ALIGNING_PARALLEL},
    {"aligning_opposed", KCS_KC_ALIGNING_OPPOSED},
};
#define TEST_LIST "bump, roll, lateral_parallel, lateral_opposed, aligning_parallel, aligning_opposed"

static const signed char conv_sign[KCS_KC_TEST_COUNT][3][2] = {
    /*                     toe L,R   camber L,R   lateral disp L,R */
    [KCS_KC_BUMP] = {{1, 1}, {1, 1}, {1, 1}},
    [KCS_KC_ROLL] = {{1, -1}, {-1, 1}, {0, 0}},
    [KCS_KC_LATERAL_PARALLEL] = {{1, -1}, {-1, 1}, {1, 1}},
    [KCS_KC_LATERAL_OPPOSED] = {{1, 1}, {-1, -1}, {1, -1}},
    [KCS_KC_ALIGNING_PARALLEL] = {{-1, 1}, {1, -1}, {0, 0}},
    [KCS_KC_ALIGNING_OPPOSED] = {{-1, -1}, {1, 1}, {0, 0}},
};

/* kcsteer = sign * rig + offset, to the rig's convention when @p to_rig: roll camber to
 * the ground adds the body's own roll. */
static int convert(double *out, kcs_kc_test t, kcs_kc_quantity q, kcs_kc_side s, double x,
                   int to_rig)
{
    if ((unsigned)t >= KCS_KC_TEST_COUNT || (unsigned)q > KCS_KC_LATERAL_DISP || (unsigned)s > 1 ||
        conv_sign[t][q][s] == 0)
        return KCS_EINVAL;
    const double sign = conv_sign[t][q][s];
    const double offset = (t == KCS_KC_ROLL && q == KCS_KC_CAMBER) ? 1.0 : 0.0;
    *out = to_rig ? (x - offset) / sign : sign * x + offset;
    return KCS_OK;
}

int kcs_kc_to_kcsteer(double *out, kcs_kc_test test, kcs_kc_quantity q, kcs_kc_side side,
                      double rig_gradient)
{
    return convert(out, test, q, side, rig_gradient, 0);
}

int kcs_kc_to_rig(double *out, kcs_kc_test test, kcs_kc_quantity q, kcs_kc_side side,
                  double kcsteer_value)
{
    return convert(out, test, q, side, kcsteer_value, 1);
}

const char *kcs_kc_test_name(kcs_kc_test test)
{
    static const char *const n[] = {"bump", "roll", "lateral_parallel", "lateral_opposed",
                                    "aligning_parallel", "aligning_opposed"};
    return (unsigned)test < KCS_KC_TEST_COUNT ? n[test] : NULL;
}

const char *kcs_kc_test_input(kcs_kc_test test)
{
    static const char *const n[] = {"wheel_travel", "body_roll", "lateral_force", "lateral_force",
                                    "aligning_torque", "aligning_torque"};
    return (unsigned)test < KCS_KC_TEST_COUNT ? n[test] : NULL;
}

double kcs_kc_default_window(kcs_kc_test test)
{
    static const double w[] = {0.020, 1.0 / KCS_DEG_PER_RAD, 1000.0, 1000.0, 100.0, 100.0};
    return (unsigned)test < KCS_KC_TEST_COUNT ? w[test] : KC_NAN;
}

static int test_kind_of(const char *name, kcs_kc_test *kind)
{
    for (size_t i = 0; i < sizeof test_names / sizeof test_names[0]; i++)
        if (strcmp(name, test_names[i].name) == 0) {
            *kind = test_names[i].kind;
            return 1;
        }
    return 0;
}

/* ---- parsing ------------------------------------------------------------------------- */

typedef struct cell { const char *s; size_t n, col; } cell;

/* Plain decimals ("-0.04125") of at most 15 digits: the integer mantissa and the power of ten
 * are exact doubles, so one division rounds correctly, exactly like strtod (Clinger's fast
 * path); strtod, ~10 times slower, takes everything else. Returns 0 when not applicable. */
static int fast_decimal(const char *s, size_t n, double *out)
{
    static const double p10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
                                 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    size_t i = 0;
    int neg = 0, digits = 0, frac = -1, any = 0;
    unsigned long long m = 0;
    if (i < n && (s[i] == '-' || s[i] == '+'))
        neg = s[i++] == '-';
    for (; i < n; i++) {
        if (s[i] >= '0' && s[i] <= '9') {
            any = 1;
            m = m * 10 + (unsigned)(s[i] - '0');
            if (m)
                digits++;
            if (frac >= 0)
                frac++;
            if (digits > 15 || frac > 22)
                return 0;
        } else if (s[i] == '.' && frac < 0) {
            frac = 0;
        } else {
            return 0;
        }
    }
    if (!any)
        return 0;
    double v = (double)m / p10[frac > 0 ? frac : 0];
    *out = neg ? -v : v;
    return 1;
}

/* Split one line (without its newline) into trimmed comma-separated cells. */
static size_t split(const char *line, size_t len, cell *cells, size_t cap)
{
    size_t n = 0, i = 0;
    for (;;) {
        size_t start = i;
        while (i < len && line[i] != ',')
            i++;
        size_t a = start, b = i;
        while (a < b && (line[a] == ' ' || line[a] == '\t'))
            a++;
        while (b > a && (line[b - 1] == ' ' || line[b - 1] == '\t' || line[b - 1] == '\r'))
            b--;
        if (n < cap)
            cells[n] = (cell){line + a, b - a, a + 1};
        n++;
        if (i >= len)
            return n;
        i++;
    }
}

static int header(kcs_kcdata *d, const char *line, size_t len, kcs_error *err)
{
    cell c[MAX_COLS + 2];
    size_t n = split(line, len, c, MAX_COLS + 2);
    kcs_srcloc at = {d->name, d->header_line, 1};
    if (n > MAX_COLS + 1)
        return kcs_error_set(err, KCS_ESCHEMA, at, "too many columns (%zu; at most %d)", n, MAX_COLS);
    d->test_col = -1;
    for (size_t i = 0; i < n; i++) {
        at.column = c[i].col;
        char name[64];
        if (c[i].n == 0 || c[i].n >= sizeof name)
            return kcs_error_set(err, KCS_ESCHEMA, at, "column %zu has %s name", i + 1,
                                 c[i].n ? "a too long" : "no");
        memcpy(name, c[i].s, c[i].n);
        name[c[i].n] = '\0';
        if (strcmp(name, "test") == 0) {
            d->test_col = (long)i;
            continue;
        }
        for (size_t k = 0; k < d->ncols; k++)
            if (strcmp(d->cols[k].name, name) == 0)
                return kcs_error_set(err, KCS_ESCHEMA, at, "duplicate column '%s'", name);
        const char *us = strrchr(name, '_');
        if (!us)
            return kcs_error_set(err, KCS_ESCHEMA, at,
                                 "column '%s' has no unit suffix (write it as toe_left_deg)", name);
        size_t u = 0, nu = sizeof units / sizeof units[0];
        while (u < nu && strcmp(units[u].sym, us + 1) != 0)
            u++;
        if (u == nu) {
            at.column += (size_t)(us + 1 - name);
            return kcs_error_set(err, KCS_ESCHEMA, at, "unknown unit '%s' in column '%s' (units: %s)",
                                 us + 1, name, UNIT_LIST);
        }
        column *col = &d->cols[d->ncols];
        memcpy(col->name, name, sizeof name);
        memcpy(col->channel, name, (size_t)(us - name));
        col->channel[us - name] = '\0';
        col->unit = units[u].sym;
        col->scale = units[u].scale;
        col->col = c[i].col;
        for (size_t k = 0; k < sizeof known / sizeof known[0]; k++) {
            size_t bl = strlen(known[k].base);
            const char *p = strstr(col->channel, known[k].base);
            if (p && (p == col->channel || p[-1] == '_') && (p[bl] == '\0' || p[bl] == '_') &&
                known[k].dim != units[u].dim)
                return kcs_error_set(err, KCS_ESCHEMA, at, "column '%s': %s is %s, not %s", name,
                                     known[k].base, dim_words[known[k].dim], us + 1);
        }
        d->ncols++;
    }
    if (d->ncols == 0)
        return kcs_error_set(err, KCS_ESCHEMA, (kcs_srcloc){d->name, d->header_line, 1},
                             "the header names no channels");
    return KCS_OK;
}

static long add_test(kcs_kcdata *d, const char *label, size_t len, kcs_srcloc at, kcs_error *err)
{
    for (size_t t = 0; t < d->ntests; t++)
        if (strlen(d->test_label[t]) == len && memcmp(d->test_label[t], label, len) == 0)
            return (long)t;
    char name[32];
    if (len == 0 || len >= sizeof name)
        return kcs_error_set(err, KCS_ESCHEMA, at, "%s test name", len ? "a too long" : "an empty");
    memcpy(name, label, len);
    name[len] = '\0';
    kcs_kc_test kind;
    if (!test_kind_of(name, &kind))
        return kcs_error_set(err, KCS_ESCHEMA, at, "unknown test '%s' (tests: %s)", name, TEST_LIST);
    if (d->ntests == MAX_TESTS)
        return kcs_error_set(err, KCS_ESCHEMA, at, "too many tests (at most %d)", MAX_TESTS);
    memcpy(d->test_label[d->ntests], name, len + 1);
    d->test_kind[d->ntests] = kind;
    return (long)d->ntests++;
}

static int grow(kcs_kcdata *d)
{
    size_t cap = d->cap ? 2 * d->cap : 256;
    size_t *l = realloc(d->row_line, cap * sizeof *l);
    if (!l)
        return KCS_ENOMEM;
    d->row_line = l;
    size_t *o = realloc(d->row_off, cap * sizeof *o);
    if (!o)
        return KCS_ENOMEM;
    d->row_off = o;
    unsigned char *t = realloc(d->row_test, cap);
    if (!t)
        return KCS_ENOMEM;
    d->row_test = t;
    for (size_t k = 0; k < d->ncols; k++) {
        double *v = realloc(d->cols[k].v, cap * sizeof *v);
        if (!v)
            return KCS_ENOMEM;
        d->cols[k].v = v;
    }
    d->cap = cap;
    return KCS_OK;
}

static int row(kcs_kcdata *d, const char *line, size_t len, size_t lineno, long file_test,
               kcs_error *err)
{
    cell c[MAX_COLS + 2];
    size_t want = d->ncols + (d->test_col >= 0);
    size_t n = split(line, len, c, MAX_COLS + 2);
    kcs_srcloc at = {d->name, lineno, 1};
    if (n != want)
        return kcs_error_set(err, KCS_ESCHEMA, at, "row has %zu cells, the header %zu", n, want);
    if (d->nrows == d->cap && grow(d))
        return kcs_error_set(err, KCS_ENOMEM, at, "out of memory");
    size_t r = d->nrows, k = 0;
    long t = file_test;
    for (size_t i = 0; i < n; i++) {
        at.column = c[i].col;
        if ((long)i == d->test_col) {
            t = add_test(d, c[i].s, c[i].n, at, err);
            if (t < 0)
                return (int)t;
            continue;
        }
        column *col = &d->cols[k++];
        double v = KC_NAN;
        if (c[i].n && fast_decimal(c[i].s, c[i].n, &v)) {
            v *= col->scale;
        } else if (c[i].n) {
            char tmp[64], *end;
            if (c[i].n >= sizeof tmp)
                return kcs_error_set(err, KCS_ESCHEMA, at, "cell too long in column '%s'", col->name);
            memcpy(tmp, c[i].s, c[i].n);
            tmp[c[i].n] = '\0';
            errno = 0;
            v = strtod(tmp, &end);
            if (*end || end == tmp)
                return kcs_error_set(err, KCS_ESCHEMA, at, "'%s' in column '%s' is not a number", tmp,
                                     col->name);
            if (!isfinite(v) || errno == ERANGE)
                return kcs_error_set(err, KCS_ESCHEMA, at,
                                     "'%s' in column '%s': NaN and infinite cells are refused "
                                     "(leave a cell empty where a channel was not measured)",
                                     tmp, col->name);
            v *= col->scale;
        }
        col->v[r] = v;
    }
    if (t < 0)
        return kcs_error_set(err, KCS_ESCHEMA, (kcs_srcloc){d->name, d->header_line, 1},
                             "the file does not say which test it is: add a 'test' column or a "
                             "'# test: NAME' comment line (tests: %s)", TEST_LIST);
    d->row_line[r] = lineno;
    d->row_off[r] = (size_t)(line - d->buf);
    d->row_test[r] = (unsigned char)t;
    d->nrows++;
    return KCS_OK;
}

/* A one-test file without a `test` column or comment: its input channel names the test
 * (a lateral or aligning test is then the parallel one). */
static long infer_test(kcs_kcdata *d, kcs_error *err)
{
    static const kcs_kc_test cand[] = {KCS_KC_BUMP, KCS_KC_ROLL, KCS_KC_LATERAL_PARALLEL,
                                       KCS_KC_ALIGNING_PARALLEL};
    long found = -1;
    for (size_t i = 0; i < 4; i++)
        for (size_t k = 0; k < d->ncols; k++) {
            const char *in = kcs_kc_test_input(cand[i]);
            const char *p = strstr(d->cols[k].channel, in);
            if (p && p[strlen(in)] == '\0' && found != (long)cand[i]) {
                if (found >= 0)
                    return -1;
                found = (long)cand[i];
            }
        }
    if (found < 0)
        return -1;
    const char *nm = kcs_kc_test_name((kcs_kc_test)found);
    return add_test(d, nm, strlen(nm), (kcs_srcloc){d->name, d->header_line, 1}, err);
}

static int parse_lines(kcs_kcdata *d, kcs_error *err)
{
    long file_test = -1;
    int have_header = 0;
    size_t lineno = 0;
    for (size_t pos = 0; pos < d->len;) {
        const char *line = d->buf + pos;
        const char *nl = memchr(line, '\n', d->len - pos);
        size_t len = nl ? (size_t)(nl - line) : d->len - pos;
        pos += len + 1;
        lineno++;
        size_t a = 0;
        while (a < len && (line[a] == ' ' || line[a] == '\t' || line[a] == '\r'))
            a++;
        if (a == len)
            continue;
        if (memchr(line, '\0', len))
            return kcs_error_set(err, KCS_ESCHEMA, (kcs_srcloc){d->name, lineno, 1},
                                 "a NUL byte in the line (not a text file?)");
        if (line[a] == '#') {
            const char *p = line + a + 1;
            size_t rest = len - a - 1;
            while (rest && *p == ' ')
                p++, rest--;
            if (rest > 5 && strncmp(p, "test:", 5) == 0 && !have_header) {
                const char *q = p + 5;
                size_t m = rest - 5;
                while (m && *q == ' ')
                    q++, m--;
                while (m && (q[m - 1] == ' ' || q[m - 1] == '\r'))
                    m--;
                file_test = add_test(d, q, m, (kcs_srcloc){d->name, lineno, (size_t)(q - line) + 1},
                                     err);
                if (file_test < 0)
                    return (int)file_test;
            }
            continue;
        }
        if (!have_header) {
            d->header_line = lineno;
            int rc = header(d, line, len, err);
            if (rc)
                return rc;
            have_header = 1;
            if (file_test < 0 && d->test_col < 0) {
                kcs_error e2;
                file_test = infer_test(d, &e2);
            }
            continue;
        }
        int rc = row(d, line, len, lineno, d->test_col >= 0 ? -1 : file_test, err);
        if (rc)
            return rc;
    }
    if (!have_header)
        return kcs_error_set(err, KCS_ESCHEMA, (kcs_srcloc){d->name, lineno ? lineno : 1, 1},
                             "no header row: expected channel names such as body_roll_deg,toe_left_deg");
    if (d->nrows == 0)
        return kcs_error_set(err, KCS_ESCHEMA, (kcs_srcloc){d->name, d->header_line, 1},
                             "no data rows after the header");
    return KCS_OK;
}

int kcs_kcdata_parse(kcs_kcdata **out, const char *buf, size_t len, const char *name,
                     kcs_error *err)
{
    *out = NULL;
    kcs_kcdata *d = calloc(1, sizeof *d);
    char *copy = malloc(len + 1);
    if (!d || !copy) {
        free(d);
        free(copy);
        return kcs_error_set(err, KCS_ENOMEM, (kcs_srcloc){name, 0, 0}, "out of memory");
    }
    memcpy(copy, buf, len);
    copy[len] = '\0';
    d->name = name;
    d->buf = copy;
    d->len = len;
    int rc = parse_lines(d, err);
    if (rc) {
        kcs_kcdata_free(d);
        return rc;
    }
    *out = d;
    return KCS_OK;
}

int kcs_kcdata_load_file(kcs_kcdata **out, const char *path, kcs_error *err)
{
    *out = NULL;
    kcs_srcloc at = {path, 0, 0};
    FILE *f;
    /* A FIFO or a device is refused without blocking: reading never hangs. */
    if (kcs_fileio_open_input(&f, path, err) != KCS_OK)
        return KCS_EIO;
    char *buf = NULL;
    size_t len = 0;
    int rc = kcs_fileio__read_all(&buf, &len, f, MAX_FILE_BYTES);
    const int read_errno = errno;
    fclose(f);
    if (rc == KCS_ENOMEM)
        return kcs_error_set(err, KCS_ENOMEM, at, "out of memory");
    if (rc == KCS_EIO)
        return kcs_error_set(err, KCS_EIO, at, "cannot read: %s", strerror(read_errno));
    if (len == MAX_FILE_BYTES)
        rc = kcs_error_set(err, KCS_EIO, at, "file larger than %u MB", MAX_FILE_BYTES >> 20);
    else
        rc = kcs_kcdata_parse(out, buf, len, path, err);
    free(buf);
    return rc;
}

void kcs_kcdata_free(kcs_kcdata *d)
{
    if (!d)
        return;
    for (size_t k = 0; k < d->ncols; k++)
        free(d->cols[k].v);
    free(d->row_line);
    free(d->row_off);
    free(d->row_test);
    free(d->buf);
    free(d);
}

size_t kcs_kcdata_test_count(const kcs_kcdata *d) { return d->ntests; }
kcs_kc_test kcs_kcdata_test_kind(const kcs_kcdata *d, size_t i) { return d->test_kind[i]; }
const char *kcs_kcdata_test_label(const kcs_kcdata *d, size_t i) { return d->test_label[i]; }
size_t kcs_kcdata_row_count(const kcs_kcdata *d) { return d->nrows; }

size_t kcs_kcdata_find_test(const kcs_kcdata *d, const char *name)
{
    for (size_t t = 0; t < d->ntests; t++)
        if (strcmp(d->test_label[t], name) == 0)
            return t;
    kcs_kc_test kind;
    if (!test_kind_of(name, &kind))
        return (size_t)-1;
    size_t hit = (size_t)-1, count = 0;
    for (size_t t = 0; t < d->ntests; t++)
        if (d->test_kind[t] == kind) {
            hit = t;
            count++;
        }
    return count == 1 ? hit : (size_t)-1;
}

