/* SPDX-License-Identifier: MIT */
/* kcsteer roll: roll stiffness, distribution, roll gradient and per-wheel load transfer. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "values.h"

static const char help[] =
    "usage: kcsteer roll FILE [--format text|json|csv] [-o FILE]\n"
    "\n"
    "Roll stiffness per axle (given, or from the corner springs, 1/2 k MR^2 t^2, and the\n"
    "anti-roll bar, G J/l (MR/lever)^2 t^2), the roll stiffness distribution, the roll\n"
    "gradient (given, or derived with the gravity term m h1/(Kphi - m g h1)), and the\n"
    "vertical load change of each wheel per g of lateral acceleration: geometric (through\n"
    "the roll centre) plus elastic (the axle's share of the roll moment), outer wheel +,\n"
    "inner wheel -. LLTD is the front share of the total load transfer, force basis.\n"
    "The spring-rate and wheel-rate (k MR^2) distributions are shown when both axles give\n"
    "corner springs.\n"
    "A negative roll-centre height (below ground) is valid.\n";

/* Front (rear = 0) or rear share in % of the metric @p name; NaN when it does not exist. */
static double rate_share(const char *name, const kcs_vehicle *v, int rear)
{
    const kcs_metric *m;
    double x = NAN;
    if (kcs_metric_lookup(&m, name, NULL) != KCS_OK || kcs_metric_eval(&x, m, v, NULL, NULL) != KCS_OK)
        return NAN;
    return rear ? 100.0 - x : x;
}

int cmd_roll(int argc, char **argv)
{
    common_opts c = {FMT_TEXT, NULL, NULL};
    const cli_opt opts[] = {{0}};
    kcs_design *d;
    int parsed = cli_parse_load(&d, "roll", argc, argv, opts, help, &c);
    if (parsed >= 0)
        return parsed;
    const kcs_vehicle *v = kcs_design_vehicle(d);
    kcs_roll_props rp;
    kcs_error e;
    if (kcs_roll_compute(&rp, v, &e) != KCS_OK) {
        int status = cli_analysis_failed(d, &e);
        kcs_design_free(d);
        return status;
    }
    const double per_deg = 1.0 / KCS_DEG_PER_RAD; /* N*m/rad -> N*m/deg */
    const double g = MPS2_PER_G;
    const cli_quantity rows[] = {
        {"front_roll_stiffness_Nm_per_deg", "front roll stiffness", "N*m/deg", rp.front.stiffness_nm_per_rad * per_deg},
        {"front_spring_roll_stiffness_Nm_per_deg", "  from springs", "N*m/deg", rp.front.spring_stiffness_nm_per_rad * per_deg},
        {"front_bar_roll_stiffness_Nm_per_deg", "  from anti-roll bar", "N*m/deg", rp.front.bar_stiffness_nm_per_rad * per_deg},
        {"rear_roll_stiffness_Nm_per_deg", "rear roll stiffness", "N*m/deg", rp.rear.stiffness_nm_per_rad * per_deg},
        {"rear_spring_roll_stiffness_Nm_per_deg", "  from springs", "N*m/deg", rp.rear.spring_stiffness_nm_per_rad * per_deg},
        {"rear_bar_roll_stiffness_Nm_per_deg", "  from anti-roll bar", "N*m/deg", rp.rear.bar_stiffness_nm_per_rad * per_deg},
        {"total_roll_stiffness_Nm_per_deg", "total roll stiffness", "N*m/deg", rp.total_stiffness_nm_per_rad * per_deg},
        {"roll_stiffness_distribution_front_percent", "roll stiffness distribution, front", "%", 100.0 * rp.stiffness_distribution_front},
        {"roll_stiffness_distribution_rear_percent", "roll stiffness distribution, rear", "%", 100.0 * (1.0 - rp.stiffness_distribution_front)},
        {"spring_rate_distribution_front_percent", "spring rate distribution, front", "%", rate_share("spring_rate_distribution_front_pct", v, 0)},
        {"spring_rate_distribution_rear_percent", "spring rate distribution, rear", "%", rate_share("spring_rate_distribution_front_pct", v, 1)},
        {"wheel_rate_distribution_front_percent", "wheel rate distribution, front", "%", rate_share("wheel_rate_distribution_front_pct", v, 0)},
        {"wheel_rate_distribution_rear_percent", "wheel rate distribution, rear", "%", rate_share("wheel_rate_distribution_front_pct", v, 1)},
        {"lltd_front_percent", "lateral load transfer distribution, front", "%", 100.0 * rp.lltd_front},
        {"roll_axis_height_at_cg_m", "roll-axis height at the CG", "m", rp.roll_axis_height_m},
        {"roll_arm_m", "CG above the roll axis, h1", "m", rp.roll_arm_m},
        {"roll_gradient_deg_per_g", "roll gradient (used)", "deg/g", DEG_PER_G(rp.gradient_rad_per_mps2)},
        {"roll_gradient_derived_deg_per_g", "roll gradient from stiffnesses", "deg/g", DEG_PER_G(rp.gradient_derived_rad_per_mps2)},
        {"front_static_wheel_load_N", "front static wheel load", "N", rp.front.static_wheel_load_n},
        {"front_geometric_transfer_N_per_g", "front load transfer per wheel: geometric", "N/g", rp.front.geometric_transfer_n_per_mps2 * g},
        {"front_elastic_transfer_N_per_g", "front load transfer per wheel: elastic", "N/g", rp.front.elastic_transfer_n_per_mps2 * g},
        {"front_load_transfer_N_per_g", "front load transfer per wheel", "N/g", rp.front.load_transfer_n_per_mps2 * g},
        {"rear_static_wheel_load_N", "rear static wheel load", "N", rp.rear.static_wheel_load_n},
        {"rear_geometric_transfer_N_per_g", "rear load transfer per wheel: geometric", "N/g", rp.rear.geometric_transfer_n_per_mps2 * g},
        {"rear_elastic_transfer_N_per_g", "rear load transfer per wheel: elastic", "N/g", rp.rear.elastic_transfer_n_per_mps2 * g},
        {"rear_load_transfer_N_per_g", "rear load transfer per wheel", "N/g", rp.rear.load_transfer_n_per_mps2 * g},
    };
    const size_t n = sizeof rows / sizeof rows[0];
    out_stream o;
    if (out_open(&o, c.output)) {
        kcs_design_free(d);
        return EXIT_IO;
    }
    if (c.format == FMT_JSON) {
        json j;
        json_init(&j, o.f);
        json_begin_object(&j);
        json_kv_str(&j, "design", kcs_design_name(d));
        json_kv_bool(&j, "roll_gradient_given", rp.gradient_given);
        cli_quantities_json(&j, rows, n);
        json_close(&j, "}");
    } else if (c.format == FMT_CSV) {
        fputs("quantity,value,unit\n", o.f);
        cli_quantities_csv(o.f, rows, n);
    } else {
        fprintf(o.f, "Roll and load transfer: %s\n", kcs_design_name(d));
        if (rp.total_stiffness_nm_per_rad <= 0.0)
            fprintf(o.f, "(no roll stiffness in the design: the elastic split uses a %.0f %% front "
                         "distribution)\n",
                    100.0 * rp.stiffness_distribution_front);
        fputc('\n', o.f);
        for (size_t k = 0; k < n; k++) {
            if (!isfinite(rows[k].v) || (rows[k].label[0] == ' ' && rows[k].v == 0.0))
                continue;
            fprintf(o.f, "%-44s %12.4g %s\n", rows[k].label, rows[k].v, rows[k].unit);
        }
        fprintf(o.f, "\nroll gradient: %s\n",
                rp.gradient_given ? "given in the design"
                : isfinite(rp.gradient_derived_rad_per_mps2)
                    ? "derived from the roll stiffnesses, gravity term included"
                    : "unknown (give roll.gradient, or roll stiffnesses with vehicle.cg_height)");
        if (!(v->cg_height_m > 0.0) || !(v->front.track_m > 0.0) || !(v->rear.track_m > 0.0))
            fprintf(o.f, "load transfer: needs vehicle.cg_height and both tracks (shown as 0)\n");
    }
    kcs_design_free(d);
    return out_close(&o, 1);
}
