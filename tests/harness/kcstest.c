/* SPDX-License-Identifier: MIT */
/* kcsteer test harness implementation (TAP version 13 subset). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kcstest.h"

static int case_failed;
/* Checks made so far: with KCST_COUNT_CHECKS set, each case's count is noted, so a
 * refactoring of the tests can show it kept every check. */
static unsigned long n_checks;

void kcst_note(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("# ", stdout);
    vprintf(fmt, ap);
    fputc('\n', stdout);
    va_end(ap);
}

void kcst_check(int ok, const char *file, int line, const char *what)
{
    n_checks++;
    if (!ok) {
        case_failed = 1;
        printf("# %s:%d: check failed: %s\n", file, line, what);
    }
}

void kcst_check_rel(double got, double want, double epsrel, const char *file, int line,
                    const char *what)
{
    n_checks++;
    int ok;
    if (isnan(want))
        ok = isnan(got);
    else if (isinf(want))
        ok = got == want;
    else
        ok = isfinite(got) && fabs(got - want) <= epsrel * fabs(want);
    if (!ok) {
        case_failed = 1;
        printf("# %s:%d: %s = %.17g, want %.17g (epsrel %g)\n", file, line, what, got, want,
               epsrel);
    }
}

void kcst_check_abs(double got, double want, double epsabs, const char *file, int line,
                    const char *what)
{
    n_checks++;
    int ok = isfinite(got) && fabs(got - want) <= epsabs;
    if (!ok) {
        case_failed = 1;
        printf("# %s:%d: %s = %.17g, want %.17g (epsabs %g)\n", file, line, what, got, want,
               epsabs);
    }
}

void kcst_check_status(int got, int want, const kcs_error *err, const char *file, int line,
                       const char *what)
{
    n_checks++;
    if (got != want) {
        char buf[1024] = "";
        if (err && got != KCS_OK)
            kcs_error_format(err, buf, sizeof buf);
        case_failed = 1;
        printf("# %s:%d: %s returned %d (%s), want %d: %s\n", file, line, what, got,
               kcs_strerror(got), want, buf);
    }
}

void kcst_check_str(const char *got, const char *want, const char *file, int line,
                    const char *what)
{
    n_checks++;
    if (!got || strcmp(got, want) != 0) {
        case_failed = 1;
        printf("# %s:%d: %s =\n#   \"%s\"\n# want\n#   \"%s\"\n", file, line, what,
               got ? got : "(null)", want);
    }
}

int kcst_run(const kcst_case *cases)
{
    size_t n = 0;
    while (cases[n].name)
        n++;
    printf("1..%zu\n", n);
    const int count = getenv("KCST_COUNT_CHECKS") != NULL;
    for (size_t i = 0; i < n; i++) {
        case_failed = 0;
        n_checks = 0;
        cases[i].fn();
        if (count)
            printf("# %lu checks\n", n_checks);
        printf("%s %zu - %s\n", case_failed ? "not ok" : "ok", i + 1, cases[i].name);
        fflush(stdout);
    }
    return 0;
}

/* The path of @p rel under the source root, in @p buf. */
static const char *source_path(char *buf, size_t size, const char *rel)
{
    const char *root = getenv("KCS_SOURCE_ROOT");
    snprintf(buf, size, "%s/%s", root ? root : "../..", rel);
    return buf;
}

/* 1 when @p rc is KCS_OK; else notes the file that did not load. */
static int loaded(int rc, const char *path)
{
    if (rc != KCS_OK)
        kcst_note("cannot load %s", path);
    return rc == KCS_OK;
}

kcs_design *kcst_load_design(const char *rel)
{
    char path[1024];
    kcs_design *d = NULL;
    loaded(kcs_design_load_file(&d, source_path(path, sizeof path, rel), NULL), path);
    return d;
}

kcs_spec *kcst_load_spec(const char *rel)
{
    char path[1024];
    kcs_spec *s = NULL;
    loaded(kcs_spec_load_file(&s, source_path(path, sizeof path, rel), NULL), path);
    return s;
}

kcs_vehicle kcst_buick(void)
{
    kcs_vehicle v;
    memset(&v, 0, sizeof v);
    v.mass_kg = 2045.0;
    v.yaw_inertia_kgm2 = 5428.0;
    v.a_m = 1.488;
    v.b_m = 1.712;
    v.roll.gradient_rad_per_mps2 = 0.0;
    v.roll.stiffness_distribution_front = 0.5;
    v.front.stiffness_model = KCS_STIFFNESS_AXLE;
    v.front.axle_cornering_stiffness_n_per_rad = 77850.0;
    v.rear.stiffness_model = KCS_STIFFNESS_AXLE;
    v.rear.axle_cornering_stiffness_n_per_rad = 76510.0;
    return v;
}
