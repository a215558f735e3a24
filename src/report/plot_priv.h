/* SPDX-License-Identifier: MIT */
/*
 * kcsteer internal: charts for the reports, drawn with PLplot's SVG device (text stays
 * text, so the labels can be read and searched). PLplot keeps global state: one chart at
 * a time per process, which is how the report uses it.
 */
#ifndef KCS_PLOT_PRIV_H
#define KCS_PLOT_PRIV_H

#include <stddef.h>

#include <kcsteer/error.h>

#define KCS_PLOT_MAX_SERIES 12
#define KCS_PLOT_MAX_VLINES 4
#define KCS_PLOT_MAX_BAR_GROUPS 3

typedef enum kcs_plot_style {
    KCS_PLOT_LINE = 0,
    KCS_PLOT_DASHED = 1,
    KCS_PLOT_POINTS = 2,    ///< markers only (operating points)
    KCS_PLOT_LINE_POINTS = 3,
} kcs_plot_style;

/* A style plus KCS_PLOT_COLOUR(i) draws the series in palette colour i (the designs of an
 * overlay each keep one colour across their curves); without it a series takes the colour
 * of its place. */
#define KCS_PLOT_STYLE_MASK 0xF
#define KCS_PLOT_COLOUR(i) ((kcs_plot_style)(((i) + 1) << 4))

/** One curve: n points (x[i], y[i]); a non-finite value breaks the line. Borrowed. */
typedef struct kcs_plot_series {
    const char *label;      ///< legend entry
    const double *x, *y;
    size_t n;
    kcs_plot_style style;   ///< a kcs_plot_style, optionally + KCS_PLOT_COLOUR(i)
} kcs_plot_series;

/** A vertical marker line across the plot (a characteristic speed). */
typedef struct kcs_plot_vline {
    double x;
    const char *label;
} kcs_plot_vline;

/** A line chart. Labels carry their unit: "lateral acceleration (g)". */
typedef struct kcs_plot {
    const char *title;
    const char *xlabel;
    const char *ylabel;
    int log_x;              ///< 1: logarithmic abscissa (x > 0)
    int zero_y;             ///< 1: the ordinate range includes 0
    int equal_xy;           ///< 1: the same range on both axes (root locus keeps its shape)
    size_t n_series;
    kcs_plot_series series[KCS_PLOT_MAX_SERIES];
    size_t n_vlines;
    kcs_plot_vline vline[KCS_PLOT_MAX_VLINES];
    int clip_y;             ///< 1: the ordinate ends at y_top at most; curves above are cut
    double y_top;           ///< with clip_y (a curve that runs away at a limit)
} kcs_plot;

/** A horizontal bar chart: per category, one bar per group from start to end. */
typedef struct kcs_bar_chart {
    const char *title;
    const char *xlabel;     ///< the value axis, with its unit
    size_t n_cats;          ///< categories, drawn top to bottom
    const char *const *cats;
    size_t n_groups;
    const char *group_label[KCS_PLOT_MAX_BAR_GROUPS];
    const double *start[KCS_PLOT_MAX_BAR_GROUPS]; ///< n_cats values; NULL = 0 (bar from 0)
    const double *end[KCS_PLOT_MAX_BAR_GROUPS];   ///< n_cats values
} kcs_bar_chart;

/** Draw @p p as an SVG file at @p path. @return KCS_OK, KCS_EINVAL (no finite data), KCS_EIO */
int kcs_plot_lines_svg(const char *path, const kcs_plot *p, kcs_error *err);

/* Rewrite the SVG PLplot wrote at @p path in compact form (plot_svg.c). */
int kcs_plot__compact_svg(const char *path, kcs_error *err);

/** Draw @p c as an SVG file at @p path. @return KCS_OK, KCS_EINVAL, KCS_EIO */
int kcs_plot_bars_svg(const char *path, const kcs_bar_chart *c, kcs_error *err);

#endif /* KCS_PLOT_PRIV_H */
