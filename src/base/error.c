/* SPDX-License-Identifier: MIT */
/* kcsteer: error records, GNU-style formatting, diagnostic lists, the GSL bridge. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "base.h"

static const kcs_srcloc no_loc;

void kcs_diag_init(kcs_diag_list *list)
{
    if (list) {
        list->count = 0;
        list->dropped = 0;
    }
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

static void vset(kcs_error *err, int code, kcs_srcloc where, const char *fmt, va_list ap)
    KCS_PRINTF(4, 0);

static void vset(kcs_error *err, int code, kcs_srcloc where, const char *fmt, va_list ap)
{
    err->code = code;
    err->where = where;
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    err->note[0] = '\0';
    err->note_where = no_loc;
    err->backend_status = 0;
    err->key[0][0] = err->key[1][0] = '\0';
}

int kcs_error_set(kcs_error *err, int code, kcs_srcloc where, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vset(err, code, where, fmt, ap);
        va_end(ap);
    }
    return code;
}

void kcs_error_note(kcs_error *err, kcs_srcloc where, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->note, sizeof err->note, fmt, ap);
        va_end(ap);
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
    if (list) {
        if (list->count < KCS_DIAG_MAX)
            list->items[list->count++] = *e;
        else
            list->dropped++;
    }
    return e->code;
}

int kcs_diag_add(kcs_diag_list *list, int code, kcs_srcloc where, const char *fmt, ...)
{
    if (!list)
        return code;
    if (list->count >= KCS_DIAG_MAX) {
        list->dropped++;
        return code;
    }
    va_list ap;
    va_start(ap, fmt);
    vset(&list->items[list->count++], code, where, fmt, ap);
    va_end(ap);
    return code;
}

void kcs_diag_merge(kcs_diag_list *dst, const kcs_diag_list *src)
{
    if (!dst)
        return;
    for (size_t i = 0; i < src->count; i++)
        kcs_diag_push(dst, &src->items[i]);
    dst->dropped += src->dropped;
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
