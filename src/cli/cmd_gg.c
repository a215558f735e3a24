/* SPDX-License-Identifier: MIT */
/* kcsteer gg: the g-g diagram; and the --ax option and traction rows the analysis commands share. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "values.h"

static const char help[] =
    "usage: kcsteer gg FILE [--directions N] [--ax G] [--format text|json|csv] [-o FILE]\n"
    "\n"
    "The g-g diagram: in each of N directions of the (ax, ay) plane, from +ax (full\n"
    "power) counter-clockwise, the largest combined acceleration at which the steady\n"
    "turn of 'kcsteer sweep' still exists (its per-wheel model at that ax, 100 km/h),\n"
    "and the axle that fails first (front: plough, limit understeer; rear: spin, limit\n"
    "oversteer). The pure-ay points are the sweep's limit ay. The drive split (drive:)\n"
    "or the brake balance (brakes:) shares Fx between the axles; each driven or braked\n"
    "axle's lateral curve shrinks by its friction ellipse. Directions the design cannot\n"
    "analyse (power without drive:, braking without brakes:, tyres without a grip\n"
    "limit) are reported as not computed. docs/traction.md has the construction.\n"
    "\n"
    "Options:\n"
    "  --directions N  number of directions, 4 to 3600 (default 72: every 5 deg)\n"
    "  --ax G          also the limit ay at this longitudinal acceleration (g; negative:\n"
    "                  braking) and the axle that saturates there\n"
    "  --format F      text (default), json or csv\n"
    "  -o FILE         write to FILE (atomically) instead of standard output\n";

void cli_traction_rows_text(FILE *f, const kcs_vehicle *v, const kcs_budget *b)
{
    const int n = kcs_traction_row_count(v, b->longitudinal_accel_mps2);
    for (int r = 0; r < n; r++) {
        double fr = DEG_PER_G(b->traction_front[r]), rr = DEG_PER_G(b->traction_rear[r]);
        fprintf(f, "%-24s %12.4f %12.4f %14.4f\n", kcs_traction_row_name((kcs_traction_row)r),
                fr, rr, fr - rr);
    }
}

void cli_traction_rows_json(json *j, const kcs_vehicle *v, const kcs_budget *b)
{
    json_kv_num(j, "longitudinal_accel_g", b->longitudinal_accel_mps2 / MPS2_PER_G);
    json_kv_str(j, "drive_layout", kcs_drive_layout_name(v->drive.layout));
    json_kv_begin_array(j, "traction_terms");
    const int n = kcs_traction_row_count(v, b->longitudinal_accel_mps2);
    for (int r = 0; r < n; r++) {
        json_begin_object(j);
        json_kv_str(j, "name", kcs_traction_row_name((kcs_traction_row)r));
        json_kv_num(j, "front_deg_per_g", DEG_PER_G(b->traction_front[r]));
        json_kv_num(j, "rear_deg_per_g", DEG_PER_G(b->traction_rear[r]));
        json_end_object(j);
    }
    json_end_array(j);
}

static const char *axle_word(int axle)
{
    return axle == 0 ? "front (plough)" : axle == 1 ? "rear (spin)" : "-";
}

/* The limit ay at a fixed ax (--ax), when asked. */
typedef struct gg_limit {
    int asked;
    double ax, ay;
    int axle;
} gg_limit;

/* What the output shows. */
typedef struct gg_out {
    const kcs_design *d;
    const kcs_gg_point *p;
    size_t n;
    const gg_limit *lim;
} gg_out;

static void write_text(FILE *f, const void *ctx)
{
    const gg_out *x = ctx;
    const kcs_design *d = x->d;
    const kcs_gg_point *p = x->p;
    const kcs_vehicle *v = kcs_design_vehicle(d);
    text_begin_design(f, "g-g diagram", d);
    fprintf(f, "Drive %s; brakes %s; %zu directions from +ax (power) counter-clockwise.\n\n",
            kcs_drive_layout_name(v->drive.layout),
            v->drive.brake_front_share > 0.0 ? "given" : "not given", x->n);
    fprintf(f, "%12s %10s %10s %12s  %s\n", "direction deg", "ax g", "ay g", "combined g",
            "limiting axle");
    for (size_t k = 0; k < x->n; k++) {
        if (!isfinite(p[k].ax_mps2)) {
            const double c = cos(p[k].direction_rad);
            fprintf(f, "%12.1f %10s %10s %12s  not computed (%s)\n", p[k].direction_rad * RAD2DEG,
                    "-", "-", "-",
                    c > 1e-12 && v->drive.layout == KCS_DRIVE_NONE      ? "no drive: in the design"
                    : c < -1e-12 && !(v->drive.brake_front_share > 0.0) ? "no brakes: in the design"
                                                                        : "no grip limit: linear tyres");
            continue;
        }
        fprintf(f, "%12.1f %10.4f %10.4f %12.4f  %s\n", p[k].direction_rad * RAD2DEG,
                p[k].ax_mps2 / MPS2_PER_G, p[k].ay_mps2 / MPS2_PER_G,
                hypot(p[k].ax_mps2, p[k].ay_mps2) / MPS2_PER_G, axle_word(p[k].limiting_axle));
    }
    if (x->lim->asked)
        fprintf(f, "\nlimit ay at ax = %.4f g: %.4f g; the %s axle saturates first (%s)\n",
                x->lim->ax / MPS2_PER_G, x->lim->ay / MPS2_PER_G, x->lim->axle ? "rear" : "front",
                x->lim->axle ? "spin, limit oversteer" : "plough, limit understeer");
}

static void write_json(FILE *f, const void *ctx)
{
    const gg_out *x = ctx;
    json j;
    const kcs_design *d = x->d;
    const kcs_gg_point *p = x->p;
    const kcs_vehicle *v = kcs_design_vehicle(d);
    json_begin_design(&j, f, d);
    json_kv_str(&j, "drive_layout", kcs_drive_layout_name(v->drive.layout));
    json_kv_begin_array(&j, "points");
    for (size_t k = 0; k < x->n; k++) {
        json_begin_object(&j);
        json_kv_num(&j, "direction_deg", p[k].direction_rad * RAD2DEG);
        json_kv_num(&j, "ax_g", p[k].ax_mps2 / MPS2_PER_G);
        json_kv_num(&j, "ay_g", p[k].ay_mps2 / MPS2_PER_G);
        json_kv_str(&j, "limiting_axle", p[k].limiting_axle == 0   ? "front"
                                         : p[k].limiting_axle == 1 ? "rear"
                                                                   : "none");
        json_end_object(&j);
    }
    json_end_array(&j);
    if (x->lim->asked) {
        json_kv_begin_object(&j, "limit");
        json_kv_num(&j, "ax_g", x->lim->ax / MPS2_PER_G);
        json_kv_num(&j, "ay_g", x->lim->ay / MPS2_PER_G);
        json_kv_str(&j, "limiting_axle", x->lim->axle ? "rear" : "front");
        json_kv_str(&j, "limit_behaviour", x->lim->axle ? "spin" : "plough");
        json_end_object(&j);
    }
    json_close(&j, "}");
}

static void write_csv(FILE *f, const void *ctx)
{
    const gg_out *x = ctx;
    const kcs_gg_point *p = x->p;
    const size_t n = x->n;
    fputs("direction_deg,ax_g,ay_g,limiting_axle\n", f);
    for (size_t k = 0; k < n; k++) {
        csv_num(f, p[k].direction_rad * RAD2DEG);
        fputc(',', f);
        csv_num(f, p[k].ax_mps2 / MPS2_PER_G);
        fputc(',', f);
        csv_num(f, p[k].ay_mps2 / MPS2_PER_G);
        fprintf(f, ",%s\n", p[k].limiting_axle == 0 ? "front" : p[k].limiting_axle == 1 ? "rear" : "");
    }
}

static int read_directions(const char *cmd, const cli_opt *o, const char *val)
{
    char *end;
    double *dirs = o->dest;
    *dirs = strtod(val, &end);
    if (*end || *dirs != floor(*dirs) || !(*dirs >= 4.0 && *dirs <= 3600.0)) {
        cli_usage_error(cmd, "--directions %s: must be a whole number from 4 to 3600", val);
        return -1;
    }
    return 0;
}

int cmd_gg(int argc, char **argv)
{
    common_opts c = {FMT_TEXT, NULL, NULL};
    double dirs = 72.0;
    gg_limit lim = {0, 0.0, 0.0, -1};
    cli_opt opts[] = {
        CLI_OPT_AX(&lim.ax),
        {.name = "directions", .kind = CLI_CALL, .dest = &dirs, .call = read_directions},
        {0},
    };
    opts[0].given = &lim.asked;
    kcs_design *d;
    int status = cli_parse_load(&d, "gg", argc, argv, opts, help, &c);
    if (status >= 0)
        return status;
    const kcs_vehicle *v = kcs_design_vehicle(d);
    const size_t n = (size_t)dirs;
    kcs_gg_point *p = malloc(n * sizeof *p);
    if (!p)
        return cli_out_of_memory("gg", d);
    kcs_error e;
    status = kcs_gg_compute(p, n, v, &e);
    if (status == KCS_OK && lim.asked)
        status = kcs_gg_limit_ay(&lim.ay, &lim.axle, v, lim.ax, &e);
    const gg_out x = {d, p, n, &lim};
    status = status != KCS_OK ? cli_analysis_failed(d, &e)
                              : out_write(c.output, out_writer_for(c.format, write_json, write_csv, write_text), &x);
    free(p);
    kcs_design_free(d);
    return status;
}
