/* SPDX-License-Identifier: MIT */
/* kcsteer budget: the understeer budget with its reconciliation against a numerical solve. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "values.h"

static const char help[] =
    "usage: kcsteer budget FILE [--ay G] [--ax G] [--format text|json|csv] [-o FILE]\n"
    "\n"
    "Every contribution to the front and rear cornering compliances Df and Dr (deg/g),\n"
    "their sums and the understeer gradient K = Df - Dr, as tangent gradients at a\n"
    "reference lateral acceleration (default 0 g; the load_transfer row is zero there\n"
    "and grows with ay). Also the stability and static margins, the neutral steer point,\n"
    "the effective axle cornering stiffnesses, and the characteristic speed (K > 0) or\n"
    "critical speed (K < 0).\n"
    "\n"
    "Sign convention: steer OUT OF THE TURN is positive on both axles, so a positive\n"
    "rear entry is an oversteer effect and a negative rear entry adds understeer.\n"
    "\n"
    "Reconciliation: K is recomputed from a numerical steady-state solve of the same\n"
    "model on a 100 m constant radius (slope of steer against ay); the relative residual\n"
    "is printed with the budget.\n"
    "\n"
    "Options:\n"
    "  --ay G        reference lateral acceleration, g by default (0.3, 2.9m/s^2)\n"
    "  --ax G        longitudinal acceleration, g by default; negative is braking\n"
    "                (needs drive: or brakes: in the design; docs/traction.md): adds\n"
    "                the traction rows\n"
    "  --speed V     forward speed for speed-sensitive assist, with its unit (default\n"
    "                100 km/h); without a valve-curve family it changes nothing\n"
    "  --format F    text (default), json or csv\n"
    "  -o FILE       write to FILE (atomically) instead of standard output\n";

/* At ax != 0 the front tractive force's lateral part Fx L/R moves the front tyre force off
 * the budget's operating point (F A, the straight-running limit): reconcile where L/R is
 * small, KCS_RECONCILE_TRACTION_RADIUS_M (docs/traction.md). */
#define RECONCILE_RADIUS_M 100.0

/* What the output shows. */
typedef struct budget_out {
    const kcs_design *d;
    const kcs_budget *b;
    const kcs_reconcile *rc;
} budget_out;

/* The steady torque-steer pull at ay = 0 (docs/traction.md "Torque steer"). */
static void write_pull_text(FILE *f, const kcs_budget *b)
{
    const double a = b->torque_steer_pull_rad * RAD2DEG;
    const char *side = a > 0.0 ? "left" : a < 0.0 ? "right" : "neither side";
    fprintf(f, "torque-steer pull            %.4f deg road-wheel angle to the %s with the "
               "steering wheel held straight", fabs(a), side);
    if (isfinite(b->torque_steer_pull_torque_nm))
        fprintf(f, "; holding torque %.3f N*m\n", b->torque_steer_pull_torque_nm);
    else
        fputs("; holding torque not known (needs steering.ratio and a trail)\n", f);
}

static void write_text(FILE *f, const void *ctx)
{
    const budget_out *x = ctx;
    const kcs_budget *b = x->b;
    const kcs_vehicle *v = kcs_design_vehicle(x->d);
    text_begin_design(f, "Understeer budget", x->d);
    fprintf(f, "Reference lateral acceleration: %.3f g (tangent gradients)%s\n",
            b->reference_ay_mps2 / MPS2_PER_G,
            v->steering.valve_family_n ? "; speed-sensitive assist at the --speed given" : "");
    if (b->longitudinal_accel_mps2 != 0.0)
        fprintf(f, "Longitudinal acceleration: %.3f g (%s; traction rows at the end)\n",
                b->longitudinal_accel_mps2 / MPS2_PER_G,
                b->longitudinal_accel_mps2 > 0.0 ? kcs_drive_layout_name(v->drive.layout) : "braking");
    fprintf(f, "Convention: K > 0 understeer; steer out of the turn is positive on both axles\n"
               "(a positive rear entry is an oversteer effect, a negative one adds understeer).\n\n");
    fprintf(f, "%-24s %12s %12s %14s\n", "contribution", "front deg/g", "rear deg/g", "K share deg/g");
    for (int r = 0; r < KCS_ROW_COUNT; r++) {
        if (r == KCS_ROW_STEERING_COMPLIANCE && b->steering_compliance_skipped) {
            fprintf(f, "%-24s %12s %12s %14s\n", kcs_budget_row_name((kcs_budget_row)r),
                    "(in K&C)", "-", "-");
            continue;
        }
        double fr = DEG_PER_G(b->front[r]), rr = DEG_PER_G(b->rear[r]);
        fprintf(f, "%-24s %12.4f %12.4f %14.4f\n", kcs_budget_row_name((kcs_budget_row)r), fr, rr,
                fr - rr);
    }
    if (b->longitudinal_accel_mps2 != 0.0)
        cli_traction_rows_text(f, v, b);
    fprintf(f, "%-24s %12.4f %12.4f %14.4f\n\n", "total (Df, Dr, K)", DEG_PER_G(b->df_rad_per_mps2),
            DEG_PER_G(b->dr_rad_per_mps2), DEG_PER_G(b->k_rad_per_mps2));
    double L = kcs_vehicle_wheelbase(v);
    fprintf(f, "understeer gradient K        %.4f deg/g = %.6e rad/(m/s^2)\n",
            DEG_PER_G(b->k_rad_per_mps2), b->k_rad_per_mps2);
    fprintf(f, "stability margin b Cr - a Cf %.3f kN*m/rad\n", b->stability_margin_nm_per_rad / 1e3);
    fprintf(f, "static margin                %.4f (neutral steer point %.3f m behind the front "
               "axle, %.3f m behind the CG)\n",
            b->static_margin, b->neutral_steer_point_m, b->neutral_steer_point_m - v->a_m);
    fprintf(f, "effective cornering stiffness front %.2f kN/rad, rear %.2f kN/rad\n",
            b->front_axle.effective_stiffness_n_per_rad / 1e3,
            b->rear_axle.effective_stiffness_n_per_rad / 1e3);
    if (isfinite(b->characteristic_speed_mps))
        fprintf(f, "characteristic speed         %.2f m/s (%.1f km/h)\n", b->characteristic_speed_mps,
                b->characteristic_speed_mps * 3.6);
    else if (isfinite(b->critical_speed_mps))
        fprintf(f, "critical speed               %.2f m/s (%.1f km/h): oversteer, unstable above\n",
                b->critical_speed_mps, b->critical_speed_mps * 3.6);
    else
        fprintf(f, "neutral steer: no characteristic or critical speed\n");
    (void)L;
    fprintf(f, "roll gradient                %.3f deg/g\n", DEG_PER_G(b->roll_gradient_rad_per_mps2));
    if (b->torque_steer_given)
        write_pull_text(f, b);
    fprintf(f, "reconciliation               K = %.6f deg/g from a numerical steady-state solve\n"
               "                             (constant radius %.0f m); residual %.2e relative to "
               "max(Df, Dr)\n",
            DEG_PER_G(x->rc->k_numeric_rad_per_mps2), x->rc->radius_m, x->rc->residual);
    cli_kc_sources_text(f, x->d);
}

static void write_json(FILE *f, const void *ctx)
{
    const budget_out *x = ctx;
    const kcs_budget *b = x->b;
    const kcs_vehicle *v = kcs_design_vehicle(x->d);
    json j;
    json_begin_design(&j, f, x->d);
    json_kv_num(&j, "reference_ay_g", b->reference_ay_mps2 / MPS2_PER_G);
    json_kv_num(&j, "K_deg_per_g", DEG_PER_G(b->k_rad_per_mps2));
    json_kv_num(&j, "K_rad_per_mps2", b->k_rad_per_mps2);
    json_kv_num(&j, "Df_deg_per_g", DEG_PER_G(b->df_rad_per_mps2));
    json_kv_num(&j, "Dr_deg_per_g", DEG_PER_G(b->dr_rad_per_mps2));
    const char *steer = b->k_rad_per_mps2 > 0.0   ? "understeer (K > 0)"
                        : b->k_rad_per_mps2 < 0.0 ? "oversteer (K < 0)"
                                                  : "neutral steer (K = 0)";
    val_json(&j, "characteristic_speed_mps",
             isfinite(b->characteristic_speed_mps) ? cli_val(b->characteristic_speed_mps)
                                                   : cli_none("none", steer));
    val_json(&j, "critical_speed_mps", isfinite(b->critical_speed_mps)
                                           ? cli_val(b->critical_speed_mps)
                                           : cli_none("none", steer));
    json_kv_num(&j, "static_margin", b->static_margin);
    json_kv_num(&j, "stability_margin_Nm_per_rad", b->stability_margin_nm_per_rad);
    json_kv_num(&j, "neutral_steer_point_behind_front_axle_m", b->neutral_steer_point_m);
    json_kv_num(&j, "neutral_steer_point_behind_cg_m", b->neutral_steer_point_m - v->a_m);
    json_kv_num(&j, "front_effective_cornering_stiffness_N_per_rad",
                b->front_axle.effective_stiffness_n_per_rad);
    json_kv_num(&j, "rear_effective_cornering_stiffness_N_per_rad",
                b->rear_axle.effective_stiffness_n_per_rad);
    json_kv_num(&j, "roll_gradient_deg_per_g", DEG_PER_G(b->roll_gradient_rad_per_mps2));
    json_kv_num(&j, "steering_stiffness_Nm_per_rad", b->steering_stiffness_nm_per_rad);
    json_kv_bool(&j, "steering_compliance_in_kc", b->steering_compliance_skipped);
    json_kv_num(&j, "speed_mps", b->speed_mps);
    json_kv_begin_array(&j, "terms");
    for (int r = 0; r < KCS_ROW_COUNT; r++) {
        json_begin_object(&j);
        json_kv_str(&j, "name", kcs_budget_row_name((kcs_budget_row)r));
        json_kv_num(&j, "front_deg_per_g", DEG_PER_G(b->front[r]));
        json_kv_num(&j, "rear_deg_per_g", DEG_PER_G(b->rear[r]));
        json_end_object(&j);
    }
    json_end_array(&j);
    if (b->longitudinal_accel_mps2 != 0.0)
        cli_traction_rows_json(&j, kcs_design_vehicle(x->d), b);
    if (b->torque_steer_given) {
        json_kv_begin_object(&j, "torque_steer");
        json_kv_num(&j, "front_deg_per_g", DEG_PER_G(b->traction_front[KCS_TROW_TORQUE_STEER]));
        json_kv_num(&j, "pull_road_wheel_angle_deg", b->torque_steer_pull_rad * RAD2DEG);
        val_json(&j, "pull_steering_wheel_torque_Nm",
                 isfinite(b->torque_steer_pull_torque_nm)
                     ? cli_val(b->torque_steer_pull_torque_nm)
                     : cli_none("not known", "needs steering.ratio and a trail"));
        json_end_object(&j);
    }
    json_kv_begin_object(&j, "reconciliation");
    json_kv_num(&j, "radius_m", x->rc->radius_m);
    json_kv_num(&j, "K_numeric_deg_per_g", DEG_PER_G(x->rc->k_numeric_rad_per_mps2));
    json_kv_num(&j, "Df_numeric_deg_per_g", DEG_PER_G(x->rc->df_numeric_rad_per_mps2));
    json_kv_num(&j, "Dr_numeric_deg_per_g", DEG_PER_G(x->rc->dr_numeric_rad_per_mps2));
    json_kv_num(&j, "residual", x->rc->residual);
    json_end_object(&j);
    cli_kc_sources_json(&j, x->d);
    json_close(&j, "}");
}

static void write_csv(FILE *f, const void *ctx)
{
    const budget_out *x = ctx;
    const kcs_vehicle *v = kcs_design_vehicle(x->d);
    const kcs_budget *b = x->b;
    fputs("quantity,front,rear,unit\n", f);
    for (int r = 0; r < KCS_ROW_COUNT; r++) {
        fprintf(f, "%s,", kcs_budget_row_name((kcs_budget_row)r));
        csv_num(f, DEG_PER_G(b->front[r]));
        fputc(',', f);
        csv_num(f, DEG_PER_G(b->rear[r]));
        fputs(",deg/g\n", f);
    }
    for (int r = 0; r < kcs_traction_row_count(v, b->longitudinal_accel_mps2); r++) {
        fprintf(f, "%s,", kcs_traction_row_name((kcs_traction_row)r));
        csv_num(f, DEG_PER_G(b->traction_front[r]));
        fputc(',', f);
        csv_num(f, DEG_PER_G(b->traction_rear[r]));
        fputs(",deg/g\n", f);
    }
    fputs("total,", f);
    csv_num(f, DEG_PER_G(b->df_rad_per_mps2));
    fputc(',', f);
    csv_num(f, DEG_PER_G(b->dr_rad_per_mps2));
    fputs(",deg/g\n", f);
    struct { const char *name; double v; const char *unit; } s[] = {
        {"reference_ay", b->reference_ay_mps2 / MPS2_PER_G, "g"},
        {"K", DEG_PER_G(b->k_rad_per_mps2), "deg/g"},
        {"stability_margin", b->stability_margin_nm_per_rad, "N*m/rad"},
        {"static_margin", b->static_margin, "1"},
        {"neutral_steer_point_behind_front_axle", b->neutral_steer_point_m, "m"},
        {"characteristic_speed", b->characteristic_speed_mps, "m/s"},
        {"critical_speed", b->critical_speed_mps, "m/s"},
        {"roll_gradient", DEG_PER_G(b->roll_gradient_rad_per_mps2), "deg/g"},
        {"K_numeric", DEG_PER_G(x->rc->k_numeric_rad_per_mps2), "deg/g"},
        {"reconciliation_residual", x->rc->residual, "1"},
    };
    for (size_t i = 0; i < sizeof s / sizeof s[0]; i++) {
        fprintf(f, "%s,", s[i].name);
        csv_num(f, s[i].v);
        fprintf(f, ",,%s\n", s[i].unit);
    }
    fprintf(f, "effective_cornering_stiffness,");
    csv_num(f, b->front_axle.effective_stiffness_n_per_rad);
    fputc(',', f);
    csv_num(f, b->rear_axle.effective_stiffness_n_per_rad);
    fputs(",N/rad\n", f);
}

int cmd_budget(int argc, char **argv)
{
    common_opts c = {FMT_TEXT, NULL, NULL};
    double ay = 0.0, ax = 0.0, speed = KCS_REFERENCE_SPEED_MPS;
    const cli_opt opts[] = {
        /* 0 allowed here: the assist's speed, parking */
        {.name = "speed", .kind = CLI_QUANTITY, .dest = &speed, .unit = "m/s", .max = CLI_SPEED_MAX_MPS,
         .per_unit = 1.0, .range_unit = "m/s", .why = CLI_ASSIST_SPEED_WHY},
        CLI_OPT_AY(&ay),
        CLI_OPT_AX(&ax),
        {0},
    };
    kcs_design *d;
    int status = cli_parse_load(&d, "budget", argc, argv, opts, help, &c);
    if (status >= 0)
        return status;
    const kcs_vehicle *v = kcs_design_vehicle(d);
    kcs_budget b;
    kcs_reconcile rc;
    kcs_error e;
    status = kcs_reconcile_budget_ax(&b, v, ay, ax, speed, &e);
    if (status == KCS_OK)
        status = kcs_reconcile_budget(
            &rc, v, &b, ax != 0.0 ? KCS_RECONCILE_TRACTION_RADIUS_M : RECONCILE_RADIUS_M, &e);
    const budget_out x = {d, &b, &rc};
    status = status != KCS_OK ? cli_analysis_failed(d, &e)
                              : out_write(c.output, out_writer_for(c.format, write_json, write_csv, write_text), &x);
    kcs_design_free(d);
    return status;
}
