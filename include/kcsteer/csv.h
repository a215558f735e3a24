/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: CSV fields as RFC 4180 writes them, for the command line's tables and the
 * report's data files alike.
 */
#ifndef KCSTEER_CSV_H
#define KCSTEER_CSV_H

#include <stdio.h>

#include "common.h"

/**
 * Write @p s to @p f as one CSV field: as it is, or between double quotes with each '"'
 * doubled when it holds a comma, a double quote or a newline.
 */
KCS_API void kcs_csv_str(FILE *f, const char *s);

#endif /* KCSTEER_CSV_H */
