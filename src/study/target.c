/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: target optimisation of a spec (include/kcsteer/target.h): the least-change or
 * weighted-error program over the free parameters, solved with the Ipopt layer (optim.h),
 * and the elastic program that measures each target's violation when they conflict.
 * Metric values come from the metric registry (metrics.h) on a working copy of the base
 * model; their derivatives are the optim layer's finite differences.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <signal.h>
#include <string.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gsl/gsl_qrng.h>

#include <kcsteer/metrics.h>
#include <kcsteer/pool.h>
#include <kcsteer/study.h>
#include <kcsteer/target.h>

#include "../base/base.h"
#include "target_priv.h"

typedef struct ctx {
    const kcs_spec *spec;
    kcs_vehicle *w;      ///< the model of the reported point (fill_outcome applies it)
    kcs_spec_evaluator *ev; ///< evaluates the targets at a point
    size_t n, m;         ///< free parameters, targets
    int mode;            ///< MODE_*
    double scale[KCS_SPEC_MAX_TARGETS]; ///< target scales, metric units, > 0
    double pscale[KCS_SPEC_MAX_FREE];   ///< free-parameter scales, SI, > 0
    double gref[KCS_SPEC_MAX_TARGETS];  ///< Ipopt sees target j as (metric - gref) / scale
    double base_val[KCS_SPEC_MAX_TARGETS]; ///< the base design's metric values (for display)
    kcs_error err;       ///< the first evaluation failure
    int failed;
} ctx;

enum { MODE_LEAST_CHANGE, MODE_WEIGHTED, MODE_ELASTIC };

/* The weight of a least-change term in the elastic objective: the violations come first. */
#define ELASTIC_CHANGE_WEIGHT 1e-4

/* The reference value of a target: the middle of its range, or its one limit. */
static double target_ref(const kcs_spec_target *t)
{
    if (t->has_value && t->form == KCS_TARGET_FORM_METRIC)
        return t->value;
    if (isfinite(t->q_min) && isfinite(t->q_max))
        return 0.5 * t->q_min + 0.5 * t->q_max;
    return isfinite(t->q_min) ? t->q_min : t->q_max;
}

static int apply_and_eval(ctx *c, const double *x, double *g)
{
    int status[KCS_SPEC_MAX_TARGETS];
    kcs_error e;
    double val[KCS_SPEC_MAX_TARGETS];
    kcs_spec_eval_targets(g, val, status, c->ev, x, &e);
    for (size_t j = 0; j < c->m; j++) {
        int rc = status[j]; /* e holds the first failure's error */
        if (rc == KCS_OK && !isfinite(g[j]))
            rc = kcs_error_set(&e, KCS_ENUMERIC, (kcs_srcloc){0},
                               "%s does not exist at this design (not finite)",
                               c->spec->targets[j].name);
        if (rc) {
            if (!c->failed) {
                c->err = e;
                c->failed = 1;
            }
            return rc;
        }
    }
    return KCS_OK;
}

static double least_change(const ctx *c, const double *x)
{
    double f = 0.0;
    for (size_t i = 0; i < c->n; i++) {
        double d = (x[i] - c->spec->free[i].base) / c->pscale[i];
        f += d * d;
    }
    return f;
}

static int cb_f(const double *x, double *obj, void *payload)
{
    ctx *c = payload;
    if (c->mode == MODE_WEIGHTED) {
        double g[KCS_SPEC_MAX_TARGETS];
        int rc = apply_and_eval(c, x, g);
        if (rc)
            return rc;
        double f = 0.0;
        for (size_t j = 0; j < c->m; j++) {
            double e = kcs_target__excess(&c->spec->targets[j], g[j]) / c->scale[j];
            f += c->spec->targets[j].weight * e * e;
        }
        *obj = f;
        return KCS_OK;
    }
    double f = least_change(c, x);
    if (c->mode == MODE_ELASTIC) {
        f *= ELASTIC_CHANGE_WEIGHT;
        for (size_t k = 0; k < 2 * c->m; k++)
            f += x[c->n + k];
    }
    *obj = f;
    return KCS_OK;
}

static int cb_grad_f(const double *x, double *grad, void *payload)
{
    ctx *c = payload;
    const double k = c->mode == MODE_ELASTIC ? ELASTIC_CHANGE_WEIGHT : 1.0;
    for (size_t i = 0; i < c->n; i++) {
        const double w = c->pscale[i];
        grad[i] = k * 2.0 * (x[i] - c->spec->free[i].base) / (w * w);
    }
    if (c->mode == MODE_ELASTIC)
        for (size_t q = 0; q < 2 * c->m; q++)
            grad[c->n + q] = 1.0;
    return KCS_OK;
}

static int cb_g(const double *x, double *gx, void *payload)
{
    ctx *c = payload;
    int rc = apply_and_eval(c, x, gx);
    if (rc)
        return rc;
    /* Ipopt sees each target in its own scale about its reference, so that its
     * feasibility tolerances (about 1e-8 of a bound) mean the same for a target of
     * 1e-7 deg/g and one of 1e4 N*m/rad. */
    for (size_t j = 0; j < c->m; j++)
        gx[j] = (gx[j] - c->gref[j]) / c->scale[j];
    if (c->mode == MODE_ELASTIC)
        for (size_t j = 0; j < c->m; j++)
            gx[j] += x[c->n + c->m + j] - x[c->n + j];
    return KCS_OK;
}

void kcs_target_result_init(kcs_target_result *r)
{
    memset(r, 0, sizeof *r);
    kcs_optim_result_init(&r->run);
}

void kcs_target_result_dispose(kcs_target_result *r)
{
    if (!r)
        return;
    kcs_optim_result_dispose(&r->run);
    free(r->optimum);
    r->optimum = NULL;
}

/* One Ipopt run in @p mode from @p x0 (n + slacks). */
static int run_mode(kcs_optim_result *res, ctx *c, int mode, const double *x0,
                    const kcs_target_options *o, kcs_error *err)
{
    const size_t n = c->n, m = c->m;
    const size_t nv = mode == MODE_ELASTIC ? n + 2 * m : n;
    double lo[KCS_SPEC_MAX_FREE + 2 * KCS_SPEC_MAX_TARGETS], hi[KCS_SPEC_MAX_FREE + 2 * KCS_SPEC_MAX_TARGETS];
    double typ[KCS_SPEC_MAX_FREE + 2 * KCS_SPEC_MAX_TARGETS];
    double sc[KCS_SPEC_MAX_FREE + 2 * KCS_SPEC_MAX_TARGETS];
    double glo[KCS_SPEC_MAX_TARGETS], ghi[KCS_SPEC_MAX_TARGETS];
    for (size_t i = 0; i < n; i++) {
        const kcs_spec_param *p = &c->spec->free[i];
        lo[i] = p->lower;
        hi[i] = p->upper;
        typ[i] = p->typical > 0.0 ? p->typical : fmax(fabs(p->base), c->pscale[i]);
        sc[i] = c->pscale[i];
    }
    for (size_t k = n; k < nv; k++) {
        lo[k] = 0.0;
        hi[k] = HUGE_VAL;
        typ[k] = 1.0;
        sc[k] = 1.0; /* slacks are in target scales already */
    }
    for (size_t j = 0; j < m; j++) {
        const kcs_spec_target *t = &c->spec->targets[j];
        glo[j] = isfinite(t->q_min) ? (t->q_min - c->gref[j]) / c->scale[j] : -HUGE_VAL;
        ghi[j] = isfinite(t->q_max) ? (t->q_max - c->gref[j]) / c->scale[j] : HUGE_VAL;
    }
    c->mode = mode;
    kcs_optim_nlp nlp = {0};
    nlp.n = nv;
    nlp.m = mode == MODE_WEIGHTED ? 0 : m;
    nlp.x_lower = lo;
    nlp.x_upper = hi;
    nlp.x_start = x0;
    nlp.x_typical = typ;
    nlp.x_scale = sc;
    nlp.g_lower = glo;
    nlp.g_upper = ghi;
    nlp.cb.f = cb_f;
    nlp.cb.g = mode == MODE_WEIGHTED ? NULL : cb_g;
    nlp.cb.grad_f = mode == MODE_WEIGHTED ? NULL : cb_grad_f;
    nlp.payload = c;
    kcs_optim_options oo = KCS_OPTIM_OPTIONS_INIT;
    oo.tol = o->tol;
    oo.max_iter = o->max_iter;
    oo.progress = o->progress;
    oo.derivative_test = o->derivative_test;
    oo.message = o->message;
    oo.stop = o->stop;
    kcs_optim_result_dispose(res);
    kcs_optim_result_init(res);
    return kcs_optim_nlp_run(res, &nlp, &oo, err);
}

/* Which bounds hold a violated target back: parameters on a bound whose move past the
 * bound would reduce the violation (the sign of a finite-difference derivative). */
static void limiting_bounds(kcs_target_result *out, ctx *c, const double *x, size_t j, double g)
{
    char *buf = out->target[j].limited_by;
    size_t len = 0;
    buf[0] = '\0';
    const kcs_spec_target *t = &c->spec->targets[j];
    double xx[KCS_SPEC_MAX_FREE];
    memcpy(xx, x, c->n * sizeof *xx);
    for (size_t i = 0; i < c->n; i++) {
        const kcs_target_param *pr = &out->param[i];
        if (!pr->at_lower && !pr->at_upper)
            continue;
        const kcs_spec_param *p = &c->spec->free[i];
        double h = 1e-4 * c->pscale[i], gh[KCS_SPEC_MAX_TARGETS];
        xx[i] = pr->at_upper ? x[i] - h : x[i] + h;
        int rc = apply_and_eval(c, xx, gh);
        xx[i] = x[i];
        if (rc)
            continue;
        /* d = change of the metric when the parameter moves outward (past its bound). */
        double d = pr->at_upper ? g - gh[j] : g - gh[j];
        int helps = (g < t->q_min && d > 0.0) || (g > t->q_max && d < 0.0);
        if (!helps)
            continue;
        double shown = (pr->at_upper ? p->upper : p->lower) / p->field.default_scale;
        int wrote = snprintf(buf + len, sizeof out->target[j].limited_by - len, "%s%s at its %s bound (%g%s%s)",
                             len ? ", " : "", p->path, pr->at_upper ? "upper" : "lower", shown,
                             p->field.default_unit[0] ? " " : "", p->field.default_unit);
        if (wrote < 0 || (size_t)wrote >= sizeof out->target[j].limited_by - len)
            break;
        len += (size_t)wrote;
    }
}

static void fill_outcome(kcs_target_result *out, ctx *c, const double *x, const double *base_g)
{
    double g[KCS_SPEC_MAX_TARGETS];
    for (size_t i = 0; i < c->n; i++) {
        const kcs_spec_param *p = &c->spec->free[i];
        kcs_target_param *r = &out->param[i];
        r->base = p->base;
        r->optimum = x[i];
        /* On a bound within 1e-6 of the parameter's scale (not of an absurd span). */
        double tol = 1e-6 * c->pscale[i];
        r->at_lower = x[i] - p->lower <= tol;
        r->at_upper = p->upper - x[i] <= tol;
        r->mult_lower = out->run.mult_x_lower && i < out->run.n ? out->run.mult_x_lower[i] : 0.0;
        r->mult_upper = out->run.mult_x_upper && i < out->run.n ? out->run.mult_x_upper[i] : 0.0;
    }
    if (apply_and_eval(c, x, g))
        return;
    for (size_t j = 0; j < c->m; j++) {
        const kcs_spec_target *t = &c->spec->targets[j];
        kcs_target_outcome *o = &out->target[j];
        double val = g[j];
        if (t->form != KCS_TARGET_FORM_METRIC)
            kcs_spec_target_eval(NULL, &val, t, kcs_spec_evaluator_vehicle(c->ev), NULL);
        o->achieved = val;
        o->base_value = c->base_val[j];
        o->achieved_q = g[j];
        o->base_q = base_g[j];
        /* Ipopt meets constraints to ~1e-8 of their scale; allow that, nothing more. */
        o->met = kcs_target__excess(t, g[j]) <= 1e-6 * c->scale[j] + 1e-12 * fabs(g[j]);
        if (t->form == KCS_TARGET_FORM_METRIC) {
            o->violation = kcs_target__excess(t, g[j]);
            o->margin = o->violation > 0.0 ? -o->violation : fmin(g[j] - t->min, t->max - g[j]);
        }
        /* Ipopt's multiplier is per unit of the scaled target: per unit of the metric. */
        o->multiplier = out->run.mult_g && j < out->run.m ? out->run.mult_g[j] / c->scale[j] : 0.0;
        if (t->form != KCS_TARGET_FORM_METRIC)
            kcs_spec_target_speed_outcome(&o->margin, &o->violation, &o->multiplier, t, g[j], val,
                                          o->met);
        o->limited_by[0] = '\0';
    }
    for (size_t j = 0; j < c->m; j++) {
        if (out->target[j].met)
            continue;
        limiting_bounds(out, c, x, j, out->target[j].achieved);
        /* Nothing on a bound: the other targets it trades against hold it back. */
        if (!out->target[j].limited_by[0]) {
            size_t len = 0;
            char *buf = out->target[j].limited_by;
            for (size_t k = 0; k < c->m; k++) {
                if (k == j || (out->target[k].met && out->target[k].margin > 1e-3 * c->scale[k]))
                    continue;
                int w = snprintf(buf + len, sizeof out->target[j].limited_by - len, "%s%s",
                                 len ? ", " : "the conflicting target ", c->spec->targets[k].name);
                if (w < 0 || (size_t)w >= sizeof out->target[j].limited_by - len)
                    break;
                len += (size_t)w;
            }
        }
    }
    for (size_t i = 0; i < c->n; i++)
        kcs_vehicle_field_set(c->w, &c->spec->free[i].field, x[i]);
}

static int all_met(const kcs_target_result *r)
{
    for (size_t j = 0; j < r->m; j++)
        if (!r->target[j].met)
            return 0;
    return 1;
}

/* A run that ended in an error: the message says what stopped it. When an evaluation
 * failure ended it (no point left), that is the metric's own failure, which names the
 * target, with the Ipopt layer's note (the design point); otherwise the layer's error
 * (an earlier, recovered failure is not the cause). */
static void run_failure(kcs_target_result *out, const ctx *c, const kcs_error *e,
                        const char *what, kcs_error *err)
{
    const int eval = c->failed && !out->run.x;
    kcs_error r = eval ? c->err : *e;
    if (eval && !r.note[0] && e->note[0]) {
        memcpy(r.note, e->note, sizeof r.note);
        r.note_where = e->note_where;
    }
    if (!r.message[0])
        snprintf(r.message, sizeof r.message, "%s", kcs_strerror(r.code ? r.code : KCS_ERROR));
    if (out->status == KCS_OK)
        out->status = r.code ? r.code : KCS_ERROR;
    snprintf(out->message, sizeof out->message, "%s: %.200s", what, r.message);
    if (err)
        *err = r;
}

/* One start's outcome: what the grouping of optima needs. */
typedef struct start_record {
    int met;          ///< converged and every target met
    double objective;
    double x[KCS_SPEC_MAX_FREE];
} start_record;

static void solve_start(start_record *rec, ctx *c, const double *start, const kcs_target_options *o)
{
    kcs_optim_result run;
    kcs_optim_result_init(&run);
    kcs_error ek;
    memset(rec, 0, sizeof *rec);
    if (o->stop && *o->stop)
        return; /* interrupted: the remaining starts count as not converged */
    c->failed = 0;
    kcs_target_options quiet = *o;
    quiet.progress = 0; /* many runs: no per-iteration lines */
    if (run_mode(&run, c, MODE_LEAST_CHANGE, start, &quiet, &ek) == KCS_OK && run.x) {
        double g[KCS_SPEC_MAX_TARGETS];
        if (!apply_and_eval(c, run.x, g)) {
            int met = 1;
            for (size_t j = 0; j < c->m; j++)
                met &= kcs_target__excess(&c->spec->targets[j], g[j]) <= 1e-6 * c->scale[j] + 1e-12 * fabs(g[j]);
            rec->met = met;
            rec->objective = run.objective;
            memcpy(rec->x, run.x, c->n * sizeof *run.x);
        }
    }
    kcs_optim_result_dispose(&run);
}

/* Multi-start progress to the messenger: the starts finished so far and how many met every
 * target, rewritten in place; the caller ends the line. */
static void report_starts(const start_record *rec, size_t done, size_t count, const kcs_target_options *o)
{
    if (!o->progress)
        return;
    size_t met = 0;
    for (size_t k = 0; k < done; k++)
        met += rec[k].met != 0;
    kcs_message(&o->message, "\roptimise: start %zu/%zu finished, %zu met every target%s", done,
                count, met, done == count ? "\n" : "");
}

/* What a multi-start worker needs: every jobs-th start from its index. */
typedef struct start_job {
    ctx *c;
    const double *starts;
    size_t count, jobs;
    const kcs_target_options *o;
} start_job;

/* Worker w (a kcs_pool_worker_fn): solves its starts and sends their records. */
static int start_worker(void *arg, unsigned w, int fd)
{
    const start_job *j = arg;
    for (size_t k = w; k < j->count; k += j->jobs) {
        start_record r;
        solve_start(&r, j->c, j->starts + k * j->c->n, j->o);
        const char *b = (const char *)&r;
        size_t left = sizeof r;
        while (left) {
            ssize_t got = write(fd, b, left);
            if (got <= 0)
                return 1;
            b += got;
            left -= (size_t)got;
        }
    }
    close(fd);
    return 0;
}

/* Solve starts [0, count) with @p jobs worker processes (Ipopt is not thread-safe): worker w
 * takes every jobs-th start from w and sends its records through a pipe. Each start's run is
 * deterministic, so the records, and everything built from them, do not depend on jobs. */
static int solve_starts(start_record *rec, ctx *c, const double *starts, size_t count,
                        const kcs_target_options *o, kcs_error *e)
{
    size_t jobs = o->jobs > 1 ? o->jobs : 1;
    if (jobs > count)
        jobs = count;
    if (jobs == 1) {
        for (size_t k = 0; k < count; k++) {
            solve_start(&rec[k], c, starts + k * c->n, o);
            report_starts(rec, k + 1, count, o);
        }
        return KCS_OK;
    }
    int fds[KCS_TARGET_JOBS_MAX];
    pid_t pids[KCS_TARGET_JOBS_MAX];
    start_job job = {c, starts, count, jobs, o};
    if (kcs_pool_start(pids, fds, (unsigned)jobs, start_worker, &job) != 0)
        return kcs_error_set(e, KCS_ERROR, (kcs_srcloc){0}, "cannot start a worker: %s",
                             strerror(errno));
    /* Read the records in start order, which alternates between the workers: reading one
     * worker to the end first would leave the others blocked on a full pipe. */
    int rc = KCS_OK, forwarded = 0;
    for (size_t k = 0; k < count && !rc; k++) {
        char *b = (char *)&rec[k];
        size_t left = sizeof rec[k];
        while (left) {
            /* A stop request reaches this process only: pass it on to the workers, which
             * then send the rest of their records as not converged. Polling with a timeout
             * sees it even where the signal does not interrupt a blocked read. */
            if (o->stop && *o->stop && !forwarded) {
                for (size_t w = 0; w < jobs; w++)
                    kill(pids[w], SIGINT);
                forwarded = 1;
            }
            struct pollfd pfd = {.fd = fds[k % jobs], .events = POLLIN};
            int ready = poll(&pfd, 1, 100);
            if (ready == 0 || (ready < 0 && errno == EINTR))
                continue;
            ssize_t got = read(fds[k % jobs], b, left);
            if (got < 0 && errno == EINTR)
                continue;
            if (got <= 0) {
                rc = KCS_ERROR;
                break;
            }
            b += got;
            left -= (size_t)got;
        }
        if (!rc)
            report_starts(rec, k + 1, count, o);
    }
    for (size_t w = 0; w < jobs; w++)
        close(fds[w]);
    for (size_t w = 0; w < jobs; w++) {
        int st = 0;
        if (waitpid(pids[w], &st, 0) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0)
            rc = KCS_ERROR;
    }
    if (rc)
        kcs_error_set(e, KCS_ERROR, (kcs_srcloc){0}, "a multi-start worker process failed");
    return rc;
}

/* Screen @p count starts (kcs_target_screen()) and keep the base and the best others: their
 * indices into @p sel (ascending), their points moved to the front of @p starts. */
static int screen_starts(kcs_target_result *out, size_t *sel, size_t *nsel, ctx *c, double *starts,
                         size_t count, const kcs_target_options *o, kcs_error *e)
{
    double *merit = malloc(count * sizeof *merit);
    if (!merit)
        return kcs_error_set(e, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
    int rc = kcs_target__merits(merit, &out->screened_batch, c->spec, c->ev, c->pscale, c->scale,
                                starts, count, o->screen, o->stop, e);
    const size_t keep = o->solve ? o->solve : KCS_TARGET_SOLVE_DEFAULT(count);
    *nsel = rc ? 0 : kcs_target__select(sel, merit, count, keep);
    free(merit);
    if (rc)
        return rc;
    if (!*nsel)
        return kcs_error_set(e, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
    for (size_t k = 0; k < *nsel; k++) /* sel ascends: a point never moves onto one still to move */
        memmove(starts + k * c->n, starts + sel[k] * c->n, c->n * sizeof *starts);
    out->solved = *nsel;
    if (o->progress)
        kcs_message(&o->message,
                    "optimise: %zu starts screened (%s); Ipopt runs from %zu: the base and the "
                    "best-screened\n",
                    count, out->screened_batch ? "batch path" : "scalar evaluation", *nsel);
    return KCS_OK;
}

/* Multi-start: least-change runs from the base and from Sobol points of the box; the
 * feasible end points are grouped, in start order, into distinct optima (two points are
 * the same optimum when every parameter agrees within 1e-4 of its range). On return x0
 * holds the best feasible optimum, from which the caller's final run reports
 * multipliers and outcomes. */
static int multi_start(kcs_target_result *out, ctx *c, double *x0, const kcs_target_options *o,
                       kcs_error *e)
{
    gsl_qrng *q = c->n <= 40 ? gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)c->n) : NULL;
    if (!q)
        return kcs_error_set(e, c->n > 40 ? KCS_EINVAL : KCS_ENOMEM, (kcs_srcloc){0},
                             "multi-start needs at most 40 free parameters (Sobol sequence)");
    const size_t count = o->starts;
    double *starts = malloc(count * c->n * sizeof *starts);
    start_record *rec = malloc(count * sizeof *rec);
    size_t *sel = malloc(count * sizeof *sel);
    int rc = KCS_OK;
    if (!starts || !rec || !sel) {
        rc = kcs_error_set(e, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
        goto done;
    }
    double u[40];
    for (size_t k = 0; k < count; k++) {
        double *sp = starts + k * c->n;
        if (k == 0) {
            memcpy(sp, x0, c->n * sizeof *sp);
            continue;
        }
        gsl_qrng_get(q, u);
        for (size_t i = 0; i < c->n; i++) {
            /* The box, cut to base +- the scale where the span is absurdly wide. */
            const kcs_spec_param *p = &c->spec->free[i];
            const double lo = fmax(p->lower, p->base - c->pscale[i]);
            const double hi = fmin(p->upper, p->base + c->pscale[i]);
            sp[i] = lo + u[i] * (hi - lo);
        }
    }
    size_t nsel = 0;
    rc = screen_starts(out, sel, &nsel, c, starts, count, o, e);
    if (!rc)
        rc = solve_starts(rec, c, starts, nsel, o, e);
    if (rc)
        goto done;
    double best = HUGE_VAL;
    for (size_t ks = 0; ks < nsel; ks++) {
        const size_t k = sel[ks]; /* the start's index among those screened */
        if (!rec[ks].met)
            continue;
        size_t qi = 0;
        for (; qi < out->n_optima; qi++) {
            double d = 0.0;
            for (size_t i = 0; i < c->n; i++)
                d = fmax(d, fabs(out->optima[qi].x[i] - rec[ks].x[i]) / c->pscale[i]);
            if (d < 1e-4)
                break;
        }
        if (qi < out->n_optima) {
            out->optima[qi].times_found++;
        } else if (out->n_optima < KCS_TARGET_OPTIMA_MAX) {
            kcs_target_optimum *opt = &out->optima[out->n_optima++];
            opt->start = k;
            opt->objective = rec[ks].objective;
            opt->times_found = 1;
            memcpy(opt->x, rec[ks].x, c->n * sizeof *rec[ks].x);
        }
        if (rec[ks].objective < best) {
            best = rec[ks].objective;
            memcpy(x0, rec[ks].x, c->n * sizeof *x0);
        }
    }
    /* Sort the optima by objective (few: insertion sort, stable). */
    for (size_t i = 1; i < out->n_optima; i++) {
        kcs_target_optimum t = out->optima[i];
        size_t j = i;
        while (j > 0 && out->optima[j - 1].objective > t.objective) {
            out->optima[j] = out->optima[j - 1];
            j--;
        }
        out->optima[j] = t;
    }
done:
    free(starts);
    free(rec);
    free(sel);
    gsl_qrng_free(q);
    return rc;
}

static int optimise(kcs_target_result *out, const kcs_spec *spec, const kcs_target_options *o,
                    kcs_spec_evaluator *ev, kcs_error *err)
{
    ctx c;
    memset(&c, 0, sizeof c);
    c.spec = spec;
    c.ev = ev;
    c.n = spec->n_free;
    c.m = spec->n_targets;
    out->n = c.n;
    out->m = c.m;
    c.w = malloc(sizeof *c.w);
    if (!c.w)
        return kcs_error_set(err, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
    *c.w = *kcs_design_vehicle(spec->base);
    for (size_t i = 0; i < c.n; i++)
        c.pscale[i] = kcs_target__param_scale(&spec->free[i]);

    double x0[KCS_SPEC_MAX_FREE + 2 * KCS_SPEC_MAX_TARGETS], base_g[KCS_SPEC_MAX_TARGETS];
    for (size_t i = 0; i < c.n; i++)
        x0[i] = spec->free[i].base;
    int rc = apply_and_eval(&c, x0, base_g);
    if (rc) {
        if (err)
            *err = c.err;
        free(c.w);
        return rc;
    }
    for (size_t j = 0; j < c.m; j++) {
        c.scale[j] = kcs_target__target_scale(&spec->targets[j], base_g[j]);
        c.gref[j] = target_ref(&spec->targets[j]);
        c.base_val[j] = base_g[j];
        if (spec->targets[j].form != KCS_TARGET_FORM_METRIC)
            kcs_spec_target_eval(NULL, &c.base_val[j], &spec->targets[j], c.w, NULL);
    }
    const int mode = spec->objective == KCS_SPEC_WEIGHTED_ERRORS ? MODE_WEIGHTED : MODE_LEAST_CHANGE;
    kcs_error e;
    memset(&e, 0, sizeof e);
    c.failed = 0;
    if (o->starts > 1 && mode == MODE_LEAST_CHANGE) {
        rc = multi_start(out, &c, x0, o, &e);
        if (rc)
            goto fail;
    }
    rc = o->stop && *o->stop ? KCS_ENOCONVERGE : run_mode(&out->run, &c, mode, x0, o, &e);
    out->starts = o->starts > 1 ? o->starts : 1;
    if (!out->solved)
        out->solved = 1;
    if (o->stop && *o->stop) {
        /* Interrupted: report the last iterate as what it is, and nothing else. */
        out->interrupted = 1;
        /* The last iterate of the run, or the best optimum the finished starts found. */
        const double *xp = out->run.x ? out->run.x : (out->n_optima ? out->optima[0].x : NULL);
        if (xp)
            fill_outcome(out, &c, xp, base_g);
        if (out->run.x)
            snprintf(out->message, sizeof out->message,
                     "interrupted after %zu iterations: the last iterate is shown, not an optimum",
                     out->run.iterations);
        else if (xp)
            snprintf(out->message, sizeof out->message,
                     "interrupted during the multi-start: the best of the finished starts is shown");
        else
            snprintf(out->message, sizeof out->message, "interrupted before any result");
        out->status = KCS_ENOCONVERGE;
        kcs_error_set(err, KCS_ENOCONVERGE, (kcs_srcloc){0}, "%s", out->message);
        if (xp) {
            out->optimum = c.w;
            c.w = NULL;
        }
        free(c.w);
        return out->status;
    }
    if (o->derivative_test)
        out->derivative_errors = out->run.derivative_errors;
    int have_point = out->run.x != NULL;
    if (have_point)
        fill_outcome(out, &c, out->run.x, base_g);
    if (mode == MODE_WEIGHTED) {
        /* Soft targets: the best compromise is the answer; say whether all were met. */
        out->status = rc;
        if (rc == KCS_OK && !all_met(out)) {
            snprintf(out->message, sizeof out->message,
                     "best compromise of the weighted errors: not every target is met");
            out->status = KCS_EINFEASIBLE;
            kcs_error_set(err, KCS_EINFEASIBLE, (kcs_srcloc){0}, "%s", out->message);
        } else if (rc == KCS_OK) {
            snprintf(out->message, sizeof out->message, "every target met");
        } else {
            /* Say why; the point, if Ipopt left one, is its last iterate, not a compromise. */
            run_failure(out, &c, &e, have_point ? "the weighted-errors solve did not converge"
                                                : "optimisation failed", err);
        }
    } else if (rc == KCS_OK && have_point && all_met(out)) {
        snprintf(out->message, sizeof out->message, "every target met with the least change");
        out->status = KCS_OK;
    } else if (rc == KCS_OK || rc == KCS_EINFEASIBLE || rc == KCS_ENOCONVERGE) {
        /* The targets cannot all be met (or Ipopt could not tell): measure by how much. */
        for (size_t j = 0; j < c.m; j++) {
            x0[c.n + j] = kcs_target__excess(&spec->targets[j], base_g[j]) / c.scale[j] *
                          (base_g[j] > spec->targets[j].q_max ? 1.0 : 0.0);
            x0[c.n + c.m + j] = kcs_target__excess(&spec->targets[j], base_g[j]) / c.scale[j] *
                                (base_g[j] < spec->targets[j].q_min ? 1.0 : 0.0);
        }
        kcs_error e2;
        c.failed = 0;
        int rc2 = run_mode(&out->run, &c, MODE_ELASTIC, x0, o, &e2);
        if (rc2 == KCS_OK && out->run.x) {
            fill_outcome(out, &c, out->run.x, base_g);
            out->elastic = 1;
            if (all_met(out)) {
                snprintf(out->message, sizeof out->message,
                         "every target met (found through the elastic problem; the direct solve "
                         "did not converge)");
                out->status = KCS_OK;
            } else {
                snprintf(out->message, sizeof out->message,
                         "the targets cannot all be met within the bounds: the smallest violations "
                         "are shown");
                out->status = KCS_EINFEASIBLE;
                kcs_error_set(err, KCS_EINFEASIBLE, (kcs_srcloc){0}, "%s", out->message);
            }
        } else {
            out->status = rc2 ? rc2 : rc;
            snprintf(out->message, sizeof out->message, "no solution: %.200s",
                     rc2 ? e2.message : e.message);
            if (err)
                *err = rc2 ? e2 : e;
        }
    } else {
        out->status = rc;
        run_failure(out, &c, &e, "optimisation failed", err);
    }
    if (out->run.x) {
        out->optimum = c.w; /* holds the reported point (fill_outcome applied it) */
        c.w = NULL;
    }
    free(c.w);
    return out->status;
fail:
    out->status = rc;
    snprintf(out->message, sizeof out->message, "optimisation failed: %.200s", e.message);
    if (err)
        *err = e;
    free(c.w);
    return rc;
}

int kcs_target_optimise(kcs_target_result *out, const kcs_spec *spec,
                        const kcs_target_options *opts, kcs_error *err)
{
    const kcs_target_options defaults = KCS_TARGET_OPTIONS_INIT;
    const kcs_target_options *o = opts ? opts : &defaults;
    if (!spec || !spec->base || spec->n_free == 0 || spec->n_targets == 0)
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "spec has no free parameter or target");
    kcs_target_result_dispose(out);
    kcs_target_result_init(out);
    kcs_spec_evaluator *ev;
    int rc = kcs_spec_evaluator_new(&ev, spec, NULL, err);
    if (rc)
        return rc;
    rc = optimise(out, spec, o, ev, err);
    kcs_spec_evaluator_free(ev);
    return rc;
}
