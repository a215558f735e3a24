/* SPDX-License-Identifier: MIT */
/* kcsteer steering: the power-steering curves, torque gradients and parking effort. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "values.h"

static const char help[] =
    "usage: kcsteer steering FILE [--speed V] [--ay-max G] [--step G] [--parking-torque M]\n"
    "                             [--table vs-ay|valve|parking] [--ax G]\n"
    "                             [--format text|json|csv]\n"
    "                             [-o FILE]\n"
    "\n"
    "The steering system of a design (docs/steering.md, docs/physics.md 7):\n"
    "  valve curves   assist pressure vs torsion-bar torque and vs valve angle (T/K_tb);\n"
    "                 assist force A_p P, manual force T/r_p and their sum vs torque\n"
    "  vs ay          front force F_f ay -> kingpin moment Fyf (pneumatic + caster trail)\n"
    "                 -> rack force M/d_arm -> torsion-bar torque T from the balance\n"
    "                 T/r_p + A_p P(T) = F_rack; steering-wheel torque with rack and\n"
    "                 column friction while winding on; wind-up; steering-system\n"
    "                 understeer (the budget's steering_compliance row at that ay)\n"
    "  parking        standstill steering-wheel torque from the tyre scrub torque\n"
    "                 (front.tyre.parking_torque) over 0 to lock, with the assist of\n"
    "                 the lowest speed: a 2-5 N*m plateau with power steering, rising\n"
    "                 with angle for manual steering\n"
    "Positive values are a left turn; the steering-wheel torque is what the driver holds.\n"
    "The torque gradient (N*m/g) is the frictionless slope dT/d(ay); near centre the valve\n"
    "curve is flat, so it falls as the assist builds (0 g > 0.1 g).\n"
    "\n"
    "Options:\n"
    "  --speed V            speed for speed-sensitive assist, with its unit (100km/h)\n"
    "  --ay-max G           end of the ay sweep, g by default (default 1)\n"
    "  --step G             ay step, g by default (default 0.05; 0.01 for fine curves)\n"
    "  --parking-torque M   scrub torque per front tyre at static load, N*m by default;\n"
    "                       replaces front.tyre.parking_torque for this run\n"
    "  --table T            the CSV table: vs-ay (default), valve or parking\n"
    "  --ax G               longitudinal acceleration of the vs-ay curves, g (negative:\n"
    "                       braking): the steering-wheel angle with the budget's K at ax\n"
    "                       (docs/traction.md); the torques stay those of F_f ay\n"
    "  --format F           text (default), json (every curve set) or csv\n"
    "  -o FILE              write to FILE (atomically) instead of standard output\n"
    "\n"
    "Example: kcsteer steering designs/sedan.yaml --speed 100km/h --parking-torque 250\n";

typedef enum table_kind { TABLE_AY, TABLE_VALVE, TABLE_PARKING } table_kind;

#define MPA 1e6

/* One vs-ay column: JSON key (unit-suffixed), text header, and the value in output units. */
typedef struct ay_col {
    const char *key, *head;
    int width, prec;                      ///< text column width and decimals
    double (*get)(const kcs_steering_ay *a);
} ay_col;

static double ay_g(const kcs_steering_ay *a) { return a->ay_mps2 / MPS2_PER_G; }
static double ay_ff(const kcs_steering_ay *a) { return a->point.front_force_n; }
static double ay_mkp(const kcs_steering_ay *a) { return a->point.kingpin_moment_nm; }
static double ay_rack(const kcs_steering_ay *a) { return a->point.rack_force_n; }
static double ay_ttb(const kcs_steering_ay *a) { return a->point.torsion_bar_torque_nm; }
static double ay_valve(const kcs_steering_ay *a) { return a->point.valve_angle_rad * RAD2DEG; }
static double ay_p(const kcs_steering_ay *a) { return a->point.assist_pressure_pa / MPA; }
static double ay_fa(const kcs_steering_ay *a) { return a->point.assist_force_n; }
static double ay_fm(const kcs_steering_ay *a) { return a->point.manual_force_n; }
static double ay_ft(const kcs_steering_ay *a) { return a->point.assist_force_n + a->point.manual_force_n; }
static double ay_tsw(const kcs_steering_ay *a) { return a->steering_wheel_torque_winding_nm; }
static double ay_tswr(const kcs_steering_ay *a) { return a->steering_wheel_torque_returning_nm; }
static double ay_wind(const kcs_steering_ay *a) { return a->point.wind_up_rad * RAD2DEG; }
static double ay_cs(const kcs_steering_ay *a) { return a->point.compliance_steer_rad * RAD2DEG; }
static double ay_rw(const kcs_steering_ay *a) { return a->road_wheel_angle_rad * RAD2DEG; }
static double ay_swa(const kcs_steering_ay *a) { return a->steering_wheel_angle_rad * RAD2DEG; }
static double ay_grad(const kcs_steering_ay *a) { return a->torque_gradient_nm_per_mps2 * MPS2_PER_G; }
static double ay_us(const kcs_steering_ay *a) { return DEG_PER_G(a->understeer_rad_per_mps2); }
static double ay_ust(const kcs_steering_ay *a) { return DEG_PER_G(a->understeer_total_rad_per_mps2); }

/* The text table shows the columns with a non-empty head, in this order. */
static const ay_col ay_cols[] = {
    {"ay_g", "ay g",  6, 3, ay_g},
    {"front_force_N", "Fyf N",  8, 0, ay_ff},
    {"kingpin_moment_Nm", "Mkp N*m",  8, 1, ay_mkp},
    {"rack_force_N", "Frack N",  8, 0, ay_rack},
    {"torsion_bar_torque_Nm", "Ttb N*m",  8, 3, ay_ttb},
    {"valve_angle_deg", "valve deg",  9, 3, ay_valve},
    {"assist_pressure_MPa", "P MPa",  7, 3, ay_p},
    {"assist_force_N", "Fassist N",  9, 0, ay_fa},
    {"manual_force_N", "Fman N",  7, 0, ay_fm},
    {"total_steering_force_N", "", 0, 0, ay_ft},
    {"steering_wheel_torque_winding_Nm", "Tsw+ N*m",  8, 3, ay_tsw},
    {"steering_wheel_torque_returning_Nm", "", 0, 0, ay_tswr},
    {"wind_up_deg", "windup deg",  10, 3, ay_wind},
    {"compliance_steer_deg", "", 0, 0, ay_cs},
    {"road_wheel_angle_deg", "", 0, 0, ay_rw},
    {"steering_wheel_angle_deg", "", 0, 0, ay_swa},
    {"torque_gradient_Nm_per_g", "", 0, 0, ay_grad},
    {"steering_understeer_deg_per_g", "Dsteer deg/g",  12, 4, ay_us},
    {"steering_understeer_total_deg_per_g", "", 0, 0, ay_ust},
};
#define N_AY_COLS (sizeof ay_cols / sizeof ay_cols[0])

typedef struct valve_col {
    const char *key;
    double scale;
    size_t off;
} valve_col;

static const valve_col valve_cols[] = {
    {"torsion_bar_torque_Nm", 1.0, offsetof(kcs_valve_sample, torsion_bar_torque_nm)},
    {"valve_angle_deg", RAD2DEG, offsetof(kcs_valve_sample, valve_angle_rad)},
    {"assist_pressure_MPa", 1.0 / MPA, offsetof(kcs_valve_sample, assist_pressure_pa)},
    {"assist_force_N", 1.0, offsetof(kcs_valve_sample, assist_force_n)},
    {"manual_force_N", 1.0, offsetof(kcs_valve_sample, manual_force_n)},
    {"total_force_N", 1.0, offsetof(kcs_valve_sample, total_force_n)},
};
#define N_VALVE_COLS (sizeof valve_cols / sizeof valve_cols[0])

static const valve_col parking_cols[] = {
    {"road_wheel_angle_deg", RAD2DEG, offsetof(kcs_parking_point, road_wheel_angle_rad)},
    {"steering_wheel_angle_deg", RAD2DEG, offsetof(kcs_parking_point, steering_wheel_angle_rad)},
    {"scrub_moment_Nm", 1.0, offsetof(kcs_parking_point, scrub_moment_nm)},
    {"kingpin_lift_moment_Nm", 1.0, offsetof(kcs_parking_point, kingpin_lift_moment_nm)},
    {"kingpin_moment_Nm", 1.0, offsetof(kcs_parking_point, kingpin_moment_nm)},
    {"effective_arm_m", 1.0, offsetof(kcs_parking_point, effective_arm_m)},
    {"rack_force_N", 1.0, offsetof(kcs_parking_point, rack_force_n)},
    {"rack_friction_force_N", 1.0, offsetof(kcs_parking_point, rack_friction_force_n)},
    {"torsion_bar_torque_Nm", 1.0, offsetof(kcs_parking_point, torsion_bar_torque_nm)},
    {"assist_pressure_MPa", 1.0 / MPA, offsetof(kcs_parking_point, assist_pressure_pa)},
    {"assist_force_N", 1.0, offsetof(kcs_parking_point, assist_force_n)},
    {"manual_force_N", 1.0, offsetof(kcs_parking_point, manual_force_n)},
    {"steering_wheel_torque_Nm", 1.0, offsetof(kcs_parking_point, steering_wheel_torque_nm)},
};
#define N_PARKING_COLS (sizeof parking_cols / sizeof parking_cols[0])

static double field(const void *row, const valve_col *c)
{
    double v;
    memcpy(&v, (const char *)row + c->off, sizeof v);
    return v * c->scale;
}

/* The parking plateau is the mean beyond 3 build-up angles: a lock short of that has none. */
static const char *no_plateau(const kcs_steering *s)
{
    static char why[128];
    snprintf(why, sizeof why, "the lock, %.1f deg, is short of the %.0f deg where the plateau starts",
             kcs_steering_lock(s) * RAD2DEG, 3.0 * KCS_PARKING_BUILDUP_RAD * RAD2DEG);
    return why;
}

static void csv_table(FILE *f, const void *rows, size_t n, size_t stride, const valve_col *cols,
                      size_t ncols)
{
    for (size_t k = 0; k < ncols; k++)
        fprintf(f, "%s%s", k ? "," : "", cols[k].key);
    fputc('\n', f);
    for (size_t i = 0; i < n; i++) {
        const void *row = (const char *)rows + i * stride;
        for (size_t k = 0; k < ncols; k++) {
            if (k)
                fputc(',', f);
            csv_num(f, field(row, &cols[k]));
        }
        fputc('\n', f);
    }
}

static void json_columns(json *j, const void *rows, size_t n, size_t stride, const valve_col *cols,
                         size_t ncols)
{
    json_begin_object(j);
    for (size_t k = 0; k < ncols; k++) {
        json_key(j, cols[k].key);
        json_begin_array(j);
        for (size_t i = 0; i < n; i++)
            json_num(j, field((const char *)rows + i * stride, &cols[k]));
        json_end_array(j);
    }
    json_end_object(j);
}

/* The curve set as the writers read it: the summary and the three curves. */
typedef struct curve_set {
    const kcs_steering_curve_summary *s;
    const kcs_valve_sample *valve;
    size_t valve_n;
    const kcs_steering_ay *ay;
    size_t ay_n;
    const kcs_parking_point *parking;
    size_t parking_n;
} curve_set;

static void write_json(FILE *f, const kcs_design *d, const kcs_vehicle *v, const curve_set *c)
{
    const kcs_steering *s = &v->steering;
    json j;
    json_begin_design(&j, f, d);
    json_kv_num(&j, "speed_mps", c->s->speed_mps);
    json_kv_bool(&j, "assisted", c->s->assisted);
    json_kv_num(&j, "ratio", kcs_steering_ratio(s));
    json_kv_num(&j, "steering_arm_m", kcs_steering_arm(s) > 0.0 ? kcs_steering_arm(s) : (double)NAN);
    json_kv_num(&j, "rack_gain_m_per_rad", s->rack_gain_m_per_rad > 0.0 ? s->rack_gain_m_per_rad : (double)NAN);
    json_kv_num(&j, "column_friction_Nm", s->column_friction_nm);
    json_kv_num(&j, "rack_friction_N", s->rack_friction_n);
    json_kv_num(&j, "torque_gradient_0g_Nm_per_g", c->s->torque_gradient_0g_nm_per_mps2 * MPS2_PER_G);
    json_kv_num(&j, "torque_gradient_01g_Nm_per_g", c->s->torque_gradient_01g_nm_per_mps2 * MPS2_PER_G);
    json_key(&j, "valve");
    if (c->valve_n)
        json_columns(&j, c->valve, c->valve_n, sizeof c->valve[0], valve_cols, N_VALVE_COLS);
    else
        json_null(&j);
    json_kv_begin_object(&j, "vs_ay");
    for (size_t k = 0; k < N_AY_COLS; k++) {
        json_key(&j, ay_cols[k].key);
        json_begin_array(&j);
        for (size_t i = 0; i < c->ay_n; i++)
            json_num(&j, ay_cols[k].get(&c->ay[i]));
        json_end_array(&j);
    }
    json_end_object(&j);
    json_key(&j, "parking");
    if (c->parking_n) {
        json_begin_object(&j);
        json_kv_num(&j, "parking_torque_per_tyre_Nm", v->front.parking_torque_nm);
        json_kv_num(&j, "lock_deg", kcs_steering_lock(s) * RAD2DEG);
        json_kv_num(&j, "buildup_angle_deg", KCS_PARKING_BUILDUP_RAD * RAD2DEG);
        json_kv_num(&j, "peak_steering_wheel_torque_Nm", c->s->parking_peak_torque_nm);
        int plateau = isfinite(c->s->parking_plateau_torque_nm);
        val_json(&j, "plateau_steering_wheel_torque_Nm",
                 plateau ? cli_val(c->s->parking_plateau_torque_nm) : cli_none("none", no_plateau(s)));
        val_json(&j, "plateau_spread_Nm",
                 plateau ? cli_val(c->s->parking_plateau_spread_nm) : cli_none("none", no_plateau(s)));
        json_key(&j, "curve");
        json_columns(&j, c->parking, c->parking_n, sizeof c->parking[0], parking_cols, N_PARKING_COLS);
        json_end_object(&j);
    } else {
        json_null(&j);
    }
    json_close(&j, "}");
}

static void write_text(FILE *f, const kcs_design *d, const kcs_vehicle *v, const curve_set *c)
{
    const kcs_steering *s = &v->steering;
    text_begin_design(f, "Steering system", d);
    fprintf(f, "speed %.1f km/h; ratio %.3f", c->s->speed_mps * 3.6, kcs_steering_ratio(s));
    if (kcs_steering_arm(s) > 0.0)
        fprintf(f, "; steering arm %.1f mm", kcs_steering_arm(s) * 1e3);
    fprintf(f, "; %s\n", c->s->assisted ? "hydraulic assist" : "manual (no assist)");
    fprintf(f, "friction: column %.2f N*m, rack %.0f N (Tsw+ = winding on); left turn positive\n\n",
            s->column_friction_nm, s->rack_friction_n);
    for (size_t k = 0; k < N_AY_COLS; k++)
        if (ay_cols[k].head[0])
            fprintf(f, "%*s ", ay_cols[k].width, ay_cols[k].head);
    fputc('\n', f);
    for (size_t i = 0; i < c->ay_n; i++) {
        for (size_t k = 0; k < N_AY_COLS; k++) {
            if (!ay_cols[k].head[0])
                continue;
            fprintf(f, "%*.*f ", ay_cols[k].width, ay_cols[k].prec, ay_cols[k].get(&c->ay[i]));
        }
        fputc('\n', f);
    }
    fprintf(f, "\ntorque gradient (frictionless dT/d(ay))  at 0 g %.2f N*m/g, at 0.1 g %.2f N*m/g\n",
            c->s->torque_gradient_0g_nm_per_mps2 * MPS2_PER_G, c->s->torque_gradient_01g_nm_per_mps2 * MPS2_PER_G);
    if (c->valve_n) {
        fprintf(f, "\nValve curve (speed %.1f km/h)\n%8s %9s %8s %10s %9s %9s\n", c->s->speed_mps * 3.6,
                "Ttb N*m", "valve deg", "P MPa", "Fassist N", "Fman N", "Ftotal N");
        size_t every = c->valve_n > 13 ? (c->valve_n - 1) / 12 : 1;
        for (size_t i = 0; i < c->valve_n; i += every) {
            const kcs_valve_sample *p = &c->valve[i];
            fprintf(f, "%8.3f %9.3f %8.3f %10.0f %9.0f %9.0f\n", p->torsion_bar_torque_nm,
                    p->valve_angle_rad * RAD2DEG, p->assist_pressure_pa / MPA, p->assist_force_n,
                    p->manual_force_n, p->total_force_n);
        }
    }
    if (c->parking_n) {
        const kcs_parking_point *last = &c->parking[c->parking_n - 1];
        fprintf(f, "\nParking effort (standstill, winding on; scrub torque %.0f N*m per tyre, "
                   "build-up %.0f deg)\n",
                v->front.parking_torque_nm, KCS_PARKING_BUILDUP_RAD * RAD2DEG);
        fprintf(f, "peak steering-wheel torque %.2f N*m; ", c->s->parking_peak_torque_nm);
        if (isfinite(c->s->parking_plateau_torque_nm))
            fprintf(f, "plateau %.2f N*m (spread %.2f N*m beyond %.0f deg)",
                    c->s->parking_plateau_torque_nm, c->s->parking_plateau_spread_nm,
                    3.0 * KCS_PARKING_BUILDUP_RAD * RAD2DEG);
        else
            fprintf(f, "plateau none (%s)", no_plateau(s));
        fprintf(f, "; at lock (%.1f deg road wheel, %.0f deg steering wheel) %.2f N*m\n",
                last->road_wheel_angle_rad * RAD2DEG, last->steering_wheel_angle_rad * RAD2DEG,
                last->steering_wheel_torque_nm);
        fprintf(f, "%8s %9s %10s %9s %9s %9s\n", "rw deg", "swa deg", "Mkp N*m", "Frack N", "Ttb N*m",
                "Tsw N*m");
        for (size_t i = 0; i < c->parking_n; i++) {
            const kcs_parking_point *p = &c->parking[i];
            double deg = p->road_wheel_angle_rad * RAD2DEG;
            if (fabs(deg - 5.0 * round(deg / 5.0)) > 1e-6 && i != 1 && i != c->parking_n - 1)
                continue;
            fprintf(f, "%8.2f %9.1f %10.1f %9.0f %9.3f %9.3f\n", deg, p->steering_wheel_angle_rad * RAD2DEG,
                    p->kingpin_moment_nm, p->rack_force_n, p->torsion_bar_torque_nm,
                    p->steering_wheel_torque_nm);
        }
    } else {
        fprintf(f, "\nParking effort: not computed (give front.tyre.parking_torque or "
                   "--parking-torque)\n");
    }
}

int cmd_steering(int argc, char **argv)
{
    common_opts c = {FMT_TEXT, NULL, NULL};
    /* SI throughout: cli_parse_quantity converts "0.05" (g by default) to m/s^2. */
    double speed = KCS_REFERENCE_SPEED_MPS, ay_max = MPS2_PER_G, step = 0.05 * MPS2_PER_G, parking = (double)NAN;
    int table = TABLE_AY;
    double ax = 0.0;
    const char *const tables[] = {"vs-ay", "valve", "parking", NULL}; /* table_kind's order */
    const cli_opt options[] = {
        {.name = "speed", .kind = CLI_QUANTITY, .dest = &speed, .unit = "m/s", .positive = 1,
         .max = CLI_SPEED_MAX_MPS, .per_unit = 1.0, .range_unit = "m/s",
         .why = CLI_ASSIST_SPEED_WHY},
        {.name = "ay-max", .kind = CLI_QUANTITY, .dest = &ay_max, .unit = "g", .positive = 1},
        {.name = "step", .kind = CLI_QUANTITY, .dest = &step, .unit = "g", .positive = 1},
        {.name = "parking-torque", .kind = CLI_QUANTITY, .dest = &parking, .unit = "N*m",
         .positive = 1},
        {.name = "table", .kind = CLI_NAME, .dest = &table, .names = tables,
         .why = "--table must be vs-ay, valve or parking (got '%s')"},
        CLI_OPT_AX(&ax),
        {0},
    };
    int parsed = cli_parse_design("steering", argc, argv, options, help, &c);
    if (parsed >= 0)
        return parsed;
    if (ay_max / step + 1.0 > KCS_STEERING_CURVE_MAX + 1e-9) {
        cli_usage_error("steering", "--ay-max / --step gives more than %d points", KCS_STEERING_CURVE_MAX);
        return EXIT_USAGE;
    }
    kcs_design *d = cli_load_design(c.file);
    if (!d)
        return EXIT_INPUT;
    /* A copy, so that --parking-torque can stand in for the design's value. */
    static kcs_vehicle v;
    v = *kcs_design_vehicle(d);
    if (kcs_steering_ratio(&v.steering) <= 0.0) {
        int st = cli_design_error(d, "steering.ratio", "the design has no steering ratio: give "
                                  "steering.ratio, or steering.steering_arm with "
                                  "steering.rack_c_factor");
        kcs_design_free(d);
        return st;
    }
    if (isfinite(parking))
        v.front.parking_torque_nm = parking;
    if (table == TABLE_PARKING && c.format == FMT_CSV && !(v.front.parking_torque_nm > 0.0)) {
        int st = cli_design_error(d, "front.tyre.parking_torque", "the parking table needs "
                                  "front.tyre.parking_torque (or --parking-torque)");
        kcs_design_free(d);
        return st;
    }
    kcs_steering_curves *res = kcs_steering_curves_new();
    if (!res)
        return cli_out_of_memory("steering", d);
    kcs_steering_curve_opts opts = {0};
    opts.speed_mps = speed;
    opts.ay_max_mps2 = ay_max;
    opts.ay_step_mps2 = step;
    opts.ax_mps2 = ax;
    kcs_error e;
    int rc = kcs_steering_curves_compute(res, &v, &opts, &e);
    if (rc != KCS_OK) {
        rc = cli_analysis_failed(d, &e);
        kcs_steering_curves_free(res);
        kcs_design_free(d);
        return rc;
    }
    curve_set set = {.s = kcs_steering_curves_summary(res)}, *curves = &set;
    set.valve = kcs_steering_curves_valve(res, &set.valve_n);
    set.ay = kcs_steering_curves_ay(res, &set.ay_n);
    set.parking = kcs_steering_curves_parking(res, &set.parking_n);
    out_stream o;
    if (out_open(&o, c.output)) {
        kcs_steering_curves_free(res);
        kcs_design_free(d);
        return EXIT_IO;
    }
    if (c.format == FMT_JSON) {
        write_json(o.f, d, &v, curves);
    } else if (c.format == FMT_CSV) {
        if (table == TABLE_VALVE)
            csv_table(o.f, curves->valve, curves->valve_n, sizeof curves->valve[0], valve_cols, N_VALVE_COLS);
        else if (table == TABLE_PARKING)
            csv_table(o.f, curves->parking, curves->parking_n, sizeof curves->parking[0], parking_cols,
                      N_PARKING_COLS);
        else {
            for (size_t k = 0; k < N_AY_COLS; k++)
                fprintf(o.f, "%s%s", k ? "," : "", ay_cols[k].key);
            fputc('\n', o.f);
            for (size_t i = 0; i < curves->ay_n; i++) {
                for (size_t k = 0; k < N_AY_COLS; k++) {
                    if (k)
                        fputc(',', o.f);
                    csv_num(o.f, ay_cols[k].get(&curves->ay[i]));
                }
                fputc('\n', o.f);
            }
        }
    } else {
        write_text(o.f, d, &v, curves);
    }
    kcs_steering_curves_free(res);
    kcs_design_free(d);
    return out_close(&o, 1);
}
