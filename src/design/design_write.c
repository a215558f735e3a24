/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: kcs_vehicle -> design file, the inverse of design_yaml.c and design.c.
 *
 * Exactness. The loader reads "N unit" as strtod(N) * scale(unit) (units.c). That
 * product is rounded, and when ulp(N) * scale > ulp(x) it steps over some doubles: about
 * 1 value in 10 with full-precision digits (an optimiser's) has no N in deg/kN at all.
 * For every value the writer formats x / scale and its next doubles with the shortest
 * round-trip formatter, parses each text with the loader's own kcs_quantity_parse()
 * and keeps the shortest text that gives x back (usually what the user typed: "0.03
 * deg/kN"). When none does, the value is written in its SI unit, whose scale is 1, and
 * a comment gives it in the default unit.
 *
 * Which keys. A node is written when its file gave it (and its value is still valid)
 * or when the model's value is not the "not given" marker; alternatives are chosen
 * from the model the way design.c's rules and the calculations read them, so that no
 * pair the loader refuses together is ever written (docs/design-format.md, "Writing
 * designs").
 *
 * The output is block YAML, two spaces per level, in schema order; lists are flow
 * sequences of bare numbers in the default unit (the unit as a trailing comment),
 * the valve family a block sequence of flow mappings, strings double-quoted.
 */
#include <errno.h>
#include <fcntl.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <kcsteer/design_write.h>
#include <kcsteer/fileio.h>
#include <kcsteer/units.h>

#include "../base/base.h"
#include "design_priv.h"

#define NONE ((size_t)-1)

/* Doubles tried on each side of x / scale. The loader's product maps at most a few
 * neighbouring doubles to x (ulp(N) * scale is between half and twice ulp(x)); when any
 * does, x / scale is one of them, and a neighbour may have a shorter decimal (the 0.03
 * that the user typed). The rest is margin. */
#define NEIGHBOURS 4

/* Cornering and camber stiffness given per N of load: written in the unit of c1. */
static const char COEFF_UNIT[] = "1/deg", COEFF_SI[] = "1/rad";

/* ------------------------------------------------------------------------------------------ */
/* Shortest round-trip decimal. */

static int same_double(double a, double b)
{
    return a == b && !signbit(a) == !signbit(b);
}

int kcs_design_format_double(char *buf, size_t size, double x)
{
    if (isnan(x))
        return snprintf(buf, size, "nan");
    if (isinf(x))
        return snprintf(buf, size, "%s", x < 0.0 ? "-inf" : "inf");
    /* The fewest significant digits that read back; 17 always do for a binary64. */
    char e[40];
    int p = 1;
    for (; p < 17; p++) {
        snprintf(e, sizeof e, "%.*e", p - 1, x);
        if (same_double(strtod(e, NULL), x))
            break;
    }
    if (p == 17)
        snprintf(e, sizeof e, "%.16e", x);
    char *mark = strchr(e, 'e');
    const int exp10 = atoi(mark + 1);
    char out[48];
    int plain = exp10 >= -4 && exp10 < 15;
    if (plain) {
        /* The same digits without the exponent: %f rounds at the same decimal place. */
        const int decimals = p - 1 - exp10 > 0 ? p - 1 - exp10 : 0;
        snprintf(out, sizeof out, "%.*f", decimals, x);
        plain = same_double(strtod(out, NULL), x);
    }
    if (!plain) {
        *mark = '\0';
        snprintf(out, sizeof out, "%se%d", e, exp10);
    }
    return snprintf(buf, size, "%s", out);
}

/* ------------------------------------------------------------------------------------------ */
/* The writer. */

typedef struct writer {
    FILE *f;               ///< the in-memory text
    const kcs_design *d;   ///< may be NULL
    const kcs_vehicle *v;
    kcs_error *err;
    int rc;                ///< the first failure; later output is discarded with the text
    int write_a, write_b, write_l;
    double wheelbase_m;    ///< when write_l
    const char *target;    ///< the file written; NULL for a stream
    int tyre_file[2];      ///< front, rear: property_file written instead of its values
} writer;

static void fail(writer *w, int code, const char *fmt, ...) KCS_PRINTF(3, 4);

static void fail(writer *w, int code, const char *fmt, ...)
{
    if (w->rc)
        return;
    char msg[256];
    KCS_FORMAT_ARGS(msg, sizeof msg, fmt);
    w->rc = kcs_error_set(w->err, code, (kcs_srcloc){0}, "%s", msg);
}

static const char *leaf(const char *path)
{
    const char *dot = strrchr(path, '.');
    return dot ? dot + 1 : path;
}

static int ends_with(const char *s, const char *suffix)
{
    size_t ls = strlen(s), lx = strlen(suffix);
    return ls >= lx && strcmp(s + ls - lx, suffix) == 0;
}

/* Whether schema node @p i sits directly under node @p parent (NONE: the top level). */
static int is_child(size_t i, size_t parent)
{
    const char *p = kcs_schema[i].path;
    if (parent == NONE)
        return strchr(p, '.') == NULL;
    const char *q = kcs_schema[parent].path;
    size_t ql = strlen(q);
    return strncmp(p, q, ql) == 0 && p[ql] == '.' && strchr(p + ql + 1, '.') == NULL;
}

static size_t node(const char *path)
{
    return kcs_schema__find(path, strlen(path));
}

/* The first child of @p parent of kind @p kind. */
static size_t child_of_kind(size_t parent, schema_kind kind)
{
    for (size_t j = parent + 1; j < kcs_schema_count; j++)
        if (is_child(j, parent) && kcs_schema[j].kind == kind)
            return j;
    return NONE;
}

static int given(const writer *w, size_t i)
{
    return w->d && i != NONE && w->d->loc[i].line != 0;
}

static double number(const writer *w, size_t i)
{
    return *(const double *)(const void *)((const char *)w->v + kcs_schema[i].offset);
}

static const kcs_curve *curve_at(const writer *w, size_t offset)
{
    return (const kcs_curve *)(const void *)((const char *)w->v + offset);
}

static const kcs_axle *axle_of(const kcs_vehicle *v, const char *path)
{
    if (strncmp(path, "front.", 6) == 0)
        return &v->front;
    if (strncmp(path, "rear.", 5) == 0)
        return &v->rear;
    return NULL;
}

/* Springs or a bar replace roll_stiffness (kcs_roll_axle_stiffness() reads them first). */
static int has_springs(const kcs_axle *ax)
{
    return ax->spring_rate_n_per_m > 0.0 || ax->anti_roll_bar.diameter_m != 0.0;
}

static int has_roll_stiffness(const kcs_axle *ax)
{
    return has_springs(ax) || ax->roll_stiffness_nm_per_rad > 0.0;
}

static int in_range(const schema_node *s, double x)
{
    return (s->lo_open ? x > s->lo : x >= s->lo) && (s->hi_open ? x < s->hi : x <= s->hi);
}

/* a, b and the wheelbase as the file gave them, when that reproduces a and b exactly (the
 * loader derives the missing one as L - a or L - b); else a and b. */
static void plan_geometry(writer *w)
{
    const int ga = given(w, node("vehicle.cg_to_front_axle"));
    const int gb = given(w, node("vehicle.cg_to_rear_axle"));
    const int gl = given(w, node("vehicle.wheelbase"));
    const double a = w->v->a_m, b = w->v->b_m, sum = a + b;
    const double given_l = w->d ? w->d->wheelbase_m : 0.0;
    w->write_a = w->write_b = 1;
    w->write_l = 0;
    if (gl && ga && gb) {
        /* All three: a and b are used as given, L only checked; keep the file's L unless
         * the model moved by more than rounding. */
        w->write_l = 1;
        w->wheelbase_m = fabs(given_l - sum) <= 4.0 * DBL_EPSILON * sum ? given_l : sum;
        return;
    }
    if (gl && ga != gb) {
        const double known = ga ? a : b, derived = ga ? b : a;
        const double cand[2] = {given_l, sum};
        for (int k = 0; k < 2; k++) {
            if (cand[k] > known && cand[k] - known == derived) {
                w->write_l = 1;
                w->wheelbase_m = cand[k];
                w->write_a = ga;
                w->write_b = gb;
                return;
            }
        }
    }
}

/* A number is written when its file gave it and it is still valid, or when it is not the
 * "not given" marker: 0, or below 0 ("derive") for the roll keys. */
static int number_wanted(const writer *w, size_t i)
{
    const schema_node *s = &kcs_schema[i];
    if (s->required)
        return 1;
    const double x = number(w, i);
    const int marker = strncmp(s->path, "roll.", 5) == 0 ? x < 0.0 : x == 0.0;
    return !marker || (given(w, i) && in_range(s, x));
}

static int wanted(const writer *w, size_t i);

static int any_child_wanted(const writer *w, size_t i)
{
    for (size_t j = i + 1; j < kcs_schema_count; j++)
        if (is_child(j, i) && wanted(w, j))
            return 1;
    return 0;
}

/* Keys a written property file gives (design_tyre.c refuses them beside it). */
static int tyre_file_gives(const writer *w, const char *path)
{
    static const char *const keys[] = {".axle_cornering_stiffness", ".tyre.cornering_stiffness",
                                       ".tyre.camber_stiffness", ".tyre.pneumatic_trail",
                                       ".tyre.magic_formula"};
    const int i = strncmp(path, "rear.", 5) == 0;
    if (!w->tyre_file[i])
        return 0;
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++)
        if (ends_with(path, keys[k]))
            return 1;
    return 0;
}

static int wanted(const writer *w, size_t i)
{
    const schema_node *s = &kcs_schema[i];
    const kcs_vehicle *v = w->v;
    const kcs_axle *ax = axle_of(v, s->path);
    if (ax && tyre_file_gives(w, s->path))
        return 0;
    switch (s->kind) {
    case SK_STRING:
        if (strcmp(s->path, "drive.layout") == 0)
            return v->drive.layout != KCS_DRIVE_NONE;
        /* The file itself while the model still has its values, else those values. */
        if (ax && ends_with(s->path, ".property_file"))
            return w->tyre_file[ax == &v->rear];
        return w->d && (strcmp(s->path, "name") == 0 ? w->d->name : w->d->description) != NULL;
    case SK_MAP:
        /* The model switches these on; their keys are written only with them. */
        if (ax && ends_with(s->path, ".magic_formula"))
            return ax->magic_formula.enabled;
        if (ax && ends_with(s->path, ".anti_roll_bar"))
            return ax->anti_roll_bar.diameter_m != 0.0;
        if (strcmp(s->path, "steering.valve_curve") == 0)
            return v->steering.valve_curve.n > 0 && v->steering.valve_family_n == 0;
        return s->required || any_child_wanted(w, i);
    case SK_NUMBER:
        if (strcmp(s->path, "vehicle.cg_to_front_axle") == 0)
            return w->write_a;
        if (strcmp(s->path, "vehicle.cg_to_rear_axle") == 0)
            return w->write_b;
        if (strcmp(s->path, "vehicle.wheelbase") == 0)
            return w->write_l;
        if (strncmp(s->path, "drive.driveshaft.", 17) == 0) /* all five: 0 deg is required too */
            return v->drive.shaft_length_left_m > 0.0;
        if (ax && ends_with(s->path, ".axle_cornering_stiffness") &&
            ax->stiffness_model != KCS_STIFFNESS_AXLE)
            return 0;
        if (ax && ends_with(s->path, ".roll_stiffness") && has_springs(ax))
            return 0;
        /* With both axle roll stiffnesses the distribution follows from them. */
        if (strcmp(s->path, "roll.stiffness_distribution_front") == 0 &&
            has_roll_stiffness(&v->front) && has_roll_stiffness(&v->rear))
            return 0;
        return number_wanted(w, i);
    case SK_TABLE: {
        const size_t y = child_of_kind(i, SK_LIST_Y);
        return (y != NONE && curve_at(w, kcs_schema[y].offset)->n > 0) || number_wanted(w, i);
    }
    case SK_STIFFNESS: return ax && ax->stiffness_model != KCS_STIFFNESS_AXLE;
    case SK_CAMBER: return ax && ax->camber_model != KCS_CAMBER_NONE;
    case SK_SEQ: return v->steering.valve_family_n > 0;
    case SK_BOOL:
        return given(w, i) || *(const int *)(const void *)((const char *)v + s->offset) != 0;
    case SK_LIST_X:
    case SK_LIST_Y: return 0; /* written with their table */
    }
    return 0;
}

/* Text of SI value @p x for a key whose bare numbers are in @p unit: "N unit", or the bare
 * N with @p bare, such that the loader reads back exactly x (see the top of the file). */
static int quantity_text(char *out, size_t size, double x, const char *unit, const char *si_unit,
                         int bare, int *in_si)
{
    *in_si = 0;
    const char *def = unit[0] ? unit : NULL;
    kcs_unit u = {1.0, {0, 0, 0, 0}};
    if (def && kcs_unit_parse(&u, unit, strlen(unit), NULL, NULL))
        return KCS_EINVAL;
    if (x == 0.0)
        x = 0.0; /* -0 is written as 0 */
    double cand[2 * NEIGHBOURS + 1];
    double up = x / u.scale, down = up;
    size_t nc = 0;
    cand[nc++] = up;
    for (int k = 0; k < NEIGHBOURS; k++) {
        up = nextafter(up, HUGE_VAL);
        down = nextafter(down, -HUGE_VAL);
        cand[nc++] = up;
        cand[nc++] = down;
    }
    char num[KCS_DOUBLE_BUFSIZE], text[96];
    size_t best = (size_t)-1;
    for (size_t k = 0; k < nc; k++) {
        if (!isfinite(cand[k]))
            continue;
        kcs_design_format_double(num, sizeof num, cand[k]);
        int len = bare || !def ? snprintf(text, sizeof text, "%s", num)
                               : snprintf(text, sizeof text, "%s %s", num, unit);
        double back;
        if (len > 0 && (size_t)len < best && (size_t)len < size &&
            kcs_quantity_parse(&back, NULL, text, def, NULL, NULL) == KCS_OK && back == x) {
            memcpy(out, text, (size_t)len + 1);
            best = (size_t)len;
        }
    }
    if (best != (size_t)-1)
        return KCS_OK;
    /* In the SI unit (scale 1), on a list item too: "[0, 1.5e-320 N*m]" is valid. */
    kcs_design_format_double(num, sizeof num, x);
    const int unitless = !si_unit[0] || strcmp(si_unit, "1") == 0;
    int len = unitless ? snprintf(out, size, "%s", num)
                       : snprintf(out, size, "%s %s", num, si_unit);
    double back;
    if (len < 0 || (size_t)len >= size || kcs_quantity_parse(&back, NULL, out, def, NULL, NULL) ||
        back != x)
        return KCS_ENUMERIC;
    *in_si = 1;
    return KCS_OK;
}

/* With @p note, a value written in its SI unit is followed by a comment with the value in
 * the default unit, rounded ("# ~0.03 deg/kN"); the caller ends the line. */
static void put_quantity(writer *w, const char *path, double x, const char *unit,
                         const char *si_unit, int bare, int note)
{
    char text[96];
    int in_si;
    if (!isfinite(x)) {
        fail(w, KCS_ERANGE, "%s: cannot write a non-finite value (%g)", path, x);
        return;
    }
    /* The loader refuses sizes outside KCS_MAGNITUDE_MIN..MAX (design.h): never write one. */
    if (x != 0.0 && (fabs(x) < KCS_MAGNITUDE_MIN || fabs(x) > KCS_MAGNITUDE_MAX)) {
        fail(w, KCS_ERANGE, "%s: %g %s is outside the sizes a design may give (%g to %g, or 0)",
             path, x, si_unit, KCS_MAGNITUDE_MIN, KCS_MAGNITUDE_MAX);
        return;
    }
    /* The loader refuses subnormal values as underflowed (units.c). */
    if (fpclassify(x) == FP_SUBNORMAL) {
        fail(w, KCS_ERANGE, "%s: %g %s is too small to write (subnormal)", path, x, si_unit);
        return;
    }
    if (quantity_text(text, sizeof text, x, unit, si_unit, bare, &in_si)) {
        fail(w, KCS_ENUMERIC, "%s: no decimal text reads back as %.17g %s", path, x, si_unit);
        return;
    }
    fputs(text, w->f);
    if (note && in_si && unit[0]) {
        kcs_unit u;
        if (kcs_unit_parse(&u, unit, strlen(unit), NULL, NULL) == KCS_OK)
            fprintf(w->f, "  # ~%.15g %s", x / u.scale, unit);
    }
}

/* Decode one UTF-8 sequence at @p s (@p n bytes left): its length, or 0 when invalid. */
static size_t utf8_decode(const unsigned char *s, size_t n, uint32_t *cp)
{
    if (s[0] < 0x80) {
        *cp = s[0];
        return 1;
    }
    size_t len;
    uint32_t c, min;
    if ((s[0] & 0xE0) == 0xC0) {
        len = 2, c = s[0] & 0x1Fu, min = 0x80;
    } else if ((s[0] & 0xF0) == 0xE0) {
        len = 3, c = s[0] & 0x0Fu, min = 0x800;
    } else if ((s[0] & 0xF8) == 0xF0) {
        len = 4, c = s[0] & 0x07u, min = 0x10000;
    } else {
        return 0;
    }
    if (len > n)
        return 0;
    for (size_t k = 1; k < len; k++) {
        if ((s[k] & 0xC0) != 0x80)
            return 0;
        c = (c << 6) | (s[k] & 0x3Fu);
    }
    if (c < min || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF))
        return 0;
    *cp = c;
    return len;
}

/* The characters libyaml's reader accepts anywhere (YAML 1.1 "printable"), less the
 * invisible byte-order mark. */
static int printable(uint32_t c)
{
    return c == 0x9 || c == 0xA || c == 0xD || (c >= 0x20 && c <= 0x7E) || c == 0x85 ||
           (c >= 0xA0 && c <= 0xD7FF) || (c >= 0xE000 && c <= 0xFFFD && c != 0xFEFF) ||
           (c >= 0x10000 && c <= 0x10FFFF);
}

/* Line breaks to libyaml: a comment ends at any of them. */
static int is_break(uint32_t c)
{
    return c == '\n' || c == '\r' || c == 0x85 || c == 0x2028 || c == 0x2029;
}

/* A double-quoted YAML scalar: escapes for the quote, the backslash, controls and
 * anything not printable or invisible; other UTF-8 as is. */
static void put_string(writer *w, const char *text)
{
    const unsigned char *s = (const unsigned char *)text;
    const size_t n = strlen(text);
    fputc('"', w->f);
    for (size_t i = 0; i < n;) {
        uint32_t c;
        size_t len = utf8_decode(s + i, n - i, &c);
        if (!len) {
            fputs("\\uFFFD", w->f); /* not UTF-8: a loaded name never is */
            i++;
            continue;
        }
        switch (c) {
        case '"': fputs("\\\"", w->f); break;
        case '\\': fputs("\\\\", w->f); break;
        case '\n': fputs("\\n", w->f); break;
        case '\t': fputs("\\t", w->f); break;
        case '\r': fputs("\\r", w->f); break;
        default:
            if (c < 0x20 || (c >= 0x7F && c <= 0x9F))
                fprintf(w->f, "\\x%02X", (unsigned)c);
            else if (!printable(c) || c == 0x2028 || c == 0x2029)
                fprintf(w->f, "\\u%04X", (unsigned)c);
            else
                fwrite(s + i, 1, len, w->f);
        }
        i += len;
    }
    fputc('"', w->f);
}

/* Each line of @p text as a `# ` comment line. Any YAML line break ends a line (a CR or
 * a NEL left inside would end the comment early); what the reader refuses becomes '?'. */
static void put_comment(writer *w, const char *text)
{
    const unsigned char *s = (const unsigned char *)text;
    const size_t n = strlen(text);
    size_t i = 0;
    while (i < n) {
        fputc('#', w->f);
        int empty = 1;
        while (i < n) {
            uint32_t c;
            size_t len = utf8_decode(s + i, n - i, &c);
            if (len && is_break(c)) {
                i += len;
                if (c == '\r' && i < n && s[i] == '\n')
                    i++;
                break;
            }
            if (empty)
                fputc(' ', w->f);
            empty = 0;
            if (!len || !printable(c))
                fputc('?', w->f);
            else
                fwrite(s + i, 1, len, w->f);
            i += len ? len : 1;
        }
        fputc('\n', w->f);
    }
}

static void indent(writer *w, int depth)
{
    fprintf(w->f, "%*s", 2 * depth, "");
}

/* "[a, b, c]" of bare numbers in list node @p i's default unit. */
static void put_list(writer *w, size_t i, const double *x, size_t n)
{
    const schema_node *s = &kcs_schema[i];
    fputc('[', w->f);
    for (size_t k = 0; k < n; k++) {
        if (k)
            fputs(", ", w->f);
        put_quantity(w, s->path, x[k], s->unit, s->si_unit, 1, 0);
    }
    fputc(']', w->f);
}

static int curve_ok(writer *w, const char *path, const kcs_curve *c)
{
    if (c->n > KCS_CURVE_MAX) {
        fail(w, KCS_ERANGE, "%s: %zu points (at most %d)", path, c->n, KCS_CURVE_MAX);
        return 0;
    }
    return 1;
}

/* The two lists of a table or valve curve, one line each, the unit as a comment. */
static void put_curve(writer *w, size_t xi, size_t yi, const kcs_curve *c, int depth)
{
    const size_t lists[2] = {xi, yi};
    if (!curve_ok(w, kcs_schema[yi].path, c))
        return;
    for (int k = 0; k < 2; k++) {
        indent(w, depth);
        fprintf(w->f, "%s: ", leaf(kcs_schema[lists[k]].path));
        put_list(w, lists[k], k ? c->y : c->x, c->n);
        if (kcs_schema[lists[k]].unit[0])
            fprintf(w->f, "  # %s", kcs_schema[lists[k]].unit);
        fputc('\n', w->f);
    }
}

/* steering.valve_curves: "- {speed: 60 km/h, torque: [...], pressure: [...]}" per item. */
static void put_family(writer *w, size_t i, int depth)
{
    const kcs_steering *st = &w->v->steering;
    const size_t is = node("steering.valve_curves.speed");
    const size_t it = node("steering.valve_curves.torque");
    const size_t ip = node("steering.valve_curves.pressure");
    if (st->valve_family_n > KCS_VALVE_FAMILY_MAX) {
        fail(w, KCS_ERANGE, "%s: %zu curves (at most %d)", kcs_schema[i].path,
             st->valve_family_n, KCS_VALVE_FAMILY_MAX);
        return;
    }
    indent(w, depth);
    fprintf(w->f, "# torque in %s, pressure in %s\n", kcs_schema[it].unit, kcs_schema[ip].unit);
    for (size_t k = 0; k < st->valve_family_n; k++) {
        const kcs_curve *c = &st->valve_family[k];
        if (!curve_ok(w, kcs_schema[i].path, c))
            return;
        indent(w, depth);
        fputs("- {speed: ", w->f);
        put_quantity(w, kcs_schema[is].path, st->valve_family_speed_mps[k], kcs_schema[is].unit,
                     kcs_schema[is].si_unit, 0, 0);
        fputs(", torque: ", w->f);
        put_list(w, it, c->x, c->n);
        fputs(", pressure: ", w->f);
        put_list(w, ip, c->y, c->n);
        fputs("}\n", w->f);
    }
}

static void emit(writer *w, size_t i, int depth);

static void emit_children(writer *w, size_t parent, int depth)
{
    for (size_t j = parent + 1; j < kcs_schema_count; j++)
        if (is_child(j, parent) && wanted(w, j))
            emit(w, j, depth);
}

static void emit_value(writer *w, const char *key, const char *path, double x, const char *unit,
                       const char *si_unit)
{
    fprintf(w->f, "%s: ", key);
    put_quantity(w, path, x, unit, si_unit, 0, 1);
    fputc('\n', w->f);
}

static void emit(writer *w, size_t i, int depth)
{
    const schema_node *s = &kcs_schema[i];
    const char *key = leaf(s->path);
    const kcs_axle *ax = axle_of(w->v, s->path);
    indent(w, depth);
    switch (s->kind) {
    case SK_STRING:
        if (strcmp(s->path, "drive.layout") == 0) {
            static const char *const layouts[] = {"", "FWD", "RWD", "AWD"};
            fprintf(w->f, "%s: %s\n", key, layouts[w->v->drive.layout & 3]);
            return;
        }
        if (ax) { /* property_file */
            char *text = kcs_design__tyre_file_text(w->d, ax == &w->v->rear, w->target);
            if (!text)
                fail(w, KCS_ENOMEM, "out of memory");
            fprintf(w->f, "%s: ", key);
            put_string(w, text ? text : "");
            fputc('\n', w->f);
            free(text);
            return;
        }
        fprintf(w->f, "%s: ", key);
        put_string(w, strcmp(s->path, "name") == 0 ? w->d->name : w->d->description);
        fputc('\n', w->f);
        return;
    case SK_MAP:
        if (strcmp(s->path, "steering.valve_curve") == 0) {
            fprintf(w->f, "%s:\n", key);
            put_curve(w, child_of_kind(i, SK_LIST_X), child_of_kind(i, SK_LIST_Y),
                      &w->v->steering.valve_curve, depth + 1);
        } else if (!any_child_wanted(w, i)) {
            fprintf(w->f, "%s: {}\n", key);
        } else {
            fprintf(w->f, "%s:\n", key);
            emit_children(w, i, depth + 1);
        }
        return;
    case SK_NUMBER:
        emit_value(w, key, s->path,
                   strcmp(s->path, "vehicle.wheelbase") == 0 ? w->wheelbase_m : number(w, i),
                   s->unit, s->si_unit);
        return;
    case SK_TABLE: {
        const size_t xi = child_of_kind(i, SK_LIST_X), yi = child_of_kind(i, SK_LIST_Y);
        const kcs_curve *c = curve_at(w, kcs_schema[yi].offset);
        if (c->n > 0) { /* the table replaces the gradient */
            fprintf(w->f, "%s:\n", key);
            put_curve(w, xi, yi, c, depth + 1);
        } else {
            emit_value(w, key, s->path, number(w, i), s->unit, s->si_unit);
        }
        return;
    }
    case SK_STIFFNESS: {
        if (ax->stiffness_model == KCS_STIFFNESS_TYRE) {
            emit_value(w, key, s->path, ax->tyre_cornering_stiffness_n_per_rad, s->unit,
                       s->si_unit);
            return;
        }
        /* A coefficient: the file's mapping form is kept, and a non-zero c2 needs it. */
        char c1[128];
        snprintf(c1, sizeof c1, "%s.c1", s->path);
        if (ax->cornering_c2_per_rad_n != 0.0 || given(w, node(c1))) {
            fprintf(w->f, "%s:\n", key);
            emit_children(w, i, depth + 1);
        } else {
            emit_value(w, key, s->path, ax->cornering_c1_per_rad, COEFF_UNIT, COEFF_SI);
        }
        return;
    }
    case SK_CAMBER:
        if (ax->camber_model == KCS_CAMBER_TYRE)
            emit_value(w, key, s->path, ax->camber_stiffness_n_per_rad, s->unit, s->si_unit);
        else
            emit_value(w, key, s->path, ax->camber_coefficient_per_rad, COEFF_UNIT, COEFF_SI);
        return;
    case SK_SEQ:
        fprintf(w->f, "%s:\n", key);
        put_family(w, i, depth + 1);
        return;
    case SK_BOOL:
        fprintf(w->f, "%s: %s\n", key,
                *(const int *)(const void *)((const char *)w->v + s->offset) ? "true" : "false");
        return;
    case SK_LIST_X:
    case SK_LIST_Y: return;
    }
}

/* The whole file into a malloc'd buffer. */
static int render(char **out, size_t *len, const kcs_design *d, const kcs_vehicle *v,
                  const char *target, const char *header_comment, kcs_error *err)
{
    *out = NULL;
    *len = 0;
    if (!v && d)
        v = &d->v;
    if (!v)
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "invalid argument: 'v'");
    FILE *f = open_memstream(out, len);
    if (!f)
        return kcs_error_set(err, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
    writer w = {f, d, v, err, KCS_OK, 1, 1, 0, 0.0, target, {0, 0}};
    for (int i = 0; i < 2; i++)
        w.tyre_file[i] = kcs_design__tyre_kept(d, v, i);
    plan_geometry(&w);
    int wrote = 0;
    if (header_comment && header_comment[0]) {
        put_comment(&w, header_comment);
        wrote = 1;
    }
    for (size_t i = 0; i < kcs_schema_count; i++) {
        if (!is_child(i, NONE) || !wanted(&w, i))
            continue;
        /* A blank line before each section, as in the bundled designs. */
        if (wrote && (kcs_schema[i].kind == SK_MAP || i == 0))
            fputc('\n', f);
        emit(&w, i, 0);
        wrote = 1;
    }
    const int bad_stream = ferror(f);
    if (fclose(f) != 0 || bad_stream) {
        if (!w.rc)
            w.rc = kcs_error_set(err, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
    }
    if (w.rc) {
        free(*out);
        *out = NULL;
        *len = 0;
    }
    return w.rc;
}

int kcs_design_write(FILE *f, const kcs_design *d, const kcs_vehicle *v,
                     const char *header_comment, kcs_error *err)
{
    if (!f)
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "invalid argument: 'f'");
    char *text;
    size_t len;
    int rc = render(&text, &len, d, v, NULL, header_comment, err);
    if (rc)
        return rc;
    if (fwrite(text, 1, len, f) != len || fflush(f) != 0)
        rc = kcs_error_set(err, KCS_EIO, (kcs_srcloc){0}, "cannot write the design: %s",
                           strerror(errno));
    free(text);
    return rc;
}

/* ------------------------------------------------------------------------------------------ */
/* Atomic replacement, by the output policy of fileio.h (links written through, devices in
 * place, the temporary file's name within NAME_MAX). */

int kcs_design_write_file(const char *path, const kcs_design *d, const kcs_vehicle *v,
                          const char *header_comment, kcs_error *err)
{
    if (!path)
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "invalid argument: 'path'");
    const kcs_srcloc at = {path, 0, 0};
    char *text = NULL;
    size_t len = 0;
    int rc = render(&text, &len, d, v, path, header_comment, err);
    if (rc)
        return rc;
    kcs_fileio_out o;
    rc = kcs_fileio_open(&o, path, NULL, 0, err);
    if (rc == KCS_OK) {
        if (fwrite(text, 1, len, o.f) != len) {
            int e = errno;
            kcs_fileio_abandon(&o);
            rc = kcs_error_set(err, KCS_EIO, at, "cannot write '%s': %s", path, strerror(e));
        } else {
            rc = kcs_fileio_commit(&o, err);
        }
    }
    if (rc && err)
        err->where = at;
    free(text);
    return rc;
}
