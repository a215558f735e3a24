/* SPDX-License-Identifier: MIT */
/* kcsteer: reading TYDEX/ADAMS .tir property files (TeimOrbit syntax) into a kcs_tyre_mf. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../base/base.h"
#include "tyre_mf_priv.h"

static const struct {
    tir_section s;
    const char *name;
    double def;
    tir_dim dim;
    int mandatory;
} keys[K_COUNT] = {
#define X(s, n, d, k, m) {s, #n, d, k, m},
    KCS_TIR_KEYS
#undef X
};

static const struct {
    const char *name;
    tir_section s;
} sections[] = {
    {"UNITS", S_UNITS},
    {"MODEL", S_MODEL},
    {"DIMENSION", S_DIMENSION},
    {"OPERATING_CONDITIONS", S_OPERATING},
    {"VERTICAL", S_VERTICAL},
    {"SCALING_COEFFICIENTS", S_SCALING},
    {"LONGITUDINAL_COEFFICIENTS", S_LONGITUDINAL},
    {"LATERAL_COEFFICIENTS", S_LATERAL},
    {"ALIGNING_COEFFICIENTS", S_ALIGNING},
    /* Known sections a steady-state calculator does not need: read past silently. */
    {"MDI_HEADER", S_OTHER}, {"SHAPE", S_OTHER}, {"INERTIA", S_OTHER},
    {"STRUCTURAL", S_OTHER}, {"CONTACT_PATCH", S_OTHER},
    {"INFLATION_PRESSURE_RANGE", S_OTHER}, {"VERTICAL_FORCE_RANGE", S_OTHER},
    {"LONG_SLIP_RANGE", S_OTHER}, {"SLIP_ANGLE_RANGE", S_OTHER},
    {"INCLINATION_ANGLE_RANGE", S_OTHER}, {"OVERTURNING_COEFFICIENTS", S_OTHER},
    {"ROLLING_COEFFICIENTS", S_OTHER}, {"TURNSLIP_COEFFICIENTS", S_OTHER},
    {"BOTTOMING_CURVE", S_OTHER}, {"DEFLECTION_LOAD_CURVE", S_OTHER},
    {"TIRE_CONDITIONS", S_OTHER}, {"TYRE_CONDITIONS", S_OTHER},
};

/** Largest property file read, bytes (real files are 10-40 kB). */
#define TIR_MAX_BYTES (4u << 20)

typedef struct loc {
    size_t line, col;
} loc;

typedef struct ctx {
    const char *path;
    kcs_diag_list *diags, *warnings;
    kcs_tyre_mf *t;
    tir_section sec;
    const char *sec_name;
    char units[5][24];          ///< LENGTH FORCE ANGLE MASS TIME, upper case
    loc key_at[K_COUNT];        ///< where each key's value was (line 0: absent)
} ctx;

static kcs_srcloc at(const ctx *c, size_t line, size_t col)
{
    return (kcs_srcloc){c->path, line, col};
}

static const char *section_name(tir_section s)
{
    for (size_t i = 0; i < sizeof sections / sizeof sections[0]; i++)
        if (sections[i].s == s)
            return sections[i].name;
    return "";
}

/* Case-insensitive equality of s[0..n) with the upper-case word w. */
static int word_is(const char *s, size_t n, const char *w)
{
    if (strlen(w) != n)
        return 0;
    for (size_t i = 0; i < n; i++)
        if (toupper((unsigned char)s[i]) != w[i])
            return 0;
    return 1;
}

/* Where a comment starts ('$' or '!' outside quotes), or the end of the line. */
static size_t comment_start(const char *s, size_t n)
{
    char q = 0;
    for (size_t i = 0; i < n; i++) {
        if (q) {
            if (s[i] == q)
                q = 0;
        } else if (s[i] == '\'' || s[i] == '"') {
            q = s[i];
        } else if (s[i] == '$' || s[i] == '!') {
            return i;
        }
    }
    return n;
}

/* 1 when s[0..n) is whitespace-separated numbers only (a table row). */
static int numeric_row(const char *s, size_t n)
{
    char buf[512];
    if (n >= sizeof buf)
        return 0;
    memcpy(buf, s, n);
    buf[n] = '\0';
    char *p = buf;
    int any = 0;
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == ',')
            p++;
        if (!*p)
            return any;
        char *end;
        strtod(p, &end);
        if (end == p || (*end && *end != ' ' && *end != '\t' && *end != ','))
            return 0;
        p = end;
        any = 1;
    }
}

static void section_line(ctx *c, const char *s, size_t n, size_t line, size_t col)
{
    size_t e = 1;
    while (e < n && s[e] != ']')
        e++;
    const char *name = s + 1;
    size_t len = e - 1;
    for (size_t i = 0; i < sizeof sections / sizeof sections[0]; i++) {
        if (word_is(name, len, sections[i].name)) {
            c->sec = sections[i].s;
            c->sec_name = sections[i].name;
            return;
        }
    }
    c->sec = S_OTHER;
    c->sec_name = NULL;
    kcs_diag_add(c->warnings, KCS_OK, at(c, line, col), "unknown section [%.*s], skipped",
                 (int)len, name);
}

/* At most 40 bytes of @p s for a message, control and non-ASCII bytes as '?'. */
static void printable(char out[41], const char *s, size_t n)
{
    size_t m = n < 40 ? n : 40;
    for (size_t i = 0; i < m; i++)
        out[i] = s[i] >= 0x20 && s[i] < 0x7f ? s[i] : '?';
    out[m] = '\0';
}

/* The value's text: quoted (without the quotes) or a bare token. Returns -1 on error. */
static int value_text(ctx *c, const char *s, size_t n, size_t line, size_t col0, size_t *vb,
                      size_t *vl, int *quoted)
{
    size_t i = 0;
    while (i < n && (s[i] == ' ' || s[i] == '\t'))
        i++;
    if (i == n)
        return kcs_diag_add(c->diags, KCS_ESCHEMA, at(c, line, col0 + i), "no value after '='"),
               -1;
    *quoted = s[i] == '\'' || s[i] == '"';
    size_t b = i, e;
    char shown[41];
    if (*quoted) {
        e = i + 1;
        while (e < n && s[e] != s[i])
            e++;
        if (e == n)
            return kcs_diag_add(c->diags, KCS_ESCHEMA, at(c, line, col0 + i),
                                "unterminated string"),
                   -1;
        *vb = b + 1;
        *vl = e - b - 1;
        e++;
    } else {
        e = i;
        while (e < n && s[e] != ' ' && s[e] != '\t')
            e++;
        *vb = b;
        *vl = e - b;
    }
    while (e < n && (s[e] == ' ' || s[e] == '\t'))
        e++;
    if (e < n)
        return kcs_diag_add(c->diags, KCS_ESCHEMA, at(c, line, col0 + e),
                            "unexpected text after the value: '%s'",
                            (printable(shown, s + e, n - e), shown)),
               -1;
    return 0;
}

static int find_key(tir_section s, const char *name, size_t len)
{
    for (int k = 0; k < K_COUNT; k++)
        if (keys[k].s == s && word_is(name, len, keys[k].name))
            return k;
    return -1;
}

static void store_string(ctx *c, int k, const char *v, size_t n)
{
    char up[24];
    size_t m = n < sizeof up - 1 ? n : sizeof up - 1;
    for (size_t i = 0; i < m; i++)
        up[i] = (char)toupper((unsigned char)v[i]);
    up[m] = '\0';
    static const int unit_keys[5] = {K_LENGTH, K_FORCE, K_ANGLE, K_MASS, K_TIME};
    for (int u = 0; u < 5; u++)
        if (k == unit_keys[u]) /* as written, for the message; compared case-blind */
            snprintf(c->units[u], sizeof c->units[u], "%.*s", (int)(n < 23 ? n : 23), v);
    if (k == K_TYRESIDE)
        snprintf(c->t->side, sizeof c->t->side, "%s", up);
    if (k == K_PROPERTY_FILE_FORMAT)
        snprintf(c->t->format, sizeof c->t->format, "%s", up);
}

static void key_line(ctx *c, const char *s, size_t n, size_t line, size_t col)
{
    size_t e = 0;
    while (e < n && (isalnum((unsigned char)s[e]) || s[e] == '_'))
        e++;
    size_t eq = e;
    while (eq < n && (s[eq] == ' ' || s[eq] == '\t'))
        eq++;
    if (e == 0 || eq == n || s[eq] != '=') {
        char shown[41];
        printable(shown, s, n);
        kcs_diag_add(c->diags, KCS_ESCHEMA, at(c, line, col),
                     "cannot read '%s': expected NAME = value, a [SECTION] or a table row", shown);
        return;
    }
    size_t vb, vl;
    int quoted;
    if (value_text(c, s + eq + 1, n - eq - 1, line, col + eq + 1, &vb, &vl, &quoted))
        return;
    const char *v = s + eq + 1 + vb;
    const size_t vcol = col + eq + 1 + vb - (quoted ? 1 : 0);
    if (c->sec == S_NONE) {
        kcs_diag_add(c->warnings, KCS_OK, at(c, line, col), "%.*s outside a section, ignored",
                     (int)e, s);
        return;
    }
    if (c->sec == S_OTHER)
        return;
    int k = find_key(c->sec, s, e);
    if (k < 0) {
        kcs_diag_add(c->warnings, KCS_OK, at(c, line, col), "unknown key %.*s in [%s], ignored",
                     (int)e, s, c->sec_name);
        return;
    }
    if (c->key_at[k].line) {
        kcs_diag_add(c->diags, KCS_ESCHEMA, at(c, line, col),
                     "duplicate key %s in [%s] (first at line %zu)", keys[k].name, c->sec_name,
                     c->key_at[k].line);
        return;
    }
    c->key_at[k] = (loc){line, vcol};
    if (keys[k].dim == D_STRING) {
        store_string(c, k, v, vl);
        c->t->given[k] = 1;
        return;
    }
    char buf[64];
    double x = NAN;
    if (!quoted && vl < sizeof buf) {
        memcpy(buf, v, vl);
        buf[vl] = '\0';
        char *end;
        errno = 0;
        x = strtod(buf, &end);
        if (*end || end == buf)
            x = NAN;
    }
    if (!isfinite(x)) {
        char shown[41];
        printable(shown, v, vl);
        kcs_diag_add(c->diags, KCS_ESCHEMA, at(c, line, vcol), "%s = '%s' is not a finite number",
                     keys[k].name, shown);
        return;
    }
    c->t->p[k] = x;
    c->t->given[k] = 1;
}

static void parse_line(ctx *c, const char *s, size_t n, size_t line)
{
    size_t i = 0;
    while (i < n && (s[i] == ' ' || s[i] == '\t'))
        i++;
    n = comment_start(s, n);
    while (n > i && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r'))
        n--;
    if (n <= i)
        return;
    const char *p = s + i;
    const size_t len = n - i, col = i + 1;
    if (p[0] == '[')
        section_line(c, p, len, line, col);
    else if (p[0] == '(' || p[0] == '{' || numeric_row(p, len))
        return; /* sub-block titles, table headers and rows: tables are not used */
    else
        key_line(c, p, len, line, col);
}

/* Factor to SI of a [UNITS] entry, or 0 when kcsteer cannot convert it. */
static double unit_factor(int u, const char *name)
{
    static const struct {
        int u;
        const char *name;
        double f;
    } t[] = {
        {0, "METER", 1}, {0, "METERS", 1}, {0, "METRE", 1}, {0, "M", 1}, {0, "MM", 1e-3},
        {0, "MILLIMETER", 1e-3}, {0, "CM", 1e-2}, {0, "CENTIMETER", 1e-2}, {0, "KM", 1e3},
        {1, "NEWTON", 1}, {1, "N", 1}, {1, "KN", 1e3}, {1, "KILONEWTON", 1e3},
        {2, "RADIAN", 1}, {2, "RADIANS", 1}, {2, "RAD", 1},
        {3, "KG", 1}, {3, "KILOGRAM", 1}, {3, "GRAM", 1e-3}, {3, "G", 1e-3}, {3, "TONNE", 1e3},
        {4, "SECOND", 1}, {4, "SECONDS", 1}, {4, "SEC", 1}, {4, "S", 1}, {4, "MILLI", 1e-3},
        {4, "MILLISECOND", 1e-3},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
        if (t[i].u == u && word_is(name, strlen(name), t[i].name))
            return t[i].f;
    return 0.0;
}

static int convert_units(ctx *c, double f[5])
{
    static const int unit_keys[5] = {K_LENGTH, K_FORCE, K_ANGLE, K_MASS, K_TIME};
    static const char *accepted[5] = {
        "'meter', 'mm', 'cm' or 'km'", "'newton' or 'kN'",
        "'radian' (the Magic Formula coefficients are per radian)", "'kg' or 'gram'",
        "'second' or 'milli'"};
    int rc = KCS_OK;
    for (int u = 0; u < 5; u++) {
        f[u] = 1.0;
        if (!c->t->given[unit_keys[u]])
            continue; /* absent: SI, as MFeval assumes */
        f[u] = unit_factor(u, c->units[u]);
        if (f[u] == 0.0) {
            loc l = c->key_at[unit_keys[u]];
            rc = kcs_diag_add(c->diags, KCS_ESCHEMA, at(c, l.line, l.col),
                              "[UNITS] %s = '%s' cannot be converted: kcsteer reads %s",
                              keys[unit_keys[u]].name, c->units[u], accepted[u]);
        }
    }
    return rc;
}

static int route_version(ctx *c)
{
    kcs_tyre_mf *t = c->t;
    static const char supported[] = "kcsteer reads MF 5.2 (FITTYP 5, 6, 21 or 52, or "
                                    "PROPERTY_FILE_FORMAT 'PAC2002' or 'MF_05' without FITTYP) "
                                    "and MF 6.1 (FITTYP 61 or 62)";
    if (t->given[K_FITTYP]) {
        const double f = t->p[K_FITTYP];
        t->fittyp = (int)f;
        if (f == 5 || f == 6 || f == 21 || f == 52)
            t->version = KCS_MF_52;
        else if (f == 61 || f == 62)
            t->version = KCS_MF_61;
        else {
            loc l = c->key_at[K_FITTYP];
            return kcs_diag_add(c->diags, KCS_ESCHEMA, at(c, l.line, l.col),
                                "FITTYP = %g is not supported: %s", f, supported);
        }
        return KCS_OK;
    }
    if (strcmp(t->format, "PAC2002") == 0 || strcmp(t->format, "MF_05") == 0) {
        t->version = KCS_MF_52;
        return KCS_OK;
    }
    return kcs_diag_add(c->diags, KCS_ESCHEMA, at(c, 0, 0),
                        "no FITTYP in [MODEL] and PROPERTY_FILE_FORMAT is not 'PAC2002' or "
                        "'MF_05', so the Magic Formula version is unknown: %s",
                        supported);
}

static int check_mandatory(ctx *c)
{
    char list[512] = "";
    size_t used = 0, missing = 0;
    for (int k = 0; k < K_COUNT; k++) {
        if (!keys[k].mandatory || c->t->given[k])
            continue;
        int w = snprintf(list + used, sizeof list - used, "%s%s ([%s])", missing ? ", " : "",
                         keys[k].name, section_name(keys[k].s));
        if (w > 0 && (size_t)w < sizeof list - used)
            used += (size_t)w;
        missing++;
    }
    if (!missing)
        return KCS_OK;
    return kcs_diag_add(c->diags, KCS_ESCHEMA, at(c, 0, 0), "missing mandatory %s: %s",
                        missing == 1 ? "coefficient" : "coefficients", list);
}

static int finish(ctx *c)
{
    kcs_tyre_mf *t = c->t;
    double f[5];
    int rc = convert_units(c, f);
    int rv = route_version(c);
    int rm = check_mandatory(c);
    if (rc || rv || rm)
        return KCS_ESCHEMA;
    const double len = f[0], force = f[1], tm = f[4];
    for (int k = 0; k < K_COUNT; k++) {
        switch (keys[k].dim) {
        case D_LENGTH: t->p[k] *= len; break;
        case D_FORCE: t->p[k] *= force; break;
        case D_PRESSURE: t->p[k] *= force / (len * len); break;
        case D_SPEED: t->p[k] *= len / tm; break;
        case D_STRING:
        case D_NONE:
        default: break;
        }
    }
    static const int positive[] = {K_FNOMIN, K_UNLOADED_RADIUS};
    for (size_t i = 0; i < 2; i++) {
        int k = positive[i];
        if (!(t->p[k] > 0.0)) {
            loc l = c->key_at[k];
            rc = kcs_diag_add(c->diags, KCS_ESCHEMA, at(c, l.line, l.col),
                              "%s = %g %s: must be > 0", keys[k].name, t->p[k],
                              k == K_FNOMIN ? "N" : "m");
        }
    }
    if (t->given[K_NOMPRES] && !(t->p[K_NOMPRES] > 0.0)) {
        loc l = c->key_at[K_NOMPRES];
        rc = kcs_diag_add(c->diags, KCS_ESCHEMA, at(c, l.line, l.col),
                          "NOMPRES = %g Pa: must be > 0 (the pressure terms divide by it)",
                          t->p[K_NOMPRES]);
    }
    return rc ? KCS_ESCHEMA : KCS_OK;
}

static int read_all(const char *path, char **buf, size_t *len, kcs_diag_list *diags)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return kcs_diag_add(diags, KCS_EIO, (kcs_srcloc){path, 0, 0}, "cannot open: %s",
                            strerror(errno));
    char *b = malloc(TIR_MAX_BYTES + 1);
    if (!b) {
        fclose(f);
        return kcs_diag_add(diags, KCS_ENOMEM, (kcs_srcloc){path, 0, 0}, "out of memory");
    }
    size_t n = fread(b, 1, TIR_MAX_BYTES + 1, f);
    int bad = ferror(f);
    fclose(f);
    if (bad || n > TIR_MAX_BYTES) {
        free(b);
        return kcs_diag_add(diags, KCS_EIO, (kcs_srcloc){path, 0, 0},
                            bad ? "cannot read the file" : "larger than %u MiB: not a property file",
                            TIR_MAX_BYTES >> 20);
    }
    b[n] = '\0';
    const char *nul = memchr(b, '\0', n);
    if (nul) {
        size_t line = 1, col = 1;
        for (const char *q = b; q < nul; q++, col++)
            if (*q == '\n')
                line++, col = 0;
        free(b);
        return kcs_diag_add(diags, KCS_ESCHEMA, (kcs_srcloc){path, line, col},
                            "a NUL byte: not a text property file");
    }
    *buf = b;
    *len = n;
    return KCS_OK;
}

static int load_tir(kcs_tyre_mf **out, const char *path, kcs_diag_list *diags,
                    kcs_diag_list *warnings)
{
    char *buf = NULL;
    size_t len = 0;
    int rc = read_all(path, &buf, &len, diags);
    if (rc)
        return rc;
    kcs_tyre_mf *t = calloc(1, sizeof *t);
    ctx *c = calloc(1, sizeof *c);
    if (!t || !c) {
        free(t);
        free(c);
        free(buf);
        return kcs_diag_add(diags, KCS_ENOMEM, (kcs_srcloc){path, 0, 0}, "out of memory");
    }
    for (int k = 0; k < K_COUNT; k++)
        t->p[k] = keys[k].def;
    *c = (ctx){.path = path, .diags = diags, .warnings = warnings, .t = t, .sec = S_NONE};
    const size_t before = diags->count + diags->dropped;
    size_t line = 1;
    for (size_t i = 0; i < len;) {
        size_t e = i;
        while (e < len && buf[e] != '\n')
            e++;
        parse_line(c, buf + i, e - i, line);
        i = e + 1;
        line++;
    }
    free(buf);
    const int errs = diags->count + diags->dropped > before;
    if (!errs && finish(c) == KCS_OK) {
        free(c);
        *out = t;
        return KCS_OK;
    }
    free(c);
    free(t);
    return KCS_ESCHEMA;
}

int kcs_tyre_mf_load(kcs_tyre_mf **out, const char *path, kcs_diag_list *diags,
                     kcs_diag_list *warnings)
{
    *out = NULL;
    if (diags)
        return load_tir(out, path, diags, warnings);
    kcs_diag_list local;
    kcs_diag_init(&local);
    int rc = load_tir(out, path, &local, warnings);
    kcs_diag_dispose(&local);
    return rc;
}
