/* SPDX-License-Identifier: MIT */
/*
 * kcsteer explore: the run — every sample evaluated with kcs_spec_eval(), in this
 * process, in forked workers or in MPI ranks, merged in sample order (docs/explore.md).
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
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <kcsteer/pool.h>

#include "explore_priv.h"

#ifdef KCS_WITH_MPI
#include <mpi.h>
#endif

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

/* Evaluate the targets of one sample (NaN where a metric fails). */
static void evaluate(const ctx *c, const double *x, double *val)
{
    kcs_spec_eval(val, NULL, c->ev, x, NULL);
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
    uint32_t len = (uint32_t)explore_format_row(c, rec + REC_HEAD, k, x, val);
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
static int eval_block(bytes *out, const ctx *c, uint64_t blk, stop_fn stop, void *arg)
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
        if (explore_interrupted || (stop && i % 64 == 0 && stop(arg)))
            return 130;
        evaluate(c, x + i * c->n, val);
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

/* Worker w of J: sends its blocks' records to @p fd; returns the worker's exit status. */
static int run_worker(const ctx *c, unsigned w, unsigned jobs, int fd, pid_t parent)
{
    static bytes b;
    int status = 0;
    for (uint64_t blk = w; blk < block_count(c) && !status; blk += jobs) {
        if (getppid() != parent)
            return EXIT_INTERNAL; /* orphaned where PR_SET_PDEATHSIG does not exist */
        b.len = 0;
        status = eval_block(&b, c, blk, NULL, NULL);
        if (write_all(fd, b.p, b.len) != 0) {
            if (explore_interrupted)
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
    static bytes b;
    double t0 = now_s(), last = 0.0;
    int status = 0;
    for (uint64_t blk = 0; blk < block_count(k->c) && !status; blk++) {
        b.len = 0;
        status = eval_block(&b, k->c, blk, NULL, NULL);
        if (take_all(k, &b))
            status = EXIT_INTERNAL;
        else if (ferror(k->out))
            status = EXIT_IO; /* a full disk: stop now, not after the last sample */
        if (progress)
            show_progress(k, t0, &last);
    }
    return status;
}

/* What pool_worker() needs to be worker w of J. */
typedef struct worker_job {
    const ctx *c;
    unsigned jobs;
    pid_t parent;
} worker_job;

/* run_worker() as a kcs_pool_worker_fn. */
static int pool_worker(void *arg, unsigned w, int fd)
{
    const worker_job *j = arg;
    return run_worker(j->c, w, j->jobs, fd, j->parent);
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
    worker_job job = {c, J, getpid()};
    if (kcs_pool_start(pl->pid, pl->fd, J, pool_worker, &job) != 0) {
        fprintf(stderr, "kcsteer explore: cannot start a worker: %s\n", strerror(errno));
        return -1;
    }
    pl->J = J;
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
        if (explore_interrupted && !forwarded) {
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
    static bytes b;
    int stopped = 0, status = 0;
    for (uint64_t blk = r; blk < block_count(c) && !status && !stopped; blk += P) {
        b.len = 0;
        status = eval_block(&b, c, blk, mpi_stopped, &stopped);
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
        if (explore_interrupted && !*stop_sent) {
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
    static bytes b;
    static int ended[4096];
    int status = k ? 0 : EXIT_IO, stop_sent = 0;
    double t0 = now_s(), last = 0.0;
    for (uint64_t blk = 0; blk < block_count(c) && !status; blk++) {
        unsigned r = (unsigned)(blk % P);
        b.len = 0;
        if (r == 0)
            status = eval_block(&b, c, blk, NULL, NULL);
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

/* Histogram ranges: the first min(1000, N) samples, widened by 10 % of their span. */
int explore_init_summary(summary *s, const ctx *c, unsigned bins)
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
    for (size_t k = 0; k < n0; k++) {
        evaluate(c, x0 + k * c->n, val);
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
    if (explore_open_output(&o, &direct, output)) {
#ifdef KCS_WITH_MPI
        if (mpi_size > 1)
            run_mpi(NULL, c, (unsigned)mpi_size, 0); /* stop the other ranks */
#endif
        return EXIT_IO;
    }
    explore_write_header(o.f, c);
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

/* run_and_write() as MPI rank (MPI_Init/MPI_Finalize around it), or alone. */
int explore_run_explore(const ctx *c, summary *s, const char *output, const char *summary_path, uint64_t jobs,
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

