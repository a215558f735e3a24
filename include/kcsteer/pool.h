/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the worker pool of the studies. Ipopt and MUMPS are not thread-safe, so a
 * parallel study (optimise --starts, explore --jobs) runs its workers as forked
 * processes, each sending its results to the parent through a pipe. The spawning, the
 * tie to the parent's life and the stop-and-reap exist here once.
 */
#ifndef KCSTEER_POOL_H
#define KCSTEER_POOL_H

#include <sys/types.h>

#include "common.h"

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

#endif /* KCSTEER_POOL_H */
