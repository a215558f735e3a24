/* SPDX-License-Identifier: MIT */
/* kcsteer command line: option values with units, design loading and diagnostics. */
#include <stdarg.h>
#include <signal.h>
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "values.h"

void cli_usage_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "kcsteer %s: ", cmd);
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\nTry 'kcsteer %s --help'.\n", cmd);
    va_end(ap);
}

int cli_check_range(const char *cmd, const char *opt, const char *val, double x, double lo,
                    double hi, double per_unit, const char *unit, const char *why)
{
    if (x >= lo && x <= hi)
        return 0;
    cli_usage_error(cmd, "%s %s: must be between %g and %g %s (%s)", opt, val, lo / per_unit,
                    hi / per_unit, unit, why);
    return -1;
}

int cli_parse_format(out_format *out, const char *arg, int allow_md)
{
    if (strcmp(arg, "text") == 0)
        *out = FMT_TEXT;
    else if (strcmp(arg, "json") == 0)
        *out = FMT_JSON;
    else if (strcmp(arg, "csv") == 0)
        *out = FMT_CSV;
    else if (allow_md && strcmp(arg, "md") == 0)
        *out = FMT_MD;
    else
        return -1;
    return 0;
}

int cli_parse_quantity(double *out, const char *opt, const char *arg, const char *default_unit)
{
    kcs_error e;
    if (kcs_quantity_parse_as(out, arg, default_unit, NULL, &e) != KCS_OK) {
        fprintf(stderr, "kcsteer: %s: %s\n", opt, e.message);
        return -1;
    }
    return 0;
}

/* The unit text after the number in @p tok ("m/s" in "20 m/s"), or NULL. */
static const char *unit_part(const char *tok)
{
    const char *p = tok;
    while (isspace((unsigned char)*p))
        p++;
    if (*p == '+' || *p == '-')
        p++;
    while (isdigit((unsigned char)*p) || *p == '.')
        p++;
    if ((*p == 'e' || *p == 'E') && (isdigit((unsigned char)p[1]) ||
                                      ((p[1] == '+' || p[1] == '-') && isdigit((unsigned char)p[2])))) {
        p += 2;
        while (isdigit((unsigned char)*p))
            p++;
    }
    while (isspace((unsigned char)*p))
        p++;
    return *p ? p : NULL;
}

static int has_unit(const char *tok)
{
    return unit_part(tok) != NULL;
}

int cli_parse_list(double *out, size_t cap, size_t *n, const char *opt, const char *arg,
                   const char *default_unit)
{
    *n = 0;
    if (!*arg) {
        fprintf(stderr, "kcsteer: %s: expected a comma-separated list\n", opt);
        return -1;
    }
    char *copy = strdup(arg);
    if (!copy)
        return -1;
    const char *last = strrchr(arg, ',');
    const char *last_unit = unit_part(last ? last + 1 : arg);
    int rc = 0;
    /* Split by hand: strtok would read "10,,20" as "10,20" and hide a missing value. */
    for (char *tok = copy, *end;; tok = end + 1) {
        end = strchr(tok, ',');
        if (end)
            *end = '\0';
        if (!*tok) {
            fprintf(stderr, "kcsteer: %s: value %zu of '%s' is empty\n", opt, *n + 1, arg);
            rc = -1;
            break;
        }
        if (*n >= cap) {
            fprintf(stderr, "kcsteer: %s: at most %zu values\n", opt, cap);
            rc = -1;
            break;
        }
        /* A unit written once at the end ("20,30,50 m/s") applies to the bare values
         * before it: a bare speed is refused, and the list would repeat it. */
        char with_unit[160];
        const char *lu = last_unit ? last_unit : "";
        const size_t tl = strlen(tok), ul = strlen(lu);
        if (end && ul && !has_unit(tok) && tl + ul + 2 <= sizeof with_unit) {
            memcpy(with_unit, tok, tl);
            with_unit[tl] = ' ';
            memcpy(with_unit + tl + 1, lu, ul + 1);
            tok = with_unit;
        }
        if (cli_parse_quantity(&out[*n], opt, tok, default_unit)) {
            rc = -1;
            break;
        }
        (*n)++;
        if (!end)
            break;
    }
    free(copy);
    return rc;
}

void cli_print_error(const kcs_error *e)
{
    if (e->code == KCS_EINTR) {
        cli_interrupted();
        return;
    }
    char buf[1400];
    kcs_error_format(e, buf, sizeof buf);
    fprintf(stderr, "%s\n", buf);
}

int cli_exit_for(int status)
{
    switch (status) {
    case KCS_OK: return EXIT_OK;
    case KCS_ESYNTAX:
    case KCS_ESCHEMA:
    case KCS_ERANGE: return EXIT_INPUT;
    case KCS_EIO: return EXIT_IO;
    case KCS_ENUMERIC:
    case KCS_ENOCONVERGE:
    case KCS_EINFEASIBLE: return EXIT_COMPUTE;
    case KCS_EINTR: return cli_interrupted(); /* says so once */
    default: return EXIT_INTERNAL;
    }
}

int cli_exit_for_input(int status)
{
    return status == KCS_EIO ? EXIT_INPUT : cli_exit_for(status);
}

size_t cli_print_warnings(const kcs_design *d, int as_errors)
{
    kcs_diag_list w;
    kcs_diag_init(&w);
    size_t n = kcs_design_warnings(&w, d);
    char buf[1400];
    for (size_t i = 0; i < w.count; i++) {
        if (as_errors)
            kcs_error_format(&w.items[i], buf, sizeof buf);
        else
            kcs_warning_format(&w.items[i], buf, sizeof buf);
        fprintf(stderr, "%s\n", buf);
    }
    if (w.dropped)
        fprintf(stderr, "%s: note: %zu more warnings not shown\n", kcs_design_path(d), w.dropped);
    kcs_diag_dispose(&w);
    return n;
}

kcs_design *cli_load_design(const char *path)
{
    kcs_diag_list diags;
    kcs_diag_init(&diags);
    kcs_design *d = NULL;
    cli_note_input(path, "input design");
    int rc = kcs_design_load_file(&d, path, &diags);
    if (rc == KCS_OK)
        rc = kcs_design_check_analysable(d, &diags);
    for (size_t i = 0; i < diags.count; i++)
        cli_print_error(&diags.items[i]);
    if (diags.dropped)
        fprintf(stderr, "%s: note: %zu more problems not shown\n", path, diags.dropped);
    kcs_diag_dispose(&diags);
    if (rc != KCS_OK) {
        kcs_design_free(d);
        return NULL;
    }
    for (int rear = 0; rear < 2; rear++) /* no output may replace a tyre file read */
        cli_note_input(kcs_design_tyre_path(d, rear), "input property file");
    cli_print_warnings(d, 0);
    return d;
}

int cli_load_spec(kcs_spec **spec, const char *path)
{
    kcs_diag_list diags;
    kcs_diag_init(&diags);
    *spec = NULL;
    int rc = kcs_spec_load_file(spec, path, &diags);
    for (size_t i = 0; i < diags.count; i++)
        cli_print_error(&diags.items[i]);
    kcs_diag_dispose(&diags);
    return rc;
}

int cli_check_spec_base(const kcs_spec *spec)
{
    cli_print_warnings(spec->base, 0);
    return cli_check_analysable(spec->base);
}

int cli_out_of_memory(const char *cmd, kcs_design *d)
{
    fprintf(stderr, "kcsteer %s: out of memory\n", cmd);
    kcs_design_free(d);
    return EXIT_INTERNAL;
}

int opt_is_help(const char *arg)
{
    return strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0;
}

int cli_load_bicycle(kcs_design **d, kcs_bicycle *bike, kcs_budget *budget, const char *file)
{
    *d = cli_load_design(file);
    if (!*d)
        return EXIT_INPUT;
    kcs_error e;
    const kcs_vehicle *v = kcs_design_vehicle(*d);
    if (kcs_budget_compute(budget, v, 0.0, &e) != KCS_OK) {
        int status = cli_analysis_failed(*d, &e);
        kcs_design_free(*d);
        *d = NULL;
        return status;
    }
    kcs_budget_bicycle(bike, v, budget);
    return 0;
}

int cli_is_spec_file(const char *path)
{
    FILE *f;
    kcs_error e;
    if (kcs_fileio_open_input(&f, path, &e) != KCS_OK)
        return 0; /* the loader says why */
    char line[512];
    int spec = 0;
    while (!spec && fgets(line, sizeof line, f))
        spec = strncmp(line, "design:", 7) == 0;
    fclose(f);
    return spec;
}

volatile sig_atomic_t cli_stop_requested;

static void on_stop(int sig)
{
    (void)sig;
    cli_stop_requested = 1;
}

void cli_catch_stop(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    kcs_stop_flag_set(&cli_stop_requested);
}

int cli_interrupted(void)
{
    static int said;
    if (!said)
        fprintf(stderr, "%s: interrupted; no output written\n", cli_command);
    said = 1;
    return EXIT_INTERRUPTED;
}
