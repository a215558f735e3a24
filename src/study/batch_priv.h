/* SPDX-License-Identifier: MIT */
/* kcsteer internal: the batch plan shared by batch.c (set-up) and batch_kernel.c (arithmetic). */
#ifndef KCS_BATCH_PRIV_H
#define KCS_BATCH_PRIV_H

#include <stdint.h>

#include <kcsteer/batch.h>

/* Designs per block: the block's inputs and intermediates stay in L1. */
#define KCS_BATCH_BLOCK 64

/* The fast path's ranges (batch_kernel.c stage_roll, stage_budget): a design whose load-transfer
 * terms or c2 lie outside goes through the checked path. */
#define KCS_BATCH_FAST_RANGE 1e20
#define KCS_BATCH_FAST_C2 1e100

/* Kernel inputs. Per axle: the slot AX_* at batch_slot_axle(axle, AX_*). */
enum {
    SL_M = 0, SL_IZ, SL_A, SL_B, SL_H, SL_RG, SL_KSS,
    SL_AXLE0
};
enum {
    AX_CAX = 0, AX_CTY, AX_C1, AX_C2, AX_CAMS, AX_CAMC, AX_P, AX_HRC, AX_KPHI,
    AX_EPS, AX_GP, AX_EY, AX_GY, AX_EN, AX_GN,
    AX_COUNT
};
#define SL_COUNT (SL_AXLE0 + 2 * AX_COUNT)
#define batch_slot_axle(i, k) (SL_AXLE0 + (i) * AX_COUNT + (k))
#define SLOT_BIT(s) ((uint64_t)1 << (s))

/* Kernel outputs (before the metric's unit scale). */
enum {
    OUT_K = 0, OUT_DF, OUT_DR, OUT_CHAR, OUT_CRIT, OUT_MARGIN, OUT_STATIC, OUT_NSP, OUT_KP,
    OUT_ZETA, OUT_FN, OUT_FD,
    OUT_YAW, OUT_AYG, OUT_CURV, OUT_BETA,
    OUT_COUNT
};

/* Intermediates: computed per block, or constant for the batch (then held in the plan). */
typedef struct batch_inter {
    double L[KCS_BATCH_BLOCK], mf[KCS_BATCH_BLOCK], mr[KCS_BATCH_BLOCK];
    double ff[KCS_BATCH_BLOCK], fr[KCS_BATCH_BLOCK];
    double kp[KCS_BATCH_BLOCK];
    double rst[KCS_BATCH_BLOCK];   /* the roll solve's status (kcs_roll_compute) */
    double lt[2][KCS_BATCH_BLOCK]; /* load transfer per unit ay, per axle */
    double c0[2][KCS_BATCH_BLOCK], inv[2][KCS_BATCH_BLOCK], tyre[2][KCS_BATCH_BLOCK];
    double cg[2][KCS_BATCH_BLOCK], st[2][KCS_BATCH_BLOCK];
    double cgam[2][KCS_BATCH_BLOCK]; /* the camber thrust stiffness Cgam */
    double sc[2][KCS_BATCH_BLOCK]; /* steering compliance per axle force: front; rear 0 */
    double sst[KCS_BATCH_BLOCK];   /* the steering solve's status at zero force */
} batch_inter;

/* The per-batch constants and which stages depend on a free field. */
typedef struct batch_plan {
    int stiffness_model[2], camber_model[2], coeff_c2[2];
    int kc_includes_steering;
    double caster_trail, steer_fallback;  /* compliance when steering.stiffness <= 0 */
    double speed;                         /* U, m/s */
    double track[2], rsd_default;         /* roll.c: track, the distribution when not derived */
    /* kcs_steering_solve() at zero force: the steering arm (0: none), whether the valve
     * carries the rack force, the valve term 1/r_p + A_p P'(0), the ratio, and the rack
     * friction term sigma F_fric (sigma = 0 quasi-static). */
    double steer_arm, steer_den, steer_ratio, steer_friction;
    int steer_assisted;
    int has_springs[2];                   /* roll stiffness from springs/bar: KPHI fixed */
    int run_geometry, run_roll, run_axle[2], run_steer;
    int run_margins, run_modes, run_damped, run_gains; /* optional outputs asked for */
    int fast;                             /* blocks try the fast path first (batch_kernel.c) */
    double konst[SL_COUNT][KCS_BATCH_BLOCK]; /* the base value of every input, broadcast */
    batch_inter fixed;                    /* every intermediate of the base vehicle */
    /* Requested metrics: kernel output, scale, divisor (the steering ratio or 0). */
    size_t nmetrics;
    int *metric_out;
    double *metric_scale, *metric_div;
    size_t nfields;
    int *field_slot;                      /* -1: the kernel does not read the field */
} batch_plan;

typedef void (*batch_block_fn)(const batch_plan *p, const double *const *in,
                               double *const *out, int *status, size_t start, size_t count);

/* One block of KCS_BATCH_BLOCK designs: in[SL_COUNT] full blocks; the first @p count
 * results go to out[k] + start and status + start. One per instruction set. */
void kcs_batch__block_baseline(const batch_plan *p, const double *const *in, double *const *out,
                               int *status, size_t start, size_t count);
#if defined(__x86_64__) && defined(__GNUC__)
#define KCS_BATCH_X86 1
/* GCC keeps 512-bit vectors only when told to; clang's target attribute has no such option. */
#if defined(__clang__)
#define KCS_BATCH_AVX512_TARGET "avx512f,avx512dq,avx512vl"
#else
#define KCS_BATCH_AVX512_TARGET "avx512f,avx512dq,avx512vl,prefer-vector-width=512"
#endif
void kcs_batch__block_avx2(const batch_plan *p, const double *const *in, double *const *out,
                           int *status, size_t start, size_t count);
void kcs_batch__block_avx512(const batch_plan *p, const double *const *in, double *const *out,
                             int *status, size_t start, size_t count);
#endif

/* Fill @p w with every intermediate of the inputs @p in, whatever the plan's run flags. */
void kcs_batch__intermediates(batch_inter *w, const batch_plan *p, const double *const *in);

#endif
