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
    "  --speeds LIST  comma-separated speeds, m/s by default (20,30,50 or 60km/h,100km/h)\n"
    "  --format F     text (default), json or csv;  -o FILE  write to FILE\n";

#define MAX_SPEEDS 256

typedef struct row {
    kcs_modes modes;
    kcs_gains gains;
    double check;   ///< relative difference closed form vs GSL
} row;

int cmd_dynamics(int argc, char **argv)
{
    common_opts c = {FMT_TEXT, NULL, NULL};
    static double speeds[MAX_SPEEDS];
    size_t n = 0;
    for (int i = 1; i < argc; i++) {
        const char *val;
        int m = opt_value(argc, argv, &i, "--speeds", &val, "dynamics");
        if (m < 0)
            return EXIT_USAGE;
        if (m > 0) {
            if (cli_parse_list(speeds, MAX_SPEEDS, &n, "--speeds", val, "m/s"))
                return EXIT_USAGE;
            continue;
        }
        int r = common_option_or_exit(argc, argv, &i, &c, "dynamics", help);
        if (r >= 0)
            return r;
    }
    if (common_finish(&c, "dynamics"))
        return EXIT_USAGE;
    if (n == 0) {
        cli_usage_error("dynamics", "missing --speeds");
        return EXIT_USAGE;
    }
    for (size_t k = 0; k < n; k++)
        if (!(speeds[k] > 0.0)) {
            cli_usage_error("dynamics", "speeds must be > 0");
            return EXIT_USAGE;
        }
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
    }
    const double ratio = kcs_steering_ratio(&kcs_design_vehicle(d)->steering);
    out_stream o;
    if (out_open(&o, c.output)) {
        kcs_design_free(d);
        return EXIT_IO;
    }
    FILE *f = o.f;
    if (c.format == FMT_JSON) {
        json j;
        json_init(&j, f);
        json_begin_object(&j);
        json_kv_str(&j, "design", kcs_design_name(d));
        json_kv_num(&j, "K_deg_per_g", DEG_PER_G(b.k_rad_per_mps2));
        json_kv_num(&j, "characteristic_speed_mps", b.characteristic_speed_mps);
        json_kv_num(&j, "critical_speed_mps", b.critical_speed_mps);
        json_key(&j, "speeds");
        json_begin_array(&j);
        for (size_t k = 0; k < n; k++) {
            const kcs_modes *md = &rows[k].modes;
            const kcs_gains *g = &rows[k].gains;
            json_begin_object(&j);
            json_kv_num(&j, "speed_mps", speeds[k]);
            json_key(&j, "eigenvalues");
            json_begin_array(&j);
            for (int q = 0; q < 2; q++) {
                json_begin_object(&j);
                json_kv_num(&j, "re", md->eig_re[q]);
                json_kv_num(&j, "im", md->eig_im[q]);
                json_end_object(&j);
            }
            json_end_array(&j);
            json_key(&j, "stable");
            json_bool(&j, md->stable);
            json_kv_num(&j, "damped_frequency_hz", md->damped_frequency_hz);
            json_kv_num(&j, "natural_frequency_hz", md->natural_frequency_hz);
            json_kv_num(&j, "damping_ratio", md->damping_ratio);
            json_kv_num(&j, "yaw_rate_gain_per_s", g->yaw_rate_gain_per_s);
            json_kv_num(&j, "lateral_acceleration_gain_mps2_per_rad",
                        g->lateral_acceleration_gain_mps2_per_rad);
            json_kv_num(&j, "curvature_gain_per_m_rad", g->curvature_gain_per_m_rad);
            json_kv_num(&j, "sideslip_gain", g->sideslip_gain);
            json_kv_num(&j, "yaw_rate_gain_deg_per_s_per_deg_swa",
                        ratio > 0.0 ? g->yaw_rate_gain_per_s / ratio : (double)NAN);
            json_kv_num(&j, "steering_sensitivity_g_per_100deg_swa",
                        ratio > 0.0 ? 100.0 * g->lateral_acceleration_gain_mps2_per_rad /
                                          (MPS2_PER_G * ratio * RAD2DEG)
                                    : (double)NAN);
            json_kv_num(&j, "eigenvalue_check_rel", rows[k].check);
            json_end_object(&j);
        }
        json_end_array(&j);
        json_end_object(&j);
        json_finish(&j);
    } else if (c.format == FMT_CSV) {
        fputs("speed_mps,eig1_re,eig1_im,eig2_re,eig2_im,damped_frequency_hz,natural_frequency_hz,"
              "damping_ratio,yaw_rate_gain_per_s,lateral_acceleration_gain_mps2_per_rad,"
              "curvature_gain_per_m_rad,sideslip_gain,steering_sensitivity_g_per_100deg_swa\n",
              f);
        for (size_t k = 0; k < n; k++) {
            const kcs_modes *md = &rows[k].modes;
            const kcs_gains *g = &rows[k].gains;
            double v[] = {speeds[k], md->eig_re[0], md->eig_im[0], md->eig_re[1], md->eig_im[1],
                          md->damped_frequency_hz, md->natural_frequency_hz, md->damping_ratio,
                          g->yaw_rate_gain_per_s, g->lateral_acceleration_gain_mps2_per_rad,
                          g->curvature_gain_per_m_rad, g->sideslip_gain,
                          ratio > 0.0 ? 100.0 * g->lateral_acceleration_gain_mps2_per_rad /
                                            (MPS2_PER_G * ratio * RAD2DEG)
                                      : (double)NAN};
            for (size_t q = 0; q < sizeof v / sizeof v[0]; q++) {
                if (q)
                    fputc(',', f);
                csv_num(f, v[q]);
            }
            fputc('\n', f);
        }
    } else {
        fprintf(f, "2-DOF dynamics: %s (K = %.3f deg/g)\n\n", kcs_design_name(d),
                DEG_PER_G(b.k_rad_per_mps2));
        fprintf(f, "%8s  %-24s %8s %8s %7s  %10s %12s %8s\n", "speed", "eigenvalues", "f_d", "f_n",
                "zeta", "r/delta", "ay/delta", "SS");
        fprintf(f, "%8s  %-24s %8s %8s %7s  %10s %12s %8s\n", "m/s", "1/s", "Hz", "Hz", "",
                "1/s", "g/deg", "g/100deg");
        for (size_t k = 0; k < n; k++) {
            const kcs_modes *md = &rows[k].modes;
            const kcs_gains *g = &rows[k].gains;
            char eig[64];
            if (md->oscillatory)
                snprintf(eig, sizeof eig, "%.3f +/- %.3fi", md->eig_re[0], md->eig_im[0]);
            else
                snprintf(eig, sizeof eig, "%.3f, %.3f", md->eig_re[0], md->eig_re[1]);
            double ss = ratio > 0.0 ? 100.0 * g->lateral_acceleration_gain_mps2_per_rad /
                                          (MPS2_PER_G * ratio * RAD2DEG)
                                    : (double)NAN;
            fprintf(f, "%8.2f  %-24s %8.3f %8.3f %7.3f  %10.4f %12.5f %8.3f%s\n", speeds[k], eig,
                    md->damped_frequency_hz, md->natural_frequency_hz, md->damping_ratio,
                    g->yaw_rate_gain_per_s,
                    g->lateral_acceleration_gain_mps2_per_rad / (MPS2_PER_G * RAD2DEG), ss,
                    md->stable ? "" : "  UNSTABLE");
        }
        double worst = 0.0;
        for (size_t k = 0; k < n; k++)
            worst = fmax(worst, rows[k].check);
        fprintf(f, "\nf_d damped frequency, f_n natural frequency, zeta damping ratio (nan: no "
                   "oscillation possible, unstable);\nSS steering sensitivity per steering-wheel "
                   "angle. Closed form vs GSL eigenvalues: max rel. difference %.1e\n",
                worst);
    }
    kcs_design_free(d);
    return out_close(&o, 1);
}
