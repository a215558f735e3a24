/* SPDX-License-Identifier: MIT */
/* kcsteer sensitivity: derivatives, elasticities and swings of the metrics per design parameter. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "values.h"

static const char help[] =
    "usage: kcsteer sensitivity FILE [--metric NAME]... [--swing PCT] [--ay G] [--speed V]\n"
    "                           [--format text|json|csv] [-o FILE]\n"
    "\n"
    "The contribution of each design parameter to the metrics. FILE is a design, or a\n"
    "target spec (a file with a top-level `design:` key): then only the spec's free\n"
    "parameters are varied, over their bounds (for a tolerance spec, the tolerance band\n"
    "explore's Monte Carlo draws from).\n"
    "\n"
    "For each parameter p and metric M, the other parameters held:\n"
    "  dM/dp       the local derivative (central difference, step 1e-3 of the value, kept\n"
    "              inside the parameter's valid range), in the metric's unit per the\n"
    "              parameter's default unit (the unit of a bare number in a design file):\n"
    "              for K and front.lateral_force_steer, deg/g per deg/kN\n"
    "  elasticity  (dM/dp) p / M, dimensionless: the per cent change of M for a 1 %\n"
    "              change of p; n/a when p or M is 0 or M does not exist\n"
    "  swing       M(hi) - M(lo) over the parameter's range [lo, hi], in the metric's\n"
    "              unit: for a design p -+ the swing fraction (default 10 %, clipped to the\n"
    "              valid range; a parameter whose value is 0 has no swing), for a spec the\n"
    "              free parameter's bounds\n"
    "Each metric's table lists the parameters by |swing|, largest first (a tornado chart).\n"
    "Parameters that change none of the metrics are listed as inert; fields holding a\n"
    "\"not given\" marker (0 for a quantity that must be > 0, a derived roll gradient)\n"
    "are listed as not set. A metric that does not exist (the critical speed of an\n"
    "understeering car) or an evaluation that fails is n/a (JSON null).\n"
    "\n"
    "Options:\n"
    "  --metric NAME  a metric of docs/metrics.md (repeatable); default K_deg_per_g,\n"
    "                 Df_deg_per_g, Dr_deg_per_g, characteristic_speed_mps,\n"
    "                 critical_speed_mps and the on-centre metrics\n"
    "  --swing PCT    the range of a design's parameters, per cent of each value\n"
    "                 (default 10; 10 and 10% are the same)\n"
    "  --ay G         reference lateral acceleration of the budget metrics, g by default (0)\n"
    "  --speed V      forward speed with its unit (100 km/h)\n"
    "  --format F     text (default), json or csv\n"
    "  -o FILE        write to FILE (atomically) instead of standard output\n";

#define MAX_METRICS 64

static const char *range_name(kcs_sensitivity_range r)
{
    return r == KCS_SENSITIVITY_RANGE_SPEC ? "spec" : r == KCS_SENSITIVITY_RANGE_FRACTION ? "fraction" : "none";
}

/* "deg/g per deg/kN"; a dimensionless side is "1". */
static void deriv_unit(char *buf, size_t size, const kcs_metric *m, const kcs_field_ref *f)
{
    snprintf(buf, size, "%s per %s", m->unit[0] ? m->unit : "1",
             f->default_unit[0] ? f->default_unit : "1");
}

static double in_unit(const kcs_field_ref *f, double si)
{
    return si / f->default_scale;
}

static void fmt_num(char *buf, size_t size, double x)
{
    if (isfinite(x))
        snprintf(buf, size, "%.6g", x);
    else
        snprintf(buf, size, "n/a");
}

/* Why metric @p m has no value at the base design, for the speeds that exist on one side of
 * neutral steer only ("none: understeer"); NULL for any other metric or a finite value. */
static const char *none_reason(const kcs_sensitivity_result *r, const kcs_metric *m, double base,
                               const kcs_vehicle *v)
{
    const int crit = strcmp(m->name, "critical_speed_mps") == 0;
    if (isfinite(base) || !(crit || strcmp(m->name, "characteristic_speed_mps") == 0))
        return NULL;
    const kcs_metric *km;
    double k;
    kcs_metric_args a = {.ay_mps2 = r->ay_mps2, .speed_mps = r->speed_mps};
    if (kcs_metric_lookup(&km, "K_deg_per_g", NULL) || kcs_metric_eval(&k, km, v, &a, NULL) ||
        isnan(k))
        return NULL;
    if (k == 0.0)
        return "none: neutral steer";
    return crit ? (k > 0.0 ? "none: understeer" : NULL) : (k < 0.0 ? "none: oversteer" : NULL);
}

typedef struct ctx {
    const char *name;
    const char *file;
    const char *spec_path;
    double swing_fraction;
    const kcs_sensitivity_result *r;
    const kcs_vehicle *v;
    size_t *order;
} ctx;

static void write_text(FILE *f, const void *arg)
{
    const ctx *c = arg;
    const kcs_sensitivity_result *r = c->r;
    fprintf(f, "Sensitivity: %s (%s)\n", c->name, c->file);
    fprintf(f, "Metrics at a reference lateral acceleration of %.3f g and %.2f m/s (%.1f km/h).\n",
            r->ay_mps2 / MPS2_PER_G, r->speed_mps, r->speed_mps * 3.6);
    if (c->spec_path)
        fprintf(f, "Parameters: the spec's free parameters; range = their bounds [lo, hi].\n");
    else
        fprintf(f, "Parameters: every numeric design field; range = value -+ %g %% (clipped to the "
                   "valid range).\n",
                c->swing_fraction * 100.0);
    fprintf(f, "dM/dp per the parameter's default unit; elasticity = (dM/dp) p/M (%% of M per %% "
               "of p);\nswing = M(hi) - M(lo) in the metric's unit. Largest |swing| first.\n");
    for (size_t j = 0; j < r->n_metrics; j++) {
        const kcs_metric *m = r->metrics[j];
        const char *mu = m->unit[0] ? m->unit : "1";
        kcs_sensitivity_order(c->order, r, j);
        double base = r->base[j];
        char b[32];
        fmt_num(b, sizeof b, base);
        const char *why = none_reason(r, m, base, c->v);
        if (why)
            /* No speed, so no derivative of it: K's row says how far neutral steer is. */
            fprintf(f, "\n%s = %s: %s\n  (no derivative where the speed does not exist; "
                       "across neutral steer read K_deg_per_g:\n  %s)\n",
                    m->name, why, m->description,
                    strncmp(m->name, "critical", 8) == 0 ? "Ucrit >= X is K >= -L/X^2" : "Uchar <= X is K >= L/X^2");
        else
            fprintf(f, "\n%s = %s %s: %s\n", m->name, b, mu, m->description);
        /* Column widths from the contents: paths and units vary a lot in length. */
        int wp = 9, wu = 4, wd = 4;
        for (size_t k = 0; k < r->n_params; k++) {
            const kcs_field_ref *fr = &r->params[k].field;
            char du[64];
            deriv_unit(du, sizeof du, m, fr);
            wp = (int)fmax(wp, (double)strlen(fr->path));
            wu = (int)fmax(wu, (double)strlen(fr->default_unit[0] ? fr->default_unit : "1"));
            wd = (int)fmax(wd, (double)strlen(du));
        }
        fprintf(f, "  %-*s %10s %-*s %12s %-*s %10s %10s %10s %12s\n", wp, "parameter", "value", wu,
                "unit", "dM/dp", wd, "unit", "elasticity", "lo", "hi", "swing");
        for (size_t k = 0; k < r->n_params; k++) {
            const kcs_sensitivity_param *p = &r->params[c->order[k]];
            const kcs_sensitivity_entry *e = kcs_sensitivity_at(r, c->order[k], j);
            char du[64], v[32], d[32], el[32], lo[32], hi[32], sw[40];
            deriv_unit(du, sizeof du, m, &p->field);
            fmt_num(v, sizeof v, in_unit(&p->field, p->value));
            fmt_num(d, sizeof d, e->derivative_per_unit);
            fmt_num(el, sizeof el, e->elasticity);
            fmt_num(lo, sizeof lo, in_unit(&p->field, p->lo));
            fmt_num(hi, sizeof hi, in_unit(&p->field, p->hi));
            fmt_num(sw, sizeof sw, e->swing);
            fprintf(f, "  %-*s %10s %-*s %12s %-*s %10s %10s %10s %12s%s%s\n", wp, p->field.path, v,
                    wu, p->field.default_unit[0] ? p->field.default_unit : "1", d, wd, du, el, lo,
                    hi, sw, isfinite(e->swing) ? " " : "", isfinite(e->swing) ? mu : "");
        }
    }
    if (r->n_inert) {
        fprintf(f, "\nInert (change none of these metrics): %zu\n", r->n_inert);
        for (size_t i = 0; i < r->n_inert; i++)
            fprintf(f, "  %s\n", r->inert[i]);
    }
    if (r->n_unset) {
        fprintf(f, "\nNot set (a \"not given\" marker outside the valid range): %zu\n", r->n_unset);
        for (size_t i = 0; i < r->n_unset; i++)
            fprintf(f, "  %s\n", r->unset[i]);
    }
    if (r->n_failed)
        fprintf(f, "\n%zu evaluations of perturbed designs failed (shown as n/a)\n", r->n_failed);
}

static void write_json(FILE *f, const void *arg)
{
    const ctx *c = arg;
    const kcs_sensitivity_result *r = c->r;
    json j;
    json_open(&j, f);
    json_kv_str(&j, "design", c->name);
    json_kv_str(&j, "file", c->file);
    json_kv_str_or_null(&j, "spec", c->spec_path);
    json_kv_num(&j, "reference_ay_g", r->ay_mps2 / MPS2_PER_G);
    json_kv_num(&j, "speed_mps", r->speed_mps);
    json_key(&j, "swing_fraction");
    if (c->spec_path)
        json_null(&j);
    else
        json_num(&j, c->swing_fraction);
    json_kv_begin_array(&j, "parameters");
    for (size_t i = 0; i < r->n_params; i++) {
        const kcs_sensitivity_param *p = &r->params[i];
        json_begin_object(&j);
        json_kv_str(&j, "path", p->field.path);
        json_kv_str(&j, "unit", p->field.default_unit);
        json_kv_num(&j, "value", in_unit(&p->field, p->value));
        json_kv_num(&j, "lo", in_unit(&p->field, p->lo));
        json_kv_num(&j, "hi", in_unit(&p->field, p->hi));
        json_kv_str(&j, "range_source", range_name(p->range));
        json_kv_str(&j, "si_unit", p->field.si_unit);
        json_kv_num(&j, "value_si", p->value);
        json_kv_num(&j, "step_si", p->step);
        json_kv_str(&j, "difference",
                    p->one_sided == 0 ? "central" : p->one_sided > 0 ? "forward" : "backward");
        json_end_object(&j);
    }
    json_end_array(&j);
    json_kv_begin_array(&j, "metrics");
    for (size_t m = 0; m < r->n_metrics; m++) {
        const kcs_metric *mt = r->metrics[m];
        json_begin_object(&j);
        json_kv_str(&j, "name", mt->name);
        json_kv_str(&j, "unit", mt->unit);
        const char *why = none_reason(r, mt, r->base[m], c->v);
        val_json(&j, "base", why ? cli_none("none", why) : cli_val(r->base[m]));
        kcs_sensitivity_order(c->order, r, m);
        json_kv_begin_array(&j, "tornado");
        for (size_t k = 0; k < r->n_params; k++) {
            const kcs_sensitivity_param *p = &r->params[c->order[k]];
            const kcs_sensitivity_entry *e = kcs_sensitivity_at(r, c->order[k], m);
            char du[64];
            deriv_unit(du, sizeof du, mt, &p->field);
            json_begin_object(&j);
            json_kv_str(&j, "parameter", p->field.path);
            json_kv_num(&j, "derivative", e->derivative_per_unit);
            json_kv_str(&j, "derivative_unit", du);
            json_kv_num(&j, "derivative_si", e->derivative);
            json_kv_num(&j, "elasticity", e->elasticity);
            json_kv_num(&j, "at_lo", e->at_lo);
            json_kv_num(&j, "at_hi", e->at_hi);
            json_kv_num(&j, "swing", e->swing);
            json_end_object(&j);
        }
        json_end_array(&j);
        json_end_object(&j);
    }
    json_end_array(&j);
    json_kv_str_array(&j, "inert", r->inert, r->n_inert);
    json_kv_str_array(&j, "not_set", r->unset, r->n_unset);
    json_key(&j, "failed_evaluations");
    json_int(&j, (long)r->n_failed);
    json_close(&j, "}");
}

static void write_csv(FILE *f, const void *arg)
{
    const ctx *c = arg;
    const kcs_sensitivity_result *r = c->r;
    fputs("metric,metric_unit,parameter,parameter_unit,value,lo,hi,range_source,base,derivative,"
          "derivative_unit,elasticity,at_lo,at_hi,swing\n",
          f);
    for (size_t m = 0; m < r->n_metrics; m++) {
        const kcs_metric *mt = r->metrics[m];
        kcs_sensitivity_order(c->order, r, m);
        for (size_t k = 0; k < r->n_params; k++) {
            const kcs_sensitivity_param *p = &r->params[c->order[k]];
            const kcs_sensitivity_entry *e = kcs_sensitivity_at(r, c->order[k], m);
            char du[64];
            deriv_unit(du, sizeof du, mt, &p->field);
            csv_str(f, mt->name);
            fputc(',', f);
            csv_str(f, mt->unit);
            fputc(',', f);
            csv_str(f, p->field.path);
            fputc(',', f);
            csv_str(f, p->field.default_unit);
            const double nums[] = {in_unit(&p->field, p->value), in_unit(&p->field, p->lo),
                                   in_unit(&p->field, p->hi)};
            for (size_t i = 0; i < 3; i++) {
                fputc(',', f);
                csv_num(f, nums[i]);
            }
            fprintf(f, ",%s,", range_name(p->range));
            csv_num(f, e->base);
            fputc(',', f);
            csv_num(f, e->derivative_per_unit);
            fputc(',', f);
            csv_str(f, du);
            const double rest[] = {e->elasticity, e->at_lo, e->at_hi, e->swing};
            for (size_t i = 0; i < 4; i++) {
                fputc(',', f);
                csv_num(f, rest[i]);
            }
            fputc('\n', f);
        }
    }
}

/* --swing: per cent by default, "10" and "10%" are both 0.1. */
static int read_swing(const char *cmd, const cli_opt *o, const char *val)
{
    double frac;
    if (cli_parse_quantity(&frac, "--swing", val, "%"))
        return -1;
    if (!(frac > 0.0 && frac <= 10.0)) {
        cli_usage_error(cmd, "--swing must be > 0 and <= 1000 (per cent)");
        return -1;
    }
    *(double *)o->dest = frac;
    return 0;
}

/* --metric NAME, repeatable: a metric named twice is kept once. */
static int read_metric(const char *cmd, const cli_opt *o, const char *val)
{
    const kcs_metric **metrics = o->dest;
    kcs_error e;
    const kcs_metric *mt;
    if (kcs_metric_lookup(&mt, val, &e) != KCS_OK) {
        cli_usage_error(cmd, "%s", e.message);
        return -1;
    }
    for (size_t k = 0; k < *o->count; k++)
        if (metrics[k] == mt)
            return 0;
    if (*o->count == o->cap) {
        cli_usage_error(cmd, "at most %d metrics", MAX_METRICS);
        return -1;
    }
    metrics[(*o->count)++] = mt;
    return 0;
}

int cmd_sensitivity(int argc, char **argv)
{
    static const char cmd[] = "sensitivity";
    common_opts c = {FMT_TEXT, NULL, NULL};
    kcs_sensitivity_options opt = KCS_SENSITIVITY_OPTIONS_INIT;
    const kcs_metric *metrics[MAX_METRICS];
    size_t n_metrics = 0;
    const cli_opt opts[] = {
        CLI_OPT_AY(&opt.ay_mps2),
        CLI_OPT_SPEED(&opt.speed_mps),
        {.name = "swing", .kind = CLI_CALL, .dest = &opt.swing_fraction, .call = read_swing},
        {.name = "metric", .kind = CLI_CALL, .dest = metrics, .cap = MAX_METRICS,
         .count = &n_metrics, .many = 1, .call = read_metric},
        {0},
    };
    int parsed = cli_parse(cmd, argc, argv, opts, help, &c);
    if (parsed >= 0)
        return parsed;
    if (c.file == NULL) {
        cli_usage_error(cmd, "missing design or spec file");
        return EXIT_USAGE;
    }
    if (n_metrics) {
        opt.metrics = metrics;
        opt.n_metrics = n_metrics;
    }

    kcs_design *d = NULL;
    kcs_spec *spec = NULL;
    const kcs_vehicle *v;
    ctx x = {0};
    x.file = c.file;
    x.swing_fraction = opt.swing_fraction;
    if (cli_is_spec_file(c.file)) {
        int rc = cli_load_spec(&spec, c.file);
        if (rc != KCS_OK)
            return rc == KCS_ENOMEM ? EXIT_INTERNAL : EXIT_INPUT;
        cli_note_spec(spec, c.file);
        cli_print_warnings(spec->base, 0);
        v = kcs_design_vehicle(spec->base);
        x.name = spec->name;
        x.spec_path = spec->path;
    } else {
        d = cli_load_design(c.file);
        if (!d)
            return EXIT_INPUT;
        v = kcs_design_vehicle(d);
        x.name = kcs_design_name(d);
    }

    kcs_sensitivity_result r;
    kcs_error e;
    int status = EXIT_OK;
    if (kcs_sensitivity_compute(&r, v, spec, &opt, &e) != KCS_OK) {
        status = cli_analysis_failed(spec ? spec->base : d, &e);
        goto out;
    }
    x.r = &r;
    x.v = v;
    x.order = malloc((r.n_params ? r.n_params : 1) * sizeof *x.order);
    if (!x.order)
        status = EXIT_INTERNAL;
    else
        status = out_write(c.output, out_writer_for(c.format, write_json, write_csv, write_text), &x);
    free(x.order);
    kcs_sensitivity_result_dispose(&r);
out:
    kcs_spec_free(spec);
    kcs_design_free(d);
    return status;
}
