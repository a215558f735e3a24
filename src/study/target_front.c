/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: trade-off fronts of two targets by the epsilon-constraint method
 * (include/kcsteer/target_front.h, docs/optimise.md "Trade-off fronts"). Two solves first
 * find the range of B that the other targets allow (B minimised, then maximised, within its
 * own wanted range); then, for each of N values of B across it, A's metric is optimised
 * with B held there and every other target a constraint. Variables and targets are scaled
 * as in target.c (bound range; tolerance or half range); a 1e-6 least-change term makes a
 * point unique where A and B leave some parameters free.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <kcsteer/optim.h>
#include <kcsteer/pool.h>
#include <kcsteer/study.h>
#include <kcsteer/target_front.h>

#include "../base/base.h"

#define CHANGE_WEIGHT 1e-6

enum { RANGE_MIN, RANGE_MAX, POINT, FEASIBLE };

typedef struct fctx {
    const kcs_spec *spec;
    kcs_spec_evaluator *ev;
    size_t n, ia, ib;
    int mode;                     ///< RANGE_MIN, RANGE_MAX (of B) or POINT (A, B held)
    double sign_a, held_b;        ///< POINT: +1 minimise A, -1 maximise; B's value
    double ps[KCS_SPEC_MAX_FREE], typ[KCS_SPEC_MAX_FREE], base[KCS_SPEC_MAX_FREE];
    double lo[KCS_SPEC_MAX_FREE], hi[KCS_SPEC_MAX_FREE];
    double ts[KCS_SPEC_MAX_TARGETS], ref[KCS_SPEC_MAX_TARGETS];
    size_t row[KCS_SPEC_MAX_TARGETS], m;  ///< the targets constrained, in order
    double cx[KCS_SPEC_MAX_FREE], cq[KCS_SPEC_MAX_TARGETS];
    int cached;
} fctx;

static double param_scale(const kcs_spec_param *p)
{
    const double span = p->upper - p->lower, unit = p->field.default_scale > 0.0 ? p->field.default_scale : 1.0;
    const double cap = 100.0 * fmax(fmax(fabs(p->base), unit), p->typical);
    return isfinite(span) && span > 0.0 && span <= cap ? span : cap;
}

static int eval_at(fctx *c, const double *x)
{
    if (c->cached && memcmp(x, c->cx, c->n * sizeof *x) == 0)
        return KCS_OK;
    double val[KCS_SPEC_MAX_TARGETS];
    int st[KCS_SPEC_MAX_TARGETS];
    c->cached = 0;
    if (kcs_spec_eval_targets(c->cq, val, st, c->ev, x, NULL) != 0)
        return KCS_ENUMERIC;
    memcpy(c->cx, x, c->n * sizeof *x);
    c->cached = 1;
    return KCS_OK;
}

static int cb_f(const double *x, double *obj, void *payload)
{
    fctx *c = payload;
    int rc = eval_at(c, x);
    if (rc)
        return rc;
    double f = 0.0;
    for (size_t i = 0; i < c->n; i++) {
        const double d = (x[i] - c->base[i]) / c->ps[i];
        f += CHANGE_WEIGHT * d * d;
    }
    if (c->mode == FEASIBLE)
        f /= CHANGE_WEIGHT;
    else if (c->mode == POINT)
        f += c->sign_a * (c->cq[c->ia] - c->ref[c->ia]) / c->ts[c->ia];
    else
        f += (c->mode == RANGE_MIN ? 1.0 : -1.0) * (c->cq[c->ib] - c->ref[c->ib]) / c->ts[c->ib];
    *obj = f;
    return KCS_OK;
}

static int cb_g(const double *x, double *gx, void *payload)
{
    fctx *c = payload;
    int rc = eval_at(c, x);
    if (rc)
        return rc;
    for (size_t k = 0; k < c->m; k++) {
        const size_t j = c->row[k];
        gx[k] = (c->cq[j] - (c->mode == POINT && j == c->ib ? c->held_b : c->ref[j])) / c->ts[j];
    }
    return KCS_OK;
}

/* Scale and reference of target j: the tolerance or half range around the middle, else 5 %
 * of the limit's or the base value's magnitude around the limit. */
static void target_scale(fctx *c, size_t j, double base_q)
{
    const kcs_spec_target *t = &c->spec->targets[j];
    if (isfinite(t->q_min) && isfinite(t->q_max) && t->q_max > t->q_min) {
        c->ts[j] = 0.5 * (t->q_max - t->q_min);
        c->ref[j] = 0.5 * (t->q_max + t->q_min);
        return;
    }
    c->ref[j] = isfinite(t->q_min) ? t->q_min : t->q_max;
    c->ts[j] = fmax(0.05 * fmax(fabs(c->ref[j]), isfinite(base_q) ? fabs(base_q) : 0.0), 1e-6);
}

/* One solve from @p x0 in the current mode; the point's fields from its end. */
static void solve(kcs_front_point *pt, fctx *c, const double *x0, const kcs_front_options *o)
{
    double gl[KCS_SPEC_MAX_TARGETS], gu[KCS_SPEC_MAX_TARGETS];
    for (size_t k = 0; k < c->m; k++) {
        const size_t j = c->row[k];
        const kcs_spec_target *t = &c->spec->targets[j];
        if (c->mode == POINT && j == c->ib) {
            gl[k] = gu[k] = 0.0;
            continue;
        }
        gl[k] = isfinite(t->q_min) ? (t->q_min - c->ref[j]) / c->ts[j] : -HUGE_VAL;
        gu[k] = isfinite(t->q_max) ? (t->q_max - c->ref[j]) / c->ts[j] : HUGE_VAL;
    }
    kcs_optim_nlp nlp = {c->n, c->m, c->lo, c->hi, x0, c->typ, gl, gu, {cb_f, c->m ? cb_g : NULL, NULL, NULL},
                         c, c->ps};
    kcs_optim_options oo = KCS_OPTIM_OPTIONS_INIT;
    oo.tol = o->tol;
    oo.max_iter = o->max_iter;
    oo.stop = o->stop;
    kcs_optim_result r = KCS_OPTIM_RESULT_INIT;
    c->cached = 0;
    pt->status = kcs_optim_nlp_run(&r, &nlp, &oo, NULL);
    pt->iterations = r.iterations;
    pt->held_b = c->held_b;
    const double *x = r.x ? r.x : x0;
    memcpy(pt->x, x, c->n * sizeof *x);
    for (size_t i = 0; i < c->n; i++) {
        pt->at_lower[i] = x[i] <= c->lo[i] + 1e-6 * c->ps[i];
        pt->at_upper[i] = x[i] >= c->hi[i] - 1e-6 * c->ps[i];
    }
    double val[KCS_SPEC_MAX_TARGETS];
    c->cached = 0;
    if (kcs_spec_eval_targets(NULL, val, NULL, c->ev, x, NULL) == 0) {
        pt->a = val[c->ia];
        pt->b = val[c->ib];
    } else {
        pt->a = pt->b = (double)NAN;
        if (pt->status == KCS_OK)
            pt->status = KCS_ENUMERIC;
    }
    kcs_optim_result_dispose(&r);
}

typedef struct sweep {
    fctx *c;
    const kcs_front_options *o;
    kcs_front_point *pt;
    size_t n, jobs;
    const double *x_lo, *x_hi;    ///< the range solves' end points: the warm starts of the runs
} sweep;

/* Points [k0, k1): each from its neighbour; the first from the range ends interpolated. */
static void sweep_run(sweep *s, size_t k0, size_t k1, int fd)
{
    fctx *c = s->c;
    double x0[KCS_SPEC_MAX_FREE];
    const double u = s->n > 1 ? (double)k0 / (double)(s->n - 1) : 0.0;
    for (size_t i = 0; i < c->n; i++)
        x0[i] = (1.0 - u) * s->x_lo[i] + u * s->x_hi[i];
    c->mode = POINT;
    for (size_t k = k0; k < k1; k++) {
        kcs_front_point *pt = &s->pt[k];
        c->held_b = s->pt[k].held_b;
        solve(pt, c, x0, s->o);
        if (pt->status == KCS_OK)
            memcpy(x0, pt->x, c->n * sizeof *x0);
        for (size_t left = sizeof *pt, done = 0; fd >= 0 && left;) {
            ssize_t got = write(fd, (const char *)pt + done, left);
            if (got <= 0)
                return;
            done += (size_t)got;
            left -= (size_t)got;
        }
    }
}

static void chunk(const sweep *s, unsigned w, size_t *k0, size_t *k1)
{
    const size_t per = (s->n + s->jobs - 1) / s->jobs;
    *k0 = w * per < s->n ? w * per : s->n;
    *k1 = *k0 + per < s->n ? *k0 + per : s->n;
}

static int sweep_worker(void *arg, unsigned w, int fd)
{
    sweep *s = arg;
    size_t k0, k1;
    chunk(s, w, &k0, &k1);
    sweep_run(s, k0, k1, fd);
    close(fd);
    return 0;
}

/* The points in @p jobs processes, each a contiguous run (warm starts stay neighbours). */
static int sweep_all(sweep *s, kcs_error *err)
{
    if (s->jobs <= 1) {
        sweep_run(s, 0, s->n, -1);
        return KCS_OK;
    }
    pid_t pid[64];
    int fd[64];
    if (kcs_pool_start(pid, fd, (unsigned)s->jobs, sweep_worker, s) != 0)
        return kcs_error_set(err, KCS_ERROR, NOLOC, "cannot start a worker: %s", strerror(errno));
    int rc = KCS_OK;
    /* A run's records fit a pipe (KCS_FRONT_MAX_POINTS of them), so reading the runs in
     * order blocks no worker. */
    for (unsigned w = 0; w < s->jobs; w++) {
        size_t k0, k1;
        chunk(s, w, &k0, &k1);
        char *b = (char *)&s->pt[k0];
        for (size_t left = (k1 - k0) * sizeof *s->pt; left && !rc;) {
            ssize_t got = read(fd[w], b, left);
            if (got < 0 && errno == EINTR)
                continue;
            if (got <= 0)
                rc = KCS_ERROR;
            else
                b += got, left -= (size_t)got;
        }
    }
    for (unsigned w = 0; w < s->jobs; w++) {
        int st = 0;
        close(fd[w]);
        if (waitpid(pid[w], &st, 0) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0)
            rc = KCS_ERROR;
    }
    return rc ? kcs_error_set(err, KCS_ERROR, NOLOC, "a front worker process failed") : KCS_OK;
}

int kcs_target_front_find(size_t *index, const kcs_spec *spec, const char *name, kcs_error *err)
{
    size_t found = 0, count = 0;
    unsigned long k;
    char tail;
    if (sscanf(name, "targets[%lu%c", &k, &tail) == 2 && tail == ']' && strchr(name, ']')[1] == '\0') {
        if (k >= spec->n_targets)
            return kcs_error_set(err, KCS_EINVAL, NOLOC, "%s: the spec has %zu targets", name,
                                 spec->n_targets);
        found = k;
    } else {
        for (size_t j = 0; j < spec->n_targets; j++)
            if (strcmp(spec->targets[j].name, name) == 0 && count++ == 0)
                found = j;
        if (count == 0)
            return kcs_error_set(err, KCS_EINVAL, NOLOC, "%.80s is not a metric of the spec's targets",
                                 name);
        if (count > 1)
            return kcs_error_set(err, KCS_EINVAL, NOLOC, "%.80s is the metric of %zu targets: name one "
                                 "as targets[N]", name, count);
    }
    if (spec->targets[found].form != KCS_TARGET_FORM_METRIC)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "%.80s cannot be on a front: %s", name,
                             spec->targets[found].form == KCS_TARGET_FORM_VALVE_END
                                 ? "it is a valve curve's relief constraint"
                                 : "a speed target is constrained through K/L; put K_deg_per_g on the front");
    *index = found;
    return KCS_OK;
}

void kcs_front_result_dispose(kcs_front_result *r)
{
    if (!r)
        return;
    free(r->point);
    r->point = NULL;
    r->n = 0;
}

static int setup(fctx *c, kcs_front_result *out, const kcs_spec *spec, size_t ia, size_t ib, kcs_error *err)
{
    c->spec = spec;
    c->n = spec->n_free;
    c->ia = ia;
    c->ib = ib;
    for (size_t i = 0; i < c->n; i++) {
        const kcs_spec_param *p = &spec->free[i];
        c->ps[i] = param_scale(p);
        c->typ[i] = p->typical > 0.0 ? p->typical : fmax(fabs(p->base), c->ps[i]);
        c->base[i] = p->base;
        c->lo[i] = p->lower;
        c->hi[i] = p->upper;
    }
    int rc = kcs_spec_evaluator_new(&c->ev, spec, NULL, err);
    if (rc)
        return rc;
    double q[KCS_SPEC_MAX_TARGETS], val[KCS_SPEC_MAX_TARGETS];
    if (kcs_spec_eval_targets(q, val, NULL, c->ev, c->base, err) != 0)
        return KCS_ENUMERIC;
    out->base_a = val[ia];
    out->base_b = val[ib];
    for (size_t j = 0; j < spec->n_targets; j++) {
        target_scale(c, j, q[j]);
        if (j != ia)
            c->row[c->m++] = j;
    }
    const kcs_spec_target *ta = &spec->targets[ia];
    out->maximise_a = isfinite(ta->q_min) && !isfinite(ta->q_max);
    c->sign_a = out->maximise_a ? -1.0 : 1.0;
    return KCS_OK;
}

int kcs_target_front(kcs_front_result *out, const kcs_spec *spec, size_t target_a, size_t target_b,
                     const kcs_front_options *opts, kcs_error *err)
{
    const kcs_front_options def = KCS_FRONT_OPTIONS_INIT;
    const kcs_front_options *o = opts ? opts : &def;
    memset(out, 0, sizeof *out);
    if (!spec || target_a >= spec->n_targets || target_b >= spec->n_targets || target_a == target_b ||
        o->points < 2 || o->points > KCS_FRONT_MAX_POINTS || o->jobs < 1 || o->jobs > 64)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "invalid front arguments");
    out->target_a = target_a;
    out->target_b = target_b;
    static fctx zero;
    fctx *c = malloc(sizeof *c);
    if (!c)
        return kcs_error_set(err, KCS_ENOMEM, NOLOC, "out of memory");
    *c = zero;
    int rc = setup(c, out, spec, target_a, target_b, err);
    /* The least change that meets every target but A's: a feasible start for the ends. */
    kcs_front_point ends[3];
    c->mode = FEASIBLE;
    if (rc == KCS_OK) {
        solve(&ends[2], c, c->base, o);
        if (ends[2].status != KCS_OK)
            rc = kcs_error_set(err, KCS_EINFEASIBLE, NOLOC, "the targets other than %s cannot be met "
                               "together (Ipopt: %s)", spec->targets[target_a].name,
                               kcs_strerror(ends[2].status));
    }
    for (int e = 0; rc == KCS_OK && e < 2; e++) {
        c->mode = e ? RANGE_MAX : RANGE_MIN;
        solve(&ends[e], c, ends[2].x, o);
        if (ends[e].status != KCS_OK)
            rc = kcs_error_set(err, KCS_EINFEASIBLE, NOLOC, "the other targets leave no range of %s "
                               "(Ipopt: %s)", spec->targets[target_b].name, kcs_strerror(ends[e].status));
    }
    if (rc == KCS_OK) {
        out->b_lo = ends[0].b;
        out->b_hi = ends[1].b;
        out->point = calloc(o->points, sizeof *out->point);
        if (!out->point)
            rc = kcs_error_set(err, KCS_ENOMEM, NOLOC, "out of memory");
    }
    if (rc == KCS_OK) {
        out->n = o->points;
        for (size_t k = 0; k < out->n; k++)
            out->point[k].held_b = out->b_lo + (out->b_hi - out->b_lo) * (double)k / (double)(out->n - 1);
        sweep s = {c, o, out->point, out->n, o->jobs < out->n ? o->jobs : out->n, ends[0].x, ends[1].x};
        rc = sweep_all(&s, err);
        out->interrupted = o->stop && *o->stop;
    }
    kcs_spec_evaluator_free(c->ev);
    free(c);
    if (rc)
        kcs_front_result_dispose(out);
    return rc;
}
