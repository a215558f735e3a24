/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the design writer (src/design/design_write.c): the shortest round-trip number
 * formatter, load -> write -> load round trips of every bundled design and of changed
 * models, the choice among alternatives the loader refuses together, the header comment,
 * string quoting, and the atomic file replacement.
 *
 * The round trips compare doubles with ==, against the house rule (STYLE.md 3.8): the
 * property under test is that the written file gives back the identical model, so any
 * tolerance would hide exactly the failure the writer exists to avoid. The comparison
 * walks the schema table (design_priv.h), so a new key is covered without editing here.
 */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L /* open_memstream, mkdtemp; meson defines it project-wide */
#endif
#define _XOPEN_SOURCE 700 /* realpath */

#include <dirent.h>
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <kcsteer/kcsteer.h>

#include "design_priv.h"
#include "kcstest.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* ------------------------------------------------------------------------------------------ */
/* Helpers. */

/* The text as TAP comments, for a failing case. */
static void show_text(const char *text)
{
    const char *p = text;
    while (p && *p) {
        const char *nl = strchr(p, '\n');
        int len = nl ? (int)(nl - p) : (int)strlen(p);
        kcst_note("  | %.*s", len, p);
        p = nl ? nl + 1 : NULL;
    }
}

/* kcs_design_write() into memory; the text is malloc'd (NULL only if the stream failed). */
static char *write_text_at(const kcs_design *d, const kcs_vehicle *v, const char *header,
                           int want, const char *file, int line)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    kcst_check(f != NULL, file, line, "open_memstream");
    if (!f)
        return NULL;
    kcs_error e;
    memset(&e, 0, sizeof e);
    int rc = kcs_design_write(f, d, v, header, &e);
    kcst_check_status(rc, want, &e, file, line, "kcs_design_write");
    fclose(f);
    return buf;
}
#define write_text(d, v, header) write_text_at((d), (v), (header), KCS_OK, __FILE__, __LINE__)

static char sentinel;

/* Load @p text, expecting success without a single finding. */
static kcs_design *reparse_at(const char *text, const char *file, int line)
{
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    kcs_design *d = (kcs_design *)(void *)&sentinel;
    int rc = kcs_design_parse(&d, text, strlen(text), "written.yaml", &dl);
    kcst_check_status(rc, KCS_OK, dl.count ? &dl.items[0] : NULL, file, line, "reload");
    kcst_check(dl.count == 0 && dl.dropped == 0, file, line, "the written design has no finding");
    if (rc != KCS_OK) {
        kcst_show_diags(&dl);
        show_text(text);
        kcs_diag_dispose(&dl);
        return NULL;
    }
    kcs_diag_dispose(&dl);
    return d;
}
#define reparse(text) reparse_at((text), __FILE__, __LINE__)

#define load(rel) LOAD_DESIGN(rel)

/* write_text() into *@p text and, when it wrote, reparse() of it: the design read back, or
 * NULL. Free both with free_written(). */
static kcs_design *write_back_at(char **text, const kcs_design *d, const kcs_vehicle *v,
                                 const char *header, const char *file, int line)
{
    *text = write_text_at(d, v, header, KCS_OK, file, line);
    return *text ? reparse_at(*text, file, line) : NULL;
}
#define write_back(text, d, v, header) write_back_at((text), (d), (v), (header), __FILE__, __LINE__)

static void free_written(char *text, kcs_design *back)
{
    free(text);
    kcs_design_free(back);
}

/* A value as the loader reads @p text, so that the written text can be predicted. */
static double q(const char *text)
{
    double x = (double)NAN;
    kcs_error e;
    if (kcs_quantity_parse(&x, NULL, text, NULL, NULL, &e) != KCS_OK)
        kcst_note("  cannot parse '%s': %s", text, e.message);
    return x;
}

static void check_eq_at(double got, double want, const char *what, const char *file, int line)
{
    int ok = got == want;
    kcst_check(ok, file, line, what);
    if (!ok)
        kcst_note("  %s: got %.17g, want %.17g", what, got, want);
}

static void check_curve_at(const kcs_curve *got, const kcs_curve *want, const char *what,
                           const char *file, int line)
{
    int ok = got->n == want->n;
    for (size_t k = 0; ok && k < want->n && k < KCS_CURVE_MAX; k++)
        ok = got->x[k] == want->x[k] && got->y[k] == want->y[k];
    kcst_check(ok, file, line, what);
    if (!ok) {
        kcst_note("  %s: n %zu vs %zu", what, got->n, want->n);
        for (size_t k = 0; k < want->n && k < got->n && k < KCS_CURVE_MAX; k++)
            kcst_note("    %zu: (%.17g, %.17g) vs (%.17g, %.17g)", k, got->x[k], got->y[k],
                      want->x[k], want->y[k]);
    }
}

static double num_at(const kcs_vehicle *v, size_t off)
{
    return *(const double *)(const void *)((const char *)v + off);
}

static const kcs_curve *curve_at(const kcs_vehicle *v, size_t off)
{
    return (const kcs_curve *)(const void *)((const char *)v + off);
}

/* Every field a design can set, node by node of the schema, plus the state the loader
 * derives from which form was given (models, the magic-formula switch, the family). */
static void check_same_model_at(const kcs_vehicle *got, const kcs_vehicle *want,
                                const char *file, int line)
{
    for (size_t i = 0; i < kcs_schema_count; i++) {
        const schema_node *s = &kcs_schema[i];
        switch (s->kind) {
        case SK_NUMBER:
        case SK_TABLE:
        case SK_STIFFNESS:
        case SK_CAMBER:
            if (strcmp(s->path, "vehicle.wheelbase") == 0)
                check_eq_at(kcs_vehicle_wheelbase(got), kcs_vehicle_wheelbase(want), s->path,
                            file, line);
            else if (strcmp(s->path, "steering.valve_curves.speed") == 0)
                for (size_t k = 0; k < KCS_VALVE_FAMILY_MAX; k++)
                    check_eq_at(got->steering.valve_family_speed_mps[k],
                                want->steering.valve_family_speed_mps[k], s->path, file, line);
            else
                check_eq_at(num_at(got, s->offset), num_at(want, s->offset), s->path, file, line);
            break;
        case SK_LIST_X:
        case SK_LIST_Y:
            if (strncmp(s->path, "steering.valve_curves.", 22) == 0)
                for (size_t k = 0; k < KCS_VALVE_FAMILY_MAX; k++)
                    check_curve_at(&got->steering.valve_family[k], &want->steering.valve_family[k],
                                   s->path, file, line);
            else
                check_curve_at(curve_at(got, s->offset), curve_at(want, s->offset), s->path, file,
                               line);
            break;
        case SK_BOOL: {
            const int *a = (const int *)(const void *)((const char *)got + s->offset);
            const int *b = (const int *)(const void *)((const char *)want + s->offset);
            kcst_check(*a == *b, file, line, s->path);
            break;
        }
        case SK_MAP:
        case SK_SEQ:
        case SK_STRING: break;
        }
    }
    const kcs_axle *ga[2] = {&got->front, &got->rear}, *wa[2] = {&want->front, &want->rear};
    for (int k = 0; k < 2; k++) {
        kcst_check(ga[k]->stiffness_model == wa[k]->stiffness_model, file, line, "stiffness_model");
        kcst_check(ga[k]->camber_model == wa[k]->camber_model, file, line, "camber_model");
        check_eq_at(ga[k]->camber_coefficient_per_rad, wa[k]->camber_coefficient_per_rad,
                    "camber_coefficient_per_rad", file, line);
        kcst_check(ga[k]->magic_formula.enabled == wa[k]->magic_formula.enabled, file, line,
                   "magic_formula.enabled");
    }
    kcst_check(got->steering.valve_family_n == want->steering.valve_family_n, file, line,
               "valve_family_n");
}
#define check_same_model(got, want) check_same_model_at((got), (want), __FILE__, __LINE__)

/* The same property-file tyre: Fy, Mz and Fx identical on a grid of load, slip, camber. */
static int same_tyre(const kcs_tyre_mf *a, const kcs_tyre_mf *b)
{
    if (!a || !b)
        return a == b;
    for (int i = 1; i <= 3; i++) {
        const double fz = 2000.0 * i;
        for (int k = -4; k <= 4; k++) {
            const double s = 0.03 * k, g = 0.01 * (k % 3);
            if (kcs_tyre_mf_fy(a, fz, s, g) != kcs_tyre_mf_fy(b, fz, s, g) ||
                kcs_tyre_mf_mz(a, fz, s, g, NULL, NULL) != kcs_tyre_mf_mz(b, fz, s, g, NULL, NULL) ||
                kcs_tyre_mf_fx(a, fz, s, g) != kcs_tyre_mf_fx(b, fz, s, g))
                return 0;
        }
    }
    return 1;
}

/* Byte for byte, but for the borrowed property-file tyres, which must be the same tyre. */
static int same_vehicle(const kcs_vehicle *a, const kcs_vehicle *b)
{
    static kcs_vehicle x, y; /* memcpy keeps the padding bytes the loader's calloc zeroed */
    memcpy(&x, a, sizeof x);
    memcpy(&y, b, sizeof y);
    const int tyres = same_tyre(x.front.tyre_mf, y.front.tyre_mf) &&
                      same_tyre(x.rear.tyre_mf, y.rear.tyre_mf);
    x.front.tyre_mf = x.rear.tyre_mf = y.front.tyre_mf = y.rear.tyre_mf = NULL;
    return tyres && memcmp(&x, &y, sizeof x) == 0;
}

/* The first line of @p text that starts with @p key (after indentation), or NULL. */
static const char *find_key(const char *text, const char *key)
{
    size_t kl = strlen(key);
    for (const char *p = text; p && *p;) {
        const char *q = p;
        while (*q == ' ')
            q++;
        if (strncmp(q, key, kl) == 0 && q[kl] == ':')
            return q;
        p = strchr(p, '\n');
        if (p)
            p++;
    }
    return NULL;
}

/* ------------------------------------------------------------------------------------------ */
/* 1. The shortest round-trip formatter. */

/* Significant digits of a formatted number: leading zeros never count, nor do the
 * trailing zeros of an integer written out in full ("79300000000" has 3). */
static int sig_digits(const char *s)
{
    char digits[64];
    int n = 0, point = 0;
    for (; *s && *s != 'e' && n < 63; s++) {
        point |= *s == '.';
        if (*s >= '0' && *s <= '9' && (n || *s != '0'))
            digits[n++] = *s;
    }
    while (!point && n > 1 && digits[n - 1] == '0')
        n--;
    return n;
}

static void test_format_double(void)
{
    static const struct {
        double x;
        const char *want; ///< NULL: only the round trip and minimality are checked
    } table[] = {
        {0.1, "0.1"},
        {1.0 / 3.0, "0.3333333333333333"},
        {2.0 / 3.0, "0.6666666666666666"},
        {0.1 + 0.2, "0.30000000000000004"},
        {1e-300, "1e-300"},
        {5e-324, "5e-324"},                 /* the smallest subnormal */
        {2.2250738585072014e-308, "2.2250738585072014e-308"}, /* DBL_MIN */
        {1.7976931348623157e308, "1.7976931348623157e308"},  /* DBL_MAX */
        {77850.0, "77850"},
        {77850.00000000001, "77850.00000000001"},
        {-0.0, "-0"},
        {0.0, "0"},
        {100.0, "100"},
        {1e14, "100000000000000"},
        {1e15, "1e15"},
        {1e23, "1e23"},                     /* not representable: the nearest double */
        {9007199254740993.0, "9.007199254740992e15"}, /* 2^53 + 1 rounds to 2^53 */
        {0.0001, "0.0001"},
        {0.00012, "0.00012"},
        {1.2e-5, "1.2e-5"},
        {-1.2e-5, "-1.2e-5"},
        {2.775 - 1.05, "1.7249999999999999"},
        {123.456, "123.456"},
        {-273.15, "-273.15"},
        {1.0 + DBL_EPSILON, "1.0000000000000002"},
        {4.35, "4.35"},
        {0.04 * DEG, NULL},
        {0.03 * DEG / 1000.0, NULL},
        {1350.0 / DEG, NULL},
        {79.3e9, "79300000000"},
        {4.9406564584124654e-324 * 3.0, "1.5e-323"},
        {PI, "3.141592653589793"},
        {9.999999999999999e22, NULL},
        {5e-5, "5e-5"},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++) {
        const double x = table[i].x;
        char buf[KCS_DOUBLE_BUFSIZE];
        int n = kcs_design_format_double(buf, sizeof buf, x);
        CHECK(n > 0 && (size_t)n < sizeof buf);
        const double back = strtod(buf, NULL);
        int ok = back == x && !signbit(back) == !signbit(x);
        CHECK(ok);
        if (!ok)
            kcst_note("  %.17g -> '%s' -> %.17g", x, buf, back);
        if (table[i].want) {
            CHECK_STR(buf, table[i].want);
        }
        /* Shortest: one significant digit fewer does not read back. */
        int p = sig_digits(buf);
        if (p > 1) {
            char shorter[64];
            snprintf(shorter, sizeof shorter, "%.*e", p - 2, x);
            int fewer_ok = strtod(shorter, NULL) == x;
            CHECK(!fewer_ok);
            if (fewer_ok)
                kcst_note("  '%s' is not the shortest: '%s' reads back", buf, shorter);
        }
    }
    /* Non-finite values, and truncation like snprintf. */
    char buf[KCS_DOUBLE_BUFSIZE];
    kcs_design_format_double(buf, sizeof buf, (double)INFINITY);
    CHECK_STR(buf, "inf");
    kcs_design_format_double(buf, sizeof buf, -(double)INFINITY);
    CHECK_STR(buf, "-inf");
    kcs_design_format_double(buf, sizeof buf, (double)NAN);
    CHECK_STR(buf, "nan");
    char small[4];
    CHECK(kcs_design_format_double(small, sizeof small, 1.0 / 3.0) == 18);
    CHECK_STR(small, "0.3");

    /* Random bit patterns: every finite one reads back, none longer than 24 characters. */
    uint64_t state = 0x9E3779B97F4A7C15u;
    size_t tried = 0;
    for (int k = 0; k < 20000; k++) {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        double x;
        memcpy(&x, &state, sizeof x);
        if (!isfinite(x))
            continue;
        tried++;
        int n = kcs_design_format_double(buf, sizeof buf, x);
        const double back = strtod(buf, NULL);
        if (!(back == x && !signbit(back) == !signbit(x)) || n > 24) {
            CHECK(0);
            kcst_note("  random %.17g -> '%s'", x, buf);
            break;
        }
    }
    kcst_note("%zu random doubles round-tripped", tried);
}

/* ------------------------------------------------------------------------------------------ */
/* 2. Every bundled design round-trips. */

/* One bundled design written, reloaded and written again; @p ctx counts the round trips. */
static void round_trip_one(kcs_design *d, const char *path, const char *name, void *ctx)
{
    (void)path;
    size_t *done = ctx;
    char *text = write_text(d, NULL, "round trip");
    kcs_design *d2 = text ? reparse(text) : NULL;
    if (d2) {
        kcst_note("%s: %zu bytes written", name, strlen(text));
        check_same_model(kcs_design_vehicle(d2), kcs_design_vehicle(d));
        /* Both models come from calloc'd designs filled field by field: identical bytes
         * (a property file's tyre: the same Fy, Mz and Fx). */
        CHECK(same_vehicle(kcs_design_vehicle(d2), kcs_design_vehicle(d)));
        CHECK_STR(kcs_design_name(d2), kcs_design_name(d));
        CHECK((d->description == NULL) == (d2->description == NULL));
        if (d->description && d2->description) {
            CHECK_STR(d2->description, d->description);
        }
        /* Writing the reloaded design again gives the same text (a fixed point). */
        char *again = write_text(d2, NULL, "round trip");
        CHECK(again && strcmp(again, text) == 0);
        free(again);
        (*done)++;
    }
    free(text);
    kcs_design_free(d2);
}

static void test_bundled_round_trip(void)
{
    char dir[1024];
    if (!kcst_source_path(dir, sizeof dir, "designs"))
        return;
    size_t done = 0;
    kcst_each_design(round_trip_one, &done);
    kcst_note("%zu bundled designs round-tripped", done);
    CHECK(done >= 7);
}

/* What the bundled designs' text looks like: units, forms and the geometry keys kept. */
static void test_written_forms(void)
{
    kcs_design *d = load("designs/sedan.yaml");
    if (!d)
        return;
    char *t = write_text(d, NULL, NULL);
    CHECK(t && strncmp(t, "name: \"Mid-size FWD sedan", 25) == 0);
    CHECK(t && strstr(t, "\n  mass: 1600 kg\n"));
    CHECK(t && strstr(t, "\n  yaw_inertia: 2650 kg*m^2\n"));
    /* The file gave a and the wheelbase: so does the output, and b is left derived. */
    CHECK(t && strstr(t, "\n  cg_to_front_axle: 1.05 m\n"));
    CHECK(t && strstr(t, "\n  wheelbase: 2.775 m\n"));
    CHECK(t && !find_key(t, "cg_to_rear_axle"));
    CHECK(t && strstr(t, "\n  roll_centre_height: 0.07 m\n"));
    CHECK(t && strstr(t, "\n  roll_stiffness: 1350 N*m/deg\n"));
    CHECK(t && strstr(t, "\n      c1: 0.28 1/deg\n      c2: -1.2e-5 1/(deg*N)\n"));
    CHECK(t && strstr(t, "\n    camber_stiffness: 0.012 1/deg\n"));
    CHECK(t && strstr(t, "\n    camber_stiffness: 2578.31")); /* 45 N/deg, in N/rad */
    CHECK(t && strstr(t, "\n  roll_steer: 0.04\n"));
    CHECK(t && strstr(t, "\n  lateral_force_steer: 0.03 deg/kN\n"));
    CHECK(t && strstr(t, "\n  aligning_torque_steer: 0.25 deg/100Nm\n"));
    CHECK(t && strstr(t, "\n  lateral_force_steer: -0.025 deg/kN\n"));
    CHECK(t && strstr(t, "\n  ratio: 15.5\n"));
    CHECK(t && strstr(t, "\n  rack_c_factor: 48 mm/rev\n"));
    CHECK(t && strstr(t, "\n    torque: [0, 1, 2, 3, 4, 5, 6]  # N*m\n"));
    CHECK(t && strstr(t, "\n    pressure: [0, 0.05, 0.3, 1, 2.6, 5.4, 8.6]  # MPa\n"));
    CHECK(t && strstr(t, "\n  kc_includes_steering_compliance: false\n"));
    /* The roll gradient is derived (not given): not written. */
    CHECK(t && !find_key(t, "gradient"));
    CHECK(t && !find_key(t, "axle_cornering_stiffness"));
    if (t && !strstr(t, "\n  roll_steer: 0.04\n"))
        show_text(t);
    free(t);
    kcs_design_free(d);

    d = load("designs/sedan-nonlinear.yaml");
    if (!d)
        return;
    t = write_text(d, NULL, NULL);
    CHECK(t && strstr(t, "\n  roll_steer:\n    roll: [0, 1, 2, 3, 4, 5]  # deg\n"
                         "    steer: [0, 0.04, 0.085, 0.135, 0.19, 0.25]  # deg\n"));
    CHECK(t && strstr(t, "\n    - {speed: 60 km/h, torque: [0, 1, 2, 3, 4, 5, 6], "
                         "pressure: [0, 0.05, 0.3, 1, 2.6, 5.4, 8.6]}\n"));
    CHECK(t && strstr(t, "\n  anti_roll_bar:\n    diameter: 20 mm\n"));
    CHECK(t && strstr(t, "\n      curvature: 0\n")); /* given as 0.0: kept */
    CHECK(t && !find_key(t, "roll_stiffness"));
    CHECK(t && !find_key(t, "valve_curve"));
    free(t);
    kcs_design_free(d);

    /* All three of a, b and L given: all three written. */
    d = load("designs/buick-1949.yaml");
    if (!d)
        return;
    t = write_text(d, NULL, NULL);
    CHECK(t && strstr(t, "\n  mass: 2045 kg\n"));
    CHECK(t && strstr(t, "\n  cg_to_front_axle: 1.488 m\n  cg_to_rear_axle: 1.712 m\n"
                         "  wheelbase: 3.2 m\n"));
    CHECK(t && find_key(t, "axle_cornering_stiffness"));
    free(t);
    kcs_design_free(d);
}

/* ------------------------------------------------------------------------------------------ */
/* 3. A changed model round-trips to the changed values. */

static void test_modified_model(void)
{
    kcs_design *d = load("designs/buick-1949.yaml");
    if (!d)
        return;
    kcs_vehicle v = *kcs_design_vehicle(d);
    v.mass_kg = 2087.4316;
    v.a_m = 1.5130718;
    v.b_m = 3.2 - 1.5130718;
    v.cg_height_m = 0.6127;                       /* not given in the file */
    v.roll.gradient_rad_per_mps2 = q("4.137 deg/g");
    v.front.roll_steer = 0.0417;                  /* not given in the file */
    v.rear.roll_steer = -0.0233;
    v.front.track_m = 1.4731;
    /* Front: a load-sensitive tyre instead of the axle value. */
    v.front.axle_cornering_stiffness_n_per_rad = 0.0;
    v.front.stiffness_model = KCS_STIFFNESS_COEFF;
    v.front.cornering_c1_per_rad = q("0.2713 1/deg");
    v.front.cornering_c2_per_rad_n = q("-1.137e-5 1/(deg*N)");
    v.front.camber_model = KCS_CAMBER_COEFF;
    v.front.camber_coefficient_per_rad = q("0.0117 1/deg");
    v.front.roll_camber = 0.83;
    /* Rear: a tyre value and a lateral-force steer table. */
    v.rear.axle_cornering_stiffness_n_per_rad = 0.0;
    v.rear.stiffness_model = KCS_STIFFNESS_TYRE;
    v.rear.tyre_cornering_stiffness_n_per_rad = 41327.77;
    kcs_curve *c = &v.rear.lateral_force_steer_table;
    c->n = 4;
    const double fx[4] = {0, 1130, 2270, 3410}, sy[4] = {0, -0.021, -0.0437, -0.0689};
    for (int k = 0; k < 4; k++) {
        c->x[k] = fx[k];
        c->y[k] = sy[k] * DEG;
    }
    kcs_curve_prepare(c);
    v.steering.ratio = 17.3;
    v.steering.caster_trail_m = 0.0231;
    v.steering.kc_includes_steering_compliance = 1;
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    CHECK_OK(kcs_vehicle_validate(&v, &dl), dl.count ? &dl.items[0] : NULL);

    char *t;
    kcs_design *d2 = write_back(&t, d, &v, "optimised: several fields changed");
    if (d2) {
        check_same_model(kcs_design_vehicle(d2), &v);
        /* The file gave a, b and L: L follows the new a + b. */
        CHECK(find_key(t, "wheelbase") != NULL);
        CHECK(strstr(t, "\n  roll_steer: 0.0417\n") != NULL);
        CHECK(strstr(t, "\n    cornering_stiffness:\n      c1: 0.2713 1/deg\n"
                        "      c2: -1.137e-5 1/(deg*N)\n") != NULL);
        CHECK(strstr(t, "\n    camber_stiffness: 0.0117 1/deg\n") != NULL);
        CHECK(strstr(t, "\n  gradient: 4.137 deg/g\n") != NULL);
        CHECK(strstr(t, "\n  kc_includes_steering_compliance: true\n") != NULL);
        CHECK(!find_key(t, "axle_cornering_stiffness"));
    }
    free_written(t, d2);

    /* Without the design: every non-marker value, a and b, no name. */
    d2 = write_back(&t, NULL, &v, NULL);
    if (d2) {
        check_same_model(kcs_design_vehicle(d2), &v);
        CHECK(!find_key(t, "name") && !find_key(t, "wheelbase"));
        CHECK(find_key(t, "cg_to_rear_axle") != NULL);
    }
    free_written(t, d2);
    kcs_design_free(d);
    kcs_diag_dispose(&dl);
}

/* drive.driveshaft written from a changed model: all five keys, a 0 deg angle included
 * (the loader requires every key of the mapping), read back exactly. */
static void test_driveshaft(void)
{
    kcs_design *d = load("designs/sedan.yaml");
    if (!d)
        return;
    kcs_vehicle v = *kcs_design_vehicle(d);
    v.drive.shaft_angle_left_rad = 0.0;
    v.drive.shaft_angle_right_rad = 4.0 * DEG;
    v.drive.shaft_length_left_m = 0.45;
    v.drive.shaft_length_right_m = 0.65;
    v.drive.drive_wheel_radius_m = 0.31;
    char *t;
    kcs_design *d2 = write_back(&t, d, &v, "driveshafts added");
    CHECK(d2 != NULL);
    if (d2) {
        const kcs_drive *g = &kcs_design_vehicle(d2)->drive;
        CHECK(g->shaft_angle_left_rad == 0.0 && g->shaft_angle_right_rad == v.drive.shaft_angle_right_rad);
        CHECK(g->shaft_length_left_m == 0.45 && g->shaft_length_right_m == 0.65);
        CHECK(g->drive_wheel_radius_m == 0.31);
        CHECK(find_key(t, "angle_left") != NULL);
    }
    free_written(t, d2);
    kcs_design_free(d);
}

/* Full-entropy values in units with awkward scales: the loader's x = N * scale must give
 * back exactly the double that was written, whatever its low bits. */
static void test_random_values(void)
{
    kcs_design *d = load("designs/sedan.yaml");
    if (!d)
        return;
    uint64_t state = 0x2545F4914F6CDD1Du;
    size_t fallback = 0, runs = 200;
    for (size_t r = 0; r < runs; r++) {
        double u[10];
        for (int k = 0; k < 10; k++) {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            u[k] = (double)(state >> 11) * 0x1p-53; /* [0, 1), 53 random bits */
        }
        kcs_vehicle v = *kcs_design_vehicle(d);
        v.front.lateral_force_steer_rad_per_n *= 1.0 + u[0];     /* deg/kN */
        v.rear.aligning_torque_steer_rad_per_nm *= 1.0 + u[1];   /* deg/100Nm */
        v.front.roll_stiffness_nm_per_rad *= 1.0 + u[2];         /* N*m/deg */
        v.rear.roll_stiffness_nm_per_rad *= 1.0 + u[3];
        v.roll.gradient_rad_per_mps2 = (1.0 + 5.0 * u[4]) * DEG / 9.80665; /* deg/g */
        v.steering.rack_gain_m_per_rad *= 1.0 + 0.01 * u[5];     /* mm/rev */
        v.steering.rack_piston_area_m2 *= 1.0 + u[6];            /* mm^2 */
        v.front.tyre_cornering_stiffness_n_per_rad = 0.0;
        v.front.cornering_c1_per_rad *= 1.0 + 0.1 * u[7];        /* 1/deg */
        v.front.cornering_c2_per_rad_n *= 1.0 + 0.1 * u[8];      /* 1/(deg*N) */
        v.steering.valve_curve.y[3] *= 1.0 + 0.1 * u[9];         /* MPa, in a list */
        kcs_curve_prepare(&v.steering.valve_curve);
        char *t = write_text(d, &v, NULL);
        kcs_design *d2 = t ? reparse(t) : NULL;
        if (!d2) {
            free(t);
            break;
        }
        check_same_model(kcs_design_vehicle(d2), &v);
        static const char *const si[] = {" N*m/rad  #", " rad/N  #", " rad/(N*m)  #", " m^2  #",
                                         " m/rad  #", " 1/rad  #", " 1/(rad*N)  #", " Pa, ",
                                         " rad/(m/s^2)  #"};
        int used = 0;
        for (size_t k = 0; k < sizeof si / sizeof si[0]; k++)
            used |= strstr(t, si[k]) != NULL;
        fallback += (size_t)used;
        free(t);
        kcs_design_free(d2);
    }
    kcst_note("%zu random models round-tripped, %zu needed an SI fallback", runs, fallback);
    kcs_design_free(d);
}

/* A value whose default-unit quotient would be subnormal is written in its SI unit; a
 * subnormal value itself cannot be written (the loader refuses it as underflowed). */
static void test_si_fallback(void)
{
    kcs_design *d = load("designs/sedan.yaml");
    if (!d)
        return;
    kcs_vehicle v = *kcs_design_vehicle(d);
    /* The loader accepts sizes 1e-12 to 1e12 in SI units (KCS_MAGNITUDE_MIN/MAX), so the
     * writer refuses anything outside, and a value at the edge round-trips. */
    v.steering.stiffness_nm_per_rad = 1e-12;      /* 1.7e-14 N*m/deg */
    char *t;
    kcs_design *d2 = write_back(&t, d, &v, NULL);
    if (d2)
        check_same_model(kcs_design_vehicle(d2), &v);
    CHECK(d2 != NULL);
    free_written(t, d2);
    v.steering.stiffness_nm_per_rad = 1e-307;
    t = write_text_at(d, &v, NULL, KCS_ERANGE, __FILE__, __LINE__);
    CHECK(t && t[0] == '\0');
    free(t);
    v.steering.stiffness_nm_per_rad = 4.9406564584124654e-324;
    t = write_text_at(d, &v, NULL, KCS_ERANGE, __FILE__, __LINE__);
    CHECK(t && t[0] == '\0');
    free(t);
    kcs_design_free(d);
}

/* ------------------------------------------------------------------------------------------ */
/* 4. Alternatives the loader refuses together are never both written. */

static void test_alternatives(void)
{
    kcs_design *d = load("designs/sedan-nonlinear.yaml");
    if (!d)
        return;
    kcs_vehicle v = *kcs_design_vehicle(d);
    v.front.roll_stiffness_nm_per_rad = 1350.0 / DEG;  /* springs and a bar win */
    v.roll.stiffness_distribution_front = 0.61;        /* both axles have roll stiffness */
    v.steering.valve_curve = v.steering.valve_family[1]; /* the family wins */
    v.front.lateral_force_steer_rad_per_n = 0.03 * DEG / 1000.0; /* the table wins */
    v.front.axle_cornering_stiffness_n_per_rad = 77850.0; /* the {c1, c2} model wins */
    char *t;
    kcs_design *d2 = write_back(&t, d, &v, NULL);
    if (d2) {
        const kcs_vehicle *w = kcs_design_vehicle(d2);
        CHECK(!find_key(t, "roll_stiffness") && !find_key(t, "stiffness_distribution_front"));
        CHECK(!find_key(t, "valve_curve") && !find_key(t, "axle_cornering_stiffness"));
        CHECK(w->front.roll_stiffness_nm_per_rad == 0.0);
        CHECK(w->roll.stiffness_distribution_front == -1.0);
        CHECK(w->steering.valve_curve.n == 0);
        CHECK(w->front.lateral_force_steer_rad_per_n == 0.0);
        CHECK(w->front.axle_cornering_stiffness_n_per_rad == 0.0);
        /* Everything else as loaded. */
        check_same_model(w, kcs_design_vehicle(d));
    }
    free_written(t, d2);
    kcs_design_free(d);

    /* The other way round: no springs, so roll_stiffness is written; one axle only, so the
     * distribution is kept. */
    d = load("designs/arbitrary-neutral.yaml");
    if (!d)
        return;
    v = *kcs_design_vehicle(d);
    v.roll.stiffness_distribution_front = 0.587;
    v.front.roll_stiffness_nm_per_rad = 0.0;
    /* A cornering coefficient without c2 is written as the scalar form; a camber value. */
    v.front.axle_cornering_stiffness_n_per_rad = 0.0;
    v.front.stiffness_model = KCS_STIFFNESS_COEFF;
    v.front.cornering_c1_per_rad = q("0.2174 1/deg");
    v.front.camber_model = KCS_CAMBER_TYRE;
    v.front.camber_stiffness_n_per_rad = q("3127.5 N/rad");
    d2 = write_back(&t, d, &v, NULL);
    if (d2) {
        check_same_model(kcs_design_vehicle(d2), &v);
        CHECK(strstr(t, "\nroll:\n  stiffness_distribution_front: 0.587\n") != NULL);
        CHECK(strstr(t, "\n  tyre:\n    cornering_stiffness: 0.2174 1/deg\n"
                        "    camber_stiffness: 3127.5 N/rad\n") != NULL);
    }
    free_written(t, d2);
    kcs_design_free(d);
}

/* The CG position: the file's pair when it reproduces a and b, else a and b. */
static void test_geometry(void)
{
    kcs_design *d = load("designs/sedan.yaml"); /* a and wheelbase */
    if (!d)
        return;
    kcs_vehicle v = *kcs_design_vehicle(d);
    /* Move the CG keeping the wheelbase, as an optimiser would: a and L again. */
    v.a_m = 1.0934;
    v.b_m = 2.775 - v.a_m;
    char *t;
    kcs_design *d2 = write_back(&t, d, &v, NULL);
    if (d2) {
        check_same_model(kcs_design_vehicle(d2), &v);
        CHECK(find_key(t, "wheelbase") && !find_key(t, "cg_to_rear_axle"));
    }
    free_written(t, d2);
    /* A b that no wheelbase reproduces from a: a and b are written instead. */
    int found = 0;
    for (int k = 0; k < 1000 && !found; k++) {
        v.a_m = 1.0934 + 1e-4 * k;
        v.b_m = 1.7131 + 1.37e-5 * k;
        found = (v.a_m + v.b_m) - v.a_m != v.b_m && 2.775 - v.a_m != v.b_m;
    }
    CHECK(found);
    d2 = write_back(&t, d, &v, NULL);
    if (d2) {
        check_same_model(kcs_design_vehicle(d2), &v);
        CHECK(!find_key(t, "wheelbase") && find_key(t, "cg_to_rear_axle"));
    }
    free_written(t, d2);
    kcs_design_free(d);
}

/* ------------------------------------------------------------------------------------------ */
/* 5. Header comment and strings. */

static void test_header_comment(void)
{
    kcs_design *d = load("designs/arbitrary-understeer.yaml");
    if (!d)
        return;
    char *t = write_text(d, NULL,
                         "optimised by kcsteer\nchanged: front.roll_steer 0 -> 0.05\n\nend\n");
    static const char head[] = "# optimised by kcsteer\n# changed: front.roll_steer 0 -> 0.05\n#\n"
                               "# end\n\nname: ";
    CHECK(t && strncmp(t, head, strlen(head)) == 0);
    kcs_design *d2 = t ? reparse(t) : NULL;
    free_written(t, d2);

    /* Breaks YAML knows (CR, CRLF, NEL, LS, PS) start new comment lines; controls, invalid
     * UTF-8 and the BOM become '?': nothing leaks out of the comment. */
    t = write_text(d, NULL, "a\rb\r\nc\xC2\x85" "d\xE2\x80\xA8" "e\xE2\x80\xA9" "f\x01g\xFFh"
                            "\xEF\xBB\xBFi name: x\tj");
    static const char want[] = "# a\n# b\n# c\n# d\n# e\n# f?g?h?i name: x\tj\n\nname: ";
    CHECK(t && strncmp(t, want, strlen(want)) == 0);
    if (t && strncmp(t, want, strlen(want)) != 0)
        show_text(t);
    d2 = t ? reparse(t) : NULL;
    if (d2) {
        CHECK_STR(kcs_design_name(d2), kcs_design_name(d));
    }
    free_written(t, d2);
    kcs_design_free(d);
}

static void test_strings(void)
{
    static const char yaml[] =
        "name: \"q\\\"uote \\\\ back\\ttab\\nline \\u00e9 \\x85 \\u2028 \\uFEFF \\x7F \\x01 end\"\n"
        "description: ''\n"
        "vehicle: {mass: 1.3 t, yaw_inertia: 1900, cg_to_front_axle: 1.2, cg_to_rear_axle: 1.4}\n"
        "front: {axle_cornering_stiffness: 60 kN/rad}\n"
        "rear: {axle_cornering_stiffness: 70 kN/rad}\n";
    kcs_design *d = reparse(yaml);
    if (!d)
        return;
    char *t = write_text(d, NULL, NULL);
    CHECK(t && strstr(t, "name: \"q\\\"uote \\\\ back\\ttab\\nline \xC3\xA9 \\x85 \\u2028 "
                         "\\uFEFF \\x7F \\x01 end\"\n"));
    CHECK(t && strstr(t, "\ndescription: \"\"\n"));
    kcs_design *d2 = t ? reparse(t) : NULL;
    if (d2) {
        CHECK_STR(kcs_design_name(d2), kcs_design_name(d));
        CHECK(d2->description && d2->description[0] == '\0');
        check_same_model(kcs_design_vehicle(d2), kcs_design_vehicle(d));
    } else if (t) {
        show_text(t);
    }
    free_written(t, d2);
    kcs_design_free(d);
}

/* ------------------------------------------------------------------------------------------ */
/* 6. Errors. */

static void test_write_errors(void)
{
    kcs_design *d = load("designs/sedan.yaml");
    if (!d)
        return;
    kcs_vehicle v = *kcs_design_vehicle(d);
    v.front.lateral_force_camber_rad_per_n = (double)INFINITY;
    char *t = write_text_at(d, &v, "x", KCS_ERANGE, __FILE__, __LINE__);
    CHECK(t && t[0] == '\0'); /* nothing written */
    free(t);
    kcs_error e;
    memset(&e, 0, sizeof e);
    CHECK_STATUS(kcs_design_write(stdout, d, &v, NULL, &e), KCS_ERANGE, &e);
    CHECK(strstr(e.message, "front.lateral_force_camber") != NULL);
    v = *kcs_design_vehicle(d);
    v.steering.valve_curve.x[2] = (double)NAN;
    t = write_text_at(d, &v, NULL, KCS_ERANGE, __FILE__, __LINE__);
    free(t);
    CHECK_STATUS(kcs_design_write(NULL, d, NULL, NULL, &e), KCS_EINVAL, &e);
    CHECK_STATUS(kcs_design_write(stdout, NULL, NULL, NULL, &e), KCS_EINVAL, &e);
    CHECK_STATUS(kcs_design_write(stdout, NULL, NULL, NULL, NULL), KCS_EINVAL, NULL);
    CHECK_STATUS(kcs_design_write_file(NULL, d, NULL, NULL, &e), KCS_EINVAL, &e);
    kcs_design_free(d);
}

/* ------------------------------------------------------------------------------------------ */
/* 7. Atomic file replacement. */

/* Names in @p dir, as one space-separated string (sorted enough for 1-2 entries). */
static void list_dir(const char *dir, char *out, size_t size)
{
    out[0] = '\0';
    DIR *dp = opendir(dir);
    if (!dp)
        return;
    struct dirent *de;
    while ((de = readdir(dp)) != NULL) {
        if (strcmp(de->d_name, ".") == 0 || strcmp(de->d_name, "..") == 0)
            continue;
        size_t l = strlen(out);
        snprintf(out + l, size - l, "%s%s", l ? " " : "", de->d_name);
    }
    closedir(dp);
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *buf = malloc(1 << 20);
    size_t n = buf ? fread(buf, 1, (1 << 20) - 1, f) : 0;
    if (buf)
        buf[n] = '\0';
    fclose(f);
    return buf;
}

static void test_write_file(void)
{
    kcs_design *d = load("designs/sedan-nonlinear.yaml");
    if (!d)
        return;
    char dir[] = "design-write-XXXXXX"; /* under the build directory (the test's workdir) */
    CHECK(mkdtemp(dir) != NULL);
    char path[256], listing[512];
    snprintf(path, sizeof path, "%s/out.yaml", dir);
    kcs_error e;
    memset(&e, 0, sizeof e);

    /* A new file: the design, 0666 less the umask, nothing else left in the directory. */
    const mode_t mask = umask(022);
    CHECK_OK(kcs_design_write_file(path, d, NULL, "written atomically", &e), &e);
    list_dir(dir, listing, sizeof listing);
    CHECK_STR(listing, "out.yaml");
    struct stat st;
    CHECK(stat(path, &st) == 0 && (st.st_mode & 0777) == 0644);
    char *t = write_text(d, NULL, "written atomically"), *f = slurp(path);
    CHECK(t && f && strcmp(t, f) == 0);
    free(t);
    free(f);
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    kcs_design *d2 = NULL;
    CHECK_OK(kcs_design_load_file(&d2, path, &dl), dl.count ? &dl.items[0] : NULL);
    if (d2)
        check_same_model(kcs_design_vehicle(d2), kcs_design_vehicle(d));
    kcs_design_free(d2);

    /* Replacing keeps the file's permissions. */
    CHECK(chmod(path, 0640) == 0);
    kcs_vehicle v = *kcs_design_vehicle(d);
    v.mass_kg = 1633.25;
    CHECK_OK(kcs_design_write_file(path, d, &v, NULL, &e), &e);
    CHECK(stat(path, &st) == 0 && (st.st_mode & 0777) == 0640);
    f = slurp(path);
    CHECK(f && strstr(f, "\n  mass: 1633.25 kg\n"));
    free(f);
    umask(mask);

    /* A missing directory: KCS_EIO with the system's reason, nothing created. */
    char missing[300];
    snprintf(missing, sizeof missing, "%s/no-such-dir/out.yaml", dir);
    memset(&e, 0, sizeof e);
    CHECK_STATUS(kcs_design_write_file(missing, d, NULL, NULL, &e), KCS_EIO, &e);
    CHECK(strstr(e.message, strerror(ENOENT)) != NULL);
    CHECK(e.where.file == missing);
    list_dir(dir, listing, sizeof listing);
    CHECK_STR(listing, "out.yaml");

    /* The target is a directory: refused before a temporary file is made. */
    char sub[300], inner[320];
    snprintf(sub, sizeof sub, "%s/sub", dir);
    snprintf(inner, sizeof inner, "%s/keep", sub);
    CHECK(mkdir(sub, 0755) == 0);
    FILE *keep = fopen(inner, "w");
    CHECK(keep != NULL);
    if (keep)
        fclose(keep);
    memset(&e, 0, sizeof e);
    CHECK_STATUS(kcs_design_write_file(sub, d, NULL, NULL, &e), KCS_EIO, &e);
    CHECK(strstr(e.message, "it is a directory") != NULL);
    list_dir(dir, listing, sizeof listing);
    CHECK(strcmp(listing, "out.yaml sub") == 0 || strcmp(listing, "sub out.yaml") == 0);
    if (strcmp(listing, "out.yaml sub") != 0 && strcmp(listing, "sub out.yaml") != 0)
        kcst_note("  left in %s: %s", dir, listing);

    /* A content error creates no file at all. */
    v.front.track_m = (double)NAN;
    char other[300];
    snprintf(other, sizeof other, "%s/bad.yaml", dir);
    CHECK_STATUS(kcs_design_write_file(other, d, &v, NULL, &e), KCS_ERANGE, &e);
    list_dir(dir, listing, sizeof listing);
    CHECK(strcmp(listing, "out.yaml sub") == 0 || strcmp(listing, "sub out.yaml") == 0);

    remove(inner);
    remove(sub);
    remove(path);
    CHECK(rmdir(dir) == 0);
    kcs_design_free(d);
    kcs_diag_dispose(&dl);
}


/* ------------------------------------------------------------------------------------------ */
/* A property file is written as the file, found from wherever the design is written. */

static int copy_file(const char *from, const char *to)
{
    char *text = slurp(from);
    FILE *f = text ? fopen(to, "w") : NULL;
    int ok = f && fputs(text, f) >= 0;
    if (f)
        ok = fclose(f) == 0 && ok;
    free(text);
    return ok;
}

/* The line of @p text with key @p key, without its indentation, into @p out. */
static void key_line(char *out, size_t size, const char *text, const char *key)
{
    const char *p = find_key(text, key);
    const char *nl = p ? strchr(p, '\n') : NULL;
    snprintf(out, size, "%.*s", p ? (nl ? (int)(nl - p) : (int)strlen(p)) : 0, p ? p : "");
}

/* Load @p path and check it is @p want's model, property-file tyres included. */
static void check_reload(const char *path, const kcs_design *want)
{
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    kcs_design *d2 = NULL;
    CHECK_OK(kcs_design_load_file(&d2, path, &dl), dl.count ? &dl.items[0] : NULL);
    if (!d2)
        return;
    check_same_model(kcs_design_vehicle(d2), kcs_design_vehicle(want));
    CHECK(kcs_design_vehicle(d2)->front.tyre_mf != NULL);
    CHECK(same_vehicle(kcs_design_vehicle(d2), kcs_design_vehicle(want)));
    kcs_design_free(d2);
}

static void test_property_file(void)
{
    const char *root = getenv("KCS_SOURCE_ROOT");
    if (!root) {
        kcst_note("KCS_SOURCE_ROOT is not set: skipped");
        return;
    }
    /* A tree like the repository's: t/designs/car.yaml reads ../data/mf.tir. */
    char dir[] = "design-tyre-XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char designs[64], data[64], out[64], deep[80], tir[256], src[1100], car[128];
    snprintf(designs, sizeof designs, "%s/designs", dir);
    snprintf(data, sizeof data, "%s/data", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    snprintf(deep, sizeof deep, "%s/out/deep", dir);
    CHECK(mkdir(designs, 0755) == 0 && mkdir(data, 0755) == 0 && mkdir(out, 0755) == 0 &&
          mkdir(deep, 0755) == 0);
    snprintf(src, sizeof src, "%s/data/205-55R16-mf61.tir", root);
    snprintf(tir, sizeof tir, "%s/mf.tir", data);
    CHECK(copy_file(src, tir));
    snprintf(car, sizeof car, "%s/car.yaml", designs);
    FILE *f = fopen(car, "w");
    CHECK(f != NULL);
    if (!f)
        return;
    fputs("name: tir car\nvehicle: {mass: 1600 kg, yaw_inertia: 2650 kg*m^2, cg_to_front_axle: "
          "1.05 m, wheelbase: 2.775 m, cg_height: 0.55 m}\n"
          "front: {track: 1.58 m, roll_steer: 0.05, tyre: {property_file: ../data/mf.tir}}\n"
          "rear: {track: 1.57 m, tyre: {property_file: ../data/mf.tir}}\n"
          "roll: {gradient: 3.6 deg/g, stiffness_distribution_front: 60 %}\n",
          f);
    fclose(f);
    kcs_design *d = NULL;
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    CHECK_OK(kcs_design_load_file(&d, car, &dl), dl.count ? &dl.items[0] : NULL);
    if (!d)
        return;
    kcs_error e;
    memset(&e, 0, sizeof e);
    char line[512], path[128], abs_tir[PATH_MAX + 40];
    char *real = realpath(tir, NULL);
    snprintf(abs_tir, sizeof abs_tir, "property_file: \"%s\"", real ? real : "?");
    free(real);

    /* Beside the design: as it was given; none of the keys the file replaces. */
    const char *const cases[][2] = {{"designs/again.yaml", "property_file: \"../data/mf.tir\""},
                                    {"out/moved.yaml", "property_file: \"../data/mf.tir\""},
                                    {"out/deep/moved.yaml", "property_file: \"../../data/mf.tir\""},
                                    {"top.yaml", "property_file: \"data/mf.tir\""}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        snprintf(path, sizeof path, "%s/%s", dir, cases[k][0]);
        CHECK_OK(kcs_design_write_file(path, d, NULL, NULL, &e), &e);
        char *text = slurp(path);
        CHECK(text != NULL);
        if (!text)
            continue;
        key_line(line, sizeof line, text, "property_file");
        CHECK_STR(line, cases[k][1]);
        CHECK(!find_key(text, "cornering_stiffness") && !find_key(text, "camber_stiffness") &&
              !find_key(text, "pneumatic_trail") && !find_key(text, "magic_formula"));
        free(text);
        check_reload(path, d);
        remove(path);
    }
    /* A stream has no folder: the resolved absolute path. */
    char *text = write_text(d, NULL, NULL);
    key_line(line, sizeof line, text ? text : "", "property_file");
    CHECK_STR(line, abs_tir);
    free(text);

    /* A model whose front tyre values were changed is no longer the file's: its values are
     * written (the rear keeps the file). */
    kcs_vehicle v = *kcs_design_vehicle(d);
    v.front.camber_stiffness_n_per_rad *= 1.1;
    text = write_text(d, &v, NULL);
    CHECK(text && strstr(text, "\nfront:\n") && strstr(text, "  tyre:\n    cornering_stiffness:"));
    const char *rear = text ? strstr(text, "\nrear:\n") : NULL;
    CHECK(rear && strstr(rear, "property_file: \"/") && !strstr(rear, "camber_stiffness"));
    CHECK(text && rear && strstr(text, "property_file") > rear); /* none at the front */
    free(text);

    remove(tir);
    remove(car);
    rmdir(deep);
    rmdir(out);
    rmdir(data);
    rmdir(designs);
    CHECK(rmdir(dir) == 0);
    kcs_design_free(d);
}

int main(void)
{
    static const kcst_case cases[] = {
        {"format: shortest round-trip decimals of hard doubles", test_format_double},
        {"round trip: every bundled design loads back to the identical model",
         test_bundled_round_trip},
        {"forms: units, alternatives and CG keys as the files give them", test_written_forms},
        {"round trip: a changed model, with keys the file did not give", test_modified_model},
        {"round trip: drive.driveshaft, a 0 deg angle included", test_driveshaft},
        {"round trip: full-entropy values in scaled units", test_random_values},
        {"round trip: SI unit when the default unit cannot hold a value", test_si_fallback},
        {"alternatives: never two keys the loader refuses together", test_alternatives},
        {"geometry: the file's pair of a, b, wheelbase when exact, else a and b", test_geometry},
        {"header comment: # lines, YAML breaks and controls neutralised", test_header_comment},
        {"strings: quotes, backslashes, controls and Unicode round-trip", test_strings},
        {"errors: non-finite values and invalid arguments", test_write_errors},
        {"write_file: atomic replacement, permissions, failures leave nothing", test_write_file},
        {"property file: written as the file, found from the written design's folder",
         test_property_file},
        {NULL, NULL},
    };
    return kcst_run(cases);
}
