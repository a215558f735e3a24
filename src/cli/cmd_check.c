/* SPDX-License-Identifier: MIT */
/* kcsteer check: validate a design file, reporting every problem found. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char help[] =
    "usage: kcsteer check FILE [--strict] [--format text|json]\n"
    "\n"
    "Load and validate a design file (docs/design-format.md). Every problem is printed\n"
    "to stderr as FILE:LINE:COLUMN: error: MESSAGE; a YAML syntax error ends the parse,\n"
    "all schema and range problems after it are reported in the same run.\n"
    "\n"
    "A valid design may still hold values outside the range seen on production vehicles\n"
    "(docs/design-format.md, \"Plausible ranges\"): each is printed as\n"
    "FILE:LINE:COLUMN: warning: MESSAGE, by this and every command that loads the design,\n"
    "and changes no result. --strict makes them errors.\n"
    "\n"
    "Exit status 0 when the design is valid, 1 when it is not (or, with --strict, when\n"
    "it has a warning).\n";

int cmd_check(int argc, char **argv)
{
    common_opts c = {FMT_TEXT, NULL, NULL};
    int strict = 0;
    const cli_opt opts[] = {{.name = "strict", .kind = CLI_FLAG, .dest = &strict}, {0}};
    int parsed = cli_parse_design("check", argc, argv, opts, help, &c);
    if (parsed >= 0)
        return parsed;
    kcs_diag_list diags, warnings;
    kcs_diag_init(&diags);
    kcs_diag_init(&warnings);
    kcs_design *d = NULL;
    int rc = kcs_design_load_file(&d, c.file, &diags);
    if (rc == KCS_EINTR) { /* not a finding: nothing is printed but that */
        kcs_design_free(d);
        kcs_diag_dispose(&diags);
        return cli_exit_for(rc);
    }
    if (rc == KCS_OK)
        rc = kcs_design_check_analysable(d, &diags);
    for (size_t i = 0; i < diags.count; i++)
        cli_print_error(&diags.items[i]);
    if (diags.dropped)
        fprintf(stderr, "%s: note: %zu more problems not shown\n", c.file, diags.dropped);
    if (rc == KCS_OK) {
        kcs_design_warnings(&warnings, d);
        if (cli_print_warnings(d, strict) && strict)
            rc = KCS_ERANGE;
    }
    /* -o is honoured like everywhere else (it was silently ignored). */
    cli_note_input(c.file, "input design");
    out_stream o;
    if (out_open(&o, c.output)) {
        kcs_design_free(d);
        kcs_diag_dispose(&diags);
        kcs_diag_dispose(&warnings);
        return EXIT_IO;
    }
    if (c.format == FMT_JSON) {
        int as_errors = strict && warnings.count;
        cli_write_diag_json(o.f, c.file, rc == KCS_OK, as_errors ? &warnings : &diags,
                            as_errors ? NULL : &warnings);
    } else if (rc == KCS_OK) {
        const kcs_vehicle *v = kcs_design_vehicle(d);
        fprintf(o.f, "%s: ok: '%s', %.1f kg, wheelbase %.3f m\n", c.file, kcs_design_name(d),
                v->mass_kg, kcs_vehicle_wheelbase(v));
        cli_kc_sources_text(o.f, d);
    }
    kcs_design_free(d);
    kcs_diag_dispose(&diags);
    kcs_diag_dispose(&warnings);
    /* An invalid design in text form has no output: no file is made or replaced. */
    int status = out_close(&o, c.format == FMT_JSON || rc == KCS_OK);
    if (status != EXIT_OK)
        return status;
    return rc == KCS_OK ? EXIT_OK : cli_exit_for_input(rc);
}
