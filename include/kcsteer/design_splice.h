/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: write a changed design as the user's own file with only some values replaced
 * (docs/optimise.md "The design it writes"). The design text is parsed with libyaml and
 * each changed field's scalar is replaced, by its start and end marks, with the new value
 * in the unit the scalar was written in; comments, key order, flow style and formatting
 * stay as they were. A field the file does not write is added beside its siblings with a
 * comment. A field given by a K&C data source ({from: ...}) gets the number in its place.
 * Relative file names are rewritten for the folder the text is written to.
 */
#ifndef KCSTEER_DESIGN_SPLICE_H
#define KCSTEER_DESIGN_SPLICE_H

#include <stddef.h>

#include "common.h"
#include "error.h"
#include "design.h"

/** One value to write. */
typedef struct kcs_splice_value {
    const kcs_field_ref *field; ///< the field (path, default unit and scale); a list item's
                                ///< path carries its index: "steering.valve_curves[1].pressure[3]"
                                ///< (written in place, never added)
    double si;                  ///< the new value, SI
    int digits;                 ///< significant digits of the written number, 1 to 17
} kcs_splice_value;

/**
 * Splice @p n values into the design text @p text.
 *
 * @param[out] out     the new text, NUL-terminated; the caller frees it. NULL on failure.
 * @param[out] out_len its length
 * @param[in]  text    the design file's text (a valid design)
 * @param[in]  len     its length
 * @param[in]  design_file the file @p text was read from (its folder is where the relative
 *                     file names in it start); NULL: the current folder
 * @param[in]  target  the file the new text is written to: a tyre `property_file` and a K&C
 *                     data source's `from:` are rewritten relative to its folder; NULL: every
 *                     file name kept as written
 * @param[in]  header  comment lines put first (each line gets "# "); may be NULL
 * @param[out] added   optional: how many values were added (not written in the file)
 * @param[out] err     optional
 * @return KCS_OK; KCS_ESYNTAX (the text is not YAML); KCS_EINVAL (a value's key is a
 *         list item or its parent is not a mapping); KCS_ENOMEM
 */
KCS_API int kcs_design_splice(char **out, size_t *out_len, const char *text, size_t len,
                              const kcs_splice_value *v, size_t n, const char *design_file,
                              const char *target, const char *header, size_t *added,
                              kcs_error *err);

#endif /* KCSTEER_DESIGN_SPLICE_H */
