/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the worker pool of the studies. Ipopt and MUMPS are not thread-safe, so a
 * parallel study (optimise --starts, explore --jobs) runs its workers as forked
 * processes, each sending its results to the parent through a pipe. The spawning, the
 * tie to the parent's life and the stop-and-reap exist here once.
 *
 * The streaming pool (kcs_pool) puts three backends behind one interface: workers in this
 * process (one job), forked workers (pipes) and, in a build with -Dmpi=true run under
 * mpirun with more than one rank, MPI ranks (rank 0 is worker 0 and the parent). Each
 * worker produces a sequence of byte chunks, one per step; the parent takes them worker
 * by worker in the order it chooses, so the result does not depend on the backend.
 */
#ifndef KCSTEER_POOL_H
#define KCSTEER_POOL_H

#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "common.h"
#include "error.h"

/** Exit status of a worker that finds itself orphaned (its parent died). */
#define KCS_POOL_ORPHANED 70

/** The body of worker @p w: sends its results to @p fd; returns its exit status. */
typedef int (*kcs_pool_worker_fn)(void *arg, unsigned w, int fd);

/**
 * Start @p jobs workers. Worker w runs fn(arg, w, fd) in a forked child and exits with its
 * status; the child dies with this process (PR_SET_PDEATHSIG; an exit with
 * KCS_POOL_ORPHANED when the parent died before that took hold), ignores SIGPIPE (a
 * closed pipe is a write error) and holds only its own pipe. stdio is flushed first.
 *
 * @param[out] pid  @p jobs process ids
 * @param[out] fd   @p jobs read ends, one per worker
 * @return 0; -1 with errno set when a worker could not be started (the ones already
 *         started are killed and reaped, their pipes closed)
 */
KCS_API int kcs_pool_start(pid_t *pid, int *fd, unsigned jobs, kcs_pool_worker_fn fn, void *arg);

/** Kill the @p n workers, close their pipes and reap them. */
KCS_API void kcs_pool_kill(const pid_t *pid, const int *fd, unsigned n);

/** A streaming pool (opaque): see kcs_pool_open(). */
typedef struct kcs_pool kcs_pool;

/** Where a pool's workers run. */
typedef enum kcs_pool_backend {
    KCS_POOL_LOCAL = 0, ///< in this process, one worker, run when the parent asks for a chunk
    KCS_POOL_FORK = 1,  ///< forked processes, each with a pipe to the parent
    KCS_POOL_MPI = 2,   ///< MPI ranks: rank 0 is the parent and worker 0 (run as LOCAL)
} kcs_pool_backend;

/**
 * A growable byte buffer: a step appends its chunk to it. A fixed buffer (a forked
 * worker's shared slot) is not the buffer's to grow: beyond cap its bytes move to the heap
 * and it is fixed no more.
 */
typedef struct kcs_pool_buf {
    char *p;
    size_t len, cap;
    int fixed;
} kcs_pool_buf;

/** Make room for @p extra more bytes (p may move); 0, or -1 when out of memory. */
KCS_API int kcs_pool_buf_reserve(kcs_pool_buf *b, size_t extra);

/** A step's return: worker w has no step @p step (it is done; nothing appended). */
#define KCS_POOL_END (-1)

/**
 * Step @p step (0, 1, ...) of worker @p w: append its chunk to @p out. Returns 0 (more steps
 * may follow), KCS_POOL_END, or an exit status > 0 (the worker stops after this chunk, which
 * may be partial: 130 interrupted, anything else a failure). It may poll kcs_pool_stopping().
 */
typedef int (*kcs_pool_step_fn)(void *arg, kcs_pool *pool, unsigned w, uint64_t step,
                                kcs_pool_buf *out);

/** kcs_pool_next(): a chunk; the worker's end (with its status); nothing yet (try again). */
enum { KCS_POOL_ENDED = 0, KCS_POOL_CHUNK = 1, KCS_POOL_AGAIN = 2 };

/** An end status of kcs_pool_next(): the worker died without ending its stream (@p err says how). */
#define KCS_POOL_DIED (-2)

/**
 * Open a pool of @p jobs workers running @p fn. In a build with MPI run under mpirun with
 * P > 1 ranks the backend is MPI with P workers whatever @p jobs, else FORK for @p jobs > 1, else LOCAL. A forked worker dies with this
 * process (as kcs_pool_start()); stdio is flushed first.
 *
 * MPI is initialised only when mpirun started more than one rank (OMPI_COMM_WORLD_SIZE or
 * PMI_SIZE > 1), and then finalized at exit (atexit). On an MPI rank other than 0 this runs
 * that rank's worker to its end and returns KCS_OK with *out NULL and *worker_status its
 * status (0: a failure has been reported to rank 0). The caller then returns without output.
 *
 * @return KCS_OK; KCS_ENOMEM; KCS_ERROR (a worker could not be started: err says why)
 */
KCS_API int kcs_pool_open(kcs_pool **out, int *worker_status, unsigned jobs,
                          kcs_pool_step_fn fn, void *arg, kcs_error *err);

/** The backend and the number of workers of @p p. */
KCS_API kcs_pool_backend kcs_pool_backend_of(const kcs_pool *p);
KCS_API unsigned kcs_pool_jobs(const kcs_pool *p);

/**
 * The next chunk of worker @p w, waiting at most about 0.1 s for it. A LOCAL worker (and
 * MPI's worker 0) runs its next step here.
 *
 * @param[out] data    the chunk, valid until the next call for @p w or kcs_pool_close()
 * @param[out] len     its length
 * @param[out] status  with a CHUNK: 0, or the worker's end status when it is its last;
 *                     with ENDED: the end status (0 done, KCS_POOL_DIED, or what the
 *                     step returned)
 * @return KCS_POOL_CHUNK, KCS_POOL_ENDED (also on every later call), KCS_POOL_AGAIN, or
 *         -1 (a read error or a corrupt stream; @p err says which)
 */
KCS_API int kcs_pool_next(const char **data, size_t *len, int *status, kcs_pool *p, unsigned w,
                          kcs_error *err);

/** In a step: has the parent asked the workers to stop? (MPI; fork workers get SIGINT.) */
KCS_API int kcs_pool_stopping(kcs_pool *p);

/** Ask every worker to stop at its next sample (SIGINT to forked workers, a message to ranks). */
KCS_API void kcs_pool_stop(kcs_pool *p);

/**
 * Stop the workers that have not ended (forked: killed), reap them (MPI: drain the ranks'
 * streams) and free @p p; NULL is a no-op.
 */
KCS_API void kcs_pool_close(kcs_pool *p);

#endif /* KCSTEER_POOL_H */
