/* SPDX-License-Identifier: MIT */
/*
 * kcsteer explore: sample a spec's free parameters (grid, Sobol, LHS, tolerance Monte
 * Carlo), evaluate every target metric and stream one row per sample (docs/explore.md).
 *
 * This file parses the command line; explore_run.c runs the samples and explore_write.c
 * writes the results.
 *
 * Every sample is evaluated by the workers of one kcs_pool (include/kcsteer/pool.h: in this
 * process for --jobs 1, forked processes, or MPI ranks under mpirun), on the batch path
 * where the spec allows it (explore_eval.c), and merged in sample order, so the output and
 * the summary are the same bytes for any --jobs and either path.
 */
#include <errno.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "explore_priv.h"

static const char help[] =
    "usage: kcsteer explore SPEC [--samples N] [--method grid|sobol|lhs|montecarlo] [--jobs N]\n"
    "                            [--seed S] [--distribution normal|uniform] [--bins B]\n"
    "                            [--format csv|json] [-o OUT] [--summary FILE.json] [--no-rows]\n"
    "\n"
    "Sample the free parameters of SPEC (docs/spec-format.md) and evaluate every target\n"
    "metric: one row per sample (index, parameters in their design-file units, metrics,\n"
    "met 1/0 per target and for all), then statistics on stderr (and as JSON with\n"
    "--summary): min/max/mean/stddev, P1 P5 P50 P95 P99, histograms, the probability of\n"
    "meeting each target and the worst sample of each. See docs/explore.md.\n"
    "\n"
    "Options:\n"
    "  --samples N       samples (default 1000, at most 2^53); a grid uses max(2, round(N^(1/n)))\n"
    "                    levels per parameter\n"
    "  --method M        montecarlo (default): tolerance analysis around the base design,\n"
    "                    the bounds being +-3 sigma; grid, sobol or lhs over the bounds\n"
    "  --distribution D  montecarlo: normal (default, sigma = (upper - lower)/6) or uniform\n"
    "  --seed S          random seed (default 1, at most 2^53); the same seed gives the same\n"
    "                    samples\n"
    "  --jobs N          worker processes (default 1); the output does not depend on N\n"
    "  --bins B          histogram bins (default 20, at most 100)\n"
    "  --format F        csv (default) or json (JSON lines)\n"
    "  -o OUT            write the rows to OUT (atomically) instead of standard output\n"
    "  --summary FILE    write the statistics as JSON to FILE\n"
    "  --no-rows         write no rows, only the statistics (stderr and --summary)\n"
    "  --progress        progress on stderr (default when stderr is a terminal)\n"
    "\n"
    "Ctrl-C stops the run: the samples done so far (the complete prefix) are written, the\n"
    "last line marks them partial, and the exit status is 130.\n"
    "\n"
    "Exit status: 0 done; 130 interrupted (partial output); 1 invalid spec; 2 usage;\n"
    "3 a worker failed; 4 the output could not be written.\n";



static void on_signal(int sig)
{
    (void)sig;
    explore_interrupted = 1;
}


static int parse_u64(uint64_t *out, const char *opt, const char *arg, uint64_t min)
{
    char *end;
    errno = 0;
    unsigned long long v = strtoull(arg, &end, 10);
    if (errno || end == arg || *end || arg[0] == '-' || v < min) {
        cli_usage_error("explore", "%s wants an integer >= %llu, not '%s'", opt, (unsigned long long)min, arg);
        return -1;
    }
    *out = v;
    return 0;
}


/* The command line of explore. */
typedef struct explore_args {
    common_opts co;
    uint64_t samples, seed, jobs, bins;
    kcs_explore_method method;
    kcs_explore_dist dist;
    const char *summary_path;
    int progress, no_rows;
} explore_args;

/* --samples, --seed, --jobs, --bins: at least .min; at most .max, or .why when set. */
static int read_count(const char *cmd, const cli_opt *o, const char *val)
{
    char opt[32];
    snprintf(opt, sizeof opt, "--%s", o->name);
    uint64_t *out = o->dest;
    if (parse_u64(out, opt, val, (uint64_t)o->min))
        return -1;
    if (*out > (uint64_t)o->max) {
        if (o->why)
            cli_usage_error(cmd, "%s is at most %s, not %s", opt, o->why, val);
        else
            cli_usage_error(cmd, "%s is at most %.0f", opt, o->max);
        return -1;
    }
    return 0;
}

/* Parses the options into @p a: -1 when the run goes on, else the exit status. */
static int parse_args(explore_args *a, int argc, char **argv)
{
    *a = (explore_args){{FMT_CSV, NULL, NULL}, 1000, 1, 1, 20, KCS_EXPLORE_MONTECARLO,
                        KCS_EXPLORE_NORMAL, NULL, isatty(2), 0};
    int method = (int)a->method, dist = (int)a->dist;
    const char *const methods[] = {"grid", "sobol", "lhs", "montecarlo", NULL}; /* in order */
    const char *const dists[] = {"normal", "uniform", NULL};
    const cli_opt opts[] = {
        {.name = "progress", .kind = CLI_FLAG, .dest = &a->progress},
        {.name = "samples", .kind = CLI_CALL, .dest = &a->samples, .call = read_count, .min = 1,
         .max = MAX_SAMPLES,
         .why = "2^53 = 9007199254740992 (sample indices must stay exact as JSON numbers)"},
        /* the summary writes --seed as a JSON number too */
        {.name = "seed", .kind = CLI_CALL, .dest = &a->seed, .call = read_count, .min = 0,
         .max = MAX_SAMPLES, .why = "2^53 = 9007199254740992 (it must stay exact as a JSON number)"},
        {.name = "jobs", .kind = CLI_CALL, .dest = &a->jobs, .call = read_count, .min = 1,
         .max = 256},
        {.name = "bins", .kind = CLI_CALL, .dest = &a->bins, .call = read_count, .min = 1,
         .max = KCS_EXPLORE_MAX_BINS},
        {.name = "summary", .kind = CLI_STRING, .dest = &a->summary_path},
        {.name = "method", .kind = CLI_NAME, .dest = &method, .names = methods,
         .why = "--method is grid, sobol, lhs or montecarlo, not '%s'"},
        {.name = "distribution", .kind = CLI_NAME, .dest = &dist, .names = dists,
         .why = "--distribution is normal or uniform, not '%s'"},
        {.name = "no-rows", .kind = CLI_FLAG, .dest = &a->no_rows},
        {0},
    };
    int parsed = cli_parse("explore", argc, argv, opts, help, &a->co);
    if (parsed >= 0)
        return parsed;
    a->method = (kcs_explore_method)method;
    a->dist = dist ? KCS_EXPLORE_UNIFORM : KCS_EXPLORE_NORMAL;
    if (!a->co.file) {
        cli_usage_error("explore", "missing spec file");
        return EXIT_USAGE;
    }
    if (a->no_rows && a->co.output) {
        cli_usage_error("explore", "--no-rows writes no rows: -o '%s' has nothing to hold", a->co.output);
        return EXIT_USAGE;
    }
    if (a->co.format != FMT_CSV && a->co.format != FMT_JSON) {
        cli_usage_error("explore", "--format is csv or json");
        return EXIT_USAGE;
    }
    return -1;
}

int cmd_explore(int argc, char **argv)
{
    explore_args args;
    int parsed = parse_args(&args, argc, argv);
    if (parsed >= 0)
        return parsed;
    const common_opts co = args.co;
    const uint64_t samples = args.samples, seed = args.seed, jobs = args.jobs, bins = args.bins;
    const kcs_explore_method method = args.method;
    const kcs_explore_dist dist = args.dist;
    const char *summary_path = args.summary_path;
    const int progress = args.progress;
    /* A partial output from an interrupted run is replaced, not resumed: say so. */
    if (co.output && explore_was_partial(co.output))
        fprintf(stderr, "kcsteer explore: %s is the partial output of an interrupted run; this "
                        "run starts clean (explore does not resume)\n",
                co.output);
    kcs_spec *spec;
    int rc = cli_load_spec(&spec, co.file);
    if (rc != KCS_OK)
        return cli_exit_for_input(rc);
    /* An output that is an input, a dangling link or a directory: refused before the run. */
    cli_note_spec(spec, co.file);
    if (cli_check_output(co.output) != EXIT_OK || cli_check_output(summary_path) != EXIT_OK) {
        kcs_spec_free(spec);
        return EXIT_IO;
    }
    if (cli_same_output(co.output, summary_path)) {
        cli_usage_error("explore", "-o and --summary name the same file ('%s', '%s')", co.output,
                        summary_path);
        kcs_spec_free(spec);
        return EXIT_USAGE;
    }
    cli_print_warnings(spec->base, 0);

    static ctx c;
    memset(&c, 0, sizeof c);
    c.spec = spec;
    c.n = spec->n_free;
    c.m = spec->n_targets;
    c.json = co.format == FMT_JSON;
    c.no_rows = args.no_rows;
    kcs_error e;
    int status = EXIT_OK;
    summary s;
    memset(&s, 0, sizeof s);
    if (kcs_explore_plan_init(&c.plan, spec, method, dist, samples, seed, &e) != KCS_OK) {
        cli_usage_error("explore", "%s", e.message + strlen("explore: "));
        status = EXIT_USAGE;
        goto out;
    }
    for (size_t i = 0; i < c.n; i++) {
        const kcs_field_ref *f = &spec->free[i].field;
        if (f->default_unit[0])
            snprintf(c.names[0][i], sizeof c.names[0][i], "%s [%s]", spec->free[i].path, f->default_unit);
        else
            snprintf(c.names[0][i], sizeof c.names[0][i], "%s", spec->free[i].path);
    }
    for (size_t t = 0; t < c.m; t++) {
        int dup = 0;
        for (size_t u = 0; u < t; u++)
            dup |= strcmp(spec->targets[u].name, spec->targets[t].name) == 0;
        if (dup)
            snprintf(c.names[1][t], sizeof c.names[1][t], "%s#%zu", spec->targets[t].name, t + 1);
        else
            snprintf(c.names[1][t], sizeof c.names[1][t], "%s", spec->targets[t].name);
        snprintf(c.names[2][t], sizeof c.names[2][t], "met_%s", c.names[1][t]);
    }

    /* From here on an interrupt gives a marked partial output (of no rows, if it comes
     * before the first sample), also on an MPI rank that is slower to start than rank 0. */
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESTART; /* a write to the output is not cut short; poll still wakes */
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    char why[256];
    if (!explore_batch_setup(&c, why, sizeof why) && getenv("KCSTEER_EXPLORE_SHOW_PATH"))
        fprintf(stderr, "kcsteer explore: the scalar path: %s\n", why);
    if (kcs_spec_evaluator_new(&c.ev, spec, NULL, &e) != KCS_OK ||
        explore_init_summary(&s, &c, (unsigned)bins)) {
        status = cli_out_of_memory("explore", NULL);
        goto out;
    }
    status = explore_run_explore(&c, &s, co.output, summary_path, jobs, progress);
out:
    explore_free_summary(&s, &c);
    if (c.blk)
        explore_free_summary(c.blk, &c);
    explore_batch_free(&c);
    kcs_spec_evaluator_free(c.ev);
    kcs_spec_free(spec);
    return status;
}
