/* SPDX-License-Identifier: MIT */
/* kcsteer: status codes, error records with source locations, diagnostic lists. */
#ifndef KCSTEER_ERROR_H
#define KCSTEER_ERROR_H

#include <signal.h>
#include <stddef.h>

#include "common.h"

/** Status of every fallible kcsteer function: 0 on success, negative on failure. */
typedef enum kcs_status {
    KCS_OK = 0,
    KCS_ERROR = -1,        /**< generic; details in the kcs_error */
    KCS_ENOMEM = -2,       /**< allocation failed */
    KCS_EIO = -3,          /**< a file cannot be opened, read or written */
    KCS_ESYNTAX = -4,      /**< YAML is not well-formed */
    KCS_ESCHEMA = -5,      /**< well-formed YAML of the wrong shape: keys, types, units */
    KCS_ERANGE = -6,       /**< a value outside its physical range */
    KCS_ENUMERIC = -7,     /**< a numerical method failed or produced a non-finite value */
    KCS_ENOCONVERGE = -8,  /**< an iteration stopped without meeting its tolerance */
    KCS_EINFEASIBLE = -9,  /**< the problem has no solution */
    KCS_EINVAL = -10,      /**< the caller passed an invalid argument (a programming error) */
    KCS_EINTR = -11,       /**< abandoned because the stop flag (kcs_stop_flag_set) was set */
} kcs_status;

/** A position in an input file; line and column are 1-based, 0 means "unknown". */
typedef struct kcs_srcloc {
    const char *file; /**< borrowed: owned by the design or by the caller */
    size_t line;
    size_t column;
} kcs_srcloc;

/** One finding: a status, a one-line message and where it happened. */
typedef struct kcs_error {
    int code;               /**< a kcs_status */
    char message[256];      /**< lower-case start, no final period */
    kcs_srcloc where;       /**< the offending node, or line 0 when there is none */
    char note[160];         /**< optional second line ("in mapping 'front' started here") */
    kcs_srcloc note_where;  /**< location of the note */
    int backend_status;     /**< raw GSL status when one is involved, else 0 */
    /** The design keys most responsible for an analysis failure, as schema paths
     *  ("front.axle_cornering_stiffness"), most responsible first; "" when none. The
     *  analyses see only the model, so they name keys and kcs_design_locate_error()
     *  turns the names into file locations. */
    char key[2][64];
} kcs_error;

/** Maximum findings a kcs_diag_list keeps; later ones are counted in `dropped`. */
#define KCS_DIAG_MAX 50

/**
 * A list of findings, filled by the loaders and validators. Small enough for the stack:
 * the findings live on the heap, grown as they are added. The list owns copies of the
 * file names its findings point at (where.file, note_where.file), so the findings stay
 * valid after the design or spec they came from is freed, until kcs_diag_dispose().
 */
typedef struct kcs_diag_list {
    size_t count;                  /**< findings stored in items[] */
    size_t dropped;                /**< findings beyond KCS_DIAG_MAX, not stored */
    kcs_error *items;              /**< count findings; owned by the list */
    size_t capacity;               /**< findings items[] has room for */
    struct kcs__diag_name *names;  /**< the list's copies of file names (private) */
} kcs_diag_list;

/** Make @p list empty without freeing anything: call it once on fresh memory. */
KCS_API void kcs_diag_init(kcs_diag_list *list);

/** Empty @p list, keeping its storage; the findings it held are invalid after this. */
KCS_API void kcs_diag_clear(kcs_diag_list *list);

/** Free what @p list owns and leave it empty (initialised); NULL is a no-op. */
KCS_API void kcs_diag_dispose(kcs_diag_list *list);

/**
 * Levenshtein distance between @p a and @p b, for "did you mean" suggestions; with
 * @p transpose an adjacent transposition ("buget") counts as one edit (optimal string
 * alignment). SIZE_MAX when either string is longer than 127 bytes.
 */
KCS_API size_t kcs_edit_distance(const char *a, const char *b, int transpose);

/** The most edits a suggestion may be from a word of @p len bytes: 1 up to 4 bytes, 2 up
 *  to 8, else 3. */
KCS_API size_t kcs_edit_limit(size_t len);

/**
 * The static English name of a status ("YAML syntax error", ...).
 *
 * @param[in] status a kcs_status value
 * @return a string owned by the library; never NULL
 */
KCS_API const char *kcs_strerror(int status);

/**
 * Format @p err as GNU diagnostics: `file:line:column: error: message`, followed by
 * `file:line:column: note: ...` when a note is present. Without a location the
 * prefix is `file: ` or nothing.
 *
 * @param[in]  err  the finding
 * @param[out] buf  destination, always NUL-terminated when @p size > 0
 * @param[in]  size bytes available in @p buf
 * @return the length the full text needs (like snprintf)
 */
KCS_API int kcs_error_format(const kcs_error *err, char *buf, size_t size);

/**
 * As kcs_error_format(), for a finding that is a warning: `file:line:column: warning:
 * message` (kcs_design_warnings()).
 */
KCS_API int kcs_warning_format(const kcs_error *err, char *buf, size_t size);

/**
 * Make GSL report errors by status instead of calling abort(). GSL's handler is
 * process-global, so the library never changes it itself: an application calls this
 * (or installs its own handler) once at start-up.
 */
KCS_API void kcs_gsl_handler_install(void);

/**
 * Install the process-wide stop flag: the one interrupt mechanism of the library.
 *
 * Every loop that can run long polls it at least every few milliseconds of work: the
 * ODE right-hand sides of kcs_oncentre_compute() and kcs_bicycle_step_response(), each
 * point of kcs_sweep_compute(), and the report between its sections, charts and sample
 * blocks. Once *@p flag is non-zero the computation is abandoned with KCS_EINTR (message
 * "interrupted") and no partial result. The other computations finish in well under a
 * second and do not poll. An application sets the flag from its SIGINT/SIGTERM
 * handler. The optimiser and the target runs (kcs_optim_options, kcs_target_options)
 * poll only their own `stop` pointer, which keeps their partial-result semantics: point
 * it at the same flag. The report polls both its kcs_report_options `stop` and this one.
 *
 * Call it once at start-up, before any computation and before forking workers (which
 * inherit it); it is not synchronised with running computations.
 *
 * @param[in] flag borrowed for the life of the process; NULL removes the hook
 */
KCS_API void kcs_stop_flag_set(const volatile sig_atomic_t *flag);

/**
 * 1 when the installed stop flag (kcs_stop_flag_set) is set, else 0 (also without one).
 * Async-signal-safe and cheap: a load through a pointer.
 */
KCS_API int kcs_stop_requested(void);

#endif /* KCSTEER_ERROR_H */
