/* SPDX-License-Identifier: MIT */
/*
 * kcsteer command line: analysis failures reported at the responsible design key with one
 * exit status per kind of outcome, values that do not exist printed with their reason, and
 * the ranges of options where the 2-DOF model means anything.
 */
#ifndef KCS_CLI_VALUES_H
#define KCS_CLI_VALUES_H

#include <stdio.h>

#include "cli.h"

/**
 * The exit status of a failed analysis (README "Exit status"): an error naming design keys
 * is bad input (1), as are range and schema errors; an invalid option value is usage (2);
 * a computation that did not reach a result is 3; output 4; anything else internal (70).
 */
int cli_exit_status(const kcs_error *e);

/**
 * Report an analysis error of design @p d: locate it at the keys it names
 * (kcs_design_locate_error), print it GNU style, return cli_exit_status().
 */
int cli_analysis_failed(const kcs_design *d, kcs_error *e);

/**
 * Report that design @p d lacks what this command needs (a design error the CLI finds):
 * located at design key @p key (or the nearest enclosing mapping given), exit 1.
 */
int cli_design_error(const kcs_design *d, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/**
 * 0 when the 0 g budget of design @p d can be formed; else the located error is printed
 * and its exit status returned (a spec's base design that cannot be analysed: exit 1).
 */
int cli_check_analysable(const kcs_design *d);

/* Values that do not exist: a number, or a reason why there is none. */
typedef struct cli_value {
    double v;            ///< the value when reason is NULL
    const char *token;   ///< short text form when there is no value: "inf", "none", ...
    const char *reason;  ///< why there is no value; NULL when v is the value
} cli_value;

/** A value that exists. */
cli_value cli_val(double v);
/** No value: @p token in text tables ("∞", "none"), @p reason in notes and JSON. */
cli_value cli_none(const char *token, const char *reason);

/** Text: the value as %*.*f in @p width columns, or the token right-aligned. */
void val_text(FILE *f, int width, int decimals, cli_value x);
/** JSON: "key": number, or "key": null and "key_reason": reason. */
void val_json(json *j, const char *key, cli_value x);
/** CSV: the number, empty when there is none. */
void val_csv(FILE *f, cli_value x);

/**
 * The 2-DOF model's gains at a speed: none at the critical speed (infinite), with the
 * reason naming it. @p critical_speed_mps is NaN for an understeering or neutral car.
 * Returns 1 when @p speed_mps is the critical speed to within 1e-9 relative.
 */
int cli_at_critical_speed(double speed_mps, double critical_speed_mps);

/**
 * Refuse a speed at or above the design's critical speed (an oversteering car: the 2-DOF
 * model is unstable there, and nothing settles): prints the usage error with the critical
 * speed and returns EXIT_USAGE, else 0. @p critical_speed_mps NaN: no critical speed.
 */
int cli_check_below_critical(const char *cmd, const char *opt, double speed_mps,
                             double critical_speed_mps);

/* The range of forward speeds is cli.h's CLI_SPEED_MIN_MPS..CLI_SPEED_MAX_MPS. */
/** Range of frequencies the frequency response accepts, Hz. */
#define CLI_FREQ_MIN_HZ 1e-3
#define CLI_FREQ_MAX_HZ 100.0

/**
 * Refuse a speed outside [CLI_SPEED_MIN_MPS, CLI_SPEED_MAX_MPS] with the range and its
 * reason (cli_check_range()): prints `kcsteer CMD: OPT VALUE: ...` and returns EXIT_USAGE,
 * else 0.
 */
int cli_check_speed(const char *cmd, const char *opt, double speed_mps);
/** The same for a frequency of the frequency response. */
int cli_check_frequency(const char *cmd, const char *opt, double hz);

#endif
