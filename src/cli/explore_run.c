/* SPDX-License-Identifier: MIT */
/*
 * kcsteer explore: the run — every sample evaluated with kcs_spec_eval(), by the workers
 * of one kcs_pool (include/kcsteer/pool.h: in this process, forked, or MPI ranks), merged
 * in sample order (docs/explore.md).
 *
 * The blocks of KCS_EXPLORE_BLOCK samples go in groups of c->group, one pool step each;
 * worker w of J evaluates groups w, w + J, w + 2J, ..., and for each block formats its rows
 * and keeps its statistics (eval_block()). The parent takes the groups in order, writes each
 * block's rows and merges its statistics in block order (take_block()): the serial part is
 * small, and the output and the summary are the same bytes for any --jobs and any backend.
 * Nothing goes to temporary files (the pool bounds what a worker is ahead).
 */
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <kcsteer/pool.h>

#include "explore_priv.h"

volatile sig_atomic_t explore_interrupted;


static uint64_t block_count(const ctx *c)
{
    return (c->plan.n_samples + KCS_EXPLORE_BLOCK - 1) / KCS_EXPLORE_BLOCK;
}

/* Groups of c->group blocks: one pool step each. */
static uint64_t group_count(const ctx *c)
{
    return (block_count(c) + c->group - 1) / c->group;
}

/* The samples of groups 0..g. */
static uint64_t group_end(const ctx *c, uint64_t g)
{
    uint64_t end = (g + 1) * c->group * KCS_EXPLORE_BLOCK;
    return end < c->plan.n_samples ? end : c->plan.n_samples;
}

static size_t block_size(const ctx *c, uint64_t b)
{
    uint64_t left = c->plan.n_samples - b * KCS_EXPLORE_BLOCK;
    return left < KCS_EXPLORE_BLOCK ? (size_t)left : KCS_EXPLORE_BLOCK;
}

/* Sample k (values @p val) into the statistics @p s: its @p done-th sample. */
static void summary_add(summary *s, const ctx *c, uint64_t k, const double *val)
{
    int all = 1;
    for (size_t t = 0; t < c->m; t++) {
        kcs_explore_stat_add(s->stat[t], val[t]);
        double mg = kcs_explore_margin(&c->spec->targets[t], val[t]);
        if (mg >= 0.0)
            s->met[t]++;
        else
            all = 0;
        if (mg < s->worst_margin[t]) {
            s->worst_margin[t] = mg;
            s->worst_index[t] = k;
            s->worst_value[t] = val[t];
        }
    }
    s->met_all += (uint64_t)all;
}

static void summary_clear(summary *s, const ctx *c)
{
    for (size_t t = 0; t < c->m; t++) {
        kcs_explore_stat_clear(s->stat[t]);
        s->met[t] = 0;
        s->worst_margin[t] = HUGE_VAL;
        s->worst_index[t] = 0;
        s->worst_value[t] = (double)NAN;
    }
    s->met_all = 0;
}

/* The bytes of a block's statistics (blk_tail()) at most. */
static size_t tail_max(const ctx *c)
{
    return c->m ? c->m * (BLK_TARGET + kcs_explore_stat_packed_max(c->blk->stat[0])) + 8 : 8;
}

/* Appends the block's statistics @p s: per target {met, worst margin, index, value} and
 * the packed kcs_explore_stat, then met_all. Room is reserved (tail_max()). */
static void put_tail(kcs_pool_buf *b, const ctx *c, const summary *s)
{
    char *p = b->p + b->len;
    for (size_t t = 0; t < c->m; t++) {
        memcpy(p, &s->met[t], 8);
        memcpy(p + 8, &s->worst_margin[t], 8);
        memcpy(p + 16, &s->worst_index[t], 8);
        memcpy(p + 24, &s->worst_value[t], 8);
        p += BLK_TARGET;
        p += kcs_explore_stat_pack(p, s->stat[t]);
    }
    memcpy(p, &s->met_all, 8);
    b->len = (size_t)(p + 8 - b->p);
}

/* Evaluates block @p blk into one chunk appended to @p out: a head {first sample, samples,
 * row bytes}, the rows, and the block's statistics (put_tail()), so the parent only
 * concatenates rows and merges statistics. Returns 0; 130 when stopped (interrupt, or the
 * pool stopping: the chunk holds the samples done so far); or an exit status. */
static int eval_block(kcs_pool_buf *out, const ctx *c, uint64_t blk, kcs_pool *pool)
{
    static double x[KCS_EXPLORE_BLOCK * KCS_SPEC_MAX_FREE];
    static double val[EXPLORE_CHUNK * KCS_SPEC_MAX_TARGETS];
    const uint64_t first = blk * KCS_EXPLORE_BLOCK;
    const size_t s = block_size(c, blk), at = out->len;
    kcs_error e;
    if (kcs_explore_samples(&c->plan, first, s, x, &e) != KCS_OK) {
        fprintf(stderr, "kcsteer explore: %s\n", e.message);
        return EXIT_COMPUTE;
    }
    if (kcs_pool_buf_reserve(out, BLK_HEAD + tail_max(c)))
        goto oom;
    out->len += BLK_HEAD;
    summary_clear(c->blk, c);
    /* The scalar path goes one sample at a time, so an interrupt is seen at the next
     * sample (a sample with on-centre targets takes about a millisecond). */
    const size_t chunk = c->n_bplan ? EXPLORE_CHUNK : 1;
    uint64_t done = 0;
    int rc = 0;
    for (size_t i = 0; i < s && rc == 0; i += chunk) {
        if (explore_interrupted || (i % EXPLORE_CHUNK == 0 && kcs_pool_stopping(pool))) {
            rc = 130;
            break;
        }
        const size_t n = s - i < chunk ? s - i : chunk;
        explore_evaluate(c, x + i * c->n, n, val);
        for (size_t j = 0; j < n; j++) {
            const uint64_t k = first + i + j;
            if (!c->no_rows) {
                if (kcs_pool_buf_reserve(out, ROW_MAX + tail_max(c)))
                    goto oom;
                out->len += explore_format_row(c, out->p + out->len, k, x + (i + j) * c->n, val + j * c->m);
            }
            summary_add(c->blk, c, k, val + j * c->m);
        }
        done += n;
    }
    const uint64_t head[3] = {first, done, out->len - at - BLK_HEAD};
    memcpy(out->p + at, head, sizeof head);
    put_tail(out, c, c->blk);
    return rc;
oom:
    out->len = at;
    return cli_out_of_memory("explore", NULL);
}

/* Step @p step of worker w (a kcs_pool_step_fn): group w + step * J, its blocks' chunks
 * one after the other. */
static int explore_step(void *arg, kcs_pool *pool, unsigned w, uint64_t step, kcs_pool_buf *out)
{
    const ctx *c = arg;
    const uint64_t g = w + step * kcs_pool_jobs(pool), nb = block_count(c);
    if (g >= group_count(c))
        return KCS_POOL_END;
    int rc = 0;
    for (uint64_t blk = g * c->group; rc == 0 && blk < (g + 1) * c->group && blk < nb; blk++)
        rc = eval_block(out, c, blk, pool);
    return rc;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* The merge: rows 0..done-1 are written to @p out and in the statistics. */
typedef struct sink {
    const ctx *c;
    FILE *out;
    summary *s;
    uint64_t done;
} sink;

/* Merges the block's chunk at @p p (of at most @p n bytes, eval_block()): its rows to the
 * output, its statistics into the summary. Returns the bytes taken; 0 when it is corrupt,
 * cut or out of order. */
static size_t take_block(sink *k, const char *p, size_t n)
{
    const ctx *c = k->c;
    summary *s = k->s;
    uint64_t head[3];
    if (n < BLK_HEAD)
        return 0;
    memcpy(head, p, sizeof head);
    if (head[0] != k->done || head[1] > KCS_EXPLORE_BLOCK || head[2] > n - BLK_HEAD ||
        (head[2] == 0) != (c->no_rows || head[1] == 0))
        return 0;
    const char *q = p + BLK_HEAD + head[2], *end = p + n;
    for (size_t t = 0; t < c->m; t++) {
        uint64_t met, index;
        double margin, value;
        if (end - q < BLK_TARGET)
            return 0;
        memcpy(&met, q, 8);
        memcpy(&margin, q + 8, 8);
        memcpy(&index, q + 16, 8);
        memcpy(&value, q + 24, 8);
        q += BLK_TARGET;
        size_t used = kcs_explore_stat_merge_packed(s->stat[t], q, (size_t)(end - q));
        if (!used)
            return 0;
        q += used;
        s->met[t] += met;
        if (margin < s->worst_margin[t]) { /* blocks in order: ties stay with the lowest index */
            s->worst_margin[t] = margin;
            s->worst_index[t] = index;
            s->worst_value[t] = value;
        }
    }
    uint64_t met_all;
    if (end - q < 8)
        return 0;
    memcpy(&met_all, q, 8);
    s->met_all += met_all;
    if (head[2])
        fwrite(p + BLK_HEAD, 1, head[2], k->out);
    k->done += head[1];
    return (size_t)(q + 8 - p);
}

static void show_progress(const sink *k, double t0, double *last)
{
    double t = now_s();
    if (t - *last < 0.2)
        return;
    double rate = (double)k->done / (t - t0 + 1e-9);
    double eta = rate > 0 ? (double)(k->c->plan.n_samples - k->done) / rate : 0.0;
    fprintf(stderr, "\rexplore: %llu/%llu samples  %.0f/s  ETA %.0f s   ", (unsigned long long)k->done,
            (unsigned long long)k->c->plan.n_samples, rate, eta);
    *last = t;
}

/* Why worker @p w's stream stopped short: 130 interrupted, else a failure (said). */
static int short_status(unsigned w, int st, const kcs_error *e)
{
    if (st == 130)
        return 130;
    if (st == KCS_POOL_DIED)
        fprintf(stderr, "kcsteer explore: %s\n", e->message);
    else if (st == 0)
        fprintf(stderr, "kcsteer explore: worker %u ended before its last block\n", w);
    else
        fprintf(stderr, "kcsteer explore: worker %u failed (exit %d)\n", w, st);
    return st == 0 ? EXIT_INTERNAL : EXIT_COMPUTE;
}

/* Takes the blocks in order from their workers until all are in or one comes short (its
 * worker stopped). Returns 0, 130 when interrupted, or an exit status. */
static int merge(sink *k, kcs_pool *pool, int progress)
{
    const ctx *c = k->c;
    const unsigned J = kcs_pool_jobs(pool);
    double t0 = now_s(), last = 0.0;
    for (uint64_t g = 0; g < group_count(c); g++) {
        const unsigned w = (unsigned)(g % J);
        const char *data;
        size_t len;
        int st, r;
        kcs_error e;
        while ((r = kcs_pool_next(&data, &len, &st, pool, w, &e)) == KCS_POOL_AGAIN) {
            if (explore_interrupted)
                kcs_pool_stop(pool);
            if (progress)
                show_progress(k, t0, &last);
        }
        if (r < 0) {
            fprintf(stderr, "kcsteer explore: %s\n", e.message);
            return EXIT_INTERNAL;
        }
        for (size_t off = 0, used; r == KCS_POOL_CHUNK && off < len; off += used)
            if (!(used = take_block(k, data + off, len - off))) {
                fprintf(stderr, "kcsteer explore: worker %u sent a corrupt record\n", w);
                return EXIT_INTERNAL;
            }
        if (ferror(k->out))
            return EXIT_IO; /* a full disk: stop now, not after the last sample */
        if (progress)
            show_progress(k, t0, &last);
        if (r != KCS_POOL_CHUNK || k->done < group_end(c, g))
            return short_status(w, st, &e);
    }
    return 0;
}

/* Blocks per pool step: a chunk of the rows and the blocks' statistics of at most about
 * 1 MiB (a row's numbers are 24 characters at most), so that the parent wakes once for
 * several blocks and a chunk fits a worker's shared slot (pool_stream.c). */
static unsigned group_of(const ctx *c)
{
    size_t row = 0;
    if (!c->no_rows) {
        row = 25 * (c->n + c->m) + 2 * c->m + 24;
        for (size_t i = 0; c->json && i < c->n + 2 * c->m; i++)
            row += strlen(i < c->n ? c->names[0][i] : c->names[1 + (i - c->n) / c->m][(i - c->n) % c->m]) + 8;
    }
    const size_t g = ((size_t)1 << 20) / (KCS_EXPLORE_BLOCK * row + tail_max(c));
    return g < 1 ? 1 : g > 16 ? 16 : (unsigned)g;
}

/* Histogram ranges: the first min(1000, N) samples, widened by 10 % of their span; the
 * block statistics (c->blk) over the same ranges. */
int explore_init_summary(summary *s, ctx *c, unsigned bins)
{
    static summary blk;
    memset(&blk, 0, sizeof blk);
    c->blk = &blk;
    s->stat = calloc(c->m, sizeof *s->stat);
    blk.stat = calloc(c->m, sizeof *blk.stat);
    if (!s->stat || !blk.stat)
        return -1;
    size_t n0 = c->plan.n_samples < 1000 ? (size_t)c->plan.n_samples : 1000;
    static double x0[1000 * KCS_SPEC_MAX_FREE], v0[1000 * KCS_SPEC_MAX_TARGETS];
    double lo[KCS_SPEC_MAX_TARGETS], hi[KCS_SPEC_MAX_TARGETS];
    for (size_t t = 0; t < c->m; t++) {
        lo[t] = HUGE_VAL;
        hi[t] = -HUGE_VAL;
    }
    kcs_explore_samples(&c->plan, 0, n0, x0, NULL);
    explore_evaluate(c, x0, n0, v0);
    for (size_t k = 0; k < n0; k++) {
        const double *val = v0 + k * c->m;
        for (size_t t = 0; t < c->m; t++)
            if (isfinite(val[t])) {
                lo[t] = fmin(lo[t], val[t]);
                hi[t] = fmax(hi[t], val[t]);
            }
    }
    for (size_t t = 0; t < c->m; t++) {
        double w = 0.1 * (hi[t] - lo[t]);
        if (!(s->stat[t] = kcs_explore_stat_new(lo[t] - w, hi[t] + w, bins)))
            return -1;
        const kcs_explore_summary *sm = kcs_explore_stat_summary(s->stat[t]);
        if (!(blk.stat[t] = kcs_explore_stat_new(sm->lo, sm->hi, sm->bins)))
            return -1;
        s->worst_margin[t] = HUGE_VAL;
        s->worst_value[t] = (double)NAN;
    }
    c->group = group_of(c);
    return 0;
}

void explore_free_summary(summary *s, const ctx *c)
{
    for (size_t t = 0; s->stat && t < c->m; t++)
        kcs_explore_stat_free(s->stat[t]);
    free(s->stat);
    s->stat = NULL;
}

/* Evaluate every sample (the workers of one pool), write the rows, the trailer when
 * partial, and the statistics. Returns the exit status. */
int explore_run_explore(const ctx *c, summary *s, const char *output, const char *summary_path, uint64_t jobs,
                       int progress)
{
    uint64_t nblocks = group_count(c);
    kcs_pool *pool;
    int worker_status;
    kcs_error e;
    if (kcs_pool_open(&pool, &worker_status, (unsigned)(jobs < nblocks ? jobs : nblocks), explore_step,
                      (void *)c, &e) != KCS_OK) {
        fprintf(stderr, "kcsteer explore: %s\n", e.message);
        return e.code == KCS_EINVAL ? EXIT_USAGE : EXIT_INTERNAL;
    }
    if (!pool)
        return worker_status; /* an MPI rank other than 0: its blocks went to rank 0 */
    out_stream o;
    int direct;
    if (c->no_rows)
        output = "/dev/null"; /* the rows' text is not even made (put_record) */
    if (explore_open_output(&o, &direct, output)) {
        kcs_pool_close(pool); /* stops the workers */
        return EXIT_IO;
    }
    explore_write_header(o.f, c);
    sink k = {c, o.f, s, 0};
    int run = merge(&k, pool, progress);
    kcs_pool_close(pool);
    if (progress)
        fputc('\n', stderr);
    int partial = k.done < c->plan.n_samples;
    if (run == EXIT_IO)
        return out_close(&o, 1); /* says why; with -o, removes its temporary file */
    if (run != 0 && run != 130) {
        /* -o is a temporary file until it is renamed: drop it. What went to standard
         * output or a device stays, and ends with the marker. */
        int to_file = output && strcmp(output, "-") != 0 && !direct;
        if (!to_file)
            explore_write_trailer(o.f, c, k.done, "a worker failed");
        out_close(&o, !to_file);
        fprintf(stderr, "kcsteer explore: a worker failed after %llu of %llu samples; %s\n",
                (unsigned long long)k.done, (unsigned long long)c->plan.n_samples,
                to_file ? "no output written" : "the output is incomplete");
        return run;
    }
    if (partial)
        explore_write_trailer(o.f, c, k.done, "interrupted");
    int status = out_close(&o, 1);
    if (status != EXIT_OK)
        return status;
    explore_write_summary_text(stderr, c, s, k.done, partial);
    if (summary_path) {
        out_stream so;
        int sdirect;
        if (explore_open_output(&so, &sdirect, summary_path))
            return EXIT_IO;
        explore_write_summary_json(so.f, c, s, k.done, partial);
        status = out_close(&so, 1);
        if (status != EXIT_OK)
            return status;
    }
    if (partial) {
        fprintf(stderr, "kcsteer explore: interrupted: %llu of %llu samples written (partial)\n",
                (unsigned long long)k.done, (unsigned long long)c->plan.n_samples);
        status = 130;
    }
    return status;
}
