/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: batch plans — map free fields and metrics onto the kernel (batch_kernel.c),
 * compute what the free fields leave fixed, pick the instruction set, and run blocks.
 */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/batch.h>
#include <kcsteer/budget.h>
#include <kcsteer/roll.h>
#include <kcsteer/steering.h>

#include "../base/base.h"
#include "../model/model.h"
#include "batch_priv.h"

#define DEG_PER_G (KCS_DEG_PER_RAD * KCS_G_MPS2)        /* as metrics.c scales them */
#define SENS (100.0 / (KCS_G_MPS2 * KCS_DEG_PER_RAD))

struct kcs_batch {
    batch_plan plan;
    kcs_batch_isa isa;
    batch_block_fn block;
};

/* ---- instruction sets --------------------------------------------------------------------- */

const char *kcs_batch_isa_name(kcs_batch_isa isa)
{
    switch (isa) {
    case KCS_BATCH_ISA_AUTO: return "auto";
    case KCS_BATCH_ISA_BASELINE: return "baseline";
    case KCS_BATCH_ISA_AVX2: return "avx2";
    case KCS_BATCH_ISA_AVX512: return "avx512";
    }
    return "unknown";
}

int kcs_batch_isa_supported(kcs_batch_isa isa)
{
    switch (isa) {
    case KCS_BATCH_ISA_AUTO:
    case KCS_BATCH_ISA_BASELINE: return 1;
#ifdef KCS_BATCH_X86
    case KCS_BATCH_ISA_AVX2: return __builtin_cpu_supports("avx2");
    case KCS_BATCH_ISA_AVX512:
        return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
               __builtin_cpu_supports("avx512vl");
#else
    case KCS_BATCH_ISA_AVX2:
    case KCS_BATCH_ISA_AVX512: return 0;
#endif
    }
    return 0;
}

int kcs_batch_set_isa(kcs_batch *b, kcs_batch_isa isa, kcs_error *err)
{
    if (!b)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "no batch plan");
    if (!kcs_batch_isa_supported(isa))
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "this build or CPU cannot run the %s kernel",
                             kcs_batch_isa_name(isa));
    if (isa == KCS_BATCH_ISA_AUTO)
        isa = kcs_batch_isa_supported(KCS_BATCH_ISA_AVX512) ? KCS_BATCH_ISA_AVX512
              : kcs_batch_isa_supported(KCS_BATCH_ISA_AVX2) ? KCS_BATCH_ISA_AVX2
                                                            : KCS_BATCH_ISA_BASELINE;
    b->isa = isa;
    b->block = kcs_batch__block_baseline;
#ifdef KCS_BATCH_X86
    if (isa == KCS_BATCH_ISA_AVX2)
        b->block = kcs_batch__block_avx2;
    else if (isa == KCS_BATCH_ISA_AVX512)
        b->block = kcs_batch__block_avx512;
#endif
    return KCS_OK;
}

kcs_batch_isa kcs_batch_get_isa(const kcs_batch *b)
{
    return b->isa;
}

/* ---- fields and metrics ------------------------------------------------------------------- */

typedef struct slot_map {
    size_t offset;
    int slot;
} slot_map;

#define VOFF(member) offsetof(kcs_vehicle, member)
#define AOFF(ax, member) (offsetof(kcs_vehicle, ax) + offsetof(kcs_axle, member))
#define AXLE_SLOTS(ax, i)                                                                           \
    {AOFF(ax, axle_cornering_stiffness_n_per_rad), batch_slot_axle(i, AX_CAX)},                      \
    {AOFF(ax, tyre_cornering_stiffness_n_per_rad), batch_slot_axle(i, AX_CTY)},                      \
    {AOFF(ax, cornering_c1_per_rad), batch_slot_axle(i, AX_C1)},                                     \
    {AOFF(ax, cornering_c2_per_rad_n), batch_slot_axle(i, AX_C2)},                                   \
    {AOFF(ax, camber_stiffness_n_per_rad), batch_slot_axle(i, AX_CAMS)},                             \
    {AOFF(ax, camber_coefficient_per_rad), batch_slot_axle(i, AX_CAMC)},                             \
    {AOFF(ax, pneumatic_trail_m), batch_slot_axle(i, AX_P)},                                         \
    {AOFF(ax, roll_centre_height_m), batch_slot_axle(i, AX_HRC)},                                    \
    {AOFF(ax, roll_stiffness_nm_per_rad), batch_slot_axle(i, AX_KPHI)},                              \
    {AOFF(ax, roll_steer), batch_slot_axle(i, AX_EPS)},                                              \
    {AOFF(ax, roll_camber), batch_slot_axle(i, AX_GP)},                                              \
    {AOFF(ax, lateral_force_steer_rad_per_n), batch_slot_axle(i, AX_EY)},                            \
    {AOFF(ax, lateral_force_camber_rad_per_n), batch_slot_axle(i, AX_GY)},                           \
    {AOFF(ax, aligning_torque_steer_rad_per_nm), batch_slot_axle(i, AX_EN)},                         \
    {AOFF(ax, aligning_torque_camber_rad_per_nm), batch_slot_axle(i, AX_GN)}

static const slot_map slot_maps[] = {
    {VOFF(mass_kg), SL_M},
    {VOFF(yaw_inertia_kgm2), SL_IZ},
    {VOFF(a_m), SL_A},
    {VOFF(b_m), SL_B},
    {VOFF(cg_height_m), SL_H},
    {VOFF(roll.gradient_rad_per_mps2), SL_RG},
    {VOFF(steering.stiffness_nm_per_rad), SL_KSS},
    AXLE_SLOTS(front, 0),
    AXLE_SLOTS(rear, 1),
};

static int slot_of(size_t offset)
{
    for (size_t i = 0; i < sizeof slot_maps / sizeof slot_maps[0]; i++)
        if (slot_maps[i].offset == offset)
            return slot_maps[i].slot;
    return -1;
}

typedef struct metric_map {
    const char *name;
    int out;
    double scale;
    int swa;    /* divided by the steering ratio */
} metric_map;

static const metric_map metric_maps[] = {
    {"K_deg_per_g", OUT_K, DEG_PER_G, 0},
    {"Df_deg_per_g", OUT_DF, DEG_PER_G, 0},
    {"Dr_deg_per_g", OUT_DR, DEG_PER_G, 0},
    {"characteristic_speed_mps", OUT_CHAR, 1.0, 0},
    {"critical_speed_mps", OUT_CRIT, 1.0, 0},
    {"stability_margin_Nm_per_rad", OUT_MARGIN, 1.0, 0},
    {"static_margin", OUT_STATIC, 1.0, 0},
    {"neutral_steer_point_m", OUT_NSP, 1.0, 0},
    {"roll_gradient_deg_per_g", OUT_KP, DEG_PER_G, 0},
    {"yaw_damping_ratio", OUT_ZETA, 1.0, 0},
    {"yaw_natural_frequency_hz", OUT_FN, 1.0, 0},
    {"yaw_damped_frequency_hz", OUT_FD, 1.0, 0},
    {"yaw_rate_gain_per_s", OUT_YAW, 1.0, 0},
    {"lateral_acceleration_gain_mps2_per_rad", OUT_AYG, 1.0, 0},
    {"curvature_gain_per_m_rad", OUT_CURV, 1.0, 0},
    {"sideslip_gain", OUT_BETA, 1.0, 0},
    {"yaw_rate_gain_deg_per_s_per_deg_swa", OUT_YAW, 1.0, 1},
    {"steering_sensitivity_g_per_100deg_swa", OUT_AYG, SENS, 1},
};

static const metric_map *metric_of(const kcs_metric *m)
{
    for (size_t i = 0; m && i < sizeof metric_maps / sizeof metric_maps[0]; i++)
        if (strcmp(metric_maps[i].name, m->name) == 0)
            return &metric_maps[i];
    return NULL;
}

/* ---- plan --------------------------------------------------------------------------------- */

/* The kernel input of slot @p s for vehicle @p v: the field, or what the scalar path uses
 * in its place (a K&C table's slope at 0, the springs' and bar's roll stiffness). */
static double slot_value(const kcs_vehicle *v, int s)
{
    for (size_t i = 0; i < sizeof slot_maps / sizeof slot_maps[0]; i++)
        if (slot_maps[i].slot == s) {
            double x;
            memcpy(&x, (const char *)v + slot_maps[i].offset, sizeof x);
            if (s < SL_AXLE0)
                return x;
            const int ax = (s - SL_AXLE0) / AX_COUNT, k = (s - SL_AXLE0) % AX_COUNT;
            const kcs_axle *a = ax ? &v->rear : &v->front;
            const kcs_curve *tables[AX_COUNT] = {
                [AX_EPS] = &a->roll_steer_table, [AX_GP] = &a->roll_camber_table,
                [AX_EY] = &a->lateral_force_steer_table, [AX_GY] = &a->lateral_force_camber_table,
                [AX_EN] = &a->aligning_torque_steer_table, [AX_GN] = &a->aligning_torque_camber_table,
            };
            double slope = x;
            if (tables[k])
                kcs_budget__kc(x, tables[k], 0.0, &slope);
            if (k == AX_KPHI)
                slope = kcs_roll_axle_stiffness(a, NULL, NULL);
            return slope;
        }
    return 0.0;
}

/* Whether the kernel reads slot @p s as a per-design value for this base vehicle. */
static int slot_read(const kcs_vehicle *v, int s)
{
    if (s < SL_AXLE0)
        return 1;
    const int ax = (s - SL_AXLE0) / AX_COUNT, k = (s - SL_AXLE0) % AX_COUNT;
    const kcs_axle *a = ax ? &v->rear : &v->front;
    switch (k) {
    case AX_CAX: return a->stiffness_model == KCS_STIFFNESS_AXLE;
    case AX_CTY: return a->stiffness_model == KCS_STIFFNESS_TYRE;
    case AX_C1:
    case AX_C2: return a->stiffness_model == KCS_STIFFNESS_COEFF;
    case AX_CAMS: return a->camber_model == KCS_CAMBER_TYRE;
    case AX_CAMC: return a->camber_model == KCS_CAMBER_COEFF;
    case AX_KPHI: {
        double ks, kb;
        kcs_roll_axle_stiffness(a, &ks, &kb);
        return !(ks > 0.0 || kb > 0.0);
    }
    case AX_EPS: return a->roll_steer_table.n < 2;
    case AX_GP: return a->roll_camber_table.n < 2;
    case AX_EY: return a->lateral_force_steer_table.n < 2;
    case AX_GY: return a->lateral_force_camber_table.n < 2;
    case AX_EN: return a->aligning_torque_steer_table.n < 2;
    case AX_GN: return a->aligning_torque_camber_table.n < 2;
    default: return 1;
    }
}

static int map_fields(batch_plan *p, uint64_t *free_mask, const kcs_vehicle *v,
                      const char *const *fields, size_t nfields, kcs_error *err)
{
    *free_mask = 0;
    for (size_t j = 0; j < nfields; j++) {
        kcs_field_ref f, g;
        int rc = kcs_vehicle_field_lookup(&f, fields[j], err);
        if (rc)
            return rc;
        for (size_t i = 0; i < j; i++)
            if (kcs_vehicle_field_lookup(&g, fields[i], NULL) == KCS_OK && g.offset == f.offset)
                return kcs_error_set(err, KCS_EINVAL, NOLOC, "field '%s' is given twice", f.path);
        const int s = slot_of(f.offset);
        if (s < 0)
            return kcs_error_set(err, KCS_EINVAL, NOLOC,
                                 "the batch path cannot vary '%s' (it needs a per-design roll or "
                                 "steering-system solve); evaluate such designs one at a time",
                                 f.path);
        p->field_slot[j] = slot_read(v, s) ? s : -1;
        if (p->field_slot[j] >= 0)
            *free_mask |= SLOT_BIT(s);
    }
    return KCS_OK;
}

/* Which stages depend on a free slot; the plan refuses what the kernel cannot follow. */
static int plan_stages(batch_plan *p, uint64_t fm, const kcs_vehicle *v, kcs_error *err)
{
    const uint64_t geo = SLOT_BIT(SL_M) | SLOT_BIT(SL_A) | SLOT_BIT(SL_B);
    const uint64_t pf = SLOT_BIT(batch_slot_axle(0, AX_P)), pr = SLOT_BIT(batch_slot_axle(1, AX_P));
    p->run_geometry = (fm & (geo | pf | pr)) != 0;
    p->run_roll = (fm & (geo | SLOT_BIT(SL_H) | SLOT_BIT(SL_RG) |
                         SLOT_BIT(batch_slot_axle(0, AX_HRC)) | SLOT_BIT(batch_slot_axle(1, AX_HRC)) |
                         SLOT_BIT(batch_slot_axle(0, AX_KPHI)) |
                         SLOT_BIT(batch_slot_axle(1, AX_KPHI)))) != 0;
    for (int ax = 0; ax < 2; ax++) {
        uint64_t deps = 0;
        for (int k = AX_CAX; k <= AX_CAMC; k++)
            deps |= SLOT_BIT(batch_slot_axle(ax, k));
        /* The axle load enters the tyre row m_i/C0 under every stiffness model. */
        p->run_axle[ax] = (fm & (deps | geo)) != 0;
    }
    p->run_steer = (fm & (pf | SLOT_BIT(SL_KSS))) != 0;
    if ((fm & pf) && !p->kc_includes_steering && p->steer_fallback != 0.0 &&
        !(v->steering.stiffness_nm_per_rad > 0.0 && !(fm & SLOT_BIT(SL_KSS))))
        return kcs_error_set(err, KCS_EINVAL, NOLOC,
                             "the batch path cannot vary front.tyre.pneumatic_trail when the "
                             "steering compliance comes from the torsion bar, column and gear "
                             "(steering.stiffness not given)");
    return KCS_OK;
}

static int map_metrics(batch_plan *p, const kcs_vehicle *v, const kcs_metric *const *metrics,
                       size_t n, kcs_error *err)
{
    for (size_t k = 0; k < n; k++) {
        const metric_map *mm = metric_of(metrics[k]);
        if (!mm)
            return kcs_error_set(err, KCS_EINVAL, NOLOC,
                                 "metric '%s' is not available in the batch path (budget, mode "
                                 "and gain metrics are)",
                                 metrics[k] ? metrics[k]->name : "(null)");
        /* The ratio given, or derived from steering_arm / rack gain (kcs_steering_ratio()). */
        const double ratio = kcs_steering_ratio(&v->steering);
        if (mm->swa && !(ratio > 0.0))
            return kcs_error_set(err, KCS_EINVAL, NOLOC,
                                 "%s needs a steering ratio (steering.ratio, or steering_arm with "
                                 "rack_c_factor)", mm->name);
        p->metric_out[k] = mm->out;
        p->metric_scale[k] = mm->scale;
        p->metric_div[k] = mm->swa ? ratio : 0.0;
        if (mm->out >= OUT_MARGIN && mm->out <= OUT_NSP)
            p->run_margins = 1;
        if (mm->out >= OUT_ZETA && mm->out <= OUT_FD)
            p->run_modes = 1;
        if (mm->out == OUT_FD)
            p->run_damped = 1;
        if (mm->out >= OUT_YAW)
            p->run_gains = 1;
    }
    return KCS_OK;
}

/* The base vehicle's constants: inputs, models, the steering compliance at zero force. */
static int plan_constants(batch_plan *p, const kcs_vehicle *v, double speed, kcs_error *err)
{
    for (int s = 0; s < SL_COUNT; s++) {
        const double x = slot_value(v, s);
        for (int i = 0; i < KCS_BATCH_BLOCK; i++)
            p->konst[s][i] = x;
    }
    for (int ax = 0; ax < 2; ax++) {
        const kcs_axle *a = ax ? &v->rear : &v->front;
        p->stiffness_model[ax] = (int)a->stiffness_model;
        p->camber_model[ax] = (int)a->camber_model;
    }
    p->speed = speed;
    p->kc_includes_steering = v->steering.kc_includes_steering_compliance != 0;
    p->caster_trail = v->steering.caster_trail_m;
    p->track[0] = v->front.track_m;
    p->track[1] = v->rear.track_m;
    p->rsd_default = v->roll.stiffness_distribution_front >= 0.0 ? v->roll.stiffness_distribution_front
                                                                  : 0.5;
    /* What kcs_steering_solve() checks at zero force besides the compliance (steering.c). */
    const kcs_steering *s = &v->steering;
    p->steer_arm = kcs_steering_arm(s);
    p->steer_ratio = kcs_steering_ratio(s);
    p->steer_assisted = kcs_steering_assisted(s) && p->steer_arm > 0.0;
    p->steer_friction = 0.0 * s->rack_friction_n; /* sigma = 0: quasi-static */
    p->steer_den = 1.0;
    if (p->steer_assisted) {
        double dp = 0.0;
        kcs_steering_assist_pressure(s, 0.0, speed, &dp);
        p->steer_den = 1.0 / s->rack_gain_m_per_rad + s->rack_piston_area_m2 * dp;
    }
    /* The torsion bar/column/gear compliance, as kcs_steering_solve() gives it at zero force
     * without steering.stiffness. */
    kcs_vehicle *w = malloc(sizeof *w);
    if (!w)
        return kcs_error_set(err, KCS_ENOMEM, NOLOC, "out of memory");
    *w = *v;
    w->steering.stiffness_nm_per_rad = 0.0;
    w->steering.kc_includes_steering_compliance = 0;
    kcs_steering_point sp;
    int rc = kcs_steering_solve(&sp, w, 0.0, speed, err);
    free(w);
    if (rc)
        return rc;
    p->steer_fallback = sp.compliance_per_force_rad_per_n;
    return KCS_OK;
}

/* Whether the fast path's bounds hold for this plan (batch_kernel.c stage_roll): 1/t <= R for
 * a track that is used, |rsd0| <= R, and a fixed load transfer within the bound the fast roll
 * stage proves for a computed one, on a fixed roll solve that succeeded. */
static int fast_allowed(const batch_plan *p)
{
    const double r = KCS_BATCH_FAST_RANGE;
    for (int ax = 0; ax < 2; ax++) {
        if (p->track[ax] > 0.0 && !(p->track[ax] >= 1.0 / r))
            return 0;
        if (!p->run_roll && !(fabs(p->fixed.lt[ax][0]) <= 1e83))
            return 0;
    }
    return fabs(p->rsd_default) <= r && (p->run_roll || p->fixed.rst[0] == 0.0);
}

int kcs_batch_create(kcs_batch **out, const kcs_vehicle *base, const char *const *fields,
                     size_t nfields, const kcs_metric *const *metrics, size_t nmetrics,
                     const kcs_metric_args *args, kcs_error *err)
{
    if (!out)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "no plan to make");
    *out = NULL;
    if (!base || (nfields && !fields) || (nmetrics && !metrics))
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "no vehicle, fields or metrics given");
    const double ay = args ? args->ay_mps2 : 0.0;
    double speed = args ? args->speed_mps : 0.0;
    if (ay != 0.0)
        return kcs_error_set(err, KCS_EINVAL, NOLOC,
                             "the batch path evaluates the budget at ay = 0 only (got %g m/s^2)", ay);
    if (args && args->ax_mps2 != 0.0)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "the batch path evaluates the budget at ax = 0 only");
    if (!(speed >= 0.0 && speed < HUGE_VAL))
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "the speed must be >= 0 and finite");
    if (speed == 0.0)
        speed = KCS_REFERENCE_SPEED_MPS;
    kcs_batch *b = calloc(1, sizeof *b);
    if (!b)
        return kcs_error_set(err, KCS_ENOMEM, NOLOC, "out of memory");
    batch_plan *p = &b->plan;
    p->nfields = nfields;
    p->nmetrics = nmetrics;
    p->field_slot = calloc(nfields + 1, sizeof *p->field_slot);
    p->metric_out = calloc(nmetrics + 1, sizeof *p->metric_out);
    p->metric_scale = calloc(nmetrics + 1, sizeof *p->metric_scale);
    p->metric_div = calloc(nmetrics + 1, sizeof *p->metric_div);
    int rc = !p->field_slot || !p->metric_out || !p->metric_scale || !p->metric_div
                 ? kcs_error_set(err, KCS_ENOMEM, NOLOC, "out of memory")
                 : KCS_OK;
    uint64_t free_mask = 0;
    if (!rc)
        rc = plan_constants(p, base, speed, err);
    if (!rc)
        rc = map_fields(p, &free_mask, base, fields, nfields, err);
    if (!rc)
        rc = plan_stages(p, free_mask, base, err);
    if (!rc)
        rc = map_metrics(p, base, metrics, nmetrics, err);
    if (!rc) {
        const double *in[SL_COUNT];
        for (int s = 0; s < SL_COUNT; s++)
            in[s] = p->konst[s];
        kcs_batch__intermediates(&p->fixed, p, in);
        p->fast = fast_allowed(p);
        rc = kcs_batch_set_isa(b, KCS_BATCH_ISA_AUTO, err);
    }
    if (rc) {
        kcs_batch_free(b);
        return rc;
    }
    *out = b;
    return KCS_OK;
}

void kcs_batch_free(kcs_batch *b)
{
    if (!b)
        return;
    free(b->plan.field_slot);
    free(b->plan.metric_out);
    free(b->plan.metric_scale);
    free(b->plan.metric_div);
    free(b);
}

/* ---- evaluation --------------------------------------------------------------------------- */

int kcs_batch_eval(double *const *out, int *status, const kcs_batch *b, const double *const *in,
                   size_t n, kcs_error *err)
{
    if (!b)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "no batch plan");
    const batch_plan *p = &b->plan;
    if (n == 0)
        return KCS_OK;
    if ((p->nmetrics && !out) || (p->nfields && !in))
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "no input or output arrays");
    for (size_t j = 0; j < p->nfields; j++)
        if (!in[j])
            return kcs_error_set(err, KCS_EINVAL, NOLOC, "no array for field %zu", j);
    for (size_t k = 0; k < p->nmetrics; k++)
        if (!out[k])
            return kcs_error_set(err, KCS_EINVAL, NOLOC, "no array for metric %zu", k);
    const double *blk[SL_COUNT];
    /* The last, partial block reads padded copies (the base values beyond n). */
    double tail[SL_COUNT][KCS_BATCH_BLOCK];
    for (size_t start = 0; start < n; start += KCS_BATCH_BLOCK) {
        const size_t count = n - start < KCS_BATCH_BLOCK ? n - start : KCS_BATCH_BLOCK;
        for (int s = 0; s < SL_COUNT; s++)
            blk[s] = p->konst[s];
        for (size_t j = 0; j < p->nfields; j++) {
            const int s = p->field_slot[j];
            if (s < 0)
                continue;
            if (count == KCS_BATCH_BLOCK) {
                blk[s] = in[j] + start;
            } else {
                memcpy(tail[s], p->konst[s], sizeof tail[s]);
                memcpy(tail[s], in[j] + start, count * sizeof(double));
                blk[s] = tail[s];
            }
        }
        b->block(p, blk, out, status, start, count);
    }
    return KCS_OK;
}
