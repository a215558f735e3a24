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
    EXIT_INTERRUPTED = 130, ///< SIGINT or SIGTERM: abandoned, no output written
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
/** Parse a comma-separated list of quantities; an empty element ("10,,20") is an error. */
int cli_parse_list(double *out, size_t cap, size_t *n, const char *opt, const char *arg,
                   const char *default_unit);
void cli_usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/**
 * Range check of an option's value @p x (SI): when it is not in [lo, hi] (or not a
 * number), print "kcsteer CMD: OPT VAL: must be between LO and HI UNIT (WHY)" with the
 * bounds divided by @p per_unit, and return -1; else 0.
 */
int cli_check_range(const char *cmd, const char *opt, const char *val, double x, double lo,
                    double hi, double per_unit, const char *unit, const char *why);
/** The speed range of the vehicle models on the command line, m/s, and why. */
#define CLI_SPEED_MIN_MPS 1.0
#define CLI_SPEED_MAX_MPS 100.0
#define CLI_SPEED_WHY "the vehicle models' range: tyres need a rolling speed, and 100 m/s " \
                      "is 360 km/h"
/** Why a speed-sensitive assist's speed (0 allowed: parking) stops at 100 m/s. */
#define CLI_ASSIST_SPEED_WHY "the speed of a speed-sensitive assist: 0 is parking, and 100 m/s " \
                             "is 360 km/h"
/** Set by SIGINT or SIGTERM once cli_catch_stop() is called: long runs finish the current
 *  step, then stop and say so (exit 130). */
extern volatile sig_atomic_t cli_stop_requested;
/** Catch SIGINT and SIGTERM into cli_stop_requested, which is also installed as the
 *  library's stop flag (kcs_stop_flag_set): main() calls it for every command. */
void cli_catch_stop(void);
/** Print "kcsteer CMD: interrupted; no output written" (once per run) and return
 *  EXIT_INTERRUPTED. */
int cli_interrupted(void);
/** 1 when @p path has a top-level `design:` key, which a spec has and a design never
 *  does (a spec in flow style is not recognised); 0 otherwise or when unreadable. */
int cli_is_spec_file(const char *path);
/**
 * Print the plausibility warnings of @p d to stderr (kcs_design_warnings()), as errors when
 * @p as_errors (check --strict); returns how many there are.
 */
size_t cli_print_warnings(const kcs_design *d, int as_errors);
/** Load a design, printing every diagnostic and warning to stderr; NULL on failure. */
kcs_design *cli_load_design(const char *path);
/** The findings of a check as JSON on @p f: {"file", "valid", "diagnostics": [...],
 *  "warnings": [...]} (@p warnings may be NULL: an empty list). */
void cli_write_diag_json(FILE *f, const char *file, int valid, const kcs_diag_list *diags,
                         const kcs_diag_list *warnings);
/** Print one kcs_error to stderr in GNU format (KCS_EINTR: cli_interrupted()). */
void cli_print_error(const kcs_error *e);
/** Exit status for a library status code (KCS_EINTR: cli_interrupted()). */
int cli_exit_for(int status);

/* output.c: output to stdout or atomically to a file (temporary file, then rename), by the
 * policy of kcsteer/fileio.h. */
/** The command being run, "kcsteer NAME", for messages (main() sets it). */
extern const char *cli_command;
/** Record an input the command reads (@p role as the refusal names it: "input design"),
 *  so that no output may be that file. */
void cli_note_input(const char *path, const char *role);
/** cli_note_input() of a spec file @p path and its base design. */
void cli_note_spec(const kcs_spec *spec, const char *path);
/** Refuse @p path now (before a long computation) if it cannot be an output: one of the
 *  recorded inputs, a dangling link, a directory. Returns EXIT_OK or EXIT_IO (printed). */
int cli_check_output(const char *path);
/** cli_check_output() for a file (KCS_FILEIO_FILE) or a directory output (KCS_FILEIO_DIR:
 *  a report directory that is or contains a recorded input is refused). */
int cli_check_output_kind(const char *path, kcs_fileio_kind kind);
/** 1 when the outputs @p a and @p b would replace the same file (the second would
 *  silently replace the first); devices and descriptors are never the same. */
int cli_same_output(const char *a, const char *b);
typedef struct out_stream {
    FILE *f;
    int to_stdout;
    kcs_fileio_out fo;
} out_stream;
/** Open @p path (NULL or "-": stdout) for writing; -1 when refused or failed (printed). */
int out_open(out_stream *o, const char *path);
/** Finish: flush, and rename into place when writing to a file (@p ok 0: discard).
 *  Returns an exit status. */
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

/**
 * Match option @p name at argv[*i] as "--name VALUE" or "--name=VALUE"; on a match
 * set *val (advancing *i past a separate value) and return 1; return -1 when the
 * value is missing or the option was given before (usage error printed; --compare and
 * --metric may repeat, -o and --output are one option), 0 when argv[*i] is another option.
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

#endif
