/* SPDX-License-Identifier: MIT */
/* kcsteer: the studies' fork pool (include/kcsteer/pool.h). */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif
#include <sys/wait.h>

#include <kcsteer/pool.h>

void kcs_pool_kill(const pid_t *pid, const int *fd, unsigned n)
{
    for (unsigned w = 0; w < n; w++) {
        kill(pid[w], SIGKILL);
        close(fd[w]);
    }
    for (unsigned w = 0; w < n; w++)
        while (waitpid(pid[w], NULL, 0) < 0 && errno == EINTR)
            ;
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
        _exit(KCS_POOL_ORPHANED);
}

int kcs_pool_start(pid_t *pid, int *fd, unsigned jobs, kcs_pool_worker_fn fn, void *arg)
{
    const pid_t parent = getpid();
    fflush(NULL); /* or a child writes the parent's buffered output again */
    for (unsigned w = 0; w < jobs; w++) {
        int p[2];
        pid_t child = -1;
        if (pipe(p) == 0 && (child = fork()) < 0) {
            close(p[0]);
            close(p[1]);
        }
        if (child < 0) {
            const int e = errno;
            kcs_pool_kill(pid, fd, w);
            errno = e;
            return -1;
        }
        if (child == 0) {
            die_with_parent(parent);
            signal(SIGPIPE, SIG_IGN);
            close(p[0]);
            for (unsigned u = 0; u < w; u++)
                close(fd[u]); /* the parent's, or the parent could not close them */
            _exit(fn(arg, w, p[1]));
        }
        close(p[1]);
        fd[w] = p[0];
        pid[w] = child;
    }
    return 0;
}
