/* SPDX-License-Identifier: MIT */
/* kcsteer internal: helpers shared by the K&C data files. */
#ifndef KCS_KCDATA_PRIV_H
#define KCS_KCDATA_PRIV_H

#include <math.h>
#include <stddef.h>

#include <kcsteer/kcdata.h>

#define KC_NAN ((double)NAN)
#define MAX_TESTS 16
#define MAX_COLS 128

typedef struct column {
    char name[64];     ///< as in the header, "front_toe_left_deg"
    char channel[64];  ///< without the unit, "front_toe_left"
    const char *unit;  ///< the suffix symbol
    double scale;
    size_t col;        ///< 1-based character column of the header cell
    double *v;         ///< per row, SI; KC_NAN = empty cell
} column;

struct kcs_kcdata {
    const char *name;  ///< borrowed
    char *buf;         ///< the file, for locating cells
    size_t len;
    size_t header_line;
    size_t ncols;
    column cols[MAX_COLS];
    long test_col;     ///< index among the cells of the `test` column, -1 = none
    size_t ntests;
    char test_label[MAX_TESTS][32];
    kcs_kc_test test_kind[MAX_TESTS];
    size_t nrows, cap;
    size_t *row_line;  ///< 1-based line of each row
    size_t *row_off;   ///< byte offset of each row's first character
    unsigned char *row_test;
};


/** Levenshtein distance of two short names ((size_t)-1 when one is 79 bytes or longer). */
size_t kcs_kcdata__distance(const char *a, const char *b);

#endif
