/* SPDX-License-Identifier: MIT */
/* kcsteer: what a spec report adds: the outcome, the targets and free parameters, the
 * optimiser's history and the design space around the result (docs/report.md). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/budget.h>
#include <kcsteer/metrics.h>
#include <kcsteer/oncentre.h>
#include <kcsteer/report.h>
#include <kcsteer/steering.h>
#include <kcsteer/steering_curves.h>
#include <kcsteer/study.h>
#include <kcsteer/sweep.h>
#include <kcsteer/target_front.h>

#include "report_section_priv.h"

/* The wanted range in the unit the spec was written in ("70 to 95 km/h"). */
static void target_range_text(char *buf, size_t size, const kcs_spec_target *t)
{
    kcs_spec_target_range_text(buf, size, t);
}

/* A target's value in its written unit, "none: understeer" for a speed that does not
 * exist, "unbounded" for an infinite margin. */
static const char *target_value_text(char *buf, size_t size, const kcs_spec_target *t, double v,
                                     double q, int digits)
{
    const char *why = isfinite(v) ? NULL : kcs_spec_target_none(t, q);
    if (why)
        snprintf(buf, size, "%s", why);
    else if (isinf(v))
        snprintf(buf, size, "%s", v > 0.0 ? "unbounded" : "none");
    else
        kcs_spec_target_format(buf, size, t, v, digits);
    return buf;
}

/* A value of the metric itself: as target_value_text, or its word (limit_axle: "front"). */
static const char *metric_value_text(char *buf, size_t size, const kcs_spec_target *t, double v,
                                     double q)
{
    const char *word = kcs_spec_target_word(t, v);
    if (!word)
        return target_value_text(buf, size, t, v, q, 5);
    snprintf(buf, size, "%s", word);
    return buf;
}

void kcs_report__outcome(rep *r, const kcs_spec *s, const kcs_target_result *res)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "outcome", "Outcome");
    if (res->status == KCS_OK) {
        rdoc_callout(d, "pass", "Every target is met: %s", res->message);
        return;
    }
    rdoc_callout(d, "fail", "The targets are not met: %s", res->message);
    if (!res->elastic)
        return;
    rdoc_para(d, "Diagnosis: the targets conflict within the bounds. The point reported is the "
                 "elastic problem's, the smallest total violation (each target weighed by its "
                 "width); each violated target, by how much and what holds it back:");
    for (size_t j = 0; j < s->n_targets; j++) {
        const kcs_target_outcome *o = &res->target[j];
        if (o->met)
            continue;
        char range[96], got[48], by[48];
        const kcs_spec_target *t = &s->targets[j];
        target_range_text(range, sizeof range, t);
        rdoc_list_item(d, "`%s` (at %s): achieved %s against %s, %s outside%s%s", t->name,
                       t->conditions[0] ? t->conditions : "-",
                       metric_value_text(got, sizeof got, t, o->achieved, o->achieved_q), range,
                       target_value_text(by, sizeof by, t, o->violation, o->achieved_q, 4),
                       o->limited_by[0] ? "; limited by " : "", o->limited_by);
    }
    rdoc_list_end(d);
}

void kcs_report__parameters(rep *r, const kcs_spec *s, const kcs_target_result *res)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "parameters", "Baseline and optimised parameters");
    rdoc_para(d, "Free parameters in their design-file units. A bound multiplier is Ipopt's z: "
                 "the objective's rate of change per unit of that bound (SI) while the bound is "
                 "active.");
    const char *hdr[] = {"parameter", "lower", "baseline", "optimised", "upper", "change",
                         "active bound", "bound multiplier"};
    rdoc_table_begin(d, 8, hdr);
    for (size_t i = 0; i < s->n_free; i++) {
        const kcs_spec_param *p = &s->free[i];
        const kcs_target_param *q = &res->param[i];
        char name[96], lo[48], base[48], opt[48], hi[48], ch[48], mult[32];
        snprintf(name, sizeof name, "`%s`", p->path);
        field_text(lo, sizeof lo, &p->field, p->lower);
        field_text(base, sizeof base, &p->field, q->base);
        field_text(opt, sizeof opt, &p->field, q->optimum);
        field_text(hi, sizeof hi, &p->field, p->upper);
        if (fabs(q->optimum - q->base) <= 1e-9 * (p->upper - p->lower))
            snprintf(ch, sizeof ch, "~0");
        else
            field_text(ch, sizeof ch, &p->field, q->optimum - q->base);
        const char *active = q->at_lower ? "lower" : q->at_upper ? "upper" : "-";
        rfmt(mult, sizeof mult, q->at_lower ? q->mult_lower : q->at_upper ? q->mult_upper : (double)NAN, 4);
        if (!q->at_lower && !q->at_upper)
            snprintf(mult, sizeof mult, "-");
        rdoc_table_row(d, (const char *[]){name, lo, base, opt, hi, ch, active, mult});
    }
    rdoc_table_end(d);
}

void kcs_report__targets(rep *r, const kcs_spec *s, const kcs_target_result *res)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "targets", "Targets");
    const char *hdr[] = {"metric", "at (ay, speed, frequency)", "target", "baseline", "achieved", "margin",
                         "result", "multiplier"};
    rdoc_table_begin(d, 8, hdr);
    for (size_t j = 0; j < s->n_targets; j++) {
        const kcs_spec_target *t = &s->targets[j];
        const kcs_target_outcome *o = &res->target[j];
        char name[96], range[96], base[48], ach[48], mar[48], mult[32];
        snprintf(name, sizeof name, "`%s`", t->name);
        target_range_text(range, sizeof range, t);
        target_value_text(mar, sizeof mar, t, o->margin, (double)NAN, 4);
        /* A met target on its limit: the optimiser's tolerance, not a shortfall. */
        if (o->met && isfinite(o->margin) && fabs(o->margin) <= 1e-6 * fmax(1.0, fabs(o->achieved))) {
            kcs_spec_target_format(mar, sizeof mar - 20, t, 0.0, 4);
            strcat(mar, " (on the limit)");
        }
        rdoc_table_row(d, (const char *[]){name, t->conditions[0] ? t->conditions : "-", range,
                                           metric_value_text(base, sizeof base, t, o->base_value, o->base_q),
                                           metric_value_text(ach, sizeof ach, t, o->achieved, o->achieved_q),
                                           mar,
                                           o->met ? "pass" : "FAIL",
                                           rfmt(mult, sizeof mult, o->multiplier, 4)});
    }
    rdoc_table_end(d);
    if (res->elastic)
        return;
    rdoc_para(d, "What each target costs: moving an active limit by one unit of its metric "
                 "changes the optimal objective (%s) by minus its multiplier. A target with a "
                 "multiplier near 0 is not what sets the design.",
              kcs_spec_objective_name(s->objective));
    for (size_t j = 0; j < s->n_targets; j++) {
        const kcs_spec_target *t = &s->targets[j];
        double lam = res->target[j].multiplier;
        /* Active: on its limit (margin ~ 0) with a multiplier that is not round-off. */
        double size = fmax(1.0, fabs(res->target[j].achieved));
        if (!isfinite(lam) || fabs(lam) < 1e-7 || res->target[j].margin > 1e-5 * size) {
            rdoc_list_item(d, "`%s`: inactive (multiplier %.2g); it costs nothing at the optimum.",
                           t->name, lam);
            continue;
        }
        const char *limit = lam > 0 ? "upper" : "lower";
        rdoc_list_item(d, "`%s`: the %s limit is active; raising it by 1 %s changes the objective "
                          "by %+.4g (objective at the optimum %.4g).",
                       t->name, limit, t->metric->unit[0] ? t->metric->unit : "(1)", -lam,
                       res->run.objective);
    }
    rdoc_list_end(d);
}

void kcs_report__history(rep *r, const kcs_target_result *res)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "history", "Iteration history");
    size_t n = res->run.history_len;
    rdoc_para(d, "Ipopt: %s (%s), %zu iterations, objective %.6g%s; %zu objective and %zu "
                 "constraint evaluations (finite differences included).",
              res->run.message, res->run.backend_status_name, res->run.iterations,
              res->run.objective, res->elastic ? " (elastic problem)" : "", res->run.f_evals,
              res->run.g_evals);
    if (n == 0)
        return;
    double *buf = malloc(4 * n * sizeof *buf);
    if (!buf) {
        r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
        return;
    }
    double *k = buf, *f = buf + n, *pr = buf + 2 * n, *du = buf + 3 * n;
    const char *hdr[] = {"iteration", "objective", "primal infeasibility", "dual infeasibility"};
    rdoc_table_begin(d, 4, hdr);
    for (size_t i = 0; i < n; i++) {
        const kcs_optim_iter *it = &res->run.history[i];
        k[i] = (double)i;
        f[i] = it->objective > 0 ? log10(it->objective) : (double)NAN;
        pr[i] = it->infeasibility > 0 ? log10(it->infeasibility) : (double)NAN;
        du[i] = it->dual_infeasibility > 0 ? log10(it->dual_infeasibility) : (double)NAN;
        char a[32], b[32], c[32], e[32];
        snprintf(a, sizeof a, "%zu%s", i, it->restoration ? "r" : "");
        rdoc_table_row(d, (const char *[]){a, rfmt(b, sizeof b, it->objective, 6),
                                           rfmt(c, sizeof c, it->infeasibility, 3),
                                           rfmt(e, sizeof e, it->dual_infeasibility, 3)});
    }
    rdoc_table_end(d);
    kcs_plot p = {.title = "Convergence", .xlabel = "iteration (1)",
                  .ylabel = "log10 of the value (1)", .n_series = 3,
                  .series = {{"objective", k, f, n, KCS_PLOT_LINE_POINTS},
                             {"primal infeasibility", k, pr, n, KCS_PLOT_LINE_POINTS},
                             {"dual infeasibility", k, du, n, KCS_PLOT_DASHED}}};
    rdoc_figure(d, "history", &p, "Ipopt's iterations: objective and the primal and dual "
                                  "infeasibilities (log scale; a zero is not drawn).");
    free(buf);
}

static const char *method_name(kcs_explore_method m)
{
    static const char *const names[] = {"grid", "Sobol", "Latin hypercube", "tolerance Monte Carlo"};
    return names[m];
}

/* The explore statistics of each target as `kcsteer explore` keeps them: a pilot of the
 * first samples fixes each histogram's range (widened by a tenth on each side, values
 * beyond it counted at the edges), then every sample is added in constant memory. */
enum { EXPLORE_PILOT = 1000, EXPLORE_BINS = 20 };

static int stats_from_pilot(kcs_explore_stat **st, size_t m, const double *pilot, size_t n0)
{
    for (size_t j = 0; j < m; j++) {
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (size_t k = 0; k < n0; k++)
            if (isfinite(pilot[k * m + j]))
                lo = fmin(lo, pilot[k * m + j]), hi = fmax(hi, pilot[k * m + j]);
        double w = 0.1 * (hi - lo);
        if (!(st[j] = kcs_explore_stat_new(lo - w, hi + w, EXPLORE_BINS)))
            return -1;
        for (size_t k = 0; k < n0; k++)
            kcs_explore_stat_add(st[j], pilot[k * m + j]);
    }
    return 0;
}

void kcs_report__explore(rep *r, const kcs_spec *s)
{
    rdoc *d = &r->doc;
    const kcs_report_options *o = r->opt;
    if (o->samples == 0)
        return;
    progress(r, "design-space exploration");
    rdoc_heading(d, 2, "explore", "Design space: %s", method_name(o->explore));
    kcs_explore_plan plan;
    kcs_error e = {0};
    if (kcs_explore_plan_init(&plan, s, o->explore, KCS_EXPLORE_NORMAL, o->samples, o->seed, &e)) {
        note_error(r, "The exploration", &e);
        return;
    }
    size_t n = (size_t)plan.n_samples, m = s->n_targets, nf = s->n_free;
    size_t n0 = n < EXPLORE_PILOT ? n : EXPLORE_PILOT;
    double *x = malloc(KCS_EXPLORE_BLOCK * nf * sizeof *x);
    double *pilot = malloc(n0 * m * sizeof *pilot);
    kcs_explore_stat **st = calloc(m, sizeof *st);
    kcs_spec_evaluator *ev = NULL;
    if (!x || !pilot || !st || kcs_spec_evaluator_new(&ev, s, NULL, NULL)) {
        free(x), free(pilot), free(st);
        r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
        return;
    }
    size_t all_met = 0, failed = 0, met[KCS_SPEC_MAX_TARGETS] = {0};
    size_t next_tenth = 1;
    for (size_t first = 0; first < n; first += KCS_EXPLORE_BLOCK) {
        size_t count = n - first < KCS_EXPLORE_BLOCK ? n - first : KCS_EXPLORE_BLOCK;
        if (rdoc_stopped(d))
            goto out;
        /* After the first block (the run has started), then every tenth. */
        if (o->progress && first > 0 && (first == KCS_EXPLORE_BLOCK || first * 10 >= next_tenth * n)) {
            kcs_message(&o->message, "kcsteer report: design space: %zu of %zu samples\n",
                        first, n);
            next_tenth = first * 10 / n + 1;
        }
        if (kcs_explore_samples(&plan, first, count, x, &e)) {
            note_error(r, "The exploration", &e);
            goto out;
        }
        for (size_t k = 0; k < count; k++) {
            size_t i = first + k;
            double y_all[KCS_SPEC_MAX_TARGETS];
            failed += kcs_spec_eval(y_all, NULL, ev, x + k * nf, NULL);
            int all = 1;
            for (size_t j = 0; j < m; j++) {
                const double y = y_all[j];
                int ok = kcs_explore_margin(&s->targets[j], y) >= 0.0;
                met[j] += (size_t)ok, all &= ok;
                if (i < n0)
                    pilot[i * m + j] = y;
                else
                    kcs_explore_stat_add(st[j], y);
            }
            all_met += (size_t)all;
            if (i + 1 == n0 && stats_from_pilot(st, m, pilot, n0)) {
                r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
                goto out;
            }
        }
    }
    if (o->explore == KCS_EXPLORE_MONTECARLO)
        rdoc_para(d, "%zu samples, each free parameter normal about its baseline with sigma = "
                     "(upper - lower)/6 (seed %llu): the bounds are read as +/- 3 sigma "
                     "tolerances.", n, (unsigned long long)o->seed);
    else
        rdoc_para(d, "%zu samples of the free parameters' box (%s).", n, method_name(o->explore));
    rdoc_para(d, "Probability of meeting every target: %.4g %% (%zu of %zu samples)%s. "
                 "Percentiles come from fine histograms, as `kcsteer explore` gives them.",
              100.0 * (double)all_met / (double)n, all_met, n,
              failed ? "; a metric that could not be computed counts as a miss" : "");
    const char *hdr[] = {"metric", "target", "P(met)", "min", "P5", "P50", "P95", "max"};
    rdoc_table_begin(d, 8, hdr);
    for (size_t j = 0; j < m; j++) {
        const kcs_spec_target *t = &s->targets[j];
        const kcs_explore_summary *sj = kcs_explore_stat_summary(st[j]);
        char name[96], range[96], pm[32], q[5][32];
        snprintf(name, sizeof name, "`%s`", t->name);
        target_range_text(range, sizeof range, t);
        snprintf(pm, sizeof pm, "%.4g %%", 100.0 * (double)met[j] / (double)n);
        int any = sj->n > 0;
        rfmt(q[0], sizeof q[0], any ? sj->min : (double)NAN, 5);
        rfmt(q[1], sizeof q[1], any ? kcs_explore_stat_quantile(st[j], 0.05) : (double)NAN, 5);
        rfmt(q[2], sizeof q[2], any ? kcs_explore_stat_quantile(st[j], 0.50) : (double)NAN, 5);
        rfmt(q[3], sizeof q[3], any ? kcs_explore_stat_quantile(st[j], 0.95) : (double)NAN, 5);
        rfmt(q[4], sizeof q[4], any ? sj->max : (double)NAN, 5);
        rdoc_table_row(d, (const char *[]){name, range, pm, q[0], q[1], q[2], q[3], q[4]});
    }
    rdoc_table_end(d);
    /* Histograms drawn as steps, the target's limits marked. */
    for (size_t j = 0; j < m && d->status == KCS_OK; j++) {
        const kcs_spec_target *t = &s->targets[j];
        const kcs_explore_summary *sj = kcs_explore_stat_summary(st[j]);
        if (sj->n == 0)
            continue;
        double hx[2 * EXPLORE_BINS + 2], hy[2 * EXPLORE_BINS + 2];
        double lo = sj->lo, bw = (sj->hi - sj->lo) / EXPLORE_BINS;
        hx[0] = lo, hy[0] = 0.0;
        for (unsigned b = 0; b < EXPLORE_BINS; b++) {
            double share = 100.0 * (double)kcs_explore_stat_bin(st[j], b) / (double)n;
            hx[1 + 2 * b] = lo + bw * b, hy[1 + 2 * b] = share;
            hx[2 + 2 * b] = lo + bw * (b + 1), hy[2 + 2 * b] = share;
        }
        hx[2 * EXPLORE_BINS + 1] = sj->hi, hy[2 * EXPLORE_BINS + 1] = 0.0;
        char xl[128], title[160], id[96], cap[256];
        char name_buf[128];
        const char *label = strcmp(t->name, t->metric->name) == 0
                                ? kcs_report__metric_name(name_buf, sizeof name_buf, t->metric->name)
                                : t->name;
        snprintf(xl, sizeof xl, "%s (%s)", label, kcs_report__unit_label(t->metric->unit));
        snprintf(title, sizeof title, "Distribution of the %s", label);
        snprintf(id, sizeof id, "hist-%zu", j);
        kcs_plot p = {.title = title, .xlabel = xl, .ylabel = "share of samples per bin (%)",
                      .zero_y = 1, .n_series = 1,
                      .series = {{"samples", hx, hy, 2 * EXPLORE_BINS + 2, KCS_PLOT_LINE}}};
        if (isfinite(t->min))
            p.vline[p.n_vlines++] = (kcs_plot_vline){t->min, "target min"};
        if (isfinite(t->max))
            p.vline[p.n_vlines++] = (kcs_plot_vline){t->max, "target max"};
        int flat = !(sj->max - sj->min > 1e-4 * fmax(fabs(sj->min), fabs(sj->max)));
        snprintf(cap, sizeof cap, "Histogram of the %s (target `%s`) over the samples, 20 bins "
                                  "(values beyond the range in the edge bins); the dotted lines are "
                                  "the target's limits.%s", label, t->name,
                 flat ? " Every sample is the same to 1e-4: the free parameters do not move it." : "");
        rdoc_figure(d, id, &p, cap);
    }
out:
    for (size_t j = 0; j < m; j++)
        kcs_explore_stat_free(st[j]);
    free(x), free(pilot), free(st);
    kcs_spec_evaluator_free(ev);
}

/* The freed valve curves of @p s (kcs_vehicle_valve_field()), at most @p cap, in order. */
static size_t freed_curves(int *out, size_t cap, const kcs_spec *s)
{
    size_t n = 0;
    for (size_t i = 0; i < s->n_free && n < cap; i++) {
        const kcs_field_ref *f = &s->free[i].field;
        if (f->kind == KCS_FIELD_NUMBER || (n && out[n - 1] == f->curve))
            continue;
        out[n++] = f->curve;
    }
    return n;
}

static void curve_label(char *buf, size_t size, const kcs_vehicle *v, int c, const char *what)
{
    if (c < 0)
        snprintf(buf, size, "%s", what);
    else
        snprintf(buf, size, "%.4g km/h%s%s", v->steering.valve_family_speed_mps[c] * 3.6, what[0] ? " " : "", what);
}

/* Baseline and optimised valve curves (pressure vs torsion-bar torque), the knots, and the
 * steering-wheel torque vs ay they give at each freed curve's speed (docs/report.md). */
void kcs_report__valve(rep *r, const kcs_spec *s, const kcs_target_result *res)
{
    int cv[KCS_PLOT_MAX_SERIES / 2];
    const size_t nc = freed_curves(cv, sizeof cv / sizeof cv[0], s);
    const kcs_vehicle *base = kcs_design_vehicle(s->base);
    if (!nc || !res->optimum)
        return;
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "valve", "Valve curves");
    rdoc_para(d, "The freed valve curves at their knots, baseline and optimised (assist pressure "
                 "in MPa against torsion-bar torque in N*m).");
    enum { NT = 61, NA = 31 };
    static double x[KCS_PLOT_MAX_SERIES][NT], y[KCS_PLOT_MAX_SERIES][NT];
    char label[KCS_PLOT_MAX_SERIES][48];
    kcs_plot p = {.title = "Valve curves, baseline and optimised", .xlabel = "torsion-bar torque (N*m)",
                  .ylabel = "assist pressure (MPa)", .zero_y = 1};
    kcs_plot q = {.title = "Steering-wheel torque vs ay, baseline and optimised",
                  .xlabel = "lateral acceleration (g)", .ylabel = "steering-wheel torque, frictionless (N*m)",
                  .zero_y = 1};
    static double qa[KCS_PLOT_MAX_SERIES][NA], qt[KCS_PLOT_MAX_SERIES][NA];
    char qlabel[KCS_PLOT_MAX_SERIES][48];
    for (size_t i = 0; i < nc; i++) {
        const kcs_curve *a = kcs_vehicle_valve_curve(base, cv[i]), *b = kcs_vehicle_valve_curve(res->optimum, cv[i]);
        if (!a || !b)
            continue;
        char name[48];
        curve_label(name, sizeof name, base, cv[i], "");
        const char *hdr[] = {"torque (N*m)", "baseline (MPa)", "optimised (MPa)"};
        rdoc_para(d, "%s%s:", cv[i] < 0 ? "steering.valve_curve" : "steering.valve_curves at ", name);
        rdoc_table_begin(d, 3, hdr);
        for (size_t k = 0; k < b->n; k++) {
            char t0[32], t1[32], t2[32];
            rdoc_table_row(d, (const char *[]){rfmt(t0, sizeof t0, b->x[k], 4),
                                               rfmt(t1, sizeof t1, a->y[k] * 1e-6, 5),
                                               rfmt(t2, sizeof t2, b->y[k] * 1e-6, 5)});
        }
        rdoc_table_end(d);
        for (int o = 0; o < 2; o++) {
            const kcs_curve *c = o ? b : a;
            const kcs_vehicle *v = o ? res->optimum : base;
            size_t j = p.n_series;
            for (size_t k = 0; k < NT; k++) {
                x[j][k] = c->x[c->n - 1] * (double)k / (NT - 1);
                y[j][k] = kcs_curve_eval_odd(c, x[j][k], NULL) * 1e-6;
            }
            curve_label(label[j], sizeof label[j], base, cv[i], o ? "optimised" : "baseline");
            p.series[p.n_series++] = (kcs_plot_series){label[j], x[j], y[j], NT, o ? KCS_PLOT_LINE : KCS_PLOT_DASHED};
            /* Torque vs ay at the curve's speed; a standstill curve has no turn to show. */
            const double speed = cv[i] < 0 ? KCS_REFERENCE_SPEED_MPS : v->steering.valve_family_speed_mps[cv[i]];
            if (!(speed > 0.0))
                continue;
            size_t m = q.n_series;
            for (size_t k = 0; k < NA; k++) {
                kcs_steering_ay sa;
                qa[m][k] = 0.6 * (double)k / (NA - 1);
                qt[m][k] = kcs_steering_at_ay(&sa, v, qa[m][k] * KCS_G_MPS2, speed, 0.0, NULL) == KCS_OK
                               ? sa.point.steering_wheel_torque_nm : (double)NAN;
            }
            if (cv[i] < 0)
                snprintf(qlabel[m], sizeof qlabel[m], "100 km/h %s", o ? "optimised" : "baseline");
            else
                snprintf(qlabel[m], sizeof qlabel[m], "%s", label[j]);
            q.series[q.n_series++] = (kcs_plot_series){qlabel[m], qa[m], qt[m], NA, o ? KCS_PLOT_LINE : KCS_PLOT_DASHED};
        }
    }
    rdoc_figure(d, "valve-optimised", &p, "Assist pressure against torsion-bar torque: each freed curve, "
                                       "baseline dashed, optimised solid.");
    if (q.n_series)
        rdoc_figure(d, "valve-optimised-torque", &q, "The steering-wheel torque of the frictionless steady turn "
                                           "against ay that the curves give, at each curve's speed "
                                           "(a standstill curve has no turn: not drawn).");
}

/* The spec's `front:` (docs/optimise.md "Trade-off fronts"): the points, the baseline and the
 * optimum on one chart of A against B, and a table of the points. */
void kcs_report__front(rep *r, const kcs_spec *s, const kcs_target_result *res)
{
    if (!s->front_points)
        return;
    progress(r, "trade-off front");
    rdoc *d = &r->doc;
    const kcs_spec_target *ta = &s->targets[s->front_target[0]], *tb = &s->targets[s->front_target[1]];
    rdoc_heading(d, 2, "front", "Trade-off front");
    kcs_front_options o = KCS_FRONT_OPTIONS_INIT;
    o.points = s->front_points;
    o.jobs = r->opt->jobs > 1 ? r->opt->jobs : 1;
    o.stop = r->opt->stop;
    kcs_front_result f;
    kcs_error e;
    if (kcs_target_front(&f, s, s->front_target[0], s->front_target[1], &o, &e) != KCS_OK) {
        note_error(r, "The front", &e);
        return;
    }
    const double sa = ta->unit[0] && ta->unit_scale > 0.0 ? ta->unit_scale : 1.0;
    const double sb = tb->unit[0] && tb->unit_scale > 0.0 ? tb->unit_scale : 1.0;
    const char *ua = ta->unit[0] ? ta->unit : ta->metric->unit, *ub = tb->unit[0] ? tb->unit : tb->metric->unit;
    rdoc_para(d, "%s (%s) against %s, held at %zu values from %.6g to %.6g %s by the epsilon-constraint "
                 "method, every other target met at each point (`kcsteer optimise --front`).",
              ta->name, f.maximise_a ? "maximised" : "minimised", tb->name, f.n, f.b_lo / sb, f.b_hi / sb, ub);
    double *buf = malloc(2 * f.n * sizeof *buf);
    if (!buf) {
        kcs_front_result_dispose(&f);
        r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
        return;
    }
    double *x = buf, *y = buf + f.n, bx = f.base_b / sb, by = f.base_a / sa, ox = NAN, oy = NAN;
    const char *hdr[] = {"point", "status", "B", "A", "active bounds"};
    rdoc_table_begin(d, 5, hdr);
    for (size_t k = 0; k < f.n; k++) {
        const kcs_front_point *p = &f.point[k];
        x[k] = p->status == KCS_OK ? p->b / sb : (double)NAN;
        y[k] = p->status == KCS_OK ? p->a / sa : (double)NAN;
        char c0[24], c2[48], c3[48], act[512] = "";
        size_t len = 0;
        for (size_t i = 0; i < s->n_free && len < sizeof act; i++)
            if (p->at_lower[i] || p->at_upper[i])
                len += (size_t)snprintf(act + len, sizeof act - len, "%s%s %s", len ? ", " : "",
                                        s->free[i].path, p->at_upper[i] ? "upper" : "lower");
        snprintf(c0, sizeof c0, "%zu", k);
        snprintf(c2, sizeof c2, isfinite(p->b) ? "%.6g %s" : "none", p->b / sb, ub);
        snprintf(c3, sizeof c3, isfinite(p->a) ? "%.6g %s" : "none", p->a / sa, ua);
        rdoc_table_row(d, (const char *[]){c0, p->status == KCS_OK ? "ok" : "not converged", c2, c3,
                                           act[0] ? act : "none"});
    }
    rdoc_table_end(d);
    if (res->optimum) {
        double va, vb;
        if (kcs_spec_target_eval(NULL, &va, ta, res->optimum, NULL) == KCS_OK &&
            kcs_spec_target_eval(NULL, &vb, tb, res->optimum, NULL) == KCS_OK)
            ox = vb / sb, oy = va / sa;
    }
    char xl[96], yl[96];
    snprintf(xl, sizeof xl, "%s (%s)", tb->name, ub);
    snprintf(yl, sizeof yl, "%s (%s)", ta->name, ua);
    kcs_plot p = {.title = "Trade-off front", .xlabel = xl, .ylabel = yl, .n_series = 3,
                  .series = {{"front", x, y, f.n, KCS_PLOT_LINE_POINTS},
                             {"baseline", &bx, &by, 1, KCS_PLOT_POINTS},
                             {"chosen optimum", &ox, &oy, 1, KCS_PLOT_POINTS}}};
    rdoc_figure(d, "front", &p, "The front (each point: B held, A optimised, every other target met), "
                                "the baseline design and the optimum reported above.");
    free(buf);
    kcs_front_result_dispose(&f);
}
