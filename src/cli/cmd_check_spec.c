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
    for (int i = 1; i < argc; i++) {
        if (opt_is_help(argv[i])) {
            fputs(help, stdout);
            return EXIT_OK;
        }
        if (strcmp(argv[i], "--strict") == 0) {
            strict = 1;
            continue;
        }
        const char *val;
        int m = opt_value(argc, argv, &i, "--format", &val, "check-spec");
        if (m < 0)
            return EXIT_USAGE;
        if (m > 0) {
            if (strcmp(val, "json") != 0 && strcmp(val, "text") != 0) {
                cli_usage_error("check-spec", "unknown format '%s' (text or json)", val);
                return EXIT_USAGE;
            }
            as_json = strcmp(val, "json") == 0;
            continue;
        }
        if (argv[i][0] == '-' && argv[i][1] != '\0') {
            cli_usage_error("check-spec", "unknown option '%s'", argv[i]);
            return EXIT_USAGE;
        }
        if (file) {
            cli_usage_error("check-spec", "more than one spec file ('%s', '%s')", file, argv[i]);
            return EXIT_USAGE;
        }
        file = argv[i];
    }
    if (!file) {
        cli_usage_error("check-spec", "no spec file given");
        return EXIT_USAGE;
    }
    static kcs_diag_list diags, warnings; /* ~30 kB each: keep them off the stack */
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
    if (fflush(stdout) != 0)
        return EXIT_IO;
    return rc == KCS_OK ? EXIT_OK : cli_exit_for(rc);
}
