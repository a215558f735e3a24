/* SPDX-License-Identifier: MIT */
/* kcsteer unit tests: kcs_format_double (include/kcsteer/numfmt.h) against strtod round
 * trips and an independent reference: the first precision p = 1..17 whose correctly
 * rounded "%.*e" (glibc, exact) reads back to the same double. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/numfmt.h>

#include "kcstest.h"

/* The fewest significant digits that round-trip, by brute force. */
static int ref_digits(double v)
{
    char tmp[40];
    for (int p = 1; p < 17; p++) {
        snprintf(tmp, sizeof tmp, "%.*e", p - 1, v);
        if (strtod(tmp, NULL) == v)
            return p;
    }
    return 17;
}

/* Significant digits of a decimal string: the digits of the mantissa without leading and
 * trailing zeros. */
static int sig_digits(const char *s)
{
    char d[40];
    int n = 0;
    for (; *s && *s != 'e'; s++)
        if (*s >= '0' && *s <= '9')
            d[n++] = *s;
    int a = 0;
    while (a < n && d[a] == '0')
        a++;
    while (n > a && d[n - 1] == '0')
        n--;
    return n - a;
}

static uint64_t state = 0x9e3779b97f4a7c15u;
static uint64_t next(void)
{
    /* splitmix64 */
    uint64_t z = (state += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    return z ^ (z >> 31);
}

static double from_bits(uint64_t b)
{
    double v;
    memcpy(&v, &b, 8);
    return v;
}

/* Round trip (same bits), never longer than the reference, the nearest when as long. */
static int check_one(double v, int *longer, int *worse)
{
    char buf[KCS_FORMAT_DOUBLE_MAX];
    size_t n = kcs_format_double(buf, v);
    if (n != strlen(buf) || n == 0 || n >= KCS_FORMAT_DOUBLE_MAX)
        return 0;
    double back = strtod(buf, NULL);
    if (memcmp(&back, &v, 8) != 0)
        return 0;
    int got = sig_digits(buf), want = ref_digits(v);
    if (got > want)
        (*longer)++;
    if (got == want) {
        char ref[40];
        snprintf(ref, sizeof ref, "%.*e", want - 1, v);
        if (fabs(strtod(ref, NULL) - v) == 0.0 && fabs(back - v) == 0.0 && strcmp(buf, ref) != 0) {
            /* both read back: compare their distance to v in long double */
            long double dg = fabsl(strtold(buf, NULL) - (long double)v);
            long double dr = fabsl(strtold(ref, NULL) - (long double)v);
            if (dg > dr)
                (*worse)++;
        }
    }
    return 1;
}

static void test_fixed(void)
{
    static const struct {
        double v;
        const char *want;
    } cases[] = {
        {0.0, "0"}, {1.0, "1"}, {-1.0, "-1"}, {0.1, "0.1"}, {0.3, "0.3"}, {0.1 + 0.2, "0.30000000000000004"},
        {1.0 / 3.0, "0.3333333333333333"}, {2.0 / 3.0, "0.6666666666666666"}, {123456.0, "123456"},
        {-1250.0, "-1250"}, {0.04, "0.04"}, {0.0001, "0.0001"}, {0.00001, "0.00001"}, {0.000001, "1e-06"},
        {1e15, "1000000000000000"}, {1e16, "1e+16"}, {1.5e16, "1.5e+16"}, {1e-300, "1e-300"},
        {1e300, "1e+300"}, {-2.5e300, "-2.5e+300"}, {5e-324, "5e-324"}, {DBL_MAX, "1.7976931348623157e+308"},
        {DBL_MIN, "2.2250738585072014e-308"}, {9007199254740993.0, "9007199254740992"},
        {4.35, "4.35"}, {2.8, "2.8"}, {27.77777777777778, "27.77777777777778"},
        {0x1p-1022 - 0x1p-1074, "2.225073858507201e-308"}, /* the largest subnormal */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char buf[KCS_FORMAT_DOUBLE_MAX];
        kcs_format_double(buf, cases[i].v);
        CHECK_STR(buf, cases[i].want);
    }
    char buf[KCS_FORMAT_DOUBLE_MAX];
    CHECK(kcs_format_double(buf, -0.0) == 2 && strcmp(buf, "-0") == 0);
    double back = strtod("-0", NULL);
    CHECK(signbit(back));
}

static void test_not_numbers(void)
{
    const double bad[] = {NAN, -NAN, HUGE_VAL, -HUGE_VAL};
    for (size_t i = 0; i < 4; i++) {
        char buf[KCS_FORMAT_DOUBLE_MAX] = "x";
        CHECK(kcs_format_double(buf, bad[i]) == 0);
        CHECK_STR(buf, "");
    }
}

static void run_many(const char *what, double (*gen)(void), int count)
{
    int bad = 0, longer = 0, worse = 0;
    for (int i = 0; i < count; i++) {
        double v = gen();
        if (!isfinite(v))
            continue;
        if (!check_one(v, &longer, &worse)) {
            if (bad++ < 5) {
                char buf[KCS_FORMAT_DOUBLE_MAX];
                kcs_format_double(buf, v);
                kcst_note("%s: %a printed as '%s'", what, v, buf);
            }
        }
    }
    kcst_note("%s: %d values, %d not round-tripping, %d longer than the reference, %d farther", what, count, bad,
              longer, worse);
    CHECK(bad == 0);
    CHECK(longer == 0);
    CHECK(worse == 0);
}

static double any_bits(void)
{
    return from_bits(next());
}

static double subnormal(void)
{
    return from_bits(next() & 0x800fffffffffffffu);
}

/* Values like explore's: gradients, stiffnesses, speeds, around 1e-6 to 1e6. */
static double plausible(void)
{
    double u = (double)(next() >> 11) * 0x1p-53;
    return ldexp(1.0 + u, (int)(next() % 41) - 20) * ((next() & 1) ? 1 : -1);
}

/* Powers of two (the interval is asymmetric) and short decimals. */
static double edges(void)
{
    uint64_t r = next();
    if (r & 1)
        return ldexp(1.0, (int)(r >> 1) % 2098 - 1074);
    return (double)((r >> 8) % 100000) * pow(10.0, (double)((int)((r >> 40) % 600) - 300));
}

static void test_random_bits(void)
{
    run_many("random bit patterns", any_bits, 150000);
}

static void test_subnormals(void)
{
    run_many("subnormals", subnormal, 30000);
}

static void test_plausible(void)
{
    run_many("plausible values", plausible, 150000);
}

static void test_edges(void)
{
    run_many("powers of two and short decimals", edges, 60000);
}

static const kcst_case cases[] = {
    {"fixed values, negative zero, extremes", test_fixed},
    {"NaN and infinities are not printed", test_not_numbers},
    {"random bit patterns round-trip, shortest", test_random_bits},
    {"subnormals round-trip, shortest", test_subnormals},
    {"explore-like values round-trip, shortest", test_plausible},
    {"powers of two and short decimals", test_edges},
    {NULL, NULL},
};

int main(void)
{
    return kcst_run(cases);
}
