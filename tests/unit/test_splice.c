/* SPDX-License-Identifier: MIT */
/* kcs_design_splice(): values replaced in the unit written, everything else kept byte for
 * byte, a value the file does not write added beside its siblings; the expected texts are
 * written out by hand. Also the speed-target limits in q = K/L (kcs_spec_target_set_form()). */
#define _XOPEN_SOURCE 700 /* realpath, mkdtemp */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <kcsteer/kcsteer.h>

#include "kcstest.h"

static const char design[] =
    "name: t   # kept\n"
    "vehicle:\n"
    "  cg_height: 560 mm      # in mm\n"
    "front:\n"
    "  roll_steer: 4 %\n"
    "  tyre: {cornering_stiffness: {c1: 0.19 1/deg, c2: -5.5e-6 1/(deg*N)}}\n"
    "steering:\n"
    "  ratio: 15.2\n"
    "roll:\n"
    "  stiffness_distribution_front: 60 %\n";

static void test_splice_text(void)
{
    kcs_field_ref h, rs, c1, tb, ratio;
    kcs_error e;
    CHECK_OK(kcs_vehicle_field_lookup(&h, "vehicle.cg_height", &e), &e);
    CHECK_OK(kcs_vehicle_field_lookup(&rs, "front.roll_steer", &e), &e);
    CHECK_OK(kcs_vehicle_field_lookup(&c1, "front.tyre.cornering_stiffness.c1", &e), &e);
    CHECK_OK(kcs_vehicle_field_lookup(&tb, "steering.torsion_bar_stiffness", &e), &e);
    CHECK_OK(kcs_vehicle_field_lookup(&ratio, "steering.ratio", &e), &e);
    const double deg = 3.14159265358979323846 / 180.0;
    /* 0.5123 m in mm; 5.5 % as a fraction 0.055; c1 0.2 1/deg in SI 1/rad; the torsion bar
     * (not written) 1.8 N*m/deg; the ratio (bare) 16.25. */
    const kcs_splice_value v[] = {
        {&h, 0.51234, 4}, {&rs, 0.055, 3}, {&c1, 0.2 / deg, 3}, {&tb, 1.8 / deg, 3}, {&ratio, 16.25, 4}};
    char *out = NULL;
    size_t len = 0, added = 0;
    CHECK_OK(kcs_design_splice(&out, &len, design, strlen(design), v, 5, NULL, NULL, "head line\nsecond", &added,
                               &e), &e);
    static const char want[] =
        "# head line\n"
        "# second\n"
        "name: t   # kept\n"
        "vehicle:\n"
        "  cg_height: 512.3 mm    # in mm\n"
        "front:\n"
        "  roll_steer: 5.5 %\n"
        "  tyre: {cornering_stiffness: {c1: 0.2 1/deg, c2: -5.5e-6 1/(deg*N)}}\n"
        "steering:\n"
        "  ratio: 16.25\n"
        "  torsion_bar_stiffness: 1.8 N*m/deg  # added by kcsteer optimise: free, not written in the base design\n"
        "roll:\n"
        "  stiffness_distribution_front: 60 %\n";
    CHECK(out != NULL && strcmp(out, want) == 0);
    if (out && strcmp(out, want) != 0)
        kcst_note("got:\n%s", out);
    CHECK(len == strlen(want));
    CHECK(added == 1);
    free(out);
}

static void test_speed_limits(void)
{
    const kcs_metric *crit, *chr;
    kcs_error e;
    CHECK_OK(kcs_metric_lookup(&crit, "critical_speed_mps", &e), &e);
    CHECK_OK(kcs_metric_lookup(&chr, "characteristic_speed_mps", &e), &e);
    /* Ucrit in [40, 50] m/s: q = K/L in [-1/40^2, -1/50^2]. */
    kcs_spec_target t = {.metric = crit, .name = crit->name, .min = 40.0, .max = 50.0};
    kcs_spec_target_set_form(&t);
    CHECK(t.form == KCS_TARGET_FORM_INVERSE_SPEED2);
    CHECK_REL(t.q_min, -1.0 / 1600.0, 1e-15);
    CHECK_REL(t.q_max, -1.0 / 2500.0, 1e-15);
    /* Ucrit >= 60: q >= -1/3600, no upper limit (understeer meets it). */
    t.max = HUGE_VAL;
    t.min = 60.0;
    kcs_spec_target_set_form(&t);
    CHECK_REL(t.q_min, -1.0 / 3600.0, 1e-15);
    CHECK(t.q_max == HUGE_VAL);
    CHECK_STR(kcs_spec_target_none(&t, 1e-3), "none: understeer");
    CHECK_STR(kcs_spec_target_none(&t, 0.0), "none: neutral steer");
    CHECK(kcs_spec_target_none(&t, -1e-3) == NULL);
    /* Uchar <= 30 m/s: q >= 1/900; Uchar >= 20 m/s only: 0 <= q <= 1/400. */
    kcs_spec_target u = {.metric = chr, .name = chr->name, .min = -HUGE_VAL, .max = 30.0};
    kcs_spec_target_set_form(&u);
    CHECK_REL(u.q_min, 1.0 / 900.0, 1e-15);
    CHECK(u.q_max == HUGE_VAL);
    u.min = 20.0;
    u.max = HUGE_VAL;
    kcs_spec_target_set_form(&u);
    CHECK(u.q_min == 0.0);
    CHECK_REL(u.q_max, 1.0 / 400.0, 1e-15);
    CHECK_STR(kcs_spec_target_none(&u, -1e-3), "none: oversteer");
    /* Any other metric: its own limits. */
    const kcs_metric *k;
    CHECK_OK(kcs_metric_lookup(&k, "K_deg_per_g", &e), &e);
    kcs_spec_target w = {.metric = k, .name = k->name, .min = 2.0, .max = 3.0};
    kcs_spec_target_set_form(&w);
    CHECK(w.form == KCS_TARGET_FORM_METRIC && w.q_min == 2.0 && w.q_max == 3.0);
}

/* A value given by a K&C data source, flow and block style, takes the data source's place;
 * the relative file names are rewritten for the folder the text goes to. The folders:
 * T/a/design.yaml, T/data/kc.csv (exists), T/a/sub/out.yaml; T/data/gone.csv does not. */
static void test_splice_sources_and_paths(void)
{
    char root[] = "/tmp/kcs-splice-XXXXXX";
    CHECK(mkdtemp(root) != NULL);
    char a[256], data[256], sub[256], csv[256], design_file[256], target[256];
    snprintf(a, sizeof a, "%s/a", root);
    snprintf(data, sizeof data, "%s/data", root);
    snprintf(sub, sizeof sub, "%s/a/sub", root);
    snprintf(csv, sizeof csv, "%s/data/kc.csv", root);
    snprintf(design_file, sizeof design_file, "%s/a/design.yaml", root);
    snprintf(target, sizeof target, "%s/a/sub/out.yaml", root);
    CHECK(mkdir(a, 0700) == 0 && mkdir(data, 0700) == 0 && mkdir(sub, 0700) == 0);
    FILE *f = fopen(csv, "w");
    CHECK(f != NULL);
    if (f)
        fclose(f);
    static const char text[] =
        "front:\n"
        "  roll_steer: {from: ../data/kc.csv, test: roll, channel: toe}  # rig\n"
        "  roll_camber:\n"
        "    from: ../data/kc.csv\n"
        "    test: roll\n"
        "  lateral_force_steer: {from: ../data/gone.csv, test: lateral_parallel, channel: toe}\n"
        "  tyre: {property_file: \"../data/kc.csv\"}\n"
        "rear:\n"
        "  roll_steer: {from: /abs/kc.csv, test: roll, channel: toe}\n";
    kcs_field_ref rs, rc;
    kcs_error e;
    CHECK_OK(kcs_vehicle_field_lookup(&rs, "front.roll_steer", &e), &e);
    CHECK_OK(kcs_vehicle_field_lookup(&rc, "front.roll_camber", &e), &e);
    const kcs_splice_value v[] = {{&rs, 0.055, 3}, {&rc, -0.25, 2}};
    char *out = NULL;
    size_t len = 0, added = 9;
    CHECK_OK(kcs_design_splice(&out, &len, text, strlen(text), v, 2, design_file, target, NULL,
                               &added, &e), &e);
    /* roll_steer and roll_camber written in the field's default unit (a fraction, as the
     * schema's bare number); the gone file's name absolute; the absolute one kept; the
     * folder of out.yaml is one below the design's, so ../data becomes ../../data. */
    char *real_root = realpath(root, NULL); /* as the library resolves it */
    CHECK(real_root != NULL);
    char want[2048];
    snprintf(want, sizeof want,
             "front:\n"
             "  roll_steer: 0.055  # rig\n"
             "  roll_camber:\n"
             "    -0.25\n"
             "  lateral_force_steer: {from: %s/a/../data/gone.csv, test: lateral_parallel, channel: toe}\n"
             "  tyre: {property_file: ../../data/kc.csv}\n"
             "rear:\n"
             "  roll_steer: {from: /abs/kc.csv, test: roll, channel: toe}\n", real_root);
    CHECK(out != NULL && strcmp(out, want) == 0);
    if (out && strcmp(out, want) != 0)
        kcst_note("got:\n%s\nwant:\n%s", out, want);
    CHECK(added == 0);
    free(out);
    free(real_root);
    /* Written beside the design: every name as written. */
    snprintf(target, sizeof target, "%s/a/out.yaml", root);
    CHECK_OK(kcs_design_splice(&out, &len, text, strlen(text), v, 0, design_file, target, NULL,
                               NULL, &e), &e);
    CHECK(out != NULL && strcmp(out, text) == 0);
    free(out);
    unlink(csv);
    rmdir(sub);
    rmdir(data);
    rmdir(a);
    rmdir(root);
}

int main(void)
{
    static const kcst_case cases[] = {
        {"splice: values in the unit written, the rest kept, a missing value added", test_splice_text},
        {"speed targets: limits in q = K/L, none reasons", test_speed_limits},
        {"splice: a K&C data source replaced by its value, file names for the new folder",
         test_splice_sources_and_paths},
        {NULL, NULL},
    };
    return kcst_run(cases);
}
