/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the one JSON writer of the library and the command line (RFC 8259).
 *
 * Strings are escaped: '"' and '\\' by a backslash, control characters (U+0000 to
 * U+001F) as \u00XX; every other byte, UTF-8 beyond ASCII included, is passed through
 * unchanged (the input is assumed to be UTF-8, as kcsteer's YAML inputs are). Numbers
 * that are not finite are written as null, -0 as 0, in %.Ng with N significant digits.
 */
#ifndef KCSTEER_JSON_H
#define KCSTEER_JSON_H

#include <stddef.h>
#include <stdio.h>

#include "common.h"

/** Layout flags of kcs_json_init(). */
enum {
    /** Each element on its own line, indented two spaces per level (the CLI's output). */
    KCS_JSON_PRETTY = 0,
    /** One line: ", " between elements and ": " after a key (containers opened with
     *  kcs_json_begin_array_rows() break their elements onto lines). */
    KCS_JSON_COMPACT = 1,
};

#define KCS_JSON_MAX_DEPTH 32

/** A streaming writer on a FILE (caller-allocated; nothing to dispose). */
typedef struct kcs_json {
    FILE *f;
    unsigned flags;
    int digits;                         ///< significant digits of numbers
    int depth;
    int after_key;                      ///< a key was written: no separator before the value
    unsigned char first[KCS_JSON_MAX_DEPTH]; ///< no element yet at this level
    unsigned char rows[KCS_JSON_MAX_DEPTH];  ///< compact: elements on their own lines
} kcs_json;

/** Start writing to @p f with layout @p flags and numbers of @p digits significant digits
 *  (1 to 17). */
KCS_API void kcs_json_init(kcs_json *j, FILE *f, unsigned flags, int digits);
KCS_API void kcs_json_begin_object(kcs_json *j);
KCS_API void kcs_json_end_object(kcs_json *j);
KCS_API void kcs_json_begin_array(kcs_json *j);
/** An array whose elements each start a new line, indented two spaces, even in compact
 *  layout; it closes on a line of its own. */
KCS_API void kcs_json_begin_array_rows(kcs_json *j);
KCS_API void kcs_json_end_array(kcs_json *j);
/** An object member's key; the next call writes its value. */
KCS_API void kcs_json_key(kcs_json *j, const char *key);
KCS_API void kcs_json_num(kcs_json *j, double v);
KCS_API void kcs_json_int(kcs_json *j, long v);
/** A string (NULL is written as ""). */
KCS_API void kcs_json_str(kcs_json *j, const char *s);
KCS_API void kcs_json_bool(kcs_json *j, int v);
KCS_API void kcs_json_null(kcs_json *j);
KCS_API void kcs_json_kv_num(kcs_json *j, const char *key, double v);
KCS_API void kcs_json_kv_str(kcs_json *j, const char *key, const char *s);
KCS_API void kcs_json_kv_num_array(kcs_json *j, const char *key, const double *v, size_t n);
KCS_API void kcs_json_kv_str_array(kcs_json *j, const char *key, const char *const *s,
                                   size_t n);
/** End the document with a newline. */
KCS_API void kcs_json_finish(kcs_json *j);

/**
 * Write @p s (NULL: "") as a quoted, escaped JSON string into @p buf of @p size bytes,
 * NUL-terminated and truncated as snprintf() does. Returns the length the whole string
 * needs, without the NUL.
 */
KCS_API size_t kcs_json_quote(char *buf, size_t size, const char *s);
/** A number as kcs_json_num() writes it, into @p buf as snprintf() does; returns the
 *  length needed. */
KCS_API size_t kcs_json_number(char *buf, size_t size, double v, int digits);

#endif
