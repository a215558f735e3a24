/* SPDX-License-Identifier: MIT */
/* kcsteer: error records, GNU-style formatting, diagnostic lists, the GSL bridge. */
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "base.h"

static const kcs_srcloc no_loc;

/* One file name owned by a diag list; findings point into `text`. */
struct kcs__diag_name {
    struct kcs__diag_name *next;
    char text[];
};

void kcs_diag_init(kcs_diag_list *list)
{
    if (list)
        *list = (kcs_diag_list){0};
}

void kcs_diag_clear(kcs_diag_list *list)
{
    if (list) {
        list->count = 0;
        list->dropped = 0;
    }
}

void kcs_diag_dispose(kcs_diag_list *list)
{
    if (!list)
        return;
    free(list->items);
    for (struct kcs__diag_name *n = list->names, *next; n; n = next) {
        next = n->next;
        free(n);
    }
    kcs_diag_init(list);
}

/* The list's copy of @p name (one per distinct name; a list names few files). A name
 * that cannot be copied becomes "<input>" rather than a borrowed pointer. */
static const char *own_name(kcs_diag_list *list, const char *name)
{
    if (!name)
        return NULL;
    for (struct kcs__diag_name *n = list->names; n; n = n->next)
        if (n->text == name || strcmp(n->text, name) == 0)
            return n->text;
    size_t len = strlen(name) + 1;
    struct kcs__diag_name *n = malloc(sizeof *n + len);
    if (!n)
        return "<input>";
    memcpy(n->text, name, len);
    n->next = list->names;
    list->names = n;
    return n->text;
}

/* A slot for one more finding, or NULL (counted as dropped) when full or out of memory. */
static kcs_error *next_slot(kcs_diag_list *list)
{
    if (list->count >= KCS_DIAG_MAX) {
        list->dropped++;
        return NULL;
    }
    if (list->count == list->capacity) {
        size_t cap = list->capacity ? 2 * list->capacity : 8;
        if (cap > KCS_DIAG_MAX)
            cap = KCS_DIAG_MAX;
        kcs_error *items = realloc(list->items, cap * sizeof *items);
        if (!items) {
            list->dropped++;
            return NULL;
        }
        list->items = items;
        list->capacity = cap;
    }
    return &list->items[list->count++];
}

const char *kcs_strerror(int status)
{
    switch (status) {
    case KCS_OK: return "success";
    case KCS_ERROR: return "error";
    case KCS_ENOMEM: return "out of memory";
    case KCS_EIO: return "input/output error";
    case KCS_ESYNTAX: return "YAML syntax error";
    case KCS_ESCHEMA: return "invalid design structure";
    case KCS_ERANGE: return "value out of range";
    case KCS_ENUMERIC: return "numerical failure";
    case KCS_ENOCONVERGE: return "no convergence";
    case KCS_EINFEASIBLE: return "infeasible problem";
    case KCS_EINVAL: return "invalid argument";
    case KCS_EINTR: return "interrupted";
    default: return "unknown status";
    }
}

/* @p err as a fresh record of @p code at @p where; the caller writes the message. */
static void reset(kcs_error *err, int code, kcs_srcloc where)
{
    err->code = code;
    err->where = where;
    err->note[0] = '\0';
    err->note_where = no_loc;
    err->backend_status = 0;
    err->key[0][0] = err->key[1][0] = '\0';
}

int kcs_error_set(kcs_error *err, int code, kcs_srcloc where, const char *fmt, ...)
{
    if (err) {
        reset(err, code, where);
        KCS_FORMAT_ARGS(err->message, sizeof err->message, fmt);
    }
    return code;
}

void kcs_error_note(kcs_error *err, kcs_srcloc where, const char *fmt, ...)
{
    if (err) {
        KCS_FORMAT_ARGS(err->note, sizeof err->note, fmt);
        err->note_where = where;
    }
}

void kcs_error_key(kcs_error *err, const char *axle, const char *key0, const char *key1)
{
    if (!err)
        return;
    const char *keys[2] = {key0, key1};
    for (int i = 0; i < 2; i++) {
        if (!keys[i] || !keys[i][0])
            err->key[i][0] = '\0';
        else if (axle && strncmp(keys[i], "vehicle.", 8) && strncmp(keys[i], "steering.", 9) &&
                 strncmp(keys[i], "roll.", 5))
            snprintf(err->key[i], sizeof err->key[i], "%s.%s", axle, keys[i]);
        else
            snprintf(err->key[i], sizeof err->key[i], "%s", keys[i]);
    }
}

int kcs_diag_push(kcs_diag_list *list, const kcs_error *e)
{
    kcs_error *slot = list ? next_slot(list) : NULL;
    if (slot) {
        *slot = *e;
        slot->where.file = own_name(list, e->where.file);
        slot->note_where.file = own_name(list, e->note_where.file);
    }
    return e->code;
}

int kcs_diag_add(kcs_diag_list *list, int code, kcs_srcloc where, const char *fmt, ...)
{
    kcs_error *slot = list ? next_slot(list) : NULL;
    if (!slot)
        return code;
    where.file = own_name(list, where.file);
    reset(slot, code, where);
    KCS_FORMAT_ARGS(slot->message, sizeof slot->message, fmt);
    return code;
}

void kcs_diag_note(kcs_diag_list *list, kcs_srcloc where, const char *fmt, ...)
{
    if (!list || !list->count)
        return;
    kcs_error *last = &list->items[list->count - 1];
    KCS_FORMAT_ARGS(last->note, sizeof last->note, fmt);
    where.file = own_name(list, where.file);
    last->note_where = where;
}

void kcs_diag_merge(kcs_diag_list *dst, const kcs_diag_list *src)
{
    if (!dst)
        return;
    for (size_t i = 0; i < src->count; i++)
        kcs_diag_push(dst, &src->items[i]);
    dst->dropped += src->dropped;
}

/* Order a load's findings by position in the file (stable: equal positions keep the
 * order they were found in), so they read top to bottom like a compiler's. */
void kcs_diag_sort(kcs_diag_list *diags, size_t from)
{
    for (size_t i = from + 1; i < diags->count; i++) {
        kcs_error e = diags->items[i];
        size_t j = i;
        while (j > from && (diags->items[j - 1].where.line > e.where.line ||
                            (diags->items[j - 1].where.line == e.where.line &&
                             diags->items[j - 1].where.column > e.where.column))) {
            diags->items[j] = diags->items[j - 1];
            j--;
        }
        diags->items[j] = e;
    }
}

int kcs_diag_status(const kcs_diag_list *list)
{
    if (!list)
        return KCS_OK;
    return list->count ? list->items[0].code : (list->dropped ? KCS_ERROR : KCS_OK);
}

static int format_loc(char *buf, size_t size, kcs_srcloc w)
{
    if (w.file && w.line)
        return snprintf(buf, size, "%s:%zu:%zu: ", w.file, w.line, w.column);
    if (w.file)
        return snprintf(buf, size, "%s: ", w.file);
    if (size)
        buf[0] = '\0';
    return 0;
}

static int format_as(const kcs_error *err, const char *severity, char *buf, size_t size)
{
    char loc[512], nloc[512];
    format_loc(loc, sizeof loc, err->where);
    if (err->note[0]) {
        format_loc(nloc, sizeof nloc, err->note_where);
        return snprintf(buf, size, "%s%s: %s\n%snote: %s", loc, severity, err->message, nloc,
                        err->note);
    }
    return snprintf(buf, size, "%s%s: %s", loc, severity, err->message);
}

int kcs_error_format(const kcs_error *err, char *buf, size_t size)
{
    return format_as(err, "error", buf, size);
}

int kcs_warning_format(const kcs_error *err, char *buf, size_t size)
{
    return format_as(err, "warning", buf, size);
}

void kcs_gsl_handler_install(void)
{
    gsl_set_error_handler_off();
}

static const volatile sig_atomic_t *stop_flag;

void kcs_stop_flag_set(const volatile sig_atomic_t *flag)
{
    stop_flag = flag;
}

int kcs_stop_requested(void)
{
    return stop_flag && *stop_flag;
}

int kcs__check_stop(kcs_error *err)
{
    return kcs_stop_requested() ? kcs_error_set(err, KCS_EINTR, no_loc, "interrupted") : KCS_OK;
}

size_t kcs_edit_distance(const char *a, const char *b, int transpose)
{
    enum { MAX = 127 };
    size_t la = strlen(a), lb = strlen(b);
    if (la > MAX || lb > MAX)
        return SIZE_MAX;
    /* Three rows of the distance matrix: i - 2 (for a transposition), i - 1 and i. */
    size_t rows[3][MAX + 1];
    size_t *two = rows[0], *up = rows[1], *cur = rows[2];
    for (size_t j = 0; j <= lb; j++)
        up[j] = j;
    for (size_t i = 1; i <= la; i++) {
        cur[0] = i;
        for (size_t j = 1; j <= lb; j++) {
            size_t best = up[j - 1] + (a[i - 1] != b[j - 1]);
            if (up[j] + 1 < best)
                best = up[j] + 1;
            if (cur[j - 1] + 1 < best)
                best = cur[j - 1] + 1;
            if (transpose && i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
                two[j - 2] + 1 < best)
                best = two[j - 2] + 1;
            cur[j] = best;
        }
        size_t *t = two;
        two = up;
        up = cur;
        cur = t;
    }
    return up[lb];
}

size_t kcs_edit_limit(size_t len)
{
    return len <= 4 ? 1 : (len <= 8 ? 2 : 3);
}
