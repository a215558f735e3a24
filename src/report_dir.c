/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: atomic report directories. A directory cannot be renamed over a non-empty
 * one, so an existing report is swapped with the new one in a single renameat2
 * (RENAME_EXCHANGE, Linux 3.15) and the old tree removed afterwards.
 */
#define _GNU_SOURCE /* renameat2, nftw */
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "error_priv.h"
#include "report_dir_priv.h"

#define NOLOC ((kcs_srcloc){0})

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st, (void)flag, (void)ftw;
    return remove(path) == 0 ? 0 : -1;
}

static void remove_tree(const char *path)
{
    nftw(path, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

static int is_report(const char *dir)
{
    char marker[8448 + 32];
    snprintf(marker, sizeof marker, "%s/%s", dir, KCS_REPORT_MARKER);
    return access(marker, F_OK) == 0;
}

int kcs_report_dir_begin(kcs_report_dir *t, const char *dir, kcs_error *err)
{
    size_t len = strlen(dir);
    while (len > 1 && dir[len - 1] == '/')
        len--;
    if (len == 0 || len >= sizeof t->final - 32)
        return kcs_error_set(err, KCS_EIO, NOLOC, "invalid report directory '%s'", dir);
    memcpy(t->final, dir, len);
    t->final[len] = '\0';
    struct stat st;
    if (stat(t->final, &st) == 0 && (!S_ISDIR(st.st_mode) || !is_report(t->final)))
        return kcs_error_set(err, KCS_EIO, NOLOC,
                             "'%s' exists and is not a kcsteer report (no %s); not replacing it",
                             t->final, KCS_REPORT_MARKER);
    const char *slash = strrchr(t->final, '/');
    int plen = slash ? (int)(slash - t->final) : 0;
    const char *base = slash ? slash + 1 : t->final;
    snprintf(t->path, sizeof t->path, "%.*s%s.%s.tmpXXXXXX", plen, t->final, slash ? "/" : "", base);
    if (!mkdtemp(t->path))
        return kcs_error_set(err, KCS_EIO, NOLOC, "cannot create the report '%s': %s", t->final,
                             strerror(errno));
    /* mkdtemp makes it 0700; a report is an ordinary directory: 0777 less the umask. */
    const mode_t mask = umask(0);
    umask(mask);
    chmod(t->path, 0777 & ~mask);
    char sub[8448 + 32];
    static const char *const subdirs[] = {"plots", "data"};
    for (size_t i = 0; i < 2; i++) {
        snprintf(sub, sizeof sub, "%s/%s", t->path, subdirs[i]);
        if (mkdir(sub, 0777) != 0)
            goto fail;
    }
    snprintf(sub, sizeof sub, "%s/%s", t->path, KCS_REPORT_MARKER);
    FILE *f = fopen(sub, "w");
    if (!f)
        goto fail;
    fputs("This directory is a kcsteer report; kcsteer report may replace it.\n", f);
    if (fclose(f) != 0)
        goto fail;
    return KCS_OK;
fail:;
    int e = errno;
    remove_tree(t->path);
    return kcs_error_set(err, KCS_EIO, NOLOC, "cannot write the report '%s': %s", t->final,
                         strerror(e));
}

int kcs_report_dir_end(kcs_report_dir *t, int status, kcs_error *err)
{
    if (status != KCS_OK) {
        remove_tree(t->path);
        return status;
    }
    if (renameat2(AT_FDCWD, t->path, AT_FDCWD, t->final, RENAME_NOREPLACE) == 0)
        return KCS_OK;
    if (errno == EEXIST) {
        if (!is_report(t->final)) {
            remove_tree(t->path);
            return kcs_error_set(err, KCS_EIO, NOLOC,
                                 "'%s' exists and is not a kcsteer report; not replacing it",
                                 t->final);
        }
        if (renameat2(AT_FDCWD, t->path, AT_FDCWD, t->final, RENAME_EXCHANGE) == 0) {
            remove_tree(t->path); /* now the old report */
            return KCS_OK;
        }
    }
    int e = errno;
    remove_tree(t->path);
    return kcs_error_set(err, KCS_EIO, NOLOC, "cannot move the report into '%s': %s", t->final,
                         strerror(e));
}
