/* SPDX-License-Identifier: MIT */
/*
 * kcsteer internal: the base layer's interface for the layers above (docs/architecture.md):
 * setting error records, adding findings to lists and ordering them, the one variadic
 * format (KCS_FORMAT_ARGS), the wording of unit mismatches, the bracketed root finder,
 * reading a whole input. (The libyaml front end of the two loaders is yaml_doc.h.)
 */
#ifndef KCS_BASE_H
#define KCS_BASE_H

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

#include <kcsteer/error.h>
#include <kcsteer/units.h>

#if defined(__GNUC__)
#define KCS_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define KCS_PRINTF(f, a)
#endif

/** vsnprintf into @p buf (@p size bytes) of the enclosing variadic function's arguments
 *  after its last named parameter @p fmt: the one va_start/va_end dance of the library. */
#define KCS_FORMAT_ARGS(buf, size, fmt)                                                      \
    do {                                                                                     \
        va_list ap_;                                                                         \
        va_start(ap_, fmt);                                                                  \
        vsnprintf(buf, size, fmt, ap_);                                                      \
        va_end(ap_);                                                                         \
    } while (0)

/** No source location: a problem that is not at a place in an input file. */
#define NOLOC ((kcs_srcloc){0})

/** Fill @p err (may be NULL) and return @p code. */
int kcs_error_set(kcs_error *err, int code, kcs_srcloc where, const char *fmt, ...)
    KCS_PRINTF(4, 5);

/** Attach a note line to @p err (may be NULL). */
void kcs_error_note(kcs_error *err, kcs_srcloc where, const char *fmt, ...) KCS_PRINTF(3, 4);

/**
 * Name the design keys most responsible for @p err (may be NULL): @p key0 first, @p key1
 * (may be NULL) second. A key relative to an axle ("roll_steer") is prefixed with
 * @p axle ("front"/"rear") when @p axle is non-NULL; keys under vehicle., steering. and
 * roll. are taken as they are.
 */
void kcs_error_key(kcs_error *err, const char *axle, const char *key0, const char *key1);

/** Append a finding to @p list (may be NULL); return @p code. */
int kcs_diag_add(kcs_diag_list *list, int code, kcs_srcloc where, const char *fmt, ...)
    KCS_PRINTF(4, 5);

/** Attach a note to the last finding of @p list (nothing when it is empty or NULL); the
 *  list keeps its own copy of where.file. */
void kcs_diag_note(kcs_diag_list *list, kcs_srcloc where, const char *fmt, ...)
    KCS_PRINTF(3, 4);

/** Append a copy of @p e to @p list (may be NULL); return e->code. */
int kcs_diag_push(kcs_diag_list *list, const kcs_error *e);

/** Append every finding of @p src to @p dst (may be NULL), with src's dropped count. */
void kcs_diag_merge(kcs_diag_list *dst, const kcs_diag_list *src);

/** Order the findings of @p list from index @p from on by their line and column in the
 *  file, stably (equal positions keep their order), as a compiler lists them. */
void kcs_diag_sort(kcs_diag_list *list, size_t from);

/** First error code in @p list, or KCS_OK. */
int kcs_diag_status(const kcs_diag_list *list);

/** KCS_EINTR with the message "interrupted" when the stop flag is set, else KCS_OK. */
int kcs__check_stop(kcs_error *err);

/**
 * "expected kg, got m", "expected rad/N such as deg/kN, got m",
 * "expected a dimensionless number, got m": @p example is shown when it is not
 * already the SI spelling of @p want.
 */
void kcs_units__mismatch(char *buf, size_t size, kcs_dim want, const char *example, kcs_dim got);

/** @p t past the number it starts with (digits, point, a sign, an exponent): " mm" of
 *  "460 mm". Leading spaces and tabs are skipped first. */
const char *kcs_units__skip_number(const char *t);

/**
 * fileio.c: the whole of the input @p f, at most @p limit bytes (a longer input gives
 * exactly @p limit of them: the caller refuses it in its own words). KCS_OK with *@p buf
 * (malloc: the caller frees it) and *@p len; KCS_ENOMEM; KCS_EIO, a read error, with errno
 * as fread left it. Nothing to free unless KCS_OK.
 */
int kcs_fileio__read_all(char **buf, size_t *len, FILE *f, size_t limit);

/* roots.c: the one bracketed root finder of the model (steering balance, tyre inversion). */

/**
 * curve.c: the x >= 0 with a x + b y(x) = @p target on a kcs_curve (include/kcsteer/curve.h)
 * of kcs_curve_prepare_odd() with x[0] = 0, for a > 0, b >= 0, target >= 0 and a x + b y(x)
 * increasing: the closed-form root on the quadratic piece, with *y and *dydx there as
 * kcs_curve_eval() gives them to rounding (the rack force balance without Newton's
 * method). NaN (all three) for another curve; NaN when the piece has no real root.
 */
struct kcs_curve;
double kcs_curve__solve_affine(const struct kcs_curve *c, double a, double b, double target,
                               double *y, double *dydx);

/** f(x) and its slope *df at @p x. */
typedef double (*kcs_root_fdf)(double x, double *df, void *params);

/** Where kcs_root__newton_bracketed() stopped. */
typedef struct kcs_root {
    double x;      ///< the root, or where the iteration stopped
    double f;      ///< the last value of f evaluated (at x when converged)
    double lo, hi; ///< the bracket at the end
} kcs_root;

/**
 * A root of an increasing @p fdf in [lo, hi] (f(lo) <= 0 <= f(hi)) from @p x0: Newton's
 * method safeguarded by bisection (a step that leaves the bracket, or a slope that is not
 * positive, bisects it instead), as in Numerical Recipes' rtsafe. Stops when |f| <= @p
 * epsabs (returns 1; the last evaluation was at r->x), when the bracket is no wider than
 * @p epsrel * hi (returns 0; r->x is where f was last evaluated) or after @p max_iter
 * evaluations (returns 0; r->x is the next iterate, not evaluated). A NaN value of f moves
 * the lower end: the bracket still shrinks.
 */
int kcs_root__newton_bracketed(kcs_root *r, kcs_root_fdf fdf, void *params, double lo, double hi,
                               double x0, double epsabs, double epsrel, int max_iter);


#endif
