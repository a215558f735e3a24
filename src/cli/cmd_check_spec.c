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

int cmd_check_spec(int argc, char **argv)
{
    const char *file = NULL;
    int as_json = 0, strict = 0;
    enum { O_STRICT = CLI_OPT_OWN };
    static const struct option options[] = {
        {"help", no_argument, NULL, 'h'},
        {"strict", no_argument, NULL, O_STRICT},
        {"format", required_argument, NULL, CLI_OPT_FORMAT},
        {0},
    };
    cli_args a;
    cli_args_init(&a, "check-spec", argc, argv, options, help);
    const char *val;
    for (int id; (id = cli_next(&a, &val)) != 0;) {
        switch (id) {
        case 'h': fputs(help, stdout); return EXIT_OK;
        case O_STRICT: strict = 1; break;
        case CLI_OPT_FORMAT:
            if (strcmp(val, "json") != 0 && strcmp(val, "text") != 0) {
                cli_usage_error("check-spec", "unknown format '%s' (text or json)", val);
                return EXIT_USAGE;
            }
            as_json = strcmp(val, "json") == 0;
            break;
        case CLI_ARG:
            if (file) {
                cli_usage_error("check-spec", "more than one spec file ('%s', '%s')", file, val);
                return EXIT_USAGE;
            }
            file = val;
            break;
        case '?': cli_usage_error("check-spec", "unknown option '%s'", a.token); return EXIT_USAGE;
        default: return EXIT_USAGE;
        }
    }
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
    return rc == KCS_OK ? EXIT_OK : cli_exit_for(rc);
}
