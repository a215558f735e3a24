/* SPDX-License-Identifier: MIT */
/* kcsteer sweep: nonlinear steady-state cornering from 0 g to the limit (ISO 4138 tests). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "values.h"

static const char help[] =
    "usage: kcsteer sweep FILE [--test constant-radius|constant-speed|constant-steer]\n"
    "                          [--radius R] [--speed V] [--swa A] [--ay-max G] [--step G]\n"
    "                          [--ax G] [--format text|json|csv] [-o FILE]\n"
    "\n"
    "Nonlinear quasi-static cornering: the steady turn at each lateral acceleration from\n"
    "0 g in steps of --step, per wheel: load transfer, roll, K&C steer and camber (gradients\n"
    "or tabulated curves), load-sensitive tyres with camber thrust, and the slip angles that\n"
    "balance the axle forces. With a tyre magic_formula in the design the tyres saturate:\n"
    "the sweep then ends at the limit lateral acceleration and names the axle that\n"
    "saturates first (front: plough, limit understeer; rear: spin, limit oversteer). With\n"
    "the linear tyre (the default) it ends at --ay-max, or where an inner wheel unloads.\n"
    "\n"
    "Tests (ISO 4138 steady-state circular driving):\n"
    "  constant-radius  on radius R (default 100 m), the speed rises: U = sqrt(ay R)\n"
    "  constant-speed   at speed V (default 100 km/h), the radius falls: R = V^2/ay\n"
    "  constant-steer   steering-wheel angle held at A (default N L/R, the angle that\n"
    "                   holds R at walking pace); the speed that gives each ay is solved\n"
    "\n"
    "Per point: speed, radius, road-wheel steer delta (= steering-wheel angle / ratio,\n"
    "the angle K is the slope of), steering-wheel angle, sideslip, roll, wheel loads and\n"
    "forces, tyre slips, the understeer gradient as a tangent (d(delta - L/R)/d(ay) along\n"
    "the test) and as a secant ((delta - L/R)/ay), the handling-diagram abscissa L/R - delta\n"
    "(plot ay/g against it: slope -1/K), torsion-bar torque, and every budget row of Df and\n"
    "Dr at that ay (tangent gradients; with the saturating tyre its local stiffness), with\n"
    "the residual against central differences of the solve. docs/sweep.md defines them.\n"
    "\n"
    "Sign convention: K > 0 understeer; steer out of the turn positive on both axles;\n"
    "wheels are outer/inner to the turn. Angles in deg, K and rows in deg/g.\n"
    "\n"
    "Options:\n"
    "  --test T      constant-radius (default), constant-speed or constant-steer\n"
    "  --radius R    test radius, m by default (100)\n"
    "  --speed V     test speed with its unit (100km/h)\n"
    "  --swa A       constant-steer steering-wheel angle, deg by default\n"
    "  --ay-max G    last lateral acceleration, g by default (0.8 g with linear tyres,\n"
    "                1.5 g with the saturating tyre, where the limit ends the sweep)\n"
    "  --step G      lateral-acceleration step, g by default (0.01)\n"
    "  --ax G        constant longitudinal acceleration, g (negative: braking): the\n"
    "                sweep under power or braking with the traction rows (docs/traction.md)\n"
    "  --format F    text (default), json or csv (one row per point)\n"
    "  -o FILE       write to FILE (atomically) instead of standard output\n"
    "\n"
    "Example: kcsteer sweep designs/sedan.yaml --test constant-speed --speed 80km/h\n";

#define DEG(x) ((x) * RAD2DEG)

/* A numeric column of the point: name with unit suffix, offset, scale to that unit. */
typedef struct column {
    const char *name;
    size_t off;
    double scale;
} column;

#define COL(n, m, s) {n, offsetof(kcs_sweep_point, m), s}
#define DPG (KCS_DEG_PER_RAD * KCS_G_MPS2)

static const column columns[] = {
    COL("ay_g", ay_mps2, 1.0 / KCS_G_MPS2),
    COL("ay_mps2", ay_mps2, 1.0),
    COL("speed_mps", speed_mps, 1.0),
    COL("speed_kmh", speed_mps, 3.6),
    COL("radius_m", radius_m, 1.0),
    COL("curvature_per_m", curvature_per_m, 1.0),
    COL("steer_deg", steer_rad, KCS_DEG_PER_RAD),
    COL("ackermann_steer_deg", ackermann_steer_rad, KCS_DEG_PER_RAD),
    COL("handling_L_over_R_minus_steer_deg", handling_rad, KCS_DEG_PER_RAD),
    COL("rack_steer_deg", rack_steer_rad, KCS_DEG_PER_RAD),
    COL("steering_wheel_angle_deg", steering_wheel_angle_rad, KCS_DEG_PER_RAD),
    COL("sideslip_deg", sideslip_rad, KCS_DEG_PER_RAD),
    COL("roll_deg", roll_rad, KCS_DEG_PER_RAD),
    COL("front_outer_load_N", wheel_load_n[0], 1.0),
    COL("front_inner_load_N", wheel_load_n[1], 1.0),
    COL("rear_outer_load_N", wheel_load_n[2], 1.0),
    COL("rear_inner_load_N", wheel_load_n[3], 1.0),
    COL("front_outer_force_N", wheel_force_n[0], 1.0),
    COL("front_inner_force_N", wheel_force_n[1], 1.0),
    COL("rear_outer_force_N", wheel_force_n[2], 1.0),
    COL("rear_inner_force_N", wheel_force_n[3], 1.0),
    COL("front_force_N", axle_force_n[0], 1.0),
    COL("rear_force_N", axle_force_n[1], 1.0),
    COL("front_peak_force_N", peak_force_n[0], 1.0),
    COL("rear_peak_force_N", peak_force_n[1], 1.0),
    COL("front_slip_deg", slip_rad[0], KCS_DEG_PER_RAD),
    COL("rear_slip_deg", slip_rad[1], KCS_DEG_PER_RAD),
    COL("front_kc_steer_deg", kc_steer_rad[0], KCS_DEG_PER_RAD),
    COL("rear_kc_steer_deg", kc_steer_rad[1], KCS_DEG_PER_RAD),
    COL("front_camber_deg", camber_rad[0], KCS_DEG_PER_RAD),
    COL("rear_camber_deg", camber_rad[1], KCS_DEG_PER_RAD),
    COL("front_effective_slip_deg", effective_slip_rad[0], KCS_DEG_PER_RAD),
    COL("rear_effective_slip_deg", effective_slip_rad[1], KCS_DEG_PER_RAD),
    COL("front_tangent_stiffness_N_per_rad", tangent_stiffness_n_per_rad[0], 1.0),
    COL("rear_tangent_stiffness_N_per_rad", tangent_stiffness_n_per_rad[1], 1.0),
    COL("K_tangent_deg_per_g", k_tangent_rad_per_mps2, DPG),
    COL("K_secant_deg_per_g", k_secant_rad_per_mps2, DPG),
    COL("speed_gradient_deg_per_g", speed_gradient_rad_per_mps2, DPG),
    COL("K_deg_per_g", k_rad_per_mps2, DPG),
    COL("Df_deg_per_g", df_rad_per_mps2, DPG),
    COL("Dr_deg_per_g", dr_rad_per_mps2, DPG),
    COL("front_saturation_deg_per_g", saturation_rad_per_mps2[0], DPG),
    COL("rear_saturation_deg_per_g", saturation_rad_per_mps2[1], DPG),
    COL("K_numeric_deg_per_g", k_numeric_rad_per_mps2, DPG),
    COL("Df_numeric_deg_per_g", df_numeric_rad_per_mps2, DPG),
    COL("Dr_numeric_deg_per_g", dr_numeric_rad_per_mps2, DPG),
    COL("residual", residual, 1.0),
    COL("torsion_bar_torque_Nm", torsion_bar_torque_nm, 1.0),
    COL("steering_wheel_torque_Nm", steering_wheel_torque_nm, 1.0),
    COL("assist_pressure_MPa", assist_pressure_pa, 1e-6),
};
#define NCOLS (sizeof columns / sizeof columns[0])

static double col_value(const kcs_sweep_point *p, const column *c)
{
    double x;
    memcpy(&x, (const char *)p + c->off, sizeof x);
    return x * c->scale;
}

static const char *axle_name(int axle)
{
    return axle == 0 ? "front" : axle == 1 ? "rear" : NULL;
}

static const char *behaviour(const kcs_sweep_summary *s)
{
    if (s->stop != KCS_SWEEP_STOP_SATURATION)
        return NULL;
    return s->limiting_axle == 0 ? "plough (limit understeer)" : "spin (limit oversteer)";
}

static const char *tyre_model(const kcs_vehicle *v)
{
    int f = v->front.magic_formula.enabled, r = v->rear.magic_formula.enabled;
    return f && r ? "magic_formula" : f ? "magic_formula front, linear rear"
                                   : r ? "linear front, magic_formula rear" : "linear";
}

/* A number in a fixed-width column, '-' when it does not exist. */
/* Why (delta - L/R)/ay has no value at a 0 g point under a longitudinal force. */
#define NO_SECANT "at 0 g delta differs from L/R (the front force balances Fx_f delta), so (delta - L/R)/ay has no value"

static void num(FILE *f, int width, int prec, double x)
{
    if (isfinite(x) || isinf(x))
        fprintf(f, " %*.*f", width, prec, x);
    else
        fprintf(f, " %*s", width, "-");
}

/* What the output shows. */
typedef struct sweep_out {
    const kcs_design *d;
    const kcs_sweep_point *pts;
    const kcs_sweep_summary *s;
} sweep_out;

/* The traction rows per point (a sweep at ax != 0). */
static void write_traction_text(FILE *f, const kcs_vehicle *v, const kcs_sweep_point *pts,
                                const kcs_sweep_summary *s)
{
    if (kcs_sweep_saturating(v))
        fprintf(f, "\nWith the saturating tyre the tangent stiffness of the solve carries the load\n"
                   "shift and the combined slip (tyre and load_transfer rows): lg_tr and cb_sl\n"
                   "are 0, the other rows are taken at that tangent stiffness.\n");
    /* torque_steer is a front row: its column follows the front ones where it applies */
    const int ts = s->n_points && kcs_traction_row_count(v, pts[0].ax_mps2) > KCS_TROW_TORQUE_STEER;
    fprintf(f, "\nTraction rows (deg/g): longitudinal_transfer, combined_slip, tractive_aligning,\n"
               "tractive_lateral%s; front then rear\n", ts ? ", torque_steer (front only)" : "");
    fprintf(f, "%6s %8s %8s %8s %8s", "ay g", "f lg_tr", "f cb_sl", "f tr_al", "f tr_lt");
    if (ts)
        fprintf(f, " %8s", "f tq_st");
    fprintf(f, " %8s %8s %8s %8s\n", "r lg_tr", "r cb_sl", "r tr_al", "r tr_lt");
    for (size_t i = 0; i < s->n_points; i++) {
        const kcs_sweep_point *p = &pts[i];
        fprintf(f, "%6.3f", p->ay_mps2 / MPS2_PER_G);
        for (int a = 0; a < 2; a++)
            for (int r = 0; r < KCS_TROW_TORQUE_STEER + (ts && !a); r++)
                fprintf(f, " %8.4f", DEG_PER_G((a ? p->traction_rear : p->traction_front)[r]));
        fputc('\n', f);
    }
}

static void write_text(FILE *f, const void *ctx)
{
    const sweep_out *x = ctx;
    const kcs_sweep_summary *s = x->s;
    const kcs_vehicle *v = kcs_design_vehicle(x->d);
    text_begin_design(f, "Steady-state sweep", x->d);
    fprintf(f, "Test: %s", kcs_sweep_test_name(s->test));
    if (s->test == KCS_TEST_CONSTANT_RADIUS)
        fprintf(f, ", radius %.1f m", s->radius_m);
    else if (s->test == KCS_TEST_CONSTANT_SPEED)
        fprintf(f, ", speed %.2f m/s (%.1f km/h)", s->speed_mps, s->speed_mps * 3.6);
    else
        fprintf(f, ", steering-wheel angle %.2f deg", DEG(s->steering_wheel_angle_rad));
    fprintf(f, "; ay 0 to %.3f g in %.4f g steps; tyres: %s\n", s->ay_max_mps2 / MPS2_PER_G,
            s->ay_step_mps2 / MPS2_PER_G, tyre_model(v));
    const double ax = s->n_points ? x->pts[0].ax_mps2 : 0.0;
    if (ax != 0.0)
        fprintf(f, "Longitudinal acceleration %+.3f g (%s), drive %s; Df and Dr include the\n"
                   "traction rows (docs/traction.md), K and the residual at constant radius.\n",
                ax / MPS2_PER_G, ax > 0.0 ? "under power" : "braking",
                kcs_drive_layout_name(v->drive.layout));
    fprintf(f, "Convention: K > 0 understeer; steer out of the turn positive on both axles; wheels\n"
               "outer/inner to the turn; delta = steering-wheel angle / ratio; K tangent =\n"
               "d(delta - L/R)/d(ay) along the test, secant = (delta - L/R)/ay.\n\n");
    fprintf(f, "%6s %7s %8s %8s %8s %7s %6s %7s %7s %8s %7s %7s %9s\n", "ay", "speed", "radius",
            "delta", "SWA", "beta", "roll", "alpha_f", "alpha_r", "L/R-dlt", "Ktan", "Ksec", "T_tbar");
    fprintf(f, "%6s %7s %8s %8s %8s %7s %6s %7s %7s %8s %7s %7s %9s\n", "g", "km/h", "m", "deg",
            "deg", "deg", "deg", "deg", "deg", "deg", "deg/g", "deg/g", "N*m");
    int unstable = 0, no_secant = 0;
    for (size_t i = 0; i < s->n_points; i++) {
        const kcs_sweep_point *p = &x->pts[i];
        fprintf(f, "%6.3f", p->ay_mps2 / MPS2_PER_G);
        num(f, 7, 2, p->speed_mps * 3.6);
        num(f, 8, 1, p->radius_m);
        num(f, 8, 4, DEG(p->steer_rad));
        num(f, 8, 3, DEG(p->steering_wheel_angle_rad));
        num(f, 7, 3, DEG(p->sideslip_rad));
        num(f, 6, 3, DEG(p->roll_rad));
        num(f, 7, 3, DEG(p->slip_rad[0]));
        num(f, 7, 3, DEG(p->slip_rad[1]));
        num(f, 8, 4, DEG(p->handling_rad));
        num(f, 7, 3, DEG_PER_G(p->k_tangent_rad_per_mps2));
        if (isnan(p->k_secant_rad_per_mps2)) {
            fprintf(f, " %7s", "none");
            no_secant = 1;
        } else
            num(f, 7, 3, DEG_PER_G(p->k_secant_rad_per_mps2));
        num(f, 9, 3, p->torsion_bar_torque_nm);
        if (p->speed_gradient_rad_per_mps2 < 0.0) {
            fputs(" !", f);
            unstable = 1;
        }
        fputc('\n', f);
    }
    if (no_secant)
        fprintf(f, "Ksec none: %s\n", NO_SECANT);
    if (unstable)
        fprintf(f, "! beyond the critical speed: d(delta)/d(ay) at constant speed (L/U^2 + K) < 0,\n"
                   "  the steady state exists but is unstable\n");
    fprintf(f, "\nWheel loads Fz and lateral forces Fy (N; FO front outer ... RI rear inner), axle "
               "use = force / peak\n");
    fprintf(f, "%6s %7s %7s %7s %7s %7s %7s %7s %7s %6s %6s\n", "ay g", "Fz FO", "Fz FI", "Fz RO",
            "Fz RI", "Fy FO", "Fy FI", "Fy RO", "Fy RI", "use f", "use r");
    for (size_t i = 0; i < s->n_points; i++) {
        const kcs_sweep_point *p = &x->pts[i];
        fprintf(f, "%6.3f", p->ay_mps2 / MPS2_PER_G);
        for (int w = 0; w < 4; w++)
            fprintf(f, " %7.0f", p->wheel_load_n[w]);
        for (int w = 0; w < 4; w++)
            fprintf(f, " %7.0f", p->wheel_force_n[w]);
        for (int a = 0; a < 2; a++) {
            if (isfinite(p->peak_force_n[a]))
                fprintf(f, " %6.3f", p->axle_force_n[a] / p->peak_force_n[a]);
            else
                fprintf(f, " %6s", "-");
        }
        fputc('\n', f);
    }
    fprintf(f, "\nUndersteer budget vs ay (tangent, deg/g), reconciled with the solve\n");
    fprintf(f, "%6s %8s %8s %8s %8s %8s %8s %9s\n", "ay g", "Df", "Dr", "K", "Df num", "Dr num",
            "K num", "residual");
    for (size_t i = 0; i < s->n_points; i++) {
        const kcs_sweep_point *p = &x->pts[i];
        fprintf(f, "%6.3f %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f %9.2e\n", p->ay_mps2 / MPS2_PER_G,
                DEG_PER_G(p->df_rad_per_mps2), DEG_PER_G(p->dr_rad_per_mps2),
                DEG_PER_G(p->k_rad_per_mps2), DEG_PER_G(p->df_numeric_rad_per_mps2),
                DEG_PER_G(p->dr_numeric_rad_per_mps2), DEG_PER_G(p->k_numeric_rad_per_mps2),
                p->residual);
    }
    static const char *abbrev[KCS_ROW_COUNT] = {"tyre", "ld_tr", "rl_st", "rl_cb", "lf_st",
                                                "lf_cb", "at_sh", "at_st", "at_cb", "str_c"};
    for (int a = 0; a < 2; a++) {
        fprintf(f, "\n%s rows (deg/g): tyre, load_transfer%s, roll_steer, roll_camber,\n"
                   "lateral_force_steer/camber, aligning_torque_shift/steer/camber, "
                   "steering_compliance\n",
                a ? "Rear" : "Front",
                kcs_sweep_saturating(v) ? " (with tyre saturation)" : "");
        fprintf(f, "%6s", "ay g");
        for (int r = 0; r < KCS_ROW_COUNT; r++)
            fprintf(f, " %7s", abbrev[r]);
        fputc('\n', f);
        for (size_t i = 0; i < s->n_points; i++) {
            const kcs_sweep_point *p = &x->pts[i];
            const double *row = a ? p->rear : p->front;
            fprintf(f, "%6.3f", p->ay_mps2 / MPS2_PER_G);
            for (int r = 0; r < KCS_ROW_COUNT; r++)
                fprintf(f, " %7.4f", DEG_PER_G(row[r]));
            fputc('\n', f);
        }
    }
    if (ax != 0.0)
        write_traction_text(f, v, x->pts, s);
    fprintf(f, "\nStopped (%s): %s\n", kcs_sweep_stop_name(s->stop), s->message);
    if (isfinite(s->limit_ay_mps2))
        fprintf(f, "limit lateral acceleration   %.4f g%s%s%s\n", s->limit_ay_mps2 / MPS2_PER_G,
                axle_name(s->limiting_axle) ? ", " : "",
                axle_name(s->limiting_axle) ? axle_name(s->limiting_axle) : "",
                axle_name(s->limiting_axle) ? " axle" : "");
    if (behaviour(s))
        fprintf(f, "limit behaviour              %s\n", behaviour(s));
    fprintf(f, "points                       %zu\n", s->n_points);
    fprintf(f, "largest reconciliation residual %.2e (relative to max(Df, Dr))\n", s->max_residual);
}

static void write_json(FILE *f, const void *ctx)
{
    const sweep_out *x = ctx;
    const kcs_sweep_summary *s = x->s;
    const kcs_vehicle *v = kcs_design_vehicle(x->d);
    json j;
    json_begin_design(&j, f, x->d);
    json_kv_str(&j, "test", kcs_sweep_test_name(s->test));
    json_kv_str(&j, "tyre_model", tyre_model(v));
    json_kv_str(&j, "convention",
                "K > 0 understeer; steer out of the turn positive on both axles; wheels outer/inner "
                "to the turn; steer = steering-wheel angle / ratio");
    json_kv_num(&j, "radius_m", s->radius_m);
    json_kv_num(&j, "speed_mps", s->speed_mps);
    json_kv_num(&j, "steering_wheel_angle_deg", DEG(s->steering_wheel_angle_rad));
    json_kv_num(&j, "ay_max_g", s->ay_max_mps2 / MPS2_PER_G);
    json_kv_num(&j, "ay_step_g", s->ay_step_mps2 / MPS2_PER_G);
    const double ax = s->n_points ? x->pts[0].ax_mps2 : 0.0;
    const int nt = kcs_traction_row_count(kcs_design_vehicle(x->d), ax); /* torque_steer: front */
    if (ax != 0.0) {
        json_kv_num(&j, "ax_g", ax / MPS2_PER_G);
        json_kv_str(&j, "drive", kcs_drive_layout_name(kcs_design_vehicle(x->d)->drive.layout));
    }
    json_kv_begin_object(&j, "summary");
    json_kv_str(&j, "stop", kcs_sweep_stop_name(s->stop));
    json_kv_str(&j, "message", s->message);
    json_kv_num(&j, "limit_ay_g", s->limit_ay_mps2 / MPS2_PER_G);
    json_kv_num(&j, "limit_ay_mps2", s->limit_ay_mps2);
    json_key(&j, "limiting_axle");
    if (axle_name(s->limiting_axle))
        json_str(&j, axle_name(s->limiting_axle));
    else
        json_null(&j);
    json_key(&j, "limit_behaviour");
    if (behaviour(s))
        json_str(&j, s->limiting_axle == 0 ? "plough" : "spin");
    else
        json_null(&j);
    json_key(&j, "points");
    json_int(&j, (long)s->n_points);
    json_kv_num(&j, "max_residual", s->max_residual);
    json_end_object(&j);
    json_kv_begin_array(&j, "points");
    for (size_t i = 0; i < s->n_points; i++) {
        const kcs_sweep_point *p = &x->pts[i];
        json_begin_object(&j);
        for (size_t c = 0; c < NCOLS; c++)
            json_kv_num(&j, columns[c].name, col_value(p, &columns[c]));
        if (isnan(p->k_secant_rad_per_mps2))
            json_kv_str(&j, "K_secant_none", NO_SECANT);
        json_kv_begin_object(&j, "budget");
        for (int a = 0; a < 2; a++) {
            json_key(&j, a ? "rear" : "front");
            json_begin_object(&j);
            const double *row = a ? p->rear : p->front;
            for (int r = 0; r < KCS_ROW_COUNT; r++) {
                char key[64];
                snprintf(key, sizeof key, "%s_deg_per_g", kcs_budget_row_name((kcs_budget_row)r));
                json_kv_num(&j, key, DEG_PER_G(row[r]));
            }
            for (int r = 0; r < (a ? KCS_TROW_TORQUE_STEER : nt) && ax != 0.0; r++) {
                char key[64];
                snprintf(key, sizeof key, "%s_deg_per_g", kcs_traction_row_name((kcs_traction_row)r));
                json_kv_num(&j, key, DEG_PER_G((a ? p->traction_rear : p->traction_front)[r]));
            }
            json_end_object(&j);
        }
        json_end_object(&j);
        json_end_object(&j);
    }
    json_close(&j, "]}");
}

static void write_csv(FILE *f, const void *ctx)
{
    const sweep_out *x = ctx;
    const kcs_vehicle *v = kcs_design_vehicle(x->d);
    const kcs_sweep_summary *s = x->s;
    for (size_t c = 0; c < NCOLS; c++)
        fprintf(f, "%s%s", c ? "," : "", columns[c].name);
    for (int a = 0; a < 2; a++)
        for (int r = 0; r < KCS_ROW_COUNT; r++)
            fprintf(f, ",%s_%s_deg_per_g", a ? "rear" : "front", kcs_budget_row_name((kcs_budget_row)r));
    const double ax = s->n_points ? x->pts[0].ax_mps2 : 0.0;
    const int nt = kcs_traction_row_count(v, ax); /* torque_steer: a front column */
    for (int a = 0; ax != 0.0 && a < 2; a++)
        for (int r = 0; r < (a ? KCS_TROW_TORQUE_STEER : nt); r++)
            fprintf(f, ",%s_%s_deg_per_g", a ? "rear" : "front",
                    kcs_traction_row_name((kcs_traction_row)r));
    fputc('\n', f);
    for (size_t i = 0; i < s->n_points; i++) {
        const kcs_sweep_point *p = &x->pts[i];
        for (size_t c = 0; c < NCOLS; c++) {
            if (c)
                fputc(',', f);
            csv_num(f, col_value(p, &columns[c]));
        }
        for (int a = 0; a < 2; a++)
            for (int r = 0; r < KCS_ROW_COUNT; r++) {
                fputc(',', f);
                csv_num(f, DEG_PER_G((a ? p->rear : p->front)[r]));
            }
        for (int a = 0; ax != 0.0 && a < 2; a++)
            for (int r = 0; r < (a ? KCS_TROW_TORQUE_STEER : nt); r++) {
                fputc(',', f);
                csv_num(f, DEG_PER_G((a ? p->traction_rear : p->traction_front)[r]));
            }
        fputc('\n', f);
    }
    /* why it stopped has no column: stderr */
    fprintf(stderr, "kcsteer sweep: %s: %s\n", kcs_sweep_stop_name(s->stop), s->message);
}

int cmd_sweep(int argc, char **argv)
{
    common_opts c = {FMT_TEXT, NULL, NULL};
    kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
    int have_radius = 0, have_speed = 0, have_swa = 0, test = (int)o.test;
    const char *const tests[] = {kcs_sweep_test_name(KCS_TEST_CONSTANT_RADIUS),
                                 kcs_sweep_test_name(KCS_TEST_CONSTANT_SPEED),
                                 kcs_sweep_test_name(KCS_TEST_CONSTANT_STEER), NULL};
    cli_opt opts[] = {
        {.name = "test", .kind = CLI_NAME, .dest = &test, .names = tests,
         .why = "unknown test '%s' (constant-radius, constant-speed or constant-steer)"},
        {.name = "radius", .kind = CLI_QUANTITY, .dest = &o.radius_m, .unit = "m", .positive = 1,
         .given = &have_radius},
        CLI_OPT_SPEED(&o.speed_mps),
        {.name = "swa", .kind = CLI_QUANTITY, .dest = &o.steering_wheel_angle_rad, .unit = "deg",
         .positive = 1, .given = &have_swa},
        {.name = "ay-max", .kind = CLI_QUANTITY, .dest = &o.ay_max_mps2, .unit = "g", .positive = 1},
        {.name = "step", .kind = CLI_QUANTITY, .dest = &o.ay_step_mps2, .unit = "g", .positive = 1},
        CLI_OPT_AX(&o.ax_mps2),
        {0},
    };
    opts[2].positive = 1;
    opts[2].given = &have_speed;
    int parsed = cli_parse_design("sweep", argc, argv, opts, help, &c);
    if (parsed >= 0)
        return parsed;
    o.test = (kcs_sweep_test)test;
    if (have_speed && o.test != KCS_TEST_CONSTANT_SPEED) {
        cli_usage_error("sweep", "--speed is for --test constant-speed (the %s test sets the speed)",
                        kcs_sweep_test_name(o.test));
        return EXIT_USAGE;
    }
    if (have_swa && o.test != KCS_TEST_CONSTANT_STEER) {
        cli_usage_error("sweep", "--swa is for --test constant-steer");
        return EXIT_USAGE;
    }
    if (have_radius && o.test == KCS_TEST_CONSTANT_SPEED) {
        cli_usage_error("sweep", "--radius is not used by the constant-speed test");
        return EXIT_USAGE;
    }
    if (have_radius && have_swa) {
        cli_usage_error("sweep", "give --swa or --radius for the constant-steer test, not both");
        return EXIT_USAGE;
    }
    kcs_design *d = cli_load_design(c.file);
    if (!d)
        return EXIT_INPUT;
    const kcs_vehicle *v = kcs_design_vehicle(d);
    if (o.test == KCS_TEST_CONSTANT_STEER && !(kcs_steering_ratio(&v->steering) > 0.0)) {
        int st = cli_design_error(d, "steering.ratio", "the constant-steer test needs a steering "
                                  "ratio (the steering-wheel angle is held)");
        kcs_design_free(d);
        return st;
    }
    size_t cap = kcs_sweep_capacity(v, &o);
    if (cap == 0 || cap > 100000) {
        cli_usage_error("sweep", "--ay-max / --step gives too many points (at most 100000)");
        kcs_design_free(d);
        return EXIT_USAGE;
    }
    kcs_sweep_point *pts = malloc(cap * sizeof *pts);
    if (!pts)
        return cli_out_of_memory("sweep", d);
    kcs_sweep_summary s;
    kcs_error e;
    int status = kcs_sweep_compute(pts, cap, &s, v, &o, &e);
    if (status == KCS_EINVAL && !e.key[0][0]) {
        cli_usage_error("sweep", "%s", e.message);
        status = EXIT_USAGE;
    } else if (status != KCS_OK) {
        status = status == KCS_EINTR ? cli_interrupted() : cli_analysis_failed(d, &e);
    } else {
        const sweep_out x = {d, pts, &s};
        status = out_write(c.output, out_writer_for(c.format, write_json, write_csv, write_text), &x);
    }
    free(pts);
    kcs_design_free(d);
    return status;
}
