/* SPDX-License-Identifier: MIT */
/* kcsteer check-spec: validate a target spec and its base design, reporting every problem. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char help[] =
    "usage: kcsteer check-spec SPEC [--strict] [--format text|json]\n"
    "\n"
    "Load and validate a target spec (docs/spec-format.md): its base design, the free\n"
    "parameters and their bounds, the targets and the objective. Every problem is\n"
    "printed to stderr as FILE:LINE:COLUMN: error: MESSAGE, the base design's own\n"
    "problems pointing into the design file. Values of the base design outside the range\n"
    "seen on production vehicles are warnings (see kcsteer check --help); --strict makes\n"
    "them errors.\n"
    "\n"
    "Exit status 0 when the spec is valid, 1 when it is not (or, with --strict, when its\n"
    "base design has a warning).\n";

/* The one spec file. */
static int read_file(const char *cmd, const cli_opt *o, const char *val)
{
    const char **file = o->dest;
    if (*file) {
        cli_usage_error(cmd, "more than one spec file ('%s', '%s')", *file, val);
        return -1;
    }
    *file = val;
    return 0;
}

int cmd_check_spec(int argc, char **argv)
{
    const char *file = NULL;
    int as_json = 0, strict = 0;
    const char *const formats[] = {"text", "json", NULL};
    const cli_opt opts[] = {
        {.name = "strict", .kind = CLI_FLAG, .dest = &strict},
        {.name = "format", .kind = CLI_NAME, .dest = &as_json, .names = formats,
         .why = "unknown format '%s' (text or json)"},
        {.kind = CLI_ARGS, .dest = &file, .call = read_file},
        {0},
    };
    int parsed = cli_parse("check-spec", argc, argv, opts, help, NULL);
    if (parsed >= 0)
        return parsed;
    if (!file) {
        cli_usage_error("check-spec", "no spec file given");
        return EXIT_USAGE;
    }
    kcs_diag_list diags, warnings;
    kcs_diag_init(&diags);
    kcs_diag_init(&warnings);
    kcs_spec *spec = NULL;
    int rc = kcs_spec_load_file(&spec, file, &diags);
    for (size_t i = 0; i < diags.count; i++)
        cli_print_error(&diags.items[i]);
    if (diags.dropped)
        fprintf(stderr, "%s: note: %zu more problems not shown\n", file, diags.dropped);
    if (rc == KCS_OK) {
        kcs_design_warnings(&warnings, spec->base);
        if (cli_print_warnings(spec->base, strict) && strict)
            rc = KCS_ERANGE;
    }
    int as_errors = strict && warnings.count;
    if (as_json)
        cli_write_diag_json(stdout, file, rc == KCS_OK, as_errors ? &warnings : &diags,
                            as_errors ? NULL : &warnings);
    else if (rc == KCS_OK)
        printf("%s: ok: %zu free parameters, %zu targets\n", file, spec->n_free, spec->n_targets);
    kcs_spec_free(spec);
    kcs_diag_dispose(&diags);
    kcs_diag_dispose(&warnings);
    if (fflush(stdout) != 0)
        return EXIT_IO;
    return rc == KCS_OK ? EXIT_OK : cli_exit_for_input(rc);
}
