/* SPDX-License-Identifier: MIT */
/*
 * kcsteer command line: the options of a command from its table of cli_opt entries, read
 * with getopt_long by kcsteer's rules and messages instead of getopt's (opterr = 0):
 *  - a long option is matched by its whole name only (getopt_long would take "--spe"
 *    for --speed): anything else is "unknown option 'TOKEN'";
 *  - the short options are -o (also -o=FILE) and -h, each alone;
 *  - a valued option is given at most once (a repeat would silently keep the last
 *    value), except those that collect a list (CLI_STRINGS, .many: report --compare and
 *    --test, sensitivity --metric); -o is --output;
 *  - "--" is not an end-of-options marker (no command takes a file named "-x").
 * Options and arguments are read in command-line order (optstring "-"), each as it comes:
 * the first bad one is the one reported.
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

/* The ids (struct option.val) of the getopt_long table cli_parse() builds: -o and -h are
 * 'o' and 'h', entry k of the command's table is OPT_OWN + k. */
enum {
    ARG = 1, /* a positional argument */
    OPT_FORMAT = 256,
    OPT_OWN = 300,
};

/* Reading argv against a getopt_long table. */
typedef struct reader {
    const char *cmd;
    int argc;
    char **argv;
    const struct option *opts; /* ending with {0} */
    const cli_opt *decl;       /* the entries behind ids OPT_OWN + k */
    const char *token;         /* the argv element last returned (for messages) */
    unsigned char seen[CLI_MAX_OPTIONS + 1];
} reader;

/* The table entry of long option token @p t ("--name" or "--name=value"), or -1. */
static int find_long(const reader *a, const char *t)
{
    const char *name = t + 2;
    size_t n = strcspn(name, "=");
    for (int k = 0; a->opts[k].name; k++)
        if (strlen(a->opts[k].name) == n && strncmp(a->opts[k].name, name, n) == 0)
            return k;
    return -1;
}

static int find_val(const reader *a, int val)
{
    for (int k = 0; a->opts[k].name; k++)
        if (a->opts[k].val == val)
            return k;
    return -1;
}

/* The option at table entry @p k is met: refuse a repeat of a valued one. */
static int first_time(reader *a, int k)
{
    const struct option *o = &a->opts[k];
    const cli_opt *d = o->val >= OPT_OWN ? &a->decl[o->val - OPT_OWN] : NULL;
    if (o->has_arg == no_argument || (d && (d->many || d->kind == CLI_STRINGS)))
        return 1;
    int id = find_val(a, o->val); /* -o and --output share one entry's flag */
    if (a->seen[id]) {
        cli_usage_error(a->cmd, "option '--%s' given more than once", a->opts[id].name);
        return 0;
    }
    a->seen[id] = 1;
    return 1;
}

/* Which table entry the token @p t names, by kcsteer's rules; -1 when none. */
static int entry_of(const reader *a, const char *t)
{
    if (t[1] == '-')
        return t[2] ? find_long(a, t) : -1;
    if ((t[1] == 'o' || t[1] == 'h') && (t[2] == '\0' || (t[1] == 'o' && t[2] == '=')))
        return find_val(a, t[1]);
    return -1;
}

/*
 * The next option or argument, in command-line order: its id with *val its value (NULL for
 * a flag), ARG with *val the argument, 0 at the end, '?' for an unknown option (a->token;
 * nothing printed), -1 for a usage error already printed (a missing value, a repeat).
 */
static int next(reader *a, const char **val)
{
    int at = optind ? optind : 1;
    *val = NULL;
    if (at >= a->argc)
        return 0;
    const char *t = a->argv[at];
    a->token = t;
    if (t[0] == '-' && t[1] != '\0') {
        int k = entry_of(a, t);
        if (k < 0) {
            optind = at + 1;
            return '?';
        }
        if (!first_time(a, k))
            return -1;
    }
    int longindex = -1;
    int c = getopt_long(a->argc, a->argv, "-:o:h", a->opts, &longindex);
    if (c == -1)
        return 0;
    if (c == ':') {
        /* the token name, as given: "--output" or "-o" */
        cli_usage_error(a->cmd, "option '%.*s' needs a value", (int)strcspn(t, "="), t);
        return -1;
    }
    if (c == '?') /* a value given to an option that takes none: --strict=1 */
        return '?';
    *val = optarg;
    if (c == 'o' && t[1] == 'o' && t[2] == '=')
        *val = t + 3;
    return c == 1 ? ARG : c;
}

void cli_usage_template(const char *cmd, const char *tmpl, const char *val)
{
    const char *at = strstr(tmpl, "%s");
    if (!at) {
        cli_usage_error(cmd, "%s", tmpl);
        return;
    }
    cli_usage_error(cmd, "%.*s%s%s", (int)(at - tmpl), tmpl, val, at + 2);
}

int cli_read_ay(const char *cmd, const cli_opt *o, const char *val)
{
    double *ay = o->dest;
    if (cli_parse_quantity(ay, "--ay", val, "g"))
        return -1;
    if (*ay < 0.0) {
        cli_usage_error(cmd, "--ay must be >= 0 (the budget is symmetric)");
        return -1;
    }
    return 0;
}

/* A quantity or each element of a list, @p x[0..n): > 0 when asked, then in the range. */
static int check_values(const char *cmd, const cli_opt *o, const char *opt, const char *val,
                        const double *x, size_t n)
{
    for (size_t k = 0; k < n; k++) {
        if (o->positive && !(x[k] > 0.0)) {
            cli_usage_error(cmd, "%s must be > 0", opt);
            return -1;
        }
        if (o->per_unit != 0.0 && cli_check_range(cmd, opt, val, x[k], o->min, o->max,
                                                  o->per_unit, o->range_unit, o->why))
            return -1;
    }
    return 0;
}

/* The value @p val of option @p o, by its kind; 0, or -1 after a usage error. */
static int read_value(const char *cmd, const cli_opt *o, const char *val)
{
    char opt[64];
    snprintf(opt, sizeof opt, "--%s", o->name ? o->name : "");
    double *x = o->dest;
    switch (o->kind) {
    case CLI_FLAG: *(int *)o->dest = 1; return 0;
    case CLI_STRING: *(const char **)o->dest = val; return 0;
    case CLI_ARGS:
        if (o->call)
            return o->call(cmd, o, val);
        /* fall through - the arguments are collected as strings */
    case CLI_STRINGS:
        if (*o->count == o->cap) {
            char cap[24];
            snprintf(cap, sizeof cap, "%zu", o->cap);
            cli_usage_template(cmd, o->why, cap);
            return -1;
        }
        ((const char **)o->dest)[(*o->count)++] = val;
        return 0;
    case CLI_QUANTITY:
        return cli_parse_quantity(x, opt, val, o->unit) ? -1 : check_values(cmd, o, opt, val, x, 1);
    case CLI_WHOLE:
        if (cli_parse_quantity(x, opt, val, NULL) || !(*x >= o->min) || *x > o->max ||
            *x != floor(*x)) {
            cli_usage_error(cmd, "%s is a whole number from %.0f to %.0f", opt, o->min, o->max);
            return -1;
        }
        return 0;
    case CLI_LIST:
        return cli_parse_list(x, o->cap, o->count, opt, val, o->unit)
                   ? -1 : check_values(cmd, o, opt, val, x, *o->count);
    case CLI_NAME:
        for (int k = 0; o->names[k]; k++)
            if (strcmp(val, o->names[k]) == 0) {
                *(int *)o->dest = k;
                return 0;
            }
        cli_usage_template(cmd, o->why, val);
        return -1;
    case CLI_CALL: return o->call(cmd, o, val);
    }
    return -1;
}

/* The common options and arguments: --help, --format, -o, the one design file. */
static int common(reader *a, const char *help, common_opts *c, int id, const char *val)
{
    switch (id) {
    case 'h':
        fputs(help, stdout);
        return EXIT_OK;
    case OPT_FORMAT:
        if (cli_parse_format(&c->format, val, 0)) {
            cli_usage_error(a->cmd, "unknown format '%s' (text, json or csv)", val);
            return EXIT_USAGE;
        }
        return -1;
    case 'o':
        c->output = val;
        return -1;
    case ARG:
        if (!c)
            break;
        if (c->file) {
            cli_usage_error(a->cmd, "unexpected argument '%s' (one design file only)", val);
            return EXIT_USAGE;
        }
        c->file = val;
        return -1;
    case -1:
        return EXIT_USAGE;
    default:
        break;
    }
    cli_usage_error(a->cmd, "unknown option '%s'", a->token);
    return EXIT_USAGE;
}

/* What cli_parse() does with option or argument @p id: -1 to go on, or the exit status to
 * return now. @p args is the table's CLI_ARGS entry, or NULL. */
static int take(reader *a, const char *help, const cli_opt *args, common_opts *c, int id,
                const char *val)
{
    if (id >= OPT_OWN) {
        const cli_opt *o = &a->decl[id - OPT_OWN];
        if (read_value(a->cmd, o, val))
            return EXIT_USAGE;
        if (o->given)
            *o->given = 1;
        if (o->arg)
            *o->arg = val;
        return -1;
    }
    if (args && !args->call && !args->count && (id == '?' || id == ARG)) {
        cli_usage_template(a->cmd, args->why, a->token); /* schema: no argument at all */
        return EXIT_USAGE;
    }
    if (args && id == ARG)
        return read_value(a->cmd, args, val) ? EXIT_USAGE : -1;
    return common(a, help, c, id, val);
}

int cli_parse(const char *cmd, int argc, char **argv, const cli_opt *opts, const char *help,
              common_opts *c)
{
    struct option table[CLI_MAX_OPTIONS + 1];
    size_t n = 0;
    int own_format = 0;
    const cli_opt *args = NULL;
    for (int k = 0; opts[k].name || opts[k].kind; k++) {
        if (n + 3 > CLI_MAX_OPTIONS) { /* a table that cannot be read: a defect of the command */
            fprintf(stderr, "kcsteer %s: internal error: more than %d options\n", cmd,
                    CLI_MAX_OPTIONS - 3);
            return EXIT_INTERNAL;
        }
        if (opts[k].kind == CLI_ARGS) {
            args = &opts[k];
            continue;
        }
        own_format |= strcmp(opts[k].name, "format") == 0;
        table[n++] = (struct option){opts[k].name,
                                     opts[k].kind == CLI_FLAG ? no_argument : required_argument,
                                     NULL, OPT_OWN + k};
    }
    if (c && !own_format)
        table[n++] = (struct option){"format", required_argument, NULL, OPT_FORMAT};
    if (c)
        table[n++] = (struct option){"output", required_argument, NULL, 'o'};
    table[n++] = (struct option){"help", no_argument, NULL, 'h'};
    table[n] = (struct option){0};
    reader a = {cmd, argc, argv, table, opts, NULL, {0}};
    opterr = 0;
    optind = 0; /* glibc: start over */
    const char *val;
    for (int id; (id = next(&a, &val)) != 0;) {
        int r = take(&a, help, args, c, id, val);
        if (r >= 0)
            return r;
    }
    return -1;
}

int cli_parse_design(const char *cmd, int argc, char **argv, const cli_opt *opts,
                     const char *help, common_opts *c)
{
    int parsed = cli_parse(cmd, argc, argv, opts, help, c);
    if (parsed < 0 && !c->file) {
        cli_usage_error(cmd, "missing design file");
        return EXIT_USAGE;
    }
    return parsed;
}

int cli_parse_load(kcs_design **d, const char *cmd, int argc, char **argv, const cli_opt *opts,
                   const char *help, common_opts *c)
{
    *d = NULL;
    int parsed = cli_parse_design(cmd, argc, argv, opts, help, c);
    if (parsed >= 0)
        return parsed;
    *d = cli_load_design(c->file);
    return *d ? -1 : EXIT_INPUT;
}
