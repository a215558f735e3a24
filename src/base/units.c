/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: unit expressions and quantities ("77.85 kN/rad").
 *
 * Grammar (whitespace between tokens is ignored):
 *   expr   := group { ('*' | '·') group | '/' group }
 *   group  := factor { factor }            -- juxtaposition: "100Nm", "kg m^2"
 *   factor := ( number | symbol | '(' expr ')' ) [ '^' ['+'|'-'] digits | '²' | '³' ]
 * '/' divides by one group, so "deg/100Nm" is deg/(100 N m) and "N*m/deg" is
 * (N m)/deg. Symbols are looked up whole ("Nm" is one symbol, N*m).
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/units.h>

#include "base.h"

#define PI 3.14159265358979323846

typedef struct symbol {
    const char *name;
    double scale;
    kcs_dim dim;
} symbol;

/* Dimensions: {mass, length, time, angle}. */
#define D_NONE {0, 0, 0, 0}
#define D_MASS {1, 0, 0, 0}
#define D_LEN {0, 1, 0, 0}
#define D_TIME {0, 0, 1, 0}
#define D_ANGLE {0, 0, 0, 1}
#define D_ACCEL {0, 1, -2, 0}
#define D_FORCE {1, 1, -2, 0}
#define D_MOMENT {1, 2, -2, 0}
#define D_PRESSURE {1, -1, -2, 0}
#define D_FREQ {0, 0, -1, 0}

static const symbol symbols[] = {
    {"m", 1.0, D_LEN},
    {"mm", 1e-3, D_LEN},
    {"cm", 1e-2, D_LEN},
    {"km", 1e3, D_LEN},
    {"kg", 1.0, D_MASS},
    {"t", 1e3, D_MASS},
    {"g", KCS_G_MPS2, D_ACCEL}, /* standard gravity, never gram */
    {"N", 1.0, D_FORCE},
    {"kN", 1e3, D_FORCE},
    {"Nm", 1.0, D_MOMENT},
    {"kNm", 1e3, D_MOMENT},
    {"Nmm", 1e-3, D_MOMENT},
    {"rad", 1.0, D_ANGLE},
    {"mrad", 1e-3, D_ANGLE},
    {"deg", PI / 180.0, D_ANGLE},
    {"\xc2\xb0", PI / 180.0, D_ANGLE}, /* ° */
    {"rev", 2.0 * PI, D_ANGLE},
    {"%", 0.01, D_NONE},
    {"s", 1.0, D_TIME},
    {"ms", 1e-3, D_TIME},
    {"min", 60.0, D_TIME},
    {"h", 3600.0, D_TIME},
    {"Hz", 1.0, D_FREQ},
    {"Pa", 1.0, D_PRESSURE},
    {"kPa", 1e3, D_PRESSURE},
    {"MPa", 1e6, D_PRESSURE},
    {"GPa", 1e9, D_PRESSURE},
    {"bar", 1e5, D_PRESSURE},
};

typedef struct lexer {
    const char *s;
    size_t len;
    size_t pos;
    size_t err_pos;
    kcs_error *err;
    int failed;
} lexer;

static kcs_dim dim_add(kcs_dim a, kcs_dim b, int sign)
{
    kcs_dim d = {(signed char)(a.mass + sign * b.mass), (signed char)(a.length + sign * b.length),
                 (signed char)(a.time + sign * b.time), (signed char)(a.angle + sign * b.angle)};
    return d;
}

static kcs_dim dim_scale(kcs_dim a, int n)
{
    kcs_dim d = {(signed char)(a.mass * n), (signed char)(a.length * n), (signed char)(a.time * n),
                 (signed char)(a.angle * n)};
    return d;
}

int kcs_dim_equal(kcs_dim a, kcs_dim b)
{
    return a.mass == b.mass && a.length == b.length && a.time == b.time && a.angle == b.angle;
}

static int fail(lexer *lx, size_t pos, const char *fmt, ...) KCS_PRINTF(3, 4);

static int fail(lexer *lx, size_t pos, const char *fmt, ...)
{
    if (!lx->failed) {
        lx->failed = 1;
        lx->err_pos = pos;
        if (lx->err) {
            va_list ap;
            va_start(ap, fmt);
            vsnprintf(lx->err->message, sizeof lx->err->message, fmt, ap);
            va_end(ap);
            lx->err->code = KCS_ESCHEMA;
            lx->err->where = (kcs_srcloc){0};
            lx->err->note[0] = '\0';
            lx->err->backend_status = 0;
        }
    }
    return KCS_ESCHEMA;
}

/* Bytes of the UTF-8 character at @p pos, to quote it whole in a message, never past the
 * end: the text is not NUL-terminated (a lead byte at the very end once read beyond it). */
static int char_len(const lexer *lx, size_t pos)
{
    unsigned char lead = (unsigned char)lx->s[pos];
    size_t n = lead >= 0xf0 ? 4 : lead >= 0xe0 ? 3 : lead >= 0xc0 ? 2 : 1;
    return (int)(n < lx->len - pos ? n : lx->len - pos);
}

static void skip_ws(lexer *lx)
{
    while (lx->pos < lx->len && (lx->s[lx->pos] == ' ' || lx->s[lx->pos] == '\t'))
        lx->pos++;
}

static int peek(lexer *lx, const char *tok)
{
    size_t n = strlen(tok);
    return lx->pos + n <= lx->len && memcmp(lx->s + lx->pos, tok, n) == 0;
}

static int is_symbol_byte(unsigned char c)
{
    return isalpha(c) || c == '%';
}

static int parse_expr(lexer *lx, kcs_unit *out, int depth);

static int parse_factor(lexer *lx, kcs_unit *out, int depth)
{
    skip_ws(lx);
    size_t start = lx->pos;
    if (lx->pos >= lx->len)
        return fail(lx, start, "missing unit after an operator");
    unsigned char c = (unsigned char)lx->s[lx->pos];
    if (c == '(') {
        lx->pos++;
        if (parse_expr(lx, out, depth + 1))
            return KCS_ESCHEMA;
        skip_ws(lx);
        if (!peek(lx, ")"))
            return fail(lx, lx->pos, "missing ')' in unit");
        lx->pos++;
    } else if (isdigit(c) || c == '.') {
        char buf[64];
        size_t n = 0;
        while (lx->pos < lx->len && n < sizeof buf - 1 &&
               (isdigit((unsigned char)lx->s[lx->pos]) || lx->s[lx->pos] == '.'))
            buf[n++] = lx->s[lx->pos++];
        buf[n] = '\0';
        char *end;
        double v = strtod(buf, &end);
        if (*end || !(v > 0.0) || !isfinite(v))
            return fail(lx, start, "bad number '%.*s' in unit", (int)(lx->pos - start),
                        lx->s + start);
        out->scale = v;
        out->dim = (kcs_dim)D_NONE;
    } else if (is_symbol_byte(c) || peek(lx, "\xc2\xb0")) {
        if (peek(lx, "\xc2\xb0"))
            lx->pos += 2;
        else
            while (lx->pos < lx->len && is_symbol_byte((unsigned char)lx->s[lx->pos]))
                lx->pos++;
        size_t n = lx->pos - start;
        const symbol *found = NULL;
        for (size_t i = 0; i < sizeof symbols / sizeof symbols[0]; i++)
            if (strlen(symbols[i].name) == n && memcmp(symbols[i].name, lx->s + start, n) == 0)
                found = &symbols[i];
        if (!found)
            return fail(lx, start, "unknown unit '%.*s'", (int)n, lx->s + start);
        out->scale = found->scale;
        out->dim = found->dim;
    } else {
        return fail(lx, start, "unexpected '%.*s' in unit", char_len(lx, start), lx->s + start);
    }
    /* Optional exponent. */
    int expo = 1;
    if (peek(lx, "^")) {
        lx->pos++;
        int sign = 1;
        if (peek(lx, "-")) {
            sign = -1;
            lx->pos++;
        } else if (peek(lx, "+")) {
            lx->pos++;
        }
        size_t ds = lx->pos;
        int v = 0;
        while (lx->pos < lx->len && isdigit((unsigned char)lx->s[lx->pos]) && v < 100)
            v = v * 10 + (lx->s[lx->pos++] - '0');
        if (lx->pos == ds || v > 9)
            return fail(lx, ds, "bad exponent in unit");
        expo = sign * v;
    } else if (peek(lx, "\xc2\xb2")) {
        lx->pos += 2;
        expo = 2;
    } else if (peek(lx, "\xc2\xb3")) {
        lx->pos += 2;
        expo = 3;
    }
    if (expo != 1) {
        out->scale = pow(out->scale, expo);
        out->dim = dim_scale(out->dim, expo);
    }
    return KCS_OK;
}

static int starts_factor(lexer *lx)
{
    skip_ws(lx);
    if (lx->pos >= lx->len)
        return 0;
    unsigned char c = (unsigned char)lx->s[lx->pos];
    return c == '(' || isdigit(c) || c == '.' || is_symbol_byte(c) || peek(lx, "\xc2\xb0");
}

static int parse_group(lexer *lx, kcs_unit *out, int depth)
{
    if (parse_factor(lx, out, depth))
        return KCS_ESCHEMA;
    while (starts_factor(lx)) {
        kcs_unit f;
        if (parse_factor(lx, &f, depth))
            return KCS_ESCHEMA;
        out->scale *= f.scale;
        out->dim = dim_add(out->dim, f.dim, 1);
    }
    return KCS_OK;
}

static int parse_expr(lexer *lx, kcs_unit *out, int depth)
{
    if (depth > 8)
        return fail(lx, lx->pos, "unit nested too deeply");
    if (parse_group(lx, out, depth))
        return KCS_ESCHEMA;
    for (;;) {
        skip_ws(lx);
        int sign;
        if (peek(lx, "*")) {
            lx->pos += 1;
            sign = 1;
        } else if (peek(lx, "\xc2\xb7")) { /* · */
            lx->pos += 2;
            sign = 1;
        } else if (peek(lx, "/")) {
            lx->pos += 1;
            sign = -1;
        } else {
            return KCS_OK;
        }
        kcs_unit g;
        if (parse_group(lx, &g, depth))
            return KCS_ESCHEMA;
        out->scale = sign > 0 ? out->scale * g.scale : out->scale / g.scale;
        out->dim = dim_add(out->dim, g.dim, sign);
    }
}

int kcs_unit_parse(kcs_unit *out, const char *text, size_t len, size_t *err_pos, kcs_error *err)
{
    lexer lx = {text, len, 0, 0, err, 0};
    kcs_unit u = {1.0, D_NONE};
    int rc = parse_expr(&lx, &u, 0);
    if (rc == KCS_OK) {
        skip_ws(&lx);
        if (lx.pos < lx.len)
            rc = fail(&lx, lx.pos, "unexpected '%.*s' in unit", char_len(&lx, lx.pos), text + lx.pos);
    }
    if (rc) {
        if (err_pos)
            *err_pos = lx.err_pos;
        return rc;
    }
    *out = u;
    return KCS_OK;
}

static void append(char *buf, size_t size, size_t *n, const char *s)
{
    size_t l = strlen(s);
    if (*n + l + 1 <= size) {
        memcpy(buf + *n, s, l + 1);
        *n += l;
    }
}

void kcs_dim_format(kcs_dim d, char *buf, size_t size)
{
    if (!size)
        return;
    buf[0] = '\0';
    int force = 0;
    /* Fold kg*m/s^2 into N on either side of the bar, so that deg/kN reads rad/N. */
    if ((d.mass > 0 && d.time <= -2 * d.mass) || (d.mass < 0 && d.time >= -2 * d.mass)) {
        force = d.mass;
        d.length = (signed char)(d.length - force);
        d.time = (signed char)(d.time + 2 * force);
        d.mass = 0;
    }
    struct { const char *name; int e; } parts[] = {
        {"N", force}, {"kg", d.mass}, {"m", d.length}, {"s", d.time}, {"rad", d.angle}};
    size_t n = 0, nparts = sizeof parts / sizeof parts[0];
    int num = 0, den = 0;
    for (size_t i = 0; i < nparts; i++) {
        if (parts[i].e > 0)
            num++;
        if (parts[i].e < 0)
            den++;
    }
    char tmp[32];
    if (!num)
        append(buf, size, &n, "1");
    for (size_t i = 0, k = 0; i < nparts; i++) {
        if (parts[i].e <= 0)
            continue;
        if (k++)
            append(buf, size, &n, "*");
        if (parts[i].e == 1)
            snprintf(tmp, sizeof tmp, "%s", parts[i].name);
        else
            snprintf(tmp, sizeof tmp, "%s^%d", parts[i].name, parts[i].e);
        append(buf, size, &n, tmp);
    }
    if (den) {
        append(buf, size, &n, den > 1 ? "/(" : "/");
        for (size_t i = 0, k = 0; i < nparts; i++) {
            if (parts[i].e >= 0)
                continue;
            if (k++)
                append(buf, size, &n, "*");
            if (parts[i].e == -1)
                snprintf(tmp, sizeof tmp, "%s", parts[i].name);
            else
                snprintf(tmp, sizeof tmp, "%s^%d", parts[i].name, -parts[i].e);
            append(buf, size, &n, tmp);
        }
        if (den > 1)
            append(buf, size, &n, ")");
    }
}

/* "nan", "-inf", ".inf", "Infinity"...: the spellings strtod or YAML give non-finite values. */
static int is_nonfinite_word(const char *s, size_t n)
{
    if (n && (s[0] == '+' || s[0] == '-')) {
        s++;
        n--;
    }
    if (n && s[0] == '.') {
        s++;
        n--;
    }
    static const char *words[] = {"nan", "inf", "infinity"};
    for (size_t i = 0; i < 3; i++) {
        size_t l = strlen(words[i]);
        if (n >= l) {
            size_t k = 0;
            while (k < l && tolower((unsigned char)s[k]) == words[i][k])
                k++;
            if (k == l && (n == l || !isalpha((unsigned char)s[l])))
                return 1;
        }
    }
    return 0;
}

int kcs_quantity_parse(double *si_out, kcs_dim *dim_out, const char *text,
                       const char *default_unit, size_t *err_col, kcs_error *err)
{
    const char *s = text;
    size_t len = strlen(text), i = 0;
    size_t dummy;
    if (!err_col)
        err_col = &dummy;
    *err_col = 0;
    while (i < len && isspace((unsigned char)s[i]))
        i++;
    size_t start = i;
    if (is_nonfinite_word(s + i, len - i))
        return kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                             "non-finite number '%s': a finite value is required", text);
    if (i < len && (s[i] == '+' || s[i] == '-'))
        i++;
    if (i + 1 < len && s[i] == '0' && (s[i + 1] == 'x' || s[i + 1] == 'X'))
        return kcs_error_set(err, KCS_ESCHEMA, (kcs_srcloc){0},
                             "hexadecimal number '%s' is not accepted: write it in decimal", text);
    size_t digits = 0;
    while (i < len && isdigit((unsigned char)s[i])) {
        i++;
        digits++;
    }
    if (i < len && s[i] == '.') {
        i++;
        while (i < len && isdigit((unsigned char)s[i])) {
            i++;
            digits++;
        }
    }
    if (!digits)
        return kcs_error_set(err, KCS_ESCHEMA, (kcs_srcloc){0},
                             "expected a number, got '%s'", text);
    if (i < len && (s[i] == 'e' || s[i] == 'E')) {
        size_t j = i + 1;
        if (j < len && (s[j] == '+' || s[j] == '-'))
            j++;
        if (j < len && isdigit((unsigned char)s[j])) {
            while (j < len && isdigit((unsigned char)s[j]))
                j++;
            i = j;
        }
    }
    if (i < len && s[i] == '.') { /* "1..2", "1.2.3": not a number followed by ".2" */
        *err_col = i;
        return kcs_error_set(err, KCS_ESCHEMA, (kcs_srcloc){0},
                             "expected a number, got '%s'", text);
    }
    char num[128];
    size_t nlen = i - start;
    if (nlen >= sizeof num)
        return kcs_error_set(err, KCS_ESCHEMA, (kcs_srcloc){0}, "number too long (%zu digits)",
                             nlen);
    memcpy(num, s + start, nlen);
    num[nlen] = '\0';
    errno = 0;
    double v = strtod(num, NULL);
    if (!isfinite(v))
        return kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                             "number '%s' is out of range (not finite)", num);
    /* A non-zero number that parses to 0 or to a subnormal has lost its digits: refuse it
     * rather than silently use a different value. */
    if (fpclassify(v) == FP_SUBNORMAL || (v == 0.0 && strpbrk(num, "123456789") &&
                                          strpbrk(num, "eE") &&
                                          strpbrk(num, "123456789") < strpbrk(num, "eE")))
        return kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                             "number '%s' is too small to represent (underflow)", num);
    /* Unit part, if any. */
    size_t us = i;
    while (us < len && isspace((unsigned char)s[us]))
        us++;
    size_t ue = len;
    while (ue > us && isspace((unsigned char)s[ue - 1]))
        ue--;
    kcs_unit u = {1.0, D_NONE};
    if (ue > us) {
        size_t pos = 0;
        if (kcs_unit_parse(&u, s + us, ue - us, &pos, err)) {
            *err_col = us + pos;
            return KCS_ESCHEMA;
        }
    } else if (default_unit) {
        if (kcs_unit_parse(&u, default_unit, strlen(default_unit), NULL, err))
            return KCS_EINVAL;
        /* A bare speed is ambiguous (`at_speed: 120` meant km/h was read as m/s): only 0,
         * the same in every unit, may go without one. */
        static const kcs_dim speed = {0, 1, -1, 0};
        if (kcs_dim_equal(u.dim, speed) && v != 0.0) {
            *err_col = start;
            return kcs_error_set(err, KCS_ESCHEMA, (kcs_srcloc){0},
                                 "a speed needs a unit: write %s km/h or %.3g m/s", num, v / 3.6);
        }
    }
    double si = v * u.scale;
    if (fpclassify(si) == FP_SUBNORMAL || (si == 0.0 && v != 0.0))
        return kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                             "value '%s' is too small to represent in SI units (underflow)", text);
    if (!isfinite(si))
        return kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                             "value '%s' is out of range (not finite)", text);
    *si_out = si;
    if (dim_out)
        *dim_out = u.dim;
    return KCS_OK;
}

int kcs_quantity_parse_as(double *si_out, const char *text, const char *default_unit,
                          size_t *err_col, kcs_error *err)
{
    kcs_dim got;
    double v;
    int rc = kcs_quantity_parse(&v, &got, text, default_unit, err_col, err);
    if (rc)
        return rc;
    kcs_unit want = {1.0, D_NONE};
    if (default_unit && kcs_unit_parse(&want, default_unit, strlen(default_unit), NULL, err))
        return KCS_EINVAL;
    if (!kcs_dim_equal(got, want.dim)) {
        if (err_col) {
            /* Point at the unit text. */
            const char *p = text;
            while (isspace((unsigned char)*p))
                p++;
            while (*p && (isdigit((unsigned char)*p) || strchr("+-.eE", *p)))
                p++;
            while (*p == ' ')
                p++;
            *err_col = (size_t)(p - text);
        }
        char why[200];
        kcs_units__mismatch(why, sizeof why, want.dim, default_unit, got);
        return kcs_error_set(err, KCS_ESCHEMA, (kcs_srcloc){0}, "wrong unit in '%s': %s", text,
                             why);
    }
    *si_out = v;
    return KCS_OK;
}

const char *kcs_units__skip_number(const char *t)
{
    const char *p = t;
    while (*p == ' ' || *p == '\t')
        p++;
    if (*p == '+' || *p == '-')
        p++;
    while ((*p >= '0' && *p <= '9') || *p == '.')
        p++;
    if ((*p == 'e' || *p == 'E') && ((p[1] >= '0' && p[1] <= '9') ||
                                     ((p[1] == '+' || p[1] == '-') && p[2] >= '0' && p[2] <= '9'))) {
        p += 2;
        while (*p >= '0' && *p <= '9')
            p++;
    }
    return p;
}

void kcs_units__mismatch(char *buf, size_t size, kcs_dim want, const char *example, kcs_dim got)
{
    char w[64], g[64];
    kcs_dim_format(want, w, sizeof w);
    kcs_dim_format(got, g, sizeof g);
    static const kcs_dim none = D_NONE;
    if (kcs_dim_equal(want, none))
        snprintf(buf, size, "expected a dimensionless number, got %s", g);
    else if (example && example[0] && strcmp(example, w) != 0)
        snprintf(buf, size, "expected %s such as %s, got %s", w, example, g);
    else
        snprintf(buf, size, "expected %s, got %s", w, g);
}
