/* SPDX-License-Identifier: MIT */
/* kcsteer optimise: meet a spec's targets with the least change, or say why they conflict. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "cli.h"
#include "values.h"

static const char help[] =
    "usage: kcsteer optimise SPEC [-o OUT.yaml] [--starts N [--solve K]] [--jobs N]\n"
    "                        [--format text|json] [--progress]\n"
    "       kcsteer optimise SPEC --front METRIC_A,METRIC_B [--points N] [--jobs N]\n"
    "                        [--format text|json|csv] [-o FRONT]\n"
    "\n"
    "Find the free parameters of SPEC (docs/spec-format.md) that meet its targets with the\n"
    "least change from the base design (each parameter normalised by its bound range, or\n"
    "by 100 times its magnitude where the range is wider: docs/optimise.md), or the best\n"
    "compromise of weighted target errors, with Ipopt (scaled variables, finite-\n"
    "difference derivatives). When the targets cannot all be met within the bounds, the\n"
    "elastic problem gives the smallest violation of each target and the bounds that\n"
    "hold it back; success is never reported for an infeasible spec.\n"
    "\n"
    "Options:\n"
    "  -o OUT.yaml   write the optimised design: the base design's file with only the\n"
    "                changed values replaced, in the units written, and a header saying\n"
    "                what changed; when the targets conflict, the best compromise, its\n"
    "                header marked 'does NOT meet every target' with the violations (exit 3)\n"
    "  --starts N    screen N start points, the base design and N - 1 Sobol points of the\n"
    "                free parameters' box, by least change plus scaled target violation\n"
    "                (batch evaluation where the spec's fields and metrics allow it), run\n"
    "                Ipopt from the base and the best-screened others, and report the\n"
    "                distinct local optima; the best one is the result\n"
    "  --solve K     run Ipopt from K of the N starts (default min(N, 8 + N/100))\n"
    "  --jobs N      run the starts in N worker processes (Ipopt is not thread-safe);\n"
    "                the result does not depend on N\n"
    "  --format F    text (default) or json (and csv with --front)\n"
    "  --front A,B   the trade-off front of two targets by the epsilon-constraint method:\n"
    "                B held at each of N values across its wanted range (as far as the other\n"
    "                targets allow), A minimised there (maximised when its target has only a\n"
    "                min), every other target met; one Ipopt solve per point, warm-started\n"
    "                from its neighbour, in --jobs processes. A and B are metrics of the\n"
    "                spec's targets (targets[N] when several share one); -o writes the front\n"
    "  --points N    points of the front, 2 to 100 (default 20)\n"
    "  --progress    progress on stderr: one line per Ipopt iteration, or with --starts the\n"
    "                starts finished so far (default when stderr is a terminal)\n"
    "\n"
    "Exit status: 0 every target met; 3 the targets conflict or the solve failed; 1 invalid\n"
    "spec or design; 4 the output could not be written.\n";

/* A free parameter's value in the unit its bounds were written in, as text. */
static void show_param(char *buf, size_t size, const kcs_spec_param *p, double si)
{
    const char *u = p->unit[0] ? p->unit : p->field.default_unit;
    const double s = p->unit[0] ? p->unit_scale : p->field.default_scale;
    snprintf(buf, size, "%.6g%s%s", si / s, u[0] ? " " : "", u);
}

static void range_text(char *buf, size_t size, const kcs_spec_target *t)
{
    kcs_spec_target_range_text(buf, size, t);
}

/* A target's value as written ("80.3 km/h"), or why it has none ("none: understeer"). */
static void show_value(char *buf, size_t size, const kcs_spec_target *t, double v, double q)
{
    const char *why = isfinite(v) ? NULL : kcs_spec_target_none(t, q);
    const char *word = kcs_spec_target_word(t, v);
    if (why || word)
        snprintf(buf, size, "%s", why ? why : word);
    else
        kcs_spec_target_format(buf, size, t, v, 5);
}

/* A margin or violation in the target's written unit; unbounded when the metric lies
 * beyond every finite value. */
static void show_margin(char *buf, size_t size, const kcs_spec_target *t, double m)
{
    if (isinf(m))
        snprintf(buf, size, "%s", m > 0.0 ? "unbounded" : "none");
    else
        kcs_spec_target_format(buf, size, t, m, 4);
}

/* The optimum rounded to the `step:` / `values:` grids (n_grid 0: none in the spec). */
static kcs_grid_result grid;

/* The optimum's free parameters, SI. */
static const double *opt_x(const kcs_target_result *r)
{
    static double x[KCS_SPEC_MAX_FREE];
    for (size_t i = 0; i < r->n; i++)
        x[i] = r->param[i].optimum;
    return x;
}

/* The rounded design's standing, one line: "meets every target; smallest margin ...". */
static void grid_text(char *buf, size_t size, const kcs_spec *spec)
{
    const kcs_spec_target *t = &spec->targets[grid.worst];
    char m[48];
    if (isinf(grid.worst_margin))
        snprintf(m, sizeof m, "%s", grid.worst_margin > 0.0 ? "unbounded" : "none");
    else
        kcs_spec_target_format(m, sizeof m, t, fabs(grid.worst_margin), 4);
    if (grid.met)
        snprintf(buf, size, "the rounded design meets every target; smallest margin %s (%s)", m, t->name);
    else
        snprintf(buf, size, "the rounded design does NOT meet every target: %s misses by %s", t->name, m);
}

static void write_grid(FILE *f, const kcs_spec *spec, const kcs_target_result *r)
{
    if (!grid.n_grid)
        return;
    fprintf(f, "\nBuildable values (step/values; %zu grid designs searched):\n", grid.tried);
    for (size_t i = 0; i < r->n; i++) {
        const kcs_spec_param *p = &spec->free[i];
        if (!(p->step > 0.0 || p->n_values))
            continue;
        char a[64], b[64];
        show_param(a, sizeof a, p, r->param[i].optimum);
        show_param(b, sizeof b, p, grid.x[i]);
        fprintf(f, "  %-38s %16s -> %s\n", p->path, a, b);
    }
    char line[256];
    grid_text(line, sizeof line, spec);
    fprintf(f, "  %s\n", line);
}

static void write_text(FILE *f, const kcs_spec *spec, const kcs_target_result *r)
{
    fprintf(f, "Optimisation: %s (%s)\nbase design: %s\nobjective: %s\n\n", spec->name, spec->path,
            spec->design_path, kcs_spec_objective_name(spec->objective));
    if (r->interrupted)
        fputs("PARTIAL: interrupted; the point below is the last iterate, not an optimum\n", f);
    fprintf(f, "result: %s\n", r->message);
    fprintf(f, "Ipopt: %s after %zu iterations, objective %.6g%s\n\n", r->run.backend_status_name,
            r->run.iterations, r->run.objective, r->elastic ? " (elastic problem)" : "");
    fprintf(f, "%-40s %16s %16s  %s\n", "free parameter", "base", "optimum", "bound");
    for (size_t i = 0; i < r->n; i++) {
        const kcs_spec_param *p = &spec->free[i];
        char a[64], b[64];
        show_param(a, sizeof a, p, r->param[i].base);
        show_param(b, sizeof b, p, r->param[i].optimum);
        fprintf(f, "%-40s %16s %16s  %s\n", p->path, a, b,
                r->param[i].at_upper ? "at upper" : r->param[i].at_lower ? "at lower" : "");
    }
    fprintf(f, "\n%-38s %-26s %-24s %18s %18s %14s  %s\n", "target", "at", "wanted", "base",
            "achieved", "margin", "multiplier");
    for (size_t j = 0; j < r->m; j++) {
        const kcs_spec_target *t = &spec->targets[j];
        const kcs_target_outcome *o = &r->target[j];
        char want[64], base[48], got[48], margin[48];
        range_text(want, sizeof want, t);
        show_value(base, sizeof base, t, o->base_value, o->base_q);
        show_value(got, sizeof got, t, o->achieved, o->achieved_q);
        show_margin(margin, sizeof margin, t, o->margin);
        /* Per unit of the limit as written: per km/h for a target written in km/h. */
        const double mult = o->multiplier * (t->unit[0] ? t->unit_scale : 1.0);
        fprintf(f, "%-38s %-26s %-24s %18s %18s %14s  %.3g%s\n", t->name,
                t->conditions[0] ? t->conditions : "-", want, base, got, margin, mult,
                o->met ? "" : "  NOT MET");
    }
    int any = 0;
    for (size_t j = 0; j < r->m; j++) {
        const kcs_spec_target *t = &spec->targets[j];
        const kcs_target_outcome *o = &r->target[j];
        if (o->met)
            continue;
        if (!any++)
            fputs("\nConflicts:\n", f);
        char want[64];
        range_text(want, sizeof want, t);
        char by[48];
        if (isfinite(o->violation)) {
            kcs_spec_target_format(by, sizeof by, t, o->violation, 4);
            fprintf(f, "  %s %s is %s %s", t->name, want, by, o->achieved < t->min ? "short" : "over");
        } else {
            show_value(by, sizeof by, t, o->achieved, o->achieved_q);
            fprintf(f, "  %s %s is missed: %s", t->name, want, by);
        }
        if (o->limited_by[0])
            fprintf(f, "; limited by %s", o->limited_by);
        fputc('\n', f);
    }
    write_grid(f, spec, r);
    if (r->starts > 1) {
        fprintf(f, "\nMulti-start: %zu starts screened (%s), Ipopt run from %zu, %zu distinct "
                "feasible local optima (best first)\n", r->starts,
                r->screened_batch ? "batch evaluation" : "scalar evaluation", r->solved, r->n_optima);
        for (size_t k = 0; k < r->n_optima; k++)
            fprintf(f, "  objective %.6g  found %zu time%s, first from start %zu\n",
                    r->optima[k].objective, r->optima[k].times_found,
                    r->optima[k].times_found == 1 ? "" : "s", r->optima[k].start);
    }
    fputs("\nat: the reference ay, the speed (and ax, frequency) each target is evaluated at; "
          "margin: distance\ninside the wanted range (negative: violated); multiplier: change of "
          "the objective per unit of\nthe target's limit (Ipopt's constraint multiplier).\n",
          f);
}

static void write_json(FILE *f, const kcs_spec *spec, const kcs_target_result *r)
{
    json j;
    json_open(&j, f);
    json_kv_str(&j, "spec", spec->path);
    json_kv_str(&j, "design", spec->design_path);
    json_kv_str(&j, "objective", kcs_spec_objective_name(spec->objective));
    json_kv_str(&j, "status", r->interrupted ? "interrupted" : r->status == KCS_OK ? "met"
                              : r->status == KCS_EINFEASIBLE ? "infeasible" : "failed");
    json_kv_bool(&j, "partial", r->interrupted);
    json_kv_str(&j, "message", r->message);
    json_kv_str(&j, "ipopt_status", r->run.backend_status_name);
    json_key(&j, "iterations");
    json_int(&j, (long)r->run.iterations);
    json_kv_num(&j, "objective_value", r->run.objective); /* "objective" names it above */
    json_kv_bool(&j, "elastic", r->elastic);
    json_kv_begin_array(&j, "free");
    for (size_t i = 0; i < r->n; i++) {
        const kcs_spec_param *p = &spec->free[i];
        json_begin_object(&j);
        json_kv_str(&j, "path", p->path);
        json_kv_str(&j, "unit", p->field.default_unit);
        json_kv_num(&j, "base", r->param[i].base / p->field.default_scale);
        json_kv_num(&j, "optimum", r->param[i].optimum / p->field.default_scale);
        json_kv_num(&j, "lower", p->lower / p->field.default_scale);
        json_kv_num(&j, "upper", p->upper / p->field.default_scale);
        json_kv_str(&j, "active_bound", r->param[i].at_upper ? "upper" : r->param[i].at_lower ? "lower" : "");
        json_kv_num(&j, "bound_multiplier", r->param[i].at_upper ? r->param[i].mult_upper : r->param[i].mult_lower);
        json_end_object(&j);
    }
    json_end_array(&j);
    json_kv_begin_array(&j, "targets");
    for (size_t k = 0; k < r->m; k++) {
        const kcs_spec_target *t = &spec->targets[k];
        const kcs_target_outcome *o = &r->target[k];
        json_begin_object(&j);
        json_kv_str(&j, "metric", t->name);
        json_kv_str(&j, "unit", t->metric->unit);
        char want[64];
        range_text(want, sizeof want, t);
        json_kv_str(&j, "wanted", want);
        json_kv_str(&j, "written_unit", t->unit[0] ? t->unit : t->metric->unit);
        json_kv_str(&j, "at", t->conditions);
        json_kv_num(&j, "min", t->min);
        json_kv_num(&j, "max", t->max);
        const char *why_base = kcs_spec_target_none(t, o->base_q);
        const char *why_got = kcs_spec_target_none(t, o->achieved_q);
        val_json(&j, "base", isfinite(o->base_value) ? cli_val(o->base_value)
                                                     : cli_none("none", why_base));
        val_json(&j, "achieved", isfinite(o->achieved) ? cli_val(o->achieved)
                                                       : cli_none("none", why_got));
        val_json(&j, "margin", isfinite(o->margin) ? cli_val(o->margin)
                               : cli_none("none", o->margin > 0.0 ? "unbounded: the metric does "
                                                                    "not exist on the met side"
                                                                  : why_got));
        val_json(&j, "violation", isfinite(o->violation) ? cli_val(o->violation)
                                  : cli_none("none", why_got));
        /* limit_axle: the number above and its word ("front", "rear"). */
        if (kcs_spec_target_word(t, 0.0)) {
            const char *wb = kcs_spec_target_word(t, o->base_value);
            const char *wg = kcs_spec_target_word(t, o->achieved);
            json_kv_str_or_null(&j, "base_word", wb);
            json_kv_str_or_null(&j, "achieved_word", wg);
        }
        json_kv_num(&j, "multiplier", o->multiplier);
        json_kv_bool(&j, "met", o->met);
        json_kv_str(&j, "limited_by", o->limited_by);
        json_end_object(&j);
    }
    json_end_array(&j);
    if (grid.n_grid) {
        /* Buildable values: the rounded design, in the free parameters' design-file units. */
        json_kv_begin_object(&j, "rounded");
        json_kv_bool(&j, "met", grid.met);
        json_kv_begin_array(&j, "x");
        for (size_t i = 0; i < r->n; i++)
            json_num(&j, grid.x[i] / spec->free[i].field.default_scale);
        json_end_array(&j);
        json_kv_str(&j, "worst_target", spec->targets[grid.worst].name);
        val_json(&j, "worst_margin", isfinite(grid.worst_margin) ? cli_val(grid.worst_margin)
                                     : cli_none("none", grid.worst_margin > 0.0 ? "unbounded"
                                                                                 : "the metric does not exist"));
        json_end_object(&j);
    }
    json_key(&j, "starts");
    json_int(&j, (long)r->starts);
    json_key(&j, "starts_solved");
    json_int(&j, (long)r->solved);
    json_kv_str(&j, "screening", r->starts < 2 ? "none" : r->screened_batch ? "batch" : "scalar");
    json_kv_begin_array(&j, "local_optima");
    for (size_t k = 0; k < r->n_optima; k++) {
        json_begin_object(&j);
        json_kv_num(&j, "objective", r->optima[k].objective);
        json_key(&j, "times_found");
        json_int(&j, (long)r->optima[k].times_found);
        json_kv_begin_array(&j, "x");
        for (size_t i = 0; i < r->n; i++)
            json_num(&j, r->optima[k].x[i] / spec->free[i].field.default_scale);
        json_end_array(&j);
        json_end_object(&j);
    }
    json_end_array(&j);
    json_kv_begin_array(&j, "history");
    for (size_t k = 0; k < r->run.history_len; k++) {
        json_begin_object(&j);
        json_kv_num(&j, "objective", r->run.history[k].objective);
        json_kv_num(&j, "infeasibility", r->run.history[k].infeasibility);
        json_end_object(&j);
    }
    json_close(&j, "]}");
}

/* The header of a written design: what changed, and for a compromise the violations. */
static size_t design_header(char *header, size_t size, const char *spec_file, const kcs_spec *spec,
                            const kcs_target_result *res, int met)
{
    size_t len = (size_t)snprintf(header, size, "Optimised by kcsteer optimise %s\nbase design: %s\n",
                                  spec_file, spec->design_path);
    if (!met && len < size)
        len += (size_t)snprintf(header + len, size - len,
                                "the best compromise: this design does NOT meet every target\n");
    if (len < size)
        len += (size_t)snprintf(header + len, size - len, "%s; changed:", res->message);
    for (size_t i = 0; i < res->n && len < size; i++) {
        const kcs_spec_param *p = &spec->free[i];
        /* A valve knot moved by round-off of the solve (1e-9 of its range) is not a change. */
        if (res->param[i].optimum == res->param[i].base ||
            (p->field.kind != KCS_FIELD_NUMBER &&
             fabs(res->param[i].optimum - res->param[i].base) < 1e-9 * (p->upper - p->lower)))
            continue;
        /* On a grid, the rounded value is what is written. */
        const int on_grid = grid.n_grid && (p->step > 0.0 || p->n_values);
        const double x = on_grid ? grid.x[i] : res->param[i].optimum;
        char a[64], b[64], dl[64], from[96] = "";
        show_param(a, sizeof a, p, res->param[i].base);
        show_param(b, sizeof b, p, x);
        show_param(dl, sizeof dl, p, x - res->param[i].base);
        if (on_grid) {
            char c[64];
            show_param(c, sizeof c, p, res->param[i].optimum);
            snprintf(from, sizeof from, ", on its grid, from %s", c);
        }
        len += (size_t)snprintf(header + len, size - len, "\n  %s: %s -> %s (%s%s%s)", p->path, a, b,
                                x > res->param[i].base ? "+" : "", dl, from);
    }
    for (size_t j = 0; j < res->m && !met && len < size; j++) {
        const kcs_spec_target *t = &spec->targets[j];
        const kcs_target_outcome *o = &res->target[j];
        if (o->met)
            continue;
        char want[64], got[48];
        range_text(want, sizeof want, t);
        show_value(got, sizeof got, t, o->achieved, o->achieved_q);
        len += (size_t)snprintf(header + len, size - len, "\n  NOT MET: %s %s%s%s: %s", t->name, want,
                                t->conditions[0] ? " at " : "", t->conditions, got);
    }
    return len;
}

/* x rounded to @p d significant digits. */
static double round_sig(double x, int d)
{
    if (x == 0.0 || !isfinite(x))
        return x;
    char b[64];
    snprintf(b, sizeof b, "%.*e", d - 1, x);
    return strtod(b, NULL);
}

/* The fewest significant digits (3 to 15) with which the changed parameters may be
 * written: rounding all of them moves no target by more than 1 % of its tolerance (half
 * its range, or 5 % of its one limit), in the quantity it constrains. */
static int digits_needed(const kcs_spec *spec, const kcs_target_result *res)
{
    kcs_vehicle v = *res->optimum;
    double q0[KCS_SPEC_MAX_TARGETS];
    for (size_t j = 0; j < res->m; j++)
        if (kcs_spec_target_eval(&q0[j], NULL, &spec->targets[j], res->optimum, NULL))
            q0[j] = (double)NAN;
    for (int d = 3; d < 15; d++) {
        for (size_t i = 0; i < res->n; i++)
            kcs_vehicle_field_set(&v, &spec->free[i].field, round_sig(res->param[i].optimum, d));
        int ok = 1;
        for (size_t j = 0; j < res->m && ok; j++) {
            const kcs_spec_target *t = &spec->targets[j];
            double q, tol;
            if (isfinite(t->q_min) && isfinite(t->q_max) && t->q_max > t->q_min)
                tol = 0.5 * (t->q_max - t->q_min);
            else
                tol = 0.05 * fmax(fabs(isfinite(t->q_min) ? t->q_min : t->q_max), fabs(q0[j]));
            ok = isnan(q0[j]) || (kcs_spec_target_eval(&q, NULL, t, &v, NULL) == KCS_OK &&
                                  fabs(q - q0[j]) <= 0.01 * tol);
        }
        if (ok)
            return d;
    }
    return 15;
}

/* The spec's base design file, read whole; NULL when it cannot be read. */
static char *read_design_text(const char *path, size_t *len)
{
    FILE *f = NULL;
    if (kcs_fileio_open_input(&f, path, NULL) != KCS_OK)
        return NULL;
    size_t cap = 1 << 16, n = 0;
    char *b = malloc(cap);
    for (size_t got; b && (got = fread(b + n, 1, cap - n, f)) > 0;) {
        n += got;
        if (n == cap) {
            char *nb = realloc(b, cap *= 2);
            if (!nb) {
                free(b);
                b = NULL;
            }
            b = nb;
        }
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(b);
        return NULL;
    }
    *len = n;
    return b;
}

/* A freed valve curve is written as its knots' pressures, each knot that moved (its
 * parameters are increments or rises: several knots move with one), to @p d digits. */
static size_t valve_knots(kcs_splice_value *v, size_t n, kcs_field_ref *knots, char (*paths)[80],
                          const kcs_spec *spec, const kcs_target_result *res, int d)
{
    size_t nk = 0;
    for (size_t i = 0; i < res->n; i++) {
        const kcs_field_ref *f = &spec->free[i].field;
        int seen = 0;
        for (size_t j = 0; j < i; j++)
            seen |= spec->free[j].field.kind != KCS_FIELD_NUMBER && spec->free[j].field.curve == f->curve;
        if (f->kind == KCS_FIELD_NUMBER || seen)
            continue;
        const kcs_curve *a = kcs_vehicle_valve_curve(kcs_design_vehicle(spec->base), f->curve);
        const kcs_curve *b = kcs_vehicle_valve_curve(res->optimum, f->curve);
        for (size_t k = 1; a && b && k < b->n && n < 2 * KCS_SPEC_MAX_FREE; k++) {
            if (round_sig(b->y[k], d) == a->y[k])
                continue;
            knots[nk] = *f;
            if (f->curve < 0)
                snprintf(paths[nk], sizeof paths[nk], "steering.valve_curve.pressure[%zu]", k);
            else
                snprintf(paths[nk], sizeof paths[nk], "steering.valve_curves[%d].pressure[%zu]", f->curve, k);
            knots[nk].path = paths[nk];
            v[n++] = (kcs_splice_value){&knots[nk++], round_sig(b->y[k], d), d};
        }
    }
    return n;
}

/* The user's file with the changed free parameters replaced (docs/optimise.md). */
static int splice_design(char **out, size_t *out_len, const char *target, const kcs_spec *spec,
                         const kcs_target_result *res, const char *header, kcs_error *e)
{
    size_t len = 0;
    char *text = read_design_text(spec->design_path, &len);
    if (!text) {
        e->code = KCS_EIO;
        snprintf(e->message, sizeof e->message, "cannot read '%.200s'", spec->design_path);
        return KCS_EIO;
    }
    kcs_splice_value v[2 * KCS_SPEC_MAX_FREE];
    size_t n = 0;
    const int d = digits_needed(spec, res);
    for (size_t i = 0; i < res->n; i++)
        if (res->param[i].optimum != res->param[i].base && spec->free[i].field.kind == KCS_FIELD_NUMBER)
            v[n++] = grid.n_grid && (spec->free[i].step > 0.0 || spec->free[i].n_values)
                         ? (kcs_splice_value){&spec->free[i].field, grid.x[i], 15}
                         : (kcs_splice_value){&spec->free[i].field, round_sig(res->param[i].optimum, d), d};
    kcs_field_ref knots[2 * KCS_SPEC_MAX_FREE];
    char paths[2 * KCS_SPEC_MAX_FREE][80];
    n = valve_knots(v, n, knots, paths, spec, res, d);
    int rc = kcs_design_splice(out, out_len, text, len, v, n, spec->design_path, target, header,
                               NULL, e);
    free(text);
    return rc;
}

/* Write the optimised design to @p out; EXIT_OK or EXIT_IO. */
static int write_design(const char *out, const char *spec_file, const kcs_spec *spec,
                        const kcs_target_result *res, int met)
{
    char header[4096];
    size_t hl = design_header(header, sizeof header, spec_file, spec, res, met);
    if (hl < sizeof header)
        snprintf(header + hl, sizeof header - hl,
                 "\nvalues written to %d significant digits: no target moves by more than 1 %% of "
                 "its tolerance", digits_needed(spec, res));
    hl = strlen(header);
    if (grid.n_grid && hl < sizeof header) {
        char line[256];
        grid_text(line, sizeof line, spec);
        snprintf(header + hl, sizeof header - hl, "\nbuildable values (step/values): %s", line);
    }
    kcs_error e;
    memset(&e, 0, sizeof e);
    if (cli_check_output(out) != EXIT_OK)
        return EXIT_IO;
    char *text = NULL;
    size_t len = 0;
    if (splice_design(&text, &len, out, spec, res, header, &e) != KCS_OK) {
        /* The file cannot be spliced: write the whole design instead, and say so. */
        fprintf(stderr, "kcsteer optimise: %s; the design is written in full instead\n", e.message);
        if (kcs_design_write_file(out, spec->base, res->optimum, header, &e) != KCS_OK) {
            fprintf(stderr, "kcsteer optimise: %s\n", e.message);
            return EXIT_IO;
        }
    } else {
        kcs_fileio_out o;
        int rc = kcs_fileio_open(&o, out, NULL, 0, &e);
        if (rc == KCS_OK) {
            if (fwrite(text, 1, len, o.f) != len) {
                int en = errno;
                kcs_fileio_abandon(&o);
                rc = KCS_EIO;
                snprintf(e.message, sizeof e.message, "cannot write '%.200s': %s", out, strerror(en));
            } else {
                rc = kcs_fileio_commit(&o, &e);
            }
        }
        free(text);
        if (rc != KCS_OK) {
            fprintf(stderr, "kcsteer optimise: %s\n", e.message);
            return EXIT_IO;
        }
    }
    fprintf(stderr, "kcsteer optimise: %s written to %s\n",
            met ? "optimised design" : "best compromise (does NOT meet every target)", out);
    return EXIT_OK;
}

/* The option combinations refused after parsing; 1 when one was (and said so). */
static int usage_conflict(const common_opts *c, const char *front, double starts, double solve)
{
    const char *why = !c->file                             ? "missing spec file"
                      : c->format == FMT_CSV && !front     ? "--format is text or json (csv with --front)"
                      : solve > 0.0 && !(starts > 1.0)     ? "--solve needs --starts N with N > 1"
                      : front && starts > 1.0              ? "--front and --starts cannot be combined"
                                                           : NULL;
    if (why)
        cli_usage_error("optimise", "%s", why);
    return why != NULL;
}

int cmd_optimise(int argc, char **argv)
{
    common_opts c = {FMT_TEXT, NULL, NULL};
    int progress = isatty(2);
    double starts = 1.0, jobs = 1.0, points = 20.0, solve = 0.0;
    const char *front = NULL;
    const cli_opt opts[] = {
        {.name = "progress", .kind = CLI_FLAG, .dest = &progress},
        {.name = "jobs", .kind = CLI_WHOLE, .dest = &jobs, .min = 1, .max = KCS_TARGET_JOBS_MAX},
        {.name = "starts", .kind = CLI_WHOLE, .dest = &starts, .min = 1, .max = 10000},
        {.name = "front", .kind = CLI_STRING, .dest = &front},
        {.name = "points", .kind = CLI_WHOLE, .dest = &points, .min = 2, .max = KCS_FRONT_MAX_POINTS},
        {.name = "solve", .kind = CLI_WHOLE, .dest = &solve, .min = 1, .max = 10000},
        {0},
    };
    int parsed = cli_parse("optimise", argc, argv, opts, help, &c);
    if (parsed >= 0)
        return parsed;
    if (usage_conflict(&c, front, starts, solve))
        return EXIT_USAGE;
    kcs_spec *spec;
    int rc = cli_load_spec(&spec, c.file);
    if (rc != KCS_OK)
        return cli_exit_for_input(rc);
    /* -o naming the spec, its base design, a dangling link or a directory: refused now,
     * not after the solve. */
    cli_note_spec(spec, c.file);
    if (cli_check_output(c.output) != EXIT_OK) {
        kcs_spec_free(spec);
        return EXIT_IO;
    }
    int bad = cli_check_spec_base(spec);
    if (bad) {
        kcs_spec_free(spec);
        return bad;
    }
#if defined(__GLIBC__)
    /* Ipopt 3.11 with MUMPS frees and re-allocates ~2 MB of work arrays per solve, and
     * glibc returns them to the kernel each time (brk/trim): keep them (measured:
     * about 25 % faster per solve). */
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 128 << 20);
    mallopt(M_TOP_PAD, 64 << 20);
#endif
    if (front) {
        rc = cli_optimise_front(spec, front, points, jobs, c.format, c.output);
        kcs_spec_free(spec);
        return rc;
    }
    static kcs_target_result res;
    kcs_target_result_init(&res);
    kcs_target_options opt = KCS_TARGET_OPTIONS_INIT;
    opt.progress = progress;
    opt.message = cli_messenger();
    opt.starts = (size_t)starts;
    opt.solve = (size_t)solve;
    /* Ctrl-C or SIGTERM: finish the current iteration and report it, marked as such. */
    cli_catch_stop();
    opt.stop = &cli_stop_requested;
    opt.jobs = (size_t)jobs;
    kcs_error e;
    memset(&e, 0, sizeof e); /* a failure always sets it; never print an uninitialised one */
    rc = kcs_target_optimise(&res, spec, &opt, &e);
    int status = EXIT_OK;
    if (res.optimum == NULL) {
        fprintf(stderr, "kcsteer optimise: %s%s\n", res.message[0] ? res.message : e.message,
                res.interrupted ? "; a rerun starts clean (optimise does not resume)" : "");
        status = res.interrupted ? 130 : EXIT_COMPUTE;
        goto out;
    }
    memset(&grid, 0, sizeof grid);
    if (!res.interrupted && kcs_target_round(&grid, spec, res.optimum ? opt_x(&res) : NULL, &e) != KCS_OK)
        grid.n_grid = 0;
    out_stream o;
    if (out_open(&o, NULL)) {
        status = EXIT_IO;
        goto out;
    }
    if (c.format == FMT_JSON)
        write_json(o.f, spec, &res);
    else
        write_text(o.f, spec, &res);
    status = out_close(&o, 1);
    if (res.interrupted) {
        status = 130;
        fprintf(stderr, "kcsteer optimise: interrupted: the result above is partial%s; a rerun "
                        "starts clean (optimise does not resume)\n",
                c.output ? " and no design was written" : "");
    } else if (rc != KCS_OK && !(rc == KCS_EINFEASIBLE && c.output)) {
        status = EXIT_COMPUTE;
        if (c.output)
            fprintf(stderr, "kcsteer optimise: no result: %s not written\n", c.output);
    } else if (c.output && status == EXIT_OK) {
        /* Met, or the best compromise of conflicting targets (marked so; exit 3). */
        status = write_design(c.output, c.file, spec, &res, rc == KCS_OK && (!grid.n_grid || grid.met));
        if (status == EXIT_OK && (rc != KCS_OK || (grid.n_grid && !grid.met)))
            status = EXIT_COMPUTE;
    } else if (rc != KCS_OK || (grid.n_grid && !grid.met)) {
        status = EXIT_COMPUTE; /* the rounded design is what would be built */
    }
out:
    kcs_target_result_dispose(&res);
    kcs_spec_free(spec);
    return status;
}
