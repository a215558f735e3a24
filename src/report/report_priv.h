/* SPDX-License-Identifier: MIT */
/*
 * kcsteer internal: the report document — one stream of blocks (headings, paragraphs,
 * tables, figures) written to HTML and Markdown at once, so the two carry the same
 * content; every figure's series also go to data/ID.csv and data/ID.json.
 */
#ifndef KCS_REPORT_PRIV_H
#define KCS_REPORT_PRIV_H

#include <signal.h>
#include <stdio.h>

#include <kcsteer/error.h>

#include "../base/base.h"
#include "plot_priv.h"

#define KCS_REPORT_MAX_COLS 12
#define KCS_REPORT_MAX_HEADINGS 96

/** A heading, for the table of contents: its HTML id and its Markdown anchor (the slug a
 *  git host makes of the heading's text). */
typedef struct rdoc_heading_ref {
    int level;
    int listed;             ///< in the contents (after rdoc_contents(), levels 1 and 2)
    char id[48];
    char text[160];
    char base[160];         ///< the slug before a repeat's "-N"
    char slug[160];
} rdoc_heading_ref;

typedef struct rdoc {
    const char *dir;        ///< the (temporary) report directory
    FILE *html, *md;        ///< the body, in memory until rdoc_close()
    FILE *html_file, *md_file;
    char *html_buf, *md_buf;
    size_t html_len, md_len;
    long toc_html, toc_md;  ///< where the contents go in the body; -1: nowhere
    size_t n_headings;
    rdoc_heading_ref heading[KCS_REPORT_MAX_HEADINGS];
    int status;             ///< first error; later blocks are skipped
    kcs_error *err;
    size_t n_figures;
    int table_cols;
    int in_list;
    const volatile sig_atomic_t *stop; ///< optional: abandon the report when set
} rdoc;

/** 1 when the report has failed or its stop flag is set (which fails it: "interrupted"). */
int rdoc_stopped(rdoc *d);
/** Open DIR/index.html and DIR/report.md and write the page head. */
int rdoc_open(rdoc *d, const char *dir, const char *title, kcs_error *err);
/** Write the page (its contents where rdoc_contents() was called) and close the files;
 *  @return d->status. */
int rdoc_close(rdoc *d);
/** Put the table of contents here: every heading of levels 1 and 2 from here on, linked
 *  (HTML anchors, Markdown links to the headings). */
void rdoc_contents(rdoc *d);

/* Text is plain; a `span` in backquotes is code. HTML-escaped as needed. */
void rdoc_heading(rdoc *d, int level, const char *id, const char *fmt, ...) KCS_PRINTF(4, 5);
void rdoc_para(rdoc *d, const char *fmt, ...) KCS_PRINTF(2, 3);
/** A paragraph in a box: @p kind is "fail", "pass" or "note". */
void rdoc_callout(rdoc *d, const char *kind, const char *fmt, ...) KCS_PRINTF(3, 4);
void rdoc_list_item(rdoc *d, const char *fmt, ...) KCS_PRINTF(2, 3);
void rdoc_list_end(rdoc *d);

void rdoc_table_begin(rdoc *d, int ncols, const char *const *header);
void rdoc_table_row(rdoc *d, const char *const *cells);
void rdoc_table_end(rdoc *d);

/** Draw a line chart as plots/ID.svg, inline it, and write its series. */
void rdoc_figure(rdoc *d, const char *id, const kcs_plot *p, const char *caption);
/** The same for a bar chart. */
void rdoc_bars(rdoc *d, const char *id, const kcs_bar_chart *c, const char *caption);

/* report_contrib.c: sections built on <kcsteer/sensitivity.h> and <kcsteer/compare.h>. */
struct kcs_vehicle;
struct kcs_spec;
/** Tornado charts and elasticities; over the spec's bounds with @p spec, else +- @p swing_fraction. */
void kcs_report__sensitivity(rdoc *d, const struct kcs_vehicle *v, const struct kcs_spec *spec,
                             double swing_fraction);
/** @p n designs side by side (the first the reference) under heading @p title. */
void kcs_report__compare(rdoc *d, const char *id, const char *title, size_t n,
                         const struct kcs_vehicle *const *v, const char *const *names);

/* report_traction.c: the traction rows, K against ax and the g-g diagram (docs/traction.md);
 * nothing for a design without drive: or brakes:. */
void kcs_report__traction(rdoc *d, const struct kcs_vehicle *v, double ax_mps2);
/* report_correlation.c: vehicle tests (<kcsteer/identify.h>) against the design's budget. */
/** The correlation section of @p n test files; nothing when @p n is 0. */
void kcs_report__correlation(rdoc *d, const struct kcs_vehicle *v, size_t n,
                             const char *const *tests);
/* report_tyre.c: the design's Magic Formula property files (nothing when it has none). */
struct kcs_design;
void kcs_report__tyres(rdoc *d, const struct kcs_design *design);
/* report_kc.c: the K&C values a design took from rig files, with their curves and fits. */
struct kcs_design;
void kcs_report__kc(rdoc *d, const struct kcs_design *design);

/** What a person reads for metric @p name ("K_deg_per_g" -> "understeer gradient K"): the
 *  report's tables and charts name metrics so, with the unit beside; JSON and CSV keep the
 *  key. The key itself when it has no name here. */
const char *kcs_report__metric_label(const char *name);
/** As kcs_report__metric_label(), and for any other metric key a name made of it (the
 *  budget rows as metrics: "front roll steer budget row"), in @p buf when made. */
const char *kcs_report__metric_name(char *buf, size_t size, const char *key);
/** A key written for a person: "front.roll_steer" -> "front roll steer" (dots and
 *  underscores to spaces). */
const char *kcs_report__key_label(char *buf, size_t size, const char *key);
/** A unit as the report prints it: "g/100deg" -> "g/100 deg", "" -> "1". */
const char *kcs_report__unit_label(const char *unit);

/** A number in @p buf with @p sig significant digits; "n/a" when not finite. */
const char *rfmt(char *buf, size_t size, double v, int sig);

/** The difference x1 - x0 as rfmt() does it, or "~0" inside round-off (1e-9 of the
 *  values), which the optimiser's tolerance leaves on what it did not need to move. */
const char *rdiff(char *buf, size_t size, double x0, double x1);

#endif /* KCS_REPORT_PRIV_H */
