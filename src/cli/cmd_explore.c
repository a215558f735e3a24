/* SPDX-License-Identifier: MIT */
/*
 * kcsteer explore: sample a spec's free parameters (grid, Sobol, LHS, tolerance Monte
 * Carlo), evaluate every target metric and stream one row per sample (docs/explore.md).
 *
 * Workers are fork()ed processes (Ipopt/MUMPS are not thread-safe; docs/optimiser.md).
 * Worker w evaluates blocks w, w + J, w + 2J, ... of KCS_EXPLORE_BLOCK samples and writes
 * text rows and the raw metric values (doubles) to two temporary files; the parent then
 * reads the blocks in index order, copies the rows and accumulates the statistics, so the
 * output and the summary are the same bytes for any --jobs.
 *
 * Built with -Dmpi=true and run under `mpirun -np P`, rank r is worker r of P (no fork):
 * ranks 1..P-1 send their two files to rank 0, which merges them exactly as above, so the
 * output is the same bytes as `--jobs P` and as any other worker count.
 */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

#ifdef KCS_WITH_MPI
#include <mpi.h>

/* Send a worker's temporary file to rank 0 (size first; UINT64_MAX marks a failed worker). */
static void mpi_send_file(FILE *f, int failed)
{
    uint64_t size = UINT64_MAX;
    if (!failed && fseek(f, 0, SEEK_END) == 0) {
        long end = ftell(f);
        size = end >= 0 ? (uint64_t)end : UINT64_MAX;
        rewind(f);
    }
    MPI_Send(&size, 1, MPI_UINT64_T, 0, 0, MPI_COMM_WORLD);
    static char chunk[1 << 20];
    for (uint64_t left = size == UINT64_MAX ? 0 : size; left > 0;) {
        size_t n = left < sizeof chunk ? (size_t)left : sizeof chunk;
        if (fread(chunk, 1, n, f) != n)
            memset(chunk, 0, n); /* sizes were announced: keep the stream in step */
        MPI_Send(chunk, (int)n, MPI_BYTE, 0, 0, MPI_COMM_WORLD);
        left -= n;
    }
}

/* Receive a file from @p rank into @p f; 0, or -1 when the worker failed. */
static int mpi_recv_file(FILE *f, int rank)
{
    uint64_t size;
    MPI_Recv(&size, 1, MPI_UINT64_T, rank, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (size == UINT64_MAX)
        return -1;
    static char chunk[1 << 20];
    int rc = 0;
    for (uint64_t left = size; left > 0;) {
        size_t n = left < sizeof chunk ? (size_t)left : sizeof chunk;
        MPI_Recv(chunk, (int)n, MPI_BYTE, rank, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (fwrite(chunk, 1, n, f) != n)
            rc = -1;
        left -= n;
    }
    return fflush(f) == 0 ? rc : -1;
}
#endif

static const char help[] =
    "usage: kcsteer explore SPEC [--samples N] [--method grid|sobol|lhs|montecarlo] [--jobs N]\n"
    "                            [--seed S] [--distribution normal|uniform] [--bins B]\n"
    "                            [--format csv|json] [-o OUT] [--summary FILE.json]\n"
    "\n"
    "Sample the free parameters of SPEC (docs/spec-format.md) and evaluate every target\n"
    "metric: one row per sample (index, parameters in their design-file units, metrics,\n"
    "met 1/0 per target and for all), then statistics on stderr (and as JSON with\n"
    "--summary): min/max/mean/stddev, P1 P5 P50 P95 P99, histograms, the probability of\n"
    "meeting each target and the worst sample of each. See docs/explore.md.\n"
    "\n"
    "Options:\n"
    "  --samples N       samples (default 1000); a grid uses max(2, round(N^(1/n))) levels\n"
    "  --method M        montecarlo (default): tolerance analysis around the base design,\n"
    "                    the bounds being +-3 sigma; grid, sobol or lhs over the bounds\n"
    "  --distribution D  montecarlo: normal (default, sigma = (upper - lower)/6) or uniform\n"
    "  --seed S          random seed (default 1); the same seed gives the same samples\n"
    "  --jobs N          worker processes (default 1); the output does not depend on N\n"
    "  --bins B          histogram bins (default 20, at most 100)\n"
    "  --format F        csv (default) or json (JSON lines)\n"
    "  -o OUT            write the rows to OUT (atomically) instead of standard output\n"
    "  --summary FILE    write the statistics as JSON to FILE\n"
    "  --progress        progress on stderr (default when stderr is a terminal)\n"
    "\n"
    "Ctrl-C stops the run: the samples done so far (the complete prefix) are written,\n"
    "marked partial, and the exit status is 130.\n"
    "\n"
    "Exit status: 0 done; 130 interrupted (partial output); 1 invalid spec; 2 usage;\n"
    "3 a worker failed; 4 the output could not be written.\n";

static volatile sig_atomic_t interrupted;

static void on_signal(int sig)
{
    (void)sig;
    interrupted = 1;
}

typedef struct ctx {
    const kcs_spec *spec;
    kcs_explore_plan plan;
    size_t n, m;
    int json;
    char names[3][KCS_SPEC_MAX_FREE + KCS_SPEC_MAX_TARGETS][128]; /* param, metric, met */
} ctx;

static uint64_t block_count(const ctx *c)
{
    return (c->plan.n_samples + KCS_EXPLORE_BLOCK - 1) / KCS_EXPLORE_BLOCK;
}

static size_t block_size(const ctx *c, uint64_t b)
{
    uint64_t left = c->plan.n_samples - b * KCS_EXPLORE_BLOCK;
    return left < KCS_EXPLORE_BLOCK ? (size_t)left : KCS_EXPLORE_BLOCK;
}

static char *put_num(char *p, double v)
{
    if (isfinite(v))
        p += sprintf(p, "%.12g", v == 0.0 ? 0.0 : v);
    return p;
}

/* Evaluate the targets of one sample; returns the number met. */
static void evaluate(const ctx *c, kcs_vehicle *v, const double *x, double *val)
{
    for (size_t i = 0; i < c->n; i++)
        kcs_vehicle_field_set(v, &c->spec->free[i].field, x[i]);
    for (size_t j = 0; j < c->m; j++) {
        const kcs_spec_target *t = &c->spec->targets[j];
        kcs_error e;
        if (kcs_metric_eval(&val[j], t->metric, v, &t->args, &e) != KCS_OK)
            val[j] = (double)NAN;
    }
}

static void format_row(const ctx *c, char *buf, uint64_t k, const double *x, const double *val)
{
    char *p = buf;
    int all = 1;
    if (c->json) {
        p += sprintf(p, "{\"sample\":%llu", (unsigned long long)k);
        for (size_t i = 0; i < c->n; i++) {
            p += sprintf(p, ",\"%s\":", c->names[0][i]);
            p = put_num(p, x[i] / c->spec->free[i].field.default_scale);
        }
        for (size_t j = 0; j < c->m; j++) {
            p += sprintf(p, ",\"%s\":", c->names[1][j]);
            if (isfinite(val[j]))
                p = put_num(p, val[j]);
            else
                p += sprintf(p, "null");
        }
        for (size_t j = 0; j < c->m; j++) {
            int met = kcs_explore_margin(&c->spec->targets[j], val[j]) >= 0.0;
            all &= met;
            p += sprintf(p, ",\"%s\":%s", c->names[2][j], met ? "true" : "false");
        }
        sprintf(p, ",\"met_all\":%s}\n", all ? "true" : "false");
        return;
    }
    p += sprintf(p, "%llu", (unsigned long long)k);
    for (size_t i = 0; i < c->n; i++) {
        *p++ = ',';
        p = put_num(p, x[i] / c->spec->free[i].field.default_scale);
    }
    for (size_t j = 0; j < c->m; j++) {
        *p++ = ',';
        p = put_num(p, val[j]);
    }
    for (size_t j = 0; j < c->m; j++) {
        int met = kcs_explore_margin(&c->spec->targets[j], val[j]) >= 0.0;
        all &= met;
        *p++ = ',';
        *p++ = met ? '1' : '0';
    }
    sprintf(p, ",%d\n", all);
}

/* Worker w of J: returns the exit status of the worker process. */
static int run_worker(const ctx *c, unsigned w, unsigned jobs, FILE *rows, FILE *vals)
{
    kcs_vehicle v = *kcs_design_vehicle(c->spec->base);
    static double x[KCS_EXPLORE_BLOCK * KCS_SPEC_MAX_FREE];
    double val[KCS_SPEC_MAX_TARGETS];
    char line[16384];
    static char bufr[1 << 16], bufv[1 << 16];
    setvbuf(rows, bufr, _IOFBF, sizeof bufr);
    setvbuf(vals, bufv, _IOFBF, sizeof bufv);
    int status = 0;
    for (uint64_t b = w; b < block_count(c) && !status; b += jobs) {
        size_t s = block_size(c, b);
        kcs_error e;
        if (kcs_explore_samples(&c->plan, b * KCS_EXPLORE_BLOCK, s, x, &e) != KCS_OK) {
            fprintf(stderr, "kcsteer explore: %s\n", e.message);
            status = EXIT_COMPUTE;
            break;
        }
        for (size_t i = 0; i < s; i++) {
            if (interrupted) {
                status = 130;
                break;
            }
            uint64_t k = b * KCS_EXPLORE_BLOCK + i;
            evaluate(c, &v, x + i * c->n, val);
            format_row(c, line, k, x + i * c->n, val);
            fputs(line, rows);
            fwrite(val, sizeof(double), c->m, vals);
        }
    }
    if (fflush(rows) != 0 || fflush(vals) != 0 || ferror(rows) || ferror(vals)) {
        fprintf(stderr, "kcsteer explore: worker %u cannot write its temporary file: %s\n", w, strerror(errno));
        status = EXIT_IO;
    }
    return status;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static const char *method_name(kcs_explore_method m)
{
    static const char *names[] = {"grid", "sobol", "lhs", "montecarlo"};
    return names[m];
}

typedef struct summary {
    kcs_explore_stat *stat; /* m of them */
    uint64_t met[KCS_SPEC_MAX_TARGETS], met_all;
    double worst_margin[KCS_SPEC_MAX_TARGETS];
    uint64_t worst_index[KCS_SPEC_MAX_TARGETS];
    double worst_value[KCS_SPEC_MAX_TARGETS];
} summary;

static const double pcts[] = {0.01, 0.05, 0.50, 0.95, 0.99};
static const char *pct_names[] = {"P1", "P5", "P50", "P95", "P99"};

static void write_summary_json(FILE *f, const ctx *c, const summary *s, uint64_t done, int partial)
{
    json j;
    json_init(&j, f);
    json_begin_object(&j);
    json_kv_str(&j, "spec", c->spec->path);
    json_kv_str(&j, "method", method_name(c->plan.method));
    if (c->plan.method == KCS_EXPLORE_MONTECARLO)
        json_kv_str(&j, "distribution", c->plan.dist == KCS_EXPLORE_NORMAL ? "normal" : "uniform");
    json_key(&j, "seed");
    json_int(&j, (long)c->plan.seed);
    json_key(&j, "samples");
    json_int(&j, (long)c->plan.n_samples);
    json_key(&j, "done");
    json_int(&j, (long)done);
    json_key(&j, "partial");
    json_bool(&j, partial);
    if (c->plan.levels) {
        json_key(&j, "levels");
        json_int(&j, (long)c->plan.levels);
    }
    json_kv_num(&j, "probability_all", done ? (double)s->met_all / (double)done : (double)NAN);
    json_key(&j, "targets");
    json_begin_array(&j);
    for (size_t t = 0; t < c->m; t++) {
        const kcs_explore_stat *st = &s->stat[t];
        const kcs_spec_target *tg = &c->spec->targets[t];
        json_begin_object(&j);
        json_kv_str(&j, "metric", c->names[1][t]);
        json_kv_str(&j, "unit", tg->metric->unit);
        json_kv_num(&j, "min_wanted", tg->min);
        json_kv_num(&j, "max_wanted", tg->max);
        json_kv_num(&j, "probability", done ? (double)s->met[t] / (double)done : (double)NAN);
        json_key(&j, "count");
        json_int(&j, (long)st->n);
        json_key(&j, "non_finite");
        json_int(&j, (long)st->n_nan);
        json_kv_num(&j, "min", st->min);
        json_kv_num(&j, "max", st->max);
        json_kv_num(&j, "mean", st->n ? st->mean : (double)NAN);
        json_kv_num(&j, "stddev", kcs_explore_stat_stddev(st));
        for (size_t p = 0; p < 5; p++)
            json_kv_num(&j, pct_names[p], kcs_explore_stat_quantile(st, pcts[p]));
        json_kv_num(&j, "percentile_resolution", (st->hi - st->lo) / (double)(st->bins * KCS_EXPLORE_FINE));
        json_key(&j, "histogram");
        json_begin_object(&j);
        json_kv_num(&j, "lo", st->lo);
        json_kv_num(&j, "hi", st->hi);
        json_key(&j, "below");
        json_int(&j, (long)st->below);
        json_key(&j, "above");
        json_int(&j, (long)st->above);
        json_key(&j, "counts");
        json_begin_array(&j);
        for (unsigned b = 0; b < st->bins; b++)
            json_int(&j, (long)kcs_explore_stat_bin(st, b));
        json_end_array(&j);
        json_end_object(&j);
        json_key(&j, "worst");
        json_begin_object(&j);
        if (done) {
            double x[KCS_SPEC_MAX_FREE];
            kcs_explore_samples(&c->plan, s->worst_index[t], 1, x, NULL);
            json_key(&j, "sample");
            json_int(&j, (long)s->worst_index[t]);
            json_kv_num(&j, "value", s->worst_value[t]);
            json_kv_num(&j, "margin", s->worst_margin[t]);
            json_key(&j, "params");
            json_begin_object(&j);
            for (size_t i = 0; i < c->n; i++)
                json_kv_num(&j, c->names[0][i], x[i] / c->spec->free[i].field.default_scale);
            json_end_object(&j);
        }
        json_end_object(&j);
        json_end_object(&j);
    }
    json_end_array(&j);
    json_end_object(&j);
    json_finish(&j);
}

static void write_summary_text(FILE *f, const ctx *c, const summary *s, uint64_t done, int partial)
{
    fprintf(f, "explore %s: %s, %llu of %llu samples%s%s\n", c->spec->name, method_name(c->plan.method),
            (unsigned long long)done, (unsigned long long)c->plan.n_samples, partial ? " (PARTIAL)" : "",
            c->plan.levels ? "" : "");
    if (c->plan.levels)
        fprintf(f, "grid: %u levels per parameter\n", c->plan.levels);
    fprintf(f, "%-40s %11s %11s %11s %11s %11s %11s %9s\n", "metric", "min", "P5", "P50", "P95", "max",
            "stddev", "P(met)");
    for (size_t t = 0; t < c->m; t++) {
        const kcs_explore_stat *st = &s->stat[t];
        fprintf(f, "%-40s %11.5g %11.5g %11.5g %11.5g %11.5g %11.4g %9.4f\n", c->names[1][t], st->min,
                kcs_explore_stat_quantile(st, 0.05), kcs_explore_stat_quantile(st, 0.5),
                kcs_explore_stat_quantile(st, 0.95), st->max, kcs_explore_stat_stddev(st),
                done ? (double)s->met[t] / (double)done : (double)NAN);
    }
    fprintf(f, "all targets met: %.4f\n", done ? (double)s->met_all / (double)done : (double)NAN);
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

int cmd_explore(int argc, char **argv)
{
    common_opts co = {FMT_CSV, NULL, NULL};
    uint64_t samples = 1000, seed = 1, jobs = 1, bins = 20;
    kcs_explore_method method = KCS_EXPLORE_MONTECARLO;
    kcs_explore_dist dist = KCS_EXPLORE_NORMAL;
    const char *summary_path = NULL;
    int progress = isatty(2);
    for (int i = 1; i < argc; i++) {
        const char *val;
        int r;
        if (strcmp(argv[i], "--progress") == 0) {
            progress = 1;
            continue;
        }
        if ((r = opt_value(argc, argv, &i, "--samples", &val, "explore")) != 0) {
            if (r < 0 || parse_u64(&samples, "--samples", val, 1))
                return EXIT_USAGE;
            continue;
        }
        if ((r = opt_value(argc, argv, &i, "--seed", &val, "explore")) != 0) {
            if (r < 0 || parse_u64(&seed, "--seed", val, 0))
                return EXIT_USAGE;
            continue;
        }
        if ((r = opt_value(argc, argv, &i, "--jobs", &val, "explore")) != 0) {
            if (r < 0 || parse_u64(&jobs, "--jobs", val, 1))
                return EXIT_USAGE;
            if (jobs > 256) {
                cli_usage_error("explore", "--jobs is at most 256");
                return EXIT_USAGE;
            }
            continue;
        }
        if ((r = opt_value(argc, argv, &i, "--bins", &val, "explore")) != 0) {
            if (r < 0 || parse_u64(&bins, "--bins", val, 1))
                return EXIT_USAGE;
            if (bins > KCS_EXPLORE_MAX_BINS) {
                cli_usage_error("explore", "--bins is at most %d", KCS_EXPLORE_MAX_BINS);
                return EXIT_USAGE;
            }
            continue;
        }
        if ((r = opt_value(argc, argv, &i, "--summary", &val, "explore")) != 0) {
            if (r < 0)
                return EXIT_USAGE;
            summary_path = val;
            continue;
        }
        if ((r = opt_value(argc, argv, &i, "--method", &val, "explore")) != 0) {
            if (r < 0)
                return EXIT_USAGE;
            const char *names[] = {"grid", "sobol", "lhs", "montecarlo"};
            size_t k = 0;
            while (k < 4 && strcmp(val, names[k]) != 0)
                k++;
            if (k == 4) {
                cli_usage_error("explore", "--method is grid, sobol, lhs or montecarlo, not '%s'", val);
                return EXIT_USAGE;
            }
            method = (kcs_explore_method)k;
            continue;
        }
        if ((r = opt_value(argc, argv, &i, "--distribution", &val, "explore")) != 0) {
            if (r < 0)
                return EXIT_USAGE;
            if (strcmp(val, "normal") == 0)
                dist = KCS_EXPLORE_NORMAL;
            else if (strcmp(val, "uniform") == 0)
                dist = KCS_EXPLORE_UNIFORM;
            else {
                cli_usage_error("explore", "--distribution is normal or uniform, not '%s'", val);
                return EXIT_USAGE;
            }
            continue;
        }
        r = common_option_or_exit(argc, argv, &i, &co, "explore", help);
        if (r >= 0)
            return r;
    }
    if (!co.file) {
        cli_usage_error("explore", "missing spec file");
        return EXIT_USAGE;
    }
    if (co.format != FMT_CSV && co.format != FMT_JSON) {
        cli_usage_error("explore", "--format is csv or json");
        return EXIT_USAGE;
    }
    /* A partial output from an interrupted run is replaced, not resumed: say so. */
    struct stat prev_st;
    if (co.output && stat(co.output, &prev_st) == 0 && S_ISREG(prev_st.st_mode)) {
        FILE *prev;
        kcs_error prev_err;
        char first[160] = "";
        if (kcs_fileio_open_input(&prev, co.output, &prev_err) == KCS_OK) {
            if (!fgets(first, sizeof first, prev))
                first[0] = '\0';
            fclose(prev);
        }
        if (strncmp(first, "# PARTIAL", 9) == 0 || strstr(first, "\"partial\":true"))
            fprintf(stderr, "kcsteer explore: %s is the partial output of an interrupted run; this "
                            "run starts clean (explore does not resume)\n",
                    co.output);
    }
    static kcs_diag_list diags;
    kcs_diag_init(&diags);
    kcs_spec *spec = NULL;
    int rc = kcs_spec_load_file(&spec, co.file, &diags);
    for (size_t i = 0; i < diags.count; i++)
        cli_print_error(&diags.items[i]);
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
    kcs_error e;
    int status = EXIT_OK;
    summary s;
    memset(&s, 0, sizeof s);
    FILE *rows[256] = {0}, *vals[256] = {0};
    pid_t pids[256] = {0};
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

    /* Histogram ranges: the first min(1000, N) samples, widened by 10 % of their span. */
    s.stat = calloc(c.m, sizeof *s.stat);
    if (!s.stat) {
        fprintf(stderr, "kcsteer explore: out of memory\n");
        status = EXIT_INTERNAL;
        goto out;
    }
    {
        size_t n0 = c.plan.n_samples < 1000 ? (size_t)c.plan.n_samples : 1000;
        static double x0[1000 * KCS_SPEC_MAX_FREE];
        double lo[KCS_SPEC_MAX_TARGETS], hi[KCS_SPEC_MAX_TARGETS], val[KCS_SPEC_MAX_TARGETS];
        for (size_t t = 0; t < c.m; t++) {
            lo[t] = HUGE_VAL;
            hi[t] = -HUGE_VAL;
        }
        kcs_explore_samples(&c.plan, 0, n0, x0, NULL);
        kcs_vehicle v = *kcs_design_vehicle(spec->base);
        for (size_t k = 0; k < n0; k++) {
            evaluate(&c, &v, x0 + k * c.n, val);
            for (size_t t = 0; t < c.m; t++)
                if (isfinite(val[t])) {
                    lo[t] = fmin(lo[t], val[t]);
                    hi[t] = fmax(hi[t], val[t]);
                }
        }
        for (size_t t = 0; t < c.m; t++) {
            double w = 0.1 * (hi[t] - lo[t]);
            kcs_explore_stat_init(&s.stat[t], lo[t] - w, hi[t] + w, (unsigned)bins);
            s.worst_margin[t] = HUGE_VAL;
            s.worst_value[t] = (double)NAN;
        }
    }

    uint64_t nblocks = block_count(&c);
#ifdef KCS_WITH_MPI
    int mpi_size = 1, mpi_rank = 0;
    {
        int inited = 0;
        MPI_Initialized(&inited);
        if (!inited)
            MPI_Init(NULL, NULL);
        MPI_Comm_size(MPI_COMM_WORLD, &mpi_size);
        MPI_Comm_rank(MPI_COMM_WORLD, &mpi_rank);
        if (mpi_size > 1)
            jobs = (uint64_t)mpi_size; /* one worker per rank */
    }
#endif
    unsigned J = (unsigned)(jobs < nblocks ? jobs : nblocks);
    for (unsigned w = 0; w < J; w++) {
        rows[w] = tmpfile();
        vals[w] = tmpfile();
        if (!rows[w] || !vals[w]) {
            fprintf(stderr, "kcsteer explore: cannot create a temporary file: %s\n", strerror(errno));
            status = EXIT_IO;
            goto out;
        }
    }
    struct sigaction sa, old_int, old_term;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    fflush(stdout);
    fflush(stderr);
    unsigned started = 0;
    int forwarded = 0, failed = 0, worker_interrupted = 0;
#ifdef KCS_WITH_MPI
    if (mpi_size > 1) {
        /* Rank r is worker r; the ranks past the block count have nothing to do. */
        int st = (unsigned)mpi_rank < J ? run_worker(&c, (unsigned)mpi_rank, J, rows[mpi_rank], vals[mpi_rank]) : 0;
        if (mpi_rank != 0) {
            if ((unsigned)mpi_rank < J) {
                mpi_send_file(rows[mpi_rank], st != 0 && st != 130);
                mpi_send_file(vals[mpi_rank], st != 0 && st != 130);
            }
            for (unsigned w = 0; w < 256; w++) {
                if (rows[w])
                    fclose(rows[w]);
                if (vals[w])
                    fclose(vals[w]);
            }
            free(s.stat);
            kcs_spec_free(spec);
            MPI_Finalize();
            return st == 130 ? EXIT_OK : st;
        }
        worker_interrupted = st == 130;
        failed = st != 0 && st != 130;
        for (unsigned w = 1; w < J; w++)
            if (mpi_recv_file(rows[w], (int)w) || mpi_recv_file(vals[w], (int)w))
                failed = 1;
        MPI_Finalize();
        goto merge;
    }
#endif
    for (unsigned w = 0; w < J; w++) {
        pid_t pid = fork();
        if (pid < 0) {
            fprintf(stderr, "kcsteer explore: fork failed: %s\n", strerror(errno));
            status = EXIT_INTERNAL;
            interrupted = 1;
            break;
        }
        if (pid == 0)
            _exit(run_worker(&c, w, J, rows[w], vals[w]));
        pids[w] = pid;
        started++;
    }
    unsigned running = started;
    double t0 = now_s(), last = 0.0;
    while (running > 0) {
        if (interrupted && !forwarded) {
            for (unsigned w = 0; w < started; w++)
                if (pids[w] > 0)
                    kill(pids[w], SIGINT);
            forwarded = 1;
        }
        int ws;
        pid_t pid = waitpid(-1, &ws, WNOHANG);
        if (pid > 0) {
            for (unsigned w = 0; w < started; w++)
                if (pids[w] == pid) {
                    pids[w] = -1;
                    running--;
                    if (WIFEXITED(ws) && WEXITSTATUS(ws) == 130)
                        worker_interrupted = 1;
                    else if (!WIFEXITED(ws) || WEXITSTATUS(ws) != 0) {
                        if (WIFSIGNALED(ws))
                            fprintf(stderr, "kcsteer explore: worker %u killed by signal %d\n", w, WTERMSIG(ws));
                        else
                            fprintf(stderr, "kcsteer explore: worker %u failed (exit %d)\n", w, WEXITSTATUS(ws));
                        failed = 1;
                        if (!interrupted)
                            interrupted = 1; /* stop the others */
                    }
                }
            continue;
        }
        if (pid < 0 && errno != EINTR)
            break;
        double t = now_s();
        if (progress && t - last >= 0.2) {
            uint64_t done = 0;
            for (unsigned w = 0; w < started; w++) {
                struct stat st;
                if (fstat(fileno(vals[w]), &st) == 0)
                    done += (uint64_t)st.st_size / (c.m * sizeof(double));
            }
            double rate = (double)done / (t - t0 + 1e-9);
            double eta = rate > 0 ? (double)(c.plan.n_samples - done) / rate : 0.0;
            fprintf(stderr, "\rexplore: %llu/%llu samples  %.0f/s  ETA %.0f s   ", (unsigned long long)done,
                    (unsigned long long)c.plan.n_samples, rate, eta);
            last = t;
        }
        struct timespec ts = {0, 20000000};
        nanosleep(&ts, NULL);
    }
    if (progress)
        fputc('\n', stderr);
#ifdef KCS_WITH_MPI
merge:
#endif
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    if (failed || status != EXIT_OK) {
        fprintf(stderr, "kcsteer explore: a worker failed; no output written\n");
        if (status == EXIT_OK)
            status = EXIT_COMPUTE;
        goto out;
    }

    /* The complete prefix: blocks in index order while their worker finished them. */
    uint64_t done_w[256], prefix = 0;
    for (unsigned w = 0; w < J; w++) {
        fseek(vals[w], 0, SEEK_END);
        done_w[w] = (uint64_t)ftell(vals[w]) / (c.m * sizeof(double));
        rewind(vals[w]);
        rewind(rows[w]);
    }
    for (uint64_t b = 0; b < nblocks; b++) {
        uint64_t before = (b / J) * KCS_EXPLORE_BLOCK, sz = block_size(&c, b);
        uint64_t have = done_w[b % J] > before ? done_w[b % J] - before : 0;
        prefix += have < sz ? have : sz;
        if (have < sz)
            break;
    }
    int partial = prefix < c.plan.n_samples || worker_interrupted || interrupted;

    out_stream o;
    if (out_open(&o, co.output)) {
        status = EXIT_IO;
        goto out;
    }
    if (c.json) {
        fprintf(o.f, "{\"explore\":{\"method\":\"%s\",\"samples\":%llu,\"done\":%llu,\"partial\":%s}}\n",
                method_name(c.plan.method), (unsigned long long)c.plan.n_samples, (unsigned long long)prefix,
                partial ? "true" : "false");
    } else {
        if (partial)
            fprintf(o.f, "# PARTIAL: interrupted after %llu of %llu samples\n", (unsigned long long)prefix,
                    (unsigned long long)c.plan.n_samples);
        fputs("sample", o.f);
        for (size_t i = 0; i < c.n; i++) {
            fputc(',', o.f);
            csv_str(o.f, c.names[0][i]);
        }
        for (size_t k = 0; k < 2; k++)
            for (size_t t = 0; t < c.m; t++) {
                fputc(',', o.f);
                csv_str(o.f, c.names[k + 1][t]);
            }
        fputs(",met_all\n", o.f);
    }
    {
        char *line = NULL;
        size_t cap = 0;
        double val[KCS_SPEC_MAX_TARGETS];
        for (uint64_t k = 0; k < prefix; k++) {
            unsigned w = (unsigned)((k / KCS_EXPLORE_BLOCK) % J);
            ssize_t len = getline(&line, &cap, rows[w]);
            if (len <= 0 || fread(val, sizeof(double), c.m, vals[w]) != c.m) {
                fprintf(stderr, "kcsteer explore: cannot read a worker's temporary file\n");
                status = EXIT_IO;
                break;
            }
            fwrite(line, 1, (size_t)len, o.f);
            int all = 1;
            for (size_t t = 0; t < c.m; t++) {
                kcs_explore_stat_add(&s.stat[t], val[t]);
                double mg = kcs_explore_margin(&spec->targets[t], val[t]);
                if (mg >= 0.0)
                    s.met[t]++;
                else
                    all = 0;
                if (mg < s.worst_margin[t]) {
                    s.worst_margin[t] = mg;
                    s.worst_index[t] = k;
                    s.worst_value[t] = val[t];
                }
            }
            s.met_all += (uint64_t)all;
        }
        free(line);
    }
    int os = out_close(&o, status == EXIT_OK);
    if (status == EXIT_OK)
        status = os;
    if (status != EXIT_OK)
        goto out;
    write_summary_text(stderr, &c, &s, prefix, partial);
    if (summary_path) {
        out_stream so;
        if (out_open(&so, summary_path)) {
            status = EXIT_IO;
            goto out;
        }
        write_summary_json(so.f, &c, &s, prefix, partial);
        status = out_close(&so, 1);
        if (status != EXIT_OK)
            goto out;
    }
    if (partial) {
        fprintf(stderr, "kcsteer explore: interrupted: %llu of %llu samples written (partial)\n",
                (unsigned long long)prefix, (unsigned long long)c.plan.n_samples);
        status = 130;
    }
out:
    for (unsigned w = 0; w < 256; w++) {
        if (rows[w])
            fclose(rows[w]);
        if (vals[w])
            fclose(vals[w]);
    }
    free(s.stat);
    kcs_spec_free(spec);
    return status;
}
