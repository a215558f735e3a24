/* SPDX-License-Identifier: MIT */
/* kcsteer command line: the subcommand table and exit statuses. */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} command;

static const command commands[] = {
    {"check", cmd_check, "validate a design file and report every problem"},
    {"check-spec", cmd_check_spec, "validate a target spec (specs/*.yaml) and its base design"},
    {"optimise", cmd_optimise, "meet a spec's targets with the least change (Ipopt), or show the conflicts"},
    {"explore", cmd_explore, "grids, Sobol, LHS and tolerance Monte Carlo over a spec's free parameters"},
    {"report", cmd_report, "a target-setting report (HTML, Markdown, plots, data) of a design or spec"},
    {"budget", cmd_budget, "the understeer budget: Df, Dr, K and every contribution"},
    {"trim", cmd_trim, "a steady-state turn of the 2-DOF model"},
    {"dynamics", cmd_dynamics, "eigenvalues, frequencies, damping and gains at speeds"},
    {"response", cmd_response, "frequency response and step-steer response at a speed"},
    {"roll", cmd_roll, "roll stiffness, distribution, roll gradient and load transfer"},
    {"sweep", cmd_sweep, "nonlinear steady-state cornering from 0 g to the limit (ISO 4138 tests)"},
    {"gg", cmd_gg, "the g-g diagram: combined ax-ay limit in each direction, and which axle limits"},
    {"steering", cmd_steering, "the steering-system curves: assist, forces, torques vs ay"},
    {"oncentre", cmd_oncentre, "on-centre steering feel: sensitivity, torque gradients, weave"},
    {"sensitivity", cmd_sensitivity, "derivative, elasticity and swing of the metrics per design parameter"},
    {"identify", cmd_identify, "K, Df, Dr and the linear range from a steady-state vehicle test (CSV)"},
    {"compare", cmd_compare, "budgets and metrics of several designs side by side, with differences"},
    {"tyre", cmd_tyre, "a Magic Formula tyre property file (.tir): stiffnesses, friction, trail"},
    {"kc", cmd_kc, "the gradient table of a K&C rig file (CSV), and its design lines"},
    {"schema", cmd_schema, "the design-file key reference (docs/design-format.md)"},
};

static void usage(FILE *f)
{
    fputs("usage: kcsteer COMMAND [OPTIONS] FILE\n"
          "\n"
          "Suspension K&C and steering design calculator: sums each axle's contributions\n"
          "into the cornering compliances Df and Dr and the understeer gradient K = Df - Dr\n"
          "(K > 0 understeer), and evaluates the 2-DOF handling model built on them.\n"
          "\n"
          "Commands:\n",
          f);
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(f, "  %-11s %s\n", commands[i].name, commands[i].summary);
    fputs("\n"
          "Every analysis command takes --format text|json|csv, -o FILE (written atomically)\n"
          "and --help. Values on the command line take units: --speed 100km/h, --ay 0.3\n"
          "(g by default), --steer 2deg.\n"
          "\n"
          "Exit status: 0 success, 1 invalid input (diagnostics on stderr), 2 usage error,\n"
          "3 computation failed, 4 output could not be written, 70 internal error,\n"
          "130 interrupted (SIGINT or SIGTERM; no output written).\n"
          "\n"
          "Example: kcsteer budget designs/sedan.yaml --ay 0.3\n",
          f);
}

/* What was printed to standard output must have reached it (--help > /dev/full is a
 * failure): a command that succeeded fails with exit 4 when the final flush fails. */
static int finish(int status)
{
    errno = 0;
    if (fflush(stdout) != 0 || ferror(stdout)) {
        if (status == EXIT_OK) {
            fprintf(stderr, "%s: cannot write standard output: %s\n", cli_command,
                    strerror(errno ? errno : EIO));
            status = EXIT_IO;
        }
    }
    return status;
}

static int run(const command *c, int argc, char **argv)
{
    static char name[64];
    snprintf(name, sizeof name, "kcsteer %s", c->name);
    cli_command = name;
    return c->run(argc, argv);
}

/* The command a misspelt @p name most likely meant: one or two edits away (one for
 * names of up to four letters), a unique nearest; else NULL. */
static const char *nearest_command(const char *name)
{
    size_t best = (size_t)-1, limit = strlen(name) <= 4 ? 1 : 2;
    const char *near = NULL;
    int ties = 0;
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
        size_t d = kcs_edit_distance(name, commands[i].name, 1);
        if (d < best) {
            best = d;
            near = commands[i].name;
            ties = 0;
        } else if (d == best) {
            ties = 1;
        }
    }
    return best <= limit && !ties ? near : NULL;
}

int main(int argc, char **argv)
{
    kcs_gsl_handler_install();
    if (argc < 2) {
        usage(stderr);
        return EXIT_USAGE;
    }
    const char *name = argv[1];
    if (opt_is_help(name) || strcmp(name, "help") == 0) {
        if (argc > 2)
            for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
                if (strcmp(argv[2], commands[i].name) == 0) {
                    char *sub[] = {argv[2], "--help", NULL};
                    return finish(run(&commands[i], 2, sub));
                }
        usage(stdout);
        return finish(EXIT_OK);
    }
    if (strcmp(name, "--version") == 0) {
        printf("kcsteer %s\n", KCS_VERSION_STRING);
        return finish(EXIT_OK);
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (strcmp(name, commands[i].name) == 0) {
            /* Every command stops on SIGINT/SIGTERM: long loops poll the flag through
             * the library's hook; a command that finishes anyway still reports it. */
            cli_catch_stop();
            const int rc = run(&commands[i], argc - 1, argv + 1);
            return finish(cli_stop_requested && rc != EXIT_INTERRUPTED ? cli_interrupted() : rc);
        }
    const char *near = nearest_command(name);
    if (near) {
        fprintf(stderr, "kcsteer: unknown command '%s'; did you mean '%s'?\n"
                        "Try 'kcsteer --help'.\n", name, near);
        return EXIT_USAGE;
    }
    fprintf(stderr, "kcsteer: unknown command '%s'\n\n", name);
    usage(stderr);
    return EXIT_USAGE;
}
