/* SPDX-License-Identifier: MIT */
/* kcsteer dynamics: eigenvalues, frequencies, damping and steady-state gains vs speed. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "values.h"

static const char help[] =
    "usage: kcsteer dynamics FILE --speeds LIST [--format text|json|csv] [-o FILE]\n"
    "\n"
    "Free modes of the 2-DOF model at each speed (effective axle stiffnesses from the\n"
    "0 g understeer budget): eigenvalues of the state matrix, natural and damped\n"
    "frequency, damping ratio; and the steady-state gains per road-wheel steer angle\n"
    "(yaw rate, lateral acceleration, curvature, sideslip), with steering sensitivity\n"
    "and yaw gain per steering-wheel angle when the design has a steering ratio\n"
    "(steering.ratio, or steering_arm with rack_c_factor).\n"
    "Eigenvalues come from the closed form and are cross-checked against GSL's\n"
    "non-symmetric eigensolver; the largest relative difference is printed.\n"
    "\n"
    "Options:\n"
    "  --speeds LIST  comma-separated speeds with units (20,30,50m/s or 60km/h,100km/h)\n"
    "  --format F     text (default), json or csv;  -o FILE  write to FILE\n";

#define MAX_SPEEDS 256

typedef struct row {
    kcs_modes modes;
    kcs_gains gains;
    double check;   ///< relative difference closed form vs GSL
    double critical_speed_mps; ///< of the design; NaN when there is none
} row;

/* The columns every format prints, as values or the reason there is none. */
enum { C_FD, C_FN, C_ZETA, C_R, C_AY, C_CURV, C_BETA, C_RSWA, C_SS, NCOLS };
static const char *const col_json[NCOLS] = {
    "damped_frequency_hz", "natural_frequency_hz", "damping_ratio", "yaw_rate_gain_per_s",
    "lateral_acceleration_gain_mps2_per_rad", "curvature_gain_per_m_rad", "sideslip_gain",
    "yaw_rate_gain_deg_per_s_per_deg_swa", "steering_sensitivity_g_per_100deg_swa"};

/* The reasons a table can give, and which of them it gave (the text output lists those). */
enum { R_CRIT_GAIN, R_CRIT_ZETA, R_UNSTABLE, R_NO_RATIO, NREASONS };
typedef struct reasons {
    const char *token[NREASONS];
    char text[NREASONS][128];
    int used[NREASONS];
} reasons;

static void reasons_init(reasons *w, double ucrit)
{
    memset(w, 0, sizeof *w);
    w->token[R_CRIT_GAIN] = "\u221e";
    snprintf(w->text[R_CRIT_GAIN], sizeof w->text[0], "at the critical speed %.2f m/s", ucrit);
    w->token[R_CRIT_ZETA] = "\u221e";
    snprintf(w->text[R_CRIT_ZETA], sizeof w->text[0],
             "at the critical speed %.2f m/s (a zero eigenvalue)", ucrit);
    w->token[R_UNSTABLE] = "none";
    snprintf(w->text[R_UNSTABLE], sizeof w->text[0],
             "unstable above the critical speed %.2f m/s (no natural frequency or damping)", ucrit);
    w->token[R_NO_RATIO] = "n/a";
    snprintf(w->text[R_NO_RATIO], sizeof w->text[0],
             "no steering ratio (give steering.ratio, or steering_arm with rack_c_factor)");
}

static cli_value because(reasons *w, int r)
{
    w->used[r] = 1;
    return cli_none(w->token[r], w->text[r]);
}

static void columns_of(cli_value x[NCOLS], const row *rw, double ratio, reasons *w)
{
    const kcs_modes *md = &rw->modes;
    const kcs_gains *g = &rw->gains;
    const double ucrit = rw->critical_speed_mps;
    x[C_FD] = cli_val(md->damped_frequency_hz);
    x[C_FN] = cli_val(md->natural_frequency_hz);
    x[C_ZETA] = cli_val(md->damping_ratio);
    x[C_R] = cli_val(g->yaw_rate_gain_per_s);
    x[C_AY] = cli_val(g->lateral_acceleration_gain_mps2_per_rad);
    x[C_CURV] = cli_val(g->curvature_gain_per_m_rad);
    x[C_BETA] = cli_val(g->sideslip_gain);
    x[C_RSWA] = ratio > 0.0 ? cli_val(g->yaw_rate_gain_per_s / ratio) : because(w, R_NO_RATIO);
    x[C_SS] = ratio > 0.0 ? cli_val(100.0 * g->lateral_acceleration_gain_mps2_per_rad /
                                    (MPS2_PER_G * ratio * RAD2DEG))
                          : because(w, R_NO_RATIO);
    if (cli_at_critical_speed(g->speed_mps, ucrit)) {
        /* L + K U^2 = 0: the gains are infinite, one eigenvalue is zero. */
        for (int q = C_R; q < NCOLS; q++)
            if (!x[q].reason)
                x[q] = because(w, R_CRIT_GAIN);
        x[C_FD] = cli_val(0.0);
        x[C_FN] = cli_val(0.0);
        x[C_ZETA] = because(w, R_CRIT_ZETA);
    } else if (!md->stable) {
        if (!isfinite(md->natural_frequency_hz))
            x[C_FN] = because(w, R_UNSTABLE);
        if (!isfinite(md->damping_ratio))
            x[C_ZETA] = because(w, R_UNSTABLE);
    }
}

/* What the writers print: the rows, the design's budget, the ratio and the reasons used. */
typedef struct dyn_out {
    const kcs_design *d;
    const kcs_budget *b;
    const row *rows;
    const double *speeds;
    size_t n;
    double ratio;
    reasons *why;
} dyn_out;

/* The columns @p x of row @p k of @p o; its modes. */
static const kcs_modes *row_columns(cli_value x[NCOLS], const dyn_out *o, size_t k)
{
    columns_of(x, &o->rows[k], o->ratio, o->why);
    return &o->rows[k].modes;
}

static void write_json(FILE *f, const dyn_out *o)
{
    json j;
    json_open(&j, f);
    json_kv_str(&j, "design", kcs_design_name(o->d));
    json_kv_num(&j, "K_deg_per_g", DEG_PER_G(o->b->k_rad_per_mps2));
    json_kv_num(&j, "characteristic_speed_mps", o->b->characteristic_speed_mps);
    json_kv_num(&j, "critical_speed_mps", o->b->critical_speed_mps);
    json_kv_begin_array(&j, "speeds");
    for (size_t k = 0; k < o->n; k++) {
        cli_value x[NCOLS];
        const kcs_modes *md = row_columns(x, o, k);
        json_begin_object(&j);
        json_kv_num(&j, "speed_mps", o->speeds[k]);
        json_kv_begin_array(&j, "eigenvalues");
        for (int q = 0; q < 2; q++) {
            json_begin_object(&j);
            json_kv_num(&j, "re", md->eig_re[q]);
            json_kv_num(&j, "im", md->eig_im[q]);
            json_end_object(&j);
        }
        json_end_array(&j);
        json_kv_bool(&j, "stable", md->stable);
        for (int q = 0; q < NCOLS; q++)
            val_json(&j, col_json[q], x[q]);
        json_kv_num(&j, "eigenvalue_check_rel", o->rows[k].check);
        json_end_object(&j);
    }
    json_close(&j, "]}");
}

static void write_csv(FILE *f, const dyn_out *o)
{
    fputs("speed_mps,eig1_re,eig1_im,eig2_re,eig2_im,damped_frequency_hz,natural_frequency_hz,"
          "damping_ratio,yaw_rate_gain_per_s,lateral_acceleration_gain_mps2_per_rad,"
          "curvature_gain_per_m_rad,sideslip_gain,steering_sensitivity_g_per_100deg_swa\n",
          f);
    for (size_t k = 0; k < o->n; k++) {
        cli_value x[NCOLS];
        const kcs_modes *md = row_columns(x, o, k);
        double v[] = {o->speeds[k], md->eig_re[0], md->eig_im[0], md->eig_re[1], md->eig_im[1]};
        csv_nums(f, v, sizeof v / sizeof v[0]);
        static const int csv_cols[] = {C_FD, C_FN, C_ZETA, C_R, C_AY, C_CURV, C_BETA, C_SS};
        for (size_t q = 0; q < sizeof csv_cols / sizeof csv_cols[0]; q++) {
            fputc(',', f);
            val_csv(f, x[csv_cols[q]]);
        }
        fputc('\n', f);
    }
}

static void write_text(FILE *f, const dyn_out *o)
{
    fprintf(f, "2-DOF dynamics: %s (K = %.3f deg/g)\n\n", kcs_design_name(o->d),
            DEG_PER_G(o->b->k_rad_per_mps2));
    fprintf(f, "%8s  %-24s %8s %8s %7s  %10s %12s %8s\n", "speed", "eigenvalues", "f_d", "f_n",
            "zeta", "r/delta", "ay/delta", "SS");
    fprintf(f, "%8s  %-24s %8s %8s %7s  %10s %12s %8s\n", "m/s", "1/s", "Hz", "Hz", "",
            "1/s", "g/deg", "g/100deg");
    for (size_t k = 0; k < o->n; k++) {
        cli_value x[NCOLS];
        const kcs_modes *md = row_columns(x, o, k);
        char eig[64];
        if (md->oscillatory)
            snprintf(eig, sizeof eig, "%.3f +/- %.3fi", md->eig_re[0], md->eig_im[0]);
        else
            snprintf(eig, sizeof eig, "%.3f, %.3f", md->eig_re[0], md->eig_re[1]);
        fprintf(f, "%8.2f  %-24s ", o->speeds[k], eig);
        val_text(f, 8, 3, x[C_FD]);
        fputc(' ', f);
        val_text(f, 8, 3, x[C_FN]);
        fputc(' ', f);
        val_text(f, 7, 3, x[C_ZETA]);
        fputs("  ", f);
        val_text(f, 10, 4, x[C_R]);
        fputc(' ', f);
        if (x[C_AY].reason)
            val_text(f, 12, 5, x[C_AY]);
        else
            val_text(f, 12, 5, cli_val(x[C_AY].v / (MPS2_PER_G * RAD2DEG)));
        fputc(' ', f);
        val_text(f, 8, 3, x[C_SS]);
        fprintf(f, "%s\n", md->stable ? "" : "  UNSTABLE");
    }
    double worst = 0.0;
    for (size_t k = 0; k < o->n; k++)
        worst = fmax(worst, o->rows[k].check);
    fprintf(f, "\nf_d damped frequency, f_n natural frequency, zeta damping ratio;\nSS steering "
               "sensitivity per steering-wheel angle. Closed form vs GSL eigenvalues: max rel. "
               "difference %.1e\n",
            worst);
    for (int q = 0; q < NREASONS; q++) {
        int shown = 0; /* one line per token: the first reason that used it */
        for (int p = 0; p < q; p++)
            shown |= o->why->used[p] && strcmp(o->why->token[p], o->why->token[q]) == 0;
        if (o->why->used[q] && !shown)
            fprintf(f, "%s: %s\n", o->why->token[q], o->why->text[q]);
    }
}

int cmd_dynamics(int argc, char **argv)
{
    common_opts c = {FMT_TEXT, NULL, NULL};
    static double speeds[MAX_SPEEDS];
    size_t n = 0;
    const cli_opt opts[] = {
        {.name = "speeds", .kind = CLI_LIST, .dest = speeds, .unit = "m/s", .cap = MAX_SPEEDS,
         .count = &n},
        {0},
    };
    int parsed = cli_parse_design("dynamics", argc, argv, opts, help, &c);
    if (parsed >= 0)
        return parsed;
    if (n == 0) {
        cli_usage_error("dynamics", "missing --speeds");
        return EXIT_USAGE;
    }
    for (size_t k = 0; k < n; k++)
        if (cli_check_speed("dynamics", "--speeds", speeds[k]))
            return EXIT_USAGE;
    kcs_design *d;
    kcs_bicycle bike;
    kcs_budget b;
    int load_status = cli_load_bicycle(&d, &bike, &b, c.file);
    if (load_status)
        return load_status;
    static row rows[MAX_SPEEDS];
    for (size_t k = 0; k < n; k++) {
        kcs_modes num;
        kcs_error e;
        kcs_bicycle_modes(&rows[k].modes, &bike, speeds[k]);
        kcs_bicycle_gains(&rows[k].gains, &bike, speeds[k]);
        if (kcs_bicycle_modes_numeric(&num, &bike, speeds[k], &e) != KCS_OK) {
            fprintf(stderr, "kcsteer dynamics: %s\n", e.message);
            kcs_design_free(d);
            return EXIT_COMPUTE;
        }
        double scale = hypot(rows[k].modes.eig_re[1], rows[k].modes.eig_im[1]);
        double diff = 0.0;
        for (int q = 0; q < 2; q++)
            diff = fmax(diff, hypot(num.eig_re[q] - rows[k].modes.eig_re[q],
                                    num.eig_im[q] - rows[k].modes.eig_im[q]));
        rows[k].check = diff / scale;
        rows[k].critical_speed_mps = b.critical_speed_mps;
    }
    const double ratio = kcs_steering_ratio(&kcs_design_vehicle(d)->steering);
    out_stream o;
    if (out_open(&o, c.output)) {
        kcs_design_free(d);
        return EXIT_IO;
    }
    reasons why;
    reasons_init(&why, b.critical_speed_mps);
    const dyn_out x = {d, &b, rows, speeds, n, ratio, &why};
    if (c.format == FMT_JSON)
        write_json(o.f, &x);
    else if (c.format == FMT_CSV)
        write_csv(o.f, &x);
    else
        write_text(o.f, &x);
    kcs_design_free(d);
    return out_close(&o, 1);
}
