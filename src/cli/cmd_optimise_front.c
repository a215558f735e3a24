/* SPDX-License-Identifier: MIT */
/* kcsteer optimise --front: the trade-off front of two targets (docs/optimise.md
 * "Trade-off fronts"), as text, JSON or CSV. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

typedef struct front_out {
    const kcs_spec *spec;
    const kcs_front_result *r;
} front_out;

static double in_unit(const kcs_spec_param *p, double si)
{
    return si / (p->unit[0] ? p->unit_scale : p->field.default_scale);
}

static const char *unit_of(const kcs_spec_param *p)
{
    return p->unit[0] ? p->unit : p->field.default_unit;
}

/* The value of target @p t (metric unit) in the unit it was written in. */
static double shown(const kcs_spec_target *t, double v)
{
    return v / (t->unit[0] && t->unit_scale > 0.0 ? t->unit_scale : 1.0);
}

static const char *tunit(const kcs_spec_target *t)
{
    return t->unit[0] ? t->unit : t->metric->unit;
}

/* "steering.valve_curves[0].increment[6]=upper; ..." into @p buf. */
static void active_text(char *buf, size_t size, const kcs_spec *s, const kcs_front_point *pt)
{
    size_t len = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < s->n_free && len < size; i++)
        if (pt->at_lower[i] || pt->at_upper[i])
            len += (size_t)snprintf(buf + len, size - len, "%s%s=%s", len ? ";" : "", s->free[i].path,
                                    pt->at_upper[i] ? "upper" : "lower");
}

static const char *point_status(const kcs_front_point *pt)
{
    return pt->status == KCS_OK ? "ok" : pt->status == KCS_EINFEASIBLE ? "infeasible" : "failed";
}

static void write_csv(FILE *f, const void *arg)
{
    const front_out *o = arg;
    const kcs_spec *s = o->spec;
    const kcs_spec_target *ta = &s->targets[o->r->target_a], *tb = &s->targets[o->r->target_b];
    fprintf(f, "point,status,%s_held (%s),%s (%s),%s (%s)", tb->name, tunit(tb), ta->name, tunit(ta),
            tb->name, tunit(tb));
    for (size_t i = 0; i < s->n_free; i++)
        fprintf(f, ",%s (%s)", s->free[i].path, unit_of(&s->free[i]));
    fprintf(f, ",active_bounds\n");
    for (size_t k = 0; k < o->r->n; k++) {
        const kcs_front_point *pt = &o->r->point[k];
        char act[2048];
        active_text(act, sizeof act, s, pt);
        char a[32] = "", b[32] = "";
        if (isfinite(pt->a))
            snprintf(a, sizeof a, "%.10g", shown(ta, pt->a));
        if (isfinite(pt->b))
            snprintf(b, sizeof b, "%.10g", shown(tb, pt->b));
        fprintf(f, "%zu,%s,%.10g,%s,%s", k, point_status(pt), shown(tb, pt->held_b), a, b);
        for (size_t i = 0; i < s->n_free; i++)
            fprintf(f, ",%.10g", in_unit(&s->free[i], pt->x[i]));
        fprintf(f, ",%s\n", act);
    }
}

static void write_json(FILE *f, const void *arg)
{
    const front_out *o = arg;
    const kcs_spec *s = o->spec;
    const kcs_front_result *r = o->r;
    const kcs_spec_target *ta = &s->targets[r->target_a], *tb = &s->targets[r->target_b];
    json j;
    json_open(&j, f);
    json_kv_str(&j, "spec", s->path);
    json_kv_str(&j, "method", "epsilon-constraint");
    json_kv_str(&j, "metric_a", ta->name);
    json_kv_str(&j, "unit_a", tunit(ta));
    json_kv_str(&j, "a_is", r->maximise_a ? "maximised" : "minimised");
    json_kv_str(&j, "metric_b", tb->name);
    json_kv_str(&j, "unit_b", tunit(tb));
    json_kv_num(&j, "b_from", shown(tb, r->b_lo));
    json_kv_num(&j, "b_to", shown(tb, r->b_hi));
    json_kv_num(&j, "base_a", shown(ta, r->base_a));
    json_kv_num(&j, "base_b", shown(tb, r->base_b));
    json_kv_bool(&j, "partial", r->interrupted);
    json_kv_begin_array(&j, "points");
    for (size_t k = 0; k < r->n; k++) {
        const kcs_front_point *pt = &r->point[k];
        json_begin_object(&j);
        json_kv_str(&j, "status", point_status(pt));
        json_kv_num(&j, "b_held", shown(tb, pt->held_b));
        json_kv_num(&j, "a", shown(ta, pt->a));
        json_kv_num(&j, "b", shown(tb, pt->b));
        json_key(&j, "iterations");
        json_int(&j, (long)pt->iterations);
        json_kv_begin_array(&j, "parameters");
        for (size_t i = 0; i < s->n_free; i++) {
            json_begin_object(&j);
            json_kv_str(&j, "path", s->free[i].path);
            json_kv_str(&j, "unit", unit_of(&s->free[i]));
            json_kv_num(&j, "value", in_unit(&s->free[i], pt->x[i]));
            json_kv_str(&j, "active_bound", pt->at_upper[i] ? "upper" : pt->at_lower[i] ? "lower" : "");
            json_end_object(&j);
        }
        json_end_array(&j);
        json_end_object(&j);
    }
    json_close(&j, "]}");
}

static void write_text(FILE *f, const void *arg)
{
    const front_out *o = arg;
    const kcs_spec *s = o->spec;
    const kcs_front_result *r = o->r;
    const kcs_spec_target *ta = &s->targets[r->target_a], *tb = &s->targets[r->target_b];
    fprintf(f, "Trade-off front: %s (%s) against %s, %zu points (epsilon-constraint)\n", ta->name,
            r->maximise_a ? "maximised" : "minimised", tb->name, r->n);
    fprintf(f, "%s held from %.6g to %.6g %s (its wanted range, as far as the other targets allow)\n",
            tb->name, shown(tb, r->b_lo), shown(tb, r->b_hi), tunit(tb));
    fprintf(f, "base design: %s %.6g %s, %s %.6g %s%s\n\n", ta->name, shown(ta, r->base_a), tunit(ta),
            tb->name, shown(tb, r->base_b), tunit(tb), r->interrupted ? "\nPARTIAL: interrupted" : "");
    fprintf(f, "%5s  %-10s  %16s  %16s  %s\n", "point", "status", "B", "A", "active bounds");
    for (size_t k = 0; k < r->n; k++) {
        const kcs_front_point *pt = &r->point[k];
        char act[2048], a[48], b[48];
        active_text(act, sizeof act, s, pt);
        /* A point whose metrics could not be evaluated shows none, never nan. */
        if (isfinite(pt->b))
            snprintf(b, sizeof b, "%.6g %s", shown(tb, pt->b), tunit(tb));
        else
            snprintf(b, sizeof b, "none");
        if (isfinite(pt->a))
            snprintf(a, sizeof a, "%.6g %s", shown(ta, pt->a), tunit(ta));
        else
            snprintf(a, sizeof a, "none");
        fprintf(f, "%5zu  %-10s  %16s  %16s  %s\n", k, point_status(pt), b, a, act[0] ? act : "none");
    }
    fprintf(f, "\nB: %s held at each point (the epsilon constraint); A: %s optimised there with "
               "every other target met. --format json or csv gives each point's parameters.\n",
            tb->name, ta->name);
}

int cli_optimise_front(const kcs_spec *spec, const char *front, double points, double jobs, int format,
                       const char *output)
{
    char a[128], *comma;
    snprintf(a, sizeof a, "%s", front);
    comma = strchr(a, ',');
    if (!comma || strchr(comma + 1, ',') || comma == a || !comma[1]) {
        cli_usage_error("optimise", "--front takes two metrics: --front METRIC_A,METRIC_B");
        return EXIT_USAGE;
    }
    *comma = '\0';
    size_t ia, ib;
    kcs_error e;
    memset(&e, 0, sizeof e);
    if (kcs_target_front_find(&ia, spec, a, &e) || kcs_target_front_find(&ib, spec, comma + 1, &e)) {
        cli_usage_error("optimise", "--front: %s", e.message);
        return EXIT_USAGE;
    }
    if (ia == ib) {
        cli_usage_error("optimise", "--front: the two metrics name the same target");
        return EXIT_USAGE;
    }
    kcs_front_options o = KCS_FRONT_OPTIONS_INIT;
    o.points = (size_t)points;
    o.jobs = (size_t)jobs;
    cli_catch_stop();
    o.stop = &cli_stop_requested;
    static kcs_front_result r;
    int rc = kcs_target_front(&r, spec, ia, ib, &o, &e);
    if (rc != KCS_OK) {
        fprintf(stderr, "kcsteer optimise: front: %s\n", e.message);
        return cli_stop_requested ? EXIT_INTERRUPTED : EXIT_COMPUTE;
    }
    front_out fo = {spec, &r};
    int status = out_write(output, out_writer_for((out_format)format, write_json, write_csv, write_text), &fo);
    size_t bad = 0;
    for (size_t k = 0; k < r.n; k++)
        bad += r.point[k].status != KCS_OK;
    if (status == EXIT_OK && r.interrupted)
        status = EXIT_INTERRUPTED;
    else if (status == EXIT_OK && bad) {
        fprintf(stderr, "kcsteer optimise: front: %zu of %zu points did not converge\n", bad, r.n);
        status = EXIT_COMPUTE;
    }
    kcs_front_result_dispose(&r);
    return status;
}
