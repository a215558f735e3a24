/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: target-setting reports (docs/report.md). Each section runs the calculator
 * through the public API and writes tables and charts through the document writer.
 */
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
#include <kcsteer/sweep.h>

#include "report_dir_priv.h"
#include "report_section_priv.h"

/* ---- design summary and conventions ---- */

/* @p optimised: NULL for a design as its file gives it; else what the vehicle is, the
 * spec's result ("optimised" or "best compromise"), named after the spec. */
static void section_summary(rep *r, const kcs_vehicle *v, const char *name, const char *file,
                            const char *optimised, const char *spec_name, const char *spec_path)
{
    rdoc *d = &r->doc;
    static const char *const paths[] = {
        "vehicle.mass", "vehicle.yaw_inertia", "vehicle.cg_to_front_axle",
        "vehicle.cg_to_rear_axle", "vehicle.cg_height", "front.axle_cornering_stiffness",
        "rear.axle_cornering_stiffness", "front.tyre.cornering_stiffness",
        "rear.tyre.cornering_stiffness", "roll.gradient", "front.roll_steer", "rear.roll_steer",
        "front.roll_camber", "rear.roll_camber", "steering.ratio", "steering.stiffness",
        "steering.torsion_bar_stiffness", "steering.caster_trail",
    };
    rdoc_heading(d, 2, "design", "Design summary");
    if (optimised)
        rdoc_para(d, "Design `%s, %s`: the base design `%s` from `%s` with the free parameters "
                     "of `%s` at the values the optimiser found (\"Baseline and optimised "
                     "parameters\" above). The values below are this design's, in the base "
                     "file's default units; a blank (not given) value is derived or unused.",
                  spec_name, optimised, name, file, spec_path);
    else
        rdoc_para(d, "Design `%s` from `%s`. The values below are the file's, in its default "
                     "units; a blank (not given) value is derived or unused. The whole file is "
                     "the input of record.", name, file);
    const char *hdr[] = {"parameter", "value"};
    rdoc_table_begin(d, 2, hdr);
    char val[64];
    double L = kcs_vehicle_wheelbase(v);
    snprintf(val, sizeof val, "%.5g m", L);
    rdoc_table_row(d, (const char *[]){"wheelbase a + b", val});
    snprintf(val, sizeof val, "%.4g %%", 100.0 * v->b_m / L);
    rdoc_table_row(d, (const char *[]){"static front load share b / L", val});
    for (size_t i = 0; i < N_(paths); i++) {
        kcs_field_ref f;
        if (kcs_vehicle_field_lookup(&f, paths[i], NULL) != KCS_OK)
            continue;
        double si = kcs_vehicle_field_get(v, &f);
        if (si == 0.0 || (strcmp(paths[i], "roll.gradient") == 0 && si < 0.0))
            continue;
        char key[96];
        snprintf(key, sizeof key, "`%s`", paths[i]);
        field_text(val, sizeof val, &f, si);
        rdoc_table_row(d, (const char *[]){key, val});
    }
    rdoc_table_end(d);
}

static void section_conventions(rep *r)
{
    rdoc *d = &r->doc;
    rdoc_heading(d, 2, "conventions", "Sign and unit conventions");
    rdoc_list_item(d, "SI inside, angles in radians; g = 9.80665 m/s^2. Degrees and g appear only "
                      "at input and output; every number here carries its unit.");
    rdoc_list_item(d, "K = Df - Dr in deg/g: K > 0 understeer, K < 0 oversteer. Each budget row is "
                      "a cornering compliance (deg of axle slip or steer per g of lateral "
                      "acceleration) of the front axle (Df) or the rear (Dr).");
    rdoc_list_item(d, "Steer is positive out of the turn on both axles (so front roll steer "
                      "out of the turn adds understeer, rear roll steer out of the turn adds "
                      "oversteer); camber is positive leaning out of the turn.");
    rdoc_list_item(d, "Roll steer and roll camber are per degree of body roll; lateral-force "
                      "and aligning-torque compliances are per wheel, from the parallel (both "
                      "wheels) K&C load case.");
    rdoc_list_item(d, "Lateral acceleration, yaw rate and steer follow ISO 8855 for a left turn; "
                      "magnitudes toward the turn are positive. Steering-wheel angle = overall "
                      "ratio x road-wheel angle.");
    rdoc_list_item(d, "Characteristic speed sqrt(L/K) for K > 0, critical speed sqrt(-L/K) for K < 0 "
                      "(K in rad/(m/s^2)); the 2-DOF model uses the budget's effective axle "
                      "stiffnesses C_eff = m_i / D_i.");
    rdoc_list_end(d);
}

/* ---- the whole vehicle ---- */

static void vehicle_sections(rep *r, const kcs_vehicle *v, const kcs_spec *spec)
{
    progress(r, "budget");
    kcs_budget b;
    int ok = kcs_report__budget(r, v, &b);
    progress(r, "steady-state cornering");
    kcs_report__sweep(r, v);
    progress(r, "steering system");
    kcs_report__steering(r, v);
    if (ok)
        kcs_report__dynamics(r, v, &b);  /* after the budget section has said why not */
    kcs_report__traction(&r->doc, v, r->opt->ax_mps2);
    progress(r, "on-centre weave");
    kcs_report__oncentre(r, v);
    progress(r, "sensitivities");
    kcs_report__sensitivity(&r->doc, v, spec, r->opt->swing_fraction);
}

static void report_head(rep *r)
{
    if (r->opt->command)
        rdoc_para(&r->doc, "Made by `%s` with kcsteer %s. Regenerate it with the same command (and `-o DIR`); "
                           "every chart's series are in `data/` as CSV and JSON.",
                  r->opt->command, KCS_VERSION_STRING);
    else
        rdoc_para(&r->doc, "Made with kcsteer %s; every chart's series are in `data/` as CSV and "
                           "JSON.", KCS_VERSION_STRING);
    rdoc_para(&r->doc, "The charts draw each curve to within 0.25 pt and leave out a marker closer "
                       "than 3 pt to the one before, which the eye could not tell apart; the data "
                       "files keep every point.");
}

static const kcs_report_options default_opts = KCS_REPORT_OPTIONS_INIT;

/* "designs/sedan.yaml" -> "sedan". */
static const char *file_stem(char *buf, size_t size, const char *path)
{
    const char *slash = strrchr(path, '/');
    snprintf(buf, size, "%s", slash ? slash + 1 : path);
    size_t len = strlen(buf);
    if (len > 5 && strcmp(buf + len - 5, ".yaml") == 0)
        buf[len - 5] = '\0';
    return buf;
}

int kcs_report_design(kcs_report_outcome *out, const char *dir, const kcs_design *design,
                      const kcs_report_options *opts, kcs_error *err)
{
    if (!dir || !design)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "no report directory or design");
    rep r = {.opt = opts ? opts : &default_opts, .err = err};
    kcs_report_input inputs[KCS_REPORT_MAX_COMPARE + KCS_REPORT_MAX_TESTS + 3] = {
        {kcs_design_path(design), "input design"}};
    size_t n_in = 1;
    for (int rear = 0; rear < 2; rear++)
        if (kcs_design_tyre_path(design, rear))
            inputs[n_in++] = (kcs_report_input){kcs_design_tyre_path(design, rear), "input property file"};
    for (size_t i = 0; i < r.opt->n_compare && i < KCS_REPORT_MAX_COMPARE; i++)
        inputs[n_in++] = (kcs_report_input){kcs_design_path(r.opt->compare[i]), "input design"};
    for (size_t i = 0; i < r.opt->n_tests && i < KCS_REPORT_MAX_TESTS; i++)
        inputs[n_in++] = (kcs_report_input){r.opt->tests[i], "test file"};
    kcs_report_dir tmp;
    int rc = kcs_report_dir_begin(&tmp, dir, inputs, n_in, err);
    if (rc)
        return rc;
    const kcs_vehicle *v = kcs_design_vehicle(design);
    char title[256];
    snprintf(title, sizeof title, "kcsteer report: %s", kcs_design_name(design));
    char stems[KCS_REPORT_MAX_COMPARE + 1][128]; /* the legend names, to the end */
    if (rdoc_open(&r.doc, tmp.path, title, err) == KCS_OK) {
        r.doc.stop = r.opt->stop;
        report_head(&r);
        /* Columns are headed by file names: design names are sentences. */
        const kcs_vehicle *vs[KCS_REPORT_MAX_COMPARE + 1] = {v};
        const char *names[KCS_REPORT_MAX_COMPARE + 1];
        size_t n = r.opt->n_compare < KCS_REPORT_MAX_COMPARE ? r.opt->n_compare
                                                             : KCS_REPORT_MAX_COMPARE;
        for (size_t i = 0; i <= n; i++) {
            const kcs_design *di = i ? r.opt->compare[i - 1] : design;
            vs[i] = kcs_design_vehicle(di);
            names[i] = file_stem(stems[i], sizeof stems[i], kcs_design_path(di));
        }
        progress(&r, "key figures");
        kcs_report__key_figures(&r, n + 1, vs, names);
        rdoc_contents(&r.doc);
        section_summary(&r, v, kcs_design_name(design), kcs_design_path(design), NULL, NULL, NULL);
        section_conventions(&r);
        kcs_report__kc(&r.doc, design);
        if (n > 0) {
            kcs_report__compare(&r.doc, "compare", "Side by side", n + 1, vs, names);
            r.n_over = n; /* and on every curve chart below */
            for (size_t i = 0; i <= n; i++) {
                if (i)
                    r.over[i - 1] = vs[i];
                r.name[i] = names[i];
            }
        }
        vehicle_sections(&r, v, NULL);
        kcs_report__tyres(&r.doc, design);
        kcs_report__correlation(&r.doc, v, r.opt->n_tests, r.opt->tests);
    }
    rc = rdoc_close(&r.doc);
    if (out)
        *out = (kcs_report_outcome){1, 0, r.doc.n_figures};
    return kcs_report_dir_end(&tmp, rc, err);
}

int kcs_report_spec(kcs_report_outcome *out, const char *dir, const kcs_spec *spec,
                    const kcs_report_options *opts, kcs_error *err)
{
    if (!dir || !spec)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "no report directory or spec");
    rep r = {.opt = opts ? opts : &default_opts, .err = err};
    /* The destination is checked before the optimisation, which can take long. */
    kcs_report_dir tmp;
    const kcs_report_input inputs[] = {{spec->path, "spec"},
                                       {spec->design_path, "spec's base design"}};
    int rc = kcs_report_dir_begin(&tmp, dir, inputs, 2, err);
    if (rc)
        return rc;
    progress(&r, "optimising");
    kcs_target_options to = KCS_TARGET_OPTIONS_INIT;
    to.starts = r.opt->starts ? r.opt->starts : 1;
    to.jobs = r.opt->jobs ? r.opt->jobs : 1;
    to.stop = r.opt->stop;
    to.progress = 0;
    kcs_target_result res;
    kcs_target_result_init(&res);
    kcs_error te = {0};
    rc = kcs_target_optimise(&res, spec, &to, &te);
    if (res.interrupted || (r.opt->stop && *r.opt->stop)) {
        kcs_target_result_dispose(&res);
        return kcs_report_dir_end(&tmp, kcs_error_set(err, KCS_ERROR, NOLOC, "interrupted"), err);
    }
    if (rc != KCS_OK && rc != KCS_EINFEASIBLE && !res.optimum) {
        kcs_target_result_dispose(&res);
        if (err)
            *err = te;
        return kcs_report_dir_end(&tmp, rc, err);
    }
    const kcs_vehicle *base = kcs_design_vehicle(spec->base);
    const kcs_vehicle *best = res.optimum ? res.optimum : base;
    char title[256];
    snprintf(title, sizeof title, "kcsteer report: %s", spec->name);
    if (rdoc_open(&r.doc, tmp.path, title, err) == KCS_OK) {
        r.doc.stop = r.opt->stop;
        report_head(&r);
        rdoc_para(&r.doc, "Spec `%s` on the base design `%s`: %zu free parameters, %zu targets, "
                          "objective `%s`, %zu start%s.",
                  spec->path, spec->design_path, spec->n_free, spec->n_targets,
                  kcs_spec_objective_name(spec->objective), res.starts, res.starts == 1 ? "" : "s");
        kcs_report__outcome(&r, spec, &res);
        progress(&r, "key figures");
        kcs_report__key_figures(&r, 2, (const kcs_vehicle *const[]){base, best},
                                (const char *const[]){"baseline", res.status == KCS_OK ? "optimised" : "best compromise"});
        kcs_report__targets(&r, spec, &res);
        rdoc_contents(&r.doc);
        kcs_report__parameters(&r, spec, &res);
        kcs_report__valve(&r, spec, &res);
        kcs_report__front(&r, spec, &res);
        kcs_report__compare(&r.doc, "compare", "Baseline against optimised", 2,
                            (const kcs_vehicle *const[]){base, best},
                            (const char *const[]){"baseline", "optimised"});
        kcs_report__history(&r, &res);
        kcs_report__explore(&r, spec);
        section_conventions(&r);
        const char *what = res.status == KCS_OK ? "optimised" : "best compromise";
        rdoc_heading(&r.doc, 1, "optimised", "The %s design", what);
        section_summary(&r, best, kcs_design_name(spec->base), spec->design_path,
                        res.optimum ? what : NULL, spec->name, spec->path);
        if (res.optimum) { /* the baseline beside it on every curve chart */
            r.n_over = 1;
            r.over[0] = base;
            r.name[0] = what;
            r.name[1] = "baseline";
        }
        vehicle_sections(&r, best, spec);
    }
    rc = rdoc_close(&r.doc);
    if (out)
        *out = (kcs_report_outcome){res.status == KCS_OK, res.elastic, r.doc.n_figures};
    kcs_target_result_dispose(&res);
    return kcs_report_dir_end(&tmp, rc, err);
}
