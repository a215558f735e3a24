/* SPDX-License-Identifier: MIT */
/* kcsteer schema: the design-file key reference, from the library's schema table. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char help[] =
    "usage: kcsteer schema [--plausible] [--format text|json|md]\n"
    "\n"
    "Print every design-file key with its default unit (the unit of a bare number),\n"
    "the SI unit it is stored in, its valid range, its default and its meaning.\n"
    "docs/design-format.md's key reference is this command's --format md output.\n"
    "\n"
    "--plausible prints instead the ranges seen on production vehicles, outside which a\n"
    "value is a warning (docs/design-format.md \"Plausible ranges\"), with their sources.\n";

static void md_cell(const char *s)
{
    for (; *s; s++) {
        if (*s == '|')
            fputs("\\|", stdout);
        else
            fputc(*s, stdout);
    }
}

/* The key of a plausible range as written in a design: "front.track, rear.track". */
static void plausible_key(char *buf, size_t size, const kcs_plausible_info *p)
{
    if (p->per_axle)
        snprintf(buf, size, "front.%s, rear.%s", p->key, p->key);
    else
        snprintf(buf, size, "%s", p->key);
}

/* Row @p i of the plausible ranges in format @p fmt (JSON into @p j). */
static void plausible_row(out_format fmt, json *j, size_t i)
{
    kcs_plausible_info p;
    char key[160];
    kcs_design_plausible_range(&p, i);
    if (fmt == FMT_JSON) {
        json_begin_object(j);
        json_kv_str(j, "key", p.key);
        json_kv_bool(j, "per_axle", p.per_axle);
        json_kv_str(j, "form", p.form);
        json_kv_str(j, "unit", p.unit);
        json_kv_num(j, "low", p.lo);
        json_kv_num(j, "high", p.hi);
        json_kv_str(j, "typical", p.typical);
        json_kv_str(j, "source", p.source);
        json_end_object(j);
        return;
    }
    const char *open = p.form[0] ? " (" : "", *close = p.form[0] ? ")" : "";
    const char *space = p.unit[0] ? " " : "";
    if (fmt == FMT_MD) {
        if (p.per_axle)
            snprintf(key, sizeof key, "`front.%s`, `rear.%s`", p.key, p.key);
        else
            snprintf(key, sizeof key, "`%s`", p.key);
        printf("| %s%s%s%s | %g to %g%s%s | ", key, open, p.form, close, p.lo, p.hi, space,
               p.unit);
        md_cell(p.typical);
        fputs(" | ", stdout);
        md_cell(p.source);
        puts(" |");
        return;
    }
    plausible_key(key, sizeof key, &p);
    printf("%s%s%s%s: %g..%g%s%s\n    typical %s; %s\n", key, open, p.form, close, p.lo, p.hi,
           space, p.unit, p.typical, p.source);
}

/* Row @p i of the design-file keys in format @p fmt (JSON into @p j). */
static void field_row(out_format fmt, json *j, size_t i)
{
    kcs_field_info fi;
    kcs_design_field(&fi, i);
    if (fmt == FMT_JSON) {
        const char *const kv[][2] = {
            {"key", fi.path},        {"type", fi.type},         {"default_unit", fi.default_unit},
            {"si_unit", fi.si_unit}, {"range", fi.range},       {"default", fi.default_value},
            {"meaning", fi.doc},
        };
        json_begin_object(j);
        for (size_t k = 0; k < sizeof kv / sizeof kv[0]; k++)
            json_kv_str(j, kv[k][0], kv[k][1]);
        json_end_object(j);
        return;
    }
    if (fmt == FMT_MD) {
        int numeric = strcmp(fi.type, "text") != 0 && strcmp(fi.type, "boolean") != 0;
        const char *unit = !numeric ? "-" : fi.default_unit[0] ? fi.default_unit : "1 (dimensionless)";
        const char *cells[] = {fi.path, unit, numeric ? fi.si_unit : fi.type, fi.range,
                               fi.default_value, fi.doc};
        for (size_t k = 0; k < 6; k++) {
            fputs(k ? " | " : "| ", stdout);
            if (k == 0)
                fputc('`', stdout);
            md_cell(cells[k]);
            if (k == 0)
                fputc('`', stdout);
        }
        puts(" |");
        return;
    }
    printf("%-44s %-12s %s\n    %s; default %s\n", fi.path,
           fi.default_unit[0] ? fi.default_unit : "1", fi.range, fi.doc, fi.default_value);
}

/* A listing of @p n rows to stdout: a JSON array, a Markdown table under @p md_head, or
 * text. */
static int print_rows(out_format fmt, size_t n, const char *md_head, const char *md_rule,
                      void (*row)(out_format, json *, size_t))
{
    json j = {0}; /* used by the JSON rows only */
    if (fmt == FMT_JSON) {
        json_init(&j, stdout);
        json_begin_array(&j);
    } else if (fmt == FMT_MD) {
        puts(md_head);
        puts(md_rule);
    }
    for (size_t i = 0; i < n; i++)
        row(fmt, &j, i);
    if (fmt == FMT_JSON) {
        json_close(&j, "]");
    }
    return fflush(stdout) == 0 ? EXIT_OK : EXIT_IO;
}

int cmd_schema(int argc, char **argv)
{
    int plausible = 0;
    int format = 0;
    const char *const formats[] = {"text", "json", "md", NULL};
    const out_format fmts[] = {FMT_TEXT, FMT_JSON, FMT_MD};
    const cli_opt opts[] = {
        {.name = "plausible", .kind = CLI_FLAG, .dest = &plausible},
        {.name = "format", .kind = CLI_NAME, .dest = &format, .names = formats,
         .why = "unknown format '%s' (text, json or md)"},
        {.kind = CLI_ARGS, .why = "unknown argument '%s'"},
        {0},
    };
    int parsed = cli_parse("schema", argc, argv, opts, help, NULL);
    if (parsed >= 0)
        return parsed;
    const out_format fmt = fmts[format];
    if (plausible)
        return print_rows(fmt, kcs_design_plausible_count(),
                          "| key | plausible range | typical production values | source |",
                          "|---|---|---|---|", plausible_row);
    return print_rows(fmt, kcs_design_field_count(),
                      "| key | bare number means | stored as (SI) | valid range | default | meaning |",
                      "|---|---|---|---|---|---|", field_row);
}
