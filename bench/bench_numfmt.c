/* SPDX-License-Identifier: MIT */
/* kcsteer benchmark: kcs_format_double (shortest round trip) against printf's %.12g and
 * %.17g, ns per number by the thread's CPU time, on values like explore's rows.
 * usage: bench-numfmt [COUNT] */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <kcsteer/numfmt.h>

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

int main(int argc, char **argv)
{
    const size_t n = argc > 1 ? (size_t)strtoull(argv[1], NULL, 10) : 2000000;
    double *v = malloc(n * sizeof *v);
    if (!v)
        return 1;
    uint64_t s = 1;
    for (size_t i = 0; i < n; i++) {
        s = s * 6364136223846793005u + 1442695040888963407u;
        const double u = (double)(s >> 11) * 0x1p-53;
        /* gradients (0.04 +- 10 %), K (2.6 deg/g), speeds (24 m/s) in turn */
        v[i] = (i % 3 == 0 ? 0.04 : i % 3 == 1 ? 2.6 : 24.3) * (0.9 + 0.2 * u);
    }
    char buf[40];
    size_t total = 0;
    double t = cpu_s();
    for (size_t i = 0; i < n; i++)
        total += kcs_format_double(buf, v[i]);
    const double t_kcs = cpu_s() - t;
    t = cpu_s();
    for (size_t i = 0; i < n; i++)
        total += (size_t)snprintf(buf, sizeof buf, "%.12g", v[i]);
    const double t_12 = cpu_s() - t;
    t = cpu_s();
    for (size_t i = 0; i < n; i++)
        total += (size_t)snprintf(buf, sizeof buf, "%.17g", v[i]);
    const double t_17 = cpu_s() - t;
    printf("%zu numbers: kcs_format_double %.1f ns, %%.12g %.1f ns (not a round trip), %%.17g %.1f ns "
           "(round trip, not shortest)  [%zu bytes]\n",
           n, t_kcs / (double)n * 1e9, t_12 / (double)n * 1e9, t_17 / (double)n * 1e9, total);
    free(v);
    return 0;
}
