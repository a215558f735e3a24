/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the report's traction section (docs/traction.md, docs/report.md): the traction
 * rows of the budget under power and braking, K against ax at fixed ay, and the g-g
 * diagram. Only for a design with a drive layout or a brake balance.
 */
#include <math.h>
#include <stdio.h>

#include <kcsteer/reconcile.h>
#include <kcsteer/steering.h>
#include <kcsteer/sweep.h>
#include <kcsteer/traction.h>

#include "report_priv.h"

#define U_DEG_G (KCS_DEG_PER_RAD * KCS_G_MPS2)
#define KAX_N 51   /* -0.5 g to 0.5 g in 0.02 g */
#define GG_N 72

#define ROWS_AX 3  /* +0.2 g, -0.2 g and the report's --ax */

static void rows_table(rdoc *d, const kcs_vehicle *v, const double ax[ROWS_AX], int n)
{
    kcs_budget b[ROWS_AX];
    kcs_reconcile rc[ROWS_AX];
    int ok[ROWS_AX] = {0, 0, 0};
    char hd[2 * ROWS_AX][64], cells[1 + 2 * ROWS_AX][64];
    for (int k = 0; k < n; k++) {
        kcs_error e;
        ok[k] = kcs_reconcile_budget_ax(&b[k], v, 0.0, ax[k], KCS_REFERENCE_SPEED_MPS, &e) == KCS_OK &&
                kcs_reconcile_budget(&rc[k], v, &b[k], KCS_RECONCILE_TRACTION_RADIUS_M, &e) == KCS_OK;
        if (!ok[k])
            rdoc_callout(d, "note", "At ax = %.2f g the budget has no result: %s", ax[k] / KCS_G_MPS2,
                         e.message);
    }
    const char *head[1 + 2 * ROWS_AX] = {"row (deg/g)"};
    for (int k = 0; k < n; k++) {
        snprintf(hd[2 * k], sizeof hd[0], "front at %+.2f g", ax[k] / KCS_G_MPS2);
        snprintf(hd[2 * k + 1], sizeof hd[0], "rear at %+.2f g", ax[k] / KCS_G_MPS2);
        head[1 + 2 * k] = hd[2 * k];
        head[2 + 2 * k] = hd[2 * k + 1];
    }
    const int cols = 1 + 2 * n;
    rdoc_table_begin(d, cols, head);
    int nr = 0; /* the torque-steer row where any column has it */
    for (int k = 0; k < n; k++)
        if (kcs_traction_row_count(v, ax[k]) > nr)
            nr = kcs_traction_row_count(v, ax[k]);
    for (int r = 0; r <= nr + 1; r++) {
        const char *cell[1 + 2 * ROWS_AX];
        if (r < nr) /* in words; `kcsteer budget --ax` keeps the keys */
            kcs_report__key_label(cells[0], sizeof cells[0], kcs_traction_row_name((kcs_traction_row)r));
        else
            snprintf(cells[0], sizeof cells[0], "%s",
                     r == nr ? "Df, Dr (all rows)" : "reconciliation residual");
        cell[0] = cells[0];
        for (int k = 0; k < n; k++) {
            double f = NAN, rr = NAN;
            if (ok[k] && r < nr) {
                f = b[k].traction_front[r] * U_DEG_G;
                rr = b[k].traction_rear[r] * U_DEG_G;
            } else if (ok[k] && r == nr) {
                f = b[k].df_rad_per_mps2 * U_DEG_G;
                rr = b[k].dr_rad_per_mps2 * U_DEG_G;
            } else if (ok[k]) {
                f = rc[k].residual_df;
                rr = rc[k].residual_dr;
            }
            rfmt(cells[1 + 2 * k], sizeof cells[1 + 2 * k], f, 4);
            rfmt(cells[2 + 2 * k], sizeof cells[2 + 2 * k], rr, 4);
            cell[1 + 2 * k] = cells[1 + 2 * k];
            cell[2 + 2 * k] = cells[2 + 2 * k];
        }
        rdoc_table_row(d, cell);
    }
    rdoc_table_end(d);
}

static void k_vs_ax(rdoc *d, const kcs_vehicle *v)
{
    static const double ays[2] = {0.0, 0.3};
    double x[KAX_N], y[2][KAX_N];
    for (int i = 0; i < KAX_N; i++) {
        x[i] = -0.5 + 0.02 * i;
        for (int s = 0; s < 2; s++) {
            kcs_budget b;
            y[s][i] = kcs_budget_compute_ax(&b, v, ays[s] * KCS_G_MPS2, x[i] * KCS_G_MPS2,
                                            KCS_REFERENCE_SPEED_MPS, NULL) == KCS_OK
                          ? b.k_rad_per_mps2 * U_DEG_G
                          : (double)NAN;
        }
    }
    kcs_plot p = {.title = "Understeer gradient against longitudinal acceleration",
                  .xlabel = "longitudinal acceleration ax (g; < 0 braking)",
                  .ylabel = "understeer gradient K (deg/g)", .zero_y = 1, .n_series = 2,
                  .series = {{"at 0 g", x, y[0], KAX_N, KCS_PLOT_LINE},
                             {"at 0.3 g", x, y[1], KAX_N, KCS_PLOT_DASHED}}};
    rdoc_figure(d, "traction-k-vs-ax", &p,
                "The budget's K at fixed ay while driving (ax > 0) or braking (ax < 0): the "
                "curve ends where an axle can no longer transmit its force.");
}

static void gg_chart(rdoc *d, const kcs_vehicle *v, double ax_extra)
{
    kcs_gg_point pts[GG_N];
    kcs_error e;
    if (kcs_gg_compute(pts, GG_N, v, &e) != KCS_OK) {
        rdoc_callout(d, "note", "No g-g diagram: %s", e.message);
        return;
    }
    double ax[GG_N + 1], ay[GG_N + 1];
    for (int k = 0; k <= GG_N; k++) { /* closed: the first point again */
        ax[k] = pts[k % GG_N].ax_mps2 / KCS_G_MPS2;
        ay[k] = pts[k % GG_N].ay_mps2 / KCS_G_MPS2;
    }
    kcs_plot p = {.title = "g-g diagram (friction ellipses of the four wheels)",
                  .xlabel = "longitudinal acceleration ax (g)",
                  .ylabel = "lateral acceleration ay (g)", .equal_xy = 1, .n_series = 1,
                  .series = {{"envelope", ax, ay, GG_N + 1, KCS_PLOT_LINE}}};
    rdoc_figure(d, "traction-gg", &p,
                "The largest combined acceleration in each direction with every wheel inside "
                "its friction ellipse; gaps are directions the design cannot analyse "
                "(power without drive:, braking without brakes:).");
    double lim[3];
    int axle[3];
    const double at[3] = {0.2, -0.2, ax_extra / KCS_G_MPS2};
    for (int k = 0; k < (ax_extra != 0.0 ? 3 : 2); k++)
        if (kcs_gg_limit_ay(&lim[k], &axle[k], v, at[k] * KCS_G_MPS2, NULL) == KCS_OK)
            rdoc_list_item(d, "at ax = %+.3g g the limit ay is %.3f g: the %s axle saturates "
                              "first (%s)", at[k], lim[k] / KCS_G_MPS2, axle[k] ? "rear" : "front",
                           axle[k] ? "spin, limit oversteer" : "plough, limit understeer");
    rdoc_list_end(d);
}

void kcs_report__traction(rdoc *d, const kcs_vehicle *v, double ax_extra)
{
    const int power = v->drive.layout != KCS_DRIVE_NONE, brakes = v->drive.brake_front_share > 0.0;
    if ((!power && !brakes) || rdoc_stopped(d))
        return;
    rdoc_heading(d, 2, "traction", "Traction and braking in the turn");
    rdoc_para(d, "Drive `%s`%s. The budget at a longitudinal acceleration adds four rows per "
                 "axle (docs/traction.md): the longitudinal load transfer through C(Fz), the "
                 "loss of cornering stiffness with the longitudinal force (%s), the tractive "
                 "force on the displaced contact patch, and its lateral component on the "
                 "steered wheels%s. Each is reconciled against the numerical steady-state solve.",
              kcs_drive_layout_name(v->drive.layout), brakes ? ", brake balance given" : "",
              v->front.tyre_mf || v->rear.tyre_mf
                  ? "the Magic Formula's combined-slip functions for a tyre property file, "
                    "the friction ellipse otherwise"
                  : "the friction ellipse",
              v->drive.shaft_length_left_m > 0.0 ? "; with the driveshafts given, a fifth front row: "
                                          "the torque steer under power"
                                        : "");
    double ax[ROWS_AX];
    int n = 0;
    if (power)
        ax[n++] = 0.2 * KCS_G_MPS2;
    if (brakes)
        ax[n++] = -0.2 * KCS_G_MPS2;
    if (ax_extra != 0.0 && fabs(ax_extra - 0.2 * KCS_G_MPS2) > 1e-12 &&
        fabs(ax_extra + 0.2 * KCS_G_MPS2) > 1e-12)
        ax[n++] = ax_extra; /* kcsteer report --ax */
    rows_table(d, v, ax, n);
    k_vs_ax(d, v);
    gg_chart(d, v, ax_extra);
}
