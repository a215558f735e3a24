/* SPDX-License-Identifier: MIT */
/*
 * kcsteer internal: a report directory built under a temporary name beside its
 * destination and renamed into place, so no reader ever sees half a report.
 */
#ifndef KCS_REPORT_DIR_PRIV_H
#define KCS_REPORT_DIR_PRIV_H

#include <stddef.h>

#include <kcsteer/error.h>

/** The manifest that makes a directory a kcsteer report (docs/report.md). */
#define KCS_REPORT_MARKER ".kcsteer-report"

/** A file the report is made from, and how a refusal names it ("input design", "spec"). */
typedef struct kcs_report_input {
    const char *path;
    const char *role;
} kcs_report_input;

typedef struct kcs_report_dir {
    char path[8448];   ///< the temporary directory being written (with plots/ and data/)
    char final[4096];  ///< the destination, symbolic links resolved when it exists
    char shown[4096];  ///< the destination as the caller named it, for messages
} kcs_report_dir;

/**
 * Create the temporary directory `.NAME.tmp.PID.XXXXXX` for the report at @p dir, after
 * removing what killed runs left there (the temporaries of processes that are gone).
 * @p dir may be a symbolic link to a report, which is then replaced where it points.
 * @p inputs (@p n_inputs of them, NULL paths skipped) are the files the report is made
 * from: none may lie inside @p dir.
 * @return KCS_OK; KCS_EIO (no parent directory, not writable, a dangling link, an input
 *         inside @p dir, or @p dir exists and holds anything its manifest does not list)
 */
int kcs_report_dir_begin(kcs_report_dir *t, const char *dir, const kcs_report_input *inputs,
                         size_t n_inputs, kcs_error *err);

/**
 * With @p status KCS_OK, write the manifest and move the report into place (swapping out
 * an old one, whose listed entries are then removed); otherwise remove the temporary
 * directory. @return @p status, or KCS_EIO.
 */
int kcs_report_dir_end(kcs_report_dir *t, int status, kcs_error *err);

#endif /* KCS_REPORT_DIR_PRIV_H */
