/* SPDX-License-Identifier: MIT */
/* kcsteer: buildable values (include/kcsteer/target_grid.h). */
#include <math.h>
#include <string.h>

#include <kcsteer/target_grid.h>

#include "../base/base.h"

/* The grid points of @p p below and above @p x, within the bounds. */
static void neighbours(const kcs_spec_param *p, double x, double *lo, double *hi)
{
    if (p->n_values) {
        *lo = p->values[0];
        *hi = p->values[p->n_values - 1];
        for (size_t k = 0; k < p->n_values; k++) {
            if (p->values[k] <= x)
                *lo = p->values[k];
            if (p->values[k] >= x) {
                *hi = p->values[k];
                break;
            }
        }
        return;
    }
    *lo = floor(x / p->step) * p->step;
    *hi = ceil(x / p->step) * p->step;
    /* Whole multiples only; keep inside the bounds. */
    if (*lo < p->lower)
        *lo = *hi;
    if (*hi > p->upper)
        *hi = *lo;
}

/* A target's tolerance in the quantity it constrains (q = K/L for a speed). */
static double q_tolerance(const kcs_spec_target *t, double q)
{
    if (isfinite(t->q_min) && isfinite(t->q_max) && t->q_max > t->q_min)
        return 0.5 * (t->q_max - t->q_min);
    const double lim = isfinite(t->q_min) ? t->q_min : t->q_max;
    return fmax(0.05 * fmax(fabs(lim), fabs(q)), 1e-12);
}

/* Evaluate @p x: the worst normalised miss (<= 0: every target met) and the change. */
static int score(const kcs_spec *spec, kcs_vehicle *v, const double *x, double *miss,
                 double *change, kcs_error *err)
{
    *change = 0.0;
    for (size_t i = 0; i < spec->n_free; i++) {
        const kcs_spec_param *p = &spec->free[i];
        kcs_vehicle_field_set(v, &p->field, x[i]);
        const double d = (x[i] - p->base) / (p->upper - p->lower);
        *change += d * d;
    }
    *miss = -HUGE_VAL;
    for (size_t j = 0; j < spec->n_targets; j++) {
        const kcs_spec_target *t = &spec->targets[j];
        double q;
        int rc = kcs_spec_target_eval(&q, NULL, t, v, err);
        if (rc)
            return rc;
        const double tol = q_tolerance(t, q);
        const double m = fmax(t->q_min - q, q - t->q_max) / tol; /* > 0: missed */
        *miss = fmax(*miss, m);
    }
    return KCS_OK;
}

int kcs_target_round(kcs_grid_result *out, const kcs_spec *spec, const double *x, kcs_error *err)
{
    memset(out, 0, sizeof *out);
    size_t grid[KCS_SPEC_MAX_FREE];
    double lo[KCS_SPEC_MAX_FREE], hi[KCS_SPEC_MAX_FREE];
    for (size_t i = 0; i < spec->n_free; i++) {
        out->x[i] = x[i];
        const kcs_spec_param *p = &spec->free[i];
        if (p->step > 0.0 || p->n_values) {
            neighbours(p, x[i], &lo[out->n_grid], &hi[out->n_grid]);
            grid[out->n_grid++] = i;
        }
    }
    if (!out->n_grid)
        return KCS_OK;
    kcs_vehicle v = *kcs_design_vehicle(spec->base);
    const size_t both = out->n_grid < KCS_GRID_SEARCH_MAX ? out->n_grid : KCS_GRID_SEARCH_MAX;
    double best_miss = HUGE_VAL, best_change = HUGE_VAL, xx[KCS_SPEC_MAX_FREE];
    int have = 0;
    for (unsigned long c = 0; c < (1ul << both); c++) {
        memcpy(xx, x, spec->n_free * sizeof *xx);
        for (size_t g = 0; g < out->n_grid; g++) {
            const size_t i = grid[g];
            if (g < both)
                xx[i] = (c >> g) & 1u ? hi[g] : lo[g];
            else
                xx[i] = x[i] - lo[g] <= hi[g] - x[i] ? lo[g] : hi[g];
        }
        double miss, change;
        int rc = score(spec, &v, xx, &miss, &change, err);
        if (rc)
            return rc;
        out->tried++;
        const int met = miss <= 0.0, best_met = best_miss <= 0.0;
        if (!have || (met && (!best_met || change < best_change)) ||
            (!met && !best_met && miss < best_miss)) {
            have = 1;
            best_miss = miss;
            best_change = change;
            memcpy(out->x, xx, spec->n_free * sizeof *xx);
        }
    }
    /* The smallest margin of the chosen design, in the metric's unit. */
    for (size_t i = 0; i < spec->n_free; i++)
        kcs_vehicle_field_set(&v, &spec->free[i].field, out->x[i]);
    out->met = best_miss <= 0.0;
    out->worst_margin = HUGE_VAL;
    for (size_t j = 0; j < spec->n_targets; j++) {
        const kcs_spec_target *t = &spec->targets[j];
        double q, val;
        int rc = kcs_spec_target_eval(&q, &val, t, &v, err);
        if (rc)
            return rc;
        const int ok = q >= t->q_min && q <= t->q_max;
        double m = isfinite(val) ? fmin(val - t->min, t->max - val) : ok ? HUGE_VAL : -HUGE_VAL;
        if (!ok && m > 0.0) /* within the metric's limits but not q's: on the edge */
            m = -0.0;
        if (m < out->worst_margin || j == 0) {
            out->worst_margin = m;
            out->worst = j;
        }
    }
    return KCS_OK;
}
