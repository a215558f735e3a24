/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the report's front page (docs/report.md): the key figures a programme team
 * reads first, in programme units, one column per design; a figure that does not exist
 * for a design says "none" and why.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/metrics.h>
#include <kcsteer/steering.h>
#include <kcsteer/sweep.h>

#include "report_section_priv.h"

enum { KEY_K, KEY_SPEED, KEY_SENS, KEY_TORQUE, KEY_ROLL, KEY_FREQ, KEY_DAMP, KEY_LIMIT, N_KEYS };

/* The metric of each row (its name from the report's one name table), the unit shown. */
static const struct { const char *metric, *suffix, *unit; } key_rows[N_KEYS] = {
    [KEY_K] = {"K_deg_per_g", "", "deg/g"},
    [KEY_SPEED] = {NULL, "characteristic or critical speed", "km/h"},
    [KEY_SENS] = {"steering_sensitivity_0g_g_per_100deg", "", "g/100 deg"},
    [KEY_TORQUE] = {"torque_gradient_0g_Nm_per_g", "", "N*m/g"},
    [KEY_ROLL] = {"roll_gradient_deg_per_g", "", "deg/g"},
    [KEY_FREQ] = {"yaw_natural_frequency_hz", " at 100 km/h", "Hz"},
    [KEY_DAMP] = {"yaw_damping_ratio", " at 100 km/h", "1"},
    [KEY_LIMIT] = {"limit_ay_g", " at 100 km/h", "g"},
};

typedef struct key_cells {
    char cell[N_KEYS][300];
} key_cells;

/* Metric @p name of @p v into @p cell; "none (WHY)" when it does not exist. */
static void metric_cell(char *cell, size_t size, const kcs_vehicle *v, const char *name,
                        const char *why_none)
{
    const kcs_metric *m;
    double x = NAN;
    kcs_error e = {0};
    if (kcs_metric_lookup(&m, name, &e) != KCS_OK || kcs_metric_eval(&x, m, v, NULL, &e) != KCS_OK) {
        snprintf(cell, size, "none (%.200s)", e.message);
        return;
    }
    if (!isfinite(x)) {
        snprintf(cell, size, "none (%s)", why_none);
        return;
    }
    rfmt(cell, size, x, 4);
}

/* The limit of the ISO 4138 constant-speed test at 100 km/h and the axle that ends it
 * (the limit_ay_g and limit_axle metrics), or why the test has none. */
static void limit_cell(char *cell, size_t size, const kcs_vehicle *v)
{
    kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
    o.test = KCS_TEST_CONSTANT_SPEED;
    o.speed_mps = 100.0 / KMH;
    size_t cap = kcs_sweep_capacity(v, &o);
    kcs_sweep_point *pts = cap ? malloc(cap * sizeof *pts) : NULL;
    kcs_sweep_summary sum;
    kcs_error e = {0};
    if (!pts) {
        snprintf(cell, size, "none (out of memory)");
        return;
    }
    int rc = kcs_sweep_compute(pts, cap, &sum, v, &o, &e);
    free(pts);
    if (rc != KCS_OK)
        snprintf(cell, size, "none (%.200s)", e.message);
    else if (sum.stop == KCS_SWEEP_STOP_SATURATION && sum.limiting_axle >= 0)
        snprintf(cell, size, "%.4g: the %s axle saturates first (%s)", sum.limit_ay_mps2 / G,
                 sum.limiting_axle ? "rear" : "front",
                 sum.limiting_axle ? "spin, limit oversteer" : "plough, limit understeer");
    else if (sum.stop == KCS_SWEEP_STOP_AY_MAX && !kcs_sweep_saturating(v))
        snprintf(cell, size, "none (linear tyres: no axle saturates)");
    else if (sum.stop == KCS_SWEEP_STOP_AY_MAX)
        snprintf(cell, size, "none (no axle saturates up to %.3g g)", sum.ay_max_mps2 / G);
    else
        snprintf(cell, size, "none (%.200s)", sum.message);
}

static void key_cells_of(key_cells *out, const kcs_vehicle *v)
{
    kcs_budget b;
    kcs_error e = {0};
    if (kcs_budget_compute(&b, v, 0.0, &e) != KCS_OK) {
        for (int i = 0; i < N_KEYS; i++)
            snprintf(out->cell[i], sizeof out->cell[i], "none (the budget: %.200s)", e.message);
        return;
    }
    double k = b.k_rad_per_mps2 * DEG_PER_G;
    char num[32];
    snprintf(out->cell[KEY_K], sizeof out->cell[KEY_K], "%s (%s)", rfmt(num, sizeof num, k, 4),
             k > 0 ? "understeer" : k < 0 ? "oversteer" : "neutral steer");
    if (isfinite(b.characteristic_speed_mps))
        snprintf(out->cell[KEY_SPEED], sizeof out->cell[KEY_SPEED], "%.4g (characteristic)",
                 b.characteristic_speed_mps * KMH);
    else if (isfinite(b.critical_speed_mps))
        snprintf(out->cell[KEY_SPEED], sizeof out->cell[KEY_SPEED], "%.4g (critical: unstable above)",
                 b.critical_speed_mps * KMH);
    else
        snprintf(out->cell[KEY_SPEED], sizeof out->cell[KEY_SPEED], "none (neutral steer: K = 0)");
    int ratio = kcs_steering_ratio(&v->steering) > 0.0;
    for (int i = KEY_SENS; i <= KEY_TORQUE; i++) {
        if (ratio)
            metric_cell(out->cell[i], sizeof out->cell[i], v, key_rows[i].metric, "not defined");
        else
            snprintf(out->cell[i], sizeof out->cell[i], "none (no steering ratio in the design)");
    }
    metric_cell(out->cell[KEY_ROLL], sizeof out->cell[KEY_ROLL], v, key_rows[KEY_ROLL].metric,
                "not defined");
    if (strcmp(out->cell[KEY_ROLL], "0") == 0) /* the metric's 0: neither given nor derivable */
        snprintf(out->cell[KEY_ROLL], sizeof out->cell[KEY_ROLL],
                 "none (no roll gradient or roll stiffness in the design)");
    const char *unstable = "the 2-DOF model is unstable at 100 km/h";
    metric_cell(out->cell[KEY_FREQ], sizeof out->cell[KEY_FREQ], v, key_rows[KEY_FREQ].metric, unstable);
    metric_cell(out->cell[KEY_DAMP], sizeof out->cell[KEY_DAMP], v, key_rows[KEY_DAMP].metric, unstable);
    limit_cell(out->cell[KEY_LIMIT], sizeof out->cell[KEY_LIMIT], v);
}

void kcs_report__key_figures(rep *r, size_t n, const kcs_vehicle *const *v,
                             const char *const *names)
{
    rdoc *d = &r->doc;
    if (rdoc_stopped(d))
        return;
    rdoc_heading(d, 2, "key-figures", "Key figures");
    rdoc_para(d, "K and the characteristic or critical speed from the linear budget at 0 g; "
                 "steering sensitivity and torque gradient quasi-static on centre at 100 km/h "
                 "(docs/oncentre.md); the yaw mode of the 2-DOF model and the limit of the "
                 "ISO 4138 constant-speed test at 100 km/h. The sections below have the detail.");
    if (n > KCS_REPORT_MAX_COLS - 2)
        n = KCS_REPORT_MAX_COLS - 2;
    key_cells *c = malloc(n * sizeof *c);
    if (!c) {
        d->status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
        return;
    }
    for (size_t j = 0; j < n; j++)
        key_cells_of(&c[j], v[j]);
    const char *hdr[KCS_REPORT_MAX_COLS] = {"figure", "unit"};
    for (size_t j = 0; j < n; j++)
        hdr[2 + j] = n == 1 ? "value" : names[j];
    rdoc_table_begin(d, (int)n + 2, hdr);
    for (int i = 0; i < N_KEYS; i++) {
        char label[96];
        if (key_rows[i].metric)
            snprintf(label, sizeof label, "%s%s", kcs_report__metric_label(key_rows[i].metric),
                     key_rows[i].suffix);
        else
            snprintf(label, sizeof label, "%s", key_rows[i].suffix);
        const char *row[KCS_REPORT_MAX_COLS] = {label, key_rows[i].unit};
        for (size_t j = 0; j < n; j++)
            row[2 + j] = c[j].cell[i];
        rdoc_table_row(d, row);
    }
    rdoc_table_end(d);
    free(c);
}
