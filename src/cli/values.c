/* SPDX-License-Identifier: MIT */
/* kcsteer command line: located analysis failures, exit statuses, values with reasons,
 * option ranges (values.h). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "values.h"

int cli_exit_status(const kcs_error *e)
{
    if (e->key[0][0])
        return EXIT_INPUT; /* the design's values are what cannot be analysed */
    if (e->code == KCS_EINVAL)
        return EXIT_USAGE; /* an option the analysis cannot take */
    return cli_exit_for(e->code);
}

int cli_analysis_failed(const kcs_design *d, kcs_error *e)
{
    kcs_design_locate_error(d, e);
    cli_print_error(e);
    return cli_exit_status(e);
}

int cli_design_error(const kcs_design *d, const char *key, const char *fmt, ...)
{
    kcs_error e;
    memset(&e, 0, sizeof e);
    e.code = KCS_EINVAL;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e.message, sizeof e.message, fmt, ap);
    va_end(ap);
    snprintf(e.key[0], sizeof e.key[0], "%s", key);
    return cli_analysis_failed(d, &e);
}

int cli_check_analysable(const kcs_design *d)
{
    kcs_budget b;
    kcs_error e;
    if (kcs_budget_compute(&b, kcs_design_vehicle(d), 0.0, &e) == KCS_OK)
        return 0;
    return cli_analysis_failed(d, &e);
}

cli_value cli_val(double v)
{
    return (cli_value){v, NULL, NULL};
}

cli_value cli_none(const char *token, const char *reason)
{
    return (cli_value){(double)NAN, token, reason};
}

/* Display width of UTF-8 text: one column per character. */
static int columns(const char *s)
{
    int n = 0;
    for (; *s; s++)
        n += ((unsigned char)*s & 0xC0) != 0x80;
    return n;
}

void val_text(FILE *f, int width, int decimals, cli_value x)
{
    if (!x.reason && isfinite(x.v)) {
        fprintf(f, "%*.*f", width, decimals, x.v);
        return;
    }
    const char *t = x.token ? x.token : "none";
    for (int k = columns(t); k < width; k++)
        fputc(' ', f);
    fputs(t, f);
}

void val_json(json *j, const char *key, cli_value x)
{
    if (!x.reason && isfinite(x.v)) {
        json_kv_num(j, key, x.v);
        return;
    }
    char rk[128];
    json_key(j, key);
    json_null(j);
    snprintf(rk, sizeof rk, "%s_reason", key);
    json_kv_str(j, rk, x.reason ? x.reason : "not a finite number");
}

void val_csv(FILE *f, cli_value x)
{
    if (!x.reason && isfinite(x.v))
        csv_num(f, x.v);
}

int cli_at_critical_speed(double speed_mps, double critical_speed_mps)
{
    return isfinite(critical_speed_mps) &&
           fabs(speed_mps - critical_speed_mps) <= 1e-9 * critical_speed_mps;
}

/* cli_check_range() of a number that comes without its text (a list element). */
static int refuse(const char *cmd, const char *opt, double x, const char *unit, double lo,
                  double hi, const char *why)
{
    char text[32];
    snprintf(text, sizeof text, "%g", x);
    return cli_check_range(cmd, opt, text, x, lo, hi, 1.0, unit, why) ? EXIT_USAGE : 0;
}

int cli_check_speed(const char *cmd, const char *opt, double speed_mps)
{
    return refuse(cmd, opt, speed_mps, "m/s", CLI_SPEED_MIN_MPS, CLI_SPEED_MAX_MPS, CLI_SPEED_WHY);
}

int cli_check_frequency(const char *cmd, const char *opt, double hz)
{
    return refuse(cmd, opt, hz, "Hz", CLI_FREQ_MIN_HZ, CLI_FREQ_MAX_HZ,
                  "the 2-DOF model has no tyre lag or suspension modes; handling response "
                  "lies between a steady state and a few Hz");
}

int cli_check_below_critical(const char *cmd, const char *opt, double speed_mps,
                             double critical_speed_mps)
{
    if (!isfinite(critical_speed_mps) || speed_mps < critical_speed_mps * (1.0 - 1e-9))
        return 0;
    cli_usage_error(cmd, "%s %g m/s: must be below the critical speed %.2f m/s of this design "
                    "(the 2-DOF model is unstable at and above it)", opt, speed_mps,
                    critical_speed_mps);
    return EXIT_USAGE;
}
