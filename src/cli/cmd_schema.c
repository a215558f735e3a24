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

static int print_plausible(out_format fmt)
{
    size_t n = kcs_design_plausible_count();
    kcs_plausible_info p;
    char key[160];
    if (fmt == FMT_JSON) {
        json j;
        json_init(&j, stdout);
        json_begin_array(&j);
        for (size_t i = 0; i < n; i++) {
            kcs_design_plausible_range(&p, i);
            json_begin_object(&j);
            json_kv_str(&j, "key", p.key);
            json_key(&j, "per_axle");
            json_bool(&j, p.per_axle);
            json_kv_str(&j, "form", p.form);
            json_kv_str(&j, "unit", p.unit);
            json_kv_num(&j, "low", p.lo);
            json_kv_num(&j, "high", p.hi);
            json_kv_str(&j, "typical", p.typical);
            json_kv_str(&j, "source", p.source);
            json_end_object(&j);
        }
        json_end_array(&j);
        json_finish(&j);
    } else if (fmt == FMT_MD) {
        puts("| key | plausible range | typical production values | source |");
        puts("|---|---|---|---|");
        for (size_t i = 0; i < n; i++) {
            kcs_design_plausible_range(&p, i);
            if (p.per_axle)
                snprintf(key, sizeof key, "`front.%s`, `rear.%s`", p.key, p.key);
            else
                snprintf(key, sizeof key, "`%s`", p.key);
            printf("| %s%s%s%s | %g to %g%s%s | ", key, p.form[0] ? " (" : "", p.form,
                   p.form[0] ? ")" : "", p.lo, p.hi, p.unit[0] ? " " : "", p.unit);
            md_cell(p.typical);
            fputs(" | ", stdout);
            md_cell(p.source);
            puts(" |");
        }
    } else {
        for (size_t i = 0; i < n; i++) {
            kcs_design_plausible_range(&p, i);
            plausible_key(key, sizeof key, &p);
            printf("%s%s%s%s: %g..%g%s%s\n    typical %s; %s\n", key, p.form[0] ? " (" : "",
                   p.form, p.form[0] ? ")" : "", p.lo, p.hi, p.unit[0] ? " " : "", p.unit,
                   p.typical, p.source);
        }
    }
    return fflush(stdout) == 0 ? EXIT_OK : EXIT_IO;
}

int cmd_schema(int argc, char **argv)
{
    out_format fmt = FMT_TEXT;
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
    fmt = fmts[format];
    if (plausible)
        return print_plausible(fmt);
    size_t n = kcs_design_field_count();
    kcs_field_info fi;
    if (fmt == FMT_JSON) {
        json j;
        json_init(&j, stdout);
        json_begin_array(&j);
        for (size_t i = 0; i < n; i++) {
            kcs_design_field(&fi, i);
            json_begin_object(&j);
            json_kv_str(&j, "key", fi.path);
            json_kv_str(&j, "type", fi.type);
            json_kv_str(&j, "default_unit", fi.default_unit);
            json_kv_str(&j, "si_unit", fi.si_unit);
            json_kv_str(&j, "range", fi.range);
            json_kv_str(&j, "default", fi.default_value);
            json_kv_str(&j, "meaning", fi.doc);
            json_end_object(&j);
        }
        json_end_array(&j);
        json_finish(&j);
    } else if (fmt == FMT_MD) {
        puts("| key | bare number means | stored as (SI) | valid range | default | meaning |");
        puts("|---|---|---|---|---|---|");
        for (size_t i = 0; i < n; i++) {
            kcs_design_field(&fi, i);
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
        }
    } else {
        for (size_t i = 0; i < n; i++) {
            kcs_design_field(&fi, i);
            printf("%-44s %-12s %s\n    %s; default %s\n", fi.path,
                   fi.default_unit[0] ? fi.default_unit : "1", fi.range, fi.doc, fi.default_value);
        }
    }
    return fflush(stdout) == 0 ? EXIT_OK : EXIT_IO;
}
