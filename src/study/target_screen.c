/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the scales of the target optimisation and the screening of multi-start points
 * (include/kcsteer/target.h, kcs_target_screen()). A multi-start run evaluates its merit
 * at every start point, in one batch call per group of targets where the batch path
 * (batch.h) covers the spec's free fields and metrics, and runs Ipopt only from the most
 * promising points.
 */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/batch.h>
#include <kcsteer/study.h>
#include <kcsteer/target.h>

#include "../base/base.h"
#include "target_priv.h"

/* How many parameter magnitudes a bound span may cover before the magnitude, not the
 * span, scales the parameter (docs/optimiser.md, "Scaling of a spec"). */
#define PARAM_SPAN_MAX 100.0

/* Points per batch call: bounds the structure-of-arrays scratch (a few hundred kB). */
#define SCREEN_BLOCK 1024

/*
 * A free parameter's scale: its bound span, unless the span is more than PARAM_SPAN_MAX
 * times the parameter's magnitude (the largest of |base|, `typical` and one default
 * unit), in which case that many magnitudes. A span of 1e15 N/rad around 53 kN/rad (or bounds
 * 1e-300..1e300) would otherwise make every change that matters a rounding error of
 * the normalised variable and of the least-change objective.
 */
double kcs_target__param_scale(const kcs_spec_param *p)
{
    const double span = p->upper - p->lower;
    const double unit = p->field.default_scale > 0.0 && isfinite(p->field.default_scale)
                            ? p->field.default_scale : 1.0;
    const double mag = fmax(fmax(fabs(p->base), unit), p->typical > 0.0 ? p->typical : 0.0);
    const double cap = PARAM_SPAN_MAX * mag;
    return isfinite(span) && span > 0.0 && span <= cap ? span : cap;
}

/*
 * The size against which a target's excess is measured: the tolerance, the half-width
 * of a range, or (one limit, or min = max) 5 % of the larger of the limit's and the base
 * design's magnitude, never less than 1e-6 of the metric's unit: never 0. All in the
 * quantity the target constrains (q = K/L for a speed: kcs_spec_target_eval()), whose
 * limits are q_min, q_max.
 */
double kcs_target__target_scale(const kcs_spec_target *t, double base_value)
{
    if (t->has_value && t->form == KCS_TARGET_FORM_METRIC)
        return t->tolerance;
    if (isfinite(t->q_min) && isfinite(t->q_max) && t->q_max > t->q_min)
        return 0.5 * t->q_max - 0.5 * t->q_min; /* no overflow for limits near DBL_MAX */
    const double b = isfinite(t->q_min) ? t->q_min : t->q_max;
    const double mag = fmax(fabs(b), isfinite(base_value) ? fabs(base_value) : 0.0);
    return t->form == KCS_TARGET_FORM_METRIC ? fmax(0.05 * mag, 1e-6) : 0.05 * mag + 1e-12;
}

double kcs_target__excess(const kcs_spec_target *t, double g)
{
    if (g < t->q_min)
        return t->q_min - g;
    if (g > t->q_max)
        return g - t->q_max;
    return 0.0;
}

static double least_change(const kcs_spec *s, const double *pscale, const double *x)
{
    double f = 0.0;
    for (size_t i = 0; i < s->n_free; i++) {
        const double d = (x[i] - s->free[i].base) / pscale[i];
        f += d * d;
    }
    return f;
}

/* The merit from the targets' constrained quantities (HUGE_VAL when one is not finite). */
static double merit_of(const kcs_spec *s, const double *tscale, const double *q, double f)
{
    double v = 0.0;
    for (size_t j = 0; j < s->n_targets; j++) {
        if (!isfinite(q[j]))
            return HUGE_VAL;
        v += kcs_target__excess(&s->targets[j], q[j]) / tscale[j];
    }
    const double m = f + v;
    return isfinite(m) ? m : HUGE_VAL;
}

static int same_args(const kcs_metric_args *a, const kcs_metric_args *b)
{
    return a->ay_mps2 == b->ay_mps2 && a->ax_mps2 == b->ax_mps2 && a->speed_mps == b->speed_mps &&
           a->frequency_hz == b->frequency_hz;
}

/* One batch plan per group of targets with the same arguments. */
typedef struct plans {
    size_t n;
    kcs_batch *b[KCS_SPEC_MAX_TARGETS];
    size_t nt[KCS_SPEC_MAX_TARGETS];                        ///< targets of plan k
    size_t idx[KCS_SPEC_MAX_TARGETS][KCS_SPEC_MAX_TARGETS]; ///< their indices
} plans;

static void plans_free(plans *p)
{
    for (size_t k = 0; k < p->n; k++)
        kcs_batch_free(p->b[k]);
    p->n = 0;
}

/* The plans of @p s, or KCS_EINVAL (with the batch layer's reason) when a target is a
 * speed (q = K/L) or a field or metric needs the scalar path. */
static int plans_make(plans *p, const kcs_spec *s, kcs_error *err)
{
    memset(p, 0, sizeof *p);
    for (size_t j = 0; j < s->n_targets; j++) {
        if (s->targets[j].form != KCS_TARGET_FORM_METRIC)
            return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                                 "target %s is a speed, which the batch path does not cover",
                                 s->targets[j].name);
        size_t k = 0;
        while (k < p->n && !same_args(&s->targets[p->idx[k][0]].args, &s->targets[j].args))
            k++;
        if (k == p->n)
            p->n++;
        p->idx[k][p->nt[k]++] = j;
    }
    const char *fields[KCS_SPEC_MAX_FREE];
    for (size_t i = 0; i < s->n_free; i++)
        fields[i] = s->free[i].path;
    const size_t ngroups = p->n;
    p->n = 0;
    for (size_t k = 0; k < ngroups; k++) {
        const kcs_metric *ms[KCS_SPEC_MAX_TARGETS];
        for (size_t t = 0; t < p->nt[k]; t++)
            ms[t] = s->targets[p->idx[k][t]].metric;
        int rc = kcs_batch_create(&p->b[k], kcs_design_vehicle(s->base), fields, s->n_free, ms,
                                  p->nt[k], &s->targets[p->idx[k][0]].args, err);
        if (rc) {
            plans_free(p);
            return rc;
        }
        p->n = k + 1;
    }
    return KCS_OK;
}

/* The merits of points [0, count) through the plans, SCREEN_BLOCK at a time. */
static int batch_merits(double *merit, const plans *p, const kcs_spec *s, const double *pscale,
                        const double *tscale, const double *x, size_t count, kcs_error *err)
{
    const size_t n = s->n_free, m = s->n_targets, blk = count < SCREEN_BLOCK ? count : SCREEN_BLOCK;
    double *in = malloc((n + m) * blk * sizeof *in);
    int *status = malloc(blk * sizeof *status);
    unsigned char *bad = malloc(blk);
    if (!in || !status || !bad) {
        free(in);
        free(status);
        free(bad);
        return kcs_error_set(err, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
    }
    const double *inp[KCS_SPEC_MAX_FREE];
    double *outp[KCS_SPEC_MAX_TARGETS];
    double *val = in + n * blk; /* [target j][point] */
    int rc = KCS_OK;
    for (size_t at = 0; at < count && !rc; at += blk) {
        const size_t nb = count - at < blk ? count - at : blk;
        for (size_t i = 0; i < n; i++) {
            double *col = in + i * blk;
            for (size_t k = 0; k < nb; k++)
                col[k] = x[(at + k) * n + i];
            inp[i] = col;
        }
        memset(bad, 0, nb);
        for (size_t g = 0; g < p->n && !rc; g++) {
            for (size_t t = 0; t < p->nt[g]; t++)
                outp[t] = val + p->idx[g][t] * blk;
            rc = kcs_batch_eval(outp, status, p->b[g], inp, nb, err);
            for (size_t k = 0; k < nb; k++)
                bad[k] |= status[k] != KCS_OK;
        }
        for (size_t k = 0; k < nb && !rc; k++) {
            double q[KCS_SPEC_MAX_TARGETS];
            for (size_t j = 0; j < m; j++)
                q[j] = val[j * blk + k];
            merit[at + k] = bad[k] ? HUGE_VAL
                                   : merit_of(s, tscale, q, least_change(s, pscale, x + (at + k) * n));
        }
    }
    free(in);
    free(status);
    free(bad);
    return rc;
}

int kcs_target__merits(double *merit, int *batched, const kcs_spec *spec, kcs_spec_evaluator *ev,
                       const double *pscale, const double *tscale, const double *x, size_t count,
                       kcs_target_screen_path path, const volatile sig_atomic_t *stop,
                       kcs_error *err)
{
    if (batched)
        *batched = 0;
    if (count == 0)
        return KCS_OK;
    if (path != KCS_TARGET_SCREEN_SCALAR) {
        plans p;
        kcs_error why;
        int rc = plans_make(&p, spec, &why);
        if (rc == KCS_OK) {
            rc = batch_merits(merit, &p, spec, pscale, tscale, x, count, err);
            plans_free(&p);
            if (rc == KCS_OK && batched)
                *batched = 1;
            return rc;
        }
        if (path == KCS_TARGET_SCREEN_BATCH) {
            if (err)
                *err = why;
            return rc;
        }
    }
    const size_t n = spec->n_free;
    for (size_t k = 0; k < count; k++) {
        if (stop && *stop) { /* the rest rank last; the run stops before solving them */
            merit[k] = HUGE_VAL;
            continue;
        }
        double q[KCS_SPEC_MAX_TARGETS], val[KCS_SPEC_MAX_TARGETS];
        size_t failed = kcs_spec_eval_targets(q, val, NULL, ev, x + k * n, NULL);
        merit[k] = failed ? HUGE_VAL : merit_of(spec, tscale, q, least_change(spec, pscale, x + k * n));
    }
    return KCS_OK;
}

int kcs_target_screen(double *merit, int *batched, const kcs_spec *spec, const double *x,
                      size_t count, kcs_target_screen_path path, kcs_error *err)
{
    if (!spec || !spec->base || spec->n_free == 0 || spec->n_targets == 0 || (count && (!x || !merit)))
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "no spec or no points to screen");
    double pscale[KCS_SPEC_MAX_FREE], tscale[KCS_SPEC_MAX_TARGETS], x0[KCS_SPEC_MAX_FREE];
    double q[KCS_SPEC_MAX_TARGETS], val[KCS_SPEC_MAX_TARGETS];
    for (size_t i = 0; i < spec->n_free; i++) {
        pscale[i] = kcs_target__param_scale(&spec->free[i]);
        x0[i] = spec->free[i].base;
    }
    kcs_spec_evaluator *ev;
    int rc = kcs_spec_evaluator_new(&ev, spec, NULL, err);
    if (rc)
        return rc;
    /* The target scales come from the base design, as in kcs_target_optimise(). */
    int st[KCS_SPEC_MAX_TARGETS];
    if (kcs_spec_eval_targets(q, val, st, ev, x0, err) != 0) {
        kcs_spec_evaluator_free(ev);
        for (size_t j = 0; j < spec->n_targets; j++)
            if (st[j] != KCS_OK)
                return st[j];
        return KCS_ERROR;
    }
    for (size_t j = 0; j < spec->n_targets; j++)
        tscale[j] = kcs_target__target_scale(&spec->targets[j], q[j]);
    rc = kcs_target__merits(merit, batched, spec, ev, pscale, tscale, x, count, path, NULL, err);
    kcs_spec_evaluator_free(ev);
    return rc;
}

/* A start in the ranking: lower merit first, ties by index (qsort is not stable). */
typedef struct ranked {
    double merit;
    size_t index;
} ranked;

static int by_merit(const void *a, const void *b)
{
    const ranked *x = a, *y = b;
    if (x->merit != y->merit)
        return x->merit < y->merit ? -1 : 1;
    return (x->index > y->index) - (x->index < y->index);
}

static int by_index(const void *a, const void *b)
{
    const size_t i = *(const size_t *)a, j = *(const size_t *)b;
    return (i > j) - (i < j);
}

size_t kcs_target__select(size_t *sel, const double *merit, size_t count, size_t keep)
{
    if (keep > count)
        keep = count;
    if (keep == 0)
        keep = 1;
    /* Rank the Sobol points (index 1 on); the base (index 0) is always solved. */
    ranked *order = malloc((count > 1 ? count - 1 : 1) * sizeof *order);
    if (!order)
        return 0;
    for (size_t k = 1; k < count; k++)
        order[k - 1] = (ranked){merit[k], k};
    qsort(order, count - 1, sizeof *order, by_merit);
    sel[0] = 0;
    for (size_t k = 1; k < keep; k++)
        sel[k] = order[k - 1].index;
    free(order);
    qsort(sel, keep, sizeof *sel, by_index);
    return keep;
}
