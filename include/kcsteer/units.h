/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: physical units in input files and on the command line.
 *
 * A unit expression is a product and quotient of unit symbols and numbers:
 * `kN/rad`, `N*m/deg`, `N·m`, `kg*m^2`, `1/(deg*N)`, `deg/100Nm`, `km/h`, `%`.
 * '/' divides by the one group that follows it; a group is symbols and numbers
 * written next to each other (`100Nm`, `100 N*m` is 100 N times m), or a
 * parenthesised expression. Exponents are `^n` (n may be negative) or ² ³.
 * In `deg/g`, `g` is standard gravity (9.80665 m/s^2), never gram.
 *
 * Dimensions are tracked over mass, length, time and plane angle, so `N/rad` and
 * `N` are different dimensions and `deg/deg` or `%` are dimensionless.
 */
#ifndef KCSTEER_UNITS_H
#define KCSTEER_UNITS_H

#include <stddef.h>

#include "common.h"
#include "error.h"

/** Exponents of the base dimensions. */
typedef struct kcs_dim {
    signed char mass;   ///< kg
    signed char length; ///< m
    signed char time;   ///< s
    signed char angle;  ///< rad
} kcs_dim;

/** A parsed unit: value_si = number * scale. */
typedef struct kcs_unit {
    double scale;
    kcs_dim dim;
} kcs_unit;

/**
 * Parse a unit expression.
 *
 * @param[out] out     the unit
 * @param[in]  text    the expression; @p len bytes (need not be NUL-terminated)
 * @param[in]  len     length of @p text
 * @param[out] err_pos on failure, byte offset in @p text of the problem (may be NULL)
 * @param[out] err     on failure: message such as "unknown unit 'kgf'" (no location)
 * @return KCS_OK or KCS_ESCHEMA
 */
KCS_API int kcs_unit_parse(kcs_unit *out, const char *text, size_t len, size_t *err_pos,
                           kcs_error *err);

/** 1 when the two dimensions are equal. */
KCS_API int kcs_dim_equal(kcs_dim a, kcs_dim b);

/**
 * Write a dimension as an SI expression ("N*m/rad", "s^2*rad/m", "1"), folding mass
 * into N (M L T^-2) where it appears.
 */
KCS_API void kcs_dim_format(kcs_dim d, char *buf, size_t size);

/**
 * Parse a decimal number with an optional unit: "2045 kg", "0.25 deg/kN", "6 %",
 * "-5.5e-6 1/(deg*N)", "100km/h". A bare number takes @p default_unit.
 * Hexadecimal, `nan`, `inf` and overflowing numbers are rejected.
 *
 * @param[out] si_out       the value in SI units (radians for angles)
 * @param[out] dim_out      the dimension found (may be NULL)
 * @param[in]  text         NUL-terminated
 * @param[in]  default_unit unit expression for a bare number; NULL: a bare number is
 *                          dimensionless (any unit is accepted; use _as to check it)
 * @param[out] err_col      on failure, 0-based byte offset of the problem (may be NULL)
 * @param[out] err          message without a location
 * @return KCS_OK, KCS_ESCHEMA (not a number, unknown unit), KCS_ERANGE (non-finite)
 */
KCS_API int kcs_quantity_parse(double *si_out, kcs_dim *dim_out, const char *text,
                               const char *default_unit, size_t *err_col, kcs_error *err);

/**
 * Like kcs_quantity_parse, but the result must have the dimension of
 * @p default_unit; a mismatch is KCS_ESCHEMA "wrong unit in '2045 m': expected kg, got m"
 * (or "expected rad/N such as deg/kN, got m" when the default is not the SI spelling).
 */
KCS_API int kcs_quantity_parse_as(double *si_out, const char *text, const char *default_unit,
                                  size_t *err_col, kcs_error *err);

#endif /* KCSTEER_UNITS_H */
