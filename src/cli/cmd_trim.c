/* SPDX-License-Identifier: MIT */
/* kcsteer trim: a steady-state turn of the 2-DOF model at a speed. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "values.h"

static const char help[] =
    "usage: kcsteer trim FILE --speed V (--ay G | --radius R | --steer D)\n"
    "                         [--ax G] [--format text|json|csv] [-o FILE]\n"
    "\n"
    "Steady-state turn of the 2-DOF model (effective axle stiffnesses from the 0 g\n"
    "understeer budget) at forward speed V holding one of: lateral acceleration,\n"
    "path radius, or road-wheel steer angle. Axes ISO 8855 (y left, a left turn is\n"
    "positive); slip angle alpha = (v +/- a r)/U - delta and Fy = -C alpha, so a left\n"
    "turn has negative slip angles (the signs of the Buick case study,\n"
    "designs/buick-1949.yaml). A negative --ay, --radius or --steer is a right turn.\n"
    "\n"
    "Options:\n"
    "  --speed V    forward speed with its unit (20m/s, 72km/h)\n"
    "  --ay G       lateral acceleration, g by default (0.3, 2.94m/s^2)\n"
    "  --radius R   path radius at the CG, m by default\n"
    "  --steer D    road-wheel steer angle, deg by default\n"
    "  --ax G       longitudinal acceleration, g (negative: braking): the effective\n"
    "               stiffnesses of the budget with its traction rows (docs/traction.md)\n"
    "  --format F   text (default), json or csv;  -o FILE  write to FILE\n"
    "\n"
    "Example: kcsteer trim designs/buick-1949.yaml --speed 20m/s --ay 0.3\n";

/*
 * The linear 2-DOF model means something for road tyres below their friction limit (about
 * 1.5 g: refuse beyond 2 g) and for small steer angles (delta ~ L/R: a radius of at least
 * twice the wheelbase, a steer of at most 30 deg).
 */
static int check_input(kcs_trim_input kind, double value, double wheelbase)
{
    if (kind == KCS_TRIM_LATERAL_ACCELERATION && fabs(value) > 2.0 * MPS2_PER_G) {
        cli_usage_error("trim", "--ay %g g: must be at most 2 g in size (the linear tyre has no "
                        "limit, road tyres give no more than about 1.5 g)", value / MPS2_PER_G);
        return EXIT_USAGE;
    }
    if (kind == KCS_TRIM_RADIUS && fabs(value) < 2.0 * wheelbase) {
        cli_usage_error("trim", "--radius %g m: must be at least %.3g m in size, twice the "
                        "wheelbase (the 2-DOF model's steer angles are small)", value,
                        2.0 * wheelbase);
        return EXIT_USAGE;
    }
    if (kind == KCS_TRIM_STEER && fabs(value) > 30.0 / RAD2DEG) {
        cli_usage_error("trim", "--steer %g deg: must be at most 30 deg in size (the 2-DOF "
                        "model's steer angles are small)", value * RAD2DEG);
        return EXIT_USAGE;
    }
    return 0;
}

/* The steady turn @p t of design @p d as text, JSON or CSV to the command's output. */
static int write_trim(const common_opts *c, const kcs_design *d, const kcs_trim *t, double ax)
{
    const double ratio = kcs_steering_ratio(&kcs_design_vehicle(d)->steering);
    const double swa = ratio > 0.0 ? t->steer_rad * ratio * RAD2DEG : (double)NAN;
    const cli_quantity rows[] = {
        {"speed_mps", "speed", "m/s", t->speed_mps},
        {"lateral_acceleration_g", "lateral acceleration", "g", t->lateral_acceleration_mps2 / MPS2_PER_G},
        {"radius_m", "turn radius", "m", t->radius_m},
        {"yaw_rate_deg_per_s", "yaw rate", "deg/s", t->yaw_rate_radps * RAD2DEG},
        {"lateral_velocity_mps", "lateral velocity, v", "m/s", t->lateral_velocity_mps},
        {"sideslip_deg", "sideslip at the CG", "deg", t->sideslip_rad * RAD2DEG},
        {"steer_angle_deg", "steer angle (road wheel)", "deg", t->steer_rad * RAD2DEG},
        {"steering_wheel_angle_deg", "steering-wheel angle", "deg", swa},
        {"front_slip_angle_deg", "front slip angle", "deg", t->front_slip_rad * RAD2DEG},
        {"rear_slip_angle_deg", "rear slip angle", "deg", t->rear_slip_rad * RAD2DEG},
        {"front_lateral_force_N", "front lateral force", "N", t->front_force_n},
        {"rear_lateral_force_N", "rear lateral force", "N", t->rear_force_n},
    };
    const size_t nrows = sizeof rows / sizeof rows[0];
    out_stream o;
    if (out_open(&o, c->output))
        return EXIT_IO;
    if (c->format == FMT_JSON) {
        json j;
        json_init(&j, o.f);
        json_begin_object(&j);
        json_kv_str(&j, "design", kcs_design_name(d));
        if (ax != 0.0)
            json_kv_num(&j, "longitudinal_acceleration_g", ax / MPS2_PER_G);
        cli_quantities_json(&j, rows, nrows);
        json_close(&j, "}");
    } else if (c->format == FMT_CSV) {
        fputs("quantity,value,unit\n", o.f);
        if (ax != 0.0) {
            fputs("longitudinal_acceleration,", o.f);
            csv_num(o.f, ax / MPS2_PER_G);
            fputs(",g\n", o.f);
        }
        cli_quantities_csv(o.f, rows, nrows);
    } else {
        fprintf(o.f, "Steady-state turn: %s (2-DOF model, ISO 8855 axes, left turn positive)\n\n",
                kcs_design_name(d));
        if (ax != 0.0)
            fprintf(o.f, "%-28s %12.4f g (budget with its traction rows)\n",
                    "longitudinal acceleration", ax / MPS2_PER_G);
        for (size_t k = 0; k < nrows; k++) {
            if (!isfinite(rows[k].v) && k != 2)
                continue;
            if (rows[k].unit[0] == 'N')
                fprintf(o.f, "%-28s %12.2f %s\n", rows[k].label, rows[k].v, rows[k].unit);
            else
                fprintf(o.f, "%-28s %12.4f %s\n", rows[k].label, rows[k].v, rows[k].unit);
        }
    }
    return out_close(&o, 1);
}

int cmd_trim(int argc, char **argv)
{
    common_opts c = {FMT_TEXT, NULL, NULL};
    double speed = (double)NAN, ax = 0.0;
    int have_speed = 0;
    /* The three ways to give the trim condition, one of which is given. */
    double in_value[3] = {NAN, NAN, NAN};
    int in_given[3] = {0, 0, 0};
    static const kcs_trim_input kinds[] = {KCS_TRIM_LATERAL_ACCELERATION, KCS_TRIM_RADIUS,
                                           KCS_TRIM_STEER};
    cli_opt opts[] = {
        CLI_OPT_SPEED(&speed),
        {.name = "ay", .kind = CLI_QUANTITY, .dest = &in_value[0], .unit = "g", .given = &in_given[0]},
        {.name = "radius", .kind = CLI_QUANTITY, .dest = &in_value[1], .unit = "m", .given = &in_given[1]},
        {.name = "steer", .kind = CLI_QUANTITY, .dest = &in_value[2], .unit = "deg", .given = &in_given[2]},
        CLI_OPT_AX(&ax),
        {0},
    };
    opts[0].given = &have_speed;
    int parsed = cli_parse_design("trim", argc, argv, opts, help, &c);
    if (parsed >= 0)
        return parsed;
    int inputs = in_given[0] + in_given[1] + in_given[2];
    size_t k = in_given[0] ? 0 : in_given[1] ? 1 : 2;
    const kcs_trim_input kind = kinds[k];
    const double value = in_value[k];
    if (!have_speed || !(speed > 0.0)) {
        cli_usage_error("trim", have_speed ? "--speed must be > 0" : "missing --speed");
        return EXIT_USAGE;
    }
    if (inputs != 1) {
        cli_usage_error("trim", "give exactly one of --ay, --radius and --steer");
        return EXIT_USAGE;
    }
    if (cli_check_speed("trim", "--speed", speed))
        return EXIT_USAGE;
    kcs_design *d;
    kcs_bicycle bike;
    kcs_budget b;
    int load_status = cli_load_bicycle(&d, &bike, &b, c.file);
    if (load_status)
        return load_status;
    kcs_error e;
    if (ax != 0.0) {
        const kcs_vehicle *v = kcs_design_vehicle(d);
        if (kcs_budget_compute_ax(&b, v, 0.0, ax, KCS_REFERENCE_SPEED_MPS, &e) != KCS_OK) {
            int st = cli_analysis_failed(d, &e);
            kcs_design_free(d);
            return st;
        }
        kcs_budget_bicycle(&bike, v, &b);
    }
    if (check_input(kind, value, bike.a_m + bike.b_m)) {
        kcs_design_free(d);
        return EXIT_USAGE;
    }
    kcs_trim t;
    int rc = kcs_bicycle_trim(&t, &bike, speed, kind, value, &e);
    if (kind == KCS_TRIM_STEER && cli_at_critical_speed(speed, b.critical_speed_mps))
        rc = KCS_EINFEASIBLE; /* to 1e-9: the gain the steer would multiply is rounding noise */
    if (rc == KCS_EINFEASIBLE && kind == KCS_TRIM_STEER) {
        /* L + K U^2 = 0: every yaw rate is steady at zero steer, none at another. */
        cli_usage_error("trim", "--speed %g m/s: no steady turn holds a steer angle at the "
                        "critical speed %.2f m/s of this design; give --ay or --radius, or "
                        "another speed", speed, b.critical_speed_mps);
        kcs_design_free(d);
        return EXIT_USAGE;
    }
    if (rc != KCS_OK) {
        fprintf(stderr, "kcsteer trim: %s\n", e.message);
        kcs_design_free(d);
        return cli_exit_status(&e);
    }
    int status = write_trim(&c, d, &t, ax);
    kcs_design_free(d);
    return status;
}
