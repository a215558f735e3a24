/* SPDX-License-Identifier: MIT */
/* kcsteer internal: helpers shared by the K&C data files. */
#ifndef KCS_KCDATA_PRIV_H
#define KCS_KCDATA_PRIV_H

#include <stddef.h>

/** Levenshtein distance of two short names ((size_t)-1 when one is 79 bytes or longer). */
size_t kcs_kcdata__distance(const char *a, const char *b);

#endif
