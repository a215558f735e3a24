/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: shortest round-trip formatting of doubles (include/kcsteer/numfmt.h).
 *
 * v is scaled by 10^k so that it lands in [1e16, 1e17), where its 17 significant digits
 * are the integer part, together with the bounds of the interval of reals that round to v
 * (half an ulp each side, a quarter below a power of 2; closed when v's significand is
 * even, as strtod rounds ties to even). The integers inside the interval are found, the
 * trailing digits removed while a multiple of 10 stays inside (as Ryu does), and the
 * candidate nearest v taken. Three paths compute that:
 *
 * - exact, in 128-bit integers, for k in [0, 27] (5^k < 2^63): |v| in about [1e-11, 1e16],
 *   which holds nearly every value a design or a metric has;
 * - x87 extended precision (64-bit significand) elsewhere: the scaled values are off by at
 *   most about 0.02 of a unit (powl and one product), so a decision is taken only when no
 *   boundary lies within 1/16 of a unit of it;
 * - otherwise (and where long double is not the x87 format), snprintf("%.*e") and strtod()
 *   for 1 to 17 digits, which is exact and slow.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/numfmt.h>

#define P10_MIN (-300)
#define P10_MAX 345

/* Writes sign, the @p n digits @p d (no trailing zeros) with decimal exponent @p x. */
static size_t layout(char *buf, int neg, const char *d, int n, int x)
{
    char *p = buf;
    if (neg)
        *p++ = '-';
    if (x >= -5 && x < 16) {
        if (x < 0) {
            *p++ = '0';
            *p++ = '.';
            for (int i = -1; i > x; i--)
                *p++ = '0';
            memcpy(p, d, (size_t)n);
            p += n;
        } else if (n <= x + 1) {
            memcpy(p, d, (size_t)n);
            p += n;
            for (int i = n; i <= x; i++)
                *p++ = '0';
        } else {
            memcpy(p, d, (size_t)x + 1);
            p += x + 1;
            *p++ = '.';
            memcpy(p, d + x + 1, (size_t)(n - x - 1));
            p += n - x - 1;
        }
    } else {
        *p++ = d[0];
        if (n > 1) {
            *p++ = '.';
            memcpy(p, d + 1, (size_t)n - 1);
            p += n - 1;
        }
        p += sprintf(p, "e%c%02d", x < 0 ? '-' : '+', x < 0 ? -x : x);
    }
    *p = '\0';
    return (size_t)(p - buf);
}

static uint64_t pow5[28], pow10u[18];
static double pow10d[P10_MAX - P10_MIN + 1];
#if LDBL_MANT_DIG == 64
static long double p10[P10_MAX - P10_MIN + 1];
#endif
static volatile int tables_ready;

/* Built on first use; a race only computes the same tables twice. */
static void tables_init(void)
{
    pow5[0] = pow10u[0] = 1;
    for (int i = 1; i < 28; i++)
        pow5[i] = pow5[i - 1] * 5;
    for (int i = 1; i < 18; i++)
        pow10u[i] = pow10u[i - 1] * 10;
    for (int k = P10_MIN; k <= P10_MAX; k++) {
        pow10d[k - P10_MIN] = pow(10.0, (double)k); /* only to estimate exponents */
#if LDBL_MANT_DIG == 64
        p10[k - P10_MIN] = powl(10.0L, (long double)k);
#endif
    }
    tables_ready = 1;
}

/* Writes c 10^e10 (c >= 1) through layout(). */
static size_t put_scaled(char *buf, int neg, uint64_t c, int e10)
{
    static const char pairs[] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                                "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                                "8081828384858687888990919293949596979899";
    char t[24];
    int nt = 24;
    while (c >= 100) {
        const unsigned r = (unsigned)(c % 100);
        c /= 100;
        t[--nt] = pairs[2 * r + 1];
        t[--nt] = pairs[2 * r];
    }
    if (c >= 10) {
        t[--nt] = pairs[2 * c + 1];
        t[--nt] = pairs[2 * c];
    } else {
        t[--nt] = (char)('0' + c);
    }
    const char *d = t + nt;
    int n = 24 - nt;
    int x10 = e10 + n - 1;
    while (n > 1 && d[n - 1] == '0')
        n--;
    return layout(buf, neg, d, n, x10);
}

/* put_scaled() of @p c held to the interval [@p vl, @p vh] of digit strings that read back
 * as the value (rounding may step just outside it). */
static size_t put_clamped(char *buf, int neg, uint64_t c, uint64_t vl, uint64_t vh, int e10)
{
    if (c < vl)
        c = vl;
    if (c > vh)
        c = vh;
    return put_scaled(buf, neg, c, e10);
}

/* Removes the trailing digits while a multiple of 10 stays in [*vl, *vh]; the count. */
static int trim(uint64_t *vl, uint64_t *vh)
{
    int j = 0;
    while (*vh / 10 >= (*vl + 9) / 10 && j < 17) {
        *vh /= 10;
        *vl = (*vl + 9) / 10;
        j++;
    }
    return j;
}

#if defined(__SIZEOF_INT128__)
__extension__ typedef unsigned __int128 u128; /* GCC and Clang; -Wpedantic */

/* Exact for 10^k, k in [0, 27] (5^27 < 2^63): v in about [1e-11, 1e17), normal. v = m 2^q,
 * and every quantity times 4 is an integer times 2^(q + k - 2): x = 4m 5^k, the bounds
 * (4m +- 2) 5^k, or (4m - 1) 5^k below a power of 2. 0 when v is outside that range. */
static size_t exact(char *buf, double v, int k, uint64_t m, int e2)
{
    const double a = fabs(v);
    if (k < 0 || k > 27 || a < DBL_MIN)
        return 0;
    const int q = e2 - 53, sh = -(q + k - 2);
    const uint64_t p5 = pow5[k];
    const int pow2 = m == (UINT64_C(1) << 52) && a >= 2 * DBL_MIN;
    u128 X = (u128)(4 * m) * p5, H = (u128)(4 * m + 2) * p5, L = (u128)(4 * m - (pow2 ? 1 : 2)) * p5;
    if (sh < 0) {
        X <<= -sh;
        H <<= -sh;
        L <<= -sh;
    }
    const int s = sh > 0 ? sh : 0;
    if (s > 120)
        return 0;
    const u128 one = (u128)1 << s, mask = one - 1;
    const int closed = (m & 1) == 0; /* a boundary rounds to v (ties to even) */
    uint64_t vh = (uint64_t)(H >> s), vl = (uint64_t)(L >> s) + ((L & mask) != 0);
    if ((H & mask) == 0 && !closed)
        vh--;
    if ((L & mask) == 0 && !closed)
        vl++;
    if ((X >> s) < (u128)1e16 || (X >> s) >= (u128)1e17 || vl > vh)
        return 0;
    const int j = trim(&vl, &vh);
    /* c = x / 10^j rounded to nearest, ties to even: x = xi + frac, xi = c 10^j + r. */
    const uint64_t p10j = pow10u[j];
    const uint64_t xi = (uint64_t)(X >> s);
    const int frac = (X & mask) != 0;
    /* j is 0 or 1 for most values (16 or 17 digits): no division by a variable then */
    uint64_t c = j == 0 ? xi : j == 1 ? xi / 10 : xi / p10j;
    const uint64_t r = xi - c * p10j;
    if (j == 0 ? (X & mask) > (one >> 1) || ((X & mask) == (one >> 1) && s > 0 && (c & 1))
               : 2 * r > p10j || (2 * r == p10j && (frac || (c & 1))))
        c++;
    return put_clamped(buf, v < 0, c, vl, vh, j - k);
}
#endif

/* The exact path: the first precision whose correctly rounded decimal reads back. */
static size_t slow(char *buf, double v)
{
    char tmp[40];
    int p = 1;
    for (; p < 17; p++) {
        snprintf(tmp, sizeof tmp, "%.*e", p - 1, v);
        if (strtod(tmp, NULL) == v)
            break;
    }
    snprintf(tmp, sizeof tmp, "%.*e", p - 1, v);
    /* tmp: [-]d[.ddd]e[+-]XX */
    const char *s = tmp + (tmp[0] == '-');
    char d[20];
    int n = 0;
    for (; *s && *s != 'e'; s++)
        if (*s != '.')
            d[n++] = *s;
    int x = atoi(s + 1);
    while (n > 1 && d[n - 1] == '0')
        n--;
    return layout(buf, v < 0, d, n, x);
}

#if LDBL_MANT_DIG == 64

/* 1 when @p a lies within 1/16 of an integer (too close to decide here). */
static int near_int(long double a)
{
    long double f = a - floorl(a);
    return f < 0.0625L || f > 0.9375L;
}

/* The extended-precision path; 0 when it cannot decide. */
static size_t fast(char *buf, double v, int k)
{
    const double a = fabs(v);
    int e2;
    (void)frexp(a, &e2); /* a = m 2^e2, m in [0.5, 1) */
    if (k < P10_MIN + 1 || k > P10_MAX - 1)
        return 0;
    /* The interval's half-widths: half an ulp above; below, a quarter at a power of 2
     * (not for the smallest normal exponent, whose spacing below is the same). */
    const long double ulp = (a >= DBL_MIN) ? ldexpl(1.0L, e2 - 53) : ldexpl(1.0L, -1074);
    const int pow2 = a >= 2 * DBL_MIN && ldexp(0.5, e2) == a;
    long double x = (long double)a * p10[k - P10_MIN];
    if (x < 1e16L) {
        k++;
        x = (long double)a * p10[k - P10_MIN];
    } else if (x >= 1e17L) {
        k--;
        x = (long double)a * p10[k - P10_MIN];
    }
    if (x < 1e16L || x >= 1e17L || k < P10_MIN || k > P10_MAX)
        return 0;
    const long double hi = ((long double)a + 0.5L * ulp) * p10[k - P10_MIN];
    const long double lo = ((long double)a - (pow2 ? 0.25L : 0.5L) * ulp) * p10[k - P10_MIN];
    if (near_int(hi) || near_int(lo))
        return 0;
    uint64_t vh = (uint64_t)floorl(hi), vl = (uint64_t)floorl(lo) + 1;
    if (vl > vh)
        return 0;
    const int j = trim(&vl, &vh);
    const uint64_t q = pow10u[j];
    const long double r = x / (long double)q; /* q = 10^j is exact */
    const long double f = r - floorl(r);
    if (f > 0.4375L && f < 0.5625L)
        return 0;
    uint64_t c = (uint64_t)floorl(r) + (f >= 0.5L);
    return put_clamped(buf, v < 0, c, vl, vh, j - k);
}
#endif

size_t kcs_format_double(char *buf, double v)
{
    if (!isfinite(v)) {
        buf[0] = '\0';
        return 0;
    }
    if (v == 0.0) {
        return (size_t)sprintf(buf, signbit(v) ? "-0" : "0");
    }
    if (!tables_ready)
        tables_init();
    /* floor(log10 |v|): from the binary exponent, then one comparison (an estimate: a
     * wrong one is caught by the paths below, which check where v lands) */
    const double a = fabs(v);
    uint64_t bits;
    memcpy(&bits, &a, 8);
    const int be = (int)(bits >> 52);
    const uint64_t m = (bits & ((UINT64_C(1) << 52) - 1)) | (be ? UINT64_C(1) << 52 : 0);
    const int e2 = be ? be - 1022 : -1021; /* a = m 2^(e2 - 53), as frexp gives e2 for normals */
    int x10 = ((e2 - 1) * 78913) >> 18; /* floor((e2 - 1) log10 2), exact for |e2| < 1650 */
    if (x10 + 1 >= P10_MIN && x10 + 1 <= P10_MAX && a >= pow10d[x10 + 1 - P10_MIN])
        x10++;
    const int k = 16 - x10;
    size_t n = 0;
#if defined(__SIZEOF_INT128__)
    n = exact(buf, v, k, m, e2);
    if (!n)
        n = exact(buf, v, k + 1, m, e2); /* log10 rounded up to the next power of 10 */
#endif
#if LDBL_MANT_DIG == 64
    if (!n)
        n = fast(buf, v, k);
#endif
    if (n)
        return n;
    return slow(buf, v);
}
