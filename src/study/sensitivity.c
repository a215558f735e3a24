/* SPDX-License-Identifier: MIT */
/*
 * Parameter sensitivities: derivatives, elasticities and swings of named metrics
 * (include/kcsteer/sensitivity.h, docs/sensitivity.md).
 *
 * Finite differences on a private copy of the vehicle: one field at a time is set with
 * kcs_vehicle_field_set() and the metric set is evaluated with the budget and the
 * on-centre solve shared between metrics (kcs_metric__eval_set()). Central difference
 *   dM/dp = (M(p + h) - M(p - h)) / 2h,                   error O(h^2)
 * and where p -+ h would leave the field's valid range, the one-sided second-order form
 *   dM/dp = s (-3 M(p) + 4 M(p + s h) - M(p + 2 s h)) / 2h,  s = +-1, error O(h^2).
 * h = max(rel_step |p|, 1e-6 default units): relative for most fields, with an absolute
 * floor for a field whose value is 0 (a roll steer of 0 %, a zero pneumatic trail).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/metrics.h>
#include <kcsteer/sensitivity.h>
#include <kcsteer/steering.h>

#include "../base/base.h"
#include "metrics_priv.h"

/* Absolute floor of the step, in default units of the field. */
#define STEP_FLOOR_UNITS 1e-6
/* An open bound is approached to this fraction of the distance from the value. */
#define OPEN_BOUND_FRACTION 1e-6

static int is_on_centre(const kcs_metric *m)
{
    return strncmp(m->description, "on-centre", 9) == 0;
}

size_t kcs_sensitivity_default_metrics(const kcs_metric **out, size_t cap)
{
    static const char *const first[] = {"K_deg_per_g", "Df_deg_per_g", "Dr_deg_per_g",
                                        "characteristic_speed_mps", "critical_speed_mps"};
    size_t n = 0;
    for (size_t i = 0; i < sizeof first / sizeof first[0]; i++) {
        const kcs_metric *m;
        if (kcs_metric_lookup(&m, first[i], NULL) == KCS_OK) {
            if (n < cap)
                out[n] = m;
            n++;
        }
    }
    for (size_t i = 0; i < kcs_metric_count(); i++) {
        const kcs_metric *m = kcs_metric_at(i);
        if (is_on_centre(m)) {
            if (n < cap)
                out[n] = m;
            n++;
        }
    }
    return n;
}

static int in_range(const kcs_field_ref *f, double x)
{
    if (!isfinite(x))
        return 0;
    if (f->lo_open ? !(x > f->lo) : !(x >= f->lo))
        return 0;
    if (f->hi_open ? !(x < f->hi) : !(x <= f->hi))
        return 0;
    return 1;
}

/* Clip x into the valid range of f, approaching an open bound from the side of p. */
static double clip(const kcs_field_ref *f, double p, double x)
{
    if (x < f->lo || (f->lo_open && x <= f->lo))
        x = f->lo_open ? f->lo + (p - f->lo) * OPEN_BOUND_FRACTION : f->lo;
    if (x > f->hi || (f->hi_open && x >= f->hi))
        x = f->hi_open ? f->hi - (f->hi - p) * OPEN_BOUND_FRACTION : f->hi;
    return x;
}

static int same(double a, double b)
{
    return (isnan(a) && isnan(b)) || a == b;
}

static int is_registry_metric(const kcs_metric *m)
{
    return kcs_metric__known(m);
}

void kcs_sensitivity_result_dispose(kcs_sensitivity_result *r)
{
    if (!r)
        return;
    free(r->params);
    free(r->metrics);
    free(r->base);
    free(r->entries);
    free(r->inert);
    free(r->unset);
    memset(r, 0, sizeof *r);
}

const kcs_sensitivity_entry *kcs_sensitivity_at(const kcs_sensitivity_result *r, size_t param,
                                                size_t metric)
{
    if (!r || param >= r->n_params || metric >= r->n_metrics)
        return NULL;
    return &r->entries[param * r->n_metrics + metric];
}

int kcs_sensitivity_order(size_t *idx, const kcs_sensitivity_result *r, size_t metric)
{
    if (!idx || !r || metric >= r->n_metrics)
        return kcs_error_set(NULL, KCS_EINVAL, NOLOC, "metric index out of range");
    /* Insertion sort: stable, and the rows are a few dozen. */
    for (size_t i = 0; i < r->n_params; i++) {
        double key = fabs(r->entries[i * r->n_metrics + metric].swing);
        size_t j = i;
        while (j > 0) {
            double prev = fabs(r->entries[idx[j - 1] * r->n_metrics + metric].swing);
            int before = isnan(prev) ? !isnan(key) : (!isnan(key) && key > prev);
            if (!before)
                break;
            idx[j] = idx[j - 1];
            j--;
        }
        idx[j] = i;
    }
    return KCS_OK;
}

/* Evaluate the metrics with field f of w set to x; w is restored to p afterwards. */
static size_t eval_at(double *out, kcs_vehicle *w, const kcs_field_ref *f, double p, double x,
                      const kcs_metric *const *ms, size_t n, const kcs_metric_args *args)
{
    kcs_vehicle_field_set(w, f, x);
    size_t failed = kcs_metric__eval_set(out, ms, n, w, args, NULL);
    kcs_vehicle_field_set(w, f, p);
    return failed;
}

typedef struct work {
    kcs_vehicle *w;
    const kcs_metric **ms;
    size_t n;
    kcs_metric_args args;
    double *base;      /* [n] */
    double *buf;       /* [4 n]: the two difference points, M(lo), M(hi) */
    size_t base_failed;
    size_t failed;
} work;

/* Fill row @p row of @p out for parameter @p prm; returns 1 when the parameter is inert. */
static int one_param(kcs_sensitivity_result *out, size_t row, const kcs_sensitivity_param *prm,
                     work *k)
{
    const kcs_field_ref *f = &prm->field;
    const double p = prm->value, h = prm->step;
    size_t n = k->n;
    double *m1 = k->buf, *m2 = k->buf + n, *mlo = k->buf + 2 * n, *mhi = k->buf + 3 * n;
    size_t fails = 0;
    if (prm->one_sided == 0) {
        fails += eval_at(m1, k->w, f, p, p - h, k->ms, n, &k->args);
        fails += eval_at(m2, k->w, f, p, p + h, k->ms, n, &k->args);
    } else if (h > 0.0) {
        double s = prm->one_sided;
        fails += eval_at(m1, k->w, f, p, p + s * h, k->ms, n, &k->args);
        fails += eval_at(m2, k->w, f, p, p + 2.0 * s * h, k->ms, n, &k->args);
    } else {
        for (size_t j = 0; j < n; j++)
            m1[j] = m2[j] = NAN;
    }
    int has_range = prm->range != KCS_SENSITIVITY_RANGE_NONE;
    if (has_range && prm->lo != p)
        fails += eval_at(mlo, k->w, f, p, prm->lo, k->ms, n, &k->args);
    else
        memcpy(mlo, k->base, n * sizeof *mlo);
    if (has_range && prm->hi != p)
        fails += eval_at(mhi, k->w, f, p, prm->hi, k->ms, n, &k->args);
    else
        memcpy(mhi, k->base, n * sizeof *mhi);
    size_t expected = (has_range ? 4 : 2) * k->base_failed;
    k->failed += fails > expected ? fails - expected : 0;

    int inert = 1;
    for (size_t j = 0; j < n && inert; j++)
        inert = same(m1[j], k->base[j]) && same(m2[j], k->base[j]) &&
                same(mlo[j], k->base[j]) && same(mhi[j], k->base[j]);
    if (inert)
        return 1;
    kcs_sensitivity_entry *e = &out->entries[row * n];
    for (size_t j = 0; j < n; j++) {
        double d;
        if (prm->one_sided == 0)
            d = (m2[j] - m1[j]) / (2.0 * h);
        else if (h > 0.0)
            d = prm->one_sided * (-3.0 * k->base[j] + 4.0 * m1[j] - m2[j]) / (2.0 * h);
        else
            d = NAN;
        e[j].base = k->base[j];
        e[j].derivative = d;
        e[j].derivative_per_unit = d * f->default_scale;
        e[j].elasticity = (p != 0.0 && k->base[j] != 0.0 && isfinite(k->base[j]))
                              ? d * p / k->base[j] : (double)NAN;
        e[j].at_lo = has_range ? mlo[j] : (double)NAN;
        e[j].at_hi = has_range ? mhi[j] : (double)NAN;
        e[j].swing = has_range ? mhi[j] - mlo[j] : (double)NAN;
    }
    return 0;
}

/* The difference step and its direction for value p of field f. */
static void choose_step(kcs_sensitivity_param *prm, double rel_step)
{
    const kcs_field_ref *f = &prm->field;
    const double p = prm->value;
    double h = fmax(rel_step * fabs(p), STEP_FLOOR_UNITS * f->default_scale);
    for (int tries = 0; tries < 20; tries++, h *= 0.5) {
        if (in_range(f, p - h) && in_range(f, p + h)) {
            prm->step = h;
            prm->one_sided = 0;
            return;
        }
        if (in_range(f, p + 2.0 * h)) {
            prm->step = h;
            prm->one_sided = 1;
            return;
        }
        if (in_range(f, p - 2.0 * h)) {
            prm->step = h;
            prm->one_sided = -1;
            return;
        }
    }
    prm->step = 0.0; /* a range too narrow to difference in: NaN derivatives */
    prm->one_sided = 1;
}

int kcs_sensitivity_compute(kcs_sensitivity_result *out, const kcs_vehicle *v, const kcs_spec *spec,
                            const kcs_sensitivity_options *opt, kcs_error *err)
{
    static const kcs_sensitivity_options defaults = KCS_SENSITIVITY_OPTIONS_INIT;
    if (!out)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "sensitivity: no result given");
    memset(out, 0, sizeof *out);
    if (!opt)
        opt = &defaults;
    if (!v && spec)
        v = kcs_design_vehicle(spec->base);
    if (!v)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "sensitivity: no vehicle given");
    if (opt->version != KCS_SENSITIVITY_OPTIONS_VERSION)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "sensitivity: options version %d, expected %d",
                             opt->version, KCS_SENSITIVITY_OPTIONS_VERSION);
    if (!(opt->swing_fraction > 0.0 && opt->swing_fraction < HUGE_VAL))
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "sensitivity: the swing fraction must be > 0");
    if (!(opt->rel_step > 0.0 && opt->rel_step < 1.0))
        return kcs_error_set(err, KCS_EINVAL, NOLOC,
                             "sensitivity: the relative step must be > 0 and < 1");
    if (!(opt->ay_mps2 >= 0.0 && opt->ay_mps2 < HUGE_VAL) ||
        !(opt->speed_mps >= 0.0 && opt->speed_mps < HUGE_VAL))
        return kcs_error_set(err, KCS_EINVAL, NOLOC,
                             "sensitivity: ay and speed must be >= 0 and finite");
    if (opt->metrics && opt->n_metrics == 0)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "sensitivity: no metrics given");
    for (size_t j = 0; opt->metrics && j < opt->n_metrics; j++)
        if (!opt->metrics[j] || !is_registry_metric(opt->metrics[j]))
            return kcs_error_set(err, KCS_EINVAL, NOLOC,
                                 "sensitivity: metric %zu is not from the registry", j);

    size_t n = opt->metrics ? opt->n_metrics : kcs_sensitivity_default_metrics(NULL, 0);
    size_t cap = spec ? spec->n_free : kcs_design_field_count();
    work k = {0};
    k.n = n;
    k.args.ay_mps2 = opt->ay_mps2;
    k.args.speed_mps = opt->speed_mps > 0.0 ? opt->speed_mps : KCS_REFERENCE_SPEED_MPS;
    k.ms = malloc(n * sizeof *k.ms);
    k.w = malloc(sizeof *k.w);
    k.base = malloc(5 * n * sizeof *k.base);
    size_t *seen = malloc((cap ? cap : 1) * sizeof *seen);
    out->params = malloc((cap ? cap : 1) * sizeof *out->params);
    out->entries = malloc((cap ? cap : 1) * n * sizeof *out->entries);
    out->inert = malloc((cap ? cap : 1) * sizeof *out->inert);
    out->unset = malloc((cap ? cap : 1) * sizeof *out->unset);
    out->base = malloc(n * sizeof *out->base);
    if (!k.ms || !k.w || !k.base || !seen || !out->params || !out->entries || !out->inert ||
        !out->unset || !out->base) {
        free(k.ms);
        free(k.w);
        free(k.base);
        free(seen);
        kcs_sensitivity_result_dispose(out);
        return kcs_error_set(err, KCS_ENOMEM, NOLOC, "sensitivity: out of memory");
    }
    k.buf = k.base + n;
    if (opt->metrics)
        memcpy(k.ms, opt->metrics, n * sizeof *k.ms);
    else
        kcs_sensitivity_default_metrics(k.ms, n);
    *k.w = *v;

    /* The base design: a metric that cannot be evaluated there (an on-centre metric of a
     * design without steering) is NaN throughout; if none can, the run fails. */
    kcs_error e0;
    k.base_failed = kcs_metric__eval_set(k.base, k.ms, n, k.w, &k.args, &e0);
    int rc = KCS_OK;
    if (k.base_failed == n) {
        if (err)
            *err = e0;
        rc = e0.code != KCS_OK ? e0.code : KCS_ERROR;
        goto done;
    }

    size_t n_rows = 0, n_seen = 0;
    for (size_t i = 0; i < cap; i++) {
        kcs_sensitivity_param prm;
        memset(&prm, 0, sizeof prm);
        if (spec) {
            prm.field = spec->free[i].field;
            prm.value = kcs_vehicle_field_get(v, &prm.field);
            prm.lo = spec->free[i].lower;
            prm.hi = spec->free[i].upper;
            prm.range = KCS_SENSITIVITY_RANGE_SPEC;
        } else {
            kcs_field_info info;
            if (kcs_design_field(&info, i) != KCS_OK ||
                kcs_vehicle_field_lookup(&prm.field, info.path, NULL) != KCS_OK)
                continue;
            /* Two schema keys for one member (a scalar and a mapping form) are one
             * parameter: the first key names it. */
            int dup = 0;
            for (size_t r = 0; r < n_seen && !dup; r++)
                dup = seen[r] == prm.field.offset;
            if (dup)
                continue;
            seen[n_seen++] = prm.field.offset;
            prm.value = kcs_vehicle_field_get(v, &prm.field);
            if (!in_range(&prm.field, prm.value)) {
                out->unset[out->n_unset++] = prm.field.path;
                continue;
            }
            if (prm.value != 0.0) {
                prm.range = KCS_SENSITIVITY_RANGE_FRACTION;
                double d = opt->swing_fraction * fabs(prm.value);
                prm.lo = clip(&prm.field, prm.value, prm.value - d);
                prm.hi = clip(&prm.field, prm.value, prm.value + d);
            } else {
                prm.range = KCS_SENSITIVITY_RANGE_NONE;
                prm.lo = prm.hi = NAN;
            }
        }
        choose_step(&prm, opt->rel_step);
        if (one_param(out, n_rows, &prm, &k))
            out->inert[out->n_inert++] = prm.field.path;
        else
            out->params[n_rows++] = prm;
    }
    out->n_params = n_rows;
    out->n_metrics = n;
    out->metrics = k.ms;
    k.ms = NULL;
    memcpy(out->base, k.base, n * sizeof *out->base);
    out->n_failed = k.failed;
    out->ay_mps2 = k.args.ay_mps2;
    out->speed_mps = k.args.speed_mps;

done:
    free(seen);
    free(k.ms);
    free(k.w);
    free(k.base);
    if (rc != KCS_OK)
        kcs_sensitivity_result_dispose(out);
    return rc;
}
