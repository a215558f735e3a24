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

int cmd_response(int argc, char **argv)
{
    common_opts c = {FMT_TEXT, NULL, NULL};
    double speed = (double)NAN, step_ay = 0.3 * MPS2_PER_G, steer = (double)NAN, duration = 5.0, dt = 0.01;
    static double freqs[MAX_FREQ];
    size_t nf = 0;
    int table_step = 0;
    const char *speed_val = "", *duration_val = "5", *dt_val = "0.01";
    for (int i = 1; i < argc; i++) {
        const char *val;
        int m;
        if ((m = opt_value(argc, argv, &i, "--speed", &val, "response")) != 0) {
            if (m < 0 || cli_parse_quantity(&speed, "--speed", val, "m/s"))
                return EXIT_USAGE;
            speed_val = val;
        } else if ((m = opt_value(argc, argv, &i, "--step-ay", &val, "response")) != 0) {
            if (m < 0 || cli_parse_quantity(&step_ay, "--step-ay", val, "g"))
                return EXIT_USAGE;
        } else if ((m = opt_value(argc, argv, &i, "--steer", &val, "response")) != 0) {
            if (m < 0 || cli_parse_quantity(&steer, "--steer", val, "deg"))
                return EXIT_USAGE;
        } else if ((m = opt_value(argc, argv, &i, "--duration", &val, "response")) != 0) {
            if (m < 0 || cli_parse_quantity(&duration, "--duration", val, "s"))
                return EXIT_USAGE;
            duration_val = val;
        } else if ((m = opt_value(argc, argv, &i, "--dt", &val, "response")) != 0) {
            if (m < 0 || cli_parse_quantity(&dt, "--dt", val, "s"))
                return EXIT_USAGE;
            dt_val = val;
        } else if ((m = opt_value(argc, argv, &i, "--frequencies", &val, "response")) != 0) {
            if (m < 0 || cli_parse_list(freqs, MAX_FREQ, &nf, "--frequencies", val, "Hz"))
                return EXIT_USAGE;
        } else if ((m = opt_value(argc, argv, &i, "--table", &val, "response")) != 0) {
            if (m < 0)
                return EXIT_USAGE;
            if (strcmp(val, "step") == 0)
                table_step = 1;
            else if (strcmp(val, "frequency") != 0) {
                cli_usage_error("response", "--table is frequency or step, not '%s'", val);
                return EXIT_USAGE;
            }
        } else {
            int r = common_option_or_exit(argc, argv, &i, &c, "response", help);
            if (r >= 0)
                return r;
        }
    }
    if (common_finish(&c, "response"))
        return EXIT_USAGE;
    if (isnan(speed)) {
        cli_usage_error("response", "missing --speed");
        return EXIT_USAGE;
    }
    /* The work of the step response grows with the duration over the fastest mode's time
     * constant, which shrinks with the speed: both are bounded here. */
    char text[32];
    if (cli_check_range("response", "--speed", speed_val, speed, CLI_SPEED_MIN_MPS,
                        CLI_SPEED_MAX_MPS, 1.0, "m/s", CLI_SPEED_WHY) ||
        cli_check_range("response", "--duration", duration_val, duration, 0.1, 100.0, 1.0, "s",
                        "the 2-DOF step response settles within seconds"))
        return EXIT_USAGE;
    if (cli_check_range("response", "--dt", dt_val, dt, 1e-4, duration, 1.0, "s",
                        "the output interval: at most the duration, and 0.1 ms resolves "
                        "the fastest 2-DOF mode"))
        return EXIT_USAGE;
    for (size_t k = 0; k < nf; k++) {
        snprintf(text, sizeof text, "%g", freqs[k]);
        if (cli_check_range("response", "--frequencies", text, freqs[k], 1e-3, 100.0, 1.0, "Hz",
                            "the 2-DOF model's modes are near 1 Hz"))
            return EXIT_USAGE;
        if (k && !(freqs[k] > freqs[k - 1])) {
            cli_usage_error("response", "--frequencies must be increasing");
            return EXIT_USAGE;
        }
    }
    if (nf == 0) {
        nf = 31;
        for (size_t k = 0; k < nf; k++)
            freqs[k] = 0.05 * pow(100.0, (double)k / (double)(nf - 1));
    }
    kcs_design *d;
    kcs_bicycle bike;
    kcs_budget b;
    int load_status = cli_load_bicycle(&d, &bike, &b, c.file);
    if (load_status)
        return load_status;
    if (cli_check_below_critical("response", "--speed", speed, b.critical_speed_mps)) {
        kcs_design_free(d);
        return EXIT_USAGE;
    }
    kcs_gains g;
    kcs_bicycle_gains(&g, &bike, speed);
    if (isnan(steer))
        steer = step_ay / g.lateral_acceleration_gain_mps2_per_rad;
    static kcs_freq_point fr[MAX_FREQ];
    kcs_bicycle_frequency_response(fr, &bike, speed, freqs, nf);
    size_t cap = (size_t)(duration / dt) + 2;
    double *t = malloc(cap * sizeof *t), *r = malloc(cap * sizeof *r);
    double *ay = malloc(cap * sizeof *ay), *beta = malloc(cap * sizeof *beta);
    int status = EXIT_OK;
    kcs_step_result st;
    kcs_error e;
    if (!t || !r || !ay || !beta) {
        fprintf(stderr, "kcsteer response: out of memory\n");
        status = EXIT_INTERNAL;
        goto out;
    }
    int rc = kcs_bicycle_step_response(&st, &bike, speed, steer, duration, dt, t, r, ay, beta, cap, &e);
    if (rc == KCS_EINTR) {
        status = cli_interrupted();
        goto out;
    }
    if (rc != KCS_OK) {
        fprintf(stderr, "kcsteer response: %s\n", e.message);
        status = cli_exit_status(&e);
        goto out;
    }
    out_stream o;
    if (out_open(&o, c.output)) {
        status = EXIT_IO;
        goto out;
    }
    FILE *f = o.f;
    if (c.format == FMT_JSON) {
        json j;
        json_init(&j, f);
        json_begin_object(&j);
        json_kv_str(&j, "design", kcs_design_name(d));
        json_kv_num(&j, "speed_mps", speed);
        json_key(&j, "frequency_response");
        json_begin_array(&j);
        for (size_t k = 0; k < nf; k++) {
            json_begin_object(&j);
            json_kv_num(&j, "frequency_hz", fr[k].frequency_hz);
            json_kv_num(&j, "yaw_rate_gain_per_s", fr[k].yaw_rate_gain_per_s);
            json_kv_num(&j, "yaw_rate_phase_deg", fr[k].yaw_rate_phase_deg);
            json_kv_num(&j, "lateral_acceleration_gain_mps2_per_rad",
                        fr[k].lateral_acceleration_gain_mps2_per_rad);
            json_kv_num(&j, "lateral_acceleration_phase_deg", fr[k].lateral_acceleration_phase_deg);
            json_end_object(&j);
        }
        json_end_array(&j);
        json_key(&j, "step");
        json_begin_object(&j);
        json_kv_str(&j, "definition", "idealised step at t = 0; response time to 90 % of steady state");
        json_kv_num(&j, "steer_deg", st.steer_rad * RAD2DEG);
        json_kv_num(&j, "steady_yaw_rate_deg_per_s", st.steady_yaw_rate_radps * RAD2DEG);
        json_kv_num(&j, "steady_lateral_acceleration_g", st.steady_lateral_acceleration_mps2 / MPS2_PER_G);
        val_json(&j, "yaw_rate_response_time_s", reached(st.yaw_rate_response_time_s, duration));
        val_json(&j, "yaw_rate_peak_time_s", peak(st.yaw_rate_peak_time_s));
        json_kv_num(&j, "yaw_rate_overshoot_percent", 100.0 * st.yaw_rate_overshoot);
        val_json(&j, "lateral_acceleration_response_time_s",
                 reached(st.lateral_acceleration_response_time_s, duration));
        json_key(&j, "time_history");
        json_begin_array(&j);
        for (size_t k = 0; k < st.n; k++) {
            json_begin_object(&j);
            json_kv_num(&j, "t_s", t[k]);
            json_kv_num(&j, "yaw_rate_deg_per_s", r[k] * RAD2DEG);
            json_kv_num(&j, "lateral_acceleration_g", ay[k] / MPS2_PER_G);
            json_kv_num(&j, "sideslip_deg", beta[k] * RAD2DEG);
            json_end_object(&j);
        }
        json_end_array(&j);
        json_end_object(&j);
        json_end_object(&j);
        json_finish(&j);
    } else if (c.format == FMT_CSV && table_step) {
        fputs("t_s,yaw_rate_deg_per_s,lateral_acceleration_g,sideslip_deg\n", f);
        for (size_t k = 0; k < st.n; k++) {
            csv_num(f, t[k]);
            fputc(',', f);
            csv_num(f, r[k] * RAD2DEG);
            fputc(',', f);
            csv_num(f, ay[k] / MPS2_PER_G);
            fputc(',', f);
            csv_num(f, beta[k] * RAD2DEG);
            fputc('\n', f);
        }
    } else if (c.format == FMT_CSV) {
        fputs("frequency_hz,yaw_rate_gain_per_s,yaw_rate_phase_deg,"
              "lateral_acceleration_gain_mps2_per_rad,lateral_acceleration_phase_deg\n",
              f);
        for (size_t k = 0; k < nf; k++) {
            double v[] = {fr[k].frequency_hz, fr[k].yaw_rate_gain_per_s, fr[k].yaw_rate_phase_deg,
                          fr[k].lateral_acceleration_gain_mps2_per_rad,
                          fr[k].lateral_acceleration_phase_deg};
            for (size_t q = 0; q < 5; q++) {
                if (q)
                    fputc(',', f);
                csv_num(f, v[q]);
            }
            fputc('\n', f);
        }
    } else {
        fprintf(f, "2-DOF response: %s at %.2f m/s (%.1f km/h)\n\n", kcs_design_name(d), speed,
                speed * 3.6);
        fprintf(f, "%10s %14s %10s %16s %10s\n", "frequency", "r/delta", "phase", "ay/delta",
                "phase");
        fprintf(f, "%10s %14s %10s %16s %10s\n", "Hz", "1/s", "deg", "g/deg", "deg");
        for (size_t k = 0; k < nf; k++)
            fprintf(f, "%10.3f %14.4f %10.2f %16.5f %10.2f\n", fr[k].frequency_hz,
                    fr[k].yaw_rate_gain_per_s, fr[k].yaw_rate_phase_deg,
                    fr[k].lateral_acceleration_gain_mps2_per_rad / (MPS2_PER_G * RAD2DEG),
                    fr[k].lateral_acceleration_phase_deg);
        fprintf(f, "\nStep steer of %.4f deg road wheel at t = 0 (steady state %.3f g, %.3f deg/s)\n",
                st.steer_rad * RAD2DEG, st.steady_lateral_acceleration_mps2 / MPS2_PER_G,
                st.steady_yaw_rate_radps * RAD2DEG);
        text_time(f, "yaw-rate response time (90 %)       ", reached(st.yaw_rate_response_time_s, duration));
        text_time(f, "yaw-rate peak response time         ", peak(st.yaw_rate_peak_time_s));
        fprintf(f, "  yaw-rate overshoot                   %.2f %%\n", 100.0 * st.yaw_rate_overshoot);
        text_time(f, "lateral-acceleration response (90 %)",
                  reached(st.lateral_acceleration_response_time_s, duration));
        fprintf(f, "(idealised step at t = 0, not ISO 7401's 50 %%-of-SWA origin; time history with "
                   "--format json or --format csv --table step)\n");
    }
    status = out_close(&o, 1);
out:
    free(t);
    free(r);
    free(ay);
    free(beta);
    kcs_design_free(d);
    return status;
}
