/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the exploration sample plans and statistics (src/study/explore.c): grid count
 * and corners, the Sobol sequence's first points, LHS stratification, Monte Carlo mean
 * and sigma, determinism and block reproducibility, the Welford merge, and the
 * probability of a target the base design meets whatever the free parameters.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/kcsteer.h>

#include "kcstest.h"

static kcs_spec fake;

static kcs_spec *box(size_t n)
{
    memset(&fake, 0, sizeof fake);
    fake.n_free = n;
    for (size_t i = 0; i < n; i++) {
        fake.free[i].lower = -1.0 - (double)i;
        fake.free[i].upper = 2.0 + (double)i;
        fake.free[i].base = 0.5;
    }
    return &fake;
}

static void test_grid(void)
{
    kcs_explore_plan p;
    kcs_error e;
    CHECK_OK(kcs_explore_plan_init(&p, box(3), KCS_EXPLORE_GRID, KCS_EXPLORE_NORMAL, 1000, 1, &e), &e);
    CHECK(p.levels == 10);
    CHECK(p.n_samples == 1000);
    CHECK_OK(kcs_explore_plan_init(&p, box(2), KCS_EXPLORE_GRID, KCS_EXPLORE_NORMAL, 2, 1, &e), &e);
    CHECK(p.levels == 2 && p.n_samples == 4);
    double x[8];
    CHECK_OK(kcs_explore_samples(&p, 0, 4, x, &e), &e);
    CHECK(x[0] == -1.0 && x[1] == -2.0); /* last parameter fastest */
    CHECK(x[2] == -1.0 && x[3] == 3.0);
    CHECK(x[4] == 2.0 && x[5] == -2.0);
    CHECK(x[6] == 2.0 && x[7] == 3.0);
    CHECK_STATUS(kcs_explore_samples(&p, 3, 2, x, &e), KCS_EINVAL, &e);
    CHECK_STATUS(kcs_explore_plan_init(&p, box(32), KCS_EXPLORE_GRID, KCS_EXPLORE_NORMAL, 1000000, 1, &e),
                 KCS_OK, &e);
    CHECK(p.levels == 2 && p.n_samples == 4294967296ull);
}

static void test_sobol(void)
{
    kcs_explore_plan p;
    kcs_error e;
    kcs_spec *s = box(2);
    for (size_t i = 0; i < 2; i++) {
        s->free[i].lower = 0.0;
        s->free[i].upper = 1.0;
    }
    CHECK_OK(kcs_explore_plan_init(&p, s, KCS_EXPLORE_SOBOL, KCS_EXPLORE_NORMAL, 8, 1, &e), &e);
    double x[16], y[4];
    CHECK_OK(kcs_explore_samples(&p, 0, 8, x, &e), &e);
    CHECK(x[0] == 0.5 && x[1] == 0.5);
    CHECK(x[2] == 0.75 && x[3] == 0.25);
    CHECK(x[4] == 0.25 && x[5] == 0.75);
    CHECK(x[6] == 0.375 && x[7] == 0.375);
    CHECK_OK(kcs_explore_samples(&p, 5, 2, y, &e), &e);
    CHECK(memcmp(y, x + 10, sizeof y) == 0);
    CHECK_STATUS(kcs_explore_plan_init(&p, box(32), KCS_EXPLORE_SOBOL, KCS_EXPLORE_NORMAL, 8, 1, &e), KCS_OK, &e);
}

static void test_lhs_strata(void)
{
    kcs_explore_plan p;
    kcs_error e;
    enum { N = 3000, D = 5 };
    CHECK_OK(kcs_explore_plan_init(&p, box(D), KCS_EXPLORE_LHS, KCS_EXPLORE_NORMAL, N, 42, &e), &e);
    double *x = malloc(sizeof(double) * N * D);
    unsigned char *seen = calloc(N, 1);
    CHECK_OK(kcs_explore_samples(&p, 0, N, x, &e), &e);
    for (size_t d = 0; d < D; d++) {
        memset(seen, 0, N);
        size_t dup = 0;
        for (size_t k = 0; k < N; k++) {
            double u = (x[k * D + d] - p.lower[d]) / (p.upper[d] - p.lower[d]);
            size_t st = (size_t)floor(u * N);
            if (st >= N || seen[st]++)
                dup++;
        }
        CHECK(dup == 0);
    }
    free(seen);
    free(x);
}

static void test_montecarlo_moments(void)
{
    kcs_explore_plan p;
    kcs_error e;
    enum { N = 100000 };
    double *x = malloc(sizeof(double) * N * 2);
    for (int dist = 0; dist < 2; dist++) {
        CHECK_OK(kcs_explore_plan_init(&p, box(2), KCS_EXPLORE_MONTECARLO, (kcs_explore_dist)dist, N, 7, &e), &e);
        CHECK_OK(kcs_explore_samples(&p, 0, N, x, &e), &e);
        for (size_t d = 0; d < 2; d++) {
            kcs_explore_stat *st = kcs_explore_stat_new(-10.0, 10.0, 20);
            CHECK(st != NULL);
            if (!st)
                continue;
            const kcs_explore_summary *sm = kcs_explore_stat_summary(st);
            for (size_t k = 0; k < N; k++)
                kcs_explore_stat_add(st, x[k * 2 + d]);
            double w = p.upper[d] - p.lower[d];
            double mean = dist == KCS_EXPLORE_NORMAL ? 0.5 : 0.5 * (p.lower[d] + p.upper[d]);
            double sigma = dist == KCS_EXPLORE_NORMAL ? w / 6.0 : w / sqrt(12.0);
            /* 5 standard errors of the mean; sigma within 2 % (SE of s ~ sigma/sqrt(2N) = 0.2 %). */
            CHECK_ABS(sm->mean, mean, 5.0 * sigma / sqrt((double)N));
            CHECK_REL(kcs_explore_stat_stddev(st), sigma, 0.02);
            if (dist == KCS_EXPLORE_NORMAL)
                CHECK_ABS(kcs_explore_stat_quantile(st, 0.5), 0.5, 0.05);
            kcs_explore_stat_free(st);
        }
    }
    free(x);
}

static void test_determinism_and_blocks(void)
{
    kcs_explore_method methods[] = {KCS_EXPLORE_MONTECARLO, KCS_EXPLORE_LHS, KCS_EXPLORE_SOBOL, KCS_EXPLORE_GRID};
    enum { N = 5000, D = 3 };
    double *a = malloc(sizeof(double) * N * D), *b = malloc(sizeof(double) * N * D);
    for (size_t m = 0; m < 4; m++) {
        kcs_explore_plan p;
        kcs_error e;
        CHECK_OK(kcs_explore_plan_init(&p, box(D), methods[m], KCS_EXPLORE_NORMAL, N, 99, &e), &e);
        size_t n = (size_t)p.n_samples < N ? (size_t)p.n_samples : N;
        CHECK_OK(kcs_explore_samples(&p, 0, n, a, &e), &e);
        CHECK_OK(kcs_explore_samples(&p, 0, n, b, &e), &e);
        CHECK(memcmp(a, b, sizeof(double) * n * D) == 0);
        /* ranges across and inside blocks: [1000, 2100), [2047, 2049), [3, 4) */
        size_t ranges[][2] = {{1000, 1100}, {2047, 2}, {3, 1}, {n - 7, 7}};
        for (size_t r = 0; r < 4; r++) {
            CHECK_OK(kcs_explore_samples(&p, ranges[r][0], ranges[r][1], b, &e), &e);
            CHECK(memcmp(a + ranges[r][0] * D, b, sizeof(double) * ranges[r][1] * D) == 0);
        }
        if (methods[m] == KCS_EXPLORE_MONTECARLO) {
            kcs_explore_plan q;
            CHECK_OK(kcs_explore_plan_init(&q, box(D), methods[m], KCS_EXPLORE_NORMAL, N, 100, &e), &e);
            CHECK_OK(kcs_explore_samples(&q, 0, 10, b, &e), &e);
            CHECK(memcmp(a, b, sizeof(double) * 10 * D) != 0);
        }
    }
    free(a);
    free(b);
}

static void test_welford_merge(void)
{
    kcs_explore_stat *all = kcs_explore_stat_new(0.0, 100.0, 20);
    kcs_explore_stat *p1 = kcs_explore_stat_new(0.0, 100.0, 20);
    kcs_explore_stat *p2 = kcs_explore_stat_new(0.0, 100.0, 20);
    CHECK(all && p1 && p2);
    if (!all || !p1 || !p2) {
        kcs_explore_stat_free(all), kcs_explore_stat_free(p1), kcs_explore_stat_free(p2);
        return;
    }
    for (int i = 0; i < 10000; i++) {
        double x = 50.0 + 30.0 * sin((double)i * 0.37) + (double)(i % 7);
        kcs_explore_stat_add(all, x);
        kcs_explore_stat_add(i < 3333 ? p1 : p2, x);
    }
    kcs_explore_stat_add(p2, (double)NAN);
    kcs_explore_stat_merge(p1, p2);
    const kcs_explore_summary *s1 = kcs_explore_stat_summary(p1);
    const kcs_explore_summary *sa = kcs_explore_stat_summary(all);
    CHECK(s1->n == sa->n && s1->n_nan == 1);
    CHECK_REL(s1->mean, sa->mean, 1e-13);
    CHECK_REL(kcs_explore_stat_stddev(p1), kcs_explore_stat_stddev(all), 1e-12);
    CHECK(s1->min == sa->min && s1->max == sa->max);
    for (unsigned b = 0; b < 20; b++)
        CHECK(kcs_explore_stat_bin(p1, b) == kcs_explore_stat_bin(all, b));
    CHECK(kcs_explore_stat_quantile(p1, 0.95) == kcs_explore_stat_quantile(all, 0.95));
    kcs_explore_stat_free(all), kcs_explore_stat_free(p1), kcs_explore_stat_free(p2);
}

/* What explore's workers do: statistics of each block packed, cleared, and merged in block
 * order into the total, against one pass over every value (and a two-pass mean here). */
static void test_packed_blocks(void)
{
    kcs_explore_stat *all = kcs_explore_stat_new(0.0, 100.0, 20);
    kcs_explore_stat *blk = kcs_explore_stat_new(0.0, 100.0, 20);
    kcs_explore_stat *tot = kcs_explore_stat_new(0.0, 100.0, 20);
    kcs_explore_stat *other = kcs_explore_stat_new(0.0, 100.0, 10);
    static char buf[1 << 16];
    CHECK(all && blk && tot && other);
    if (!all || !blk || !tot || !other || kcs_explore_stat_packed_max(blk) > sizeof buf) {
        kcs_explore_stat_free(all), kcs_explore_stat_free(blk), kcs_explore_stat_free(tot);
        kcs_explore_stat_free(other);
        return;
    }
    double sum = 0.0;
    int n = 0;
    for (int b = 0; b < 10; b++) {
        kcs_explore_stat_clear(blk);
        for (int i = 0; i < 1024; i++) {
            /* -10..110: values below and above the range land in the edge bins */
            double x = 50.0 + 60.0 * sin((double)(b * 1024 + i) * 0.37);
            if (i == 5)
                x = (double)NAN;
            kcs_explore_stat_add(all, x);
            kcs_explore_stat_add(blk, x);
            if (isfinite(x))
                sum += x, n++;
        }
        size_t len = kcs_explore_stat_pack(buf, blk);
        CHECK(len > 0 && len <= kcs_explore_stat_packed_max(blk));
        CHECK(kcs_explore_stat_merge_packed(tot, buf, len) == len);
    }
    const kcs_explore_summary *st = kcs_explore_stat_summary(tot), *sa = kcs_explore_stat_summary(all);
    CHECK(st->n == 10230 && sa->n == 10230 && st->n_nan == 10);
    CHECK(st->below == sa->below && st->above == sa->above && st->below > 0 && st->above > 0);
    CHECK(st->min == sa->min && st->max == sa->max);
    CHECK_REL(st->mean, sum / n, 1e-13);
    CHECK_REL(kcs_explore_stat_stddev(tot), kcs_explore_stat_stddev(all), 1e-12);
    for (unsigned b = 0; b < 20; b++)
        CHECK(kcs_explore_stat_bin(tot, b) == kcs_explore_stat_bin(all, b));
    for (double p = 0.01; p < 1.0; p += 0.07)
        CHECK(kcs_explore_stat_quantile(tot, p) == kcs_explore_stat_quantile(all, p));

    /* Only the cells that are not empty: three values in two cells take two of the
     * 20 x KCS_EXPLORE_FINE cells' room. */
    kcs_explore_stat_clear(blk);
    kcs_explore_stat_add(blk, 1.0);
    kcs_explore_stat_add(blk, 1.01);
    kcs_explore_stat_add(blk, 99.0);
    size_t len = kcs_explore_stat_pack(buf, blk);
    CHECK(len == kcs_explore_stat_packed_max(blk) - (20 * KCS_EXPLORE_FINE - 2) * 12);
    /* Cut short or of other bins: refused, the target unchanged. */
    CHECK(kcs_explore_stat_merge_packed(tot, buf, len - 1) == 0);
    CHECK(kcs_explore_stat_merge_packed(other, buf, len) == 0);
    CHECK(kcs_explore_stat_summary(tot)->n == 10230 && kcs_explore_stat_summary(other)->n == 0);
    CHECK(kcs_explore_stat_merge_packed(tot, buf, len) == len);
    CHECK(kcs_explore_stat_summary(tot)->n == 10233 && kcs_explore_stat_summary(tot)->max == sa->max);
    kcs_explore_stat_free(all), kcs_explore_stat_free(blk), kcs_explore_stat_free(tot);
    kcs_explore_stat_free(other);
}

static void test_probability_one(void)
{
    const char *root = getenv("KCS_SOURCE_ROOT");
    char path[4096];
    snprintf(path, sizeof path, "%s/specs/sedan-targets.yaml", root ? root : "..");
    kcs_diag_list diags;
    kcs_diag_init(&diags);
    kcs_spec *spec = NULL;
    CHECK(kcs_spec_load_file(&spec, path, &diags) == KCS_OK);
    kcs_diag_dispose(&diags);
    if (!spec)
        return;
    /* Target 3, torque_gradient_0g_Nm_per_g 20..28, does not depend on the free parameters. */
    CHECK_STR(spec->targets[2].name, "torque_gradient_0g_Nm_per_g");
    kcs_explore_plan p;
    kcs_error e;
    CHECK_OK(kcs_explore_plan_init(&p, spec, KCS_EXPLORE_MONTECARLO, KCS_EXPLORE_NORMAL, 200, 3, &e), &e);
    static double x[200 * KCS_SPEC_MAX_FREE];
    CHECK_OK(kcs_explore_samples(&p, 0, 200, x, &e), &e);
    kcs_vehicle v = *kcs_design_vehicle(spec->base);
    size_t met = 0, met_k = 0;
    for (size_t k = 0; k < 200; k++) {
        for (size_t i = 0; i < spec->n_free; i++)
            kcs_vehicle_field_set(&v, &spec->free[i].field, x[k * spec->n_free + i]);
        double val;
        CHECK_OK(kcs_metric_eval(&val, spec->targets[2].metric, &v, &spec->targets[2].args, &e), &e);
        met += kcs_explore_margin(&spec->targets[2], val) >= 0.0;
        CHECK_OK(kcs_metric_eval(&val, spec->targets[0].metric, &v, &spec->targets[0].args, &e), &e);
        met_k += kcs_explore_margin(&spec->targets[0], val) >= 0.0;
    }
    CHECK(met == 200);
    CHECK(met_k < 200);
    CHECK(kcs_explore_margin(&spec->targets[0], (double)NAN) < 0.0);
    kcs_spec_free(spec);
}

int main(void)
{
    static const kcst_case cases[] = {
        {"grid: levels, count, corners, last parameter fastest", test_grid},
        {"sobol: first points of the sequence; skipping", test_sobol},
        {"lhs: one sample per stratum per dimension", test_lhs_strata},
        {"montecarlo: mean and sigma of 100000 samples (normal, uniform)", test_montecarlo_moments},
        {"determinism for a seed; ranges equal a full run's", test_determinism_and_blocks},
        {"welford merge equals one pass; histograms add", test_welford_merge},
        {"packed block statistics merged in order equal one pass", test_packed_blocks},
        {"probability 1 for a target independent of the free parameters", test_probability_one},
        {NULL, NULL},
    };
    return kcst_run(cases);
}
