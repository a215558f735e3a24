/* SPDX-License-Identifier: MIT */
/* kcsteer identify: K, Df, Dr and the linear range from a steady-state vehicle test. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "values.h"

static const char help[] =
    "usage: kcsteer identify TEST.csv [--design FILE] [--method M] [--window G]\n"
    "                        [--cutoff HZ] [--format text|json|csv] [-o FILE]\n"
    "\n"
    "Identifies the understeer gradient K (with its 95 % interval), the steering-wheel\n"
    "angle gradient, the steering sensitivity, the cornering compliances Df and Dr (from\n"
    "a sideslip channel, with the b/U^2 term) and the linear range (the ay where the fit\n"
    "departs) from an ISO 4138 steady-state test: constant radius, constant speed (slow\n"
    "ramp steer) or constant steering-wheel angle. The file format, the filter and the\n"
    "quasi-steady rules are in docs/identify.md. Steady-state ay is U r; signs ISO 8855\n"
    "(a left turn is positive).\n"
    "\n"
    "With --design, the measured values are set beside the design's budget (0 g) and the\n"
    "least relative change of its budget rows that matches the test is shown (Ipopt).\n"
    "\n"
    "Options:\n"
    "  --design FILE  a design: its budget for the correlation, and the wheelbase,\n"
    "                 cg_to_rear_axle and steering ratio where the test file has none\n"
    "  --method M     constant_radius, constant_speed or constant_steer (overrides the\n"
    "                 file's '# method:' line)\n"
    "  --window G     fit window |ay| <= G (default 0.3 g; g by default)\n"
    "  --cutoff HZ    zero-phase low-pass cut-off (default 2 Hz)\n"
    "  --format F     text (default), json or csv\n"
    "  -o FILE        write to FILE (atomically) instead of standard output\n";

typedef struct ident_ctx {
    const char *test_file, *design_file;
    const kcs_identify_result *r;
    const kcs_correlation *corr; ///< NULL without --design
} ident_ctx;

typedef struct qrow {
    const char *key, *label, *unit;
    double value, ci95;
} qrow;

#define SS_UNIT(x) ((x) * 100.0 / KCS_DEG_PER_RAD) /* 1/(g rad) -> g/100deg */

static size_t quantities(qrow *q, const kcs_identify_result *r)
{
    size_t n = 0;
    q[n++] = (qrow){"K_deg_per_g", "understeer gradient K", "deg/g",
                    DEG_PER_G(r->k_rad_per_mps2.value), DEG_PER_G(r->k_rad_per_mps2.ci95)};
    q[n++] = (qrow){"swa_gradient_deg_per_g", "steering-wheel angle gradient", "deg/g",
                    DEG_PER_G(r->swa_gradient_rad_per_mps2.value),
                    DEG_PER_G(r->swa_gradient_rad_per_mps2.ci95)};
    q[n++] = (qrow){"steering_sensitivity_g_per_100deg", "steering sensitivity", "g/100deg",
                    SS_UNIT(r->steering_sensitivity_per_rad), (double)NAN};
    q[n++] = (qrow){"Df_deg_per_g", "front compliance Df = K + Dr", "deg/g",
                    DEG_PER_G(r->df_rad_per_mps2.value), DEG_PER_G(r->df_rad_per_mps2.ci95)};
    q[n++] = (qrow){"Dr_deg_per_g", "rear compliance Dr", "deg/g",
                    DEG_PER_G(r->dr_rad_per_mps2.value), DEG_PER_G(r->dr_rad_per_mps2.ci95)};
    q[n++] = (qrow){"linear_range_g", "linear range (fit departs at)", "g",
                    r->linear_range_mps2 / MPS2_PER_G, (double)NAN};
    return n;
}

static void row_name(char *buf, size_t size, const kcs_correlation_row *row)
{
    snprintf(buf, size, "%s.%s", row->rear ? "rear" : "front", kcs_budget_row_name(row->row));
}

static void write_text_corr(FILE *f, const ident_ctx *c)
{
    const kcs_correlation *k = c->corr;
    fprintf(f, "\nAgainst the budget of %s (0 g):\n", c->design_file);
    fprintf(f, "%-6s %12s %12s %14s\n", "", "test deg/g", "model deg/g", "test-model");
    const struct { const char *n; double t, m; } v[] = {
        {"K", k->k_test, k->k_model}, {"Df", k->df_test, k->df_model}, {"Dr", k->dr_test, k->dr_model}};
    for (size_t i = 0; i < 3; i++) {
        if (!isfinite(v[i].t)) {
            fprintf(f, "%-6s %12s %12.4f %14s\n", v[i].n, "-", DEG_PER_G(v[i].m), "-");
            continue;
        }
        fprintf(f, "%-6s %12.4f %12.4f %+14.4f\n", v[i].n, DEG_PER_G(v[i].t), DEG_PER_G(v[i].m),
                DEG_PER_G(v[i].t - v[i].m));
    }
    fprintf(f, "\nLeast relative change of the budget rows to match the test's %s\n"
               "(minimise the sum of (change/row)^2; Ipopt %s):\n",
            k->uses_sideslip ? "Df and Dr" : "K (no sideslip channel: Df and Dr not separated)",
            k->solver_status);
    fprintf(f, "%-32s %12s %12s %12s %10s\n", "row", "model deg/g", "change", "matched", "relative");
    for (size_t i = 0; i < k->n; i++) {
        const kcs_correlation_row *row = &k->rows[i];
        char name[64];
        row_name(name, sizeof name, row);
        fprintf(f, "%-32s %12.4f %+12.4f %12.4f %+9.1f %%\n", name,
                DEG_PER_G(row->model_rad_per_mps2), DEG_PER_G(row->change_rad_per_mps2),
                DEG_PER_G(row->model_rad_per_mps2 + row->change_rad_per_mps2),
                100.0 * row->change_rad_per_mps2 / row->model_rad_per_mps2);
    }
}

static void write_text(FILE *f, const void *vp)
{
    const ident_ctx *c = vp;
    const kcs_identify_result *r = c->r;
    fprintf(f, "Identified from %s: %s test, %zu rows at %g Hz\n", c->test_file,
            kcs_test_method_name(r->method), r->rows, r->sample_rate_hz);
    fprintf(f, "filter: %g Hz zero-phase low-pass; quasi-steady samples %zu, fitted %zu "
               "(|ay| <= %.3g g, steady-state ay = U r) at %.1f km/h mean\n",
            r->cutoff_hz, r->quasi_steady, r->fitted, r->window_mps2 / MPS2_PER_G,
            r->speed_mean_mps * 3.6);
    char ratio[32] = "not used", rear[32] = "not used";
    if (isfinite(r->steering_ratio))
        snprintf(ratio, sizeof ratio, "%.4g", r->steering_ratio);
    if (isfinite(r->cg_to_rear_axle_m) && r->has_sideslip)
        snprintf(rear, sizeof rear, "%.4g m", r->cg_to_rear_axle_m);
    fprintf(f, "vehicle: wheelbase %.4g m, steering ratio %s, cg_to_rear_axle %s\n",
            r->wheelbase_m, ratio, rear);
    fprintf(f, "convention: K > 0 understeer; D is axle slip out of the turn per g\n\n");
    fprintf(f, "%-34s %12s %14s  %s\n", "quantity", "value", "95 % interval", "unit");
    qrow q[8];
    size_t n = quantities(q, r);
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(q[i].value)) {
            const char *why = i == 5 ? "(linear to the end of the data)"
                              : i == 2 ? "(constant-speed tests only)"
                              : i == 1 ? "(not from a constant-steer test)"
                                       : "(needs a sideslip channel)";
            fprintf(f, "%-34s %12s %14s  %s %s\n", q[i].label, "-", "", q[i].unit, why);
            continue;
        }
        char ci[32] = "";
        if (isfinite(q[i].ci95))
            snprintf(ci, sizeof ci, "+/- %.3g", q[i].ci95);
        fprintf(f, "%-34s %12.4f %14s  %s\n", q[i].label, q[i].value, ci, q[i].unit);
    }
    fprintf(f, "largest quasi-steady ay %.3f g; K-fit residual %.3g deg rms (road wheel)\n",
            r->ay_max_mps2 / MPS2_PER_G, r->residual_rms_rad * KCS_DEG_PER_RAD);
    if (c->corr)
        write_text_corr(f, c);
}

static void write_json(FILE *f, const void *vp)
{
    const ident_ctx *c = vp;
    const kcs_identify_result *r = c->r;
    json j;
    json_open(&j, f);
    json_kv_str(&j, "test_file", c->test_file);
    json_kv_str(&j, "method", kcs_test_method_name(r->method));
    json_kv_num(&j, "rows", (double)r->rows);
    json_kv_num(&j, "sample_rate_Hz", r->sample_rate_hz);
    json_kv_num(&j, "cutoff_Hz", r->cutoff_hz);
    json_kv_num(&j, "window_g", r->window_mps2 / MPS2_PER_G);
    json_kv_num(&j, "quasi_steady_samples", (double)r->quasi_steady);
    json_kv_num(&j, "fitted_samples", (double)r->fitted);
    json_kv_num(&j, "speed_mean_mps", r->speed_mean_mps);
    json_kv_num(&j, "wheelbase_m", r->wheelbase_m);
    json_kv_num(&j, "steering_ratio", r->steering_ratio);
    json_kv_num(&j, "cg_to_rear_axle_m", r->cg_to_rear_axle_m);
    qrow q[8];
    size_t n = quantities(q, r);
    for (size_t i = 0; i < n; i++) {
        json_kv_num(&j, q[i].key, q[i].value);
        if (i != 2 && i != 5) {
            char key[64];
            snprintf(key, sizeof key, "%s_ci95", q[i].key);
            json_kv_num(&j, key, q[i].ci95);
        }
    }
    json_kv_num(&j, "ay_max_g", r->ay_max_mps2 / MPS2_PER_G);
    json_kv_num(&j, "residual_rms_deg", r->residual_rms_rad * KCS_DEG_PER_RAD);
    json_kv_num(&j, "autocorrelation_time", r->autocorrelation_time);
    if (c->corr) {
        const kcs_correlation *k = c->corr;
        json_kv_begin_object(&j, "correlation");
        json_kv_str(&j, "design", c->design_file);
        json_kv_bool(&j, "uses_sideslip", k->uses_sideslip);
        json_kv_num(&j, "K_model_deg_per_g", DEG_PER_G(k->k_model));
        json_kv_num(&j, "Df_model_deg_per_g", DEG_PER_G(k->df_model));
        json_kv_num(&j, "Dr_model_deg_per_g", DEG_PER_G(k->dr_model));
        json_kv_str(&j, "solver_status", k->solver_status);
        json_kv_begin_array(&j, "rows");
        for (size_t i = 0; i < k->n; i++) {
            char name[64];
            row_name(name, sizeof name, &k->rows[i]);
            json_begin_object(&j);
            json_kv_str(&j, "row", name);
            json_kv_num(&j, "model_deg_per_g", DEG_PER_G(k->rows[i].model_rad_per_mps2));
            json_kv_num(&j, "change_deg_per_g", DEG_PER_G(k->rows[i].change_rad_per_mps2));
            json_end_object(&j);
        }
        json_end_array(&j);
        json_end_object(&j);
    }
    json_close(&j, "}");
}

static void write_csv(FILE *f, const void *vp)
{
    const ident_ctx *c = vp;
    qrow q[8];
    size_t n = quantities(q, c->r);
    fputs("quantity,value,ci95,unit\n", f);
    for (size_t i = 0; i < n; i++) {
        fprintf(f, "%s,", q[i].key);
        csv_num(f, q[i].value);
        fputc(',', f);
        csv_num(f, q[i].ci95);
        fprintf(f, ",%s\n", q[i].unit);
    }
    for (size_t i = 0; c->corr && i < c->corr->n; i++) {
        char name[64];
        row_name(name, sizeof name, &c->corr->rows[i]);
        fprintf(f, "change.%s,", name);
        csv_num(f, DEG_PER_G(c->corr->rows[i].change_rad_per_mps2));
        fputs(",,deg/g\n", f);
    }
}

static int parse_args(int argc, char **argv, common_opts *c, const char **design,
                      kcs_identify_options *o)
{
    int method = (int)o->method;
    const char *const methods[] = {kcs_test_method_name((kcs_test_method)0),
                                   kcs_test_method_name((kcs_test_method)1),
                                   kcs_test_method_name((kcs_test_method)2), NULL};
    const cli_opt opts[] = {
        {.name = "design", .kind = CLI_STRING, .dest = design},
        {.name = "method", .kind = CLI_NAME, .dest = &method, .names = methods,
         .why = "unknown method '%s' (constant_radius, constant_speed or constant_steer)"},
        {.name = "window", .kind = CLI_QUANTITY, .dest = &o->window_mps2, .unit = "g",
         .min = 0.02 * MPS2_PER_G, .max = 2.0 * MPS2_PER_G, .per_unit = MPS2_PER_G,
         .range_unit = "g", .why = "a fit needs 0.02 g of spread; 2 g is beyond any tyre"},
        {.name = "cutoff", .kind = CLI_QUANTITY, .dest = &o->cutoff_hz, .unit = "Hz", .min = 0.1,
         .max = 50.0, .per_unit = 1.0, .range_unit = "Hz",
         .why = "steady-state content is below 2 Hz"},
        {0},
    };
    int parsed = cli_parse("identify", argc, argv, opts, help, c);
    if (parsed >= 0)
        return parsed;
    o->method = (kcs_test_method)method;
    if (!c->file) {
        cli_usage_error("identify", "missing test file (TEST.csv)");
        return EXIT_USAGE;
    }
    return -1;
}

int cmd_identify(int argc, char **argv)
{
    common_opts c = {FMT_TEXT, NULL, NULL};
    const char *design_file = NULL;
    kcs_identify_options o = KCS_IDENTIFY_OPTIONS_INIT;
    int status = parse_args(argc, argv, &c, &design_file, &o);
    if (status >= 0)
        return status;
    cli_note_input(c.file, "test file");
    if (design_file)
        cli_note_input(design_file, "input design");
    if (c.output && cli_check_output(c.output) != EXIT_OK)
        return EXIT_IO;
    kcs_design *d = NULL;
    kcs_budget b;
    if (design_file) {
        if (!(d = cli_load_design(design_file)))
            return EXIT_INPUT;
        const kcs_vehicle *v = kcs_design_vehicle(d);
        kcs_error e;
        if (kcs_budget_compute(&b, v, 0.0, &e) != KCS_OK) {
            status = cli_analysis_failed(d, &e);
            kcs_design_free(d);
            return status;
        }
        kcs_identify_options_from_vehicle(&o, v);
    }
    kcs_identify_result r;
    kcs_error e;
    int rc = kcs_identify_load_file(&r, c.file, &o, &e);
    if (rc != KCS_OK) {
        cli_print_error(&e);
        kcs_design_free(d);
        return cli_exit_for(rc);
    }
    kcs_correlation corr;
    ident_ctx ctx = {c.file, design_file, &r, NULL};
    if (d) {
        rc = kcs_identify_correlate(&corr, &b, &r, &e);
        if (rc != KCS_OK) {
            fprintf(stderr, "%s: correlation with %s: %s\n", cli_command, design_file, e.message);
            kcs_design_free(d);
            return cli_exit_for(rc);
        }
        ctx.corr = &corr;
    }
    status = out_write(c.output, out_writer_for(c.format, write_json, write_csv, write_text), &ctx);
    kcs_design_free(d);
    return status;
}
