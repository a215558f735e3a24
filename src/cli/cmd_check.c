/* SPDX-License-Identifier: MIT */
/* kcsteer check: validate a design file, reporting every problem found. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char help[] =
    "usage: kcsteer check FILE [--format text|json]\n"
    "\n"
    "Load and validate a design file (docs/design-format.md). Every problem is printed\n"
    "to stderr as FILE:LINE:COLUMN: error: MESSAGE; a YAML syntax error ends the parse,\n"
    "all schema and range problems after it are reported in the same run.\n"
    "\n"
    "Exit status 0 when the design is valid, 1 when it is not.\n";

int cmd_check(int argc, char **argv)
{
    common_opts c = {FMT_TEXT, NULL, NULL};
    for (int i = 1; i < argc; i++) {
        int r = common_option_or_exit(argc, argv, &i, &c, "check", help);
        if (r >= 0)
            return r;
    }
    if (common_finish(&c, "check"))
        return EXIT_USAGE;
    static kcs_diag_list diags;
    kcs_diag_init(&diags);
    kcs_design *d = NULL;
    int rc = kcs_design_load_file(&d, c.file, &diags);
    if (rc == KCS_EINTR) { /* not a finding: nothing is printed but that */
        kcs_design_free(d);
        return cli_exit_for(rc);
    }
    for (size_t i = 0; i < diags.count; i++)
        cli_print_error(&diags.items[i]);
    if (diags.dropped)
        fprintf(stderr, "%s: note: %zu more problems not shown\n", c.file, diags.dropped);
    if (c.format == FMT_JSON) {
        cli_write_diag_json(stdout, c.file, rc == KCS_OK, &diags);
    } else if (rc == KCS_OK) {
        const kcs_vehicle *v = kcs_design_vehicle(d);
        printf("%s: ok: '%s', %.1f kg, wheelbase %.3f m\n", c.file, kcs_design_name(d), v->mass_kg,
               kcs_vehicle_wheelbase(v));
    }
    kcs_design_free(d);
    if (fflush(stdout) != 0)
        return EXIT_IO;
    return rc == KCS_OK ? EXIT_OK : cli_exit_for(rc);
}
