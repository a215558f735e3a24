/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: how every writer of the library and the command line opens its inputs and
 * outputs, so that no output ever destroys an input, a symbolic link or a device.
 *
 * The output policy (README "Output files"):
 *  - An output path that is a symbolic link is written through the link: the link chain
 *    is followed to its final target, the temporary file is made beside that target and
 *    renamed onto it, so the link stays a link. A dangling link is refused.
 *  - /dev/stdout, /dev/stderr, /dev/fd/N and /proc/self/fd/N (named directly or reached
 *    through links) are written to that open descriptor; character devices, FIFOs and
 *    sockets are opened and written in place; nothing in /dev or /proc is ever renamed
 *    over or created.
 *  - Any other file is written atomically: a temporary file beside the target (its name
 *    within NAME_MAX), synced, renamed onto the target. A new file gets 0666 less the
 *    umask, a replaced one keeps its permissions.
 *  - An output that is the same file (st_dev and st_ino) as an input of the command, or a
 *    directory output that contains an input, is refused before anything is written.
 *
 * Inputs are read only from regular files, or from a descriptor that is already open
 * (/dev/stdin, /dev/fd/N, /proc/self/fd/N: a pipe from the shell): a named FIFO, a device
 * or a directory is refused without blocking.
 */
#ifndef KCSTEER_FILEIO_H
#define KCSTEER_FILEIO_H

#include <stddef.h>
#include <stdio.h>

#include "common.h"
#include "error.h"

/** An input a command reads, for the same-file check. */
typedef struct kcs_fileio_input {
    const char *path; ///< as the user gave it (also used in messages)
    const char *role; ///< how messages name it: "input design", "spec", "spec's base design"
} kcs_fileio_input;

/** What an output path is to be written as. */
typedef enum kcs_fileio_kind {
    KCS_FILEIO_FILE = 0, ///< a file: a directory is refused
    KCS_FILEIO_DIR = 1,  ///< a directory (a report): devices, FIFOs and /dev, /proc are refused
} kcs_fileio_kind;

/** How a resolved output is written. */
typedef enum kcs_fileio_how {
    KCS_FILEIO_REPLACE = 0, ///< temporary beside `target`, then renamed onto `target`
    KCS_FILEIO_IN_PLACE,    ///< open `target` for writing and write it in place (no create)
    KCS_FILEIO_FD,          ///< write to the open descriptor `fd` (/dev/stdout, ...)
} kcs_fileio_how;

/** A resolved output path (kcs_fileio_resolve()). */
typedef struct kcs_fileio_target {
    kcs_fileio_how how;
    char *target; ///< the final target after every link (REPLACE, IN_PLACE); owned, or NULL
    int fd;       ///< KCS_FILEIO_FD: the descriptor; else -1
    int exists;   ///< REPLACE: 1 when `target` exists (a regular file, or for DIR a directory)
    int is_dir;   ///< REPLACE: 1 when `target` exists and is a directory
} kcs_fileio_target;

/**
 * Resolve the output path @p path by the policy above. Nothing is created or changed.
 *
 * @param[out] out   the resolution; release with kcs_fileio_target_dispose() (also safe
 *                   after a failure)
 * @param[in]  path  the path as given (not "-": standard output is the caller's)
 * @param[in]  kind  KCS_FILEIO_FILE or KCS_FILEIO_DIR
 * @param[out] err   the failure, optional; the message names @p path
 * @return KCS_OK; KCS_EIO (a dangling link, a link loop, a directory for a file, a device
 *         or FIFO or /dev or /proc path for a directory, a descriptor that is not open for
 *         writing, an unreadable path); KCS_ENOMEM; KCS_EINVAL (@p out or @p path NULL)
 */
KCS_API int kcs_fileio_resolve(kcs_fileio_target *out, const char *path, kcs_fileio_kind kind,
                               kcs_error *err);

/** Free what kcs_fileio_resolve() allocated; NULL-safe, idempotent. */
KCS_API void kcs_fileio_target_dispose(kcs_fileio_target *t);

/**
 * Refuse an output that is one of the inputs: the same file (st_dev and st_ino, so a
 * symlink, a hard link or another spelling of the same path are caught) or, for a
 * directory output, a directory that contains an input. An input that cannot be
 * stat()ed, or an output that does not exist yet, is no clash.
 *
 * The message reads "refusing to write 'PATH': it is the ROLE 'INPUT'" (or "it contains
 * the ROLE 'INPUT'" for a directory).
 *
 * @param[in] t        the resolved output
 * @param[in] path     the output as given, for the message
 * @param[in] inputs   the command's inputs; may be NULL when @p n is 0
 * @param[in] n        number of inputs
 * @param[out] err     the refusal, optional
 * @return KCS_OK, or KCS_EIO when refused
 */
KCS_API int kcs_fileio_check_inputs(const kcs_fileio_target *t, const char *path,
                                    const kcs_fileio_input *inputs, size_t n, kcs_error *err);

/**
 * A template for mkstemp()/mkdtemp() beside @p target: "DIR/NAME.tmp.XXXXXX", where NAME
 * is @p target's last component, shortened (on a byte boundary) so that the last
 * component stays within NAME_MAX.
 *
 * @return a malloc()ed string, or NULL when out of memory
 */
KCS_API char *kcs_fileio_temp_template(const char *target);

/**
 * Open an input file for reading: a regular file, or an already open descriptor named as
 * /dev/stdin, /dev/fd/N or /proc/self/fd/N. Anything else (a named FIFO, a device, a
 * directory, a socket) is refused without blocking.
 *
 * @param[out] out   the stream, opened "rb"; NULL on failure
 * @param[in]  path  the input
 * @param[out] err   the failure, optional; located at @p path (line 0), message
 *                   "cannot open: ..." or "not a regular file (a FIFO)" and the like
 * @return KCS_OK, KCS_EIO
 */
KCS_API int kcs_fileio_open_input(FILE **out, const char *path, kcs_error *err);

/** An output being written (kcs_fileio_open()). */
typedef struct kcs_fileio_out {
    FILE *f;             ///< write the output here
    kcs_fileio_target t; ///< where it goes
    char *tmp;           ///< the temporary file (REPLACE), else NULL
    char *path;          ///< the path as given, for messages; owned
    void *sync;          ///< REPLACE on Linux: the temporary stream's background sync (private)
} kcs_fileio_out;

/**
 * Resolve @p path (kcs_fileio_resolve(), KCS_FILEIO_FILE), refuse it if it is one of
 * @p inputs (kcs_fileio_check_inputs()), and open it for writing by the policy above.
 * On failure nothing has been created.
 *
 * @param[out] o       the open output; finish with kcs_fileio_commit() or
 *                     kcs_fileio_abandon(). On failure o->f is NULL and nothing needs freeing.
 * @param[in]  path    the output path (not "-")
 * @param[in]  inputs  the command's inputs, may be NULL when @p n is 0
 * @param[in]  n       number of inputs
 * @param[out] err     the failure, optional
 * @return KCS_OK, KCS_EIO, KCS_ENOMEM, KCS_EINVAL
 */
KCS_API int kcs_fileio_open(kcs_fileio_out *o, const char *path, const kcs_fileio_input *inputs,
                            size_t n, kcs_error *err);

/**
 * Finish an output: flush and close, and for REPLACE sync and rename the temporary file
 * onto the target (then sync the directory). On failure the temporary file is removed
 * and the target is unchanged. Frees everything; @p o may not be used again.
 *
 * @return KCS_OK, or KCS_EIO ("cannot write 'PATH': strerror")
 */
KCS_API int kcs_fileio_commit(kcs_fileio_out *o, kcs_error *err);

/** Give up an output: close it, remove the temporary file, free everything. NULL-safe. */
KCS_API void kcs_fileio_abandon(kcs_fileio_out *o);

#endif /* KCSTEER_FILEIO_H */
