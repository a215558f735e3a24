/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: atomic report directories. A directory cannot be renamed over a non-empty
 * one, so an existing report is swapped with the new one in a single renameat2
 * (RENAME_EXCHANGE, Linux 3.15) and the old tree removed afterwards.
 *
 * kcsteer deletes only what it wrote: each report carries a manifest (.kcsteer-report)
 * listing its files and directories, a directory is replaced only when everything in it
 * is listed, and the old tree is removed entry by listed entry, so a file that appears
 * there meanwhile survives. Reports of kcsteer 0.1.0 (a one-line marker, no list) and the
 * temporaries of killed runs are recognised by their shape instead: the files a report
 * is made of and nothing else.
 */
#define _GNU_SOURCE /* renameat2 */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <kcsteer/common.h>

#include "../base/base.h"
#include "report_dir_priv.h"

#define MANIFEST_HEAD "kcsteer report manifest 1"
/* What kcsteer 0.1.0 wrote into the marker. */
#define LEGACY_MARKER "This directory is a kcsteer report; kcsteer report may replace it."
#define MAX_DEPTH 8
#define MANIFEST_MAX (1 << 20)

/* What a tree may hold to be kcsteer's: a manifest's list, or a report's shape. */
typedef enum { OWN_LIST, OWN_LEGACY, OWN_TEMP } own_kind;

typedef struct owner {
    own_kind kind;
    char **entries;  ///< OWN_LIST: "d REL" and "f REL", sorted
    size_t n;
    char *md;        ///< OWN_LEGACY: report.md, which links every chart and data file
} owner;

static void owner_free(owner *o)
{
    for (size_t i = 0; i < o->n; i++)
        free(o->entries[i]);
    free(o->entries);
    free(o->md);
    *o = (owner){0};
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static char *slurp(const char *path, size_t max, int *eno)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        *eno = errno;
        return NULL;
    }
    char *s = malloc(max + 1);
    size_t n = s ? fread(s, 1, max + 1, f) : 0;
    int bad = !s || ferror(f) || n > max;
    fclose(f);
    if (bad) {
        free(s);
        *eno = n > max ? EFBIG : EIO;
        return NULL;
    }
    s[n] = '\0';
    return s;
}

/* A report's own name: a chart or data id as report.c makes them. */
static int id_ok(const char *s, size_t n)
{
    if (n == 0)
        return 0;
    for (size_t i = 0; i < n; i++)
        if (!(s[i] >= 'a' && s[i] <= 'z') && !(s[i] >= 'A' && s[i] <= 'Z') &&
            !(s[i] >= '0' && s[i] <= '9') && s[i] != '-' && s[i] != '_')
            return 0;
    return 1;
}

/* The shape of a report: index.html, report.md, plots/ID.svg, data/ID.csv, data/ID.json;
 * with @p md, only the charts and data files it links. */
static int report_shaped(const char *rel, int is_dir, const char *md)
{
    if (is_dir)
        return strcmp(rel, "plots") == 0 || strcmp(rel, "data") == 0;
    if (strcmp(rel, "index.html") == 0 || strcmp(rel, "report.md") == 0)
        return 1;
    const char *ext = strrchr(rel, '.');
    const char *id = strchr(rel, '/');
    if (!ext || !id || ext < id || !id_ok(id + 1, (size_t)(ext - id - 1)))
        return 0;
    int ok = (strncmp(rel, "plots/", 6) == 0 && strcmp(ext, ".svg") == 0) ||
             (strncmp(rel, "data/", 5) == 0 &&
              (strcmp(ext, ".csv") == 0 || strcmp(ext, ".json") == 0));
    if (!ok || !md)
        return ok;
    char link[4300];
    snprintf(link, sizeof link, "(%s)", rel);
    return strstr(md, link) != NULL;
}

static int owns(const owner *o, const char *rel, int is_dir)
{
    if (o->kind != OWN_LIST)
        return report_shaped(rel, is_dir, o->kind == OWN_TEMP ? NULL : o->md ? o->md : "");
    char key[4300];
    snprintf(key, sizeof key, "%c %s", is_dir ? 'd' : 'f', rel);
    const char *k = key;
    return bsearch(&k, o->entries, o->n, sizeof *o->entries, cmp_str) != NULL;
}

static int add_entry(owner *o, char kind, const char *rel, size_t len)
{
    char **e = realloc(o->entries, (o->n + 1) * sizeof *e);
    if (!e)
        return -1;
    o->entries = e;
    if (!(e[o->n] = malloc(len + 3)))
        return -1;
    snprintf(e[o->n++], len + 3, "%c %.*s", kind, (int)len, rel);
    return 0;
}

/* Parse the manifest text @p s. @return 0, or the 1-based number of the first bad line. */
static size_t parse_manifest(owner *o, const char *s)
{
    size_t line = 0, significant = 0;
    for (const char *p = s; *p;) {
        const char *eol = strchr(p, '\n');
        size_t len = eol ? (size_t)(eol - p) : strlen(p);
        line++;
        if (len > 0 && p[0] != '#') {
            significant++;
            if (significant == 1) {
                if (len != strlen(MANIFEST_HEAD) || strncmp(p, MANIFEST_HEAD, len) != 0)
                    return line;
            } else if (significant == 2) {
                if (len < 9 || strncmp(p, "kcsteer ", 8) != 0)
                    return line; /* the version that wrote it */
            } else if (len > 4 && strncmp(p, "dir ", 4) == 0) {
                if (add_entry(o, 'd', p + 4, len - 4))
                    return line;
            } else if (len > 5 && strncmp(p, "file ", 5) == 0) {
                if (add_entry(o, 'f', p + 5, len - 5))
                    return line;
            } else {
                return line;
            }
        }
        p += len + (eol != NULL);
    }
    if (significant < 2)
        return line + 1;
    qsort(o->entries, o->n, sizeof *o->entries, cmp_str);
    return 0;
}

/* Read what @p dir may hold. @return KCS_OK; KCS_EIO with the message set (no manifest,
 * or one that cannot be read). */
static int owner_load(owner *o, const char *dir, const char *shown, kcs_error *err)
{
    *o = (owner){0};
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, KCS_REPORT_MARKER);
    int eno = 0;
    char *s = slurp(path, MANIFEST_MAX, &eno);
    if (!s && eno == ENOENT)
        return kcs_error_set(err, KCS_EIO, NOLOC,
                             "'%s' exists and is not a kcsteer report (no %s); not replacing it",
                             shown, KCS_REPORT_MARKER);
    if (!s)
        return kcs_error_set(err, KCS_EIO, NOLOC, "cannot read %s/%s: %s; not replacing it",
                             shown, KCS_REPORT_MARKER, strerror(eno));
    size_t n = strlen(s);
    if (n > 0 && s[n - 1] == '\n')
        s[--n] = '\0';
    if (n == 0 || strcmp(s, LEGACY_MARKER) == 0) {
        free(s);
        o->kind = OWN_LEGACY;
        snprintf(path, sizeof path, "%s/report.md", dir);
        o->md = slurp(path, 64u << 20, &eno);
        return KCS_OK; /* without report.md, no chart or data file is recognised */
    }
    o->kind = OWN_LIST;
    size_t bad = parse_manifest(o, s);
    free(s);
    if (bad) {
        owner_free(o);
        return kcs_error_set(err, KCS_EIO, NOLOC,
                             "'%s' has a damaged manifest (%s line %zu); not replacing it",
                             shown, KCS_REPORT_MARKER, bad);
    }
    return KCS_OK;
}

static void join(char *buf, size_t size, const char *a, const char *b)
{
    snprintf(buf, size, "%s%s%s", a, a[0] && b[0] ? "/" : "", b);
}


/* Sizes of an entry's path under the report directory and of its full path. */
#define SUB_MAX 4200
#define FULL_MAX 8448

/* Entry @p name of @p root/@p rel as @p sub (relative to @p root) and @p full; 0 for ".",
 * "..", and the marker file at the top, which no walk of the directory visits. */
static int entry_paths(char sub[SUB_MAX], char full[FULL_MAX], const char *root, const char *rel,
                       const char *name)
{
    if (strcmp(name, ".") == 0 || strcmp(name, "..") == 0 ||
        (!rel[0] && strcmp(name, KCS_REPORT_MARKER) == 0))
        return 0;
    join(sub, SUB_MAX, rel, name);
    join(full, FULL_MAX, root, sub);
    return 1;
}
/*
 * Walk @p root/@p rel in name order. Checking (@p rm 0): stop at the first entry @p o does
 * not own, name it in @p first and return 1. Removing (@p rm 1): remove what @p o owns,
 * depth first, and return how many entries were kept. The top-level manifest is left to
 * the caller; symbolic links and other special files are never owned.
 */
static int walk(const char *root, const char *rel, int depth, const owner *o, int rm,
                char *first, size_t size)
{
    char path[8448];
    join(path, sizeof path, root, rel);
    struct dirent **ents;
    int n = scandir(path, &ents, NULL, alphasort);
    if (n < 0) {
        snprintf(first, size, "%s", rel[0] ? rel : ".");
        return 1;
    }
    int kept = 0;
    for (int i = 0; i < n; i++) {
        char sub[SUB_MAX], full[FULL_MAX];
        if ((kept && !rm) || !entry_paths(sub, full, root, rel, ents[i]->d_name))
            continue;
        struct stat st;
        if (lstat(full, &st) != 0)
            st.st_mode = 0;
        int is_dir = S_ISDIR(st.st_mode);
        int ok = (is_dir || S_ISREG(st.st_mode)) && depth < MAX_DEPTH && owns(o, sub, is_dir);
        if (ok && is_dir) {
            int k = walk(root, sub, depth + 1, o, rm, first, size);
            ok = rm ? (k == 0 && rmdir(full) == 0) : !k;
            if (!rm && k) {
                kept = 1;
                continue; /* the foreign entry inside is already named */
            }
        } else if (ok && rm) {
            ok = unlink(full) == 0;
        }
        if (!ok) {
            if (!rm && !kept)
                snprintf(first, size, "%s", sub);
            kept++;
        }
    }
    for (int i = 0; i < n; i++)
        free(ents[i]);
    free(ents);
    return kept;
}

/* Remove the tree @p dir as far as @p o owns it: all of it, or all but what others wrote. */
static void remove_owned(const char *dir, const owner *o)
{
    char first[8];
    if (walk(dir, "", 0, o, 1, first, sizeof first) == 0) {
        char marker[8448 + 32];
        snprintf(marker, sizeof marker, "%s/%s", dir, KCS_REPORT_MARKER);
        unlink(marker);
        rmdir(dir);
    }
}

static void remove_temp(const char *dir)
{
    const owner o = {.kind = OWN_TEMP};
    remove_owned(dir, &o);
}

/* Refuse unless the existing directory t->final holds only what its manifest lists. */
static int check_replaceable(const kcs_report_dir *t, kcs_error *err)
{
    struct stat st;
    if (stat(t->final, &st) != 0 || !S_ISDIR(st.st_mode))
        return kcs_error_set(err, KCS_EIO, NOLOC,
                             "'%s' exists and is not a kcsteer report (not a directory); not "
                             "replacing it", t->shown);
    owner o;
    int rc = owner_load(&o, t->final, t->shown, err);
    if (rc)
        return rc;
    char first[4200] = "";
    if (walk(t->final, "", 0, &o, 0, first, sizeof first) == 0)
        rc = KCS_OK;
    else if (strcmp(first, ".") == 0)
        rc = kcs_error_set(err, KCS_EIO, NOLOC, "cannot read '%s'; not replacing it", t->shown);
    else
        rc = kcs_error_set(err, KCS_EIO, NOLOC,
                           "'%s' holds '%s/%s', which kcsteer did not write; not replacing it",
                           t->shown, t->shown, first);
    owner_free(&o);
    return rc;
}

/* Refuse when one of the report's inputs lies inside the existing directory t->final
 * (worded as the refusals of the other outputs). */
static int check_inputs(const kcs_report_dir *t, const kcs_report_input *inputs, size_t n,
                        kcs_error *err)
{
    size_t len = strlen(t->final);
    for (size_t i = 0; i < n; i++) {
        char real[PATH_MAX];
        if (!inputs[i].path || !realpath(inputs[i].path, real))
            continue;
        if (strncmp(real, t->final, len) == 0 && (real[len] == '/' || strcmp(t->final, "/") == 0))
            return kcs_error_set(err, KCS_EIO, NOLOC,
                                 "refusing to write '%s': it contains the %s '%s'", t->shown,
                                 inputs[i].role, inputs[i].path);
    }
    return KCS_OK;
}

/* Where t->final's temporaries live, and their name up to the pid: ".BASE.tmp.". */
static void temp_prefix(const kcs_report_dir *t, char *parent, size_t psize, char *prefix,
                        size_t size)
{
    const char *slash = strrchr(t->final, '/');
    const char *base = slash ? slash + 1 : t->final;
    if (!slash)
        snprintf(parent, psize, ".");
    else if (slash == t->final)
        snprintf(parent, psize, "/");
    else
        snprintf(parent, psize, "%.*s", (int)(slash - t->final), t->final);
    /* ".BASE.tmp.PID.XXXXXX" within NAME_MAX: a long BASE is cut, not the pid. */
    const int tail = (int)strlen(".tmp.") + 10 + 1 + 6;
    snprintf(prefix, size, ".%.*s.tmp.", NAME_MAX - 1 - tail, base);
}

/* Remove the temporaries of runs that were killed: a directory of ours whose process is
 * gone (a live one, or one another user's, is left). */
static void remove_stale(const kcs_report_dir *t)
{
    char parent[4096], prefix[300];
    temp_prefix(t, parent, sizeof parent, prefix, sizeof prefix);
    DIR *dir = opendir(parent);
    if (!dir)
        return;
    size_t plen = strlen(prefix);
    const struct dirent *e;
    while ((e = readdir(dir)) != NULL) {
        if (strncmp(e->d_name, prefix, plen) != 0)
            continue;
        char *end;
        errno = 0;
        long pid = strtol(e->d_name + plen, &end, 10);
        if (errno || pid <= 0 || pid > INT_MAX || end == e->d_name + plen || *end != '.' ||
            strlen(end + 1) != 6 || pid == (long)getpid())
            continue;
        if (kill((pid_t)pid, 0) == 0 || errno != ESRCH)
            continue; /* alive, or not ours to ask about */
        char path[8448];
        join(path, sizeof path, parent, e->d_name);
        struct stat st;
        if (lstat(path, &st) == 0 && S_ISDIR(st.st_mode) && st.st_uid == geteuid())
            remove_temp(path);
    }
    closedir(dir);
}

/* t->shown from @p dir; t->final the same with every link resolved when it exists. */
static int resolve(kcs_report_dir *t, const char *dir, kcs_error *err)
{
    size_t len = strlen(dir);
    while (len > 1 && dir[len - 1] == '/')
        len--;
    if (len == 0 || len >= sizeof t->final - 64)
        return kcs_error_set(err, KCS_EIO, NOLOC, "invalid report directory '%s'", dir);
    memcpy(t->shown, dir, len);
    t->shown[len] = '\0';
    struct stat st;
    if (lstat(t->shown, &st) != 0) {
        memcpy(t->final, t->shown, len + 1);
        return KCS_OK; /* a new report: its parent is checked by mkdtemp */
    }
    char real[PATH_MAX];
    if (!realpath(t->shown, real)) {
        if (S_ISLNK(st.st_mode) && (errno == ENOENT || errno == ELOOP)) {
            char to[PATH_MAX];
            ssize_t n = readlink(t->shown, to, sizeof to - 1);
            to[n > 0 ? n : 0] = '\0';
            return kcs_error_set(err, KCS_EIO, NOLOC,
                                 "refusing to write '%s': it is a symbolic link to '%s', which "
                                 "does not exist", t->shown, to);
        }
        return kcs_error_set(err, KCS_EIO, NOLOC, "cannot resolve the report directory '%s': %s",
                             t->shown, strerror(errno));
    }
    snprintf(t->final, sizeof t->final, "%s", real);
    return KCS_OK;
}

int kcs_report_dir_begin(kcs_report_dir *t, const char *dir, const kcs_report_input *inputs,
                         size_t n_inputs, kcs_error *err)
{
    int rc = resolve(t, dir, err);
    struct stat st;
    if (rc == KCS_OK && lstat(t->final, &st) == 0) {
        rc = check_inputs(t, inputs, n_inputs, err);
        if (rc == KCS_OK)
            rc = check_replaceable(t, err);
    }
    if (rc)
        return rc;
    remove_stale(t);
    char parent[4096], prefix[300];
    temp_prefix(t, parent, sizeof parent, prefix, sizeof prefix);
    snprintf(t->path, sizeof t->path, "%s/%s%ld.XXXXXX", parent, prefix, (long)getpid());
    if (!mkdtemp(t->path))
        return kcs_error_set(err, KCS_EIO, NOLOC, "cannot create the report '%s': %s", t->shown,
                             strerror(errno));
    /* mkdtemp makes it 0700; a report is an ordinary directory: 0777 less the umask. */
    const mode_t mask = umask(0);
    umask(mask);
    chmod(t->path, 0777 & ~mask);
    char sub[8448 + 32];
    static const char *const subdirs[] = {"plots", "data"};
    for (size_t i = 0; i < 2; i++) {
        snprintf(sub, sizeof sub, "%s/%s", t->path, subdirs[i]);
        if (mkdir(sub, 0777) != 0) {
            int e = errno;
            remove_temp(t->path);
            return kcs_error_set(err, KCS_EIO, NOLOC, "cannot write the report '%s': %s",
                                 t->shown, strerror(e));
        }
    }
    return KCS_OK;
}

/* Every entry under @p root/@p rel as manifest lines, in name order. */
static int list_tree(FILE *f, const char *root, const char *rel, int depth)
{
    char path[8448];
    join(path, sizeof path, root, rel);
    struct dirent **ents;
    int n = scandir(path, &ents, NULL, alphasort);
    if (n < 0)
        return -1;
    int rc = 0;
    for (int i = 0; i < n; i++) {
        char sub[SUB_MAX], full[FULL_MAX];
        if (rc || !entry_paths(sub, full, root, rel, ents[i]->d_name))
            continue;
        struct stat st;
        if (lstat(full, &st) != 0 || strchr(sub, '\n')) {
            rc = -1;
        } else if (S_ISDIR(st.st_mode)) {
            fprintf(f, "dir %s\n", sub);
            rc = depth < MAX_DEPTH ? list_tree(f, root, sub, depth + 1) : -1;
        } else {
            fprintf(f, "file %s\n", sub);
        }
    }
    for (int i = 0; i < n; i++)
        free(ents[i]);
    free(ents);
    return rc;
}

static int write_manifest(const char *dir)
{
    char path[8448 + 32];
    snprintf(path, sizeof path, "%s/%s", dir, KCS_REPORT_MARKER);
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fprintf(f, "# A kcsteer report. kcsteer report replaces this directory only while it holds\n"
               "# nothing but the entries listed here, and removes only those.\n"
               "%s\nkcsteer %s\n", MANIFEST_HEAD, KCS_VERSION_STRING);
    int rc = list_tree(f, dir, "", 0);
    return (fclose(f) != 0 || rc) ? -1 : 0;
}

int kcs_report_dir_end(kcs_report_dir *t, int status, kcs_error *err)
{
    if (status != KCS_OK) {
        remove_temp(t->path);
        return status;
    }
    if (write_manifest(t->path) != 0) {
        int e = errno;
        remove_temp(t->path);
        return kcs_error_set(err, KCS_EIO, NOLOC, "cannot write the report '%s': %s", t->shown,
                             strerror(e));
    }
    if (renameat2(AT_FDCWD, t->path, AT_FDCWD, t->final, RENAME_NOREPLACE) == 0)
        return KCS_OK;
    if (errno == EEXIST) {
        /* Checked again: the run may have been long, and the directory is not ours. */
        int rc = check_replaceable(t, err);
        if (rc) {
            remove_temp(t->path);
            return rc;
        }
        if (renameat2(AT_FDCWD, t->path, AT_FDCWD, t->final, RENAME_EXCHANGE) == 0) {
            owner o; /* t->path is now the old report */
            if (owner_load(&o, t->path, t->shown, NULL) == KCS_OK)
                remove_owned(t->path, &o);
            owner_free(&o);
            return KCS_OK;
        }
    }
    int e = errno;
    remove_temp(t->path);
    return kcs_error_set(err, KCS_EIO, NOLOC, "cannot move the report into '%s': %s", t->shown,
                         strerror(e));
}
