/* SPDX-License-Identifier: MIT */
/* kcsteer tyre: the characteristic values of a Magic Formula property file (.tir), and
 * its forces and moments on a grid of load, slip and camber. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char help[] =
    "usage: kcsteer tyre FILE.tir [--load LIST] [--slip LIST] [--camber LIST] [--kappa LIST]\n"
    "                    [--format text|json|csv] [-o FILE]\n"
    "\n"
    "Reads a TYDEX/ADAMS Magic Formula property file (MF 5.2: FITTYP 5, 6, 21 or 52, or\n"
    "PAC2002 without FITTYP; MF 6.1: FITTYP 61 or 62) and prints, per tyre at each load,\n"
    "the cornering stiffness |Kya| (the slope of Fy at its shifted origin), the cornering\n"
    "coefficient |Kya|/Fz, the load sensitivity d|Kya|/dFz, the camber stiffness at zero\n"
    "slip (+ when the camber thrust acts toward the lean), the peak friction mu_y and mu_x,\n"
    "the pneumatic trail at zero slip (Dt, the trail's peak) and the slip stiffness Kxk.\n"
    "\n"
    "  --load LIST    wheel loads (N by default; kN allowed); default 0.5, 1 and 1.5 x FNOMIN\n"
    "  --slip LIST    slip angles (deg by default): with --camber and --kappa, a grid of\n"
    "  --camber LIST  inclination angles (deg by default)       Fy, Mz, trail, residual\n"
    "  --kappa LIST   longitudinal slip (ratio, or %%)          moment, Fx and the combined-\n"
    "                 slip weights Gxa and Gyk at every load, slip, camber and kappa\n"
    "\n"
    "Forces and moments are those of the file, ISO axes (alpha > 0 gives Fy < 0 on a\n"
    "normal tyre; Mz = -t Fy + Mzr). docs/tyre-mf.md has the equations.\n";

#define TYRE_LIST_MAX 64
#define TYRE_GRID_MAX 200000

typedef struct tyre_out {
    const char *file;
    const kcs_tyre_mf *t;
    double load[TYRE_LIST_MAX], slip[TYRE_LIST_MAX], camber[TYRE_LIST_MAX], kappa[TYRE_LIST_MAX];
    size_t nload, nslip, ncamber, nkappa;
    int grid;
} tyre_out;

typedef struct char_row {
    double ca, dca, cg, muy, mux, t0, kxk;
} char_row;

static void char_at(char_row *r, const kcs_tyre_mf *t, double fz)
{
    r->ca = kcs_tyre_mf_cornering_stiffness(t, fz, 0.0, &r->dca);
    r->cg = kcs_tyre_mf_camber_stiffness(t, fz);
    r->muy = kcs_tyre_mf_peak_mu(t, fz);
    r->mux = kcs_tyre_mf_peak_mu_x(t, fz);
    r->t0 = kcs_tyre_mf_trail0(t, fz);
    r->kxk = kcs_tyre_mf_slip_stiffness(t, fz);
}

static const char *version_text(const kcs_tyre_mf *t)
{
    return kcs_tyre_mf_version(t) == KCS_MF_61 ? "MF 6.1" : "MF 5.2";
}

typedef struct grid_point {
    double fz, a, g, k, fy, mz, tr, mzr, fx, gxa, gyk;
} grid_point;

static void grid_eval(grid_point *p, const kcs_tyre_mf *t)
{
    p->fy = kcs_tyre_mf_fy(t, p->fz, p->a, p->g);
    p->mz = kcs_tyre_mf_mz(t, p->fz, p->a, p->g, &p->tr, &p->mzr);
    p->fx = kcs_tyre_mf_fx(t, p->fz, p->k, p->g);
    p->gxa = kcs_tyre_mf_gxa(t, p->fz, p->a, p->k, p->g);
    p->gyk = kcs_tyre_mf_gyk(t, p->fz, p->a, p->k, p->g);
}

/* Calls @p f for every grid point, load slowest. */
static void grid_walk(const tyre_out *o, void (*f)(const grid_point *, void *), void *ctx)
{
    for (size_t i = 0; i < o->nload; i++)
        for (size_t j = 0; j < o->nslip; j++)
            for (size_t k = 0; k < o->ncamber; k++)
                for (size_t l = 0; l < o->nkappa; l++) {
                    grid_point p = {.fz = o->load[i], .a = o->slip[j], .g = o->camber[k],
                                    .k = o->kappa[l]};
                    grid_eval(&p, o->t);
                    f(&p, ctx);
                }
}

static void grid_json(const grid_point *p, void *ctx)
{
    json *j = ctx;
    json_begin_object(j);
    json_kv_num(j, "Fz_N", p->fz);
    json_kv_num(j, "slip_angle_rad", p->a);
    json_kv_num(j, "camber_rad", p->g);
    json_kv_num(j, "kappa", p->k);
    json_kv_num(j, "Fy_N", p->fy);
    json_kv_num(j, "Mz_Nm", p->mz);
    json_kv_num(j, "trail_m", p->tr);
    json_kv_num(j, "Mzr_Nm", p->mzr);
    json_kv_num(j, "Fx_N", p->fx);
    json_kv_num(j, "Gxa", p->gxa);
    json_kv_num(j, "Gyk", p->gyk);
    json_end_object(j);
}

static void grid_csv(const grid_point *p, void *ctx)
{
    FILE *f = ctx;
    const double v[] = {p->fz, p->a * RAD2DEG, p->g * RAD2DEG, p->k, p->fy, p->mz, p->tr * 1e3,
                        p->mzr, p->fx, p->gxa, p->gyk};
    csv_nums(f, v, sizeof v / sizeof v[0]);
    fputc('\n', f);
}

static void grid_text(const grid_point *p, void *ctx)
{
    fprintf(ctx, "%9.1f %8.3f %8.3f %8.4f %11.2f %10.3f %8.2f %9.3f %11.2f %7.4f %7.4f\n", p->fz,
            p->a * RAD2DEG, p->g * RAD2DEG, p->k, p->fy, p->mz, p->tr * 1e3, p->mzr, p->fx,
            p->gxa, p->gyk);
}

static void write_json(FILE *f, const void *vctx)
{
    const tyre_out *o = vctx;
    json j;
    json_open(&j, f);
    json_kv_str(&j, "file", o->file);
    json_kv_str(&j, "version", version_text(o->t));
    json_key(&j, "fittyp");
    if (kcs_tyre_mf_fittyp(o->t))
        json_int(&j, kcs_tyre_mf_fittyp(o->t));
    else
        json_null(&j);
    json_kv_str(&j, "tyreside", kcs_tyre_mf_side(o->t));
    json_kv_num(&j, "nominal_load_N", kcs_tyre_mf_nominal_load(o->t));
    json_kv_num(&j, "unloaded_radius_m", kcs_tyre_mf_unloaded_radius(o->t));
    json_kv_num(&j, "pressure_Pa", kcs_tyre_mf_pressure(o->t));
    json_kv_begin_array(&j, "loads");
    for (size_t i = 0; i < o->nload; i++) {
        char_row r;
        char_at(&r, o->t, o->load[i]);
        json_begin_object(&j);
        json_kv_num(&j, "Fz_N", o->load[i]);
        json_kv_num(&j, "cornering_stiffness_N_per_rad", r.ca);
        json_kv_num(&j, "cornering_stiffness_N_per_deg", r.ca / RAD2DEG);
        json_kv_num(&j, "cornering_coefficient_per_deg", r.ca / RAD2DEG / o->load[i]);
        json_kv_num(&j, "cornering_stiffness_load_sensitivity_per_rad", r.dca);
        json_kv_num(&j, "camber_stiffness_N_per_rad", r.cg);
        json_kv_num(&j, "camber_stiffness_N_per_deg", r.cg / RAD2DEG);
        json_kv_num(&j, "peak_mu_y", r.muy);
        json_kv_num(&j, "peak_mu_x", r.mux);
        json_kv_num(&j, "trail_at_zero_slip_m", r.t0);
        json_kv_num(&j, "slip_stiffness_N", r.kxk);
        json_end_object(&j);
    }
    json_end_array(&j);
    if (o->grid) {
        json_kv_begin_array(&j, "grid");
        grid_walk(o, grid_json, &j);
        json_end_array(&j);
    }
    json_close(&j, "}");
}

static void write_csv(FILE *f, const void *vctx)
{
    const tyre_out *o = vctx;
    if (o->grid) {
        fputs("Fz_N,slip_angle_deg,camber_deg,kappa,Fy_N,Mz_Nm,trail_mm,Mzr_Nm,Fx_N,Gxa,Gyk\n", f);
        grid_walk(o, grid_csv, f);
        return;
    }
    fputs("Fz_N,cornering_stiffness_N_per_deg,cornering_coefficient_per_deg,"
          "load_sensitivity_per_deg,camber_stiffness_N_per_deg,peak_mu_y,peak_mu_x,"
          "trail_at_zero_slip_mm,slip_stiffness_N\n",
          f);
    for (size_t i = 0; i < o->nload; i++) {
        char_row r;
        char_at(&r, o->t, o->load[i]);
        const double v[] = {o->load[i], r.ca / RAD2DEG, r.ca / RAD2DEG / o->load[i],
                            r.dca / RAD2DEG, r.cg / RAD2DEG, r.muy, r.mux, r.t0 * 1e3, r.kxk};
        csv_nums(f, v, sizeof v / sizeof v[0]);
        fputc('\n', f);
    }
}

static void write_text(FILE *f, const void *vctx)
{
    const tyre_out *o = vctx;
    const kcs_tyre_mf *t = o->t;
    fprintf(f, "Magic Formula tyre: %s\n", o->file);
    fprintf(f, "%s", version_text(t));
    if (kcs_tyre_mf_fittyp(t))
        fprintf(f, " (FITTYP %d)", kcs_tyre_mf_fittyp(t));
    else
        fputs(" (PAC2002, no FITTYP)", f);
    if (kcs_tyre_mf_side(t)[0])
        fprintf(f, ", TYRESIDE %s", kcs_tyre_mf_side(t));
    fprintf(f, ", nominal load %.0f N, unloaded radius %.4f m", kcs_tyre_mf_nominal_load(t),
            kcs_tyre_mf_unloaded_radius(t));
    if (kcs_tyre_mf_pressure(t) > 0.0)
        fprintf(f, ", pressure %.0f kPa", kcs_tyre_mf_pressure(t) / 1e3);
    fputs("\n\n", f);
    static const char *label[][2] = {
        {"load Fz", "N"}, {"cornering stiffness |Kya|", "N/deg"},
        {"cornering coefficient |Kya|/Fz", "1/deg"}, {"load sensitivity d|Kya|/dFz", "1/deg"},
        {"camber stiffness", "N/deg"}, {"peak friction mu_y", "1"}, {"peak friction mu_x", "1"},
        {"trail at zero slip", "mm"}, {"slip stiffness Kxk", "N"}};
    for (size_t row = 0; row < sizeof label / sizeof label[0]; row++) {
        fprintf(f, "%-31s %-5s", label[row][0], label[row][1]);
        for (size_t i = 0; i < o->nload; i++) {
            char_row r;
            char_at(&r, t, o->load[i]);
            const double v[] = {o->load[i], r.ca / RAD2DEG, r.ca / RAD2DEG / o->load[i],
                                r.dca / RAD2DEG, r.cg / RAD2DEG, r.muy, r.mux, r.t0 * 1e3,
                                r.kxk};
            fprintf(f, " %10.4g", v[row]);
        }
        fputc('\n', f);
    }
    fputs("\ncornering stiffness: per tyre, the slope of Fy at its shifted origin (Kya);\n"
          "camber stiffness: at zero slip, + when the thrust acts toward the lean;\n"
          "trail at zero slip: Dt, the peak of the pneumatic trail (zero camber).\n",
          f);
    if (o->grid) {
        fputs("\n     Fz_N    alpha    gamma    kappa        Fy_N      Mz_Nm  trail_mm    Mzr_Nm"
              "        Fx_N     Gxa     Gyk\n"
              "                deg      deg\n",
              f);
        grid_walk(o, grid_text, f);
    }
}

static int load_tyre(kcs_tyre_mf **t, const char *path)
{
    kcs_diag_list diags[2];
    kcs_diag_init(&diags[0]);
    kcs_diag_init(&diags[1]);
    int rc = kcs_tyre_mf_load(t, path, &diags[0], &diags[1]);
    char buf[1024];
    for (size_t i = 0; i < diags[1].count; i++) {
        kcs_warning_format(&diags[1].items[i], buf, sizeof buf);
        fprintf(stderr, "%s\n", buf);
    }
    for (size_t i = 0; i < diags[0].count; i++)
        cli_print_error(&diags[0].items[i]);
    kcs_diag_dispose(&diags[0]);
    kcs_diag_dispose(&diags[1]);
    return rc == KCS_OK ? EXIT_OK : rc == KCS_ENOMEM ? EXIT_INTERNAL : EXIT_INPUT;
}

int cmd_tyre(int argc, char **argv)
{
    common_opts c = {FMT_TEXT, NULL, NULL};
    static tyre_out o;
    memset(&o, 0, sizeof o);
    const double d = 1.0 / RAD2DEG;
    const cli_opt opts[] = {
        {.name = "load", .kind = CLI_LIST, .dest = o.load, .unit = "N", .cap = TYRE_LIST_MAX,
         .count = &o.nload, .min = 1.0, .max = 1e6, .per_unit = 1.0, .range_unit = "N",
         .why = "a wheel load"},
        {.name = "slip", .kind = CLI_LIST, .dest = o.slip, .unit = "deg", .cap = TYRE_LIST_MAX,
         .count = &o.nslip, .min = -60 * d, .max = 60 * d, .per_unit = d, .range_unit = "deg",
         .why = "slip angles beyond 60 deg are outside any fitted range"},
        {.name = "camber", .kind = CLI_LIST, .dest = o.camber, .unit = "deg",
         .cap = TYRE_LIST_MAX, .count = &o.ncamber, .min = -30 * d, .max = 30 * d,
         .per_unit = d, .range_unit = "deg",
         .why = "inclination angles beyond 30 deg are outside any fitted range"},
        {.name = "kappa", .kind = CLI_LIST, .dest = o.kappa, .unit = "1", .cap = TYRE_LIST_MAX,
         .count = &o.nkappa, .min = -1.0, .max = 1.0, .per_unit = 1.0, .range_unit = "",
         .why = "longitudinal slip from -1 (locked) to 1"},
        {0},
    };
    int parsed = cli_parse_design("tyre", argc, argv, opts, help, &c);
    if (parsed >= 0)
        return parsed;
    o.grid = o.nslip || o.ncamber || o.nkappa;
    if (!o.nslip)
        o.slip[o.nslip++] = 0.0;
    if (!o.ncamber)
        o.camber[o.ncamber++] = 0.0;
    if (!o.nkappa)
        o.kappa[o.nkappa++] = 0.0;
    cli_note_input(c.file, "input property file");
    kcs_tyre_mf *t;
    int rc = load_tyre(&t, c.file);
    if (rc)
        return rc;
    if (!o.nload) {
        const double fz0 = kcs_tyre_mf_nominal_load(t);
        o.load[0] = 0.5 * fz0;
        o.load[1] = fz0;
        o.load[2] = 1.5 * fz0;
        o.nload = 3;
    }
    if (o.grid && o.nload * o.nslip * o.ncamber * o.nkappa > TYRE_GRID_MAX) {
        cli_usage_error("tyre", "the grid has more than %d points", TYRE_GRID_MAX);
        kcs_tyre_mf_free(t);
        return EXIT_USAGE;
    }
    o.file = c.file;
    o.t = t;
    rc = out_write(c.output, c.format == FMT_JSON ? write_json
                             : c.format == FMT_CSV ? write_csv
                                                   : write_text,
                   &o);
    kcs_tyre_mf_free(t);
    return rc;
}
