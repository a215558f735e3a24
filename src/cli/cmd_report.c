/* SPDX-License-Identifier: MIT */
/* kcsteer report: a target-setting report (HTML + Markdown + data) of a design or a spec. */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "cli.h"
#include "values.h"

static const char help[] =
    "usage: kcsteer report (DESIGN | SPEC) [-o DIR] [--compare FILE]... [--test FILE]...\n"
    "                      [--starts N] [--jobs N] [--explore METHOD] [--samples N]\n"
    "                      [--seed S] [--ax G] [--progress]\n"
    "\n"
    "Write a target-setting report (docs/report.md) to the directory DIR (default\n"
    "reports/NAME, NAME the file's name without .yaml):\n"
    "  DIR/index.html   a self-contained page: tables and charts inline (SVG), no network\n"
    "  DIR/report.md    the same content as Markdown, the charts in DIR/plots/*.svg\n"
    "  DIR/data/        every plotted series as ID.csv and ID.json\n"
    "  DIR/.kcsteer-report  the manifest: what kcsteer wrote there, and its version\n"
    "\n"
    "For a DESIGN: the design summary and conventions, the understeer budget (table and\n"
    "chart), K, steering-wheel angle and the handling diagram vs ay, steering torque, the\n"
    "valve curves with their operating points, steering-system understeer, gains vs speed,\n"
    "the root locus, Bode plots at two speeds, a step steer, and the on-centre weave.\n"
    "For a SPEC (a file with a top-level `design:` key): the optimisation first (outcome,\n"
    "and for conflicting targets the diagnosis up front; each target with its achieved value\n"
    "and pass/fail; baseline against optimised; active bounds; the multipliers read as what\n"
    "each target costs; the iteration history), a design-space exploration (histograms,\n"
    "percentiles, probability of meeting each target), then the optimised design in full.\n"
    "\n"
    "The directory is written under a temporary name and renamed into place: a failed run\n"
    "leaves the previous report, never half a report. An existing DIR is replaced only when\n"
    "everything in it is listed in its manifest; otherwise, or when an input lies inside DIR,\n"
    "the run is refused and nothing is touched. A DIR that is a symbolic link is written\n"
    "through: the report it points to is replaced (a link to nothing is refused).\n"
    "\n"
    "Options:\n"
    "  -o DIR            the report directory\n"
    "  --starts N        optimisation starts (spec; default 1, from the base design)\n"
    "  --jobs N          worker processes for the starts (default 1)\n"
    "  --explore METHOD  sobol (default), lhs, montecarlo (normal, sigma = range/6) or none\n"
    "  --samples N       exploration samples (default 1024)\n"
    "  --seed S          Monte Carlo / LHS seed (default 1)\n"
    "  --compare FILE    a design report: set another design beside it (budget rows and\n"
    "                    every metric with the differences, as kcsteer compare); up to 4\n"
    "  --test FILE       a design report: a correlation section with this steady-state\n"
    "                    vehicle test (as kcsteer identify --design; docs/identify.md); up to 4\n"
    "  --ax G            a design report: the traction section also at this longitudinal\n"
    "                    acceleration, g (negative: braking), beside +/-0.2 g\n"
    "  --progress        one line per section on stderr (default when stderr is a terminal)\n"
    "\n"
    "Exit status: 0 report written (and, for a spec, every target met); 3 report written but\n"
    "the spec's targets are not met, or a calculation failed; 1 invalid input; 4 the report\n"
    "could not be written or was refused; 130 interrupted (Ctrl-C or SIGTERM: nothing is\n"
    "written, an old report is left as it was).\n"
    "\n"
    "Example: kcsteer report specs/sedan-targets.yaml -o reports/sedan-targets\n";

/* The command line of a report run. */
typedef struct report_args {
    common_opts c;
    kcs_report_options ro;
    double starts, jobs, samples, seed;
    const char *compare_files[KCS_REPORT_MAX_COMPARE];
    size_t n_compare;
    const char *test_files[KCS_REPORT_MAX_TESTS];
    size_t n_tests;
} report_args;

/* --explore METHOD, or none: no exploration (--samples 0). */
static int read_explore(const char *cmd, const cli_opt *o, const char *val)
{
    report_args *x = o->dest;
    if (strcmp(val, "sobol") == 0)
        x->ro.explore = KCS_EXPLORE_SOBOL;
    else if (strcmp(val, "lhs") == 0)
        x->ro.explore = KCS_EXPLORE_LHS;
    else if (strcmp(val, "montecarlo") == 0)
        x->ro.explore = KCS_EXPLORE_MONTECARLO;
    else if (strcmp(val, "none") == 0)
        x->samples = 0;
    else {
        cli_usage_template(cmd, "unknown --explore method '%s' (sobol, lhs, montecarlo or none)",
                           val);
        return -1;
    }
    return 0;
}

/* Read the options into @p x; returns -1, or the exit status to return now. */
static int parse_options(report_args *x, int argc, char **argv)
{
    const cli_opt opts[] = {
        {.name = "progress", .kind = CLI_FLAG, .dest = &x->ro.progress},
        {.name = "starts", .kind = CLI_WHOLE, .dest = &x->starts, .min = 1, .max = 10000},
        {.name = "jobs", .kind = CLI_WHOLE, .dest = &x->jobs, .min = 1, .max = KCS_TARGET_JOBS_MAX},
        {.name = "samples", .kind = CLI_WHOLE, .dest = &x->samples, .min = 1, .max = 1e6},
        {.name = "seed", .kind = CLI_WHOLE, .dest = &x->seed, .min = 1, .max = 4294967295.0},
        {.name = "compare", .kind = CLI_STRINGS, .dest = x->compare_files,
         .cap = KCS_REPORT_MAX_COMPARE, .count = &x->n_compare,
         .why = "--compare is given at most %s times"},
        {.name = "explore", .kind = CLI_CALL, .dest = x, .call = read_explore},
        {.name = "test", .kind = CLI_STRINGS, .dest = x->test_files, .cap = KCS_REPORT_MAX_TESTS,
         .count = &x->n_tests, .why = "--test is given at most %s times"},
        CLI_OPT_AX(&x->ro.ax_mps2),
        {0},
    };
    int parsed = cli_parse("report", argc, argv, opts, help, &x->c);
    if (parsed >= 0)
        return parsed;
    return -1;
}

/* -o DIR, else reports/NAME for the file NAME.yaml. */
static void report_dir(char *dir, size_t size, const common_opts *c)
{
    if (c->output) {
        snprintf(dir, size, "%s", c->output);
        return;
    }
    const char *base = strrchr(c->file, '/');
    base = base ? base + 1 : c->file;
    size_t n = strlen(base);
    if (n > 5 && strcmp(base + n - 5, ".yaml") == 0)
        n -= 5;
    snprintf(dir, size, "reports/%.*s", (int)n, base);
}

/* The command as written (less -o and --progress), so the report says how to make it
 * again and reports made in different places compare equal. */
static void command_text(char *command, size_t size, int argc, char **argv)
{
    size_t k = (size_t)snprintf(command, size, "kcsteer");
    for (int i = 0; i < argc && k < size; i++) {
        if (strcmp(argv[i], "-o") == 0 || strcmp(argv[i], "--output") == 0) {
            i++; /* where a report is written is not part of it */
            continue;
        }
        if (strncmp(argv[i], "-o=", 3) == 0 || strncmp(argv[i], "--output=", 9) == 0 ||
            strcmp(argv[i], "--progress") == 0)
            continue;
        k += (size_t)snprintf(command + k, size - k, " %s", argv[i]);
    }
}

int cmd_report(int argc, char **argv)
{
    static report_args x; /* zeroed: the compare list */
    x.c = (common_opts){FMT_TEXT, NULL, NULL};
    x.ro = (kcs_report_options)KCS_REPORT_OPTIONS_INIT;
    x.ro.progress = isatty(2);
    x.ro.message = cli_messenger();
    x.starts = 1, x.jobs = 1, x.samples = 1024, x.seed = 1;
    int parsed = parse_options(&x, argc, argv);
    if (parsed >= 0)
        return parsed;
    common_opts c = x.c;
    kcs_report_options ro = x.ro;
    double starts = x.starts, jobs = x.jobs, samples = x.samples, seed = x.seed;
    const char *const *compare_files = x.compare_files;
    size_t n_compare = x.n_compare;
    const char *const *test_files = x.test_files;
    size_t n_tests = x.n_tests;
    if (!c.file) {
        cli_usage_error("report", "missing design or spec file");
        return EXIT_USAGE;
    }
    if (c.format != FMT_TEXT) {
        cli_usage_error("report", "a report is HTML and Markdown; --format does not apply");
        return EXIT_USAGE;
    }
    ro.starts = (size_t)starts;
    ro.jobs = (size_t)jobs;
    ro.samples = (uint64_t)samples;
    ro.seed = (uint64_t)seed;
    char dir[4096], command[1024];
    report_dir(dir, sizeof dir, &c);
    command_text(command, sizeof command, argc, argv);
    ro.command = command;

    /* Ctrl-C or SIGTERM: abandon the report; the library removes what it had written. */
    cli_catch_stop();
    ro.stop = &cli_stop_requested;

    kcs_report_outcome out;
    kcs_error e = {0};
    int rc, status = EXIT_OK;
    if (n_tests > 0 && cli_is_spec_file(c.file)) {
        cli_usage_error("report", "--test is for a design report");
        return EXIT_USAGE;
    }
    if (n_compare > 0 && cli_is_spec_file(c.file)) {
        cli_usage_error("report", "--compare is for a design report (a spec report compares the "
                                  "baseline with the optimised design)");
        return EXIT_USAGE;
    }
    if (ro.ax_mps2 != 0.0 && cli_is_spec_file(c.file)) {
        cli_usage_error("report", "--ax is for a design report (a spec's targets give at_ax)");
        return EXIT_USAGE;
    }
    if (cli_is_spec_file(c.file)) {
        kcs_spec *spec;
        rc = cli_load_spec(&spec, c.file);
        if (rc != KCS_OK)
            return cli_exit_for_input(rc);
        int bad = cli_check_spec_base(spec);
        if (bad) {
            kcs_spec_free(spec);
            return bad;
        }
#if defined(__GLIBC__)
        mallopt(M_MMAP_THRESHOLD, 64 << 20); /* as optimise: keep Ipopt's work arrays */
        mallopt(M_TRIM_THRESHOLD, 128 << 20);
#endif
        rc = kcs_report_spec(&out, dir, spec, &ro, &e);
        kcs_spec_free(spec);
        if (rc == KCS_OK && !out.targets_met)
            status = EXIT_COMPUTE;
    } else {
        kcs_design *d = cli_load_design(c.file);
        kcs_design *others[KCS_REPORT_MAX_COMPARE] = {NULL};
        int loaded = d != NULL;
        for (size_t i = 0; i < n_compare; i++)
            loaded &= (others[i] = cli_load_design(compare_files[i])) != NULL;
        /* A design that cannot be analysed has no report: say why, at its key. */
        if (loaded && (status = cli_check_analysable(d)) != EXIT_OK)
            loaded = 0;
        /* A test file that cannot be identified is a located input error, before any report. */
        for (size_t i = 0; loaded && i < n_tests; i++) {
            kcs_identify_options io = KCS_IDENTIFY_OPTIONS_INIT;
            kcs_identify_options_from_vehicle(&io, kcs_design_vehicle(d));
            kcs_identify_result ir;
            kcs_error ie;
            if ((rc = kcs_identify_load_file(&ir, test_files[i], &io, &ie)) != KCS_OK) {
                cli_print_error(&ie);
                status = cli_exit_for(rc);
                loaded = 0;
            }
        }
        kcs_traction_state ts;
        if (loaded && ro.ax_mps2 != 0.0 &&
            kcs_traction_state_compute(&ts, kcs_design_vehicle(d), ro.ax_mps2, &e) != KCS_OK) {
            status = cli_analysis_failed(d, &e); /* what the design lacks for --ax */
            loaded = 0;
        }
        if (loaded) {
            ro.n_tests = n_tests;
            ro.tests = test_files;
            ro.n_compare = n_compare;
            ro.compare = (const kcs_design *const *)others;
            rc = kcs_report_design(&out, dir, d, &ro, &e);
        }
        kcs_design_free(d);
        for (size_t i = 0; i < n_compare; i++)
            kcs_design_free(others[i]);
        if (!loaded)
            return status != EXIT_OK ? status : EXIT_INPUT;
    }
    if (cli_stop_requested) {
        fprintf(stderr, "kcsteer report: interrupted; no report written (an existing %s is left "
                        "as it was)\n", dir);
        return 130;
    }
    if (rc != KCS_OK) {
        fprintf(stderr, "kcsteer report: %s\n", e.message);
        return rc == KCS_EIO ? EXIT_IO : cli_exit_for(rc);
    }
    fprintf(stderr, "kcsteer report: wrote %s/index.html, %s/report.md and %zu charts%s\n", dir,
            dir, out.figures,
            status == EXIT_OK ? "" : "; the spec's targets are not met (see the outcome)");
    return status;
}
