/* SPDX-License-Identifier: MIT */
/* kcsteer: opening inputs and outputs safely (include/kcsteer/fileio.h has the policy). */
#define _GNU_SOURCE /* realpath; fopencookie (Linux) */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <kcsteer/fileio.h>

#include "base.h"

#ifndef NAME_MAX
#define NAME_MAX 255
#endif

/* Symbolic links followed before giving up, as the kernel's own limit. */
#define MAX_LINK_HOPS 40

static const char TEMP_SUFFIX[] = ".tmp.XXXXXX";

/* The descriptor @p path names (/dev/stdin|stdout|stderr, /dev/fd/N, /proc/self/fd/N),
 * or -1 when it names none. */
static int fd_alias(const char *path)
{
    static const char *const std_names[] = {"/dev/stdin", "/dev/stdout", "/dev/stderr"};
    for (int i = 0; i < 3; i++)
        if (strcmp(path, std_names[i]) == 0)
            return i;
    const char *digits = NULL;
    if (strncmp(path, "/dev/fd/", 8) == 0)
        digits = path + 8;
    else if (strncmp(path, "/proc/self/fd/", 14) == 0)
        digits = path + 14;
    if (!digits || *digits < '0' || *digits > '9')
        return -1;
    char *end;
    errno = 0;
    long fd = strtol(digits, &end, 10);
    if (errno || *end || fd > INT_MAX)
        return -1;
    return (int)fd;
}

/* 1 when @p path lies in /dev or /proc (by name: callers pass resolved paths too). */
static int in_dev_or_proc(const char *path)
{
    return strcmp(path, "/dev") == 0 || strcmp(path, "/proc") == 0 ||
           strncmp(path, "/dev/", 5) == 0 || strncmp(path, "/proc/", 6) == 0;
}

/* The directory part of @p path ("." when it has none); malloc()ed. */
static char *dir_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        return strdup(".");
    return strndup(path, slash == path ? 1 : (size_t)(slash - path));
}

/* @p link's target read from @p path, joined to @p path's directory when relative. */
static char *follow(const char *path, const char *link)
{
    if (link[0] == '/' || !strchr(path, '/'))
        return strdup(link);
    char *dir = dir_of(path);
    if (!dir)
        return NULL;
    size_t n = strlen(dir) + 1 + strlen(link) + 1;
    char *out = malloc(n);
    if (out)
        snprintf(out, n, "%s/%s", dir, link);
    free(dir);
    return out;
}

static char *read_link(const char *path, size_t size)
{
    char *buf = malloc(size + 1);
    if (!buf)
        return NULL;
    ssize_t got = readlink(path, buf, size + 1);
    if (got < 0 || (size_t)got > size) {
        free(buf);
        return NULL;
    }
    buf[got] = '\0';
    return buf;
}

void kcs_fileio_target_dispose(kcs_fileio_target *t)
{
    if (!t)
        return;
    free(t->target);
    t->target = NULL;
    t->fd = -1;
}

static int set_fd(kcs_fileio_target *out, int fd, const char *path, kcs_error *err)
{
    int fl = fcntl(fd, F_GETFL);
    if (fl < 0 || (fl & O_ACCMODE) == O_RDONLY)
        return kcs_error_set(err, KCS_EIO, (kcs_srcloc){0}, "cannot write '%s': %s", path,
                             fl < 0 ? strerror(errno) : "not open for writing");
    out->how = KCS_FILEIO_FD;
    out->fd = fd;
    return KCS_OK;
}

/* The resolution of an existing, non-link @p cur (the end of @p path's link chain). */
static int classify(kcs_fileio_target *out, const struct stat *st, const char *path,
                    kcs_fileio_kind kind, kcs_error *err)
{
    const kcs_srcloc none = {0};
    if (S_ISDIR(st->st_mode)) {
        if (kind == KCS_FILEIO_FILE)
            return kcs_error_set(err, KCS_EIO, none, "cannot write '%s': it is a directory", path);
        out->exists = out->is_dir = 1;
    } else if (!S_ISREG(st->st_mode)) {
        if (kind == KCS_FILEIO_DIR)
            return kcs_error_set(err, KCS_EIO, none, "cannot write '%s': it is not a directory",
                                 path);
        out->how = KCS_FILEIO_IN_PLACE;
        return KCS_OK;
    } else {
        if (kind == KCS_FILEIO_DIR)
            return kcs_error_set(err, KCS_EIO, none, "cannot write '%s': it is not a directory",
                                 path);
        out->exists = 1;
    }
    /* A regular file or directory that really lives in /dev or /proc (/dev/shm/x, or
     * reached by a relative link) is never renamed over. */
    char *real = realpath(out->target, NULL);
    int special = real && in_dev_or_proc(real);
    free(real);
    if (special) {
        if (kind == KCS_FILEIO_DIR)
            return kcs_error_set(err, KCS_EIO, none,
                                 "refusing to write '%s': it is in /dev or /proc", path);
        out->how = KCS_FILEIO_IN_PLACE;
        out->exists = 0;
    }
    return KCS_OK;
}

/* The end of the link chain did not exist: fine for the path itself (a new file), a
 * refusal for a dangling link. */
static int new_output(kcs_fileio_target *out, const char *path, int hops, kcs_error *err)
{
    const kcs_srcloc none = {0};
    if (hops > 0)
        return kcs_error_set(err, KCS_EIO, none,
                             "refusing to write '%s': it is a symbolic link to '%s', which does "
                             "not exist",
                             path, out->target);
    char *dir = dir_of(out->target);
    if (!dir)
        return kcs_error_set(err, KCS_ENOMEM, none, "out of memory");
    /* A missing directory fails now, before a long run, not at the rename. */
    char *real = realpath(dir, NULL);
    int e = errno;
    free(dir);
    if (!real)
        return kcs_error_set(err, KCS_EIO, none, "cannot write '%s': %s", path, strerror(e));
    int special = in_dev_or_proc(real);
    free(real);
    if (special)
        return kcs_error_set(err, KCS_EIO, none,
                             "refusing to write '%s': kcsteer creates no file in /dev or /proc",
                             path);
    return KCS_OK;
}

int kcs_fileio_resolve(kcs_fileio_target *out, const char *path, kcs_fileio_kind kind,
                       kcs_error *err)
{
    const kcs_srcloc none = {0};
    if (!out || !path)
        return kcs_error_set(err, KCS_EINVAL, none, "invalid argument: '%s'", out ? "path" : "out");
    *out = (kcs_fileio_target){KCS_FILEIO_REPLACE, NULL, -1, 0, 0};
    if (!*path)
        return kcs_error_set(err, KCS_EIO, none, "cannot write '': %s", strerror(ENOENT));
    out->target = strdup(path);
    if (!out->target)
        return kcs_error_set(err, KCS_ENOMEM, none, "out of memory");
    for (int hops = 0; hops <= MAX_LINK_HOPS; hops++) {
        int fd = fd_alias(out->target);
        if (fd >= 0) {
            if (kind == KCS_FILEIO_DIR)
                return kcs_error_set(err, KCS_EIO, none,
                                     "cannot write '%s': it is not a directory", path);
            free(out->target);
            out->target = NULL;
            return set_fd(out, fd, path, err);
        }
        if (in_dev_or_proc(out->target)) {
            /* Never renamed over: opened as it is, following any further link. */
            if (kind == KCS_FILEIO_DIR)
                return kcs_error_set(err, KCS_EIO, none,
                                     "refusing to write '%s': it is in /dev or /proc", path);
            struct stat dev;
            if (stat(out->target, &dev) != 0 && errno == ENOENT)
                return kcs_error_set(err, KCS_EIO, none,
                                     "refusing to write '%s': kcsteer creates no file in /dev or "
                                     "/proc",
                                     path);
            out->how = KCS_FILEIO_IN_PLACE;
            return KCS_OK;
        }
        struct stat st;
        if (lstat(out->target, &st) != 0) {
            if (errno == ENOENT)
                return new_output(out, path, hops, err);
            return kcs_error_set(err, KCS_EIO, none, "cannot write '%s': %s", path, strerror(errno));
        }
        if (!S_ISLNK(st.st_mode))
            return classify(out, &st, path, kind, err);
        size_t size = st.st_size > 0 ? (size_t)st.st_size : PATH_MAX;
        char *link = read_link(out->target, size);
        char *next = link ? follow(out->target, link) : NULL;
        free(link);
        if (!next)
            return kcs_error_set(err, KCS_EIO, none, "cannot write '%s': cannot read the link: %s",
                                 path, strerror(errno));
        free(out->target);
        out->target = next;
    }
    return kcs_error_set(err, KCS_EIO, none, "cannot write '%s': %s", path, strerror(ELOOP));
}

/* 1 when the directory @p dir (dev, ino) is @p file or one of its ancestors. */
static int contains(const struct stat *dir, const char *file)
{
    char *p = realpath(file, NULL);
    if (!p)
        return 0;
    int found = 0;
    for (;;) {
        char *slash = strrchr(p, '/');
        if (!slash)
            break;
        if (slash == p)
            slash[1] = '\0';
        else
            *slash = '\0';
        struct stat st;
        if (stat(p, &st) == 0 && st.st_dev == dir->st_dev && st.st_ino == dir->st_ino) {
            found = 1;
            break;
        }
        if (slash == p)
            break;
    }
    free(p);
    return found;
}

int kcs_fileio_check_inputs(const kcs_fileio_target *t, const char *path,
                            const kcs_fileio_input *inputs, size_t n, kcs_error *err)
{
    struct stat out;
    int have = t->how == KCS_FILEIO_FD ? fstat(t->fd, &out) == 0
                                       : t->target && stat(t->target, &out) == 0;
    if (!have)
        return KCS_OK;
    for (size_t i = 0; i < n; i++) {
        struct stat in;
        if (!inputs[i].path || stat(inputs[i].path, &in) != 0)
            continue;
        if (in.st_dev == out.st_dev && in.st_ino == out.st_ino)
            return kcs_error_set(err, KCS_EIO, (kcs_srcloc){0},
                                 "refusing to write '%s': it is the %s '%s'", path,
                                 inputs[i].role, inputs[i].path);
        if (S_ISDIR(out.st_mode) && contains(&out, inputs[i].path))
            return kcs_error_set(err, KCS_EIO, (kcs_srcloc){0},
                                 "refusing to write '%s': it contains the %s '%s'", path,
                                 inputs[i].role, inputs[i].path);
    }
    return KCS_OK;
}

char *kcs_fileio_temp_template(const char *target)
{
    const char *slash = strrchr(target, '/');
    size_t dir_len = slash ? (size_t)(slash - target) + 1 : 0;
    size_t base_len = strlen(target) - dir_len;
    const size_t room = NAME_MAX - (sizeof TEMP_SUFFIX - 1);
    if (base_len > room)
        base_len = room;
    char *out = malloc(dir_len + base_len + sizeof TEMP_SUFFIX);
    if (!out)
        return NULL;
    memcpy(out, target, dir_len + base_len);
    memcpy(out + dir_len + base_len, TEMP_SUFFIX, sizeof TEMP_SUFFIX);
    return out;
}

int kcs_fileio_open_input(FILE **out, const char *path, kcs_error *err)
{
    *out = NULL;
    const kcs_srcloc at = {path, 0, 0};
    int alias = fd_alias(path) >= 0;
    /* O_NONBLOCK: opening a FIFO that has no writer would otherwise wait forever. */
    int fd = open(path, O_RDONLY | O_CLOEXEC | O_NOCTTY | (alias ? 0 : O_NONBLOCK));
    if (fd < 0)
        return kcs_error_set(err, KCS_EIO, at, "cannot open: %s", strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0) {
        int e = errno;
        close(fd);
        return kcs_error_set(err, KCS_EIO, at, "cannot open: %s", strerror(e));
    }
    if (!alias && !S_ISREG(st.st_mode)) {
        close(fd);
        const char *what = S_ISDIR(st.st_mode)    ? "a directory"
                           : S_ISFIFO(st.st_mode) ? "a FIFO"
                           : S_ISCHR(st.st_mode)  ? "a character device"
                           : S_ISBLK(st.st_mode)  ? "a block device"
                           : S_ISSOCK(st.st_mode) ? "a socket"
                                                  : "a special file";
        return kcs_error_set(err, KCS_EIO, at, "cannot open: not a regular file (%s)", what);
    }
    if (!alias) {
        int fl = fcntl(fd, F_GETFL);
        if (fl >= 0)
            (void)fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
    }
    *out = fdopen(fd, "rb");
    if (!*out) {
        int e = errno;
        close(fd);
        return kcs_error_set(err, KCS_EIO, at, "cannot open: %s", strerror(e));
    }
    return KCS_OK;
}

/* 0666 less the umask. The umask can be read only by setting it, which is process-wide
 * and races with other threads, so it comes from /proc; without /proc the file keeps
 * mkstemp's private 0600. */
static mode_t new_file_mode(void)
{
    mode_t mode = 0600;
    FILE *f = fopen("/proc/self/status", "r");
    if (!f)
        return mode;
    char line[256];
    while (fgets(line, sizeof line, f)) {
        unsigned mask;
        if (sscanf(line, "Umask: %o", &mask) == 1) {
            mode = (mode_t)(0666u & ~mask);
            break;
        }
    }
    fclose(f);
    return mode;
}

#ifdef __linux__
/* A temporary file's stream. The fsync before the rename stays (the rename must not
 * expose a half-written file after a crash), but it is made cheap: every SYNC_STEP bytes
 * written, a helper thread (started at the first step, so a small output has none)
 * fdatasync()s the file while the command goes on computing and writing. Starting the
 * writeback alone (sync_file_range) is not enough where the disk is virtual: the flush to
 * stable storage is the dear part (a 200 MB explore output: a final fsync of 0.08-0.12 s
 * either way, 6 ms after periodic syncs). A failed background sync fails the commit (the
 * kernel reports a writeback error to a descriptor once). */
#define SYNC_STEP ((off_t)32 << 20)

typedef struct writeback {
    int fd;
    off_t pos, asked; /* bytes written; a sync was asked for at asked */
    int started, want, quit, error;
    pthread_t thread;
    pthread_mutex_t mu;
    pthread_cond_t cv;
} writeback;

static void *wb_syncer(void *arg)
{
    writeback *w = arg;
    pthread_mutex_lock(&w->mu);
    for (;;) {
        while (!w->want && !w->quit)
            pthread_cond_wait(&w->cv, &w->mu);
        if (!w->want)
            break;
        w->want = 0;
        pthread_mutex_unlock(&w->mu);
        const int e = fdatasync(w->fd) == 0 ? 0 : errno;
        pthread_mutex_lock(&w->mu);
        if (e && !w->error)
            w->error = e;
    }
    pthread_mutex_unlock(&w->mu);
    return NULL;
}

/* Ask the helper for a sync (starting it, with every signal blocked, the first time). */
static void wb_ask(writeback *w)
{
    if (!w->started) {
        sigset_t all, old;
        sigfillset(&all);
        pthread_sigmask(SIG_SETMASK, &all, &old);
        w->started = pthread_create(&w->thread, NULL, wb_syncer, w) == 0;
        pthread_sigmask(SIG_SETMASK, &old, NULL);
        if (!w->started)
            return; /* no helper: the final fsync does it all */
    }
    pthread_mutex_lock(&w->mu);
    w->want = 1;
    pthread_cond_signal(&w->cv);
    pthread_mutex_unlock(&w->mu);
}

/* Stop the helper (after its sync in progress); the first error of its syncs, or 0. */
static int wb_join(writeback *w)
{
    if (!w->started)
        return 0;
    pthread_mutex_lock(&w->mu);
    w->quit = 1;
    w->want = 0;
    pthread_cond_signal(&w->cv);
    pthread_mutex_unlock(&w->mu);
    pthread_join(w->thread, NULL);
    w->started = 0;
    return w->error;
}

static ssize_t wb_write(void *cookie, const char *buf, size_t n)
{
    writeback *w = cookie;
    size_t done = 0;
    while (done < n) { /* a short count is an error to stdio: write it all */
        ssize_t got = write(w->fd, buf + done, n - done);
        if (got < 0 && errno == EINTR)
            continue;
        if (got <= 0)
            return done ? (ssize_t)done : -1;
        done += (size_t)got;
    }
    w->pos += (off_t)done;
    if (w->pos - w->asked >= SYNC_STEP) {
        wb_ask(w);
        w->asked = w->pos;
    }
    return (ssize_t)done;
}

static int wb_seek(void *cookie, off64_t *off, int whence)
{
    writeback *w = cookie;
    const off_t at = lseek(w->fd, (off_t)*off, whence);
    if (at < 0)
        return -1;
    *off = at;
    w->pos = at;
    if (w->asked > at)
        w->asked = at;
    return 0;
}

static int wb_close(void *cookie)
{
    writeback *w = cookie;
    (void)wb_join(w);
    const int rc = close(w->fd);
    pthread_cond_destroy(&w->cv);
    pthread_mutex_destroy(&w->mu);
    free(w);
    return rc;
}

/* A stream on the temporary file @p fd (synced in the background as it grows); NULL with
 * errno set, @p fd then still open. */
static FILE *open_temp_stream(kcs_fileio_out *o, int fd)
{
    writeback *w = calloc(1, sizeof *w);
    if (!w)
        return NULL;
    w->fd = fd;
    pthread_mutex_init(&w->mu, NULL);
    pthread_cond_init(&w->cv, NULL);
    FILE *f = fopencookie(w, "w", (cookie_io_functions_t){.write = wb_write, .seek = wb_seek, .close = wb_close});
    if (!f) {
        pthread_cond_destroy(&w->cv);
        pthread_mutex_destroy(&w->mu);
        free(w);
        return NULL;
    }
    (void)setvbuf(f, NULL, _IOFBF, (size_t)1 << 16);
    o->sync = w;
    return f;
}

/* The fsync before the rename: after the helper's last sync. 0, or -1 with errno set. */
static int sync_temp(kcs_fileio_out *o)
{
    const int e = wb_join(o->sync);
    if (e) {
        errno = e;
        return -1;
    }
    return fsync(((writeback *)o->sync)->fd);
}
#else
static FILE *open_temp_stream(kcs_fileio_out *o, int fd)
{
    (void)o;
    return fdopen(fd, "w");
}

static int sync_temp(kcs_fileio_out *o)
{
    return fsync(fileno(o->f));
}
#endif

/* Open the descriptor for @p o by its resolution; -1 with errno on failure. */
static int open_fd(kcs_fileio_out *o)
{
    switch (o->t.how) {
    case KCS_FILEIO_FD:
        /* What the process buffered for that descriptor goes first. */
        fflush(o->t.fd == 1 ? stdout : o->t.fd == 2 ? stderr : NULL);
        return fcntl(o->t.fd, F_DUPFD_CLOEXEC, 3);
    case KCS_FILEIO_IN_PLACE:
        return open(o->t.target, O_WRONLY | O_TRUNC | O_CLOEXEC | O_NOCTTY);
    case KCS_FILEIO_REPLACE:
    default: {
        o->tmp = kcs_fileio_temp_template(o->t.target);
        if (!o->tmp) {
            errno = ENOMEM;
            return -1;
        }
        int fd = mkstemp(o->tmp);
        if (fd < 0) {
            int e = errno;
            free(o->tmp);
            o->tmp = NULL;
            errno = e;
            return -1;
        }
        struct stat st;
        mode_t mode = o->t.exists && stat(o->t.target, &st) == 0 ? (st.st_mode & 07777)
                                                                 : new_file_mode();
        if (fchmod(fd, mode) != 0) {
            int e = errno;
            close(fd);
            unlink(o->tmp);
            free(o->tmp);
            o->tmp = NULL;
            errno = e;
            return -1;
        }
        return fd;
    }
    }
}

int kcs_fileio_open(kcs_fileio_out *o, const char *path, const kcs_fileio_input *inputs,
                    size_t n, kcs_error *err)
{
    const kcs_srcloc none = {0};
    if (!o || !path)
        return kcs_error_set(err, KCS_EINVAL, none, "invalid argument: '%s'", o ? "path" : "o");
    *o = (kcs_fileio_out){0};
    o->t.fd = -1;
    int rc = kcs_fileio_resolve(&o->t, path, KCS_FILEIO_FILE, err);
    if (rc == KCS_OK)
        rc = kcs_fileio_check_inputs(&o->t, path, inputs, n, err);
    if (rc == KCS_OK && !(o->path = strdup(path)))
        rc = kcs_error_set(err, KCS_ENOMEM, none, "out of memory");
    if (rc == KCS_OK) {
        int fd = open_fd(o);
        if (fd < 0)
            rc = kcs_error_set(err, KCS_EIO, none, "cannot write '%s': %s", path, strerror(errno));
        else if (!(o->f = o->tmp ? open_temp_stream(o, fd) : fdopen(fd, "w"))) {
            rc = kcs_error_set(err, KCS_EIO, none, "cannot write '%s': %s", path, strerror(errno));
            close(fd);
            if (o->tmp)
                unlink(o->tmp);
        }
    }
    if (rc != KCS_OK) {
        free(o->tmp);
        free(o->path);
        kcs_fileio_target_dispose(&o->t);
        *o = (kcs_fileio_out){0};
        o->t.fd = -1;
    }
    return rc;
}

/* Make the rename durable. It has happened by now, so a failure here (some file systems
 * cannot sync a directory) only weakens crash safety and is not reported. */
static void sync_dir(const char *path)
{
    char *dir = dir_of(path);
    if (!dir)
        return;
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
    free(dir);
}

static void release(kcs_fileio_out *o)
{
    free(o->tmp);
    free(o->path);
    kcs_fileio_target_dispose(&o->t);
    *o = (kcs_fileio_out){0};
    o->t.fd = -1;
}

int kcs_fileio_commit(kcs_fileio_out *o, kcs_error *err)
{
    if (!o || !o->f)
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "invalid argument: 'o'");
    int failed = ferror(o->f) != 0, e = EIO;
    if (fflush(o->f) != 0) {
        failed = 1;
        e = errno;
    }
    /* Only a file that is renamed into place needs to be on disk first. */
    if (!failed && o->tmp && sync_temp(o) != 0) {
        failed = 1;
        e = errno;
    }
    if (fclose(o->f) != 0 && !failed) {
        failed = 1;
        e = errno;
    }
    o->f = NULL;
    if (!failed && o->tmp) {
        if (rename(o->tmp, o->t.target) != 0) {
            failed = 1;
            e = errno;
        } else {
            sync_dir(o->t.target);
            free(o->tmp);
            o->tmp = NULL;
        }
    }
    if (failed && o->tmp)
        unlink(o->tmp);
    int rc = failed ? kcs_error_set(err, KCS_EIO, (kcs_srcloc){0}, "cannot write '%s': %s",
                                    o->path, strerror(e))
                    : KCS_OK;
    release(o);
    return rc;
}

void kcs_fileio_abandon(kcs_fileio_out *o)
{
    if (!o)
        return;
    if (o->f)
        fclose(o->f);
    o->f = NULL;
    if (o->tmp)
        unlink(o->tmp);
    release(o);
}

int kcs_fileio__read_all(char **buf, size_t *len, FILE *f, size_t limit)
{
    size_t cap = limit < ((size_t)1 << 16) ? limit + 1 : (size_t)1 << 16, n = 0;
    char *b = malloc(cap);
    while (b && n < limit) {
        size_t want = cap - n < limit - n ? cap - n : limit - n;
        size_t got = fread(b + n, 1, want, f);
        n += got;
        if (got == 0)
            break;
        if (n == cap && n < limit) {
            char *nb = realloc(b, cap * 2);
            if (!nb) {
                free(b);
                b = NULL;
                break;
            }
            b = nb;
            cap *= 2;
        }
    }
    if (!b)
        return KCS_ENOMEM;
    if (ferror(f)) {
        const int saved = errno;
        free(b);
        errno = saved;
        return KCS_EIO;
    }
    *buf = b;
    *len = n;
    return KCS_OK;
}
