/* SPDX-License-Identifier: MIT */
/*
 * kcsteer explore: sample a spec's free parameters (grid, Sobol, LHS, tolerance Monte
 * Carlo), evaluate every target metric and stream one row per sample (docs/explore.md).
 *
 * Workers are fork()ed processes (Ipopt/MUMPS are not thread-safe; see docs/explore.md).
 * Worker w evaluates blocks w, w + J, w + 2J, ... of KCS_EXPLORE_BLOCK samples and sends
 * one record per sample (the text row and the raw metric values) through a pipe; the
 * parent merges the records in sample order, writes the rows and accumulates the
 * statistics, so the output and the summary are the same bytes for any --jobs. Nothing
 * goes to temporary files: the parent holds at most a window of bytes per worker ahead
 * of the merge, and a worker further ahead waits on its full pipe.
 *
 * Built with -Dmpi=true and run under `mpirun -np P`, rank r is worker r of P (no fork):
 * ranks 1..P-1 send each block's records to rank 0 as messages, and rank 0 evaluates its
 * own blocks and merges exactly as above, so the output is the same bytes as `--jobs P`.
 */
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

#ifdef KCS_WITH_MPI
#include <mpi.h>
#endif

/* Sample indices are written as JSON numbers, which readers hold as doubles: exact to 2^53. */
#define MAX_SAMPLES (UINT64_C(1) << 53)
/* The longest row: 32 parameters and 2 x 32 target columns, names under 128 bytes. */
#define ROW_MAX 32768
/* A record: sample index (8 bytes), row length (4), the row, then m doubles. */
#define REC_HEAD 12

static const char help[] =
    "usage: kcsteer explore SPEC [--samples N] [--method grid|sobol|lhs|montecarlo] [--jobs N]\n"
    "                            [--seed S] [--distribution normal|uniform] [--bins B]\n"
    "                            [--format csv|json] [-o OUT] [--summary FILE.json]\n"
    "\n"
    "Sample the free parameters of SPEC (docs/spec-format.md) and evaluate every target\n"
    "metric: one row per sample (index, parameters in their design-file units, metrics,\n"
    "met 1/0 per target and for all), then statistics on stderr (and as JSON with\n"
    "--summary): min/max/mean/stddev, P1 P5 P50 P95 P99, histograms, the probability of\n"
    "meeting each target and the worst sample of each. See docs/explore.md.\n"
    "\n"
    "Options:\n"
    "  --samples N       samples (default 1000, at most 2^53); a grid uses max(2, round(N^(1/n)))\n"
    "                    levels per parameter\n"
    "  --method M        montecarlo (default): tolerance analysis around the base design,\n"
    "                    the bounds being +-3 sigma; grid, sobol or lhs over the bounds\n"
    "  --distribution D  montecarlo: normal (default, sigma = (upper - lower)/6) or uniform\n"
    "  --seed S          random seed (default 1, at most 2^53); the same seed gives the same\n"
    "                    samples\n"
    "  --jobs N          worker processes (default 1); the output does not depend on N\n"
    "  --bins B          histogram bins (default 20, at most 100)\n"
    "  --format F        csv (default) or json (JSON lines)\n"
    "  -o OUT            write the rows to OUT (atomically) instead of standard output\n"
    "  --summary FILE    write the statistics as JSON to FILE\n"
    "  --progress        progress on stderr (default when stderr is a terminal)\n"
    "\n"
    "Ctrl-C stops the run: the samples done so far (the complete prefix) are written, the\n"
    "last line marks them partial, and the exit status is 130.\n"
    "\n"
    "Exit status: 0 done; 130 interrupted (partial output); 1 invalid spec; 2 usage;\n"
    "3 a worker failed; 4 the output could not be written.\n";

static volatile sig_atomic_t interrupted;

static void on_signal(int sig)
{
    (void)sig;
    interrupted = 1;
}

typedef struct ctx {
    const kcs_spec *spec;
    kcs_explore_plan plan;
    size_t n, m;
    int json;
    char names[3][KCS_SPEC_MAX_FREE + KCS_SPEC_MAX_TARGETS][128]; /* param, metric, met */
} ctx;

static uint64_t block_count(const ctx *c)
{
    return (c->plan.n_samples + KCS_EXPLORE_BLOCK - 1) / KCS_EXPLORE_BLOCK;
}

static size_t block_size(const ctx *c, uint64_t b)
{
    uint64_t left = c->plan.n_samples - b * KCS_EXPLORE_BLOCK;
    return left < KCS_EXPLORE_BLOCK ? (size_t)left : KCS_EXPLORE_BLOCK;
}

static char *put_num(char *p, double v)
{
    if (isfinite(v))
        p += sprintf(p, "%.12g", v == 0.0 ? 0.0 : v);
    return p;
}

/* Evaluate the targets of one sample; returns the number met. */
static void evaluate(const ctx *c, kcs_vehicle *v, const double *x, double *val)
{
    for (size_t i = 0; i < c->n; i++)
        kcs_vehicle_field_set(v, &c->spec->free[i].field, x[i]);
    for (size_t j = 0; j < c->m; j++) {
        const kcs_spec_target *t = &c->spec->targets[j];
        kcs_error e;
        /* A speed target: HUGE_VAL where the speed lies beyond every speed (met by a Ucrit
         * >= X target, as an understeering car does). */
        if (kcs_spec_target_eval(NULL, &val[j], t, v, &e) != KCS_OK)
            val[j] = (double)NAN;
    }
}

/* Writes sample k's row to @p buf (at most ROW_MAX bytes); returns its length. */
static size_t format_row(const ctx *c, char *buf, uint64_t k, const double *x, const double *val)
{
    char *p = buf;
    int all = 1;
    if (c->json) {
        p += sprintf(p, "{\"sample\":%llu", (unsigned long long)k);
        for (size_t i = 0; i < c->n; i++) {
            p += sprintf(p, ",\"%s\":", c->names[0][i]);
            p = put_num(p, x[i] / c->spec->free[i].field.default_scale);
        }
        for (size_t j = 0; j < c->m; j++) {
            p += sprintf(p, ",\"%s\":", c->names[1][j]);
            if (isfinite(val[j]))
                p = put_num(p, val[j]);
            else
                p += sprintf(p, "null");
        }
        for (size_t j = 0; j < c->m; j++) {
            int met = kcs_explore_margin(&c->spec->targets[j], val[j]) >= 0.0;
            all &= met;
            p += sprintf(p, ",\"%s\":%s", c->names[2][j], met ? "true" : "false");
        }
        p += sprintf(p, ",\"met_all\":%s}\n", all ? "true" : "false");
        return (size_t)(p - buf);
    }
    p += sprintf(p, "%llu", (unsigned long long)k);
    for (size_t i = 0; i < c->n; i++) {
        *p++ = ',';
        p = put_num(p, x[i] / c->spec->free[i].field.default_scale);
    }
    for (size_t j = 0; j < c->m; j++) {
        *p++ = ',';
        p = put_num(p, val[j]);
    }
    for (size_t j = 0; j < c->m; j++) {
        int met = kcs_explore_margin(&c->spec->targets[j], val[j]) >= 0.0;
        all &= met;
        *p++ = ',';
        *p++ = met ? '1' : '0';
    }
    p += sprintf(p, ",%d\n", all);
    return (size_t)(p - buf);
}

/* A growable byte buffer: a worker's block of records, or what the parent has read of a
 * worker's stream and not merged yet. */
typedef struct bytes {
    char *p;
    size_t len, cap;
} bytes;

static int bytes_reserve(bytes *b, size_t extra)
{
    if (b->len + extra <= b->cap)
        return 0;
    size_t cap = b->cap ? b->cap : (size_t)1 << 16;
    while (cap < b->len + extra)
        cap *= 2;
    char *p = realloc(b->p, cap);
    if (!p)
        return -1;
    b->p = p;
    b->cap = cap;
    return 0;
}

/* Appends sample k's record to @p b. */
static int put_record(bytes *b, const ctx *c, uint64_t k, const double *x, const double *val)
{
    if (bytes_reserve(b, REC_HEAD + ROW_MAX + c->m * sizeof(double)))
        return -1;
    char *rec = b->p + b->len;
    uint32_t len = (uint32_t)format_row(c, rec + REC_HEAD, k, x, val);
    memcpy(rec, &k, 8);
    memcpy(rec + 8, &len, 4);
    memcpy(rec + REC_HEAD + len, val, c->m * sizeof(double));
    b->len += REC_HEAD + len + c->m * sizeof(double);
    return 0;
}

/* Asked by a worker every 64 samples: has the run been stopped from elsewhere? */
typedef int (*stop_fn)(void *arg);

/* Evaluates block @p blk into records appended to @p out. Returns 0; 130 when stopped
 * (interrupt, or @p stop), the records done so far being in @p out; or an exit status. */
static int eval_block(bytes *out, const ctx *c, kcs_vehicle *v, uint64_t blk, stop_fn stop, void *arg)
{
    static double x[KCS_EXPLORE_BLOCK * KCS_SPEC_MAX_FREE];
    double val[KCS_SPEC_MAX_TARGETS];
    size_t s = block_size(c, blk);
    kcs_error e;
    if (kcs_explore_samples(&c->plan, blk * KCS_EXPLORE_BLOCK, s, x, &e) != KCS_OK) {
        fprintf(stderr, "kcsteer explore: %s\n", e.message);
        return EXIT_COMPUTE;
    }
    for (size_t i = 0; i < s; i++) {
        if (interrupted || (stop && i % 64 == 0 && stop(arg)))
            return 130;
        evaluate(c, v, x + i * c->n, val);
        if (put_record(out, c, blk * KCS_EXPLORE_BLOCK + i, x + i * c->n, val)) {
            fprintf(stderr, "kcsteer explore: out of memory\n");
            return EXIT_INTERNAL;
        }
    }
    return 0;
}

static int write_all(int fd, const char *p, size_t n)
{
    while (n > 0) {
        ssize_t got = write(fd, p, n);
        if (got < 0 && errno == EINTR)
            continue;
        if (got <= 0)
            return -1;
        p += got;
        n -= (size_t)got;
    }
    return 0;
}

/* In a worker just forked from @p parent: die with it. PR_SET_PDEATHSIG kills the worker
 * when the parent dies (kill -9 included); the getppid() check covers a parent that died
 * before prctl(), whose death signal would never come. */
static void die_with_parent(pid_t parent)
{
#ifdef __linux__
    prctl(PR_SET_PDEATHSIG, SIGKILL);
#endif
    if (getppid() != parent)
        _exit(EXIT_INTERNAL);
}

/* Worker w of J: sends its blocks' records to @p fd; returns the worker's exit status. */
static int run_worker(const ctx *c, unsigned w, unsigned jobs, int fd, pid_t parent)
{
    kcs_vehicle v = *kcs_design_vehicle(c->spec->base);
    static bytes b;
    int status = 0;
    for (uint64_t blk = w; blk < block_count(c) && !status; blk += jobs) {
        if (getppid() != parent)
            return EXIT_INTERNAL; /* orphaned where PR_SET_PDEATHSIG does not exist */
        b.len = 0;
        status = eval_block(&b, c, &v, blk, NULL, NULL);
        if (write_all(fd, b.p, b.len) != 0) {
            if (interrupted)
                return 130; /* the parent has what it needs and closed the pipe */
            fprintf(stderr, "kcsteer explore: worker %u cannot send its rows: %s\n", w, strerror(errno));
            return EXIT_IO;
        }
    }
    return status;
}
static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static const char *method_name(kcs_explore_method m)
{
    static const char *names[] = {"grid", "sobol", "lhs", "montecarlo"};
    return names[m];
}

typedef struct summary {
    kcs_explore_stat *stat; /* m of them */
    uint64_t met[KCS_SPEC_MAX_TARGETS], met_all;
    double worst_margin[KCS_SPEC_MAX_TARGETS];
    uint64_t worst_index[KCS_SPEC_MAX_TARGETS];
    double worst_value[KCS_SPEC_MAX_TARGETS];
} summary;

static const double pcts[] = {0.01, 0.05, 0.50, 0.95, 0.99};
static const char *pct_names[] = {"P1", "P5", "P50", "P95", "P99"};

static void write_summary_json(FILE *f, const ctx *c, const summary *s, uint64_t done, int partial)
{
    json j;
    json_init(&j, f);
    json_begin_object(&j);
    json_kv_str(&j, "spec", c->spec->path);
    json_kv_str(&j, "method", method_name(c->plan.method));
    if (c->plan.method == KCS_EXPLORE_MONTECARLO)
        json_kv_str(&j, "distribution", c->plan.dist == KCS_EXPLORE_NORMAL ? "normal" : "uniform");
    json_key(&j, "seed");
    json_int(&j, (long)c->plan.seed);
    json_key(&j, "samples");
    json_int(&j, (long)c->plan.n_samples);
    json_key(&j, "done");
    json_int(&j, (long)done);
    json_key(&j, "partial");
    json_bool(&j, partial);
    if (c->plan.levels) {
        json_key(&j, "levels");
        json_int(&j, (long)c->plan.levels);
    }
    json_kv_num(&j, "probability_all", done ? (double)s->met_all / (double)done : (double)NAN);
    json_key(&j, "targets");
    json_begin_array(&j);
    for (size_t t = 0; t < c->m; t++) {
        const kcs_explore_stat *st = &s->stat[t];
        const kcs_spec_target *tg = &c->spec->targets[t];
        json_begin_object(&j);
        json_kv_str(&j, "metric", c->names[1][t]);
        json_kv_str(&j, "unit", tg->metric->unit);
        json_kv_num(&j, "min_wanted", tg->min);
        json_kv_num(&j, "max_wanted", tg->max);
        json_kv_num(&j, "probability", done ? (double)s->met[t] / (double)done : (double)NAN);
        json_key(&j, "count");
        json_int(&j, (long)st->n);
        json_key(&j, "non_finite");
        json_int(&j, (long)st->n_nan);
        json_kv_num(&j, "min", st->min);
        json_kv_num(&j, "max", st->max);
        json_kv_num(&j, "mean", st->n ? st->mean : (double)NAN);
        json_kv_num(&j, "stddev", kcs_explore_stat_stddev(st));
        for (size_t p = 0; p < 5; p++)
            json_kv_num(&j, pct_names[p], kcs_explore_stat_quantile(st, pcts[p]));
        json_kv_num(&j, "percentile_resolution", (st->hi - st->lo) / (double)(st->bins * KCS_EXPLORE_FINE));
        json_key(&j, "histogram");
        json_begin_object(&j);
        json_kv_num(&j, "lo", st->lo);
        json_kv_num(&j, "hi", st->hi);
        json_key(&j, "below");
        json_int(&j, (long)st->below);
        json_key(&j, "above");
        json_int(&j, (long)st->above);
        json_key(&j, "counts");
        json_begin_array(&j);
        for (unsigned b = 0; b < st->bins; b++)
            json_int(&j, (long)kcs_explore_stat_bin(st, b));
        json_end_array(&j);
        json_end_object(&j);
        json_key(&j, "worst");
        json_begin_object(&j);
        if (done) {
            double x[KCS_SPEC_MAX_FREE];
            kcs_explore_samples(&c->plan, s->worst_index[t], 1, x, NULL);
            json_key(&j, "sample");
            json_int(&j, (long)s->worst_index[t]);
            json_kv_num(&j, "value", s->worst_value[t]);
            json_kv_num(&j, "margin", s->worst_margin[t]);
            json_key(&j, "params");
            json_begin_object(&j);
            for (size_t i = 0; i < c->n; i++)
                json_kv_num(&j, c->names[0][i], x[i] / c->spec->free[i].field.default_scale);
            json_end_object(&j);
        }
        json_end_object(&j);
        json_end_object(&j);
    }
    json_end_array(&j);
    json_end_object(&j);
    json_finish(&j);
}

static void write_summary_text(FILE *f, const ctx *c, const summary *s, uint64_t done, int partial)
{
    fprintf(f, "explore %s: %s, %llu of %llu samples%s\n", c->spec->name, method_name(c->plan.method),
            (unsigned long long)done, (unsigned long long)c->plan.n_samples, partial ? " (PARTIAL)" : "");
    if (c->plan.levels)
        fprintf(f, "grid: %u levels per parameter\n", c->plan.levels);
    fprintf(f, "%-40s %11s %11s %11s %11s %11s %11s %9s\n", "metric", "min", "P5", "P50", "P95", "max",
            "stddev", "P(met)");
    int none = 0;
    for (size_t t = 0; t < c->m; t++) {
        const kcs_explore_stat *st = &s->stat[t];
        const double v[6] = {st->min, kcs_explore_stat_quantile(st, 0.05),
                             kcs_explore_stat_quantile(st, 0.5), kcs_explore_stat_quantile(st, 0.95),
                             st->max, kcs_explore_stat_stddev(st)};
        fprintf(f, "%-40s", c->names[1][t]);
        for (int q = 0; q < 6; q++) {
            /* No sample gave a finite value: say none, never nan or inf. */
            if (isfinite(v[q]) && isfinite(st->min))
                fprintf(f, " %11.*g", q == 5 ? 4 : 5, v[q]);
            else
                fprintf(f, " %11s", "none"), none = 1;
        }
        if (done)
            fprintf(f, " %9.4f\n", (double)s->met[t] / (double)done);
        else
            fprintf(f, " %9s\n", "none");
    }
    if (done)
        fprintf(f, "all targets met: %.4f\n", (double)s->met_all / (double)done);
    else
        fprintf(f, "all targets met: none (no sample was run)\n");
    if (none)
        fprintf(f, "none: no sample gave a finite value (the metric does not exist for these designs, or they "
                   "could not be analysed)\n");
}

/* out_open(), and whether the output is written in place (standard output, a device or a
 * FIFO: kcsteer/fileio.h), where what was written stays when the run fails. */
static int open_output(out_stream *o, int *direct, const char *path)
{
    int r = out_open(o, path);
    *direct = r == 0 && (o->to_stdout || o->fo.tmp == NULL);
    return r;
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
    fwrite(row, 1, len, k->out);
    int all = 1;
    for (size_t t = 0; t < c->m; t++) {
        kcs_explore_stat_add(&s->stat[t], val[t]);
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

/* Merges the record at @p p (@p avail bytes): 1 when taken (*used bytes), 0 when it is
 * not complete yet, -1 when it is not the next sample (a corrupt stream). */
static int take_record(sink *k, const char *p, size_t avail, size_t *used)
{
    uint64_t index;
    uint32_t len;
    if (avail < REC_HEAD)
        return 0;
    memcpy(&index, p, 8);
    memcpy(&len, p + 8, 4);
    if (index != k->done || len == 0 || len > ROW_MAX)
        return -1;
    size_t n = REC_HEAD + len + k->c->m * sizeof(double);
    if (avail < n)
        return 0;
    double val[KCS_SPEC_MAX_TARGETS];
    memcpy(val, p + REC_HEAD + len, k->c->m * sizeof(double));
    sink_add(k, p + REC_HEAD, len, val);
    *used = n;
    return 1;
}

/* Merges every record of @p b; -1 when one is corrupt or cut. */
static int take_all(sink *k, const bytes *b)
{
    size_t off = 0, used;
    int r = 1;
    while (off < b->len && (r = take_record(k, b->p + off, b->len - off, &used)) > 0)
        off += used;
    return off == b->len ? 0 : -1;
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

/* One process, no fork (--jobs 1). Returns 0, 130 when interrupted, or an exit status. */
static int run_local(sink *k, int progress)
{
    kcs_vehicle v = *kcs_design_vehicle(k->c->spec->base);
    static bytes b;
    double t0 = now_s(), last = 0.0;
    int status = 0;
    for (uint64_t blk = 0; blk < block_count(k->c) && !status; blk++) {
        b.len = 0;
        status = eval_block(&b, k->c, &v, blk, NULL, NULL);
        if (take_all(k, &b))
            status = EXIT_INTERNAL;
        else if (ferror(k->out))
            status = EXIT_IO; /* a full disk: stop now, not after the last sample */
        if (progress)
            show_progress(k, t0, &last);
    }
    return status;
}

/* The fork pool: worker w's pid, the read end of its pipe, and what was read of it. */
typedef struct pool {
    unsigned J;
    pid_t pid[256];
    int fd[256];
    bytes in[256];
    size_t off[256];
    int eof[256];
} pool;

static int pool_start(pool *pl, const ctx *c, unsigned J)
{
    const pid_t parent = getpid();
    fflush(NULL); /* or a child writes the parent's buffered output again */
    for (unsigned w = 0; w < J; w++) {
        int p[2];
        pid_t pid = -1;
        if (pipe(p) == 0 && (pid = fork()) < 0) {
            close(p[0]);
            close(p[1]);
        }
        if (pid < 0) {
            fprintf(stderr, "kcsteer explore: cannot start a worker: %s\n", strerror(errno));
            return -1;
        }
        if (pid == 0) {
            die_with_parent(parent);
            signal(SIGPIPE, SIG_IGN); /* a closed pipe is a write error, handled */
            close(p[0]);
            for (unsigned u = 0; u < w; u++)
                close(pl->fd[u]); /* the parent's, or the parent could not close them */
            _exit(run_worker(c, w, J, p[1], parent));
        }
        close(p[1]);
        pl->fd[w] = p[0];
        pl->pid[w] = pid;
        pl->J = w + 1;
    }
    return 0;
}

/* Reads what the workers sent: worker @p need always, the others while less than @p window
 * bytes ahead (beyond that they wait on their full pipes). -1 on a poll error. */
static int pool_read(pool *pl, unsigned need, size_t window)
{
    struct pollfd pfd[256];
    unsigned who[256], n = 0;
    for (unsigned w = 0; w < pl->J; w++)
        if (!pl->eof[w] && (w == need || pl->in[w].len - pl->off[w] < window)) {
            pfd[n] = (struct pollfd){.fd = pl->fd[w], .events = POLLIN};
            who[n++] = w;
        }
    int ready = poll(pfd, n, 100);
    if (ready < 0)
        return errno == EINTR ? 0 : -1;
    for (unsigned i = 0; i < n; i++) {
        if (!(pfd[i].revents & (POLLIN | POLLHUP | POLLERR)))
            continue;
        unsigned w = who[i];
        bytes *b = &pl->in[w];
        if (pl->off[w] > 0 && pl->off[w] >= b->len - pl->off[w]) {
            memmove(b->p, b->p + pl->off[w], b->len - pl->off[w]);
            b->len -= pl->off[w];
            pl->off[w] = 0;
        }
        if (bytes_reserve(b, (size_t)1 << 16))
            return -1;
        ssize_t got = read(pl->fd[w], b->p + b->len, (size_t)1 << 16);
        if (got > 0)
            b->len += (size_t)got;
        else if (got == 0 || errno != EINTR)
            pl->eof[w] = 1;
    }
    return 0;
}

/* Merges the workers' records in sample order until all are in or the worker of the next
 * sample has stopped (interrupted or failed; pool_finish says which). */
static int pool_merge(pool *pl, sink *k, int progress)
{
    const size_t window = pl->J <= 32 ? (size_t)1 << 20 : ((size_t)32 << 20) / pl->J;
    double t0 = now_s(), last = 0.0;
    int forwarded = 0;
    while (k->done < k->c->plan.n_samples) {
        unsigned need = (unsigned)((k->done / KCS_EXPLORE_BLOCK) % pl->J);
        bytes *b = &pl->in[need];
        size_t used;
        int r = take_record(k, b->p ? b->p + pl->off[need] : NULL, b->len - pl->off[need], &used);
        if (r < 0) {
            fprintf(stderr, "kcsteer explore: worker %u sent a corrupt record\n", need);
            return EXIT_INTERNAL;
        }
        if (r > 0) {
            pl->off[need] += used;
            if (k->done % KCS_EXPLORE_BLOCK == 0 && ferror(k->out))
                return EXIT_IO;
            continue;
        }
        if (pl->eof[need])
            break;
        if (interrupted && !forwarded) {
            for (unsigned w = 0; w < pl->J; w++)
                kill(pl->pid[w], SIGINT);
            forwarded = 1;
        }
        if (progress)
            show_progress(k, t0, &last);
        if (pool_read(pl, need, window)) {
            fprintf(stderr, "kcsteer explore: cannot read the workers' rows: %s\n", strerror(errno));
            return EXIT_INTERNAL;
        }
    }
    return 0;
}

/* Stops the workers (when the merge ended early), closes the pipes and reaps them. Returns
 * 0; 130 when one stopped on an interrupt; EXIT_COMPUTE when one failed. */
static int pool_finish(pool *pl, int early)
{
    int status = 0;
    for (unsigned w = 0; w < pl->J; w++) {
        if (early)
            kill(pl->pid[w], SIGINT);
        close(pl->fd[w]); /* a worker blocked on its full pipe gets EPIPE */
        free(pl->in[w].p);
    }
    for (unsigned w = 0; w < pl->J; w++) {
        int ws;
        while (waitpid(pl->pid[w], &ws, 0) < 0)
            if (errno != EINTR) {
                ws = 0;
                break;
            }
        if (WIFEXITED(ws) && WEXITSTATUS(ws) == 0)
            continue;
        if (WIFEXITED(ws) && WEXITSTATUS(ws) == 130) {
            if (!status)
                status = 130;
            continue;
        }
        if (WIFSIGNALED(ws))
            fprintf(stderr, "kcsteer explore: worker %u killed by signal %d\n", w, WTERMSIG(ws));
        else
            fprintf(stderr, "kcsteer explore: worker %u failed (exit %d)\n", w, WEXITSTATUS(ws));
        status = EXIT_COMPUTE;
    }
    return status;
}

/* --jobs J >= 2: returns 0, 130 when interrupted, or an exit status. */
static int run_pool(sink *k, unsigned J, int progress)
{
    static pool pl;
    memset(&pl, 0, sizeof pl);
    int status = pool_start(&pl, k->c, J) ? EXIT_INTERNAL : pool_merge(&pl, k, progress);
    int ws = pool_finish(&pl, status != 0 || k->done < k->c->plan.n_samples);
    if (status == 0 || (status == 130 && ws == EXIT_COMPUTE))
        status = ws;
    return status;
}

#ifdef KCS_WITH_MPI
enum { TAG_ROWS = 1, TAG_STOP = 2 };
#define MPI_END UINT64_MAX

/* A worker rank's stop_fn: has rank 0 sent its (only) stop message? */
static int mpi_stopped(void *arg)
{
    int *got = arg, flag = 0;
    if (!*got) {
        MPI_Iprobe(0, TAG_STOP, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
        if (flag) {
            MPI_Recv(NULL, 0, MPI_BYTE, 0, TAG_STOP, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            *got = 1;
        }
    }
    return *got;
}

/* Rank r > 0 of P: each block of r, r + P, ... goes to rank 0 as {bytes, 0} and the
 * records; then {MPI_END, status}. Rank 0 sends every rank one stop message, read while
 * working or at the end. A failure is reported to rank 0, so the exit status is 0. */
static int mpi_worker(const ctx *c, unsigned r, unsigned P)
{
    kcs_vehicle v = *kcs_design_vehicle(c->spec->base);
    static bytes b;
    int stopped = 0, status = 0;
    for (uint64_t blk = r; blk < block_count(c) && !status && !stopped; blk += P) {
        b.len = 0;
        status = eval_block(&b, c, &v, blk, mpi_stopped, &stopped);
        uint64_t head[2] = {b.len, 0};
        MPI_Send(head, 2, MPI_UINT64_T, 0, TAG_ROWS, MPI_COMM_WORLD);
        if (b.len > 0)
            MPI_Send(b.p, (int)b.len, MPI_BYTE, 0, TAG_ROWS, MPI_COMM_WORLD);
    }
    uint64_t end[2] = {MPI_END, (uint64_t)status};
    MPI_Send(end, 2, MPI_UINT64_T, 0, TAG_ROWS, MPI_COMM_WORLD);
    if (!stopped)
        MPI_Recv(NULL, 0, MPI_BYTE, 0, TAG_STOP, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return EXIT_OK;
}

/* Rank 0: the next message of rank @p r into @p b; returns MPI_END's status + 1 at the
 * end, else 0. Waits with MPI_Iprobe, so an interrupt is passed on while waiting. */
static int mpi_next(bytes *b, unsigned r, unsigned P, int *stop_sent)
{
    for (;;) {
        int flag = 0;
        MPI_Iprobe((int)r, TAG_ROWS, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
        if (flag)
            break;
        if (interrupted && !*stop_sent) {
            for (unsigned q = 1; q < P; q++)
                MPI_Send(NULL, 0, MPI_BYTE, (int)q, TAG_STOP, MPI_COMM_WORLD);
            *stop_sent = 1;
        }
        struct timespec ts = {0, 1000000};
        nanosleep(&ts, NULL);
    }
    uint64_t head[2];
    MPI_Recv(head, 2, MPI_UINT64_T, (int)r, TAG_ROWS, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    b->len = 0;
    if (head[0] == MPI_END)
        return (int)head[1] + 1;
    if (head[0] == 0)
        return 0; /* stopped before its block's first sample: no records follow */
    if (bytes_reserve(b, (size_t)head[0]))
        MPI_Abort(MPI_COMM_WORLD, EXIT_INTERNAL); /* the sender would wait forever */
    MPI_Recv(b->p, (int)head[0], MPI_BYTE, (int)r, TAG_ROWS, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    b->len = (size_t)head[0];
    return 0;
}

/* Rank 0 of P: evaluates blocks 0, P, 2P, ... itself and takes the others from their
 * ranks, in block order, until all are in or a block comes short (its rank stopped);
 * then stops the ranks and drains them. @p k NULL: only stop and drain (no output). */
static int run_mpi(sink *k, const ctx *c, unsigned P, int progress)
{
    kcs_vehicle v = *kcs_design_vehicle(c->spec->base);
    static bytes b;
    static int ended[4096];
    int status = k ? 0 : EXIT_IO, stop_sent = 0;
    double t0 = now_s(), last = 0.0;
    for (uint64_t blk = 0; blk < block_count(c) && !status; blk++) {
        unsigned r = (unsigned)(blk % P);
        b.len = 0;
        if (r == 0)
            status = eval_block(&b, c, &v, blk, NULL, NULL);
        else if ((ended[r] = mpi_next(&b, r, P, &stop_sent)) != 0)
            status = ended[r] - 1 ? ended[r] - 1 : 130;
        if (take_all(k, &b))
            status = EXIT_INTERNAL;
        else if (ferror(k->out))
            status = EXIT_IO;
        else if (!status && k->done < blk * KCS_EXPLORE_BLOCK + block_size(c, blk))
            status = 130; /* rank r was interrupted inside the block */
        if (progress)
            show_progress(k, t0, &last);
    }
    if (!stop_sent)
        for (unsigned q = 1; q < P; q++)
            MPI_Send(NULL, 0, MPI_BYTE, (int)q, TAG_STOP, MPI_COMM_WORLD);
    for (unsigned q = 1; q < P; q++)
        while (!ended[q])
            if ((ended[q] = mpi_next(&b, q, P, &stop_sent)) > 1 && ended[q] != 131)
                status = EXIT_COMPUTE;
    return status;
}
#endif

/* Does the regular file @p path end with the partial marker of an interrupted run (its
 * last line, see write_trailer)? Anything else (a FIFO, a device) is not read. */
static int was_partial(const char *path)
{
    struct stat st;
    if (stat(path, &st) != 0 || !S_ISREG(st.st_mode))
        return 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    char tail[512];
    size_t n = 0;
    if (fseek(f, st.st_size > (off_t)sizeof tail - 1 ? st.st_size - (off_t)sizeof tail + 1 : 0, SEEK_SET) == 0)
        n = fread(tail, 1, sizeof tail - 1, f);
    fclose(f);
    while (n > 0 && tail[n - 1] == '\n')
        n--;
    tail[n] = '\0';
    char *last = strrchr(tail, '\n');
    last = last ? last + 1 : tail;
    return strncmp(last, "# PARTIAL", 9) == 0 || strstr(last, "\"partial\":true") != NULL;
}

/* The first line(s): CSV column names, or the JSON lines' header object. */
static void write_header(FILE *f, const ctx *c)
{
    if (c->json) {
        fprintf(f, "{\"explore\":{\"method\":\"%s\",\"samples\":%llu}}\n", method_name(c->plan.method),
                (unsigned long long)c->plan.n_samples);
        return;
    }
    fputs("sample", f);
    for (size_t i = 0; i < c->n; i++) {
        fputc(',', f);
        csv_str(f, c->names[0][i]);
    }
    for (size_t k = 0; k < 2; k++)
        for (size_t t = 0; t < c->m; t++) {
            fputc(',', f);
            csv_str(f, c->names[k + 1][t]);
        }
    fputs(",met_all\n", f);
}

/* The last line of an output that stops before the last sample: rows are streamed as they
 * are merged, so the marker can only come at the end. */
static void write_trailer(FILE *f, const ctx *c, uint64_t done, const char *why)
{
    if (c->json)
        fprintf(f, "{\"explore\":{\"method\":\"%s\",\"samples\":%llu,\"done\":%llu,\"partial\":true,"
                   "\"reason\":\"%s\"}}\n",
                method_name(c->plan.method), (unsigned long long)c->plan.n_samples, (unsigned long long)done, why);
    else
        fprintf(f, "# PARTIAL: %s after %llu of %llu samples\n", why, (unsigned long long)done,
                (unsigned long long)c->plan.n_samples);
}

static int parse_u64(uint64_t *out, const char *opt, const char *arg, uint64_t min)
{
    char *end;
    errno = 0;
    unsigned long long v = strtoull(arg, &end, 10);
    if (errno || end == arg || *end || arg[0] == '-' || v < min) {
        cli_usage_error("explore", "%s wants an integer >= %llu, not '%s'", opt, (unsigned long long)min, arg);
        return -1;
    }
    *out = v;
    return 0;
}

/* Histogram ranges: the first min(1000, N) samples, widened by 10 % of their span. */
static int init_summary(summary *s, const ctx *c, unsigned bins)
{
    s->stat = calloc(c->m, sizeof *s->stat);
    if (!s->stat)
        return -1;
    size_t n0 = c->plan.n_samples < 1000 ? (size_t)c->plan.n_samples : 1000;
    static double x0[1000 * KCS_SPEC_MAX_FREE];
    double lo[KCS_SPEC_MAX_TARGETS], hi[KCS_SPEC_MAX_TARGETS], val[KCS_SPEC_MAX_TARGETS];
    for (size_t t = 0; t < c->m; t++) {
        lo[t] = HUGE_VAL;
        hi[t] = -HUGE_VAL;
    }
    kcs_explore_samples(&c->plan, 0, n0, x0, NULL);
    kcs_vehicle v = *kcs_design_vehicle(c->spec->base);
    for (size_t k = 0; k < n0; k++) {
        evaluate(c, &v, x0 + k * c->n, val);
        for (size_t t = 0; t < c->m; t++)
            if (isfinite(val[t])) {
                lo[t] = fmin(lo[t], val[t]);
                hi[t] = fmax(hi[t], val[t]);
            }
    }
    for (size_t t = 0; t < c->m; t++) {
        double w = 0.1 * (hi[t] - lo[t]);
        kcs_explore_stat_init(&s->stat[t], lo[t] - w, hi[t] + w, bins);
        s->worst_margin[t] = HUGE_VAL;
        s->worst_value[t] = (double)NAN;
    }
    return 0;
}

/* Evaluate every sample (in this process, forked workers or MPI ranks), write the rows,
 * the trailer when partial, and the statistics. Returns the exit status. */
static int run_and_write(const ctx *c, summary *s, const char *output, const char *summary_path,
                         uint64_t jobs, int progress, int mpi_size, int mpi_rank)
{
    (void)mpi_size;
    (void)mpi_rank;
#ifdef KCS_WITH_MPI
    if (mpi_size > 1 && mpi_rank > 0)
        return mpi_worker(c, (unsigned)mpi_rank, (unsigned)mpi_size);
#endif
    out_stream o;
    int direct;
    if (open_output(&o, &direct, output)) {
#ifdef KCS_WITH_MPI
        if (mpi_size > 1)
            run_mpi(NULL, c, (unsigned)mpi_size, 0); /* stop the other ranks */
#endif
        return EXIT_IO;
    }
    write_header(o.f, c);
    sink k = {c, o.f, s, 0};
    uint64_t nblocks = block_count(c);
    unsigned J = (unsigned)(jobs < nblocks ? jobs : nblocks);
    int run;
#ifdef KCS_WITH_MPI
    if (mpi_size > 1)
        run = run_mpi(&k, c, (unsigned)mpi_size, progress);
    else
#endif
        run = J > 1 ? run_pool(&k, J, progress) : run_local(&k, progress);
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
            write_trailer(o.f, c, k.done, "a worker failed");
        out_close(&o, !to_file);
        fprintf(stderr, "kcsteer explore: a worker failed after %llu of %llu samples; %s\n",
                (unsigned long long)k.done, (unsigned long long)c->plan.n_samples,
                to_file ? "no output written" : "the output is incomplete");
        return run;
    }
    if (partial)
        write_trailer(o.f, c, k.done, "interrupted");
    int status = out_close(&o, 1);
    if (status != EXIT_OK)
        return status;
    write_summary_text(stderr, c, s, k.done, partial);
    if (summary_path) {
        out_stream so;
        int sdirect;
        if (open_output(&so, &sdirect, summary_path))
            return EXIT_IO;
        write_summary_json(so.f, c, s, k.done, partial);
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

/* run_and_write() as MPI rank (MPI_Init/MPI_Finalize around it), or alone. */
static int run_explore(const ctx *c, summary *s, const char *output, const char *summary_path, uint64_t jobs,
                       int progress)
{
    int mpi_size = 1, mpi_rank = 0;
#ifdef KCS_WITH_MPI
    int inited = 0;
    MPI_Initialized(&inited);
    if (!inited)
        MPI_Init(NULL, NULL);
    MPI_Comm_size(MPI_COMM_WORLD, &mpi_size);
    MPI_Comm_rank(MPI_COMM_WORLD, &mpi_rank);
    if (mpi_size > 4096) {
        if (mpi_rank == 0)
            fprintf(stderr, "kcsteer explore: at most 4096 MPI ranks\n");
        MPI_Finalize();
        return EXIT_USAGE;
    }
#endif
    int status = run_and_write(c, s, output, summary_path, jobs, progress, mpi_size, mpi_rank);
#ifdef KCS_WITH_MPI
    MPI_Finalize(); /* on every path, or mpirun reports an abnormal end (also with -np 1) */
#endif
    return status;
}

int cmd_explore(int argc, char **argv)
{
    common_opts co = {FMT_CSV, NULL, NULL};
    uint64_t samples = 1000, seed = 1, jobs = 1, bins = 20;
    kcs_explore_method method = KCS_EXPLORE_MONTECARLO;
    kcs_explore_dist dist = KCS_EXPLORE_NORMAL;
    const char *summary_path = NULL;
    int progress = isatty(2);
    for (int i = 1; i < argc; i++) {
        const char *val;
        int r;
        if (strcmp(argv[i], "--progress") == 0) {
            progress = 1;
            continue;
        }
        if ((r = opt_value(argc, argv, &i, "--samples", &val, "explore")) != 0) {
            if (r < 0 || parse_u64(&samples, "--samples", val, 1))
                return EXIT_USAGE;
            if (samples > MAX_SAMPLES) {
                cli_usage_error("explore", "--samples is at most 2^53 = 9007199254740992 (sample "
                                           "indices must stay exact as JSON numbers), not %s", val);
                return EXIT_USAGE;
            }
            continue;
        }
        if ((r = opt_value(argc, argv, &i, "--seed", &val, "explore")) != 0) {
            if (r < 0 || parse_u64(&seed, "--seed", val, 0))
                return EXIT_USAGE;
            if (seed > MAX_SAMPLES) { /* the summary writes it as a JSON number too */
                cli_usage_error("explore", "--seed is at most 2^53 = 9007199254740992 (it must stay exact "
                                           "as a JSON number), not %s", val);
                return EXIT_USAGE;
            }
            continue;
        }
        if ((r = opt_value(argc, argv, &i, "--jobs", &val, "explore")) != 0) {
            if (r < 0 || parse_u64(&jobs, "--jobs", val, 1))
                return EXIT_USAGE;
            if (jobs > 256) {
                cli_usage_error("explore", "--jobs is at most 256");
                return EXIT_USAGE;
            }
            continue;
        }
        if ((r = opt_value(argc, argv, &i, "--bins", &val, "explore")) != 0) {
            if (r < 0 || parse_u64(&bins, "--bins", val, 1))
                return EXIT_USAGE;
            if (bins > KCS_EXPLORE_MAX_BINS) {
                cli_usage_error("explore", "--bins is at most %d", KCS_EXPLORE_MAX_BINS);
                return EXIT_USAGE;
            }
            continue;
        }
        if ((r = opt_value(argc, argv, &i, "--summary", &val, "explore")) != 0) {
            if (r < 0)
                return EXIT_USAGE;
            summary_path = val;
            continue;
        }
        if ((r = opt_value(argc, argv, &i, "--method", &val, "explore")) != 0) {
            if (r < 0)
                return EXIT_USAGE;
            const char *names[] = {"grid", "sobol", "lhs", "montecarlo"};
            size_t k = 0;
            while (k < 4 && strcmp(val, names[k]) != 0)
                k++;
            if (k == 4) {
                cli_usage_error("explore", "--method is grid, sobol, lhs or montecarlo, not '%s'", val);
                return EXIT_USAGE;
            }
            method = (kcs_explore_method)k;
            continue;
        }
        if ((r = opt_value(argc, argv, &i, "--distribution", &val, "explore")) != 0) {
            if (r < 0)
                return EXIT_USAGE;
            if (strcmp(val, "normal") == 0)
                dist = KCS_EXPLORE_NORMAL;
            else if (strcmp(val, "uniform") == 0)
                dist = KCS_EXPLORE_UNIFORM;
            else {
                cli_usage_error("explore", "--distribution is normal or uniform, not '%s'", val);
                return EXIT_USAGE;
            }
            continue;
        }
        r = common_option_or_exit(argc, argv, &i, &co, "explore", help);
        if (r >= 0)
            return r;
    }
    if (!co.file) {
        cli_usage_error("explore", "missing spec file");
        return EXIT_USAGE;
    }
    if (co.format != FMT_CSV && co.format != FMT_JSON) {
        cli_usage_error("explore", "--format is csv or json");
        return EXIT_USAGE;
    }
    /* A partial output from an interrupted run is replaced, not resumed: say so. */
    if (co.output && was_partial(co.output))
        fprintf(stderr, "kcsteer explore: %s is the partial output of an interrupted run; this "
                        "run starts clean (explore does not resume)\n",
                co.output);
    static kcs_diag_list diags;
    kcs_diag_init(&diags);
    kcs_spec *spec = NULL;
    int rc = kcs_spec_load_file(&spec, co.file, &diags);
    for (size_t i = 0; i < diags.count; i++)
        cli_print_error(&diags.items[i]);
    if (rc != KCS_OK)
        return cli_exit_for(rc);
    /* An output that is an input, a dangling link or a directory: refused before the run. */
    cli_note_spec(spec, co.file);
    if (cli_check_output(co.output) != EXIT_OK || cli_check_output(summary_path) != EXIT_OK) {
        kcs_spec_free(spec);
        return EXIT_IO;
    }
    if (cli_same_output(co.output, summary_path)) {
        cli_usage_error("explore", "-o and --summary name the same file ('%s', '%s')", co.output,
                        summary_path);
        kcs_spec_free(spec);
        return EXIT_USAGE;
    }
    cli_print_warnings(spec->base, 0);

    static ctx c;
    memset(&c, 0, sizeof c);
    c.spec = spec;
    c.n = spec->n_free;
    c.m = spec->n_targets;
    c.json = co.format == FMT_JSON;
    kcs_error e;
    int status = EXIT_OK;
    summary s;
    memset(&s, 0, sizeof s);
    if (kcs_explore_plan_init(&c.plan, spec, method, dist, samples, seed, &e) != KCS_OK) {
        cli_usage_error("explore", "%s", e.message + strlen("explore: "));
        status = EXIT_USAGE;
        goto out;
    }
    for (size_t i = 0; i < c.n; i++) {
        const kcs_field_ref *f = &spec->free[i].field;
        if (f->default_unit[0])
            snprintf(c.names[0][i], sizeof c.names[0][i], "%s [%s]", spec->free[i].path, f->default_unit);
        else
            snprintf(c.names[0][i], sizeof c.names[0][i], "%s", spec->free[i].path);
    }
    for (size_t t = 0; t < c.m; t++) {
        int dup = 0;
        for (size_t u = 0; u < t; u++)
            dup |= strcmp(spec->targets[u].name, spec->targets[t].name) == 0;
        if (dup)
            snprintf(c.names[1][t], sizeof c.names[1][t], "%s#%zu", spec->targets[t].name, t + 1);
        else
            snprintf(c.names[1][t], sizeof c.names[1][t], "%s", spec->targets[t].name);
        snprintf(c.names[2][t], sizeof c.names[2][t], "met_%s", c.names[1][t]);
    }

    /* From here on an interrupt gives a marked partial output (of no rows, if it comes
     * before the first sample), also on an MPI rank that is slower to start than rank 0. */
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESTART; /* a write to the output is not cut short; poll still wakes */
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    if (init_summary(&s, &c, (unsigned)bins)) {
        fprintf(stderr, "kcsteer explore: out of memory\n");
        status = EXIT_INTERNAL;
        goto out;
    }
    status = run_explore(&c, &s, co.output, summary_path, jobs, progress);
out:
    free(s.stat);
    kcs_spec_free(spec);
    return status;
}
