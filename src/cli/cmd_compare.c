/* SPDX-License-Identifier: MIT */
/* kcsteer compare: budgets and metrics of several designs side by side, with differences. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "values.h"

static const char help[] =
    "usage: kcsteer compare A.yaml B.yaml [C.yaml ...] [--ay G] [--speed V]\n"
    "                       [--format text|json|csv|md] [-o FILE]\n"
    "\n"
    "The understeer budgets and every metric of two or more designs side by side, row by\n"
    "row, with each design's difference from the first (the reference): d = B - A.\n"
    "Rows: every budget row of the front axle (front.tyre, ..., front.steering_compliance)\n"
    "and of the rear axle, in deg/g; Df, Dr and K = Df - Dr in deg/g; then every metric of\n"
    "docs/metrics.md in the unit its name states (characteristic_speed_mps in m/s). A\n"
    "metric that does not exist for a design (the critical speed of an understeering car,\n"
    "on-centre metrics without a steering system) is n/a (JSON null), and so is its\n"
    "difference.\n"
    "\n"
    "Sign convention: K > 0 is understeer; steer out of the turn is positive on both axles.\n"
    "\n"
    "Options:\n"
    "  --ay G        reference lateral acceleration of the budget, g by default (0)\n"
    "  --speed V     forward speed of the speed-dependent metrics, with its unit (100 km/h)\n"
    "  --format F    text (default), json, csv or md (a Markdown table)\n"
    "  -o FILE       write to FILE (atomically) instead of standard output\n";

#define MAX_FILES 16

typedef struct ctx {
    const kcs_compare_result *r;
    kcs_design **d;
    const char **files;
    size_t n;
} ctx;

static void fmt_num(char *buf, size_t size, double x, int sign)
{
    if (!isfinite(x))
        snprintf(buf, size, "n/a");
    else if (sign && x != 0.0)
        snprintf(buf, size, "%+.6g", x);
    else if (sign)
        snprintf(buf, size, "0");
    else
        snprintf(buf, size, "%.6g", x);
}

static const char *unit_or_1(const char *u)
{
    return u[0] ? u : "1";
}

/* The value cells, then the difference cells, of one row: right-aligned columns of the
 * text table, or Markdown cells. */
static void write_cells(FILE *f, const kcs_compare_row *row, size_t n, int md)
{
    char b[32];
    for (size_t i = 0; i < 2 * n - 1; i++) {
        int diff = i >= n;
        fmt_num(b, sizeof b, diff ? row->diffs[i - n + 1] : row->values[i], diff);
        if (md)
            fprintf(f, " %s |", b);
        else
            fprintf(f, " %12s", b);
    }
    fputc('\n', f);
}

static void write_text(FILE *f, const void *p)
{
    const ctx *c = p;
    const kcs_compare_result *r = c->r;
    fprintf(f, "Comparison at a reference lateral acceleration of %.3f g and %.2f m/s (%.1f km/h)\n",
            r->ay_mps2 / MPS2_PER_G, r->speed_mps, r->speed_mps * 3.6);
    for (size_t i = 0; i < c->n; i++)
        fprintf(f, "  [%c] %s (%s)%s\n", (int)('A' + i), kcs_design_name(c->d[i]), c->files[i],
                i == 0 ? ": the reference" : "");
    fprintf(f, "Differences from A: d = X - A. K > 0 understeer; steer out of the turn positive.\n\n");
    fprintf(f, "%-42s %-12s", "quantity", "unit");
    for (size_t i = 0; i < c->n; i++)
        fprintf(f, " %12c", (int)('A' + i));
    for (size_t i = 1; i < c->n; i++)
        fprintf(f, "       d %c-A", (int)('A' + i));
    fputc('\n', f);
    for (size_t k = 0; k < r->n_rows; k++) {
        const kcs_compare_row *row = &r->rows[k];
        if (k == 2 * (size_t)KCS_ROW_COUNT || k == 2 * (size_t)KCS_ROW_COUNT + 3)
            fputc('\n', f);
        fprintf(f, "%-42s %-12s", row->name, unit_or_1(row->unit));
        write_cells(f, row, c->n, 0);
    }
    for (size_t i = 0; i < c->n; i++)
        if (kcs_design_kc_source_count(c->d[i])) {
            fprintf(f, "\n[%c] ", (int)('A' + i));
            cli_kc_sources_text(f, c->d[i]);
        }
}

static void write_md(FILE *f, const void *p)
{
    const ctx *c = p;
    const kcs_compare_result *r = c->r;
    fprintf(f, "Comparison at a reference lateral acceleration of %.3f g and %.2f m/s. "
               "Differences from A: d = X - A; n/a where a quantity does not exist.\n\n",
            r->ay_mps2 / MPS2_PER_G, r->speed_mps);
    for (size_t i = 0; i < c->n; i++)
        fprintf(f, "- %c: %s (`%s`)\n", (int)('A' + i), kcs_design_name(c->d[i]), c->files[i]);
    fputs("\n| quantity | unit |", f);
    for (size_t i = 0; i < c->n; i++)
        fprintf(f, " %c |", (int)('A' + i));
    for (size_t i = 1; i < c->n; i++)
        fprintf(f, " d %c-A |", (int)('A' + i));
    fputs("\n|---|---|", f);
    for (size_t i = 0; i < 2 * c->n - 1; i++)
        fputs("---:|", f);
    fputc('\n', f);
    for (size_t k = 0; k < r->n_rows; k++) {
        const kcs_compare_row *row = &r->rows[k];
        fprintf(f, "| %s | %s |", row->name, unit_or_1(row->unit));
        write_cells(f, row, c->n, 1);
    }
}

static const char *kind_name(kcs_compare_kind k)
{
    switch (k) {
    case KCS_COMPARE_FRONT_ROW: return "front_budget_row";
    case KCS_COMPARE_REAR_ROW: return "rear_budget_row";
    case KCS_COMPARE_TOTAL: return "total";
    default: return "metric";
    }
}

static void write_json(FILE *f, const void *p)
{
    const ctx *c = p;
    const kcs_compare_result *r = c->r;
    json j;
    json_open(&j, f);
    json_kv_num(&j, "reference_ay_g", r->ay_mps2 / MPS2_PER_G);
    json_kv_num(&j, "speed_mps", r->speed_mps);
    json_kv_begin_array(&j, "designs");
    for (size_t i = 0; i < c->n; i++) {
        json_begin_object(&j);
        json_kv_str(&j, "design", kcs_design_name(c->d[i]));
        json_kv_str(&j, "file", c->files[i]);
        cli_kc_sources_json(&j, c->d[i]);
        json_end_object(&j);
    }
    json_end_array(&j);
    json_kv_begin_array(&j, "rows");
    for (size_t k = 0; k < r->n_rows; k++) {
        const kcs_compare_row *row = &r->rows[k];
        json_begin_object(&j);
        json_kv_str(&j, "name", row->name);
        json_kv_str(&j, "unit", row->unit);
        json_kv_str(&j, "kind", kind_name(row->kind));
        json_kv_num_array(&j, "values", row->values, c->n);
        json_kv_num_array(&j, "differences", row->diffs, c->n);
        json_end_object(&j);
    }
    json_close(&j, "]}");
}

static void write_csv(FILE *f, const void *p)
{
    const ctx *c = p;
    const kcs_compare_result *r = c->r;
    fputs("quantity,unit", f);
    for (size_t i = 0; i < c->n; i++) {
        fputc(',', f);
        csv_str(f, c->files[i]);
    }
    for (size_t i = 1; i < c->n; i++) {
        char b[600];
        snprintf(b, sizeof b, "d %s", c->files[i]);
        fputc(',', f);
        csv_str(f, b);
    }
    fputc('\n', f);
    for (size_t k = 0; k < r->n_rows; k++) {
        const kcs_compare_row *row = &r->rows[k];
        csv_str(f, row->name);
        fputc(',', f);
        csv_str(f, row->unit);
        for (size_t i = 0; i < c->n; i++) {
            fputc(',', f);
            csv_num(f, row->values[i]);
        }
        for (size_t i = 1; i < c->n; i++) {
            fputc(',', f);
            csv_num(f, row->diffs[i]);
        }
        fputc('\n', f);
    }
}

int cmd_compare(int argc, char **argv)
{
    static const char cmd[] = "compare";
    common_opts co = {FMT_TEXT, NULL, NULL};
    const char *files[MAX_FILES];
    size_t n = 0;
    kcs_compare_options opt = KCS_COMPARE_OPTIONS_INIT;
    int format = FMT_TEXT;
    const char *const formats[] = {"text", "json", "csv", "md", NULL}; /* out_format's order */
    const cli_opt opts[] = {
        CLI_OPT_AY(&opt.ay_mps2),
        CLI_OPT_SPEED(&opt.speed_mps),
        {.name = "format", .kind = CLI_NAME, .dest = &format, .names = formats,
         .why = "unknown format '%s' (text, json, csv or md)"},
        {.kind = CLI_ARGS, .dest = files, .cap = MAX_FILES, .count = &n,
         .why = "at most %s design files"},
        {0},
    };
    int parsed = cli_parse(cmd, argc, argv, opts, help, &co);
    if (parsed >= 0)
        return parsed;
    co.format = (out_format)format;
    if (n < 2) {
        cli_usage_error(cmd, n ? "needs at least two design files (got one)"
                               : "missing design files (at least two)");
        return EXIT_USAGE;
    }
    kcs_design *d[MAX_FILES] = {0};
    const kcs_vehicle *v[MAX_FILES];
    int status = EXIT_OK;
    for (size_t i = 0; i < n; i++) {
        d[i] = cli_load_design(files[i]);
        if (!d[i])
            status = EXIT_INPUT;
        else
            v[i] = kcs_design_vehicle(d[i]);
    }
    kcs_compare_result r = {0};
    if (status == EXIT_OK) {
        kcs_error e;
        if (kcs_compare_compute(&r, v, n, &opt, &e) != KCS_OK) {
            /* The library's note names the vehicle by position; point at its file, and at the
             * key the error names. */
            size_t bad = 0;
            for (size_t i = 0; i < n; i++) {
                kcs_budget b;
                double speed = opt.speed_mps > 0.0 ? opt.speed_mps : KCS_REFERENCE_SPEED_MPS;
                if (kcs_budget_compute_at(&b, v[i], opt.ay_mps2, speed, NULL) != KCS_OK) {
                    bad = i;
                    break;
                }
            }
            status = cli_analysis_failed(d[bad], &e);
        }
    }
    if (status == EXIT_OK) {
        ctx c = {&r, d, files, n};
        out_writer w = co.format == FMT_JSON ? write_json
                       : co.format == FMT_CSV ? write_csv
                       : co.format == FMT_MD  ? write_md
                                              : write_text;
        status = out_write(co.output, w, &c);
    }
    kcs_compare_result_dispose(&r);
    for (size_t i = 0; i < n; i++)
        kcs_design_free(d[i]);
    return status;
}
