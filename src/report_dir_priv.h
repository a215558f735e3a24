/* SPDX-License-Identifier: MIT */
/*
 * kcsteer internal: a report directory built under a temporary name beside its
 * destination and renamed into place, so no reader ever sees half a report.
 */
#ifndef KCS_REPORT_DIR_PRIV_H
#define KCS_REPORT_DIR_PRIV_H

#include <kcsteer/error.h>

/** The marker file that makes a directory a kcsteer report (and so replaceable). */
#define KCS_REPORT_MARKER ".kcsteer-report"

typedef struct kcs_report_dir {
    char path[8448];   ///< the temporary directory being written (with plots/ and data/)
    char final[4096];  ///< the destination
} kcs_report_dir;

/**
 * Create the temporary directory for the report at @p dir.
 * @return KCS_OK; KCS_EIO (no parent directory, not writable, or @p dir exists and is not
 *         a kcsteer report)
 */
int kcs_report_dir_begin(kcs_report_dir *t, const char *dir, kcs_error *err);

/**
 * With @p status KCS_OK, move the report into place (swapping out an old one, which is
 * then removed); otherwise remove the temporary directory. @return @p status, or KCS_EIO.
 */
int kcs_report_dir_end(kcs_report_dir *t, int status, kcs_error *err);

#endif /* KCS_REPORT_DIR_PRIV_H */
