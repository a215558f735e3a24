/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: target-setting reports (docs/report.md) — a directory holding a self-contained
 * HTML page (index.html, plots inline as SVG), the same content as Markdown (report.md,
 * plots/ID.svg beside it) and every plotted series as data/ID.csv and data/ID.json.
 *
 * The directory is written atomically: it is built under a temporary name beside the
 * destination and renamed into place (an existing report is swapped out in one step and
 * then removed), so a failed run leaves the old report, or nothing, never half a report.
 * The report's manifest (.kcsteer-report) lists every entry kcsteer wrote: an existing
 * directory is replaced only when everything in it is listed, and only listed entries are
 * removed; an input file inside the directory is refused; a directory given as a symbolic
 * link is replaced where the link points (docs/report.md).
 *
 * PLplot, which draws the charts, keeps global state: one report per process at a time.
 */
#ifndef KCSTEER_REPORT_H
#define KCSTEER_REPORT_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>

#include "common.h"
#include "design.h"
#include "error.h"
#include "explore.h"
#include "spec.h"
#include "target.h"

/** Options of a report; start from KCS_REPORT_OPTIONS_INIT. */
typedef struct kcs_report_options {
    int version;                  ///< KCS_REPORT_OPTIONS_VERSION
    int progress;                 ///< 1: one line per section to the messenger
    const char *command;          ///< the command that made the report, printed in it; optional
    size_t starts;                ///< optimisation starts (spec); 1 = from the base design
    size_t jobs;                  ///< worker processes of a multi-start run
    kcs_explore_method explore;   ///< design-space section of a spec report
    uint64_t samples;             ///< its samples; 0 = no explore section
    uint64_t seed;                ///< Monte Carlo / LHS seed
    double swing_fraction;        ///< sensitivity swing of a parameter without a range
    size_t n_compare;             ///< design report: other designs to set beside it
                                  ///< (at most KCS_REPORT_MAX_COMPARE), headed by file name
    const kcs_design *const *compare;    ///< [n_compare], borrowed
    const volatile sig_atomic_t *stop;   ///< optional: set by a signal handler to abandon the
                                  ///< report: KCS_ERROR "interrupted", the temporary directory
                                  ///< removed, an old report left as it was; NULL = never
    size_t n_tests;               ///< design report: steady-state vehicle test files for a
                                  ///< correlation section (kcsteer identify), at most
                                  ///< KCS_REPORT_MAX_TESTS
    const char *const *tests;     ///< [n_tests] paths, borrowed
    kcs_messenger message;        ///< where progress goes; default none (dropped)
    double ax_mps2;               ///< design report: the traction section also at this ax
                                  ///< (0: only +/-0.2 g; docs/traction.md)
} kcs_report_options;

/** Most vehicle test files a design report correlates with. */
#define KCS_REPORT_MAX_TESTS 4

/** Most other designs a design report compares with. */
#define KCS_REPORT_MAX_COMPARE 4

#define KCS_REPORT_OPTIONS_VERSION 1
#define KCS_REPORT_OPTIONS_INIT                                                                    \
    {KCS_REPORT_OPTIONS_VERSION, 0, NULL, 1, 1, KCS_EXPLORE_SOBOL, 1024, 1, 0.10, 0, NULL, NULL,    \
     0, NULL, {NULL, NULL}, 0.0}

/** What a spec report found. */
typedef struct kcs_report_outcome {
    int targets_met;              ///< 1 when the optimised design meets every target
    int elastic;                  ///< 1 when the targets conflict (diagnosis up front)
    size_t figures;               ///< charts drawn
} kcs_report_outcome;

/**
 * Write the report of design @p d to directory @p dir; @p out (may be NULL) says what it
 * found.
 * @return KCS_OK; KCS_EIO (cannot write, or refused: @p dir holds entries its manifest
 *         does not list, holds an input, or is a dangling link);
 *         KCS_EINVAL; the errors of the calculations, passed through
 */
KCS_API int kcs_report_design(kcs_report_outcome *out, const char *dir, const kcs_design *d,
                              const kcs_report_options *opts, kcs_error *err);

/**
 * Write the report of spec @p spec to @p dir: optimise it (kcs_target_optimise()), then
 * report the baseline against the optimised design, the run, and the optimised design
 * in full. A spec whose targets conflict still gives a report (KCS_OK); out->targets_met
 * says whether they were met.
 */
KCS_API int kcs_report_spec(kcs_report_outcome *out, const char *dir, const kcs_spec *spec,
                            const kcs_report_options *opts, kcs_error *err);

#endif /* KCSTEER_REPORT_H */
