/* SPDX-License-Identifier: MIT */
/*
 * Design-space exploration: counter-based sample plans and constant-memory statistics
 * (include/kcsteer/explore.h, docs/explore.md).
 *
 * Determinism: Monte Carlo and LHS draw from a gsl_rng mt19937 seeded per block of
 * KCS_EXPLORE_BLOCK samples with splitmix64(seed, block); inside a block the samples are
 * drawn in order, so a range starting mid-block regenerates the block's earlier samples
 * and discards them. LHS strata come from a keyed bijection of [0, N) (a 4-round Feistel
 * network with cycle walking) per dimension instead of a stored shuffled permutation:
 * constant memory, and sample k's stratum depends only on (seed, dimension, k).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_qrng.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <kcsteer/explore.h>

#include "../base/base.h"

static uint64_t splitmix64(uint64_t x)
{
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

static uint64_t mix2(uint64_t a, uint64_t b)
{
    return splitmix64(splitmix64(a) ^ (b + 0x632be59bd9b4e019ull));
}

static void set_error(kcs_error *err, int code, const char *msg)
{
    if (!err)
        return;
    memset(err, 0, sizeof *err);
    err->code = code;
    snprintf(err->message, sizeof err->message, "%s", msg);
}

int kcs_explore_plan_init(kcs_explore_plan *plan, const kcs_spec *spec, kcs_explore_method method,
                          kcs_explore_dist dist, uint64_t requested, uint64_t seed, kcs_error *err)
{
    memset(plan, 0, sizeof *plan);
    plan->method = method;
    plan->dist = dist;
    plan->seed = seed;
    plan->n_dims = spec->n_free;
    for (size_t i = 0; i < spec->n_free; i++) {
        plan->lower[i] = spec->free[i].lower;
        plan->upper[i] = spec->free[i].upper;
        plan->base[i] = spec->free[i].base;
    }
    if (requested < 1 || plan->n_dims < 1) {
        set_error(err, KCS_EINVAL, "explore: at least one sample and one free parameter are needed");
        return KCS_EINVAL;
    }
    plan->n_samples = requested;
    switch (method) {
    case KCS_EXPLORE_GRID: {
        double l = round(pow((double)requested, 1.0 / (double)plan->n_dims));
        if (l < 2.0)
            l = 2.0;
        double total = pow(l, (double)plan->n_dims);
        if (!(total <= 9007199254740992.0) || l > 4294967295.0) {
            char msg[160];
            snprintf(msg, sizeof msg, "explore: a grid of %g levels over %zu parameters is %g samples, more than 2^53",
                     l, plan->n_dims, total);
            set_error(err, KCS_EINVAL, msg);
            return KCS_EINVAL;
        }
        plan->levels = (unsigned)l;
        plan->n_samples = (uint64_t)total;
        break;
    }
    case KCS_EXPLORE_SOBOL:
        if (plan->n_dims > KCS_EXPLORE_SOBOL_MAX_DIM) {
            set_error(err, KCS_EINVAL, "explore: Sobol sequences have at most 40 dimensions (GSL)");
            return KCS_EINVAL;
        }
        break;
    case KCS_EXPLORE_LHS:
    case KCS_EXPLORE_MONTECARLO:
        break;
    default:
        set_error(err, KCS_EINVAL, "explore: unknown method");
        return KCS_EINVAL;
    }
    return KCS_OK;
}

/* A keyed bijection of [0, n): Feistel network on 2h bits, cycle walking into [0, n). */
static uint64_t permute(uint64_t k, uint64_t n, uint64_t key)
{
    unsigned bits = 2;
    while (bits < 64 && (1ull << bits) < n)
        bits++;
    unsigned h = (bits + 1) / 2;
    uint64_t mask = (1ull << h) - 1;
    uint64_t x = k;
    do {
        uint64_t l = x >> h, r = x & mask;
        for (unsigned round = 0; round < 4; round++) {
            uint64_t f = mix2(key + round, r) & mask;
            uint64_t t = r;
            r = l ^ f;
            l = t;
        }
        x = (l << h) | r;
    } while (x >= n);
    return x;
}

static void grid_sample(const kcs_explore_plan *p, uint64_t k, double *x)
{
    for (size_t d = p->n_dims; d-- > 0;) {
        uint64_t i = k % p->levels;
        k /= p->levels;
        x[d] = p->lower[d] + (p->upper[d] - p->lower[d]) * (double)i / (double)(p->levels - 1);
    }
}

static int sobol_samples(const kcs_explore_plan *p, uint64_t first, size_t count, double *out,
                         kcs_error *err)
{
    gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)p->n_dims);
    if (!q) {
        set_error(err, KCS_ENOMEM, "explore: out of memory");
        return KCS_ENOMEM;
    }
    double u[KCS_EXPLORE_SOBOL_MAX_DIM];
    for (uint64_t i = 0; i < first; i++)
        gsl_qrng_get(q, u);
    for (size_t s = 0; s < count; s++) {
        gsl_qrng_get(q, u);
        for (size_t d = 0; d < p->n_dims; d++)
            out[s * p->n_dims + d] = p->lower[d] + (p->upper[d] - p->lower[d]) * u[d];
    }
    gsl_qrng_free(q);
    return KCS_OK;
}

/* One sample of a block's stream (MC or LHS), drawn in order from @p r. */
static void random_sample(const kcs_explore_plan *p, gsl_rng *r, uint64_t k, double *x)
{
    for (size_t d = 0; d < p->n_dims; d++) {
        double lo = p->lower[d], hi = p->upper[d];
        if (p->method == KCS_EXPLORE_LHS) {
            uint64_t stratum = permute(k, p->n_samples, mix2(p->seed, 0x4c48530000ull + d));
            double u = ((double)stratum + gsl_rng_uniform(r)) / (double)p->n_samples;
            x[d] = lo + (hi - lo) * u;
        } else if (p->dist == KCS_EXPLORE_UNIFORM) {
            x[d] = gsl_ran_flat(r, lo, hi);
        } else {
            x[d] = p->base[d] + gsl_ran_gaussian_ziggurat(r, (hi - lo) / 6.0);
        }
    }
}

int kcs_explore_samples(const kcs_explore_plan *p, uint64_t first, size_t count, double *out,
                        kcs_error *err)
{
    if (first > p->n_samples || count > p->n_samples - first) {
        set_error(err, KCS_EINVAL, "explore: sample index beyond the plan");
        return KCS_EINVAL;
    }
    if (count == 0)
        return KCS_OK;
    switch (p->method) {
    case KCS_EXPLORE_GRID:
        for (size_t s = 0; s < count; s++)
            grid_sample(p, first + s, out + s * p->n_dims);
        return KCS_OK;
    case KCS_EXPLORE_SOBOL:
        return sobol_samples(p, first, count, out, err);
    default:
        break;
    }
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    if (!r) {
        set_error(err, KCS_ENOMEM, "explore: out of memory");
        return KCS_ENOMEM;
    }
    double skip[KCS_SPEC_MAX_FREE];
    uint64_t end = first + count, k = first;
    uint64_t stream = p->method == KCS_EXPLORE_LHS ? 0x4c4853ull : 0x4d43ull;
    while (k < end) {
        uint64_t block = k / KCS_EXPLORE_BLOCK, start = block * KCS_EXPLORE_BLOCK;
        gsl_rng_set(r, (unsigned long)(mix2(p->seed ^ (stream << 40), block) & 0xffffffffu));
        for (uint64_t j = start; j < k; j++)
            random_sample(p, r, j, skip);
        uint64_t stop = start + KCS_EXPLORE_BLOCK < end ? start + KCS_EXPLORE_BLOCK : end;
        for (; k < stop; k++)
            random_sample(p, r, k, out + (size_t)(k - first) * p->n_dims);
    }
    gsl_rng_free(r);
    return KCS_OK;
}

struct kcs_explore_stat {
    kcs_explore_summary s;
    double m2;              /* Welford: the sum of squared deviations from the mean */
    uint64_t fine[KCS_EXPLORE_MAX_BINS * KCS_EXPLORE_FINE]; /* bins * KCS_EXPLORE_FINE used */
};

kcs_explore_stat *kcs_explore_stat_new(double lo, double hi, unsigned bins)
{
    kcs_explore_stat *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    if (bins < 1)
        bins = 1;
    if (bins > KCS_EXPLORE_MAX_BINS)
        bins = KCS_EXPLORE_MAX_BINS;
    if (!isfinite(lo) || !isfinite(hi)) {
        lo = 0.0;
        hi = 1.0;
    }
    if (hi < lo) {
        double t = lo;
        lo = hi;
        hi = t;
    }
    if (hi == lo) {
        double w = lo != 0.0 ? fabs(lo) * 1e-6 : 1e-12;
        lo -= w;
        hi += w;
    }
    s->s.lo = lo;
    s->s.hi = hi;
    s->s.bins = bins;
    s->s.min = HUGE_VAL;
    s->s.max = -HUGE_VAL;
    return s;
}

void kcs_explore_stat_free(kcs_explore_stat *s)
{
    free(s);
}

const kcs_explore_summary *kcs_explore_stat_summary(const kcs_explore_stat *s)
{
    return &s->s;
}

void kcs_explore_stat_add(kcs_explore_stat *s, double x)
{
    if (!isfinite(x)) {
        s->s.n_nan++;
        return;
    }
    s->s.n++;
    double delta = x - s->s.mean;
    s->s.mean += delta / (double)s->s.n;
    s->m2 += delta * (x - s->s.mean);
    if (x < s->s.min)
        s->s.min = x;
    if (x > s->s.max)
        s->s.max = x;
    unsigned nf = s->s.bins * KCS_EXPLORE_FINE;
    double pos = (x - s->s.lo) / (s->s.hi - s->s.lo) * (double)nf;
    unsigned i;
    if (pos < 0.0) {
        i = 0;
        s->s.below += x < s->s.lo;
    } else if (pos >= (double)nf) {
        i = nf - 1;
        s->s.above += x > s->s.hi;
    } else {
        i = (unsigned)pos;
    }
    s->fine[i]++;
}

/* Chan et al.: the moments, counts and range of @p b (with its m2 @p m2b) into @p a. */
static void merge_moments(kcs_explore_stat *a, const kcs_explore_summary *b, double m2b)
{
    if (b->n > 0) {
        if (a->s.n == 0) {
            a->s.mean = b->mean;
            a->m2 = m2b;
        } else {
            double na = (double)a->s.n, nb = (double)b->n, n = na + nb;
            double delta = b->mean - a->s.mean;
            a->s.mean += delta * nb / n;
            a->m2 += m2b + delta * delta * na * nb / n;
        }
        a->s.n += b->n;
    }
    a->s.n_nan += b->n_nan;
    if (b->min < a->s.min)
        a->s.min = b->min;
    if (b->max > a->s.max)
        a->s.max = b->max;
    a->s.below += b->below;
    a->s.above += b->above;
}

void kcs_explore_stat_merge(kcs_explore_stat *a, const kcs_explore_stat *b)
{
    merge_moments(a, &b->s, b->m2);
    unsigned nf = a->s.bins * KCS_EXPLORE_FINE;
    for (unsigned i = 0; i < nf; i++)
        a->fine[i] += b->fine[i];
}

void kcs_explore_stat_clear(kcs_explore_stat *s)
{
    memset(s->fine, 0, s->s.bins * KCS_EXPLORE_FINE * sizeof s->fine[0]);
    s->s.n = s->s.n_nan = s->s.below = s->s.above = 0;
    s->s.mean = s->m2 = 0.0;
    s->s.min = HUGE_VAL;
    s->s.max = -HUGE_VAL;
}

/* The packed form: the head below, then `cells` pairs {u32 cell, u64 count}, the cells
 * that are not empty in increasing order. */
typedef struct packed_head {
    uint64_t n, n_nan, below, above;
    double mean, m2, min, max;
    uint32_t bins, cells;
} packed_head;

#define CELL_SIZE 12

size_t kcs_explore_stat_packed_max(const kcs_explore_stat *s)
{
    return sizeof(packed_head) + (size_t)s->s.bins * KCS_EXPLORE_FINE * CELL_SIZE;
}

size_t kcs_explore_stat_pack(void *buf, const kcs_explore_stat *s)
{
    packed_head h = {s->s.n, s->s.n_nan, s->s.below, s->s.above, s->s.mean, s->m2, s->s.min, s->s.max,
                     s->s.bins, 0};
    char *p = (char *)buf + sizeof h;
    const uint32_t nf = s->s.bins * KCS_EXPLORE_FINE;
    for (uint32_t i = 0; i < nf; i++)
        if (s->fine[i]) {
            memcpy(p, &i, 4);
            memcpy(p + 4, &s->fine[i], 8);
            p += CELL_SIZE;
            h.cells++;
        }
    memcpy(buf, &h, sizeof h);
    return (size_t)(p - (char *)buf);
}

size_t kcs_explore_stat_merge_packed(kcs_explore_stat *a, const void *buf, size_t len)
{
    packed_head h;
    if (len < sizeof h)
        return 0;
    memcpy(&h, buf, sizeof h);
    const uint32_t nf = a->s.bins * KCS_EXPLORE_FINE;
    const size_t size = sizeof h + (size_t)h.cells * CELL_SIZE;
    if (h.bins != a->s.bins || h.cells > nf || len < size)
        return 0;
    const char *p = (const char *)buf + sizeof h;
    for (uint32_t i = 0; i < h.cells; i++) {
        uint32_t cell;
        memcpy(&cell, p + CELL_SIZE * (size_t)i, 4);
        if (cell >= nf)
            return 0;
    }
    for (uint32_t i = 0; i < h.cells; i++) {
        uint32_t cell;
        uint64_t count;
        memcpy(&cell, p + CELL_SIZE * (size_t)i, 4);
        memcpy(&count, p + CELL_SIZE * (size_t)i + 4, 8);
        a->fine[cell] += count;
    }
    const kcs_explore_summary b = {.n = h.n, .n_nan = h.n_nan, .mean = h.mean, .min = h.min, .max = h.max,
                                   .below = h.below, .above = h.above};
    merge_moments(a, &b, h.m2);
    return size;
}

double kcs_explore_stat_stddev(const kcs_explore_stat *s)
{
    return s->s.n < 2 ? (double)NAN : sqrt(s->m2 / (double)(s->s.n - 1));
}

uint64_t kcs_explore_stat_bin(const kcs_explore_stat *s, unsigned i)
{
    uint64_t c = 0;
    if (i >= s->s.bins)
        return 0;
    for (unsigned j = 0; j < KCS_EXPLORE_FINE; j++)
        c += s->fine[i * KCS_EXPLORE_FINE + j];
    return c;
}

double kcs_explore_stat_quantile(const kcs_explore_stat *s, double p)
{
    if (s->s.n == 0 || !(p >= 0.0 && p <= 1.0))
        return (double)NAN;
    if (p == 0.0)
        return s->s.min;
    if (p == 1.0)
        return s->s.max;
    unsigned nf = s->s.bins * KCS_EXPLORE_FINE;
    double w = (s->s.hi - s->s.lo) / (double)nf, target = p * (double)s->s.n, cum = 0.0;
    for (unsigned i = 0; i < nf; i++) {
        double c = (double)s->fine[i];
        if (c > 0.0 && cum + c >= target) {
            double x = s->s.lo + ((double)i + (target - cum) / c) * w;
            return x < s->s.min ? s->s.min : x > s->s.max ? s->s.max : x;
        }
        cum += c;
    }
    return s->s.max;
}

double kcs_explore_margin(const kcs_spec_target *t, double value)
{
    /* HUGE_VAL is a speed beyond every speed (kcs_spec_target_eval()): it meets a min,
     * never a finite max. */
    if (isnan(value) || value == -HUGE_VAL)
        return -HUGE_VAL;
    double a = value - t->min, b = isinf(value) && isinf(t->max) ? HUGE_VAL : t->max - value;
    return a < b ? a : b;
}
