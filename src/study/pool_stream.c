/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the streaming pool (include/kcsteer/pool.h) — in-process, forked and MPI
 * workers behind one interface.
 *
 * A worker's stream is a sequence of frames {length, status, flags} + the chunk. A forked
 * worker writes each frame into the next of its shared slots and only the head to its
 * pipe (a chunk larger than a slot goes whole through the pipe); it is at most its slots
 * ahead, and the parent reads ahead at most a window of bytes per worker from the pipes
 * (a worker further ahead waits on its full pipe), so memory is bounded and nothing goes
 * to disk. An MPI rank sends each frame as two messages (the header, then
 * the chunk) and waits in its send until rank 0 takes it. Rank 0 sends every other rank
 * exactly one stop message (on kcs_pool_stop() or at the close); a rank that has ended
 * waits for it, so no message is left in flight at MPI_Finalize.
 */
#define _GNU_SOURCE /* F_SETPIPE_SZ */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <stdatomic.h>
#include <sys/mman.h>
#include <sys/wait.h>
#ifdef __linux__
#include <linux/futex.h>
#include <sys/syscall.h>
#endif

#include <kcsteer/pool.h>

#include "../base/base.h"

#ifdef KCS_WITH_MPI
#include <mpi.h>
#endif

#define MAX_JOBS 4096
#define FRAME_HEAD 24
/* A frame head's third word: the worker's last frame; the chunk is in the worker's next
 * shared slot, not in the pipe. */
#define HEAD_LAST 1u
#define HEAD_SLOT 2u
/* FORK: each worker has SLOTS shared slots (memory mapped before the fork) for its chunks,
 * so a chunk is copied once (into the slot) instead of through the pipe twice; 1 MiB each,
 * 64 MiB over all workers beyond 16 of them. A larger chunk goes through the pipe. */
#define SLOTS 4u
#define SLOT_AT 64 /* the slots follow the released count */

/* The head of a worker's shared slots: the slots the parent has released (it takes a
 * worker's chunks in order, so slot k % SLOTS is free once k < released + SLOTS). */
typedef struct slot_head {
    atomic_uint released;
} slot_head;

typedef struct worker {
    pid_t pid;
    int fd;
    kcs_pool_buf in; /* FORK: bytes read and not taken yet, from off */
    size_t off;
    int eof, ended, end_status;
    uint64_t step; /* LOCAL: the next step to run */
    kcs_pool_buf out; /* LOCAL and MPI: the last chunk */
    char *slots;       /* FORK: the shared slots (map_size()), or NULL */
    unsigned sent;     /* the worker: chunks put in slots */
    unsigned taken;    /* the parent: chunks taken from slots */
    int held;          /* the parent: the last chunk taken is in a slot, not released yet */
} worker;

struct kcs_pool {
    kcs_pool_backend be;
    unsigned jobs;
    kcs_pool_step_fn fn;
    void *arg;
    pid_t parent;
    int stop_sent, stop_got;
    size_t slot_size; /* FORK: of each shared slot: a frame's head and its chunk */
    worker *w;
};

int kcs_pool_buf_reserve(kcs_pool_buf *b, size_t extra)
{
    if (b->len + extra <= b->cap)
        return 0;
    size_t cap = b->cap ? b->cap : (size_t)1 << 16;
    while (cap < b->len + extra)
        cap *= 2;
    if (b->fixed) { /* not ours to grow: move to the heap */
        char *q = malloc(cap);
        if (!q)
            return -1;
        memcpy(q, b->p, b->len);
        b->p = q;
        b->cap = cap;
        b->fixed = 0;
        return 0;
    }
    char *p = realloc(b->p, cap);
    if (!p)
        return -1;
    b->p = p;
    b->cap = cap;
    return 0;
}

kcs_pool_backend kcs_pool_backend_of(const kcs_pool *p)
{
    return p->be;
}

unsigned kcs_pool_jobs(const kcs_pool *p)
{
    return p->jobs;
}

static void put_head(char *h, uint64_t len, int status, unsigned flags)
{
    int64_t st = status;
    uint64_t l = flags;
    memcpy(h, &len, 8);
    memcpy(h + 8, &st, 8);
    memcpy(h + 16, &l, 8);
}

static void get_head(const char *h, uint64_t *len, int *status, unsigned *flags)
{
    int64_t st;
    uint64_t l;
    memcpy(len, h, 8);
    memcpy(&st, h + 8, 8);
    memcpy(&l, h + 16, 8);
    *status = (int)st;
    *flags = (unsigned)(l & (HEAD_LAST | HEAD_SLOT));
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

/* Runs one step of worker @p w into @p b: the step's return, KCS_POOL_END included. */
static int run_step(kcs_pool *p, unsigned w, uint64_t step, kcs_pool_buf *b)
{
    b->len = 0;
    if (kcs_pool_buf_reserve(b, FRAME_HEAD))
        return 70;
    b->len = FRAME_HEAD; /* room for the frame's head */
    int st = p->fn(p->arg, p, w, step, b);
    put_head(b->p, b->len - FRAME_HEAD, st == KCS_POOL_END ? 0 : st, st != 0 ? HEAD_LAST : 0);
    return st;
}

/* The worker: waits (checking that its parent lives) until slot @p k is free; -1 orphaned. */
static int slot_wait(kcs_pool *p, slot_head *h, unsigned k)
{
    for (;;) {
        const unsigned r = atomic_load(&h->released);
        if (k - r < SLOTS)
            return 0;
        if (getppid() != p->parent)
            return -1;
#ifdef __linux__
        struct timespec ts = {0, 100000000};
        syscall(SYS_futex, &h->released, FUTEX_WAIT, r, &ts, NULL, 0);
#else
        struct timespec ts = {0, 200000};
        nanosleep(&ts, NULL);
#endif
    }
}

/* The parent: worker @p wk's chunk taken last is done with; its slot is free again. */
static void slot_release(worker *wk)
{
    if (!wk->held)
        return;
    slot_head *h = (slot_head *)wk->slots;
    atomic_fetch_add(&h->released, 1u);
#ifdef __linux__
    syscall(SYS_futex, &h->released, FUTEX_WAKE, 1, NULL, NULL, 0);
#endif
    wk->held = 0;
}

/* The shared slot @p k % SLOTS of @p wk. */
static char *slot_at(const kcs_pool *p, const worker *wk, unsigned k)
{
    return wk->slots + SLOT_AT + (size_t)(k % SLOTS) * p->slot_size;
}

static size_t map_size(const kcs_pool *p)
{
    return SLOT_AT + SLOTS * p->slot_size;
}

/* A forked worker, after its first chunk (@p used bytes, faulted in slot 0): map the other
 * slots as far as a chunk like it reaches, in one call rather than a write fault per page
 * (faults are this loop's dearest system calls where the kernel runs virtualised). A
 * statistics-only chunk of a few kB does not map the slots' MiBs. Best effort. */
static void populate_slots(const kcs_pool *p, const worker *wk, size_t used)
{
#ifdef MADV_POPULATE_WRITE
    const size_t page = 4096, reach = (used + used / 4 + page - 1) / page * page;
    for (unsigned k = 1; k < SLOTS; k++) {
        char *at = slot_at(p, wk, k);
        const uintptr_t a = (uintptr_t)at / page * page;
        const size_t len = reach < p->slot_size ? reach : p->slot_size;
        (void)madvise((void *)a, (size_t)((uintptr_t)at + len - a), MADV_POPULATE_WRITE);
    }
#else
    (void)p;
    (void)wk;
    (void)used;
#endif
}

/* A forked worker: frames to @p fd until its last; returns its exit status. A step writes
 * its frame straight into the worker's next free shared slot and only the head goes
 * through the pipe; a chunk that outgrows the slot moves to the heap (kcs_pool_buf.fixed)
 * and goes through the pipe whole. */
static int fork_worker(kcs_pool *p, unsigned w, int fd)
{
    worker *wk = &p->w[w];
    kcs_pool_buf heap = {0};
    int st = 0;
    for (uint64_t step = 0; st == 0; step++) {
        if (getppid() != p->parent)
            return 70; /* orphaned where PR_SET_PDEATHSIG does not exist */
        kcs_pool_buf slot = {0}, *b = &heap;
        if (wk->slots) {
            if (slot_wait(p, (slot_head *)wk->slots, wk->sent))
                return 70;
            slot = (kcs_pool_buf){.p = slot_at(p, wk, wk->sent), .cap = p->slot_size, .fixed = 1};
            b = &slot;
        }
        st = run_step(p, w, step, b);
        size_t n = b->len;
        if (step == 0 && b == &slot && slot.fixed)
            populate_slots(p, wk, n);
        if (b == &slot && slot.fixed) {
            uint64_t len;
            int status;
            unsigned flags;
            get_head(slot.p, &len, &status, &flags);
            put_head(slot.p, len, status, flags | HEAD_SLOT);
            wk->sent++;
            n = FRAME_HEAD;
        }
        const int wrote = write_all(fd, b->p, n);
        if (b == &slot && !slot.fixed)
            free(slot.p); /* outgrew the slot */
        if (wrote != 0)
            return st > 0 ? st : 4; /* the parent has closed the pipe: it does not wait */
    }
    return st == KCS_POOL_END ? 0 : st;
}

/* fork_worker() as a kcs_pool_worker_fn. */
static int fork_body(void *arg, unsigned w, int fd)
{
    return fork_worker(arg, w, fd);
}

/* FORK: the bytes the parent reads ahead per worker at most (a worker further ahead waits
 * on its full pipe): 1 MiB, 32 MiB over all workers beyond 32 of them. */
static size_t read_window(const kcs_pool *p)
{
    return p->jobs <= 32 ? (size_t)1 << 20 : ((size_t)32 << 20) / p->jobs;
}

/* The forked workers, through kcs_pool_start() (pool.c): the same spawning, tie to the
 * parent's life and cleanup as optimise's pool. */
static int fork_start(kcs_pool *p, kcs_error *err)
{
    p->slot_size = FRAME_HEAD + (p->jobs <= 16 ? (size_t)1 << 20 : ((size_t)16 << 20) / p->jobs);
    for (unsigned w = 0; w < p->jobs; w++) {
        void *m = mmap(NULL, map_size(p), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS,
                       -1, 0);
        p->w[w].slots = m == MAP_FAILED ? NULL : m; /* none: every chunk through the pipe */
    }
    pid_t *pid = malloc(p->jobs * sizeof *pid);
    int *fd = malloc(p->jobs * sizeof *fd);
    int rc = KCS_OK;
    if (!pid || !fd) {
        p->jobs = 0;
        rc = kcs_error_set(err, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
    } else if (kcs_pool_start(pid, fd, p->jobs, fork_body, p) != 0) {
        const int e = errno;
        for (unsigned w = 0; w < p->jobs; w++)
            if (p->w[w].slots)
                munmap(p->w[w].slots, map_size(p));
        p->jobs = 0; /* the ones started are reaped already */
        rc = kcs_error_set(err, KCS_ERROR, (kcs_srcloc){0}, "cannot start a worker: %s", strerror(e));
    } else {
        for (unsigned w = 0; w < p->jobs; w++) {
            p->w[w].pid = pid[w];
            p->w[w].fd = fd[w];
            /* A pipe of a window's size: a worker writes a whole block's chunk in one call
             * and the parent reads it in a few (best effort: the system may cap the size). */
            (void)fcntl(fd[w], F_SETPIPE_SZ, (int)read_window(p));
        }
    }
    free(pid);
    free(fd);
    return rc;
}

#ifdef KCS_WITH_MPI
enum { TAG_FRAME = 1, TAG_STOP = 2 };

/* Waits, sleeping rather than spinning in MPI's progress loop, until both sends of @p rq
 * are done. */
static void mpi_wait_sent(MPI_Request *rq)
{
    for (;;) {
        int done = 0;
        MPI_Testall(2, rq, &done, MPI_STATUSES_IGNORE);
        if (done)
            return;
        struct timespec ts = {0, 100000};
        nanosleep(&ts, NULL);
    }
}

/* Rank r > 0: every frame to rank 0, then the stop message (read here if not yet). Two
 * buffers: the rank evaluates its next step while rank 0 has not taken the last one yet
 * (messages from one rank arrive in the order they were sent). */
static int mpi_worker(kcs_pool *p, unsigned r)
{
    kcs_pool_buf b[2] = {{0}, {0}};
    MPI_Request rq[2][2] = {{MPI_REQUEST_NULL, MPI_REQUEST_NULL}, {MPI_REQUEST_NULL, MPI_REQUEST_NULL}};
    int st = 0;
    for (uint64_t step = 0; st == 0; step++) {
        const int i = (int)(step & 1);
        mpi_wait_sent(rq[i]);
        st = run_step(p, r, step, &b[i]);
        if (st == 70 && b[i].len < FRAME_HEAD)
            MPI_Abort(MPI_COMM_WORLD, 70); /* out of memory: rank 0 would wait forever */
        MPI_Isend(b[i].p, FRAME_HEAD, MPI_BYTE, 0, TAG_FRAME, MPI_COMM_WORLD, &rq[i][0]);
        if (b[i].len > FRAME_HEAD)
            MPI_Isend(b[i].p + FRAME_HEAD, (int)(b[i].len - FRAME_HEAD), MPI_BYTE, 0, TAG_FRAME, MPI_COMM_WORLD,
                      &rq[i][1]);
    }
    mpi_wait_sent(rq[0]);
    mpi_wait_sent(rq[1]);
    if (!p->stop_got)
        MPI_Recv(NULL, 0, MPI_BYTE, 0, TAG_STOP, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    free(b[0].p);
    free(b[1].p);
    return 0;
}

static void finalize_mpi(void)
{
    int done = 0;
    MPI_Finalized(&done);
    if (!done)
        MPI_Finalize();
}

/* MPI under mpirun with more than one rank: 1 (and the pool set up), else 0; -1 with
 * more ranks than a pool holds. */
static int mpi_setup(kcs_pool *p)
{
    /* Started by mpirun with more than one rank? (Open MPI, then MPICH and Hydra.) A
     * process not started so (or a single rank) never initialises MPI: a singleton's
     * MPI_Init starts helper processes of its own beside the forked workers. */
    const char *env = getenv("OMPI_COMM_WORLD_SIZE");
    if (!env)
        env = getenv("PMI_SIZE");
    if (!env || atol(env) <= 1)
        return 0;
    int inited = 0, size = 1;
    MPI_Initialized(&inited);
    if (!inited) {
        /* Finalized at exit, after the caller has written its output: under a terminating
         * mpirun MPI_Finalize may not return before the ranks are killed. */
        MPI_Init(NULL, NULL);
        atexit(finalize_mpi);
    }
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    if (size <= 1)
        return 0;
    if (size > MAX_JOBS)
        return -1;
    p->be = KCS_POOL_MPI;
    p->jobs = (unsigned)size;
    return 1;
}
#endif

int kcs_pool_open(kcs_pool **out, int *worker_status, unsigned jobs, kcs_pool_step_fn fn, void *arg,
                  kcs_error *err)
{
    *out = NULL;
    *worker_status = 0;
    kcs_pool *p = calloc(1, sizeof *p);
    if (!p)
        return kcs_error_set(err, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
    p->fn = fn;
    p->arg = arg;
    p->parent = getpid();
    p->jobs = jobs < 1 ? 1 : jobs > MAX_JOBS ? MAX_JOBS : jobs;
    p->be = p->jobs > 1 ? KCS_POOL_FORK : KCS_POOL_LOCAL;
#ifdef KCS_WITH_MPI
    const int mpi = mpi_setup(p);
    if (mpi < 0) {
        free(p);
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "at most %d MPI ranks", MAX_JOBS);
    }
    if (mpi) {
        int rank = 0;
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        if (rank > 0) {
            *worker_status = mpi_worker(p, (unsigned)rank);
            free(p);
            return KCS_OK;
        }
    }
#endif
    p->w = calloc(p->jobs, sizeof *p->w);
    if (!p->w) {
        p->jobs = 0;
        kcs_pool_close(p);
        return kcs_error_set(err, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
    }
    for (unsigned w = 0; w < p->jobs; w++)
        p->w[w].fd = -1;
    if (p->be == KCS_POOL_FORK && fork_start(p, err) != KCS_OK) {
        kcs_pool_close(p);
        return KCS_ERROR;
    }
    *out = p;
    return KCS_OK;
}

/* LOCAL (and MPI's worker 0): run the next step here. */
static int next_local(const char **data, size_t *len, int *status, kcs_pool *p, worker *wk, unsigned w)
{
    int st = run_step(p, w, wk->step++, &wk->out);
    if (st == 70 && wk->out.len < FRAME_HEAD) {
        wk->ended = 1;
        wk->end_status = *status = 70;
        return KCS_POOL_ENDED;
    }
    *data = wk->out.p + FRAME_HEAD;
    *len = wk->out.len - FRAME_HEAD;
    *status = st == KCS_POOL_END ? 0 : st;
    if (st != 0) {
        wk->ended = 1;
        wk->end_status = *status;
        if (st == KCS_POOL_END)
            return KCS_POOL_ENDED;
    }
    return KCS_POOL_CHUNK;
}

/* FORK: how a worker whose pipe ended without its last frame died. */
static int reap_died(kcs_pool *p, worker *wk, unsigned w, kcs_error *err)
{
    int ws = 0;
    while (waitpid(wk->pid, &ws, 0) < 0)
        if (errno != EINTR) {
            ws = 0;
            break;
        }
    wk->pid = -1;
    wk->ended = 1;
    wk->end_status = KCS_POOL_DIED;
    if (WIFSIGNALED(ws))
        kcs_error_set(err, KCS_ERROR, (kcs_srcloc){0}, "worker %u killed by signal %d", w, WTERMSIG(ws));
    else
        kcs_error_set(err, KCS_ERROR, (kcs_srcloc){0}, "worker %u failed (exit %d)", w, WEXITSTATUS(ws));
    (void)p;
    return KCS_POOL_DIED;
}

/* FORK: reads what the workers sent: worker @p need always, the others while less than a
 * window ahead. -1 on a poll error. */
static int fork_read(kcs_pool *p, unsigned need)
{
    const size_t window = read_window(p);
    struct pollfd *pfd = malloc(p->jobs * sizeof *pfd);
    unsigned *who = malloc(p->jobs * sizeof *who), n = 0;
    if (!pfd || !who) {
        free(pfd);
        free(who);
        return -1;
    }
    for (unsigned w = 0; w < p->jobs; w++) {
        const worker *wk = &p->w[w];
        if (!wk->eof && (w == need || wk->in.len - wk->off < window)) {
            pfd[n] = (struct pollfd){.fd = wk->fd, .events = POLLIN};
            who[n++] = w;
        }
    }
    int ready = poll(pfd, n, 100), rc = 0;
    if (ready < 0 && errno != EINTR)
        rc = -1;
    for (unsigned i = 0; ready > 0 && i < n && rc == 0; i++) {
        if (!(pfd[i].revents & (POLLIN | POLLHUP | POLLERR)))
            continue;
        worker *wk = &p->w[who[i]];
        kcs_pool_buf *b = &wk->in;
        if (wk->off == b->len) {
            b->len = wk->off = 0; /* all taken: nothing to move */
        } else if (wk->off > 0 && wk->off >= b->len - wk->off) {
            memmove(b->p, b->p + wk->off, b->len - wk->off);
            b->len -= wk->off;
            wk->off = 0;
        }
        /* What the pipe holds, up to a window: one read per block's chunk, not one per 64 kB.
         * With shared slots the pipe carries the frames' heads only (a chunk too large for
         * a slot is rare): 64 kB, not a window of fresh heap pages to fault in. */
        const size_t want = wk->slots ? (size_t)1 << 16 : window;
        if (kcs_pool_buf_reserve(b, want)) {
            rc = -1;
            break;
        }
        ssize_t got = read(wk->fd, b->p + b->len, want);
        if (got > 0)
            b->len += (size_t)got;
        else if (got == 0 || errno != EINTR)
            wk->eof = 1;
    }
    free(pfd);
    free(who);
    return rc;
}

/* FORK and MPI: a frame of @p n bytes at @p at (status @p st, the worker's last or not) is
 * the caller's chunk: CHUNK, or ENDED for an empty last frame. */
static int take_frame(const char **data, size_t *len, int *status, worker *wk, const char *at, uint64_t n,
                      int st, unsigned flags)
{
    const int last = (flags & HEAD_LAST) != 0;
    *data = at;
    *len = (size_t)n;
    *status = st;
    if (last) {
        wk->ended = 1;
        wk->end_status = st;
        if (n == 0)
            return KCS_POOL_ENDED;
    }
    return KCS_POOL_CHUNK;
}

/* FORK: worker @p w's next frame, if it is in. */
static int next_fork(const char **data, size_t *len, int *status, kcs_pool *p, worker *wk, unsigned w,
                     kcs_error *err)
{
    slot_release(wk); /* the chunk taken before is done with */
    for (int round = 0;; round++) {
        size_t avail = wk->in.len - wk->off;
        if (avail >= FRAME_HEAD) {
            uint64_t n;
            int st;
            unsigned flags;
            get_head(wk->in.p + wk->off, &n, &st, &flags);
            if (n > ((size_t)1 << 40) || ((flags & HEAD_SLOT) && (!wk->slots || n > p->slot_size - FRAME_HEAD)))
                return kcs_error_set(err, KCS_ERROR, (kcs_srcloc){0}, "worker %u sent a corrupt stream", w), -1;
            if (flags & HEAD_SLOT) {
                wk->off += FRAME_HEAD;
                wk->held = 1;
                const char *at = slot_at(p, wk, wk->taken++) + FRAME_HEAD;
                return take_frame(data, len, status, wk, at, n, st, flags);
            }
            if (avail - FRAME_HEAD >= n) {
                wk->off += FRAME_HEAD + (size_t)n;
                return take_frame(data, len, status, wk, wk->in.p + wk->off - n, n, st, flags);
            }
        }
        if (wk->eof) {
            *status = reap_died(p, wk, w, err);
            return KCS_POOL_ENDED;
        }
        if (round > 0)
            return KCS_POOL_AGAIN;
        if (fork_read(p, w))
            return kcs_error_set(err, KCS_ERROR, (kcs_srcloc){0}, "cannot read the workers' results: %s",
                                 strerror(errno)), -1;
    }
}

#ifdef KCS_WITH_MPI
/* MPI: rank @p w's next frame, if it has come within about 0.1 s. */
static int next_mpi(const char **data, size_t *len, int *status, kcs_pool *p, worker *wk, unsigned w,
                    kcs_error *err)
{
    for (int i = 0;; i++) {
        int flag = 0;
        MPI_Iprobe((int)w, TAG_FRAME, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
        if (flag)
            break;
        if (i >= 500)
            return KCS_POOL_AGAIN;
        struct timespec ts = {0, 200000};
        nanosleep(&ts, NULL);
    }
    char head[FRAME_HEAD];
    uint64_t n;
    int st;
    unsigned flags;
    MPI_Recv(head, FRAME_HEAD, MPI_BYTE, (int)w, TAG_FRAME, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    get_head(head, &n, &st, &flags);
    wk->out.len = 0;
    if (n > 0 && (n > INT32_MAX || kcs_pool_buf_reserve(&wk->out, (size_t)n)))
        MPI_Abort(MPI_COMM_WORLD, 70); /* the sender would wait forever */
    if (n > 0)
        MPI_Recv(wk->out.p, (int)n, MPI_BYTE, (int)w, TAG_FRAME, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    (void)p;
    (void)err;
    return take_frame(data, len, status, wk, wk->out.p, n, st, flags);
}
#endif

int kcs_pool_next(const char **data, size_t *len, int *status, kcs_pool *p, unsigned w, kcs_error *err)
{
    *data = NULL;
    *len = 0;
    worker *wk = &p->w[w];
    if (wk->ended) {
        *status = wk->end_status;
        return KCS_POOL_ENDED;
    }
    if (p->be == KCS_POOL_LOCAL || (p->be == KCS_POOL_MPI && w == 0))
        return next_local(data, len, status, p, wk, w);
#ifdef KCS_WITH_MPI
    if (p->be == KCS_POOL_MPI)
        return next_mpi(data, len, status, p, wk, w, err);
#endif
    return next_fork(data, len, status, p, wk, w, err);
}

int kcs_pool_stopping(kcs_pool *p)
{
#ifdef KCS_WITH_MPI
    if (p->be == KCS_POOL_MPI && !p->stop_got && p->parent == getpid()) {
        int rank = 0, flag = 0;
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        if (rank == 0)
            return p->stop_sent;
        MPI_Iprobe(0, TAG_STOP, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
        if (flag) {
            MPI_Recv(NULL, 0, MPI_BYTE, 0, TAG_STOP, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            p->stop_got = 1;
        }
    }
#endif
    return p->stop_got || p->stop_sent;
}

void kcs_pool_stop(kcs_pool *p)
{
    if (p->stop_sent)
        return;
    p->stop_sent = 1;
    for (unsigned w = 0; w < p->jobs; w++) {
        if (p->be == KCS_POOL_FORK && p->w[w].pid > 0)
            kill(p->w[w].pid, SIGINT);
#ifdef KCS_WITH_MPI
        if (p->be == KCS_POOL_MPI && w > 0)
            MPI_Send(NULL, 0, MPI_BYTE, (int)w, TAG_STOP, MPI_COMM_WORLD);
#endif
    }
}

void kcs_pool_close(kcs_pool *p)
{
    if (!p)
        return;
    for (unsigned w = 0; w < p->jobs && p->be == KCS_POOL_FORK; w++) {
        worker *wk = &p->w[w];
        if (wk->pid > 0 && !wk->ended)
            kill(wk->pid, SIGKILL);
        if (wk->fd >= 0)
            close(wk->fd);
    }
    for (unsigned w = 0; w < p->jobs && p->be == KCS_POOL_FORK; w++)
        if (p->w[w].pid > 0)
            while (waitpid(p->w[w].pid, NULL, 0) < 0 && errno == EINTR)
                ;
#ifdef KCS_WITH_MPI
    if (p->be == KCS_POOL_MPI) {
        kcs_pool_stop(p);
        for (unsigned w = 1; w < p->jobs; w++) {
            const char *d;
            size_t n;
            int st;
            while (!p->w[w].ended)
                (void)next_mpi(&d, &n, &st, p, &p->w[w], w, NULL);
        }
    }
#endif
    for (unsigned w = 0; w < p->jobs; w++) {
        free(p->w[w].in.p);
        free(p->w[w].out.p);
        if (p->w[w].slots)
            munmap(p->w[w].slots, map_size(p));
    }
    free(p->w);
    free(p);
}
