/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: shortest round-trip formatting of doubles — the fewest significant decimal
 * digits that strtod() reads back to the same double (the nearest such decimal when there
 * are several), as explore writes its rows.
 */
#ifndef KCSTEER_NUMFMT_H
#define KCSTEER_NUMFMT_H

#include <stddef.h>

#include "common.h"

/** Room kcs_format_double() needs, the terminating NUL included. */
#define KCS_FORMAT_DOUBLE_MAX 32

/**
 * Write @p v into @p buf (at least KCS_FORMAT_DOUBLE_MAX bytes) as the shortest decimal
 * that strtod() reads back to @p v: fixed notation for decimal exponents -5 to 15
 * ("0.04", "-1250", "0.0001"), else d.ddde+XX ("1e-07", "2.5e+300"). Negative zero is
 * "-0". NaN and infinities are not numbers: @p buf gets "" and the return is 0.
 *
 * @return the length written (without the NUL)
 */
KCS_API size_t kcs_format_double(char *buf, double v);

#endif /* KCSTEER_NUMFMT_H */
