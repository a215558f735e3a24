/* SPDX-License-Identifier: MIT */
/* kcsteer: the report's tyre section: each Magic Formula property file of the design, its
 * characteristic values and Fy, Mz and trail against slip angle at three loads. */
#include <math.h>
#include <stdio.h>

#include <kcsteer/design.h>
#include <kcsteer/tyre_mf.h>

#include "report_priv.h"

#define G_MPS2 9.80665
#define DEG_PER_RAD 57.29577951308232
#define TYRE_POINTS 61

static void tyre_table(rdoc *d, const kcs_tyre_mf *t, const double fz[3])
{
    static const char *const head[] = {"quantity (per tyre)", "light", "static", "heavy"};
    rdoc_table_begin(d, 4, head);
    char c[4][32];
    const char *cells[4] = {c[0], c[1], c[2], c[3]};
    for (int row = 0; row < 6; row++) {
        static const char *const label[] = {"wheel load Fz (N)", "cornering stiffness (N/deg)",
                                            "camber stiffness (N/deg)", "peak friction mu_y",
                                            "trail at zero slip (mm)", "slip stiffness Kxk (N)"};
        snprintf(c[0], sizeof c[0], "%s", label[row]);
        for (int i = 0; i < 3; i++) {
            const double v[] = {fz[i],
                                kcs_tyre_mf_cornering_stiffness(t, fz[i], 0.0, NULL) / DEG_PER_RAD,
                                kcs_tyre_mf_camber_stiffness(t, fz[i]) / DEG_PER_RAD,
                                kcs_tyre_mf_peak_mu(t, fz[i]), 1e3 * kcs_tyre_mf_trail0(t, fz[i]),
                                kcs_tyre_mf_slip_stiffness(t, fz[i])};
            rfmt(c[i + 1], sizeof c[i + 1], v[row], 4);
        }
        rdoc_table_row(d, cells);
    }
    rdoc_table_end(d);
}

static void tyre_axle(rdoc *d, const kcs_design *design, int rear)
{
    const kcs_tyre_mf *t = kcs_design_tyre_mf(design, rear);
    const kcs_vehicle *v = kcs_design_vehicle(design);
    const char *axle = rear ? "rear" : "front";
    const double L = v->a_m + v->b_m;
    const double fz0 = 0.5 * v->mass_kg * G_MPS2 * (rear ? v->a_m : v->b_m) / L;
    const double fz[3] = {0.5 * fz0, fz0, 1.5 * fz0};
    rdoc_heading(d, 3, rear ? "tyre-rear" : "tyre-front", "%s tyre: `%s`", rear ? "Rear" : "Front",
                 kcs_design_tyre_file(design, rear));
    rdoc_para(d, "%s, evaluated as written (ISO axes, no side mirroring). The model takes the "
                 "cornering stiffness, camber stiffness and trail at the static wheel load "
                 "(%.0f N) and the peak friction and curve shape for the limit.",
              kcs_tyre_mf_version(t) == KCS_MF_61 ? "MF 6.1" : "MF 5.2", fz0);
    tyre_table(d, t, fz);
    static double a[TYRE_POINTS], fy[3][TYRE_POINTS], mz[3][TYRE_POINTS], tr[3][TYRE_POINTS];
    for (int k = 0; k < TYRE_POINTS; k++) {
        a[k] = 15.0 * k / (TYRE_POINTS - 1);
        for (int i = 0; i < 3; i++) {
            fy[i][k] = -kcs_tyre_mf_fy(t, fz[i], a[k] / DEG_PER_RAD, 0.0);
            mz[i][k] = kcs_tyre_mf_mz(t, fz[i], a[k] / DEG_PER_RAD, 0.0, &tr[i][k], NULL);
            tr[i][k] *= 1e3;
        }
    }
    char lab[3][48], id[32], title[96];
    for (int i = 0; i < 3; i++)
        snprintf(lab[i], sizeof lab[i], "Fz %.0f N", fz[i]);
    const double *ys[3][3] = {{fy[0], fy[1], fy[2]}, {mz[0], mz[1], mz[2]}, {tr[0], tr[1], tr[2]}};
    static const char *const what[3] = {"fy", "mz", "trail"};
    static const char *const ylabel[3] = {"lateral force -Fy (N)", "aligning moment Mz (N*m)",
                                          "pneumatic trail t (mm)"};
    static const char *const cap[3] = {
        "Lateral force against slip angle at three loads, zero camber (-Fy: toward the turn "
        "for a positive slip angle).",
        "Aligning moment against slip angle: it peaks and falls well before the lateral force "
        "does, which is what lightens the steering near the limit.",
        "Pneumatic trail against slip angle: largest at zero slip, falling as the contact patch "
        "slides from its rear."};
    for (int f = 0; f < 3; f++) {
        snprintf(id, sizeof id, "tyre-%s-%s", axle, what[f]);
        snprintf(title, sizeof title, "%s tyre: %s vs slip angle", rear ? "Rear" : "Front",
                 f == 0 ? "Fy" : f == 1 ? "Mz" : "trail");
        kcs_plot p = {.title = title, .xlabel = "slip angle (deg)", .ylabel = ylabel[f],
                      .zero_y = 1, .n_series = 3,
                      .series = {{lab[0], a, ys[f][0], TYRE_POINTS, KCS_PLOT_DASHED},
                                 {lab[1], a, ys[f][1], TYRE_POINTS, KCS_PLOT_LINE},
                                 {lab[2], a, ys[f][2], TYRE_POINTS, KCS_PLOT_LINE}}};
        rdoc_figure(d, id, &p, cap[f]);
    }
}

/* The design's own tyre (no property file) per tyre at load @p fz, slip @p a (rad): the
 * linear C(Fz) a, or the saturating curve of docs/design-format.md (magic_formula). */
static double simple_fy(const kcs_axle *ax, double fz, double fz0, double a)
{
    double c = ax->stiffness_model == KCS_STIFFNESS_AXLE ? 0.5 * ax->axle_cornering_stiffness_n_per_rad
               : ax->stiffness_model == KCS_STIFFNESS_TYRE
                   ? ax->tyre_cornering_stiffness_n_per_rad
                   : ax->cornering_c1_per_rad * fz + ax->cornering_c2_per_rad_n * fz * fz;
    const kcs_magic_formula *mf = &ax->magic_formula;
    if (!mf->enabled || !(mf->peak_friction > 0.0))
        return c * a;
    /* As the sweep takes them: no nominal load given is the static wheel load, no shape 1.3. */
    const double fzn = mf->nominal_load_n > 0.0 ? mf->nominal_load_n : fz0;
    const double C = mf->shape > 0.0 ? mf->shape : 1.3;
    double mu = mf->peak_friction * (1.0 + mf->friction_load_sensitivity * (fz - fzn) / fzn);
    double D = mu * fz, B = c / (C * D), x = B * a;
    return D * sin(C * atan(x - mf->curvature * (x - atan(x))));
}

/* Lateral force and trail of both axles' tyres against slip at three loads. */
static void simple_tyres(rdoc *d, const kcs_vehicle *v)
{
    const double L = v->a_m + v->b_m;
    int mf = v->front.magic_formula.enabled || v->rear.magic_formula.enabled;
    const double amax = mf ? 15.0 : 6.0;
    static double a[TYRE_POINTS], fy[2][3][TYRE_POINTS], tr[2][TYRE_POINTS];
    char lab[2][3][64], tlab[2][64];
    kcs_plot f = {.title = "Tyre lateral force vs slip angle", .xlabel = "slip angle (deg)",
                  .ylabel = "lateral force per tyre Fy (N)", .zero_y = 1};
    kcs_plot t = {.title = "Tyre pneumatic trail vs slip angle", .xlabel = "slip angle (deg)",
                  .ylabel = "pneumatic trail t (mm)", .zero_y = 1};
    for (int k = 0; k < TYRE_POINTS; k++)
        a[k] = amax * k / (TYRE_POINTS - 1);
    for (int rear = 0; rear < 2; rear++) {
        const kcs_axle *ax = rear ? &v->rear : &v->front;
        const double fz0 = 0.5 * v->mass_kg * G_MPS2 * (rear ? v->a_m : v->b_m) / L;
        for (int i = 0; i < 3; i++) {
            double fz = fz0 * (0.5 + 0.5 * i);
            for (int k = 0; k < TYRE_POINTS; k++)
                fy[rear][i][k] = simple_fy(ax, fz, fz0, a[k] / DEG_PER_RAD);
            snprintf(lab[rear][i], sizeof lab[rear][i], "%s, Fz %.0f N", rear ? "rear" : "front", fz);
            f.series[f.n_series++] = (kcs_plot_series){lab[rear][i], a, fy[rear][i], TYRE_POINTS,
                                                       (rear ? KCS_PLOT_DASHED : KCS_PLOT_LINE) |
                                                           KCS_PLOT_COLOUR(i)};
        }
        for (int k = 0; k < TYRE_POINTS; k++)
            tr[rear][k] = 1e3 * ax->pneumatic_trail_m;
        snprintf(tlab[rear], sizeof tlab[rear], "%s, every load", rear ? "rear" : "front");
        t.series[t.n_series++] = (kcs_plot_series){tlab[rear], a, tr[rear], TYRE_POINTS,
                                                   rear ? KCS_PLOT_DASHED : KCS_PLOT_LINE};
    }
    rdoc_heading(d, 2, "tyres", "Tyres");
    rdoc_para(d, "The design's own tyre description (no property file): per tyre, at half, once "
                 "and one and a half times each axle's static wheel load. %s",
              mf ? "The saturating curve (`magic_formula`) where the design gives one, else the "
                   "linear cornering stiffness C(Fz) times the slip angle."
                 : "Linear: the cornering stiffness C(Fz) times the slip angle, so the force "
                   "does not saturate (the design has no `magic_formula`).");
    rdoc_figure(d, "tyre-fy", &f, "Lateral force per tyre against slip angle at three loads, "
                                  "front (solid) and rear (dashed).");
    rdoc_figure(d, "tyre-trail", &t, "Pneumatic trail against slip angle: the design's constant "
                                     "`pneumatic_trail` at every load and slip (the aligning "
                                     "moment is trail times force); a property file gives a "
                                     "trail that falls with slip.");
}

void kcs_report__tyres(rdoc *d, const kcs_design *design)
{
    const int front = kcs_design_tyre_mf(design, 0) != NULL;
    const int rear = kcs_design_tyre_mf(design, 1) != NULL;
    if (!front && !rear) {
        simple_tyres(d, kcs_design_vehicle(design));
        return;
    }
    rdoc_heading(d, 2, "tyres", "Tyres: Magic Formula property files");
    if (front)
        tyre_axle(d, design, 0);
    if (rear)
        tyre_axle(d, design, 1);
}
