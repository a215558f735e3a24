/* SPDX-License-Identifier: MIT */
/* kcsteer response: frequency response and step-steer response of the 2-DOF model. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "values.h"

static const char help[] =
    "usage: kcsteer response FILE --speed V [--step-ay G | --steer D] [--duration T]\n"
    "                        [--dt T] [--frequencies LIST] [--table frequency|step]\n"
    "                        [--format text|json|csv] [-o FILE]\n"
    "\n"
    "Frequency response (gain and phase of yaw rate and lateral acceleration per\n"
    "road-wheel steer angle) and a step-steer time history integrated with GSL's ODE\n"
    "solver (rkf45), for the 2-DOF model with the 0 g budget's effective stiffnesses.\n"
    "\n"
    "Step metrics (idealised step at t = 0, not ISO 7401's 50 %-of-SWA origin):\n"
    "  response time      first time the yaw rate (or ay) reaches 90 % of steady state\n"
    "  peak response time time of the first maximum of the yaw rate\n"
    "  overshoot          (peak - steady)/steady of the yaw rate, in %\n"
    "\n"
    "Options:\n"
    "  --speed V         forward speed with its unit, 1 to 100 m/s (30m/s)\n"
    "  --step-ay G       size the step for this steady lateral acceleration (default 0.3 g)\n"
    "  --steer D         or give the road-wheel step directly, deg by default\n"
    "  --duration T      length of the time history, s, 0.1 to 100 (default 5)\n"
    "  --dt T            output interval, s, 0.0001 to the duration (default 0.01)\n"
    "  --frequencies L   comma-separated, increasing, Hz, 0.001 to 100 (default 31 points\n"
    "                    from 0.05 to 5 Hz)\n"
    "  --table T         which table CSV prints: frequency (default) or step\n"
    "  --format F        text (default), json or csv;  -o FILE  write to FILE\n";

#define MAX_FREQ 512

/* A step-response time, or why there is none. */
static cli_value reached(double t, double duration)
{
    static char why[96];
    if (isfinite(t))
        return cli_val(t);
    snprintf(why, sizeof why, "not reached within the %g s simulated; raise --duration", duration);
    return cli_none("none", why);
}

static cli_value peak(double t)
{
    return isfinite(t) ? cli_val(t)
                       : cli_none("none", "the yaw rate never exceeds its steady state: no overshoot");
}

static void text_time(FILE *f, const char *label, cli_value x)
{
    if (x.reason)
        fprintf(f, "  %s none (%s)\n", label, x.reason);
    else
        fprintf(f, "  %s %.3f s\n", label, x.v);
}

/* What the writers print. */
typedef struct response {
    const kcs_design *d;
    double speed, duration;
    const kcs_freq_point *fr;
    size_t nf;
    kcs_step_result st;
    const double *t, *r, *ay, *beta;
} response;

static void write_json(FILE *f, const void *ctx)
{
    const response *x = ctx;
    json j;
    json_open(&j, f);
    json_kv_str(&j, "design", kcs_design_name(x->d));
    json_kv_num(&j, "speed_mps", x->speed);
    json_kv_begin_array(&j, "frequency_response");
    for (size_t k = 0; k < x->nf; k++) {
        json_begin_object(&j);
        json_kv_num(&j, "frequency_hz", x->fr[k].frequency_hz);
        json_kv_num(&j, "yaw_rate_gain_per_s", x->fr[k].yaw_rate_gain_per_s);
        json_kv_num(&j, "yaw_rate_phase_deg", x->fr[k].yaw_rate_phase_deg);
        json_kv_num(&j, "lateral_acceleration_gain_mps2_per_rad",
                    x->fr[k].lateral_acceleration_gain_mps2_per_rad);
        json_kv_num(&j, "lateral_acceleration_phase_deg", x->fr[k].lateral_acceleration_phase_deg);
        json_end_object(&j);
    }
    json_end_array(&j);
    json_kv_begin_object(&j, "step");
    json_kv_str(&j, "definition", "idealised step at t = 0; response time to 90 % of steady state");
    json_kv_num(&j, "steer_deg", x->st.steer_rad * RAD2DEG);
    json_kv_num(&j, "steady_yaw_rate_deg_per_s", x->st.steady_yaw_rate_radps * RAD2DEG);
    json_kv_num(&j, "steady_lateral_acceleration_g", x->st.steady_lateral_acceleration_mps2 / MPS2_PER_G);
    val_json(&j, "yaw_rate_response_time_s", reached(x->st.yaw_rate_response_time_s, x->duration));
    val_json(&j, "yaw_rate_peak_time_s", peak(x->st.yaw_rate_peak_time_s));
    json_kv_num(&j, "yaw_rate_overshoot_percent", 100.0 * x->st.yaw_rate_overshoot);
    val_json(&j, "lateral_acceleration_response_time_s",
             reached(x->st.lateral_acceleration_response_time_s, x->duration));
    json_kv_begin_array(&j, "time_history");
    for (size_t k = 0; k < x->st.n; k++) {
        json_begin_object(&j);
        json_kv_num(&j, "t_s", x->t[k]);
        json_kv_num(&j, "yaw_rate_deg_per_s", x->r[k] * RAD2DEG);
        json_kv_num(&j, "lateral_acceleration_g", x->ay[k] / MPS2_PER_G);
        json_kv_num(&j, "sideslip_deg", x->beta[k] * RAD2DEG);
        json_end_object(&j);
    }
    json_close(&j, "]}}");
}

static void write_csv_step(FILE *f, const void *ctx)
{
    const response *x = ctx;
    fputs("t_s,yaw_rate_deg_per_s,lateral_acceleration_g,sideslip_deg\n", f);
    for (size_t k = 0; k < x->st.n; k++) {
        csv_num(f, x->t[k]);
        fputc(',', f);
        csv_num(f, x->r[k] * RAD2DEG);
        fputc(',', f);
        csv_num(f, x->ay[k] / MPS2_PER_G);
        fputc(',', f);
        csv_num(f, x->beta[k] * RAD2DEG);
        fputc('\n', f);
    }
}

static void write_csv_frequency(FILE *f, const void *ctx)
{
    const response *x = ctx;
    fputs("frequency_hz,yaw_rate_gain_per_s,yaw_rate_phase_deg,"
          "lateral_acceleration_gain_mps2_per_rad,lateral_acceleration_phase_deg\n",
          f);
    for (size_t k = 0; k < x->nf; k++) {
        double v[] = {x->fr[k].frequency_hz, x->fr[k].yaw_rate_gain_per_s, x->fr[k].yaw_rate_phase_deg,
                      x->fr[k].lateral_acceleration_gain_mps2_per_rad,
                      x->fr[k].lateral_acceleration_phase_deg};
        csv_nums(f, v, 5);
        fputc('\n', f);
    }
}

static void write_text(FILE *f, const void *ctx)
{
    const response *x = ctx;
    fprintf(f, "2-DOF response: %s at %.2f m/s (%.1f km/h)\n\n", kcs_design_name(x->d), x->speed,
            x->speed * 3.6);
    fprintf(f, "%10s %14s %10s %16s %10s\n", "frequency", "r/delta", "phase", "ay/delta",
            "phase");
    fprintf(f, "%10s %14s %10s %16s %10s\n", "Hz", "1/s", "deg", "g/deg", "deg");
    for (size_t k = 0; k < x->nf; k++)
        fprintf(f, "%10.3f %14.4f %10.2f %16.5f %10.2f\n", x->fr[k].frequency_hz,
                x->fr[k].yaw_rate_gain_per_s, x->fr[k].yaw_rate_phase_deg,
                x->fr[k].lateral_acceleration_gain_mps2_per_rad / (MPS2_PER_G * RAD2DEG),
                x->fr[k].lateral_acceleration_phase_deg);
    fprintf(f, "\nStep steer of %.4f deg road wheel at t = 0 (steady state %.3f g, %.3f deg/s)\n",
            x->st.steer_rad * RAD2DEG, x->st.steady_lateral_acceleration_mps2 / MPS2_PER_G,
            x->st.steady_yaw_rate_radps * RAD2DEG);
    text_time(f, "yaw-rate response time (90 %)       ", reached(x->st.yaw_rate_response_time_s, x->duration));
    text_time(f, "yaw-rate peak response time         ", peak(x->st.yaw_rate_peak_time_s));
    fprintf(f, "  yaw-rate overshoot                   %.2f %%\n", 100.0 * x->st.yaw_rate_overshoot);
    text_time(f, "lateral-acceleration response (90 %)",
              reached(x->st.lateral_acceleration_response_time_s, x->duration));
    fprintf(f, "(idealised step at t = 0, not ISO 7401's 50 %%-of-SWA origin; time history with "
               "--format json or --format csv --table step)\n");
}

/* The command line of a response run. */
typedef struct response_opts {
    common_opts c;
    double speed, step_ay, steer, duration, dt;
    double freqs[MAX_FREQ];
    size_t nf;
    int table_step;
    const char *speed_val, *duration_val, *dt_val;
} response_opts;

/* The ranges of the options, and the default frequencies. The work of the step response
 * grows with the duration over the fastest mode's time constant, which shrinks with the
 * speed: both are bounded here. */
static int check_options(response_opts *o)
{
    if (isnan(o->speed)) {
        cli_usage_error("response", "missing --speed");
        return EXIT_USAGE;
    }
    if (cli_check_range("response", "--speed", o->speed_val, o->speed, CLI_SPEED_MIN_MPS,
                        CLI_SPEED_MAX_MPS, 1.0, "m/s", CLI_SPEED_WHY) ||
        cli_check_range("response", "--duration", o->duration_val, o->duration, 0.1, 100.0, 1.0,
                        "s", "the 2-DOF step response settles within seconds"))
        return EXIT_USAGE;
    if (cli_check_range("response", "--dt", o->dt_val, o->dt, 1e-4, o->duration, 1.0, "s",
                        "the output interval: at most the duration, and 0.1 ms resolves "
                        "the fastest 2-DOF mode"))
        return EXIT_USAGE;
    char text[32];
    for (size_t k = 0; k < o->nf; k++) {
        snprintf(text, sizeof text, "%g", o->freqs[k]);
        if (cli_check_range("response", "--frequencies", text, o->freqs[k], 1e-3, 100.0, 1.0,
                            "Hz", "the 2-DOF model's modes are near 1 Hz"))
            return EXIT_USAGE;
        if (k && !(o->freqs[k] > o->freqs[k - 1])) {
            cli_usage_error("response", "--frequencies must be increasing");
            return EXIT_USAGE;
        }
    }
    if (o->nf == 0) {
        o->nf = 31;
        for (size_t k = 0; k < o->nf; k++)
            o->freqs[k] = 0.05 * pow(100.0, (double)k / (double)(o->nf - 1));
    }
    return EXIT_OK;
}

/* Compute the responses of @p d and write them. */
static int run(const response_opts *o, const kcs_design *d, const kcs_bicycle *bike)
{
    response x = {.d = d, .speed = o->speed, .duration = o->duration, .nf = o->nf};
    kcs_gains g;
    kcs_bicycle_gains(&g, bike, o->speed);
    double steer = o->steer;
    if (isnan(steer))
        steer = o->step_ay / g.lateral_acceleration_gain_mps2_per_rad;
    static kcs_freq_point fr[MAX_FREQ];
    kcs_bicycle_frequency_response(fr, bike, o->speed, o->freqs, o->nf);
    x.fr = fr;
    size_t cap = (size_t)(o->duration / o->dt) + 2;
    double *t = malloc(cap * sizeof *t), *r = malloc(cap * sizeof *r);
    double *ay = malloc(cap * sizeof *ay), *beta = malloc(cap * sizeof *beta);
    int status = EXIT_OK;
    kcs_error e;
    if (!t || !r || !ay || !beta) {
        status = cli_out_of_memory("response", NULL);
        goto out;
    }
    int rc = kcs_bicycle_step_response(&x.st, bike, o->speed, steer, o->duration, o->dt, t, r, ay,
                                       beta, cap, &e);
    if (rc == KCS_EINTR) {
        status = cli_interrupted();
        goto out;
    }
    if (rc != KCS_OK) {
        fprintf(stderr, "kcsteer response: %s\n", e.message);
        status = cli_exit_status(&e);
        goto out;
    }
    x.t = t;
    x.r = r;
    x.ay = ay;
    x.beta = beta;
    out_writer w = o->c.format == FMT_JSON                    ? write_json
                   : o->c.format == FMT_CSV && o->table_step ? write_csv_step
                   : o->c.format == FMT_CSV                  ? write_csv_frequency
                                                             : write_text;
    status = out_write(o->c.output, w, &x);
out:
    free(t);
    free(r);
    free(ay);
    free(beta);
    return status;
}

int cmd_response(int argc, char **argv)
{
    static response_opts o; /* the frequency list: 4 kB */
    o = (response_opts){.c = {FMT_TEXT, NULL, NULL}, .speed = (double)NAN,
                        .step_ay = 0.3 * MPS2_PER_G, .steer = (double)NAN, .duration = 5.0,
                        .dt = 0.01, .speed_val = "", .duration_val = "5", .dt_val = "0.01"};
    const char *const tables[] = {"frequency", "step", NULL};
    const cli_opt opts[] = {
        {.name = "speed", .kind = CLI_QUANTITY, .dest = &o.speed, .unit = "m/s", .arg = &o.speed_val},
        {.name = "step-ay", .kind = CLI_QUANTITY, .dest = &o.step_ay, .unit = "g"},
        {.name = "steer", .kind = CLI_QUANTITY, .dest = &o.steer, .unit = "deg"},
        {.name = "duration", .kind = CLI_QUANTITY, .dest = &o.duration, .unit = "s",
         .arg = &o.duration_val},
        {.name = "dt", .kind = CLI_QUANTITY, .dest = &o.dt, .unit = "s", .arg = &o.dt_val},
        {.name = "frequencies", .kind = CLI_LIST, .dest = o.freqs, .unit = "Hz", .cap = MAX_FREQ,
         .count = &o.nf},
        {.name = "table", .kind = CLI_NAME, .dest = &o.table_step, .names = tables,
         .why = "--table is frequency or step, not '%s'"},
        {0},
    };
    int parsed = cli_parse_design("response", argc, argv, opts, help, &o.c);
    if (parsed >= 0)
        return parsed;
    int status = check_options(&o);
    if (status)
        return status;
    kcs_design *d;
    kcs_bicycle bike;
    kcs_budget b;
    status = cli_load_bicycle(&d, &bike, &b, o.c.file);
    if (status)
        return status;
    if (cli_check_below_critical("response", "--speed", o.speed, b.critical_speed_mps))
        status = EXIT_USAGE;
    else
        status = run(&o, d, &bike);
    kcs_design_free(d);
    return status;
}
