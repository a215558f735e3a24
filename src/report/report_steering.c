/* SPDX-License-Identifier: MIT */
/* kcsteer: the report's steering-system section: torque, rack force and steering-system
 * understeer against ay (every design of an overlay), the valve curves and the parking
 * effort (docs/report.md, docs/steering.md). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

#include <kcsteer/steering.h>
#include <kcsteer/steering_curves.h>

#include "report_section_priv.h"

enum { M = KCS_STEERING_CURVE_MAX };

/* The vs-ay and parking curves of one design in report units (NULL c: no steering). */
enum { ST_AY, ST_TQ, ST_TW, ST_TR, ST_US, ST_UST, ST_RACK, ST_ASSIST, ST_MANUAL, ST_PSWA,
       ST_PTQ, ST_N };
/* The opaque curves and what this file reads of them, through the accessors. */
typedef struct curves_view {
    kcs_steering_curves *h;
    const kcs_steering_ay *ay;
    const kcs_valve_sample *valve;
    const kcs_parking_point *parking;
    size_t ay_n, valve_n, parking_n;
    double speed_mps, torque_gradient_0g_nm_per_mps2, torque_gradient_01g_nm_per_mps2;
    double parking_peak_torque_nm;
} curves_view;

static void view_free(curves_view *c)
{
    if (c)
        kcs_steering_curves_free(c->h);
    free(c);
}

typedef struct steer_curves {
    curves_view *c;
    double *y[ST_N];
    int frictionless; /* no column or rack friction: the friction branches are one line */
} steer_curves;

int kcs_report__frictionless(const kcs_vehicle *v)
{
    return !(v->steering.column_friction_nm > 0.0) && !(v->steering.rack_friction_n > 0.0);
}

static int steer_curves_compute(steer_curves *out, const kcs_vehicle *v, kcs_error *e)
{
    *out = (steer_curves){.frictionless = kcs_report__frictionless(v)};
    if (!(kcs_steering_ratio(&v->steering) > 0.0))
        return KCS_OK;
    curves_view *c = calloc(1, sizeof *c);
    double *buf = malloc(ST_N * M * sizeof *buf);
    if (c)
        c->h = kcs_steering_curves_new();
    if (!c || !c->h || !buf) {
        view_free(c), free(buf);
        return kcs_error_set(e, KCS_ENOMEM, NOLOC, "out of memory");
    }
    int rc = kcs_steering_curves_compute(c->h, v, NULL, e);
    if (rc != KCS_OK) {
        view_free(c), free(buf);
        return rc;
    }
    const kcs_steering_curve_summary *sum = kcs_steering_curves_summary(c->h);
    c->ay = kcs_steering_curves_ay(c->h, &c->ay_n);
    c->valve = kcs_steering_curves_valve(c->h, &c->valve_n);
    c->parking = kcs_steering_curves_parking(c->h, &c->parking_n);
    c->speed_mps = sum->speed_mps;
    c->torque_gradient_0g_nm_per_mps2 = sum->torque_gradient_0g_nm_per_mps2;
    c->torque_gradient_01g_nm_per_mps2 = sum->torque_gradient_01g_nm_per_mps2;
    c->parking_peak_torque_nm = sum->parking_peak_torque_nm;
    for (int k = 0; k < ST_N; k++)
        out->y[k] = buf + (size_t)k * M;
    for (size_t i = 0; i < c->ay_n; i++) {
        const kcs_steering_ay *a = &c->ay[i];
        out->y[ST_AY][i] = a->ay_mps2 / G;
        out->y[ST_TQ][i] = a->point.steering_wheel_torque_nm;
        out->y[ST_TW][i] = a->steering_wheel_torque_winding_nm;
        out->y[ST_TR][i] = a->steering_wheel_torque_returning_nm;
        out->y[ST_US][i] = a->understeer_rad_per_mps2 * DEG_PER_G;
        out->y[ST_UST][i] = a->understeer_total_rad_per_mps2 * DEG_PER_G;
        out->y[ST_RACK][i] = (a->point.assist_force_n + a->point.manual_force_n) / 1e3;
        out->y[ST_ASSIST][i] = a->point.assist_force_n / 1e3;
        out->y[ST_MANUAL][i] = a->point.manual_force_n / 1e3;
    }
    for (size_t i = 0; i < c->parking_n; i++) {
        out->y[ST_PSWA][i] = c->parking[i].steering_wheel_angle_rad * DEG;
        out->y[ST_PTQ][i] = c->parking[i].steering_wheel_torque_nm;
    }
    out->c = c;
    return KCS_OK;
}

/* One series per design with steering (and points) of curve @p y against @p x. */
static void per_design(kcs_plot *p, const rep *r, const steer_curves *sc, size_t nd, int x, int y,
                       int parking)
{
    for (size_t j = 0; j < nd && p->n_series < KCS_PLOT_MAX_SERIES; j++) {
        size_t n = !sc[j].c ? 0 : parking ? sc[j].c->parking_n : sc[j].c->ay_n;
        if (n)
            p->series[p->n_series++] = (kcs_plot_series){r->name[j], sc[j].y[x], sc[j].y[y], n,
                                                         KCS_PLOT_LINE | KCS_PLOT_COLOUR(j)};
    }
}

/* Torque, steering-system understeer and rack force against ay. */
static void ay_charts(rep *r, const steer_curves *sc, size_t nd)
{
    rdoc *d = &r->doc;
    const steer_curves *s0 = &sc[0];
    size_t n = s0->c->ay_n;
    double *ay = s0->y[ST_AY];
    kcs_plot t = {.title = "Steering-wheel torque vs lateral acceleration",
                  .xlabel = "lateral acceleration (g)", .ylabel = "steering-wheel torque (N*m)",
                  .zero_y = 1};
    kcs_plot u = {.title = "Steering-system understeer vs lateral acceleration",
                  .xlabel = "lateral acceleration (g)", .ylabel = "steering-system understeer (deg/g)",
                  .zero_y = 1};
    kcs_plot f = {.title = "Rack force vs lateral acceleration", .xlabel = "lateral acceleration (g)",
                  .ylabel = "rack force (kN)", .zero_y = 1};
    kcs_plot b = {.title = "Rack force vs steering-wheel torque (boost curve)",
                  .xlabel = "steering-wheel torque (N*m)", .ylabel = "rack force (kN)", .zero_y = 1};
    if (r->n_over) {
        per_design(&t, r, sc, nd, ST_AY, ST_TQ, 0);
        per_design(&u, r, sc, nd, ST_AY, ST_US, 0);
        per_design(&f, r, sc, nd, ST_AY, ST_RACK, 0);
        per_design(&b, r, sc, nd, ST_TQ, ST_RACK, 0);
    } else {
        t.n_series = s0->frictionless ? 1 : 3; /* without friction the three are one line */
        t.series[0] = (kcs_plot_series){"quasi-static, no friction", ay, s0->y[ST_TQ], n, KCS_PLOT_LINE};
        t.series[1] = (kcs_plot_series){"winding on (with friction)", ay, s0->y[ST_TW], n, KCS_PLOT_DASHED};
        t.series[2] = (kcs_plot_series){"returning (with friction)", ay, s0->y[ST_TR], n, KCS_PLOT_DASHED};
        u.n_series = 2;
        u.series[0] = (kcs_plot_series){"budget row (compliance x m_f)", ay, s0->y[ST_US], n, KCS_PLOT_LINE};
        u.series[1] = (kcs_plot_series){"whole steer gradient (compliance x F_f)", ay, s0->y[ST_UST], n,
                                        KCS_PLOT_DASHED};
        static const char *const part[3] = {"rack force", "assist force",
                                            "manual force"};
        for (int k = 0; k < 3; k++) {
            kcs_plot_style st = k ? KCS_PLOT_DASHED : KCS_PLOT_LINE;
            f.series[f.n_series++] = (kcs_plot_series){part[k], ay, s0->y[ST_RACK + k], n, st};
            b.series[b.n_series++] = (kcs_plot_series){part[k], s0->y[ST_TQ], s0->y[ST_RACK + k], n, st};
        }
    }
    rdoc_figure(d, "torque-vs-ay", &t, r->n_over ? "Steering-wheel torque of each design, "
                                                   "quasi-static without friction."
                                                 : s0->frictionless
                                                 ? "Steering-wheel torque, quasi-static. The design "
                                                   "has no steering friction, so the winding and "
                                                   "returning branches are this same line."
                                                 : "Steering-wheel torque; friction splits it "
                                                   "into a winding and a returning branch.");
    rdoc_figure(d, "steering-understeer", &u, r->n_over ? "Tangent steering-system understeer "
                                                          "(the budget row) of each design."
                                                        : "Tangent steering-system understeer: it "
                                                          "falls as the assist stiffens the system "
                                                          "(docs/steering.md).");
    rdoc_figure(d, "rack-force-vs-ay", &f, "The force the rack holds in the steady turn, "
                                           "frictionless: the assist force (piston area times "
                                           "assist pressure) plus the manual force (torsion-bar "
                                           "torque over the pinion radius).");
    rdoc_figure(d, "rack-force-vs-torque", &b, "Power-steering boost curve: rack force against "
                                               "the steering-wheel torque that holds it (steady "
                                               "turn, no friction); its slope grows as the valve "
                                               "opens.");
}

/* The valve curves of design @p v (curves @p c), with the cornering operating points. */
static void valve_charts(rdoc *d, const kcs_vehicle *v, const curves_view *c, double *buf)
{
    double *vt = buf, *va = buf + M, *vp = buf + 2 * M;
    double *ot = buf + 3 * M, *oa = buf + 4 * M, *op = buf + 5 * M;
    for (size_t i = 0; i < c->valve_n; i++) {
        vt[i] = c->valve[i].torsion_bar_torque_nm;
        va[i] = c->valve[i].valve_angle_rad * DEG;
        vp[i] = c->valve[i].assist_pressure_pa / 1e5;
    }
    /* Operating points at 0.1 g steps up to 0.6 g. */
    size_t no = 0;
    for (size_t i = 0; i < c->ay_n && no < 6; i++) {
        double level = 0.1 * (double)(no + 1);
        if (fabs(c->ay[i].ay_mps2 / G - level) < 1e-9) {
            ot[no] = c->ay[i].point.torsion_bar_torque_nm;
            oa[no] = c->ay[i].point.valve_angle_rad * DEG;
            op[no] = c->ay[i].point.assist_pressure_pa / 1e5;
            no++;
        }
    }
    char at_speed[64];
    snprintf(at_speed, sizeof at_speed, "valve curve at %.4g km/h", c->speed_mps * KMH);
    kcs_plot vp1 = {.title = "Valve curve: assist pressure vs torsion-bar torque",
                    .xlabel = "torsion-bar torque (N*m)", .ylabel = "assist pressure (bar)",
                    .zero_y = 1, .n_series = 2,
                    .series = {{at_speed, vt, vp, c->valve_n, KCS_PLOT_LINE},
                               {"operating points 0.1 g ... 0.6 g", ot, op, no, KCS_PLOT_POINTS}}};
    /* A speed-indexed family: each of its curves too (up to six), dashed. */
    enum { FAM = 6 };
    double *fam = malloc(FAM * c->valve_n * sizeof *fam);
    char fam_label[FAM][64];
    const kcs_steering *st = &v->steering;
    for (size_t k = 0; fam && k < st->valve_family_n && k < FAM; k++) {
        double uk = st->valve_family_speed_mps[k];
        for (size_t i = 0; i < c->valve_n; i++)
            fam[k * c->valve_n + i] = kcs_steering_assist_pressure(st, vt[i], uk, NULL) / 1e5;
        snprintf(fam_label[k], sizeof fam_label[k], "family curve at %.4g km/h", uk * KMH);
        vp1.series[vp1.n_series++] =
            (kcs_plot_series){fam_label[k], vt, fam + k * c->valve_n, c->valve_n, KCS_PLOT_DASHED};
    }
    rdoc_figure(d, "valve-torque", &vp1, "Assist pressure against torsion-bar torque, with the "
                                         "cornering operating points marked.");
    free(fam);
    kcs_plot vp2 = {.title = "Valve curve: assist pressure vs valve angle",
                    .xlabel = "valve angle (deg)", .ylabel = "assist pressure (bar)",
                    .zero_y = 1, .n_series = 2,
                    .series = {{at_speed, va, vp, c->valve_n, KCS_PLOT_LINE},
                               {"operating points 0.1 g ... 0.6 g", oa, op, no, KCS_PLOT_POINTS}}};
    rdoc_figure(d, "valve-angle", &vp2, "Assist pressure against valve (torsion-bar) angle, "
                                        "with the same operating points.");
}

static void parking_chart(rep *r, const steer_curves *sc, size_t nd)
{
    kcs_plot p = {.title = "Parking effort vs steering-wheel angle",
                  .xlabel = "steering-wheel angle (deg)", .ylabel = "steering-wheel torque (N*m)",
                  .zero_y = 1};
    if (r->n_over)
        per_design(&p, r, sc, nd, ST_PSWA, ST_PTQ, 1);
    else
        p.n_series = 1, p.series[0] = (kcs_plot_series){NULL, sc[0].y[ST_PSWA], sc[0].y[ST_PTQ],
                                                         sc[0].c->parking_n, KCS_PLOT_LINE};
    if (!p.n_series)
        return;
    char cap[256];
    snprintf(cap, sizeof cap, "Steering at standstill from centre to lock, winding on: scrub torque "
                              "of the front tyres, kingpin lift, assist at 0 km/h and friction "
                              "(docs/steering.md). Peak %.4g N*m%s%s.",
             sc[0].c->parking_peak_torque_nm, r->n_over ? " for " : "", r->n_over ? r->name[0] : "");
    rdoc_figure(&r->doc, "parking-effort", &p, cap);
}

void kcs_report__steering(rep *r, const kcs_vehicle *v)
{
    rdoc *d = &r->doc;
    if (steering_section(r, v, "steering", "Steering system",
                         "The design gives no steering ratio (`steering.ratio`, or a rack "
                         "c-factor and steering arm): no steering-system curves."))
        return;
    steer_curves sc[KCS_REPORT_MAX_COMPARE + 1];
    size_t nd = 1 + r->n_over;
    kcs_error e = {0};
    int rc = steer_curves_compute(&sc[0], v, &e);
    double *buf = rc == KCS_OK ? malloc(6 * M * sizeof *buf) : NULL;
    if (rc == KCS_ENOMEM || (rc == KCS_OK && !buf)) {
        view_free(sc[0].c), free(sc[0].y[0]);
        r->doc.status = kcs_error_set(r->err, KCS_ENOMEM, NOLOC, "out of memory");
        return;
    }
    if (rc != KCS_OK) {
        note_error(r, "The steering curves", &e);
        return;
    }
    const curves_view *c = sc[0].c;
    rdoc_para(d, "At %.4g km/h. Steering-wheel torque gradient %.4g N*m/g at 0 g and %.4g N*m/g "
                 "at 0.1 g (frictionless).",
              c->speed_mps * KMH, c->torque_gradient_0g_nm_per_mps2 * G,
              c->torque_gradient_01g_nm_per_mps2 * G);
    for (size_t j = 1; j < nd; j++) {
        kcs_error ej = {0};
        if (steer_curves_compute(&sc[j], r->over[j - 1], &ej) != KCS_OK)
            rdoc_callout(d, "note", "The steering curves of %s could not be computed: %s",
                         r->name[j], ej.message);
    }
    ay_charts(r, sc, nd);
    if (c->valve_n > 0)
        valve_charts(d, v, c, buf);
    else
        rdoc_para(d, "Manual steering: no valve curve.");
    if (c->parking_n > 0)
        parking_chart(r, sc, nd);
    else
        rdoc_para(d, "No parking effort: the design gives no front `parking_torque`.");
    for (size_t j = 0; j < nd; j++)
        view_free(sc[j].c), free(sc[j].y[0]);
    free(buf);
}
