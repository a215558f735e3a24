/* SPDX-License-Identifier: MIT */
/*
 * kcsteer command line: writers. A file output goes through kcs_fileio_open(): a
 * temporary file beside the (link's) target, renamed into place only when complete, so a
 * failed run never leaves a half-written file; devices and /dev/stdout are written in
 * place; an output that is one of the command's inputs is refused.
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

const char *cli_command = "kcsteer";

/* Every input the command reads, for the "an output is never an input" check. */
static kcs_fileio_input *inputs;
static size_t n_inputs, cap_inputs;

void cli_note_input(const char *path, const char *role)
{
    if (!path)
        return;
    if (n_inputs == cap_inputs) {
        size_t cap = cap_inputs ? 2 * cap_inputs : 8;
        kcs_fileio_input *grown = realloc(inputs, cap * sizeof *grown);
        if (!grown)
            return; /* out of memory: out_open() then fails too */
        inputs = grown;
        cap_inputs = cap;
    }
    char *copy = strdup(path);
    if (copy)
        inputs[n_inputs++] = (kcs_fileio_input){copy, role};
}

void cli_note_spec(const kcs_spec *spec, const char *path)
{
    cli_note_input(path, "spec");
    if (spec)
        cli_note_input(spec->design_path, "spec's base design");
}

static void print_refusal(const kcs_error *e)
{
    fprintf(stderr, "%s: %s\n", cli_command, e->message);
}

int cli_check_output(const char *path)
{
    return cli_check_output_kind(path, KCS_FILEIO_FILE);
}

int cli_check_output_kind(const char *path, kcs_fileio_kind kind)
{
    if (!path || strcmp(path, "-") == 0)
        return EXIT_OK;
    kcs_fileio_target t;
    kcs_error e;
    int rc = kcs_fileio_resolve(&t, path, kind, &e);
    if (rc == KCS_OK)
        rc = kcs_fileio_check_inputs(&t, path, inputs, n_inputs, &e);
    kcs_fileio_target_dispose(&t);
    if (rc != KCS_OK) {
        print_refusal(&e);
        return EXIT_IO;
    }
    return EXIT_OK;
}

/* The file a REPLACE output @p t ends as: realpath of its directory + its last name. */
static char *final_name(const kcs_fileio_target *t)
{
    const char *slash = strrchr(t->target, '/');
    char *dir = slash ? strndup(t->target, slash == t->target ? 1 : (size_t)(slash - t->target))
                      : strdup(".");
    char *real = dir ? realpath(dir, NULL) : NULL;
    free(dir);
    if (!real)
        return NULL;
    const char *base = slash ? slash + 1 : t->target;
    size_t n = strlen(real) + strlen(base) + 2;
    char *out = malloc(n);
    if (out)
        snprintf(out, n, "%s/%s", real, base);
    free(real);
    return out;
}

int cli_same_output(const char *a, const char *b)
{
    if (!a || !b || strcmp(a, "-") == 0 || strcmp(b, "-") == 0)
        return 0;
    kcs_fileio_target ta, tb;
    int same = 0;
    if (kcs_fileio_resolve(&ta, a, KCS_FILEIO_FILE, NULL) == KCS_OK &&
        kcs_fileio_resolve(&tb, b, KCS_FILEIO_FILE, NULL) == KCS_OK &&
        ta.how == KCS_FILEIO_REPLACE && tb.how == KCS_FILEIO_REPLACE) {
        char *fa = final_name(&ta), *fb = final_name(&tb);
        same = fa && fb && strcmp(fa, fb) == 0;
        free(fa);
        free(fb);
    }
    kcs_fileio_target_dispose(&ta);
    kcs_fileio_target_dispose(&tb);
    return same;
}

int out_open(out_stream *o, const char *path)
{
    o->f = stdout;
    o->to_stdout = 1;
    if (!path || strcmp(path, "-") == 0)
        return 0;
    kcs_error e;
    if (kcs_fileio_open(&o->fo, path, inputs, n_inputs, &e) != KCS_OK) {
        print_refusal(&e);
        return -1;
    }
    o->f = o->fo.f;
    o->to_stdout = 0;
    return 0;
}

int out_close(out_stream *o, int ok)
{
    if (o->to_stdout) {
        if (fflush(stdout) != 0 || ferror(stdout)) {
            fprintf(stderr, "%s: cannot write standard output: %s\n", cli_command,
                    strerror(errno));
            return EXIT_IO;
        }
        return EXIT_OK;
    }
    /* Interrupted while writing: the file is not put in place. */
    if (cli_stop_requested) {
        kcs_fileio_abandon(&o->fo);
        o->f = NULL;
        return cli_interrupted();
    }
    o->f = NULL;
    if (!ok) {
        kcs_fileio_abandon(&o->fo);
        return EXIT_OK;
    }
    kcs_error e;
    if (kcs_fileio_commit(&o->fo, &e) != KCS_OK) {
        print_refusal(&e);
        return EXIT_IO;
    }
    return EXIT_OK;
}

void csv_str(FILE *f, const char *s)
{
    kcs_csv_str(f, s);
}

void csv_num(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.12g", v == 0.0 ? 0.0 : v);
}

void csv_nums(FILE *f, const double *v, size_t n)
{
    for (size_t k = 0; k < n; k++) {
        if (k)
            fputc(',', f);
        csv_num(f, v[k]);
    }
}

void cli_quantities_json(json *j, const cli_quantity *q, size_t n)
{
    for (size_t k = 0; k < n; k++)
        json_kv_num(j, q[k].key, q[k].v);
}

void cli_quantities_csv(FILE *f, const cli_quantity *q, size_t n)
{
    for (size_t k = 0; k < n; k++) {
        fprintf(f, "%s,", q[k].key);
        csv_num(f, q[k].v);
        fprintf(f, ",%s\n", q[k].unit);
    }
}

static void diag_array(json *j, const char *key, const char *file, const kcs_diag_list *diags)
{
    json_kv_begin_array(j, key);
    for (size_t i = 0; diags && i < diags->count; i++) {
        const kcs_error *e = &diags->items[i];
        json_begin_object(j);
        json_kv_str(j, "file", e->where.file ? e->where.file : file);
        json_key(j, "line");
        json_int(j, (long)e->where.line);
        json_key(j, "column");
        json_int(j, (long)e->where.column);
        json_kv_str(j, "kind", kcs_strerror(e->code));
        json_kv_str(j, "message", e->message);
        json_end_object(j);
    }
    json_end_array(j);
}

void cli_write_diag_json(FILE *f, const char *file, int valid, const kcs_diag_list *diags,
                         const kcs_diag_list *warnings)
{
    json j;
    json_open(&j, f);
    json_kv_str(&j, "file", file);
    json_kv_bool(&j, "valid", valid);
    diag_array(&j, "diagnostics", file, diags);
    diag_array(&j, "warnings", file, warnings);
    json_close(&j, "}");
}

void text_begin_design(FILE *f, const char *title, const kcs_design *d)
{
    fprintf(f, "%s: %s (%s)\n", title, kcs_design_name(d), kcs_design_path(d));
}

void json_begin_design(json *j, FILE *f, const kcs_design *d)
{
    json_open(j, f);
    json_kv_str(j, "design", kcs_design_name(d));
    json_kv_str(j, "file", kcs_design_path(d));
}

out_writer out_writer_for(out_format format, out_writer as_json, out_writer as_csv, out_writer as_text)
{
    return format == FMT_JSON ? as_json : format == FMT_CSV ? as_csv : as_text;
}

int out_write(const char *path, out_writer w, const void *ctx)
{
    out_stream o;
    if (out_open(&o, path))
        return EXIT_IO;
    w(o.f, ctx);
    return out_close(&o, 1);
}
