/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the report's correlation section: each vehicle test file (kcsteer identify,
 * <kcsteer/identify.h>) against the design's 0 g budget, and the least relative change of
 * the budget rows that would match it (kcs_identify_correlate()).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <kcsteer/budget.h>
#include <kcsteer/identify.h>
#include <kcsteer/report.h>
#include <kcsteer/steering.h>

#include "report_priv.h"

#define DEG_PER_G_OF(x) ((x) * KCS_DEG_PER_RAD * KCS_G_MPS2)

static const char *value_ci(char *buf, size_t size, kcs_fit_value v)
{
    char a[32], b[32];
    if (!isfinite(v.value))
        return rfmt(buf, size, v.value, 4);
    snprintf(buf, size, "%s +/- %s", rfmt(a, sizeof a, DEG_PER_G_OF(v.value), 4),
             rfmt(b, sizeof b, DEG_PER_G_OF(v.ci95), 2));
    return buf;
}

static void one_test(rdoc *d, const kcs_vehicle *v, const kcs_budget *b, const char *path,
                     size_t index)
{
    kcs_identify_options o = KCS_IDENTIFY_OPTIONS_INIT;
    kcs_identify_options_from_vehicle(&o, v);
    kcs_identify_result r;
    kcs_error e;
    char id[32];
    snprintf(id, sizeof id, "correlation-%zu", index + 1);
    rdoc_heading(d, 3, id, "Test `%s`", path);
    if (kcs_identify_load_file(&r, path, &o, &e) != KCS_OK) {
        rdoc_callout(d, "fail", "not identified: %s", e.message);
        return;
    }
    kcs_correlation c;
    int crc = kcs_identify_correlate(&c, b, &r, &e);
    char lr[32];
    rdoc_para(d, "%s test, %zu rows at %g Hz; %zu quasi-steady samples, %zu fitted within "
                 "|ay| <= %.3g g at %.1f km/h mean (steady-state ay = U r, %g Hz zero-phase "
                 "low-pass); linear range %s.",
              kcs_test_method_name(r.method), r.rows, r.sample_rate_hz, r.quasi_steady, r.fitted,
              r.window_mps2 / KCS_G_MPS2, r.speed_mean_mps * 3.6, r.cutoff_hz,
              isfinite(r.linear_range_mps2)
                  ? (snprintf(lr, sizeof lr, "%.3g g", r.linear_range_mps2 / KCS_G_MPS2), lr)
                  : "to the end of the data");
    const char *hdr[] = {"quantity", "unit", "test (95 % interval)", "model", "test - model"};
    rdoc_table_begin(d, 5, hdr);
    const struct { const char *name; kcs_fit_value t; double m; } q[] = {
        {"understeer gradient K", r.k_rad_per_mps2, b->k_rad_per_mps2},
        {"front compliance Df", r.df_rad_per_mps2, b->df_rad_per_mps2},
        {"rear compliance Dr", r.dr_rad_per_mps2, b->dr_rad_per_mps2},
    };
    for (size_t i = 0; i < 3; i++) {
        char t[64], m[32], dd[32];
        const char *row[] = {q[i].name, "deg/g", value_ci(t, sizeof t, q[i].t),
                             rfmt(m, sizeof m, DEG_PER_G_OF(q[i].m), 4),
                             rfmt(dd, sizeof dd, DEG_PER_G_OF(q[i].t.value - q[i].m), 3)};
        rdoc_table_row(d, row);
    }
    rdoc_table_end(d);
    if (crc != KCS_OK) {
        rdoc_callout(d, "note", "no correlation: %s", e.message);
        return;
    }
    rdoc_para(d, "The least relative change of the budget rows (minimum sum of (change/row)^2, "
                 "Ipopt %s) that matches the test's %s; the largest relative changes first:",
              c.solver_status, c.uses_sideslip ? "Df and Dr" : "K (no sideslip channel)");
    const char *h2[] = {"row", "model (deg/g)", "change (deg/g)", "relative"};
    rdoc_table_begin(d, 4, h2);
    for (size_t i = 0; i < c.n && i < 8; i++) {
        char name[64], label[96], m[32], ch[32], rel[32];
        snprintf(name, sizeof name, "%s.%s", c.rows[i].rear ? "rear" : "front",
                 kcs_budget_row_name(c.rows[i].row));
        snprintf(rel, sizeof rel, "%+.1f %%",
                 100.0 * c.rows[i].change_rad_per_mps2 / c.rows[i].model_rad_per_mps2);
        const char *row[] = {kcs_report__key_label(label, sizeof label, name),
                             rfmt(m, sizeof m, DEG_PER_G_OF(c.rows[i].model_rad_per_mps2), 4),
                             rfmt(ch, sizeof ch, DEG_PER_G_OF(c.rows[i].change_rad_per_mps2), 3),
                             rel};
        rdoc_table_row(d, row);
    }
    rdoc_table_end(d);
}

void kcs_report__correlation(rdoc *d, const kcs_vehicle *v, size_t n, const char *const *tests)
{
    if (n == 0 || rdoc_stopped(d))
        return;
    if (n > KCS_REPORT_MAX_TESTS)
        n = KCS_REPORT_MAX_TESTS;
    kcs_budget b;
    kcs_error e;
    rdoc_heading(d, 2, "correlation", "Correlation with vehicle tests");
    if (kcs_budget_compute(&b, v, 0.0, &e) != KCS_OK) {
        rdoc_callout(d, "fail", "no budget to correlate: %s", e.message);
        return;
    }
    rdoc_para(d, "Each steady-state test identified as `kcsteer identify` does (docs/identify.md) "
                 "with this design's wheelbase, cg_to_rear_axle and steering ratio where the "
                 "file gives none, beside the 0 g budget. K > 0 is understeer; D is the axle's "
                 "slip out of the turn per g.");
    for (size_t i = 0; i < n && !rdoc_stopped(d); i++)
        one_test(d, v, &b, tests[i], i);
}
