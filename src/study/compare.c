/* SPDX-License-Identifier: MIT */
/*
 * Side-by-side comparison of vehicles: budget rows, Df, Dr, K and the metric registry
 * (include/kcsteer/compare.h, docs/compare.md).
 *
 * Budget rows are converted from rad/(m/s^2) to deg/g (x 180/pi x g); metrics come in
 * their names' units from kcs_metric__eval_set(), which gives what kcs_metric_eval()
 * gives, NaN for a metric that does not exist or fails for that vehicle.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/budget.h>
#include <kcsteer/compare.h>
#include <kcsteer/steering.h>
#include <kcsteer/units.h>

#include "../base/base.h"
#include "metrics_priv.h"

#define DEG_PER_G (KCS_DEG_PER_RAD * KCS_G_MPS2) /* rad/(m/s^2) -> deg/g */

void kcs_compare_result_dispose(kcs_compare_result *r)
{
    if (!r)
        return;
    free(r->rows);
    free(r->storage);
    memset(r, 0, sizeof *r);
}

int kcs_compare_compute(kcs_compare_result *out, const kcs_vehicle *const *v, size_t n,
                        const kcs_compare_options *opt, kcs_error *err)
{
    static const kcs_compare_options defaults = KCS_COMPARE_OPTIONS_INIT;
    if (!out)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "compare: no result given");
    memset(out, 0, sizeof *out);
    if (!opt)
        opt = &defaults;
    if (!v || n < 2)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "compare: at least two vehicles are needed");
    for (size_t i = 0; i < n; i++)
        if (!v[i])
            return kcs_error_set(err, KCS_EINVAL, NOLOC, "compare: vehicle %zu is NULL", i + 1);
    if (opt->version != KCS_COMPARE_OPTIONS_VERSION)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "compare: options version %d, expected %d",
                             opt->version, KCS_COMPARE_OPTIONS_VERSION);
    if (!(opt->ay_mps2 >= 0.0 && opt->ay_mps2 < HUGE_VAL) ||
        !(opt->speed_mps >= 0.0 && opt->speed_mps < HUGE_VAL))
        return kcs_error_set(err, KCS_EINVAL, NOLOC,
                             "compare: ay and speed must be >= 0 and finite");
    const double speed = opt->speed_mps > 0.0 ? opt->speed_mps : KCS_REFERENCE_SPEED_MPS;
    const size_t n_metrics = kcs_metric_count();
    const size_t n_rows = 2 * (size_t)KCS_ROW_COUNT + 3 + n_metrics;
    out->rows = calloc(n_rows, sizeof *out->rows);
    out->storage = malloc(2 * n_rows * n * sizeof *out->storage);
    const kcs_metric **ms = malloc(n_metrics * sizeof *ms);
    double *mv = malloc(n_metrics * sizeof *mv);
    if (!out->rows || !out->storage || !ms || !mv) {
        free(ms);
        free(mv);
        kcs_compare_result_dispose(out);
        return kcs_error_set(err, KCS_ENOMEM, NOLOC, "compare: out of memory");
    }
    out->n_vehicles = n;
    out->n_rows = n_rows;
    out->ay_mps2 = opt->ay_mps2;
    out->speed_mps = speed;
    for (size_t r = 0; r < n_rows; r++) {
        kcs_compare_row *row = &out->rows[r];
        row->values = out->storage + 2 * r * n;
        row->diffs = row->values + n;
        row->unit = "deg/g";
        if (r < 2 * (size_t)KCS_ROW_COUNT) {
            int rear = r >= (size_t)KCS_ROW_COUNT;
            row->kind = rear ? KCS_COMPARE_REAR_ROW : KCS_COMPARE_FRONT_ROW;
            snprintf(row->name, sizeof row->name, "%s.%s", rear ? "rear" : "front",
                     kcs_budget_row_name((kcs_budget_row)(r % KCS_ROW_COUNT)));
        } else if (r < 2 * (size_t)KCS_ROW_COUNT + 3) {
            static const char *const totals[] = {"Df", "Dr", "K"};
            row->kind = KCS_COMPARE_TOTAL;
            snprintf(row->name, sizeof row->name, "%s", totals[r - 2 * KCS_ROW_COUNT]);
        } else {
            size_t m = r - 2 * KCS_ROW_COUNT - 3;
            ms[m] = kcs_metric_at(m);
            row->kind = KCS_COMPARE_METRIC;
            row->metric = ms[m];
            row->unit = ms[m]->unit;
            snprintf(row->name, sizeof row->name, "%s", ms[m]->name);
        }
    }
    const kcs_metric_args args = {.ay_mps2 = opt->ay_mps2, .speed_mps = speed};
    int rc = KCS_OK;
    for (size_t i = 0; i < n && rc == KCS_OK; i++) {
        kcs_budget b;
        rc = kcs_budget_compute_at(&b, v[i], opt->ay_mps2, speed, err);
        if (rc != KCS_OK) {
            if (err && !err->note[0])
                kcs_error_note(err, NOLOC, "in vehicle %zu of the comparison", i + 1);
            break;
        }
        size_t r = 0;
        for (int k = 0; k < KCS_ROW_COUNT; k++)
            out->rows[r++].values[i] = b.front[k] * DEG_PER_G;
        for (int k = 0; k < KCS_ROW_COUNT; k++)
            out->rows[r++].values[i] = b.rear[k] * DEG_PER_G;
        out->rows[r++].values[i] = b.df_rad_per_mps2 * DEG_PER_G;
        out->rows[r++].values[i] = b.dr_rad_per_mps2 * DEG_PER_G;
        out->rows[r++].values[i] = b.k_rad_per_mps2 * DEG_PER_G;
        kcs_metric__eval_set(mv, ms, n_metrics, v[i], &args, NULL);
        for (size_t m = 0; m < n_metrics; m++)
            out->rows[r++].values[i] = mv[m];
    }
    free(ms);
    free(mv);
    if (rc != KCS_OK) {
        kcs_compare_result_dispose(out);
        return rc;
    }
    for (size_t r = 0; r < n_rows; r++)
        for (size_t i = 0; i < n; i++) {
            double a = out->rows[r].values[0], x = out->rows[r].values[i];
            out->rows[r].diffs[i] = isfinite(a) && isfinite(x) ? x - a : (double)NAN;
        }
    return KCS_OK;
}
