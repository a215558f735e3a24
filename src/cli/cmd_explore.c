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

/* Parses the options into @p a: -1 when the run goes on, else the exit status. */
enum { O_PROGRESS = CLI_OPT_OWN, O_SAMPLES, O_SEED, O_JOBS, O_BINS, O_SUMMARY, O_METHOD,
       O_DISTRIBUTION, O_NO_ROWS };
static const struct option options[] = {
    CLI_COMMON_OPTIONS,
    {"progress", no_argument, NULL, O_PROGRESS},
    {"samples", required_argument, NULL, O_SAMPLES},
    {"seed", required_argument, NULL, O_SEED},
    {"jobs", required_argument, NULL, O_JOBS},
    {"bins", required_argument, NULL, O_BINS},
    {"summary", required_argument, NULL, O_SUMMARY},
    {"method", required_argument, NULL, O_METHOD},
    {"distribution", required_argument, NULL, O_DISTRIBUTION},
    {"no-rows", no_argument, NULL, O_NO_ROWS},
    {0},
};

static int parse_args(explore_args *a, int argc, char **argv)
{
    *a = (explore_args){{FMT_CSV, NULL, NULL}, 1000, 1, 1, 20, KCS_EXPLORE_MONTECARLO,
                        KCS_EXPLORE_NORMAL, NULL, isatty(2), 0};
    cli_args args;
    cli_args_init(&args, "explore", argc, argv, options, help);
    const char *val;
    for (int id, r; (id = cli_next(&args, &val)) != 0;) {
        if (id == O_PROGRESS) {
            a->progress = 1;
            continue;
        }
        if (id == O_NO_ROWS) {
            a->no_rows = 1;
            continue;
        }
        if (id == O_SAMPLES) {
            if (parse_u64(&a->samples, "--samples", val, 1))
                return EXIT_USAGE;
            if (a->samples > MAX_SAMPLES) {
                cli_usage_error("explore", "--samples is at most 2^53 = 9007199254740992 (sample "
                                           "indices must stay exact as JSON numbers), not %s", val);
                return EXIT_USAGE;
            }
            continue;
        }
        if (id == O_SEED) {
            if (parse_u64(&a->seed, "--seed", val, 0))
                return EXIT_USAGE;
            if (a->seed > MAX_SAMPLES) { /* the summary writes it as a JSON number too */
                cli_usage_error("explore", "--seed is at most 2^53 = 9007199254740992 (it must stay exact "
                                           "as a JSON number), not %s", val);
                return EXIT_USAGE;
            }
            continue;
        }
        if (id == O_JOBS) {
            if (parse_u64(&a->jobs, "--jobs", val, 1))
                return EXIT_USAGE;
            if (a->jobs > 256) {
                cli_usage_error("explore", "--jobs is at most 256");
                return EXIT_USAGE;
            }
            continue;
        }
        if (id == O_BINS) {
            if (parse_u64(&a->bins, "--bins", val, 1))
                return EXIT_USAGE;
            if (a->bins > KCS_EXPLORE_MAX_BINS) {
                cli_usage_error("explore", "--bins is at most %d", KCS_EXPLORE_MAX_BINS);
                return EXIT_USAGE;
            }
            continue;
        }
        if (id == O_SUMMARY) {
            a->summary_path = val;
            continue;
        }
        if (id == O_METHOD) {
            const char *names[] = {"grid", "sobol", "lhs", "montecarlo"};
            size_t k = 0;
            while (k < 4 && strcmp(val, names[k]) != 0)
                k++;
            if (k == 4) {
                cli_usage_error("explore", "--method is grid, sobol, lhs or montecarlo, not '%s'", val);
                return EXIT_USAGE;
            }
            a->method = (kcs_explore_method)k;
            continue;
        }
        if (id == O_DISTRIBUTION) {
            if (strcmp(val, "normal") == 0)
                a->dist = KCS_EXPLORE_NORMAL;
            else if (strcmp(val, "uniform") == 0)
                a->dist = KCS_EXPLORE_UNIFORM;
            else {
                cli_usage_error("explore", "--distribution is normal or uniform, not '%s'", val);
                return EXIT_USAGE;
            }
            continue;
        }
        r = cli_common(&args, id, val, &a->co);
        if (r >= 0)
            return r;
    }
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
    kcs_diag_list diags;
    kcs_diag_init(&diags);
    kcs_spec *spec = NULL;
    int rc = kcs_spec_load_file(&spec, co.file, &diags);
    for (size_t i = 0; i < diags.count; i++)
        cli_print_error(&diags.items[i]);
    kcs_diag_dispose(&diags);
    if (rc != KCS_OK)
        return cli_exit_for(rc);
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
        fprintf(stderr, "kcsteer explore: out of memory\n");
        status = EXIT_INTERNAL;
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
