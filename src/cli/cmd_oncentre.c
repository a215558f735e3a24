/* SPDX-License-Identifier: MIT */
/* kcsteer oncentre: on-centre steering metrics, quasi-static and from a simulated weave. */
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "values.h"

static const char help[] =
    "usage: kcsteer oncentre FILE [--speed V] [--frequency F] [--peak-ay G] [--cycles N]\n"
    "                        [--table metrics|loops] [--format text|json|csv] [-o FILE]\n"
    "\n"
    "On-centre steering feel (docs/physics.md 8, docs/oncentre.md). Two columns:\n"
    "  quasi-static  slopes of the steady-state curves: ay vs SWA from the budget's\n"
    "                K(ay), torque vs ay from the steering system at the front force;\n"
    "                friction as two steady branches (winding on / returning)\n"
    "  weave         a simulated weave test: SWA = A sin(2 pi f t), A the steady SWA\n"
    "                of the peak ay, integrated in time (2-DOF vehicle, the compliant\n"
    "                assisted steering, Coulomb column and rack friction); metrics from\n"
    "                the loops of the last cycle. The weave is dynamic: even without\n"
    "                friction its loops open by the vehicle's phase lag.\n"
    "\n"
    "Metrics (mean curve = average of the loop's two branches; slopes over +-5 % of\n"
    "the peak ay):\n"
    "  steering sensitivity     slope of mean ay vs SWA, at 0.1 g, g/100 deg\n"
    "  minimum sensitivity      least slope from 0 to 0.75 of the peak ay\n"
    "  torque gradient          slope of mean torque vs ay, at 0 g and 0.1 g, N*m/g\n"
    "  torque at 0.1 g          mean steering-wheel torque at 0.1 g, N*m\n"
    "  steering stiffness       slope of mean torque vs SWA at 0 g, N*m/deg\n"
    "  yaw-rate gain            slope of mean yaw rate vs SWA at 0 g, (deg/s)/deg\n"
    "  torque at 0 g            half-width of the torque-ay loop at ay = 0, N*m\n"
    "  lat. accel. deadband     ay width of the torque-ay loop at zero torque, g\n"
    "  torque deadband          SWA width of the torque-SWA loop at zero torque, deg\n"
    "  steering hysteresis      SWA width of the ay-SWA loop at ay = 0, deg\n"
    "\n"
    "Options:\n"
    "  --speed V         forward speed with its unit, 1 to 100 m/s (default 100 km/h)\n"
    "  --frequency F     weave frequency, Hz, 0.01 to 10 (default 0.2)\n"
    "  --peak-ay G       steady-state peak lateral acceleration, g, 0.01 to 1 (default 0.2)\n"
    "  --cycles N        weave cycles integrated, 2 to 1000 (default 3)\n"
    "  --table T         what CSV prints: metrics (default) or loops (last-cycle samples)\n"
    "  --format F        text (default), json or csv;  -o FILE  write to FILE\n"
    "\n"
    "The weave's work is bounded (docs/oncentre.md \"Bounds\"): a design whose steering\n"
    "makes it too stiff to integrate fails with exit 3. Ctrl-C or SIGTERM stops any\n"
    "command: exit 130, no output written.\n";

typedef struct row {
    const char *name;       /* JSON/CSV key */
    const char *label;      /* text */
    const char *unit;
    const char *definition;
    size_t offset;          /* in kcs_oncentre_metrics */
    double scale;           /* SI -> output unit */
} row;

#define OFF(f) offsetof(kcs_oncentre_metrics, f)
/* (m/s^2)/rad -> g per 100 deg */
#define SENS (100.0 / (MPS2_PER_G * RAD2DEG))

static const row rows[] = {
    {"steering_sensitivity_g_per_100deg", "steering sensitivity at 0.1 g", "g/100deg",
     "slope of mean ay vs SWA at 0.1 g", OFF(sensitivity_01g_mps2_per_rad), SENS},
    {"steering_sensitivity_0g_g_per_100deg", "steering sensitivity at 0 g", "g/100deg",
     "slope of mean ay vs SWA at 0 g", OFF(sensitivity_0g_mps2_per_rad), SENS},
    {"minimum_steering_sensitivity_g_per_100deg", "minimum steering sensitivity", "g/100deg",
     "least slope of mean ay vs SWA, 0 to 0.75 peak ay", OFF(min_sensitivity_mps2_per_rad), SENS},
    {"minimum_steering_sensitivity_ay_g", "  ...at", "g", "where the sensitivity is least",
     OFF(min_sensitivity_ay_mps2), 1.0 / MPS2_PER_G},
    {"torque_gradient_0g_Nm_per_g", "torque gradient at 0 g", "N*m/g",
     "slope of mean torque vs ay at 0 g", OFF(torque_gradient_0g_nm_per_mps2), MPS2_PER_G},
    {"torque_gradient_0_1g_Nm_per_g", "torque gradient at 0.1 g", "N*m/g",
     "slope of mean torque vs ay at 0.1 g", OFF(torque_gradient_01g_nm_per_mps2), MPS2_PER_G},
    {"torque_at_0_1g_Nm", "torque at 0.1 g", "N*m", "mean steering-wheel torque at 0.1 g",
     OFF(torque_01g_nm), 1.0},
    {"steering_stiffness_Nm_per_deg", "steering stiffness", "N*m/deg",
     "slope of mean torque vs SWA at 0 g", OFF(steering_stiffness_nm_per_rad), 1.0 / RAD2DEG},
    {"yaw_rate_gain_deg_per_s_per_deg", "yaw-rate gain", "(deg/s)/deg",
     "slope of mean yaw rate vs SWA at 0 g", OFF(yaw_gain_per_s), 1.0},
    {"torque_at_0g_Nm", "torque at 0 g", "N*m", "half-width of torque-ay loop at ay = 0",
     OFF(torque_at_0g_nm), 1.0},
    {"lateral_acceleration_deadband_g", "lateral acceleration deadband", "g",
     "ay width of torque-ay loop at zero torque", OFF(ay_deadband_mps2), 1.0 / MPS2_PER_G},
    {"torque_deadband_deg", "torque deadband", "deg",
     "SWA width of torque-SWA loop at zero torque", OFF(torque_deadband_rad), RAD2DEG},
    {"steering_hysteresis_deg", "steering hysteresis", "deg",
     "SWA width of ay-SWA loop at ay = 0", OFF(hysteresis_rad), RAD2DEG},
};
#define NROWS (sizeof rows / sizeof rows[0])

static double metric(const kcs_oncentre_metrics *m, const row *r)
{
    double v;
    memcpy(&v, (const char *)m + r->offset, sizeof v);
    return v * r->scale;
}

static double ratio(const kcs_oncentre_metrics *m)
{
    return m->min_sensitivity_mps2_per_rad / m->sensitivity_01g_mps2_per_rad;
}

static void json_metrics(json *j, const char *key, const kcs_oncentre_metrics *m)
{
    json_kv_begin_object(j, key);
    for (size_t k = 0; k < NROWS; k++)
        json_kv_num(j, rows[k].name, metric(m, &rows[k]));
    json_kv_num(j, "sensitivity_ratio_minimum_to_0_1g", ratio(m));
    json_end_object(j);
}

static const char *const loop_cols[] = {
    "t_s", "steering_wheel_angle_deg", "steering_wheel_rate_deg_per_s", "road_wheel_angle_deg",
    "lateral_acceleration_g", "yaw_rate_deg_per_s", "front_force_N", "torsion_bar_torque_Nm",
    "steering_wheel_torque_Nm",
};
#define NLOOP (sizeof loop_cols / sizeof loop_cols[0])

static void loop_values(double out[NLOOP], const kcs_oncentre_sample *s)
{
    out[0] = s->t_s;
    out[1] = s->steering_wheel_angle_rad * RAD2DEG;
    out[2] = s->steering_wheel_rate_radps * RAD2DEG;
    out[3] = s->road_wheel_angle_rad * RAD2DEG;
    out[4] = s->lateral_acceleration_mps2 / MPS2_PER_G;
    out[5] = s->yaw_rate_radps * RAD2DEG;
    out[6] = s->front_force_n;
    out[7] = s->torsion_bar_torque_nm;
    out[8] = s->steering_wheel_torque_nm;
}

static void text_num(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, " %12.4f", v);
    else
        fprintf(f, " %12s", "-");
}

/* Why the weave has no lag: ay does not cross zero upwards in the last cycle. */
#define NO_LAG "ay has no upward zero crossing in the last cycle"

/*
 * The weave's loops come from its last cycle, so the slowest free mode of the 2-DOF model
 * must have decayed by then (to 1 %: t >= 4.6 time constants). Near the critical speed of
 * an oversteering car it never does: refuse such a speed, with the bound, before running.
 */
static int check_weave_settles(const kcs_design *d, const kcs_oncentre_opts *o)
{
    const kcs_vehicle *v = kcs_design_vehicle(d);
    kcs_budget b;
    if (kcs_budget_compute(&b, v, 0.0, NULL) != KCS_OK)
        return 0; /* the analysis reports the design's problem itself */
    const double U = o->speed_mps > 0.0 ? o->speed_mps : KCS_REFERENCE_SPEED_MPS;
    if (o->speed_mps > 0.0 && cli_check_speed("oncentre", "--speed", U))
        return EXIT_USAGE;
    if (cli_check_below_critical("oncentre", "--speed", U, b.critical_speed_mps))
        return EXIT_USAGE;
    kcs_bicycle bike;
    kcs_modes md;
    kcs_budget_bicycle(&bike, v, &b);
    kcs_bicycle_modes(&md, &bike, U);
    const double f = o->frequency_hz > 0.0 ? o->frequency_hz : KCS_ONCENTRE_FREQUENCY_HZ;
    const unsigned n = o->cycles ? o->cycles : KCS_ONCENTRE_CYCLES;
    const double t_last = (double)(n - 1) / f, tau = -1.0 / md.eig_re[0];
    if (md.eig_re[0] < 0.0 && tau * log(100.0) <= t_last)
        return 0;
    cli_usage_error("oncentre", "--speed %g m/s: the weave cannot settle: the slowest mode of the "
                    "2-DOF model decays with a time constant of %.3g s, and the last of %u cycles "
                    "at %g Hz starts at %g s (needs at most %.3g s; lower the speed, or raise "
                    "--cycles)", U, tau, n, f, t_last, t_last / log(100.0));
    return EXIT_USAGE;
}

static void write_text(FILE *f, const kcs_design *d, const kcs_oncentre_summary *r)
{
    fprintf(f, "On-centre: %s at %.2f m/s (%.1f km/h)\n", kcs_design_name(d), r->speed_mps,
            r->speed_mps * 3.6);
    fprintf(f, "weave: %.3g Hz, SWA amplitude %.3f deg (steady-state peak %.3f g), %u cycles, "
               "loops from the last\n",
            r->frequency_hz, r->swa_amplitude_rad * RAD2DEG, r->peak_ay_mps2 / MPS2_PER_G,
            r->cycles);
    fprintf(f, "       reached %.4f g; ay lags SWA by ", r->weave_peak_ay_mps2 / MPS2_PER_G);
    if (isfinite(r->weave_ay_lag_s))
        fprintf(f, "%.3f s\n", r->weave_ay_lag_s);
    else
        fprintf(f, "none (%s)\n", NO_LAG);
    fprintf(f, "friction: column %.3f N*m; rack %.1f N = %.3f N*m at the torsion bar at 0 g%s\n\n",
            r->column_friction_nm, kcs_design_vehicle(d)->steering.rack_friction_n,
            r->rack_friction_torque_nm,
            r->rack_friction_ignored ? " (ignored: no steering arm)" : "");
    fprintf(f, "%-32s %-12s %12s %12s  %s\n", "metric", "unit", "quasi-static", "weave",
            "definition");
    for (size_t k = 0; k < NROWS; k++) {
        fprintf(f, "%-32s %-12s", rows[k].label, rows[k].unit);
        text_num(f, metric(&r->quasi_static, &rows[k]));
        text_num(f, metric(&r->weave, &rows[k]));
        fprintf(f, "  %s\n", rows[k].definition);
    }
    fprintf(f, "%-32s %-12s", "  minimum / at 0.1 g", "");
    text_num(f, ratio(&r->quasi_static));
    text_num(f, ratio(&r->weave));
    fprintf(f, "  linearity\n");
    fprintf(f, "\nSlopes are central differences over +-5 %% of the peak ay, except the quasi-static "
               "torque gradient\nat 0 g: the tangent, as `kcsteer steering` gives it. The weave "
               "column includes the vehicle's\ndynamics at %.3g Hz (frictionless loops open by its "
               "phase lag); quasi-static friction metrics\ncome from the steady winding and "
               "returning branches. Loop samples: --format json, or csv --table loops.\n",
            r->frequency_hz);
}

static int read_cycles(const char *cmd, const cli_opt *o, const char *val)
{
    unsigned *out = o->dest;
    char *end;
    errno = 0;
    unsigned long n = strtoul(val, &end, 10);
    if (errno || end == val || *end != '\0' || val[0] == '-' || n < 2 || n > 1000) {
        cli_usage_error(cmd, "--cycles %s: must be a whole number from 2 to 1000 (the "
                                    "loops are the last cycle, after one or more to settle)",
                        val);
        return -1;
    }
    *out = (unsigned)n;
    return 0;
}

/* What the writers print. */
typedef struct oncentre_out {
    const kcs_design *d;
    const kcs_oncentre_summary *r;
    const kcs_oncentre_sample *loop; /* n samples */
    size_t n;
} oncentre_out;

static void write_json(FILE *f, const void *ctx)
{
    const kcs_design *d = ((const oncentre_out *)ctx)->d;
    const kcs_oncentre_summary *r = ((const oncentre_out *)ctx)->r;
    json j;
    json_open(&j, f);
    json_kv_str(&j, "design", kcs_design_name(d));
    json_kv_num(&j, "speed_mps", r->speed_mps);
    json_kv_num(&j, "speed_kmh", r->speed_mps * 3.6);
    json_kv_num(&j, "frequency_hz", r->frequency_hz);
    json_kv_num(&j, "peak_ay_g", r->peak_ay_mps2 / MPS2_PER_G);
    json_kv_num(&j, "cycles", (double)r->cycles);
    json_kv_num(&j, "swa_amplitude_deg", r->swa_amplitude_rad * RAD2DEG);
    json_kv_num(&j, "weave_peak_ay_g", r->weave_peak_ay_mps2 / MPS2_PER_G);
    val_json(&j, "weave_ay_lag_s",
             isfinite(r->weave_ay_lag_s) ? cli_val(r->weave_ay_lag_s) : cli_none("none", NO_LAG));
    json_kv_num(&j, "column_friction_Nm", r->column_friction_nm);
    json_kv_num(&j, "rack_friction_N", kcs_design_vehicle(d)->steering.rack_friction_n);
    json_kv_num(&j, "rack_friction_torque_Nm", r->rack_friction_torque_nm);
    json_kv_bool(&j, "rack_friction_ignored", r->rack_friction_ignored);
    json_kv_num(&j, "front_stiffness_without_steering_N_per_deg",
                r->front_stiffness_n_per_rad / RAD2DEG);
    json_kv_num(&j, "rear_stiffness_N_per_deg", r->rear_stiffness_n_per_rad / RAD2DEG);
    json_metrics(&j, "quasi_static", &r->quasi_static);
    json_metrics(&j, "weave", &r->weave);
    json_kv_begin_array(&j, "loop");
    const oncentre_out *x = ctx;
    for (size_t i = 0; i < x->n; i++) {
        double v[NLOOP];
        loop_values(v, &x->loop[i]);
        json_begin_object(&j);
        for (size_t k = 0; k < NLOOP; k++)
            json_kv_num(&j, loop_cols[k], v[k]);
        json_end_object(&j);
    }
    json_close(&j, "]}");
}

static void write_csv_loops(FILE *f, const void *ctx)
{
    for (size_t k = 0; k < NLOOP; k++)
        fprintf(f, "%s%s", k ? "," : "", loop_cols[k]);
    fputc('\n', f);
    const oncentre_out *x = ctx;
    for (size_t i = 0; i < x->n; i++) {
        double v[NLOOP];
        loop_values(v, &x->loop[i]);
        csv_nums(f, v, NLOOP);
        fputc('\n', f);
    }
}

static void write_csv_metrics(FILE *f, const void *ctx)
{
    const kcs_oncentre_summary *r = ((const oncentre_out *)ctx)->r;
    fputs("metric,unit,quasi_static,weave\n", f);
    for (size_t k = 0; k < NROWS; k++) {
        csv_str(f, rows[k].name);
        fputc(',', f);
        csv_str(f, rows[k].unit);
        fputc(',', f);
        csv_num(f, metric(&r->quasi_static, &rows[k]));
        fputc(',', f);
        csv_num(f, metric(&r->weave, &rows[k]));
        fputc('\n', f);
    }
    fputs("sensitivity_ratio_minimum_to_0_1g,1,", f);
    csv_num(f, ratio(&r->quasi_static));
    fputc(',', f);
    csv_num(f, ratio(&r->weave));
    fputc('\n', f);
}

static void write_text_out(FILE *f, const void *ctx)
{
    write_text(f, ((const oncentre_out *)ctx)->d, ((const oncentre_out *)ctx)->r);
}

int cmd_oncentre(int argc, char **argv)
{
    common_opts c = {FMT_TEXT, NULL, NULL};
    kcs_oncentre_opts opts = {0};
    int table_loops = 0;
    const char *const tables[] = {"metrics", "loops", NULL};
    const cli_opt options[] = {
        {.name = "speed", .kind = CLI_QUANTITY, .dest = &opts.speed_mps, .unit = "m/s",
         .min = KCS_ONCENTRE_SPEED_MIN_MPS, .max = KCS_ONCENTRE_SPEED_MAX_MPS, .per_unit = 1.0,
         .range_unit = "m/s", .why = "on-centre feel is a road-speed test; slower, the weave is "
                                     "too stiff to integrate"},
        {.name = "frequency", .kind = CLI_QUANTITY, .dest = &opts.frequency_hz, .unit = "Hz",
         .min = KCS_ONCENTRE_FREQUENCY_MIN_HZ, .max = KCS_ONCENTRE_FREQUENCY_MAX_HZ,
         .per_unit = 1.0, .range_unit = "Hz",
         .why = "slower weaves are the quasi-static column and cost work in proportion to their "
                "period; faster ones are beyond the 2-DOF model"},
        {.name = "peak-ay", .kind = CLI_QUANTITY, .dest = &opts.peak_ay_mps2, .unit = "g",
         .min = 0.01 * MPS2_PER_G, .max = MPS2_PER_G, .per_unit = MPS2_PER_G, .range_unit = "g",
         .why = "on-centre is the linear range; no tyre holds more than 1 g"},
        {.name = "cycles", .kind = CLI_CALL, .dest = &opts.cycles, .call = read_cycles},
        {.name = "table", .kind = CLI_NAME, .dest = &table_loops, .names = tables,
         .why = "--table is metrics or loops, not '%s'"},
        {0},
    };
    kcs_design *d;
    int parsed = cli_parse_load(&d, "oncentre", argc, argv, options, help, &c);
    if (parsed >= 0)
        return parsed;
    int status = EXIT_OK;
    if (check_weave_settles(d, &opts))
        return kcs_design_free(d), EXIT_USAGE;
    kcs_oncentre_result *r = kcs_oncentre_result_new();
    if (!r)
        return cli_out_of_memory("oncentre", d);
    kcs_error e;
    int rc = kcs_oncentre_compute(r, kcs_design_vehicle(d), &opts, &e);
    if (rc != KCS_OK) {
        status = cli_analysis_failed(d, &e);
        goto out;
    }
    oncentre_out x = {d, kcs_oncentre_result_summary(r), NULL, 0};
    x.loop = kcs_oncentre_result_loop(r, &x.n);
    out_writer w = c.format == FMT_JSON                 ? write_json
                   : c.format == FMT_CSV && table_loops ? write_csv_loops
                   : c.format == FMT_CSV                ? write_csv_metrics
                                                        : write_text_out;
    status = out_write(c.output, w, &x);
out:
    kcs_oncentre_result_free(r);
    kcs_design_free(d);
    return status;
}
