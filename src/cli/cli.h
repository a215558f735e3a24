/* SPDX-License-Identifier: MIT */
/* kcsteer command line: shared declarations of the subcommands, options and writers. */
#ifndef KCS_CLI_H
#define KCS_CLI_H

#include <signal.h>
#include <stddef.h>
#include <stdio.h>

#include <kcsteer/kcsteer.h>

/** Exit statuses (README "Exit status"). */
enum {
    EXIT_OK = 0,
    EXIT_INPUT = 1,    ///< input invalid, or a design that cannot be analysed; located diagnostics
    EXIT_USAGE = 2,    ///< bad command-line arguments, or an option outside the model's range
    EXIT_COMPUTE = 3,  ///< targets not met, or no result for a valid design (no convergence, ...)
    EXIT_IO = 4,       ///< an output could not be written
    EXIT_INTERNAL = 70,
};

typedef enum out_format { FMT_TEXT, FMT_JSON, FMT_CSV, FMT_MD } out_format;

/** Options common to the analysis commands. */
typedef struct common_opts {
    out_format format;
    const char *output;   ///< -o FILE, or NULL for stdout
    const char *file;     ///< the design
} common_opts;

/* args.c */
/** Parse "text|json|csv" (and "md" where @p allow_md); prints a usage error. */
int cli_parse_format(out_format *out, const char *arg, int allow_md);
/** Parse a quantity with a default unit, checked by dimension; prints a usage error. */
int cli_parse_quantity(double *out, const char *opt, const char *arg, const char *default_unit);
/** Parse a comma-separated list of quantities. */
int cli_parse_list(double *out, size_t cap, size_t *n, const char *opt, const char *arg,
                   const char *default_unit);
void cli_usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/** Set by SIGINT or SIGTERM once cli_catch_stop() is called: long runs finish the current
 *  step, then stop and say so (exit 130). */
extern volatile sig_atomic_t cli_stop_requested;
void cli_catch_stop(void);
/** 1 when @p path has a top-level `design:` key, which a spec has and a design never
 *  does (a spec in flow style is not recognised); 0 otherwise or when unreadable. */
int cli_is_spec_file(const char *path);
/** Load a design, printing every diagnostic to stderr; NULL on failure. */
kcs_design *cli_load_design(const char *path);
/** The findings of a check as JSON on @p f: {"file", "valid", "diagnostics": [...]}. */
void cli_write_diag_json(FILE *f, const char *file, int valid, const kcs_diag_list *diags);
/** Print one kcs_error to stderr in GNU format. */
void cli_print_error(const kcs_error *e);
/** Exit status for a library status code. */
int cli_exit_for(int status);

/* output.c: output to stdout or atomically to a file (temporary file, then rename). */
typedef struct out_stream {
    FILE *f;
    char *path;
    char *tmp;
} out_stream;
int out_open(out_stream *o, const char *path);
/** Finish: flush, and rename into place when writing to a file. Returns an exit status. */
int out_close(out_stream *o, int ok);

/** Writes one output format of a command's result @p ctx to @p f. */
typedef void (*out_writer)(FILE *f, const void *ctx);
/** out_open(), @p w, out_close(): returns the exit status (EXIT_IO when not written). */
int out_write(const char *path, out_writer w, const void *ctx);

/* A small JSON writer. */
typedef struct json {
    FILE *f;
    int depth;
    int first[32];
    int after_key;
} json;
void json_init(json *j, FILE *f);
void json_begin_object(json *j);
void json_end_object(json *j);
void json_begin_array(json *j);
void json_end_array(json *j);
void json_key(json *j, const char *key);
void json_num(json *j, double v);      ///< null when not finite
void json_int(json *j, long v);
void json_str(json *j, const char *s);
void json_bool(json *j, int v);
void json_null(json *j);
void json_kv_num(json *j, const char *key, double v);
void json_kv_str(json *j, const char *key, const char *s);
void json_finish(json *j);
/** "key": [numbers] (null where not finite) and "key": [strings]. */
void json_kv_num_array(json *j, const char *key, const double *v, size_t n);
void json_kv_str_array(json *j, const char *key, const char *const *s, size_t n);
/** CSV field quoting. */
void csv_str(FILE *f, const char *s);
/** A number for CSV: %.12g, empty when not finite. */
void csv_num(FILE *f, double v);

/* Subcommands. */
int cmd_check(int argc, char **argv);
int cmd_budget(int argc, char **argv);
int cmd_trim(int argc, char **argv);
int cmd_dynamics(int argc, char **argv);
int cmd_response(int argc, char **argv);
int cmd_schema(int argc, char **argv);
int cmd_roll(int argc, char **argv);
int cmd_steering(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_oncentre(int argc, char **argv);
int cmd_check_spec(int argc, char **argv);
int cmd_optimise(int argc, char **argv);
int cmd_sensitivity(int argc, char **argv);
int cmd_compare(int argc, char **argv);
int cmd_explore(int argc, char **argv);
int cmd_report(int argc, char **argv);

#define RAD2DEG KCS_DEG_PER_RAD
#define MPS2_PER_G KCS_G_MPS2
/** rad/(m/s^2) -> deg/g */
#define DEG_PER_G(x) ((x) * KCS_DEG_PER_RAD * KCS_G_MPS2)

#endif

/**
 * Match option @p name at argv[*i] as "--name VALUE" or "--name=VALUE"; on a match
 * set *val (advancing *i past a separate value) and return 1; return -1 when the
 * value is missing (usage error printed), 0 when argv[*i] is another option.
 */
int opt_value(int argc, char **argv, int *i, const char *name, const char **val, const char *cmd);
/** 1 if argv[i] is --help or -h. */
int opt_is_help(const char *arg);
/**
 * Handle the options every analysis command shares (--format, -o/--output, --help)
 * and the positional design file. Returns 1 when argv[*i] was consumed, 0 when it is
 * not a common option, -1 on a usage error, 2 when help was printed.
 */
int common_option(int argc, char **argv, int *i, common_opts *c, const char *cmd,
                  const char *help);
/**
 * common_option() for a command whose own options were tried first: returns -1 when
 * argv[*i] was consumed, else the exit status to return now (help printed: 0, usage
 * error or unknown option: 2).
 */
int common_option_or_exit(int argc, char **argv, int *i, common_opts *c, const char *cmd,
                          const char *help);
/**
 * Match --ay G (g by default, >= 0) or --speed V (m/s by default, > 0) at argv[*i] and
 * store it in SI. Returns 1 when matched, 0 when argv[*i] is another option, -1 on a usage
 * error (printed).
 */
int cli_opt_ay_speed(int argc, char **argv, int *i, const char *cmd, double *ay_mps2,
                     double *speed_mps);
/** Check that the design file was given. */
int common_finish(const common_opts *c, const char *cmd);
/**
 * Load @p file and build its 2-DOF model (effective stiffnesses of the 0 g budget),
 * printing any problem. Returns 0, or the exit status to return (the design is freed).
 */
int cli_load_bicycle(kcs_design **d, kcs_bicycle *bike, kcs_budget *budget, const char *file);
