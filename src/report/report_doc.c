/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the report document writer — each block goes to index.html and report.md
 * together; figures are drawn once to plots/ID.svg, inlined in the HTML, linked from
 * the Markdown, and their series written to data/ID.csv and data/ID.json.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/csv.h>
#include <kcsteer/json.h>

#include "report_priv.h"

static const char page_style[] =
    "body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;margin:0;color:#1b1b1b;"
    "background:#fafafa}\n"
    "main{max-width:1000px;margin:0 auto;padding:1em 2em 4em;background:#fff}\n"
    "h1{font-size:1.7em;border-bottom:2px solid #0072b2}h2{margin-top:2em;"
    "border-bottom:1px solid #ccc}\n"
    "table{border-collapse:collapse;margin:1em 0;font-size:0.92em}\n"
    "th,td{border:1px solid #ccc;padding:0.25em 0.6em;text-align:right}\n"
    "th{background:#eef3f8}td:first-child,th:first-child{text-align:left}\n"
    "code{font-family:ui-monospace,monospace;font-size:0.95em}\n"
    "figure{margin:1.5em 0}figure svg{width:100%;height:auto;max-width:900px;"
    "border:1px solid #e5e5e5}\n"
    "figcaption{font-size:0.9em;color:#444}\n"
    ".fail{background:#fdecea;border-left:5px solid #d55e00;padding:0.6em 1em}\n"
    ".pass{background:#eaf6ee;border-left:5px solid #009e73;padding:0.6em 1em}\n"
    ".note{background:#f3f3f3;border-left:5px solid #999;padding:0.6em 1em}\n"
    "nav.toc ol{margin:0.3em 0}\n"
    /* Print on A4 or Letter (the printer's paper): wide tables wrap their cells, a chart
     * and its caption stay on one page, the front page (key figures, contents) is page 1. */
    "@page{margin:14mm 12mm}\n"
    "@media print{body{background:#fff;font-size:10pt}main{max-width:none;margin:0;padding:0}\n"
    "h1,h2,h3{break-after:avoid;page-break-after:avoid}\n"
    "figure,tr,.pass,.fail,.note{break-inside:avoid;page-break-inside:avoid}\n"
    "figure svg{max-width:100%;border:0}\n"
    "table{width:100%;font-size:8pt}th,td{padding:0.15em 0.3em;overflow-wrap:anywhere;"
    "word-break:break-word}\n"
    "nav.toc{break-after:page;page-break-after:always}\n"
    "a{color:inherit;text-decoration:none}}\n";

static void fail(rdoc *d, int code, const char *fmt, ...) KCS_PRINTF(3, 4);

static void fail(rdoc *d, int code, const char *fmt, ...)
{
    if (d->status != KCS_OK)
        return;
    char msg[512];
    KCS_FORMAT_ARGS(msg, sizeof msg, fmt);
    d->status = kcs_error_set(d->err, code, NOLOC, "%s", msg);
}

static void html_escape(FILE *f, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '&': fputs("&amp;", f); break;
        case '"': fputs("&quot;", f); break;
        default: fputc(*s, f);
        }
    }
}

/* Plain text with `code` spans: HTML gets <code>, Markdown keeps the backquotes. */
static void html_text(FILE *f, const char *s)
{
    int code = 0;
    for (const char *p = s; *p; p++) {
        if (*p == '`') {
            fputs(code ? "</code>" : "<code>", f);
            code = !code;
            continue;
        }
        char c[2] = {*p, 0};
        html_escape(f, c);
    }
    if (code)
        fputs("</code>", f);
}

/* '&' that a Markdown renderer would read as a character reference ("&lt;", "&#60;"). */
static int md_entity(const char *s)
{
    if (s[1] == '#')
        return 1;
    const char *p = s + 1;
    while ((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9'))
        p++;
    return p > s + 1 && *p == ';';
}

/*
 * Plain text with `code` spans as Markdown, so that text from a design or spec (a name,
 * a file name) stays text: outside code spans, what would start raw HTML or an autolink
 * ('<' before a tag name, '/', '!' or '?'), a character reference, a link or image
 * ('[', ']') or an escape ('\\') is backslash-escaped, and a line break becomes a space
 * (it would end a heading or a table row). In a table @p cell, '|' is escaped everywhere.
 */
static void md_text(FILE *f, const char *s, int cell)
{
    int code = 0;
    for (const char *p = s; *p; p++) {
        unsigned char c = (unsigned char)*p;
        if (c == '`')
            code = !code;
        if (c < 0x20) {
            fputc(' ', f);
            continue;
        }
        int esc = cell && c == '|';
        if (!code) {
            const unsigned char n = (unsigned char)p[1];
            esc |= c == '\\' || c == '[' || c == ']' || (c == '&' && md_entity(p)) ||
                   (c == '<' && (((n | 0x20) >= 'a' && (n | 0x20) <= 'z') || n == '/' ||
                                 n == '!' || n == '?'));
        }
        if (esc)
            fputc('\\', f);
        fputc(c, f);
    }
}

static void md_cell(FILE *f, const char *s)
{
    md_text(f, s, 1);
}

/* The anchor a git host gives a Markdown heading (GitHub's rule): its rendered text in
 * lower case, without punctuation but '-' and '_', each space a '-'; a repeated one gets
 * "-1", "-2", ... in document order. @p h->text is set; this sets h->base and h->slug. */
static void heading_slug(const rdoc *d, rdoc_heading_ref *h)
{
    size_t k = 0;
    for (const char *p = h->text; *p && k + 1 < sizeof h->base; p++) {
        unsigned char c = (unsigned char)*p;
        if (c >= 'A' && c <= 'Z')
            h->base[k++] = (char)(c - 'A' + 'a');
        else if (c == ' ')
            h->base[k++] = '-';
        else if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_' ||
                 c >= 0x80)
            h->base[k++] = (char)c;
    }
    h->base[k] = '\0';
    size_t same = 0;
    for (size_t i = 0; i < d->n_headings; i++)
        same += strcmp(d->heading[i].base, h->base) == 0;
    memcpy(h->slug, h->base, k + 1);
    if (same && k + 24 < sizeof h->slug)
        snprintf(h->slug + k, sizeof h->slug - k, "-%u", (unsigned)(same % 100000));
}

/* Remember a heading for the contents and the Markdown anchors. */
static void note_heading(rdoc *d, int level, const char *id, const char *text, int listed)
{
    if (d->n_headings >= KCS_REPORT_MAX_HEADINGS)
        return;
    rdoc_heading_ref *h = &d->heading[d->n_headings];
    h->level = level;
    h->listed = listed && level <= 2 && d->toc_html >= 0;
    snprintf(h->id, sizeof h->id, "%s", id);
    size_t k = 0;
    for (const char *p = text; *p && k + 1 < sizeof h->text; p++)
        if (*p != '`') /* the rendered text */
            h->text[k++] = *p;
    h->text[k] = '\0';
    heading_slug(d, h);
    d->n_headings++;
}

int rdoc_open(rdoc *d, const char *dir, const char *title, kcs_error *err)
{
    memset(d, 0, sizeof *d);
    d->dir = dir;
    d->err = err;
    d->toc_html = d->toc_md = -1;
    char path[4096];
    snprintf(path, sizeof path, "%s/index.html", dir);
    d->html_file = fopen(path, "w");
    snprintf(path, sizeof path, "%s/report.md", dir);
    d->md_file = fopen(path, "w");
    /* The body is kept in memory: the contents, written before it, list its headings. */
    d->html = open_memstream(&d->html_buf, &d->html_len);
    d->md = open_memstream(&d->md_buf, &d->md_len);
    if (!d->html_file || !d->md_file || !d->html || !d->md) {
        fail(d, KCS_EIO, "cannot write the report in %s", dir);
        return d->status;
    }
    FILE *h = d->html_file, *m = d->md_file;
    fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n<title>",
          h);
    html_escape(h, title);
    fprintf(h, "</title>\n<style>\n%s</style>\n</head>\n<body>\n<main>\n", page_style);
    fputs("<h1>", h);
    html_text(h, title);
    fputs("</h1>\n", h);
    fputs("# ", m);
    md_text(m, title, 0);
    fputs("\n\n", m);
    note_heading(d, 1, "top", title, 0);
    return KCS_OK;
}

void rdoc_contents(rdoc *d)
{
    if (!d->html || !d->md || d->toc_html >= 0)
        return;
    fflush(d->html);
    fflush(d->md);
    d->toc_html = ftell(d->html);
    d->toc_md = ftell(d->md);
    note_heading(d, 2, "contents", "Contents", 0);
}

/* The heading after @p e (NULL: the first) that the contents list; NULL after the last. */
static const rdoc_heading_ref *next_listed(const rdoc *d, const rdoc_heading_ref *e)
{
    for (e = e ? e + 1 : d->heading; e < d->heading + d->n_headings; e++)
        if (e->listed)
            return e;
    return NULL;
}

/* The contents as HTML: anchors to the ids, the headings of a level-1 part (the spec's
 * optimised design) in a list under it. */
static void contents_html(const rdoc *d, FILE *h)
{
    fputs("<nav class=\"toc\" id=\"contents\">\n<h2>Contents</h2>\n<ol>\n", h);
    int nested = 0;
    for (const rdoc_heading_ref *e = NULL; (e = next_listed(d, e)) != NULL;) {
        if (e->level == 1 && nested)
            fputs("</ol></li>\n", h), nested = 0;
        fprintf(h, "<li><a href=\"#%s\">", e->id);
        html_escape(h, e->text);
        fputs("</a>", h);
        if (e->level == 1)
            fputs("\n<ol>\n", h), nested = 1;
        else
            fputs("</li>\n", h);
    }
    if (nested)
        fputs("</ol></li>\n", h);
    fputs("</ol>\n</nav>\n", h);
}

/* The same in Markdown: links to the anchors a git host makes of the headings. */
static void contents_md(const rdoc *d, FILE *m)
{
    fputs("## Contents\n\n", m);
    int nested = 0;
    for (const rdoc_heading_ref *e = NULL; (e = next_listed(d, e)) != NULL;) {
        fputs(nested && e->level == 2 ? "    - [" : "- [", m);
        md_text(m, e->text, 0);
        fprintf(m, "](#%s)\n", e->slug);
        nested |= e->level == 1;
    }
    fputs("\n", m);
}

/* A body from memory into @p f, @p toc written at @p mark (-1: none). */
static void write_body(const rdoc *d, FILE *f, const char *buf, size_t len, long mark,
                       void (*toc)(const rdoc *, FILE *))
{
    size_t at = mark >= 0 && (size_t)mark <= len ? (size_t)mark : len;
    fwrite(buf, 1, at, f);
    if (mark >= 0)
        toc(d, f);
    fwrite(buf + at, 1, len - at, f);
}

int rdoc_close(rdoc *d)
{
    int have = d->html && d->md && d->html_file && d->md_file;
    if (d->html && (ferror(d->html) | fclose(d->html)))
        fail(d, KCS_ENOMEM, "out of memory for the report");
    if (d->md && (ferror(d->md) | fclose(d->md)))
        fail(d, KCS_ENOMEM, "out of memory for the report");
    d->html = d->md = NULL;
    if (have && d->status == KCS_OK) {
        write_body(d, d->html_file, d->html_buf, d->html_len, d->toc_html, contents_html);
        write_body(d, d->md_file, d->md_buf, d->md_len, d->toc_md, contents_md);
        fputs("</main>\n</body>\n</html>\n", d->html_file);
    }
    free(d->html_buf);
    free(d->md_buf);
    d->html_buf = d->md_buf = NULL;
    if (d->html_file && (ferror(d->html_file) | fclose(d->html_file)))
        fail(d, KCS_EIO, "cannot write %s/index.html", d->dir);
    if (d->md_file && (ferror(d->md_file) | fclose(d->md_file)))
        fail(d, KCS_EIO, "cannot write %s/report.md", d->dir);
    d->html_file = d->md_file = NULL;
    return d->status;
}

int rdoc_stopped(rdoc *d)
{
    /* Either stop mechanism (report.h's option, error.h's process-wide flag). */
    if ((d->stop && *d->stop) || kcs_stop_requested())
        fail(d, KCS_ERROR, "interrupted");
    return d->status != KCS_OK;
}

void rdoc_heading(rdoc *d, int level, const char *id, const char *fmt, ...)
{
    rdoc_stopped(d);
    char text[512];
    KCS_FORMAT_ARGS(text, sizeof text, fmt);
    note_heading(d, level, id, text, 1);
    fprintf(d->html, "<h%d id=\"%s\">", level, id);
    html_text(d->html, text);
    fprintf(d->html, "</h%d>\n", level);
    fprintf(d->md, "%.*s ", level, "######");
    md_text(d->md, text, 0);
    fputs("\n\n", d->md);
}

void rdoc_para(rdoc *d, const char *fmt, ...)
{
    char text[4096];
    KCS_FORMAT_ARGS(text, sizeof text, fmt);
    fputs("<p>", d->html);
    html_text(d->html, text);
    fputs("</p>\n", d->html);
    md_text(d->md, text, 0);
    fputs("\n\n", d->md);
}

void rdoc_callout(rdoc *d, const char *kind, const char *fmt, ...)
{
    char text[4096];
    KCS_FORMAT_ARGS(text, sizeof text, fmt);
    fprintf(d->html, "<p class=\"%s\">", kind);
    html_text(d->html, text);
    fputs("</p>\n", d->html);
    const char *tag = strcmp(kind, "fail") == 0 ? "FAIL" : strcmp(kind, "pass") == 0 ? "PASS" : "NOTE";
    fprintf(d->md, "> **%s:** ", tag);
    md_text(d->md, text, 0);
    fputs("\n\n", d->md);
}

void rdoc_list_item(rdoc *d, const char *fmt, ...)
{
    char text[2048];
    KCS_FORMAT_ARGS(text, sizeof text, fmt);
    if (!d->in_list)
        fputs("<ul>\n", d->html);
    d->in_list = 1;
    fputs("<li>", d->html);
    html_text(d->html, text);
    fputs("</li>\n", d->html);
    fputs("- ", d->md);
    md_text(d->md, text, 0);
    fputs("\n", d->md);
}

void rdoc_list_end(rdoc *d)
{
    if (d->in_list)
        fputs("</ul>\n", d->html);
    d->in_list = 0;
    fputs("\n", d->md);
}

/* One table row's @p n cells in both documents: <@p tag> in HTML, "| a | b |" in Markdown. */
static void cells_of(rdoc *d, const char *tag, const char *const *cells, int n)
{
    fputs("|", d->md);
    for (int i = 0; i < n; i++) {
        fprintf(d->html, "<%s>", tag);
        html_text(d->html, cells[i]);
        fprintf(d->html, "</%s>", tag);
        fputc(' ', d->md);
        md_cell(d->md, cells[i]);
        fputs(" |", d->md);
    }
}

void rdoc_table_begin(rdoc *d, int ncols, const char *const *header)
{
    d->table_cols = ncols;
    fputs("<table>\n<thead><tr>", d->html);
    cells_of(d, "th", header, ncols);
    fputs("</tr></thead>\n<tbody>\n", d->html);
    fputs("\n|", d->md);
    for (int i = 0; i < ncols; i++)
        fputs(i == 0 ? ":---|" : "---:|", d->md);
    fputs("\n", d->md);
}

void rdoc_table_row(rdoc *d, const char *const *cells)
{
    fputs("<tr>", d->html);
    cells_of(d, "td", cells, d->table_cols);
    fputs("</tr>\n", d->html);
    fputs("\n", d->md);
}

void rdoc_table_end(rdoc *d)
{
    fputs("</tbody>\n</table>\n", d->html);
    fputs("\n", d->md);
}

const char *rfmt(char *buf, size_t size, double v, int sig)
{
    if (!isfinite(v))
        snprintf(buf, size, "n/a");
    else
        snprintf(buf, size, "%.*g", sig, v == 0.0 ? 0.0 : v); /* no "-0" */
    return buf;
}

const char *rdiff(char *buf, size_t size, double x0, double x1)
{
    double d = x1 - x0;
    if (isfinite(d) && d != 0.0 && fabs(d) <= 1e-9 * fmax(fabs(x0), fabs(x1))) {
        snprintf(buf, size, "~0");
        return buf;
    }
    return rfmt(buf, size, d, 4);
}

static void csv_num(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.7g", v);
}

static FILE *data_file(rdoc *d, const char *id, const char *ext)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/data/%s.%s", d->dir, id, ext);
    FILE *f = fopen(path, "w");
    if (!f)
        fail(d, KCS_EIO, "cannot write %s", path);
    return f;
}

static void close_data(rdoc *d, FILE *f, const char *id)
{
    if (f && (ferror(f) | fclose(f)))
        fail(d, KCS_EIO, "cannot write the data of figure %s", id);
}

/* The end of a figure's data: the JSON's series array and object, then both files. */
static void close_series(rdoc *d, kcs_json *j, FILE *csv, FILE *js, const char *id)
{
    kcs_json_end_array(j);
    kcs_json_end_object(j);
    kcs_json_finish(j);
    close_data(d, csv, id);
    close_data(d, js, id);
}

/* The start of a figure's JSON: its id, title and x label. */
static void begin_series(kcs_json *j, FILE *js, const char *id, const char *title,
                         const char *xlabel)
{
    kcs_json_init(j, js, KCS_JSON_COMPACT, 9);
    kcs_json_begin_object(j);
    kcs_json_kv_str(j, "id", id);
    kcs_json_kv_str(j, "title", title);
    kcs_json_kv_str(j, "xlabel", xlabel);
}

/* Both data files of a figure, or neither (1 when open). */
static int open_data(rdoc *d, const char *id, FILE **csv, FILE **js)
{
    *csv = data_file(d, id, "csv");
    *js = data_file(d, id, "json");
    if (*csv && *js)
        return 1;
    if (*csv)
        fclose(*csv);
    if (*js)
        fclose(*js);
    return 0;
}

/* 1 when every series of @p p has the same abscissae (one x column serves them all). */
static int shared_x(const kcs_plot *p)
{
    for (size_t s = 1; s < p->n_series; s++) {
        const kcs_plot_series *a = &p->series[0], *b = &p->series[s];
        if (a->n != b->n)
            return 0;
        for (size_t i = 0; i < a->n; i++)
            if (!(a->x[i] == b->x[i]) && !(isnan(a->x[i]) && isnan(b->x[i])))
                return 0;
    }
    return 1;
}

/* A CSV column header: "LABEL: AXIS", or the axis label alone for an unnamed series. */
static void csv_head(FILE *csv, const char *label, const char *axis)
{
    char col[512];
    snprintf(col, sizeof col, "%s%s%s", label && *label ? label : "", label && *label ? ": " : "",
             axis ? axis : "");
    kcs_csv_str(csv, col);
}

/* The CSV in wide form: the x column and one column per series when the series share
 * their abscissae, else an x and a y column per series (the shorter ones padded empty). */
static void write_line_csv(FILE *csv, const kcs_plot *p)
{
    int shared = shared_x(p);
    size_t rows = 0;
    for (size_t s = 0; s < p->n_series; s++) {
        rows = p->series[s].n > rows ? p->series[s].n : rows;
        if (s || !shared) {
            if (s)
                fputc(',', csv);
            if (!shared) {
                csv_head(csv, p->series[s].label, p->xlabel);
                fputc(',', csv);
            }
        } else {
            kcs_csv_str(csv, p->xlabel);
            fputc(',', csv);
        }
        csv_head(csv, p->series[s].label, p->ylabel);
    }
    fputc('\n', csv);
    for (size_t i = 0; i < rows; i++) {
        for (size_t s = 0; s < p->n_series; s++) {
            const kcs_plot_series *sr = &p->series[s];
            if (s)
                fputc(',', csv);
            if (!shared || s == 0) {
                if (i < sr->n)
                    csv_num(csv, sr->x[i]);
                fputc(',', csv);
            }
            if (i < sr->n)
                csv_num(csv, sr->y[i]);
        }
        fputc('\n', csv);
    }
}

static void write_line_series(rdoc *d, const char *id, const kcs_plot *p)
{
    FILE *csv, *js;
    if (!open_data(d, id, &csv, &js))
        return;
    write_line_csv(csv, p);
    kcs_json j;
    begin_series(&j, js, id, p->title, p->xlabel);
    kcs_json_kv_str(&j, "ylabel", p->ylabel);
    kcs_json_key(&j, "series");
    kcs_json_begin_array_rows(&j);
    for (size_t s = 0; s < p->n_series; s++) {
        const kcs_plot_series *sr = &p->series[s];
        kcs_json_begin_object(&j);
        kcs_json_kv_str(&j, "label", sr->label ? sr->label : "");
        kcs_json_kv_num_array(&j, "x", sr->x, sr->n);
        kcs_json_kv_num_array(&j, "y", sr->y, sr->n);
        kcs_json_end_object(&j);
    }
    close_series(d, &j, csv, js, id);
}

static void write_bar_series(rdoc *d, const char *id, const kcs_bar_chart *c)
{
    FILE *csv, *js;
    if (!open_data(d, id, &csv, &js))
        return;
    fputs("category", csv);
    for (size_t g = 0; g < c->n_groups; g++) {
        char col[256];
        if (c->start[g]) {
            snprintf(col, sizeof col, "%s start (%s)", c->group_label[g], c->xlabel);
            fputc(',', csv);
            kcs_csv_str(csv, col);
        }
        snprintf(col, sizeof col, "%s%s (%s)", c->group_label[g], c->start[g] ? " end" : "",
                 c->xlabel);
        fputc(',', csv);
        kcs_csv_str(csv, col);
    }
    fputc('\n', csv);
    for (size_t i = 0; i < c->n_cats; i++) {
        kcs_csv_str(csv, c->cats[i]);
        for (size_t g = 0; g < c->n_groups; g++) {
            if (c->start[g]) {
                fputc(',', csv);
                csv_num(csv, c->start[g][i]);
            }
            fputc(',', csv);
            csv_num(csv, c->end[g][i]);
        }
        fputc('\n', csv);
    }
    kcs_json j;
    begin_series(&j, js, id, c->title, c->xlabel);
    kcs_json_kv_str_array(&j, "categories", c->cats, c->n_cats);
    kcs_json_key(&j, "groups");
    kcs_json_begin_array_rows(&j);
    for (size_t g = 0; g < c->n_groups; g++) {
        kcs_json_begin_object(&j);
        kcs_json_kv_str(&j, "label", c->group_label[g]);
        if (c->start[g])
            kcs_json_kv_num_array(&j, "start", c->start[g], c->n_cats);
        kcs_json_kv_num_array(&j, "end", c->end[g], c->n_cats);
        kcs_json_end_object(&j);
    }
    close_series(d, &j, csv, js, id);
}

/* Copy plots/ID.svg into the page from its <svg> element on. */
static void inline_svg(rdoc *d, const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        fail(d, KCS_EIO, "cannot read back %s", path);
        return;
    }
    char buf[8192];
    size_t n;
    int started = 0;
    while ((n = fread(buf, 1, sizeof buf - 1, f)) > 0) {
        buf[n] = '\0';
        const char *p = buf;
        if (!started) {
            p = strstr(buf, "<svg");
            if (!p)
                continue;
            started = 1;
        }
        fwrite(p, 1, n - (size_t)(p - buf), d->html);
    }
    fclose(f);
    if (!started)
        fail(d, KCS_EIO, "%s holds no SVG", path);
}

static void figure_end(rdoc *d, const char *id, const char *svg, const char *caption)
{
    d->n_figures++;
    fprintf(d->html, "<figure id=\"fig-%s\">\n", id);
    inline_svg(d, svg);
    fprintf(d->html, "<figcaption>Figure %zu: ", d->n_figures);
    html_text(d->html, caption);
    fprintf(d->html, " Data: <a href=\"data/%s.csv\">CSV</a>, <a href=\"data/%s.json\">JSON</a>."
                     "</figcaption>\n</figure>\n", id, id);
    fputs("![", d->md);
    md_text(d->md, caption, 0);
    fprintf(d->md, "](plots/%s.svg)\n\n*Figure %zu: ", id, d->n_figures);
    md_text(d->md, caption, 0);
    fprintf(d->md, "* Data: [CSV](data/%s.csv), [JSON](data/%s.json).\n\n", id, id);
}

/* One chart: a line chart @p p or a bar chart @p c. */
static void figure(rdoc *d, const char *id, const kcs_plot *p, const kcs_bar_chart *c,
                   const char *caption)
{
    if (rdoc_stopped(d))
        return;
    char svg[4096];
    snprintf(svg, sizeof svg, "%s/plots/%s.svg", d->dir, id);
    int rc = p ? kcs_plot_lines_svg(svg, p, d->err) : kcs_plot_bars_svg(svg, c, d->err);
    if (rc) {
        d->status = rc;
        return;
    }
    if (p)
        write_line_series(d, id, p);
    else
        write_bar_series(d, id, c);
    figure_end(d, id, svg, caption);
}

void rdoc_figure(rdoc *d, const char *id, const kcs_plot *p, const char *caption)
{
    figure(d, id, p, NULL, caption);
}

void rdoc_bars(rdoc *d, const char *id, const kcs_bar_chart *c, const char *caption)
{
    figure(d, id, NULL, c, caption);
}
