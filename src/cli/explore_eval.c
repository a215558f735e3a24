/* SPDX-License-Identifier: MIT */
/*
 * kcsteer explore: evaluating the samples — through the batch path (include/kcsteer/batch.h)
 * when every target's metric and every free field allow it, else sample by sample with
 * kcs_spec_eval(). Both give the same values, so the same bytes (docs/explore.md).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "explore_priv.h"

/* The budget's reference speed, as the scalar path (spec_eval.c) takes a speed of 0. */
static double ref_speed(double speed)
{
    return speed == 0.0 ? KCS_REFERENCE_SPEED_MPS : speed;
}

/* The plan of @p c's targets at @p speed: their metrics (each once) and, for a speed
 * target, K too. -1 when the batch path refuses it. */
static int make_plan(ctx *c, const kcs_metric *K, double speed, kcs_error *e)
{
    const kcs_spec *s = c->spec;
    explore_plan *pl = &c->bplan[c->n_bplan];
    const kcs_metric *ms[2 * KCS_SPEC_MAX_TARGETS];
    size_t n = 0;
    for (size_t t = 0; t < c->m; t++) {
        const kcs_spec_target *tg = &s->targets[t];
        if (ref_speed(tg->args.speed_mps) != speed)
            continue;
        const kcs_metric *want[2] = {tg->metric, tg->form == KCS_TARGET_FORM_INVERSE_SPEED2 ? K : NULL};
        int col[2] = {-1, -1};
        for (int w = 0; w < 2 && want[w]; w++) {
            size_t i = 0;
            while (i < n && ms[i] != want[w])
                i++;
            if (i == n)
                ms[n++] = want[w];
            col[w] = (int)i;
        }
        c->bslot[t] = (int)c->n_bplan;
        c->bcol[t] = col[0];
        c->bkcol[t] = col[1];
    }
    const char *fields[KCS_SPEC_MAX_FREE];
    for (size_t i = 0; i < c->n; i++)
        fields[i] = s->free[i].path;
    kcs_metric_args args = {.speed_mps = speed};
    if (kcs_batch_create(&pl->b, kcs_design_vehicle(s->base), fields, c->n, ms, n, &args, e) != KCS_OK)
        return -1;
    pl->n_out = n;
    c->n_bplan++;
    return 0;
}

void explore_batch_free(ctx *c)
{
    for (size_t p = 0; p < c->n_bplan; p++)
        kcs_batch_free(c->bplan[p].b);
    c->n_bplan = 0;
}

int explore_batch_setup(ctx *c, char *why, size_t size)
{
    const kcs_spec *s = c->spec;
    const kcs_metric *K;
    kcs_error e;
    c->n_bplan = 0;
    if (getenv("KCSTEER_EXPLORE_SCALAR") && *getenv("KCSTEER_EXPLORE_SCALAR")) {
        snprintf(why, size, "KCSTEER_EXPLORE_SCALAR is set");
        return 0;
    }
    if (kcs_metric_lookup(&K, "K_deg_per_g", &e) != KCS_OK) {
        snprintf(why, size, "%s", e.message);
        return 0;
    }
    for (size_t t = 0; t < c->m; t++)
        if (s->targets[t].args.ay_mps2 != 0.0 || s->targets[t].args.ax_mps2 != 0.0) {
            snprintf(why, size, "target %zu (%s) is not at ay = 0", t + 1, s->targets[t].name);
            return 0;
        }
    for (size_t t = 0; t < c->m; t++) {
        const double speed = ref_speed(s->targets[t].args.speed_mps);
        size_t u = 0;
        while (u < t && ref_speed(s->targets[u].args.speed_mps) != speed)
            u++;
        if (u < t)
            continue; /* its plan exists */
        if (make_plan(c, K, speed, &e)) {
            snprintf(why, size, "%s", e.message);
            explore_batch_free(c);
            return 0;
        }
    }
    return 1;
}

/* The scalar path's value of speed target @p t (kcs_spec_target_eval()): the speed, or
 * HUGE_VAL beyond every speed (a critical speed of K >= 0, a characteristic one of K = 0). */
static double speed_value(const kcs_spec_target *t, double u, double k)
{
    if (isfinite(u) || isnan(k))
        return u;
    return strcmp(t->name, "critical_speed_mps") == 0 || k == 0.0 ? HUGE_VAL : (double)NAN;
}

void explore_evaluate(const ctx *c, const double *x, size_t count, double *val)
{
    if (c->n_bplan == 0) {
        for (size_t k = 0; k < count; k++)
            kcs_spec_eval(val + k * c->m, NULL, c->ev, x + k * c->n, NULL);
        return;
    }
    static double in[KCS_SPEC_MAX_FREE][EXPLORE_CHUNK];
    static double out[KCS_SPEC_MAX_TARGETS][2 * KCS_SPEC_MAX_TARGETS][EXPLORE_CHUNK];
    for (size_t off = 0; off < count; off += EXPLORE_CHUNK) {
        const size_t n = count - off < EXPLORE_CHUNK ? count - off : EXPLORE_CHUNK;
        const double *in_p[KCS_SPEC_MAX_FREE];
        for (size_t i = 0; i < c->n; i++) {
            for (size_t k = 0; k < n; k++)
                in[i][k] = x[(off + k) * c->n + i];
            in_p[i] = in[i];
        }
        for (size_t p = 0; p < c->n_bplan; p++) {
            double *out_p[2 * KCS_SPEC_MAX_TARGETS];
            for (size_t j = 0; j < c->bplan[p].n_out; j++)
                out_p[j] = out[p][j];
            kcs_batch_eval(out_p, NULL, c->bplan[p].b, in_p, n, NULL);
        }
        for (size_t t = 0; t < c->m; t++) {
            const kcs_spec_target *tg = &c->spec->targets[t];
            const double *u = out[c->bslot[t]][c->bcol[t]];
            const double *kk = c->bkcol[t] >= 0 ? out[c->bslot[t]][c->bkcol[t]] : NULL;
            for (size_t k = 0; k < n; k++)
                val[(off + k) * c->m + t] = kk ? speed_value(tg, u[k], kk[k]) : u[k];
        }
    }
}
