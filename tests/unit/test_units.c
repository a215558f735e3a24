/* SPDX-License-Identifier: MIT */
/* kcsteer unit tests: unit expressions, quantities and dimension formatting (units.h). */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include <kcsteer/units.h>

#include "kcstest.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0) /* rad per degree, written here rather than taken from src/ */
#define G0 9.80665       /* standard gravity, m/s^2 (CGPM 1901) */

/* Dimensions as {mass, length, time, angle}. */
static const kcs_dim d_none = {0, 0, 0, 0};
static const kcs_dim d_mass = {1, 0, 0, 0};
static const kcs_dim d_time = {0, 0, 1, 0};
static const kcs_dim d_freq = {0, 0, -1, 0};
static const kcs_dim d_area = {0, 2, 0, 0};
static const kcs_dim d_speed = {0, 1, -1, 0};
static const kcs_dim d_inertia = {1, 2, 0, 0};
static const kcs_dim d_pressure = {1, -1, -2, 0};
static const kcs_dim d_n_per_rad = {1, 1, -2, -1};
static const kcs_dim d_nm_per_rad = {1, 2, -2, -1};
static const kcs_dim d_rad_per_n = {-1, -1, 2, 1};
static const kcs_dim d_rad_per_nm = {-1, -2, 2, 1};
static const kcs_dim d_rad_per_accel = {0, -1, 2, 1};
static const kcs_dim d_per_rad = {0, 0, 0, -1};
static const kcs_dim d_per_rad_n = {-1, -1, 2, -1};
static const kcs_dim d_m_per_rad = {0, 1, 0, -1};

static kcs_error fresh_error(void)
{
    kcs_error e;
    memset(&e, 0, sizeof e);
    return e;
}

typedef struct quantity_case {
    const char *text;
    const char *default_unit;
    double want_si;
    kcs_dim want_dim;
} quantity_case;

/*
 * Each expected value is a hand conversion to SI, written out term by term, so a
 * wrong scale in the symbol table or a misread grouping ('/' takes one group) fails.
 */
static const quantity_case quantities[] = {
    {"1 deg/kN", NULL, DEG / 1000.0, {-1, -1, 2, 1}},
    {"0.25", "deg/kN", 0.25 * DEG / 1000.0, {-1, -1, 2, 1}},
    {"0.3 deg/100Nm", NULL, 0.3 * DEG / 100.0, {-1, -2, 2, 1}},
    {"1 deg/g", NULL, DEG / G0, {0, -1, 2, 1}},
    {"6 %", NULL, 0.06, {0, 0, 0, 0}},
    {"77.85 kN/rad", NULL, 77850.0, {1, 1, -2, -1}},
    {"2045 kg", NULL, 2045.0, {1, 0, 0, 0}},
    {"2.045 t", NULL, 2045.0, {1, 0, 0, 0}},
    {"2045", "kg", 2045.0, {1, 0, 0, 0}},
    {"5.428 t*m^2", NULL, 5428.0, {1, 2, 0, 0}},
    {"100km/h", NULL, 100000.0 / 3600.0, {0, 1, -1, 0}},
    {"780 mm^2", NULL, 7.8e-4, {0, 2, 0, 0}},
    {"8.6 MPa", NULL, 8.6e6, {1, -1, -2, 0}},
    {"86 bar", NULL, 86.0 * 1e5, {1, -1, -2, 0}},
    {"1.8 N*m/deg", NULL, 1.8 / DEG, {1, 2, -2, -1}},
    {"1.8 N\xc2\xb7m/deg", NULL, 1.8 / DEG, {1, 2, -2, -1}},
    {"1 1/(deg*N)", NULL, 1.0 / DEG, {-1, -1, 2, -1}},
    {"-5.5e-6 1/(deg*N)", NULL, -5.5e-6 / DEG, {-1, -1, 2, -1}},
    {"0.19 1/deg", NULL, 0.19 / DEG, {0, 0, 0, -1}},
    {"3.61 kg*m^2", NULL, 3.61, {1, 2, 0, 0}},
    {"3.61 kg\xc2\xb7m\xc2\xb2", NULL, 3.61, {1, 2, 0, 0}},
    {"0.0042 rad/(m/s^2)", NULL, 0.0042, {0, -1, 2, 1}},
    {"48 mm/rev", NULL, 0.048 / (2.0 * PI), {0, 1, 0, -1}},
    {"20 Hz", NULL, 20.0, {0, 0, -1, 0}},
    {"250 ms", NULL, 0.25, {0, 0, 1, 0}},
    {"  12.5 \t", NULL, 12.5, {0, 0, 0, 0}},
    {"+7.25e2 mm", NULL, 0.725, {0, 1, 0, 0}},
};

static void test_quantity_values(void)
{
    for (size_t i = 0; i < sizeof quantities / sizeof quantities[0]; i++) {
        const quantity_case *q = &quantities[i];
        kcs_error e = fresh_error();
        double v = (double)NAN;
        kcs_dim d = {9, 9, 9, 9};
        size_t col = 99;
        int rc = kcs_quantity_parse(&v, &d, q->text, q->default_unit, &col, &e);
        CHECK_OK(rc, &e);
        if (rc != KCS_OK) {
            kcst_note("input '%s'", q->text);
            continue;
        }
        /* A few ulps: the library multiplies the scales in its own order. */
        CHECK_REL(v, q->want_si, 1e-14);
        CHECK(kcs_dim_equal(d, q->want_dim));
        if (fabs(v - q->want_si) > 1e-14 * fabs(q->want_si) || !kcs_dim_equal(d, q->want_dim))
            kcst_note("input '%s': dim {%d,%d,%d,%d}", q->text, d.mass, d.length, d.time,
                      d.angle);
    }
}

typedef struct dim_case {
    const char *unit;
    const kcs_dim *want;
} dim_case;

static const dim_case dims[] = {
    {"kg", &d_mass},         {"t", &d_mass},
    {"ms", &d_time},         {"Hz", &d_freq},
    {"1/s", &d_freq},        {"mm^2", &d_area},
    {"km/h", &d_speed},      {"m*s^-1", &d_speed},
    {"kg*m^2", &d_inertia},  {"kg\xc2\xb7m\xc2\xb2", &d_inertia},
    {"t m^2", &d_inertia},   {"MPa", &d_pressure},
    {"bar", &d_pressure},    {"N/mm^2", &d_pressure},
    {"kN/rad", &d_n_per_rad}, {"N/deg", &d_n_per_rad},
    {"Nm/deg", &d_nm_per_rad}, {"N*m/rad", &d_nm_per_rad},
    {"N\xc2\xb7m/\xc2\xb0", &d_nm_per_rad}, {"deg/kN", &d_rad_per_n},
    {"deg/100Nm", &d_rad_per_nm}, {"deg/(N*m)", &d_rad_per_nm},
    {"deg/g", &d_rad_per_accel}, {"rad/(m/s^2)", &d_rad_per_accel},
    {"1/deg", &d_per_rad},   {"1/(deg*N)", &d_per_rad_n},
    {"mm/rev", &d_m_per_rad}, {"%", &d_none},
    {"deg/deg", &d_none},    {"N/N", &d_none},
};

static void test_unit_dimensions(void)
{
    for (size_t i = 0; i < sizeof dims / sizeof dims[0]; i++) {
        kcs_unit u;
        kcs_error e = fresh_error();
        int rc = kcs_unit_parse(&u, dims[i].unit, strlen(dims[i].unit), NULL, &e);
        CHECK_OK(rc, &e);
        if (rc == KCS_OK && !kcs_dim_equal(u.dim, *dims[i].want)) {
            CHECK(kcs_dim_equal(u.dim, *dims[i].want));
            kcst_note("unit '%s'", dims[i].unit);
        }
    }
    /* N/rad and N differ: angle is a tracked dimension, so a stiffness is not a force. */
    kcs_unit a, b;
    CHECK_OK(kcs_unit_parse(&a, "N/rad", 5, NULL, NULL), NULL);
    CHECK_OK(kcs_unit_parse(&b, "N", 1, NULL, NULL), NULL);
    CHECK(!kcs_dim_equal(a.dim, b.dim));
    /* 'g' is gravity: "kg" is mass, "g" alone is an acceleration, never a gram. */
    CHECK_OK(kcs_unit_parse(&a, "g", 1, NULL, NULL), NULL);
    CHECK(kcs_dim_equal(a.dim, (kcs_dim){0, 1, -2, 0}));
    CHECK_REL(a.scale, G0, 1e-15);
    /* len is honoured: only "kN" of "kN/rad" is read. */
    CHECK_OK(kcs_unit_parse(&a, "kN/rad", 2, NULL, NULL), NULL);
    CHECK(kcs_dim_equal(a.dim, (kcs_dim){1, 1, -2, 0}));
    CHECK_REL(a.scale, 1000.0, 1e-15);
}

static void test_parse_as_accepts_same_dimension(void)
{
    kcs_error e = fresh_error();
    double v = (double)NAN;
    CHECK_OK(kcs_quantity_parse_as(&v, "2.045 t", "kg", NULL, &e), &e);
    CHECK_REL(v, 2045.0, 1e-15);
    CHECK_OK(kcs_quantity_parse_as(&v, "100km/h", "m/s", NULL, &e), &e);
    CHECK_REL(v, 100000.0 / 3600.0, 1e-15);
    CHECK_OK(kcs_quantity_parse_as(&v, "86 bar", "MPa", NULL, &e), &e);
    CHECK_REL(v, 8.6e6, 1e-15);
    CHECK_OK(kcs_quantity_parse_as(&v, "1 rad/N", "deg/kN", NULL, &e), &e);
    CHECK_REL(v, 1.0, 1e-15);
    CHECK_OK(kcs_quantity_parse_as(&v, "1 deg/g", "rad/(m/s^2)", NULL, &e), &e);
    CHECK_REL(v, DEG / G0, 1e-14);
    CHECK_OK(kcs_quantity_parse_as(&v, "6 %", NULL, NULL, &e), &e);
    CHECK_REL(v, 0.06, 1e-15);
    /* A bare number takes the default unit: 0.25 means 0.25 deg/kN. */
    CHECK_OK(kcs_quantity_parse_as(&v, "0.25", "deg/kN", NULL, &e), &e);
    CHECK_REL(v, 0.25 * DEG / 1000.0, 1e-14);
}

static void expect_fail(const char *text, const char *default_unit, int want_rc,
                        const char *want_msg, size_t want_col)
{
    kcs_error e = fresh_error();
    double v = 1234.5;
    size_t col = 99;
    int rc = kcs_quantity_parse_as(&v, text, default_unit, &col, &e);
    CHECK_STATUS(rc, want_rc, &e);
    CHECK_STR(e.message, want_msg);
    CHECK(col == want_col);
    CHECK(v == 1234.5); /* the output is untouched on failure */
    if (rc != want_rc || strcmp(e.message, want_msg) != 0 || col != want_col)
        kcst_note("input '%s': col %zu, want %zu", text, col, want_col);
}

/* A row of a table of inputs kcs_quantity_parse_as() refuses: expect_fail()'s arguments. */
typedef struct fail_row {
    const char *text, *default_unit;
    int rc;
    const char *msg;
    size_t col;
} fail_row;

/* expect_fail() on each of the @p n rows. */
static void expect_fails(const fail_row *rows, size_t n)
{
    for (size_t i = 0; i < n; i++)
        expect_fail(rows[i].text, rows[i].default_unit, rows[i].rc, rows[i].msg, rows[i].col);
}
#define EXPECT_FAILS(rows) expect_fails((rows), sizeof(rows) / sizeof(rows)[0])

static void test_parse_as_rejects_other_dimension(void)
{
    static const fail_row rows[] = {
        {"2045 m", "kg", KCS_ESCHEMA, "wrong unit in '2045 m': expected kg, got m", 5},
        /* Juxtaposition multiplies: "kg kg" is kg^2. */
        {"12 kg kg", "kg", KCS_ESCHEMA, "wrong unit in '12 kg kg': expected kg, got kg^2", 3},
        /* '/' takes one group, so deg/N*m is (deg/N)*m; N is folded in on both sides. */
        {"0.25 deg/N*m", "deg/kN", KCS_ESCHEMA,
         "wrong unit in '0.25 deg/N*m': expected rad/N such as deg/kN, got m*rad/N", 5},
        {"77.85 kN", "kN/rad", KCS_ESCHEMA,
         "wrong unit in '77.85 kN': expected N/rad such as kN/rad, got N", 6},
        /* err_col skips leading blanks and points at the unit, not at the number. */
        {"  2045 m", "kg", KCS_ESCHEMA, "wrong unit in '  2045 m': expected kg, got m", 7},
        {"-5.5e-6 1/deg", "1/(deg*N)", KCS_ESCHEMA,
         "wrong unit in '-5.5e-6 1/deg': expected 1/(N*rad) such as 1/(deg*N), got 1/rad", 8},
    };
    EXPECT_FAILS(rows);

    /* Without a default the number must be dimensionless; the wording here is not pinned. */
    kcs_error e = fresh_error();
    double v = 0;
    size_t col = 99;
    CHECK_STATUS(kcs_quantity_parse_as(&v, "5 m", NULL, &col, &e), KCS_ESCHEMA, &e);
    CHECK(strncmp(e.message, "wrong unit in '5 m'", 19) == 0);
    CHECK(col == 2);
}

static void test_rejects_unknown_unit(void)
{
    static const fail_row rows[] = {
        {"2045 kgf", "kg", KCS_ESCHEMA, "unknown unit 'kgf'", 5},
        {"3 N*m/kgf", "N*m", KCS_ESCHEMA, "unknown unit 'kgf'", 6},
        /* Symbols are matched whole: "gram" is not g. */
        {"12 gram", "kg", KCS_ESCHEMA, "unknown unit 'gram'", 3},
    };
    EXPECT_FAILS(rows);
}

static void test_rejects_non_finite(void)
{
    static const fail_row rows[] = {
        {"nan", "kg", KCS_ERANGE, "non-finite number 'nan': a finite value is required", 0},
        {".inf", "kg", KCS_ERANGE, "non-finite number '.inf': a finite value is required", 0},
        {"-Infinity", "kg", KCS_ERANGE,
         "non-finite number '-Infinity': a finite value is required", 0},
        {"NaN kg", "kg", KCS_ERANGE, "non-finite number 'NaN kg': a finite value is required", 0},
        {"1e999", "kg", KCS_ERANGE, "number '1e999' is out of range (not finite)", 0},
        /* Finite number, infinite SI value: 1e308 kN overflows only after scaling. */
        {"1e308 kN", "N", KCS_ERANGE, "value '1e308 kN' is out of range (not finite)", 0},
    };
    EXPECT_FAILS(rows);
}

static void test_rejects_malformed_numbers(void)
{
    static const fail_row rows[] = {
        {"0x1p3", "kg", KCS_ESCHEMA,
         "hexadecimal number '0x1p3' is not accepted: write it in decimal", 0},
        {"-0X10", "kg", KCS_ESCHEMA,
         "hexadecimal number '-0X10' is not accepted: write it in decimal", 0},
        {"", "kg", KCS_ESCHEMA, "expected a number, got ''", 0},
        {"abc", "kg", KCS_ESCHEMA, "expected a number, got 'abc'", 0},
        {"kg", "kg", KCS_ESCHEMA, "expected a number, got 'kg'", 0},
        /* Not "1." times a unit ".2": the second point is the error. */
        {"1..2", "kg", KCS_ESCHEMA, "expected a number, got '1..2'", 2},
        {"1.2.3", NULL, KCS_ESCHEMA, "expected a number, got '1.2.3'", 3},
        {"12 kg)", "kg", KCS_ESCHEMA, "unexpected ')' in unit", 5},
    };
    EXPECT_FAILS(rows);
}

static void test_unit_parse_errors(void)
{
    static const struct {
        const char *unit;
        const char *msg;
        size_t pos;
    } bad[] = {
        {"N*", "missing unit after an operator", 2},
        {"N/", "missing unit after an operator", 2},
        {"(N*m", "missing ')' in unit", 4},
        {"N^x", "bad exponent in unit", 2},
        {"m^12", "bad exponent in unit", 2},
        {"N)", "unexpected ')' in unit", 1},
        {"N*m/kgf", "unknown unit 'kgf'", 4},
        {"N#", "unexpected '#' in unit", 1},
        /* A character is quoted whole, and never beyond the text (a lead byte at the end). */
        {"m/\xe2\x82\xac", "unexpected '\xe2\x82\xac' in unit", 2},
        {"m\xe2\x82\xac", "unexpected '\xe2\x82\xac' in unit", 1},
        {"m/\xe7", "unexpected '\xe7' in unit", 2},
        {"m\xe7", "unexpected '\xe7' in unit", 1},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        kcs_unit u = {-1.0, {9, 9, 9, 9}};
        kcs_error e = fresh_error();
        size_t pos = 99;
        CHECK_STATUS(kcs_unit_parse(&u, bad[i].unit, strlen(bad[i].unit), &pos, &e), KCS_ESCHEMA,
                     &e);
        CHECK_STR(e.message, bad[i].msg);
        CHECK(pos == bad[i].pos);
        CHECK(u.scale == -1.0); /* untouched */
        if (pos != bad[i].pos)
            kcst_note("unit '%s': pos %zu, want %zu", bad[i].unit, pos, bad[i].pos);
    }
}

/* Exact output: each is the SI expression a reader expects, N folded in where it fits. */
static void test_dim_format(void)
{
    static const struct {
        const kcs_dim *d;
        const char *want;
    } fmt[] = {
        {&d_none, "1"},
        {&d_mass, "kg"},
        {&d_freq, "1/s"},
        {&d_inertia, "kg*m^2"},
        {&d_pressure, "N/m^2"},
        {&d_n_per_rad, "N/rad"},
        {&d_nm_per_rad, "N*m/rad"},
        {&d_rad_per_n, "rad/N"},
        {&d_rad_per_nm, "rad/(N*m)"},
        {&d_rad_per_accel, "s^2*rad/m"},
        {&d_per_rad_n, "1/(N*rad)"},
        {&d_m_per_rad, "m/rad"},
    };
    for (size_t i = 0; i < sizeof fmt / sizeof fmt[0]; i++) {
        char buf[64];
        kcs_dim_format(*fmt[i].d, buf, sizeof buf);
        CHECK_STR(buf, fmt[i].want);
    }
    /* A short buffer stays NUL-terminated. */
    char small[4] = "xyz";
    kcs_dim_format(d_nm_per_rad, small, sizeof small);
    CHECK(memchr(small, '\0', sizeof small) != NULL);
}

/*
 * Property: for every unit, the formatted dimension parses back to the same dimension
 * with scale exactly 1, i.e. it is a coherent SI expression in the parser's own grammar.
 */
static void test_dim_format_round_trip(void)
{
    static const char *units[] = {
        "kg", "t", "ms", "Hz", "mm^2", "km/h", "kg*m^2", "MPa", "bar", "kN/rad", "N*m/deg",
        "N\xc2\xb7m/deg", "deg/kN", "deg/100Nm", "deg/g", "rad/(m/s^2)", "1/deg",
        "1/(deg*N)", "mm/rev", "%", "N/m", "kg/s^2", "s^2/kg", "N*s/m", "kg*m/s", "m/s^3",
        "N^2", "1/(N*m*s)", "kg^-2", "deg^3/s", "N*m*s^2/rad", "1/Pa", "kNm/deg^2",
    };
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++) {
        kcs_unit u, back;
        kcs_error e = fresh_error();
        char buf[64];
        CHECK_OK(kcs_unit_parse(&u, units[i], strlen(units[i]), NULL, &e), &e);
        kcs_dim_format(u.dim, buf, sizeof buf);
        size_t pos = 0;
        int rc = kcs_unit_parse(&back, buf, strlen(buf), &pos, &e);
        CHECK_OK(rc, &e);
        int ok = rc == KCS_OK && kcs_dim_equal(back.dim, u.dim);
        CHECK(ok);
        if (rc == KCS_OK)
            CHECK_REL(back.scale, 1.0, 1e-15);
        if (!ok)
            kcst_note("unit '%s' formats as '%s'", units[i], buf);
    }
}

static const kcst_case cases[] = {
    {"quantities convert to SI (hand conversions)", test_quantity_values},
    {"unit expressions have the right dimensions", test_unit_dimensions},
    {"parse_as accepts units of the same dimension", test_parse_as_accepts_same_dimension},
    {"parse_as rejects another dimension with KCS_ESCHEMA", test_parse_as_rejects_other_dimension},
    {"unknown units are KCS_ESCHEMA at the unit", test_rejects_unknown_unit},
    {"nan, inf and overflow are KCS_ERANGE", test_rejects_non_finite},
    {"hexadecimal, empty and garbage are KCS_ESCHEMA", test_rejects_malformed_numbers},
    {"unit syntax errors and their positions", test_unit_parse_errors},
    {"kcs_dim_format output", test_dim_format},
    {"kcs_dim_format round trip through kcs_unit_parse", test_dim_format_round_trip},
    {NULL, NULL},
};

int main(void)
{
    return kcst_run(cases);
}
