/* SPDX-License-Identifier: MIT */
/* The JSON writer (kcsteer/json.h): escaping in one place for every JSON kcsteer writes. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <kcsteer/json.h>

/* The escaped form of byte @p c into @p out (at least 7 bytes); returns its length. */
static size_t escape(char *out, unsigned char c)
{
    if (c == '"' || c == '\\') {
        out[0] = '\\';
        out[1] = (char)c;
        return 2;
    }
    if (c < 0x20)
        return (size_t)snprintf(out, 7, "\\u%04x", c);
    out[0] = (char)c;
    return 1;
}

size_t kcs_json_quote(char *buf, size_t size, const char *s)
{
    size_t n = 0;
    char e[8];
    if (size)
        buf[0] = '\0';
#define PUT(ch)                                                                             \
    do {                                                                                    \
        if (n + 1 < size) {                                                                 \
            buf[n] = (ch);                                                                  \
            buf[n + 1] = '\0';                                                              \
        }                                                                                   \
        n++;                                                                                \
    } while (0)
    PUT('"');
    for (const unsigned char *p = (const unsigned char *)(s ? s : ""); *p; p++) {
        size_t k = escape(e, *p);
        for (size_t i = 0; i < k; i++)
            PUT(e[i]);
    }
    PUT('"');
#undef PUT
    return n;
}

size_t kcs_json_number(char *buf, size_t size, double v, int digits)
{
    if (!isfinite(v))
        return (size_t)snprintf(buf, size, "null");
    return (size_t)snprintf(buf, size, "%.*g", digits, v == 0.0 ? 0.0 : v);
}

static void put_str(FILE *f, const char *s)
{
    char e[8];
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)(s ? s : ""); *p; p++)
        fwrite(e, 1, escape(e, *p), f);
    fputc('"', f);
}

void kcs_json_init(kcs_json *j, FILE *f, unsigned flags, int digits)
{
    memset(j, 0, sizeof *j);
    j->f = f;
    j->flags = flags;
    j->digits = digits < 1 ? 1 : digits > 17 ? 17 : digits;
    j->first[0] = 1;
}

static void indent(kcs_json *j, int depth)
{
    fputc('\n', j->f);
    for (int i = 0; i < depth; i++)
        fputs("  ", j->f);
}

/* Before a value or key: the separator from the previous element and the line break. */
static void sep(kcs_json *j)
{
    if (j->after_key) {
        j->after_key = 0;
        return;
    }
    int first = j->first[j->depth];
    j->first[j->depth] = 0;
    if (!first)
        fputc(',', j->f);
    if (j->rows[j->depth])
        indent(j, 1);
    else if (j->flags & KCS_JSON_COMPACT) {
        if (!first)
            fputc(' ', j->f);
    } else if (j->depth)
        indent(j, j->depth);
}

static void open_container(kcs_json *j, char c, int rows)
{
    sep(j);
    fputc(c, j->f);
    if (j->depth < KCS_JSON_MAX_DEPTH - 1)
        j->depth++;
    j->first[j->depth] = 1;
    j->rows[j->depth] = (unsigned char)rows;
}

static void close_container(kcs_json *j, char c)
{
    int empty = j->first[j->depth], rows = j->rows[j->depth];
    if (j->depth)
        j->depth--;
    if (rows)
        fputc('\n', j->f);
    else if (!empty && !(j->flags & KCS_JSON_COMPACT))
        indent(j, j->depth);
    fputc(c, j->f);
}

void kcs_json_begin_object(kcs_json *j) { open_container(j, '{', 0); }
void kcs_json_end_object(kcs_json *j) { close_container(j, '}'); }
void kcs_json_begin_array(kcs_json *j) { open_container(j, '[', 0); }
void kcs_json_begin_array_rows(kcs_json *j) { open_container(j, '[', 1); }
void kcs_json_end_array(kcs_json *j) { close_container(j, ']'); }

void kcs_json_key(kcs_json *j, const char *key)
{
    sep(j);
    put_str(j->f, key);
    fputs(": ", j->f);
    j->after_key = 1;
}

void kcs_json_num(kcs_json *j, double v)
{
    char buf[40];
    sep(j);
    kcs_json_number(buf, sizeof buf, v, j->digits);
    fputs(buf, j->f);
}

void kcs_json_int(kcs_json *j, long v)
{
    sep(j);
    fprintf(j->f, "%ld", v);
}

void kcs_json_str(kcs_json *j, const char *s)
{
    sep(j);
    put_str(j->f, s);
}

void kcs_json_bool(kcs_json *j, int v)
{
    sep(j);
    fputs(v ? "true" : "false", j->f);
}

void kcs_json_null(kcs_json *j)
{
    sep(j);
    fputs("null", j->f);
}

void kcs_json_kv_num(kcs_json *j, const char *key, double v)
{
    kcs_json_key(j, key);
    kcs_json_num(j, v);
}

void kcs_json_kv_str(kcs_json *j, const char *key, const char *s)
{
    kcs_json_key(j, key);
    kcs_json_str(j, s);
}

void kcs_json_kv_num_array(kcs_json *j, const char *key, const double *v, size_t n)
{
    kcs_json_key(j, key);
    kcs_json_begin_array(j);
    for (size_t i = 0; i < n; i++)
        kcs_json_num(j, v[i]);
    kcs_json_end_array(j);
}

void kcs_json_kv_str_array(kcs_json *j, const char *key, const char *const *s, size_t n)
{
    kcs_json_key(j, key);
    kcs_json_begin_array(j);
    for (size_t i = 0; i < n; i++)
        kcs_json_str(j, s[i]);
    kcs_json_end_array(j);
}

void kcs_json_finish(kcs_json *j)
{
    fputc('\n', j->f);
}
