/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the report sections on the contribution of each parameter (tornado charts
 * and elasticities, from <kcsteer/sensitivity.h>) and on designs side by side (from
 * <kcsteer/compare.h>).
 */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/budget.h>
#include <kcsteer/compare.h>
#include <kcsteer/metrics.h>
#include <kcsteer/report.h>
#include <kcsteer/sensitivity.h>

#include "report_priv.h"

/* Names a person reads, for every registered metric (docs/metrics.md): the one table the
 * report's tables, charts and front page take them from; the unit is the registry's. */
static const struct { const char *key, *label; } metric_labels[] = {
    {"K_deg_per_g", "understeer gradient K"},
    {"Df_deg_per_g", "front cornering compliance Df"},
    {"Dr_deg_per_g", "rear cornering compliance Dr"},
    {"characteristic_speed_mps", "characteristic speed"},
    {"critical_speed_mps", "critical speed"},
    {"stability_margin_Nm_per_rad", "stability margin b Cr - a Cf"},
    {"static_margin", "static margin"},
    {"neutral_steer_point_m", "neutral steer point behind the front axle"},
    {"roll_gradient_deg_per_g", "roll gradient"},
    {"yaw_damping_ratio", "yaw damping ratio"},
    {"yaw_natural_frequency_hz", "yaw natural frequency"},
    {"yaw_damped_frequency_hz", "yaw damped frequency"},
    {"yaw_rate_gain_per_s", "yaw-rate gain (road wheel)"},
    {"lateral_acceleration_gain_mps2_per_rad", "lateral-acceleration gain (road wheel)"},
    {"curvature_gain_per_m_rad", "curvature gain (road wheel)"},
    {"sideslip_gain", "sideslip gain (road wheel)"},
    {"yaw_rate_gain_deg_per_s_per_deg_swa", "yaw-rate gain (steering wheel)"},
    {"steering_sensitivity_g_per_100deg_swa", "steering sensitivity (linear)"},
    {"steering_sensitivity_0g_g_per_100deg", "steering sensitivity at 0 g"},
    {"steering_sensitivity_0_1g_g_per_100deg", "steering sensitivity at 0.1 g"},
    {"minimum_steering_sensitivity_g_per_100deg", "minimum steering sensitivity"},
    {"torque_gradient_0g_Nm_per_g", "torque gradient at 0 g"},
    {"torque_gradient_0_1g_Nm_per_g", "torque gradient at 0.1 g"},
    {"torque_at_0_1g_Nm", "steering-wheel torque at 0.1 g"},
    {"steering_stiffness_Nm_per_deg", "steering stiffness"},
    {"yaw_rate_gain_deg_per_s_per_deg", "on-centre yaw-rate gain"},
    {"torque_at_0g_Nm", "torque at 0 g"},
    {"lateral_acceleration_deadband_g", "lateral-acceleration deadband"},
    {"torque_deadband_deg", "torque deadband"},
    {"steering_hysteresis_deg", "steering hysteresis"},
    {"load_transfer_distribution_front_pct", "front share of the lateral load transfer"},
    {"spring_rate_distribution_front_pct", "front share of the spring rates"},
    {"wheel_rate_distribution_front_pct", "front share of the wheel rates"},
    {"yaw_rate_response_time_s", "yaw-rate response time (90 %)"},
    {"lateral_acceleration_response_time_s", "lateral-acceleration response time (90 %)"},
    {"yaw_rate_overshoot_pct", "yaw-rate overshoot"},
    {"limit_ay_g", "limit lateral acceleration"},
    {"limit_axle", "axle that saturates first (0 front, 1 rear)"},
    {"torque_gradient_at_ay_Nm_per_g", "torque gradient at the reference ay"},
    {"parking_effort_Nm", "parking effort (full lock, standstill)"},
    {"valve_curve_end_pressure_MPa", "valve-curve end pressure"},
    {"swa_gradient_deg_per_g", "steering-wheel angle gradient"},
    {"steering_wheel_torque_Nm", "steering-wheel torque at the reference ay"},
    {"yaw_rate_phase_lag_deg", "yaw-rate phase lag"},
    {"lateral_acceleration_phase_lag_deg", "lateral-acceleration phase lag"},
};

const char *kcs_report__metric_label(const char *name)
{
    for (size_t i = 0; i < sizeof metric_labels / sizeof *metric_labels; i++)
        if (strcmp(metric_labels[i].key, name) == 0)
            return metric_labels[i].label;
    return name;
}

const char *kcs_report__metric_name(char *buf, size_t size, const char *key)
{
    const char *label = kcs_report__metric_label(key);
    if (label != key)
        return label;
    /* the budget rows as metrics: "budget_front_roll_steer_deg_per_g" */
    static const char *const suffix[] = {"_deg_per_g", "_share_pct"};
    size_t n = strlen(key);
    for (int k = 0; k < 2; k++) {
        size_t m = strlen(suffix[k]);
        if (strncmp(key, "budget_", 7) == 0 && n > 7 + m && strcmp(key + n - m, suffix[k]) == 0) {
            char raw[96], row[96];
            snprintf(raw, sizeof raw, "%.*s", (int)(n - 7 - m), key + 7);
            kcs_report__key_label(row, sizeof row, raw);
            snprintf(buf, size, k ? "share of K of the %s row" : "%s budget row", row);
            return buf;
        }
    }
    return kcs_report__key_label(buf, size, key);
}

const char *kcs_report__key_label(char *buf, size_t size, const char *key)
{
    snprintf(buf, size, "%s", key);
    for (char *c = buf; *c; c++)
        if (*c == '.' || *c == '_')
            *c = ' ';
    return buf;
}

const char *kcs_report__unit_label(const char *unit)
{
    if (!unit || !unit[0])
        return "1";
    return strcmp(unit, "g/100deg") == 0 ? "g/100 deg" : unit;
}

/* Bars of a tornado chart: the parameters with the largest swings of one metric. */
#define TORNADO_BARS 12

/* The metrics with a tornado chart, those of them that exist for the vehicle. */
static const char *const tornado_metrics[] = {
    "K_deg_per_g", "characteristic_speed_mps", "critical_speed_mps",
    "steering_sensitivity_0g_g_per_100deg", "torque_gradient_0g_Nm_per_g",
};

static void range_text(char *buf, size_t size, const kcs_sensitivity_param *p)
{
    const kcs_field_ref *f = &p->field;
    if (p->range == KCS_SENSITIVITY_RANGE_NONE) {
        snprintf(buf, size, "-");
        return;
    }
    snprintf(buf, size, "%.4g to %.4g%s%s", p->lo / f->default_scale, p->hi / f->default_scale,
             f->default_unit[0] ? " " : "", f->default_unit);
}

static size_t metric_index(const kcs_sensitivity_result *s, const char *name)
{
    for (size_t j = 0; j < s->n_metrics; j++)
        if (strcmp(s->metrics[j]->name, name) == 0)
            return j;
    return (size_t)-1;
}

static void tornado(rdoc *d, const kcs_sensitivity_result *s, size_t j, size_t *order)
{
    const kcs_metric *m = s->metrics[j];
    if (kcs_sensitivity_order(order, s, j) != KCS_OK)
        return;
    size_t n = 0;
    const char *cats[TORNADO_BARS];
    char labels[TORNADO_BARS][80];
    double lo[TORNADO_BARS], hi[TORNADO_BARS];
    for (size_t k = 0; k < s->n_params && n < TORNADO_BARS; k++) {
        const kcs_sensitivity_entry *e = kcs_sensitivity_at(s, order[k], j);
        if (!isfinite(e->swing) || e->swing == 0.0)
            continue;
        kcs_report__key_label(labels[n], sizeof labels[n], s->params[order[k]].field.path);
        cats[n] = labels[n];
        lo[n] = e->at_lo - e->base;
        hi[n] = e->at_hi - e->base;
        n++;
    }
    if (n == 0)
        return;
    char title[128], xlabel[160], id[96], caption[320];
    const char *label = kcs_report__metric_label(m->name), *unit = kcs_report__unit_label(m->unit);
    snprintf(title, sizeof title, "Contribution to the %s", label);
    snprintf(xlabel, sizeof xlabel, "change of the %s from %.4g %s (%s)", label, s->base[j], unit, unit);
    snprintf(id, sizeof id, "tornado-%s", m->name);
    for (char *c = id; *c; c++) /* file names: lower case, hyphens */
        *c = *c == '_' ? '-' : (char)tolower((unsigned char)*c);
    kcs_bar_chart c = {.title = title, .xlabel = xlabel, .n_cats = n, .cats = cats,
                       .n_groups = 2, .group_label = {"parameter at its lower end", "at its upper end"},
                       .end = {lo, hi}};
    snprintf(caption, sizeof caption, "Tornado chart of the %s (%s): the change when each "
                                      "parameter goes to either end of its range, the %zu "
                                      "largest swings first.", label, unit, n);
    rdoc_bars(d, id, &c, caption);
}

void kcs_report__sensitivity(rdoc *d, const kcs_vehicle *v, const kcs_spec *spec,
                                double swing_fraction)
{
    rdoc_heading(d, 2, "sensitivity", "Contribution of each parameter");
    kcs_sensitivity_options o = KCS_SENSITIVITY_OPTIONS_INIT;
    if (swing_fraction > 0.0)
        o.swing_fraction = swing_fraction;
    kcs_sensitivity_result s;
    kcs_error e = {0};
    if (kcs_sensitivity_compute(&s, v, spec, &o, &e) != KCS_OK) {
        rdoc_callout(d, "note", "The sensitivities could not be computed: %s", e.message);
        return;
    }
    if (spec)
        rdoc_para(d, "For each free parameter of the spec, about this design: the local "
                     "derivative by central differences, the elasticity (dM/dp) p/M (0.5: 1 %% "
                     "more of the parameter gives 0.5 %% more of the metric) and the swing "
                     "M(upper) - M(lower) over the spec's bounds (docs/sensitivity.md).");
    else
        rdoc_para(d, "For every numeric design parameter that moves a metric: the local "
                     "derivative by central differences, the elasticity (dM/dp) p/M (0.5: 1 %% "
                     "more of the parameter gives 0.5 %% more of the metric) and the swing of "
                     "the metric over the value +/- %.3g %% (docs/sensitivity.md).",
                  100.0 * o.swing_fraction);
    size_t *order = malloc((s.n_params ? s.n_params : 1) * sizeof *order);
    if (!order) {
        kcs_sensitivity_result_dispose(&s);
        return;
    }
    for (size_t t = 0; t < sizeof tornado_metrics / sizeof *tornado_metrics; t++) {
        size_t j = metric_index(&s, tornado_metrics[t]);
        if (j != (size_t)-1 && isfinite(s.base[j]))
            tornado(d, &s, j, order);
    }
    size_t jk = metric_index(&s, "K_deg_per_g"), jf = metric_index(&s, "Df_deg_per_g"),
           jr = metric_index(&s, "Dr_deg_per_g"), jv = metric_index(&s, "characteristic_speed_mps");
    if (jk != (size_t)-1 && kcs_sensitivity_order(order, &s, jk) == KCS_OK) {
        rdoc_para(d, "Every parameter, by the size of its swing of K:");
        const char *hdr[] = {"parameter", "range", "dK/dp (deg/g per unit)", "elasticity of K",
                             "swing of K (deg/g)", "elasticity of Df", "elasticity of Dr",
                             "elasticity of Uchar"};
        rdoc_table_begin(d, 8, hdr);
        for (size_t k = 0; k < s.n_params; k++) {
            const kcs_sensitivity_param *p = &s.params[order[k]];
            const kcs_sensitivity_entry *ek = kcs_sensitivity_at(&s, order[k], jk);
            char name[96], range[96], der[64], el[32], sw[32], ef[32], er[32], ev[32];
            snprintf(name, sizeof name, "`%s`", p->field.path);
            range_text(range, sizeof range, p);
            rfmt(der, sizeof der, ek->derivative_per_unit, 4);
            if (p->field.default_unit[0] && isfinite(ek->derivative_per_unit))
                snprintf(der + strlen(der), sizeof der - strlen(der), " per %s", p->field.default_unit);
            rfmt(el, sizeof el, ek->elasticity, 3);
            rfmt(sw, sizeof sw, ek->swing, 4);
            rfmt(ef, sizeof ef, jf != (size_t)-1 ? kcs_sensitivity_at(&s, order[k], jf)->elasticity : (double)NAN, 3);
            rfmt(er, sizeof er, jr != (size_t)-1 ? kcs_sensitivity_at(&s, order[k], jr)->elasticity : (double)NAN, 3);
            rfmt(ev, sizeof ev, jv != (size_t)-1 ? kcs_sensitivity_at(&s, order[k], jv)->elasticity : (double)NAN, 3);
            rdoc_table_row(d, (const char *[]){name, range, der, el, sw, ef, er, ev});
        }
        rdoc_table_end(d);
    }
    if (s.n_inert > 0) {
        char list[2048] = "";
        size_t len = 0;
        for (size_t i = 0; i < s.n_inert && len + 64 < sizeof list; i++)
            len += (size_t)snprintf(list + len, sizeof list - len, "%s`%s`", i ? ", " : "", s.inert[i]);
        rdoc_para(d, "%zu parameters move none of these metrics in this design (a model they "
                     "belong to is not in use, or a table overrides them): %s.", s.n_inert, list);
    }
    if (s.n_failed > 0)
        rdoc_para(d, "%zu perturbed evaluations failed (outside the model's domain) and are "
                     "shown as n/a.", s.n_failed);
    free(order);
    kcs_sensitivity_result_dispose(&s);
}

void kcs_report__compare(rdoc *d, const char *id, const char *title, size_t n,
                         const kcs_vehicle *const *v, const char *const *names)
{
    rdoc_heading(d, 2, id, "%s", title);
    kcs_compare_result c;
    kcs_error e = {0};
    if (n > KCS_REPORT_MAX_COMPARE + 1)
        n = KCS_REPORT_MAX_COMPARE + 1;
    if (kcs_compare_compute(&c, v, n, NULL, &e) != KCS_OK) {
        rdoc_callout(d, "note", "The comparison could not be computed: %s", e.message);
        return;
    }
    rdoc_para(d, "Every budget row and every registered metric (docs/metrics.md) side by side "
                 "at 0 g and 100 km/h, and each design's difference from `%s` (as `kcsteer "
                 "compare` gives them).", names[0]);
    const char *hdr[KCS_REPORT_MAX_COLS];
    char head[KCS_REPORT_MAX_COLS][96];
    int cols = 0;
    hdr[cols++] = "row or metric";
    hdr[cols++] = "unit";
    for (size_t k = 0; k < n; k++) {
        snprintf(head[cols], sizeof head[cols], "%s", names[k]);
        hdr[cols] = head[cols], cols++;
        if (k > 0) {
            snprintf(head[cols], sizeof head[cols], "%s - %s", names[k], names[0]);
            hdr[cols] = head[cols], cols++;
        }
    }
    rdoc_table_begin(d, cols, hdr);
    for (size_t i = 0; i < c.n_rows; i++) {
        const kcs_compare_row *r = &c.rows[i];
        char cell[KCS_REPORT_MAX_COLS][64];
        const char *row[KCS_REPORT_MAX_COLS];
        int k = 0;
        const char *label = kcs_report__metric_label(r->name);
        if (label == r->name) /* a budget row, "front.roll_steer" */
            label = kcs_report__key_label(cell[k], sizeof cell[k], r->name);
        else
            snprintf(cell[k], sizeof cell[k], "%s", label);
        row[k] = cell[k], k++;
        row[k++] = kcs_report__unit_label(r->unit);
        for (size_t j = 0; j < n; j++) {
            rfmt(cell[k], sizeof cell[k], r->values[j], 5), row[k] = cell[k], k++;
            if (j > 0)
                rdiff(cell[k], sizeof cell[k], r->values[0], r->values[j]), row[k] = cell[k], k++;
        }
        rdoc_table_row(d, row);
    }
    rdoc_table_end(d);
    /* The budget rows' shares of K and K itself, one bar per design (the first three).
     * compare.h fixes the row order: the front rows, the rear rows, Df, Dr, K. */
    size_t groups = n < KCS_PLOT_MAX_BAR_GROUPS ? n : KCS_PLOT_MAX_BAR_GROUPS;
    double share[KCS_PLOT_MAX_BAR_GROUPS][KCS_ROW_COUNT + 1];
    const char *cats[KCS_ROW_COUNT + 1];
    char cat_text[KCS_ROW_COUNT][48];
    const kcs_compare_row *front = c.rows, *rear = c.rows + KCS_ROW_COUNT;
    const kcs_compare_row *k_row = c.rows + 2 * KCS_ROW_COUNT + 2;
    for (int row = 0; row <= KCS_ROW_COUNT; row++) {
        cats[row] = row < KCS_ROW_COUNT ? kcs_report__key_label(cat_text[row], sizeof cat_text[row],
                                                                kcs_budget_row_name((kcs_budget_row)row))
                                        : "K";
        for (size_t g = 0; g < groups; g++)
            share[g][row] = row < KCS_ROW_COUNT ? front[row].values[g] - rear[row].values[g]
                                                : k_row->values[g];
    }
    kcs_bar_chart chart = {.title = "Share of K by budget row, side by side",
                           .xlabel = "share of K, front row - rear row (deg/g)",
                           .n_cats = KCS_ROW_COUNT + 1, .cats = cats, .n_groups = groups};
    for (size_t g = 0; g < groups; g++)
        chart.group_label[g] = names[g], chart.end[g] = share[g];
    char fig[96];
    snprintf(fig, sizeof fig, "%s-shares", id);
    rdoc_bars(d, fig, &chart, "Each budget row's share of K (front minus rear) and K, per design.");
    kcs_compare_result_dispose(&c);
}
