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
/** Load the spec @p path into *@p spec (NULL on failure), printing its diagnostics to
 *  stderr; returns the library's status (cli_exit_for() maps it). */
int cli_load_spec(kcs_spec **spec, const char *path);
/** Print the warnings of @p spec's base design, then cli_check_analysable() it: 0, or the
 *  exit status (printed). */
int cli_check_spec_base(const kcs_spec *spec);
/** The findings of a check as JSON on @p f: {"file", "valid", "diagnostics": [...],
 *  "warnings": [...]} (@p warnings may be NULL: an empty list). */
void cli_write_diag_json(FILE *f, const char *file, int valid, const kcs_diag_list *diags,
                         const kcs_diag_list *warnings);
/** Print "kcsteer CMD: out of memory", free @p d (may be NULL) and return EXIT_INTERNAL. */
int cli_out_of_memory(const char *cmd, kcs_design *d);
/** Print one kcs_error to stderr in GNU format (KCS_EINTR: cli_interrupted()). */
void cli_print_error(const kcs_error *e);
/** Exit status for a library status code (KCS_EINTR: cli_interrupted()). */
int cli_exit_for(int status);
/** The exit status of a failed load of an input (design, spec, data file): one that cannot
 *  be read is bad input (EXIT_INPUT), not an output that could not be written. */
int cli_exit_for_input(int status);

/* options.c: a command's options declared as a table, read by cli_parse() with getopt_long
 * by kcsteer's rules (whole names only, repeats refused: see options.c). */
/** The most entries a command's table may have, --format, --output and --help included. */
#define CLI_MAX_OPTIONS 63
/** What an option's value is and how it is read into cli_opt.dest. */
typedef enum cli_kind {
    CLI_FLAG = 1,  ///< int: set to 1; the option takes no value
    CLI_STRING,    ///< const char *: the value as given
    CLI_STRINGS,   ///< const char *[cap], count: the values (repeatable; .why is said past cap)
    CLI_QUANTITY,  ///< double, SI, from .unit by default; .positive, then the range if .per_unit
    CLI_WHOLE,     ///< double: "--NAME is a whole number from MIN to MAX"
    CLI_LIST,      ///< double[cap], count: a comma-separated list, each in the range if .per_unit
    CLI_NAME,      ///< int: the index of the value in .names (NULL-ended); else .why is said
    CLI_CALL,      ///< .call reads it
    CLI_ARGS,      ///< the positional arguments: .call each, or collected as CLI_STRINGS when
                   ///< .count; else refused, as unknown options are, by the template .why
} cli_kind;
/**
 * One option of a command. A message "template" (.why of CLI_STRINGS, CLI_NAME, CLI_ARGS) has
 * one "%s", replaced by the value (CLI_STRINGS: the cap); a range is shown as
 * "--NAME VALUE: must be between MIN and MAX RANGE_UNIT (WHY)" with the bounds over .per_unit.
 */
typedef struct cli_opt {
    const char *name;        ///< the long name, without "--" (none for CLI_ARGS); {0} ends the table
    cli_kind kind;
    void *dest;              ///< where the value goes (the kind says the type)
    const char *unit;        ///< default unit of a quantity or list
    double min, max;         ///< the range (SI), checked when per_unit != 0; CLI_WHOLE's bounds
    double per_unit;         ///< the range shown in units of per_unit (1.0: SI)
    const char *range_unit;  ///< the unit the range is shown in
    const char *why;         ///< the range's reason, or a message template (see above)
    int positive;            ///< a quantity must be > 0 ("--NAME must be > 0"), before the range
    int many;                ///< may be given more than once (CLI_STRINGS always may)
    int *given;              ///< set to 1 when the option is given
    const char **arg;        ///< the value's text, when wanted for later messages
    size_t cap, *count;      ///< CLI_STRINGS, CLI_LIST: room in dest, and how many are there
    const char *const *names; ///< CLI_NAME: the accepted values
    /** CLI_CALL, CLI_ARGS: read @p val for command @p cmd; 0, or -1 after a usage error. */
    int (*call)(const char *cmd, const struct cli_opt *o, const char *val);
} cli_opt;
/** --speed V in m/s by default, 1 to 100 m/s (the vehicle models' range), into double *dst. */
#define CLI_OPT_SPEED(dst)                                                                   \
    {.name = "speed", .kind = CLI_QUANTITY, .dest = (dst), .unit = "m/s",                   \
     .min = CLI_SPEED_MIN_MPS, .max = CLI_SPEED_MAX_MPS, .per_unit = 1.0, .range_unit = "m/s", \
     .why = CLI_SPEED_WHY}
/** --ay G in g by default, >= 0 (the budget is symmetric), into double *dst. */
#define CLI_OPT_AY(dst) {.name = "ay", .kind = CLI_CALL, .dest = (dst), .call = cli_read_ay}
/** --ax G in g by default, -1.5 g to 1.5 g, into double *dst (m/s^2). */
#define CLI_OPT_AX(dst)                                                                      \
    {.name = "ax", .kind = CLI_QUANTITY, .dest = (dst), .unit = "g", .min = -1.5 * MPS2_PER_G, \
     .max = 1.5 * MPS2_PER_G, .per_unit = MPS2_PER_G, .range_unit = "g",                  \
     .why = "the range of road-vehicle traction and braking"}
/** CLI_OPT_AY's reader. */
int cli_read_ay(const char *cmd, const cli_opt *o, const char *val);
/** cli_usage_error() of the template @p tmpl with its "%s" replaced by @p val. */
void cli_usage_template(const char *cmd, const char *tmpl, const char *val);
/**
 * Read the options of command @p cmd from @p argv (argv[0] is the command) by the table
 * @p opts (ending with {0}), in command-line order and by the rules at the top of options.c.
 * --help prints @p help. With @p c, also --format (text, json or csv; a "format" entry of
 * @p opts replaces it), -o/--output and, without a CLI_ARGS entry, the one design file.
 * Returns -1 to go on, or the exit status to return now (0 after --help; a usage error
 * printed).
 */
int cli_parse(const char *cmd, int argc, char **argv, const cli_opt *opts, const char *help,
              common_opts *c);
/** cli_parse(), then "missing design file" (EXIT_USAGE) when @p c has no file. */
int cli_parse_design(const char *cmd, int argc, char **argv, const cli_opt *opts,
                     const char *help, common_opts *c);
/** cli_parse_design(), then load the design into *@p d (cli_load_design(); EXIT_INPUT when
 *  it fails). Returns -1 with *@p d set, or the exit status to return now (*@p d NULL). */
int cli_parse_load(kcs_design **d, const char *cmd, int argc, char **argv, const cli_opt *opts,
                   const char *help, common_opts *c);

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

/** optimise --front (cmd_optimise_front.c): the front of two targets of @p spec, written to
 *  @p output (NULL: stdout) as @p format; returns the exit status. */
int cli_optimise_front(const kcs_spec *spec, const char *front, double points, double jobs, int format,
                       const char *output);

/** Writes one output format of a command's result @p ctx to @p f. */
typedef void (*out_writer)(FILE *f, const void *ctx);
/** out_open(), @p w, out_close(): returns the exit status (EXIT_IO when not written). */
int out_write(const char *path, out_writer w, const void *ctx);
/** The writer of @p format: @p as_json, @p as_csv, or @p as_text for any other. */
out_writer out_writer_for(out_format format, out_writer as_json, out_writer as_csv, out_writer as_text);

/* JSON through the library's one writer (kcsteer/json.h), under the names the commands
 * use: pretty-printed, numbers to 12 significant digits. */
typedef kcs_json json;
static inline void json_init(json *j, FILE *f) { kcs_json_init(j, f, KCS_JSON_PRETTY, 12); }
static inline void json_begin_object(json *j) { kcs_json_begin_object(j); }
static inline void json_end_object(json *j) { kcs_json_end_object(j); }
static inline void json_begin_array(json *j) { kcs_json_begin_array(j); }
static inline void json_end_array(json *j) { kcs_json_end_array(j); }
static inline void json_key(json *j, const char *key) { kcs_json_key(j, key); }
static inline void json_num(json *j, double v) { kcs_json_num(j, v); } ///< null when not finite
static inline void json_int(json *j, long v) { kcs_json_int(j, v); }
static inline void json_str(json *j, const char *s) { kcs_json_str(j, s); }
static inline void json_bool(json *j, int v) { kcs_json_bool(j, v); }
static inline void json_null(json *j) { kcs_json_null(j); }
static inline void json_kv_num(json *j, const char *key, double v) { kcs_json_kv_num(j, key, v); }
static inline void json_kv_str(json *j, const char *key, const char *s)
{
    kcs_json_kv_str(j, key, s);
}
static inline void json_finish(json *j) { kcs_json_finish(j); }
/** Start writing JSON to @p f with its top-level object. */
static inline void json_open(json *j, FILE *f)
{
    json_init(j, f);
    json_begin_object(j);
}
/** "key": [ and "key": {, to be ended by json_end_array() and json_end_object(). */
static inline void json_kv_begin_array(json *j, const char *key)
{
    json_key(j, key);
    json_begin_array(j);
}
static inline void json_kv_begin_object(json *j, const char *key)
{
    json_key(j, key);
    json_begin_object(j);
}
/** "key": true or false. */
static inline void json_kv_bool(json *j, const char *key, int v)
{
    json_key(j, key);
    json_bool(j, v);
}
/** End the containers still open, as @p closers spells them ("]}": the array, then the
 *  object around it), then json_finish(). */
static inline void json_close(json *j, const char *closers)
{
    for (; *closers; closers++) {
        if (*closers == ']')
            json_end_array(j);
        else
            json_end_object(j);
    }
    json_finish(j);
}
/** "key": the string @p s, or null when @p s is NULL. */
static inline void json_kv_str_or_null(json *j, const char *key, const char *s)
{
    json_key(j, key);
    if (s)
        json_str(j, s);
    else
        json_null(j);
}
/** Start @p f's JSON object with the design's name and file, as every design command's does. */
void json_begin_design(json *j, FILE *f, const kcs_design *d);
/** A text report's first line: "TITLE: NAME (PATH)". */
void text_begin_design(FILE *f, const char *title, const kcs_design *d);
/** "key": [numbers] (null where not finite) and "key": [strings]. */
static inline void json_kv_num_array(json *j, const char *key, const double *v, size_t n)
{
    kcs_json_kv_num_array(j, key, v, n);
}
static inline void json_kv_str_array(json *j, const char *key, const char *const *s, size_t n)
{
    kcs_json_kv_str_array(j, key, s, n);
}
/** CSV field quoting. */
void csv_str(FILE *f, const char *s);
/** A number for CSV: %.12g, empty when not finite. */
void csv_num(FILE *f, double v);
/** @p v[0..n) as CSV fields, comma-separated (no line end). */
void csv_nums(FILE *f, const double *v, size_t n);

/** One quantity of a command that prints a list of them (roll, trim). */
typedef struct cli_quantity {
    const char *key, *label, *unit;
    double v;
} cli_quantity;
/** "key": value for each of @p q[0..n). */
void cli_quantities_json(json *j, const cli_quantity *q, size_t n);
/** A "key,value,unit" line for each of @p q[0..n), no header. */
void cli_quantities_csv(FILE *f, const cli_quantity *q, size_t n);

/* kc_sources.c: where a design's K&C values from rig files came from. */
/** "kc_sources": [{key, file, test, channel, window, value, unit, residual_deg, ...}]. */
void cli_kc_sources_json(json *j, const kcs_design *d);
/** One line per value taken from a rig file; nothing when there is none. */
void cli_kc_sources_text(FILE *f, const kcs_design *d);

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
int cmd_gg(int argc, char **argv);

/* Longitudinal acceleration (cmd_gg.c, docs/traction.md; --ax is CLI_OPT_AX). */
/** The traction rows of @p b (ax != 0) as text rows of the budget table. */
void cli_traction_rows_text(FILE *f, const kcs_vehicle *v, const kcs_budget *b);
/** The traction rows and the drive state as JSON members of the budget object. */
void cli_traction_rows_json(json *j, const kcs_vehicle *v, const kcs_budget *b);
int cmd_identify(int argc, char **argv);
int cmd_tyre(int argc, char **argv);
int cmd_kc(int argc, char **argv);

/** The library's messages (progress, reports) to stderr, as they come (cli_message.c). */
kcs_messenger cli_messenger(void);

#define RAD2DEG KCS_DEG_PER_RAD
#define MPS2_PER_G KCS_G_MPS2
/** rad/(m/s^2) -> deg/g */
#define DEG_PER_G(x) ((x) * KCS_DEG_PER_RAD * KCS_G_MPS2)

/** 1 if @p arg is --help or -h. */
int opt_is_help(const char *arg);
/**
 * Load @p file and build its 2-DOF model (effective stiffnesses of the 0 g budget),
 * printing any problem. Returns 0, or the exit status to return (the design is freed).
 */
int cli_load_bicycle(kcs_design **d, kcs_bicycle *bike, kcs_budget *budget, const char *file);

#endif
