/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the study engine's evaluation (include/kcsteer/study.h). The targets are
 * grouped by their budget arguments (reference ay, speed); each group is evaluated with
 * one budget (kcs_metric__eval_state()). The parts of the budget state that no free
 * parameter feeds are solved once, on the base, and reused: a sample then costs the
 * budget rows and the 2-DOF model only. Which design fields feed the roll solve
 * (src/roll.c) and the steering statics (kcs_steering_solve) is listed below by offset:
 * a field not listed feeds both, so a new field is never wrongly held fixed.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/budget.h>
#include <kcsteer/steering.h>
#include <kcsteer/study.h>

#include "../base/base.h"
#include "metrics_priv.h"

typedef struct group {
    kcs_metric_args args;        ///< of the group's first target
    size_t n;
    size_t idx[KCS_SPEC_MAX_TARGETS];            ///< target indices, ascending
    const kcs_metric *ms[KCS_SPEC_MAX_TARGETS];
    kcs_budget_state st;         ///< its solved parts are valid for every sample
} group;

struct kcs_spec_evaluator {
    const kcs_spec *spec;
    kcs_vehicle w;               ///< the base with the free parameters applied
    size_t n_groups;
    group g[KCS_SPEC_MAX_TARGETS];
};

#define AXLE(member) offsetof(kcs_vehicle, front.member), offsetof(kcs_vehicle, rear.member)

/* Fields neither the roll solve nor the steering statics read: tyres, K&C, inertia. */
static const size_t budget_only[] = {
    offsetof(kcs_vehicle, yaw_inertia_kgm2),
    AXLE(axle_cornering_stiffness_n_per_rad), AXLE(tyre_cornering_stiffness_n_per_rad),
    AXLE(cornering_c1_per_rad), AXLE(cornering_c2_per_rad_n),
    AXLE(camber_stiffness_n_per_rad), AXLE(camber_coefficient_per_rad),
    AXLE(roll_steer), AXLE(roll_camber),
    AXLE(lateral_force_steer_rad_per_n), AXLE(lateral_force_camber_rad_per_n),
    AXLE(aligning_torque_steer_rad_per_nm), AXLE(aligning_torque_camber_rad_per_nm),
    AXLE(parking_torque_nm),
};

/* Fields only the roll solve reads (besides the mass and the axle positions, which feed
 * the steering's front force too). */
static const size_t roll_only[] = {
    offsetof(kcs_vehicle, cg_height_m),
    AXLE(track_m), AXLE(roll_centre_height_m), AXLE(roll_stiffness_nm_per_rad),
    AXLE(spring_rate_n_per_m), AXLE(spring_motion_ratio),
};

static int listed(size_t off, const size_t *list, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (list[i] == off)
            return 1;
    return 0;
}

static int within(size_t off, size_t start, size_t size)
{
    return off >= start && off < start + size;
}

/* The kcs_budget_part flags a field at offset @p off feeds. */
static unsigned parts_fed(size_t off)
{
    if (listed(off, budget_only, sizeof budget_only / sizeof budget_only[0]))
        return 0;
    if (listed(off, roll_only, sizeof roll_only / sizeof roll_only[0]) ||
        within(off, offsetof(kcs_vehicle, front.anti_roll_bar), sizeof(kcs_anti_roll_bar)) ||
        within(off, offsetof(kcs_vehicle, rear.anti_roll_bar), sizeof(kcs_anti_roll_bar)) ||
        within(off, offsetof(kcs_vehicle, roll), sizeof(kcs_roll)))
        return KCS_BUDGET_ROLL;
    if (within(off, offsetof(kcs_vehicle, steering), sizeof(kcs_steering)))
        return KCS_BUDGET_STEERING;
    return KCS_BUDGET_ROLL | KCS_BUDGET_STEERING;
}

static double ref_speed(double speed)
{
    return speed == 0.0 ? KCS_REFERENCE_SPEED_MPS : speed;
}

static void make_groups(kcs_spec_evaluator *ev, unsigned fed)
{
    const kcs_spec *s = ev->spec;
    for (size_t j = 0; j < s->n_targets; j++) {
        const kcs_metric_args *a = &s->targets[j].args;
        size_t k = 0;
        while (k < ev->n_groups && !(ev->g[k].args.ay_mps2 == a->ay_mps2 &&
                                     ev->g[k].args.ax_mps2 == a->ax_mps2 &&
                                     ev->g[k].args.frequency_hz == a->frequency_hz &&
                                     ref_speed(ev->g[k].args.speed_mps) == ref_speed(a->speed_mps)))
            k++;
        group *g = &ev->g[k];
        if (k == ev->n_groups) {
            ev->n_groups++;
            g->args = *a;
            g->n = 0;
            kcs_budget_state_init(&g->st, a->ay_mps2, ref_speed(a->speed_mps));
            /* Hoist what no free parameter feeds; a part that fails on the base is left to
             * each sample, whose budget then reports the error as it always does. */
            const unsigned hoist = ~fed & (KCS_BUDGET_ROLL | KCS_BUDGET_STEERING);
            if (a->ay_mps2 >= 0.0 && hoist)
                for (unsigned part = KCS_BUDGET_ROLL; part <= KCS_BUDGET_STEERING; part <<= 1)
                    if (hoist & part)
                        (void)kcs_budget_state_solve(&g->st, &ev->w, part, NULL);
        }
        g->idx[g->n] = j;
        g->ms[g->n++] = s->targets[j].metric;
    }
}

int kcs_spec_evaluator_new(kcs_spec_evaluator **out, const kcs_spec *spec,
                           const kcs_vehicle *base, kcs_error *err)
{
    *out = NULL;
    kcs_spec_evaluator *ev = calloc(1, sizeof *ev);
    if (!ev)
        return kcs_error_set(err, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
    ev->spec = spec;
    ev->w = base ? *base : *kcs_design_vehicle(spec->base);
    unsigned fed = 0;
    for (size_t i = 0; i < spec->n_free; i++)
        fed |= parts_fed(spec->free[i].field.offset);
    make_groups(ev, fed);
    *out = ev;
    return KCS_OK;
}

void kcs_spec_evaluator_free(kcs_spec_evaluator *ev)
{
    free(ev);
}

const kcs_vehicle *kcs_spec_evaluator_vehicle(const kcs_spec_evaluator *ev)
{
    return &ev->w;
}

static size_t eval_groups(double *values, int *status, kcs_spec_evaluator *ev, const double *x,
                          kcs_error *err)
{
    const kcs_spec *s = ev->spec;
    for (size_t i = 0; x && i < s->n_free; i++)
        kcs_vehicle_field_set(&ev->w, &s->free[i].field, x[i]);
    size_t failed = 0, first = SIZE_MAX;
    for (size_t k = 0; k < ev->n_groups; k++) {
        const group *g = &ev->g[k];
        double val[KCS_SPEC_MAX_TARGETS];
        int st[KCS_SPEC_MAX_TARGETS];
        kcs_error e;
        size_t nf = kcs_metric__eval_state(val, st, g->ms, g->n, &ev->w, &g->args, &g->st,
                                           err ? &e : NULL);
        failed += nf;
        for (size_t i = 0; i < g->n; i++) {
            values[g->idx[i]] = val[i];
            if (status)
                status[g->idx[i]] = st[i];
            /* The group's error is its first failure's; keep the spec's first. */
            if (st[i] != KCS_OK && g->idx[i] < first && err) {
                first = g->idx[i];
                *err = e;
            }
        }
    }
    return failed;
}

/* A speed target constrains q = K/L, smooth across neutral steer (kcs_spec_target_eval());
 * its value is the speed, HUGE_VAL where it lies beyond every speed. A valve curve's relief
 * constraint is read from its curve the same way. */
static size_t eval_speed_targets(double *q, double *values, int *status, kcs_spec_evaluator *ev,
                                 size_t failed, kcs_error *err)
{
    const kcs_spec *s = ev->spec;
    int have_err = failed > 0;
    for (size_t j = 0; j < s->n_targets; j++) {
        const kcs_spec_target *t = &s->targets[j];
        if (q)
            q[j] = values[j];
        if (t->form == KCS_TARGET_FORM_METRIC)
            continue;
        int was = status ? status[j] : KCS_OK;
        kcs_error e;
        double qj = NAN, vj = NAN;
        int rc = kcs_spec_target_eval(&qj, &vj, t, &ev->w, &e);
        values[j] = vj;
        if (q)
            q[j] = qj;
        if (status)
            status[j] = rc;
        if (rc != KCS_OK && was == KCS_OK) {
            failed++;
            if (err && !have_err)
                *err = e, have_err = 1;
        } else if (rc == KCS_OK && was != KCS_OK) {
            failed--;
        }
    }
    return failed;
}

size_t kcs_spec_eval(double *values, int *status, kcs_spec_evaluator *ev, const double *x,
                     kcs_error *err)
{
    return kcs_spec_eval_targets(NULL, values, status, ev, x, err);
}

size_t kcs_spec_eval_targets(double *q, double *values, int *status, kcs_spec_evaluator *ev,
                             const double *x, kcs_error *err)
{
    int st[KCS_SPEC_MAX_TARGETS];
    size_t failed = eval_groups(values, st, ev, x, err);
    failed = eval_speed_targets(q, values, st, ev, failed, err);
    if (status)
        for (size_t j = 0; j < ev->spec->n_targets; j++)
            status[j] = st[j];
    return failed;
}
