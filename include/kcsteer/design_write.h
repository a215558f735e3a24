/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: writing a model back out as a design file (docs/design-format.md), so that
 * a changed model (an optimiser's result) is a valid input for every other command.
 *
 * The file is complete: loading it gives back the same kcs_vehicle, double for
 * double. Every number is written in its key's default unit (the Unit column of the
 * key reference) with the shortest decimal that the loader reads back exactly; the
 * lists of a table or valve curve hold bare numbers in the default unit.
 */
#ifndef KCSTEER_DESIGN_WRITE_H
#define KCSTEER_DESIGN_WRITE_H

#include <stddef.h>
#include <stdio.h>

#include "common.h"
#include "design.h"
#include "error.h"

/** Buffer size that holds any kcs_design_format_double() result ("-2.2250738585072014e-308"). */
#define KCS_DOUBLE_BUFSIZE 32

/**
 * Write @p x as the shortest decimal that strtod() reads back to the identical double.
 *
 * Up to 17 significant digits; plain notation when the decimal exponent is in
 * -4..14 ("77850", "0.0012"), else a short exponent ("1e-300", "-1.2e-5", "1e15").
 * The sign of zero is kept ("-0"); infinities and NaN give "inf", "-inf" and "nan",
 * which strtod() reads back but a design file does not accept.
 *
 * @param[out] buf  destination, always NUL-terminated when @p size > 0; KCS_DOUBLE_BUFSIZE
 *                  bytes are enough
 * @param[in]  size bytes available in @p buf
 * @param[in]  x    the value
 * @return the length the full text needs (like snprintf)
 */
KCS_API int kcs_design_format_double(char *buf, size_t size, double x);

/**
 * Write a model as a complete design file.
 *
 * Written, in schema order and nested as block mappings: @p d's name and description,
 * then every key that was given in @p d's file (if its value in @p v is still valid)
 * or whose value in @p v is not the "not given" marker (0; below 0 for roll.gradient
 * and roll.stiffness_distribution_front). Where the format has alternatives the model
 * decides which is written, and a key the loader refuses together with another is
 * never written:
 *  - cornering stiffness by stiffness_model (axle value, tyre value, coefficient, or
 *    {c1, c2}), camber stiffness by camber_model;
 *  - a K&C table replaces its gradient, a valve family replaces valve_curve, springs
 *    and an anti-roll bar replace roll_stiffness, two axle roll stiffnesses replace
 *    roll.stiffness_distribution_front (as the calculations do);
 *  - the CG position as the file gave it (a with wheelbase, b with wheelbase, all
 *    three) when that reproduces a and b exactly, else cg_to_front_axle and
 *    cg_to_rear_axle;
 *  - valve curves by torque (a valve angle was converted to torque on loading);
 *  - a tyre property_file instead of the values it sets, while @p v still has them (the
 *    reload then has the file's tyre, Mz included): as the design gave it when absolute,
 *    else absolute (a stream has no folder; kcs_design_write_file() writes it relative to
 *    the target's folder, or as given when that is the design's folder).
 * @p v is not validated: call kcs_vehicle_validate() first if it may be invalid.
 *
 * The text is built in memory first, so on failure nothing is written to @p f.
 *
 * @param[in] f              destination stream; flushed, stays the caller's to close
 * @param[in] d              the design @p v came from (name, description, which keys its
 *                           file gave); may be NULL
 * @param[in] v              the model to write; NULL: @p d's own model
 * @param[in] header_comment text written first as `# ` comment lines (one per line of
 *                           the text); may be NULL
 * @param[out] err           the failure, optional
 * @return KCS_OK; KCS_ERANGE (a value to write is not finite), KCS_EIO (writing to @p f
 *         failed), KCS_ENOMEM, KCS_EINVAL (@p f NULL, or both @p d and @p v NULL)
 */
KCS_API int kcs_design_write(FILE *f, const kcs_design *d, const kcs_vehicle *v,
                             const char *header_comment, kcs_error *err);

/**
 * As kcs_design_write(), into the file @p path, atomically by the output policy of
 * kcsteer/fileio.h (kcs_fileio_open()): the design goes into a temporary file beside the
 * final target (a symbolic link is written through, a dangling one refused), which is
 * synced and renamed onto it; a device or /dev/stdout is written in place. A reader sees
 * the old file or the new one, never part of one. The new file keeps an existing file's
 * permissions, else gets 0666 less the umask. The caller checks that @p path is none of
 * its inputs (kcs_fileio_check_inputs()).
 *
 * @param[in] path           the file to create or replace
 * @param[in] d              as kcs_design_write()
 * @param[in] v              as kcs_design_write()
 * @param[in] header_comment as kcs_design_write()
 * @param[out] err           the failure, optional; its location borrows @p path
 * @return KCS_OK; KCS_EIO (refused by the policy, or cannot create, write, sync or rename:
 *         the temporary file is removed and the message has the strerror() text), or as
 *         kcs_design_write()
 */
KCS_API int kcs_design_write_file(const char *path, const kcs_design *d, const kcs_vehicle *v,
                                  const char *header_comment, kcs_error *err);

#endif /* KCSTEER_DESIGN_WRITE_H */
