/* SPDX-License-Identifier: MIT */
/* kcsteer internal: shared wording of unit-mismatch diagnostics. */
#ifndef KCS_UNITS_PRIV_H
#define KCS_UNITS_PRIV_H

#include <stddef.h>

#include <kcsteer/units.h>

/**
 * "expected kg, got m", "expected rad/N such as deg/kN, got m",
 * "expected a dimensionless number, got m": @p example is shown when it is not
 * already the SI spelling of @p want.
 */
void kcs_units__mismatch(char *buf, size_t size, kcs_dim want, const char *example, kcs_dim got);

#endif
