/* SPDX-License-Identifier: MIT */
/*
 * kcsteer explore: the run — every sample evaluated with kcs_spec_eval(), by the workers
 * of one kcs_pool (include/kcsteer/pool.h: in this process, forked, or MPI ranks), merged
 * in sample order (docs/explore.md).
 *
 * Worker w of J evaluates blocks w, w + J, w + 2J, ... of KCS_EXPLORE_BLOCK samples, one
 * block per pool step, into one record per sample (the text row and the raw metric
 * values); the parent takes the blocks in order, writes the rows and accumulates the
 * statistics, so the output and the summary are the same bytes for any --jobs and any
 * backend. Nothing goes to temporary files (the pool bounds what is read ahead).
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

static size_t block_size(const ctx *c, uint64_t b)
{
    uint64_t left = c->plan.n_samples - b * KCS_EXPLORE_BLOCK;
    return left < KCS_EXPLORE_BLOCK ? (size_t)left : KCS_EXPLORE_BLOCK;
}

/* Appends sample k's record to @p b. */
static int put_record(kcs_pool_buf *b, const ctx *c, uint64_t k, const double *x, const double *val)
{
    if (kcs_pool_buf_reserve(b, REC_HEAD + ROW_MAX + c->m * sizeof(double)))
        return -1;
    char *rec = b->p + b->len;
    uint32_t len = c->no_rows ? 0 : (uint32_t)explore_format_row(c, rec + REC_HEAD, k, x, val);
    memcpy(rec, &k, 8);
    memcpy(rec + 8, &len, 4);
    memcpy(rec + REC_HEAD + len, val, c->m * sizeof(double));
    b->len += REC_HEAD + len + c->m * sizeof(double);
    return 0;
}

/* Evaluates block @p blk into records appended to @p out. Returns 0; 130 when stopped
 * (interrupt, or the pool stopping), the records done so far being in @p out; or an exit
 * status. */
static int eval_block(kcs_pool_buf *out, const ctx *c, uint64_t blk, kcs_pool *pool)
{
    static double x[KCS_EXPLORE_BLOCK * KCS_SPEC_MAX_FREE];
    static double val[EXPLORE_CHUNK * KCS_SPEC_MAX_TARGETS];
    size_t s = block_size(c, blk);
    kcs_error e;
    if (kcs_explore_samples(&c->plan, blk * KCS_EXPLORE_BLOCK, s, x, &e) != KCS_OK) {
        fprintf(stderr, "kcsteer explore: %s\n", e.message);
        return EXIT_COMPUTE;
    }
    /* The scalar path goes one sample at a time, so an interrupt is seen at the next
     * sample (a sample with on-centre targets takes about a millisecond). */
    const size_t chunk = c->n_bplan ? EXPLORE_CHUNK : 1;
    for (size_t i = 0; i < s; i += chunk) {
        if (explore_interrupted || (i % EXPLORE_CHUNK == 0 && kcs_pool_stopping(pool)))
            return 130;
        const size_t n = s - i < chunk ? s - i : chunk;
        explore_evaluate(c, x + i * c->n, n, val);
        for (size_t j = 0; j < n; j++)
            if (put_record(out, c, blk * KCS_EXPLORE_BLOCK + i + j, x + (i + j) * c->n, val + j * c->m)) {
                fprintf(stderr, "kcsteer explore: out of memory\n");
                return EXIT_INTERNAL;
            }
    }
    return 0;
}

/* Step @p step of worker w (a kcs_pool_step_fn): block w + step * J. */
static int explore_step(void *arg, kcs_pool *pool, unsigned w, uint64_t step, kcs_pool_buf *out)
{
    const ctx *c = arg;
    uint64_t blk = w + step * kcs_pool_jobs(pool);
    if (blk >= block_count(c))
        return KCS_POOL_END;
    return eval_block(out, c, blk, pool);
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

static void sink_add(sink *k, const char *row, size_t len, const double *val)
{
    const ctx *c = k->c;
    summary *s = k->s;
    if (len)
        fwrite(row, 1, len, k->out);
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
            s->worst_index[t] = k->done;
            s->worst_value[t] = val[t];
        }
    }
    s->met_all += (uint64_t)all;
    k->done++;
}

/* Merges the records of one block (@p n bytes at @p p); -1 when one is corrupt or cut. */
static int take_all(sink *k, const char *p, size_t n)
{
    size_t off = 0;
    while (off < n) {
        uint64_t index;
        uint32_t len;
        if (n - off < REC_HEAD)
            return -1;
        memcpy(&index, p + off, 8);
        memcpy(&len, p + off + 8, 4);
        size_t size = REC_HEAD + len + k->c->m * sizeof(double);
        if (index != k->done || (len == 0) != k->c->no_rows || len > ROW_MAX || n - off < size)
            return -1;
        double val[KCS_SPEC_MAX_TARGETS];
        memcpy(val, p + off + REC_HEAD + len, k->c->m * sizeof(double));
        sink_add(k, p + off + REC_HEAD, len, val);
        off += size;
    }
    return 0;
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
    for (uint64_t blk = 0; blk < block_count(c); blk++) {
        const unsigned w = (unsigned)(blk % J);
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
        if (r == KCS_POOL_CHUNK && take_all(k, data, len)) {
            fprintf(stderr, "kcsteer explore: worker %u sent a corrupt record\n", w);
            return EXIT_INTERNAL;
        }
        if (ferror(k->out))
            return EXIT_IO; /* a full disk: stop now, not after the last sample */
        if (progress)
            show_progress(k, t0, &last);
        if (r != KCS_POOL_CHUNK || k->done < blk * KCS_EXPLORE_BLOCK + block_size(c, blk))
            return short_status(w, st, &e);
    }
    return 0;
}

/* Histogram ranges: the first min(1000, N) samples, widened by 10 % of their span. */
int explore_init_summary(summary *s, const ctx *c, unsigned bins)
{
    s->stat = calloc(c->m, sizeof *s->stat);
    if (!s->stat)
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
        s->worst_margin[t] = HUGE_VAL;
        s->worst_value[t] = (double)NAN;
    }
    return 0;
}

/* Evaluate every sample (the workers of one pool), write the rows, the trailer when
 * partial, and the statistics. Returns the exit status. */
int explore_run_explore(const ctx *c, summary *s, const char *output, const char *summary_path, uint64_t jobs,
                       int progress)
{
    uint64_t nblocks = block_count(c);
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
