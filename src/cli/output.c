/* SPDX-License-Identifier: MIT */
/*
 * kcsteer command line: writers. A file output goes to a temporary file in the
 * target's directory and is renamed into place only when complete, so a failed run
 * never leaves a half-written file.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

int out_open(out_stream *o, const char *path)
{
    o->f = stdout;
    o->path = NULL;
    o->tmp = NULL;
    if (!path || strcmp(path, "-") == 0)
        return 0;
    /* A device or FIFO (/dev/null, a pipe) is written in place: renaming a temporary file
     * over it would replace the device itself. */
    struct stat st;
    if (stat(path, &st) == 0 && (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode))) {
        o->f = fopen(path, "w");
        if (!o->f) {
            fprintf(stderr, "kcsteer: cannot write '%s': %s\n", path, strerror(errno));
            o->f = stdout;
            return -1;
        }
        o->path = strdup(path);
        o->tmp = NULL;
        return 0;
    }
    size_t n = strlen(path) + 16;
    o->path = strdup(path);
    o->tmp = malloc(n);
    if (!o->path || !o->tmp) {
        fprintf(stderr, "kcsteer: out of memory\n");
        goto fail;
    }
    snprintf(o->tmp, n, "%s.tmp.XXXXXX", path);
    int fd = mkstemp(o->tmp);
    if (fd < 0) {
        fprintf(stderr, "kcsteer: cannot write '%s': %s\n", path, strerror(errno));
        goto fail;
    }
    /* mkstemp creates the file 0600; a report is an ordinary file, so 0666 less the umask
     * (the CLI is single-threaded here, so reading the umask by setting it is safe). */
    const mode_t mask = umask(0);
    umask(mask);
    if (fchmod(fd, 0666 & ~mask) != 0) {
        fprintf(stderr, "kcsteer: cannot write '%s': %s\n", path, strerror(errno));
        close(fd);
        unlink(o->tmp);
        goto fail;
    }
    o->f = fdopen(fd, "w");
    if (!o->f) {
        fprintf(stderr, "kcsteer: cannot write '%s': %s\n", path, strerror(errno));
        close(fd);
        unlink(o->tmp);
        goto fail;
    }
    return 0;
fail:
    free(o->tmp);
    free(o->path);
    o->tmp = o->path = NULL;
    o->f = stdout;
    return -1;
}

int out_close(out_stream *o, int ok)
{
    int status = EXIT_OK;
    if (o->f == stdout) {
        if (fflush(stdout) != 0 || ferror(stdout)) {
            fprintf(stderr, "kcsteer: cannot write standard output: %s\n", strerror(errno));
            status = EXIT_IO;
        }
        return status;
    }
    if (!o->tmp) {
        /* Written in place (a device or FIFO): just close it. */
        int bad = ferror(o->f) != 0 || fclose(o->f) != 0;
        o->f = NULL;
        if (bad)
            fprintf(stderr, "kcsteer: cannot write '%s': %s\n", o->path, strerror(errno));
        free(o->path);
        return bad ? EXIT_IO : EXIT_OK;
    }
    /* Interrupted while writing: the file is not put in place. */
    if (cli_stop_requested) {
        ok = 0;
        status = cli_interrupted();
    }
    int failed = ferror(o->f) != 0;
    if (fflush(o->f) != 0 || fsync(fileno(o->f)) != 0)
        failed = 1;
    int err = errno;
    if (fclose(o->f) != 0)
        failed = 1;
    o->f = NULL;
    if (ok && !failed && rename(o->tmp, o->path) != 0) {
        err = errno;
        failed = 1;
    }
    if (!ok || failed) {
        unlink(o->tmp);
        if (failed) {
            fprintf(stderr, "kcsteer: cannot write '%s': %s\n", o->path, strerror(err));
            status = EXIT_IO;
        }
    }
    free(o->tmp);
    free(o->path);
    return status;
}

void json_init(json *j, FILE *f)
{
    j->f = f;
    j->depth = 0;
    j->first[0] = 1;
    j->after_key = 0;
}

static void json_sep(json *j)
{
    if (j->after_key) {
        j->after_key = 0;
        return;
    }
    if (!j->first[j->depth])
        fputc(',', j->f);
    j->first[j->depth] = 0;
    if (j->depth) {
        fputc('\n', j->f);
        for (int i = 0; i < j->depth; i++)
            fputs("  ", j->f);
    }
}

static void json_open(json *j, char c)
{
    json_sep(j);
    fputc(c, j->f);
    if (j->depth < 31)
        j->depth++;
    j->first[j->depth] = 1;
}

static void json_close(json *j, char c)
{
    int empty = j->first[j->depth];
    j->depth--;
    if (!empty) {
        fputc('\n', j->f);
        for (int i = 0; i < j->depth; i++)
            fputs("  ", j->f);
    }
    fputc(c, j->f);
}

void json_begin_object(json *j) { json_open(j, '{'); }
void json_end_object(json *j) { json_close(j, '}'); }
void json_begin_array(json *j) { json_open(j, '['); }
void json_end_array(json *j) { json_close(j, ']'); }

static void json_raw_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\')
            fprintf(f, "\\%c", *p);
        else if (*p < 0x20)
            fprintf(f, "\\u%04x", *p);
        else
            fputc(*p, f);
    }
    fputc('"', f);
}

void json_key(json *j, const char *key)
{
    json_sep(j);
    json_raw_str(j->f, key);
    fputs(": ", j->f);
    j->after_key = 1;
}

void json_num(json *j, double v)
{
    json_sep(j);
    if (isfinite(v))
        fprintf(j->f, "%.12g", v == 0.0 ? 0.0 : v);
    else
        fputs("null", j->f);
}

void json_int(json *j, long v)
{
    json_sep(j);
    fprintf(j->f, "%ld", v);
}

void json_str(json *j, const char *s)
{
    json_sep(j);
    json_raw_str(j->f, s);
}

void json_bool(json *j, int v)
{
    json_sep(j);
    fputs(v ? "true" : "false", j->f);
}

void json_null(json *j)
{
    json_sep(j);
    fputs("null", j->f);
}

void json_kv_num(json *j, const char *key, double v)
{
    json_key(j, key);
    json_num(j, v);
}

void json_kv_str(json *j, const char *key, const char *s)
{
    json_key(j, key);
    json_str(j, s);
}

void json_finish(json *j)
{
    fputc('\n', j->f);
}

void csv_str(FILE *f, const char *s)
{
    if (strpbrk(s, ",\"\n")) {
        fputc('"', f);
        for (; *s; s++) {
            if (*s == '"')
                fputc('"', f);
            fputc(*s, f);
        }
        fputc('"', f);
    } else {
        fputs(s, f);
    }
}

void csv_num(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.12g", v == 0.0 ? 0.0 : v);
}

void cli_write_diag_json(FILE *f, const char *file, int valid, const kcs_diag_list *diags)
{
    json j;
    json_init(&j, f);
    json_begin_object(&j);
    json_kv_str(&j, "file", file);
    json_key(&j, "valid");
    json_bool(&j, valid);
    json_key(&j, "diagnostics");
    json_begin_array(&j);
    for (size_t i = 0; i < diags->count; i++) {
        const kcs_error *e = &diags->items[i];
        json_begin_object(&j);
        json_kv_str(&j, "file", e->where.file ? e->where.file : file);
        json_key(&j, "line");
        json_int(&j, (long)e->where.line);
        json_key(&j, "column");
        json_int(&j, (long)e->where.column);
        json_kv_str(&j, "kind", kcs_strerror(e->code));
        json_kv_str(&j, "message", e->message);
        json_end_object(&j);
    }
    json_end_array(&j);
    json_end_object(&j);
    json_finish(&j);
}

int out_write(const char *path, out_writer w, const void *ctx)
{
    out_stream o;
    if (out_open(&o, path))
        return EXIT_IO;
    w(o.f, ctx);
    return out_close(&o, 1);
}

void json_kv_num_array(json *j, const char *key, const double *v, size_t n)
{
    json_key(j, key);
    json_begin_array(j);
    for (size_t i = 0; i < n; i++)
        json_num(j, v[i]);
    json_end_array(j);
}

void json_kv_str_array(json *j, const char *key, const char *const *s, size_t n)
{
    json_key(j, key);
    json_begin_array(j);
    for (size_t i = 0; i < n; i++)
        json_str(j, s[i]);
    json_end_array(j);
}
