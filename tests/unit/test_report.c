/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the report layer: the PLplot charts (src/report/plot.c) and the atomic report
 * directory (src/report/report_dir.c) through the public kcs_report_design().
 *
 * PLplot's SVG device writes each label as one <tspan> of character references
 * ("&#x4b;" for "K"), so a label is found by encoding it the same way here.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <kcsteer/kcsteer.h>

#include "kcstest.h"
#include "plot_priv.h"
#include "report_priv.h"

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    rewind(f);
    char *s = malloc((size_t)n + 1);
    if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
        free(s);
        s = NULL;
    }
    if (s)
        s[n] = '\0';
    fclose(f);
    return s;
}

/* 1 when @p svg holds @p text as one PLplot label: its characters as they are, the markup
 * ones as PLplot escapes them ("&#x26;" for '&'; plot.c's compaction keeps those). */
static int has_label(const char *svg, const char *text)
{
    char want[1024] = ">";
    size_t k = 1;
    for (const char *p = text; *p && k + 8 < sizeof want; p++)
        k += (size_t)(strchr("<>&", *p) ? snprintf(want + k, sizeof want - k, "&#x%x;", (unsigned char)*p)
                                        : snprintf(want + k, sizeof want - k, "%c", *p));
    /* the whole text of an element: its tspan wrapper is compacted away */
    snprintf(want + k, sizeof want - k, "</text>");
    return strstr(svg, want) != NULL;
}

static void tmp_dir(char *buf, size_t size)
{
    snprintf(buf, size, "/tmp/kcs-test-report-XXXXXX");
    if (!mkdtemp(buf))
        buf[0] = '\0';
}

static void test_line_chart(void)
{
    char dir[64], path[128];
    tmp_dir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/chart.svg", dir);
    double x[50], y[50], z[50];
    for (int i = 0; i < 50; i++) {
        x[i] = 0.02 * i;
        y[i] = 2.5 - x[i];
        z[i] = i == 25 ? (double)NAN : 2.0 + x[i] * x[i]; /* a gap */
    }
    kcs_plot p = {.title = "K vs ay", .xlabel = "lateral acceleration (g)", .ylabel = "K (deg/g)",
                  .n_series = 2,
                  .series = {{"tangent", x, y, 50, KCS_PLOT_LINE}, {"secant", x, z, 50, KCS_PLOT_DASHED}},
                  .n_vlines = 2, .vline = {{0.5, "mark"}, {0.7, "two  spaces & more"}}};
    kcs_error e;
    CHECK_OK(kcs_plot_lines_svg(path, &p, &e), &e);
    char *svg = slurp(path);
    CHECK(svg && strncmp(svg, "<?xml", 5) == 0 && strstr(svg, "<svg"));
    if (svg) {
        CHECK(has_label(svg, "K vs ay"));
        CHECK(has_label(svg, "lateral acceleration (g)"));
        CHECK(has_label(svg, "K (deg/g)"));
        CHECK(has_label(svg, "tangent") && has_label(svg, "secant") && has_label(svg, "mark"));
        CHECK(!strstr(svg, "stroke-opacity=\"1.000000\"")); /* compacted */
        CHECK(strstr(svg, "<path ") != NULL);                /* ticks merged into paths */
        CHECK(strstr(svg, "stroke-dasharray=\"6 4\"") != NULL); /* a dashed series, one line */
        /* Text compacted: characters as they are (a markup one escaped), no default
         * attributes, the font once on the root; xml:space only where SVG would squeeze
         * the spaces, so exactly once (the vline label with two spaces). */
        CHECK(has_label(svg, "two  spaces & more"));
        CHECK(!strstr(svg, "&#x4b;") && !strstr(svg, "font-style=") && !strstr(svg, "x=\"0.000000\""));
        CHECK(strstr(svg, "<svg font-family=\"sans-serif\" ") != NULL);
        const char *sp = strstr(svg, "xml:space=\"preserve\"");
        CHECK(sp && !strstr(sp + 1, "xml:space=") && strstr(sp, "two  spaces") &&
              strstr(sp, "two  spaces") < strstr(sp, "</text>"));
        /* Coordinates of lines to 0.1 pt: no path or polyline number has two decimals. */
        int fine = 0;
        for (const char *a = svg; (a = strstr(a, " points=\"")); a++)
            for (const char *c = a + 9; *c && *c != '"'; c++)
                fine |= c[0] == '.' && c[1] >= '0' && c[1] <= '9' && c[2] >= '0' && c[2] <= '9';
        for (const char *a = svg; (a = strstr(a, " d=\"")); a++)
            for (const char *c = a + 4; *c && *c != '"'; c++)
                fine |= c[0] == '.' && c[1] >= '0' && c[1] <= '9' && c[2] >= '0' && c[2] <= '9';
        CHECK(!fine);
    }
    free(svg);
    /* Nothing finite to draw, and an unwritable file, are errors before PLplot starts. */
    double nan[3] = {(double)NAN, (double)NAN, (double)NAN};
    kcs_plot q = {.title = "empty", .xlabel = "x (m)", .ylabel = "y (m)", .n_series = 1,
                  .series = {{NULL, nan, nan, 3, KCS_PLOT_LINE}}};
    CHECK_STATUS(kcs_plot_lines_svg(path, &q, &e), KCS_EINVAL, &e);
    CHECK_STR(e.message, "chart 'empty' has no finite points");
    CHECK_STATUS(kcs_plot_lines_svg("/nonexistent/dir/c.svg", &p, &e), KCS_EIO, &e);
    CHECK_STR(e.message, "cannot write /nonexistent/dir/c.svg");
    unlink(path);
    rmdir(dir);
}

static void test_bar_chart(void)
{
    char dir[64], path[128];
    tmp_dir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/bars.svg", dir);
    const char *cats[] = {"tyre", "roll_steer", "total"};
    double f[] = {4.5, 0.14, 6.5}, r[] = {4.1, -0.18, 4.0};
    kcs_bar_chart c = {.title = "Budget", .xlabel = "compliance (deg/g)", .n_cats = 3, .cats = cats,
                       .n_groups = 2, .group_label = {"front", "rear"}, .end = {f, r}};
    kcs_error e;
    CHECK_OK(kcs_plot_bars_svg(path, &c, &e), &e);
    char *svg = slurp(path);
    CHECK(svg != NULL);
    if (svg) {
        CHECK(has_label(svg, "compliance (deg/g)") && has_label(svg, "roll_steer"));
        CHECK(has_label(svg, "front") && has_label(svg, "rear"));
        /* One filled bar per finite value: 6 bars. */
        size_t bars = 0;
        for (const char *s = svg; (s = strstr(s, "fill-rule=\"nonzero\"")); s++)
            bars++;
        CHECK(bars >= 6);
    }
    free(svg);
    c.n_cats = 0;
    CHECK_STATUS(kcs_plot_bars_svg(path, &c, &e), KCS_EINVAL, &e);
    unlink(path);
    rmdir(dir);
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static void test_report_dir(void)
{
    LOAD_OR_RETURN(d, v, "designs/buick-1949.yaml");
    (void)v;
    char dir[64], out[128], file[160];
    tmp_dir(dir, sizeof dir);
    kcs_error e;
    CHECK_STATUS(kcs_report_design(NULL, NULL, d, NULL, &e), KCS_EINVAL, &e);
    /* A regular file in the way: refused, left alone. */
    snprintf(out, sizeof out, "%s/taken", dir);
    FILE *f = fopen(out, "w");
    if (f)
        fclose(f);
    CHECK_STATUS(kcs_report_design(NULL, out, d, NULL, &e), KCS_EIO, &e);
    CHECK(strstr(e.message, "exists and is not a kcsteer report") != NULL);
    unlink(out);
    /* Interrupted before it starts: KCS_ERROR, nothing made. */
    volatile sig_atomic_t stop = 1;
    kcs_report_options o = KCS_REPORT_OPTIONS_INIT;
    o.stop = &stop;
    snprintf(out, sizeof out, "%s/rep", dir);
    CHECK_STATUS(kcs_report_design(NULL, out, d, &o, &e), KCS_ERROR, &e);
    CHECK_STR(e.message, "interrupted");
    CHECK(!exists(out));
    /* Written, then replaced in one step. */
    kcs_report_outcome res;
    CHECK_OK(kcs_report_design(&res, out, d, NULL, &e), &e);
    CHECK(res.figures >= 10);
    snprintf(file, sizeof file, "%s/index.html", out);
    CHECK(exists(file));
    snprintf(file, sizeof file, "%s/.kcsteer-report", out);
    CHECK(exists(file));
    CHECK_OK(kcs_report_design(&res, out, d, NULL, &e), &e);
    char cmd[256];
    snprintf(cmd, sizeof cmd, "ls -a %s | grep -c tmp >/dev/null || exit 0; exit 1", dir);
    CHECK(system(cmd) == 0); /* no temporary directory left */
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    CHECK(system(cmd) == 0);
    kcs_design_free(d);
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

/* Through the library: a report holding a file kcsteer did not write, and a design inside
 * the destination, are refused with the messages below and leave everything in place. */
static void test_report_dir_refusals(void)
{
    LOAD_OR_RETURN(d, v, "designs/buick-1949.yaml");
    (void)v;
    char dir[64], out[128], file[192], msg[512];
    tmp_dir(dir, sizeof dir);
    snprintf(out, sizeof out, "%s/rep", dir);
    kcs_error e;
    CHECK_OK(kcs_report_design(NULL, out, d, NULL, &e), &e);
    snprintf(file, sizeof file, "%s/notes.txt", out);
    write_file(file, "mine\n");
    CHECK_STATUS(kcs_report_design(NULL, out, d, NULL, &e), KCS_EIO, &e);
    snprintf(msg, sizeof msg, "'%s' holds '%s/notes.txt', which kcsteer did not write; not "
                              "replacing it", out, out);
    CHECK_STR(e.message, msg);
    CHECK(exists(file));
    unlink(file);
    /* The same design, read from inside the destination. */
    snprintf(file, sizeof file, "%s/mine.yaml", out);
    char *text = slurp(kcs_design_path(d));
    CHECK(text != NULL);
    write_file(file, text ? text : "");
    free(text);
    kcs_design *inside = NULL;
    CHECK_OK(kcs_design_load_file(&inside, file, NULL), NULL);
    if (inside) {
        CHECK_STATUS(kcs_report_design(NULL, out, inside, NULL, &e), KCS_EIO, &e);
        snprintf(msg, sizeof msg, "refusing to write '%s': it contains the input design '%s'",
                 out, file);
        CHECK_STR(e.message, msg);
        CHECK(exists(file));
        kcs_design_free(inside);
    }
    char cmd[256];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    CHECK(system(cmd) == 0);
    kcs_design_free(d);
}

/* Every registered metric has a name a person reads in the report's tables (not its key). */
static void test_metric_labels(void)
{
    size_t n = kcs_metric_count();
    CHECK(n > 40);
    for (size_t i = 0; i < n; i++) {
        const char *key = kcs_metric_at(i)->name;
        const char *label = kcs_report__metric_label(key);
        if (label == key)
            fprintf(stderr, "metric %s has no label\n", key);
        CHECK(label != key && strchr(label, '_') == NULL);
    }
}

static const kcst_case cases[] = {
    {"every registered metric has a human name", test_metric_labels},
    {"a line chart: labels as text, compacted, gaps and dashes", test_line_chart},
    {"a bar chart: categories, legend, one bar per value", test_bar_chart},
    {"report directories: refused, interrupted, written, replaced", test_report_dir},
    {"report directories: a foreign file and an input inside refused", test_report_dir_refusals},
    {NULL, NULL},
};

int main(void)
{
    return kcst_run(cases);
}
