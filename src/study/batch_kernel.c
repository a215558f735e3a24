/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the batch kernel — the linear budget at 0 g and the 2-DOF metrics of one block
 * of designs, structure of arrays.
 *
 * Every expression repeats the scalar path's operations in the scalar path's order
 * (budget.c, roll.c, steering.c, bicycle.c; this file is built with -ffp-contract=off
 * like the rest), so the results are the same numbers, not a re-derivation. At ay = 0 the
 * load-transfer row is +-0 (C(A) = C0, C'(A) = 0), or NaN where the scalar path's is; the
 * statuses follow the scalar path's checks in its order (roll, axles, force, steering,
 * sums). Branches on a design's values are selects, so the loops vectorise; the file is
 * built with -O3 -fno-math-errno for that (sqrt of a negative is selected away).
 *
 * The same body is compiled three times: baseline, AVX2 and AVX-512 (target attributes,
 * chosen at run time by batch.c), so a baseline build still runs on any x86-64.
 *
 * Each block first goes through the fast path (fast = 1 below): the same operations for every
 * result, without the work that only decides a status (the load transfer, the load-transfer
 * row, the status selects), and one test over the block that holds only if every design in
 * it passes every check of the scalar path (each skipped check is proved in a comment where
 * it is skipped). A block that fails the test is evaluated again by the checked path
 * (fast = 0), which gives each design its status. Both paths give a passing design the same
 * bits.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include <kcsteer/common.h>
#include <kcsteer/design.h>

#include "batch_priv.h"

#define B KCS_BATCH_BLOCK
#define INLINE static inline __attribute__((always_inline))

static const double two_pi = 6.283185307179586476925286766559;

/* Axle loads and lateral forces per unit ay (budget.c: mf, mr, Ff, Fr). */
INLINE void stage_geometry(batch_inter *restrict w, const double *const *in)
{
    const double *restrict m = in[SL_M], *restrict a = in[SL_A], *restrict b = in[SL_B];
    const double *restrict pf = in[batch_slot_axle(0, AX_P)], *restrict pr = in[batch_slot_axle(1, AX_P)];
    for (int i = 0; i < B; i++) {
        const double L = a[i] + b[i], d = L + pr[i] - pf[i];
        w->L[i] = L;
        w->mf[i] = m[i] * b[i] / L;
        w->mr[i] = m[i] * a[i] / L;
        w->ff[i] = m[i] * (b[i] + pr[i]) / d;
        w->fr[i] = m[i] * (a[i] - pf[i]) / d;
    }
}

/* The roll gradient and load transfer as kcs_budget_compute() takes them from
 * kcs_roll_compute() (roll.c, same operations): given or derived, and the roll solve's
 * status: KCS_ERANGE when the body would roll over and no gradient is given, or when a
 * roll stiffness, the gradient or a load transfer is not a finite number. The axle loads
 * mf, mr are the geometry stage's (the same m b / L, m a / L).
 *
 * Fast (the load transfer is not computed): KCS_ERANGE also when the sum of the magnitudes
 * of the load transfer's terms is above R = KCS_BATCH_FAST_RANGE (or NaN). Below it each
 * term is within R, and with the plan's 1/t <= R and |rsd| <= max(1, |rsd0|) <= R (batch.c; kf/(kf + kr) <= 1 for positive kf, kr):
 * |m_i h_i / t| <= R^3, |mh1 (1 + g kp)| <= R (1 + 9.81 R) < 1e42, |rsd moment / t| <= 1e82,
 * so |lt| < 1e83: finite, as the checked path requires (and batch.c asks the same of a fixed
 * load transfer). */
INLINE void stage_roll(batch_inter *restrict w, const double *restrict L, const double *restrict mfi,
                       const double *restrict mri, const batch_plan *p, const double *const *in,
                       const int fast)
{
    const double *restrict m = in[SL_M], *restrict a = in[SL_A], *restrict b = in[SL_B];
    const double *restrict h = in[SL_H], *restrict rg = in[SL_RG];
    const double *restrict hf = in[batch_slot_axle(0, AX_HRC)], *restrict hr = in[batch_slot_axle(1, AX_HRC)];
    const double *restrict kf = in[batch_slot_axle(0, AX_KPHI)], *restrict kr = in[batch_slot_axle(1, AX_KPHI)];
    const double tf = p->track[0], tr = p->track[1], rsd0 = p->rsd_default;
    const int has_tf = tf > 0.0, has_tr = tr > 0.0;
    const double erange = (double)KCS_ERANGE, r = KCS_BATCH_FAST_RANGE;
    /* The conditions are selects between doubles only (no int or bool variables, whose
     * mixed widths keep GCC from vectorising the loop); "known" is kf > 0 and kr > 0,
     * "solve" known and h > 0, "given" rg >= 0. */
    for (int i = 0; i < B; i++) {
        const double mf = mfi[i], mr = mri[i], kfi = kf[i], kri = kr[i], hi = h[i], rgi = rg[i];
        const double axis = (b[i] * hf[i] + a[i] * hr[i]) / L[i];
        const double h1 = hi > 0.0 ? hi - axis : 0.0;
        const double mh1 = m[i] * h1;
        const double denom = kfi + kri - mh1 * KCS_G_MPS2;
        const double quot = mh1 / denom; /* unconditional: a select vectorises */
        const double q1 = denom > 0.0 ? quot : (double)NAN;
        const double derived = kfi > 0.0 ? (kri > 0.0 ? (hi > 0.0 ? q1 : (double)NAN) : (double)NAN)
                                         : (double)NAN;
        const double kp = rgi >= 0.0 ? rgi : (fabs(derived) <= DBL_MAX ? derived : 0.0);
        /* KCS_ERANGE when solve, denom <= 0 (or NaN) and not given */
        const double s1 = denom > 0.0 ? 0.0 : (rgi >= 0.0 ? 0.0 : erange);
        double s = kfi > 0.0 ? (kri > 0.0 ? (hi > 0.0 ? s1 : 0.0) : 0.0) : 0.0;
        s = fabs(kfi) <= DBL_MAX ? s : erange;
        s = fabs(kri) <= DBL_MAX ? s : erange;
        s = fabs(kp) <= DBL_MAX ? s : erange;
        w->kp[i] = kp;
        if (fast) {
            /* A sum of magnitudes is at least each of them (rounding is monotone) and NaN if
             * one is: one test, stricter than the six (a design it turns away is checked). */
            const double size = fabs(mf) + fabs(mr) + fabs(hf[i]) + fabs(hr[i]) + fabs(mh1) + fabs(kp);
            s = size <= r ? s : erange;
            w->rst[i] = s;
            continue;
        }
        /* Load transfer per unit ay (zero without a CG height or a track). */
        const double rsdq = kfi / (kfi + kri);
        const double rsd = kfi > 0.0 ? (kri > 0.0 ? rsdq : rsd0) : rsd0;
        const double moment = mh1 * (1.0 + KCS_G_MPS2 * kp);
        const double gf = mf * hf[i] / tf, ef = rsd * moment / tf;
        const double gr = mr * hr[i] / tr, er = (1.0 - rsd) * moment / tr;
        const double gf0 = has_tf ? gf : 0.0, ef0 = has_tf ? ef : 0.0;
        const double gr0 = has_tr ? gr : 0.0, er0 = has_tr ? er : 0.0;
        const double ltf = (hi > 0.0 ? gf0 : 0.0) + (hi > 0.0 ? ef0 : 0.0);
        const double ltr = (hi > 0.0 ? gr0 : 0.0) + (hi > 0.0 ? er0 : 0.0);
        s = fabs(ltf) <= DBL_MAX ? s : erange;
        s = fabs(ltr) <= DBL_MAX ? s : erange;
        w->lt[0][i] = ltf;
        w->lt[1][i] = ltr;
        w->rst[i] = s;
    }
}

/* One axle's static cornering stiffness C0, 1/C0, the tyre row m/C0, Cg and its status
 * (budget.c kcs_budget__axle_setup() at A = 0). */
INLINE void stage_axle(batch_inter *restrict w, int ax, const double *restrict mi,
                       const batch_plan *p, const double *const *in)
{
    const double *restrict cax = in[batch_slot_axle(ax, AX_CAX)];
    const double *restrict cty = in[batch_slot_axle(ax, AX_CTY)];
    const double *restrict c1 = in[batch_slot_axle(ax, AX_C1)];
    const double *restrict c2 = in[batch_slot_axle(ax, AX_C2)];
    const double *restrict cams = in[batch_slot_axle(ax, AX_CAMS)];
    const double *restrict camc = in[batch_slot_axle(ax, AX_CAMC)];
    const int sm = p->stiffness_model[ax], cm = p->camber_model[ax];
    double *restrict c0o = w->c0[ax], *restrict invo = w->inv[ax], *restrict tyo = w->tyre[ax];
    double *restrict cgo = w->cg[ax], *restrict sto = w->st[ax], *restrict cgamo = w->cgam[ax];
    /* The models are per batch: one loop each, so no branch stays in a loop. */
    if (sm == KCS_STIFFNESS_AXLE)
        for (int i = 0; i < B; i++)
            c0o[i] = cax[i];
    else if (sm == KCS_STIFFNESS_TYRE)
        for (int i = 0; i < B; i++)
            c0o[i] = 2.0 * cty[i];
    else
        for (int i = 0; i < B; i++) {
            const double fz0 = 0.5 * mi[i] * KCS_G_MPS2;
            c0o[i] = 2.0 * (c1[i] * fz0 + c2[i] * fz0 * fz0);
        }
    if (cm == KCS_CAMBER_TYRE)
        for (int i = 0; i < B; i++)
            cgo[i] = 2.0 * cams[i];
    else if (cm == KCS_CAMBER_COEFF)
        for (int i = 0; i < B; i++)
            cgo[i] = camc[i] * 2.0 * (0.5 * mi[i] * KCS_G_MPS2);
    else
        for (int i = 0; i < B; i++)
            cgo[i] = 0.0;
    const int coeff = sm == KCS_STIFFNESS_COEFF;
    for (int i = 0; i < B; i++) {
        const double c0 = c0o[i], fz0 = 0.5 * mi[i] * KCS_G_MPS2;
        invo[i] = 1.0 / c0;
        tyo[i] = mi[i] / c0;
        cgamo[i] = cgo[i];
        cgo[i] = cgo[i] / c0; /* Cgam / C0 */
        double s = c0 > 0.0 && c0 <= DBL_MAX ? 0.0 : (double)KCS_ERANGE; /* positive, finite */
        const double c2x = coeff ? c2[i] : 0.0;
        s = 0.0 < fz0 || c2x == 0.0 ? s : (double)KCS_ERANGE; /* an unloaded wheel */
        sto[i] = s;
    }
}

/* Steering compliance per front axle force at zero force (steering.c): the kingpin moment
 * arm over steering.stiffness, or the torsion bar/column/gear value of the plan; and the
 * solve's status: KCS_ERANGE when a result it checks is not finite (the rack force, the
 * torque per force, the compliance steer and its slope). */
INLINE void stage_steer(batch_inter *restrict w, const batch_plan *p, const double *const *in)
{
    const double *restrict pf = in[batch_slot_axle(0, AX_P)], *restrict kss = in[SL_KSS];
    const double ct = p->caster_trail, fb = p->steer_fallback;
    const double arm = p->steer_arm, den = p->steer_den, ratio = p->steer_ratio;
    const double fric = p->steer_friction;
    const int skip = p->kc_includes_steering, assisted = p->steer_assisted;
    const int has_arm = arm > 0.0, has_ratio = ratio > 0.0;
    for (int i = 0; i < B; i++) {
        const double trail = pf[i] + ct;
        const double kingpin = 0.0 * trail; /* fyf trail at fyf = 0 */
        const double rack = kingpin / arm;
        const double dt_assist = trail / arm / den, dt_manual = trail / ratio;
        const double dt = assisted ? dt_assist : has_ratio ? dt_manual : 0.0;
        const double q = trail / kss[i]; /* unconditional: a select vectorises */
        const double qs = kingpin / kss[i];
        const double c = kss[i] > 0.0 ? q : fb;
        const double cs = kss[i] > 0.0 ? qs : 0.0;
        const double cpf = skip ? 0.0 : c;
        const double csteer = skip ? 0.0 : cs;
        int finite = fabs(dt) <= DBL_MAX && fabs(cpf) <= DBL_MAX && fabs(csteer) <= DBL_MAX;
        finite = finite && (!has_arm || fabs(rack + fric) <= DBL_MAX);
        w->sc[0][i] = cpf;
        w->sc[1][i] = 0.0;
        w->sst[i] = finite ? 0.0 : (double)KCS_ERANGE;
    }
}

/* D_i as budget.c sums its rows, in the same order. The load-transfer row at A = 0:
 * C(A) = C0 and C'(A) = 0, so it is +-0 (no sum changes) or NaN where the scalar path's is
 * (1/C0 or C0^2 out of range, a camber term that is not finite): computed as budget.c
 * does, with the camber at 0 from the slopes (0, or NaN where the scalar's is not finite). */
INLINE double axle_sum(double *ltbad, double m, double F, double inv, double tyre, double cg,
                       double cgam, double c0, double sc, double p, double kp, double eps, double gp,
                       double ey, double gy, double en, double gn, const int fast)
{
    const double c = inv + 0.5 * (ey + cg * gy) + 0.5 * p * (en + cg * gn) + sc;
    const double phi = kp * 0.0, fw = 0.5 * F * 0.0, mz = p * fw;
    const double gam = gp * phi + gy * fw + gn * mz;
    const double dgam = gp * kp + 0.5 * F * (gy + p * gn);
    const double dca = 0.0;
    const double t1 = (F + cgam * dgam) * (inv - inv), t2 = (F * 0.0 + cgam * gam) * dca;
    double s = tyre;
    if (fast) {
        /* lt = t1 - t2 / (c0 c0), t1 and t2 each +-0 or NaN (x (inv - inv), x 0): lt is NaN
         * when t1 or t2 is, or c0 c0 = 0 (0/0); c0 c0 is not NaN for the positive finite C0 a
         * passing design has. Else lt is +-0 and s + lt is s unless s is +-0; a zero's sign
         * then survives the later sums only while they stay zero, so leaving lt out changes
         * at most the sign of a zero D_i, which fails the check D_i > 0 in both paths. */
        *ltbad = t1 - t2 == 0.0 ? (c0 * c0 == 0.0 ? 1.0 : 0.0) : 1.0;
    } else {
        const double lt = t1 - t2 / (c0 * c0);
        s += lt;
    }
    s += eps * kp;
    s += cg * gp * kp;
    s += 0.5 * ey * m;
    s += 0.5 * cg * gy * m;
    s += (F - m) * c;
    s += 0.5 * en * p * m;
    s += 0.5 * cg * gn * p * m;
    s += sc * m;
    return s;
}

typedef struct block_ptrs {
    const double *L, *mf, *mr, *ff, *fr, *kp, *rst, *lt[2];
    const double *inv[2], *tyre[2], *cg[2], *cgam[2], *c0[2], *st[2], *sc[2], *sst;
} block_ptrs;

/* The budget sums, the status, K, Df, Dr and the speeds; cf, cr for the later stages.
 * Fast: no status; returns nonzero unless every design of the block passes every check. */
INLINE int stage_budget(double (*restrict o)[B], double *restrict st, double *restrict ok,
                        double *restrict cfo, double *restrict cro, const block_ptrs *w,
                        const batch_plan *p, const double *const *in, const int fast)
{
    const double *restrict L = w->L, *restrict mf = w->mf, *restrict mr = w->mr;
    const double *restrict ff = w->ff, *restrict fr = w->fr, *restrict kp = w->kp;
#define AXIN(ax, k) const double *restrict k##ax = in[batch_slot_axle(ax, AX_##k)]
    AXIN(0, P); AXIN(0, EPS); AXIN(0, GP); AXIN(0, EY); AXIN(0, GY); AXIN(0, EN); AXIN(0, GN);
    AXIN(1, P); AXIN(1, EPS); AXIN(1, GP); AXIN(1, EY); AXIN(1, GY); AXIN(1, EN); AXIN(1, GN);
#undef AXIN
    const double *restrict inv0 = w->inv[0], *restrict inv1 = w->inv[1];
    const double *restrict ty0 = w->tyre[0], *restrict ty1 = w->tyre[1];
    const double *restrict cg0 = w->cg[0], *restrict cg1 = w->cg[1];
    const double *restrict cgam0 = w->cgam[0], *restrict cgam1 = w->cgam[1];
    const double *restrict c00 = w->c0[0], *restrict c01 = w->c0[1];
    const double *restrict st0 = w->st[0], *restrict st1 = w->st[1];
    const double *restrict sc0 = w->sc[0], *restrict sc1 = w->sc[1];
    const double *restrict rst = w->rst, *restrict sst = w->sst;
    const double *restrict lt0 = w->lt[0], *restrict lt1 = w->lt[1];
    const double *restrict c20 = in[batch_slot_axle(0, AX_C2)], *restrict c21 = in[batch_slot_axle(1, AX_C2)];
    const int coeff0 = p->stiffness_model[0] == KCS_STIFFNESS_COEFF;
    const int coeff1 = p->stiffness_model[1] == KCS_STIFFNESS_COEFF;
    double fail[B]; /* fast: 0.0 for a design that passes every check, else 1.0 */
    double lbf[B], lbr[B];
    /* One loop per axle: each reads 15 streams, and both in one loop run out of AVX2's 16
     * vector registers (constants and pointers spilled in every iteration). */
    for (int i = 0; i < B; i++) {
        double lb = 0.0;
        o[OUT_DF][i] = axle_sum(&lb, mf[i], ff[i], inv0[i], ty0[i], cg0[i], cgam0[i], c00[i], sc0[i],
                                P0[i], kp[i], EPS0[i], GP0[i], EY0[i], GY0[i], EN0[i], GN0[i], fast);
        lbf[i] = lb;
    }
    for (int i = 0; i < B; i++) {
        double lb = 0.0;
        o[OUT_DR][i] = axle_sum(&lb, mr[i], fr[i], inv1[i], ty1[i], cg1[i], cgam1[i], c01[i], sc1[i],
                                P1[i], kp[i], EPS1[i], GP1[i], EY1[i], GY1[i], EN1[i], GN1[i], fast);
        lbr[i] = lb;
    }
    for (int i = 0; i < B; i++) {
        const double df = o[OUT_DF][i], dr = o[OUT_DR][i], lb0 = lbf[i], lb1 = lbr[i];
        if (fast) {
            /* Every check below but k = 2 c2 lambda^2: with |lambda| < 1e83 (stage_roll), a
             * |c2| <= 1e100 keeps |k| < 1e267 finite. */
            const double r = KCS_BATCH_FAST_C2;
            /* Selects between doubles only, as in stage_roll. */
            /* The statuses are integers, lb0 and lb1 0 or 1: the sum is exact, 0 only if each is. */
            const double flags = fabs(rst[i]) + fabs(st0[i]) + fabs(st1[i]) + fabs(sst[i]) + lb0 + lb1;
            double f = flags == 0.0 ? 0.0 : 1.0;
            f = fabs(ff[i]) <= DBL_MAX ? f : 1.0;
            f = fabs(c20[i]) <= r ? f : (coeff0 ? 1.0 : f);
            f = fabs(c21[i]) <= r ? f : (coeff1 ? 1.0 : f);
            f = df > 0.0 ? f : 1.0;
            f = df <= DBL_MAX ? f : 1.0;
            f = dr > 0.0 ? f : 1.0;
            f = dr <= DBL_MAX ? f : 1.0;
            fail[i] = f;
            continue;
        }
        /* C(A) = C0 + k A A at A = 0 is C0 only while k = 2 c2 lambda^2 is finite. */
        const double k0 = 2.0 * c20[i] * lt0[i] * lt0[i], k1 = 2.0 * c21[i] * lt1[i] * lt1[i];
        const double sa0 = coeff0 && c20[i] != 0.0 && !(fabs(k0) <= DBL_MAX) ? (double)KCS_ERANGE : st0[i];
        const double sa1 = coeff1 && c21[i] != 0.0 && !(fabs(k1) <= DBL_MAX) ? (double)KCS_ERANGE : st1[i];
        /* The scalar path's order of checks: roll solve, front axle, rear axle, force,
         * steering solve, sums (positive and finite). */
        double s = df > 0.0 && df <= DBL_MAX ? 0.0 : (double)KCS_ERANGE;
        s = dr > 0.0 && dr <= DBL_MAX ? s : (double)KCS_ERANGE;
        s = sst[i] != 0.0 ? sst[i] : s;
        s = fabs(ff[i]) <= DBL_MAX ? s : (double)KCS_EINVAL;
        s = sa1 != 0.0 ? sa1 : s;
        s = sa0 != 0.0 ? sa0 : s;
        st[i] = rst[i] != 0.0 ? rst[i] : s;
    }
    /* A loop of its own: the division and square root after the long sums above would make
     * one iteration's latency too long for the core to overlap iterations. */
    for (int i = 0; i < B; i++) {
        const double df = o[OUT_DF][i], dr = o[OUT_DR][i];
        const double k = df - dr;
        const double q = sqrt(L[i] / fabs(k)); /* L/|k| is L/k or -L/k exactly */
        o[OUT_K][i] = k;
        o[OUT_CHAR][i] = k > 0.0 ? q : (double)NAN;
        o[OUT_CRIT][i] = k < 0.0 ? q : (double)NAN;
        o[OUT_KP][i] = kp[i];
        cfo[i] = mf[i] / df;
        cro[i] = mr[i] / dr;
    }
    if (fast) {
        /* OR of the bit patterns: integer lanes, so the reduction vectorises. */
        uint64_t any = 0;
        for (int i = 0; i < B; i++) {
            uint64_t u;
            memcpy(&u, &fail[i], sizeof u);
            any |= u;
        }
        return any != 0;
    }
    for (int i = 0; i < B; i++)
        ok[i] = st[i] == 0.0 ? 1.0 : (double)NAN; /* x * ok: x itself, or NaN */
    return 0;
}

/* Stability margin, static margin and neutral steer point (budget.c). */
INLINE void stage_margins(double (*restrict o)[B], const double *restrict cf, const double *restrict cr,
                          const double *restrict L, const double *const *in)
{
    const double *restrict a = in[SL_A], *restrict b = in[SL_B];
    for (int i = 0; i < B; i++) {
        const double margin = b[i] * cr[i] - a[i] * cf[i];
        o[OUT_MARGIN][i] = margin;
        o[OUT_STATIC][i] = margin / (L[i] * (cf[i] + cr[i]));
        o[OUT_NSP][i] = L[i] * cr[i] / (cf[i] + cr[i]);
    }
}

/* bicycle.c kcs_bicycle_modes(): frequencies and damping from the characteristic polynomial;
 * the damped frequency only when asked for (it costs a square root and a division). */
INLINE void stage_modes(double (*restrict o)[B], const double *restrict cf, const double *restrict cr,
                        const double *restrict L, double U, int damped, const double *const *in)
{
    const double *restrict m = in[SL_M], *restrict iz = in[SL_IZ];
    const double *restrict a = in[SL_A], *restrict b = in[SL_B];
    double disc[B];
    for (int i = 0; i < B; i++) {
        const double c1 = (cf[i] + cr[i]) / (m[i] * U) +
                          (a[i] * a[i] * cf[i] + b[i] * b[i] * cr[i]) / (iz[i] * U);
        const double wn2 = (cf[i] * cr[i] * L[i] * L[i] / (m[i] * U * U) + (b[i] * cr[i] - a[i] * cf[i])) /
                           iz[i];
        const double h = 0.5 * c1;
        const double wn = sqrt(wn2), fn = wn / two_pi, zeta = c1 / (2 * wn);
        disc[i] = h * h - wn2;
        o[OUT_FN][i] = wn2 > 0 ? fn : (double)NAN;
        o[OUT_ZETA][i] = wn2 > 0 ? zeta : (double)NAN;
    }
    if (damped)
        for (int i = 0; i < B; i++) {
            const double fd = sqrt(-disc[i]) / two_pi;
            o[OUT_FD][i] = disc[i] < 0 ? fd : 0.0;
        }
}

/* bicycle.c kcs_bicycle_gains(). */
INLINE void stage_gains(double (*restrict o)[B], const double *restrict cf, const double *restrict cr,
                        const double *restrict L, double U, const double *const *in)
{
    const double *restrict m = in[SL_M], *restrict a = in[SL_A], *restrict b = in[SL_B];
    for (int i = 0; i < B; i++) {
        const double k1 = m[i] * (b[i] * cr[i] - a[i] * cf[i]) / (L[i] * cf[i] * cr[i]);
        const double curv = 1.0 / (L[i] + k1 * U * U);
        o[OUT_CURV][i] = curv;
        o[OUT_YAW][i] = U * curv;
        o[OUT_AYG][i] = U * U * curv;
        o[OUT_BETA][i] = (b[i] - m[i] * a[i] * U * U / (L[i] * cr[i])) * curv;
    }
}

INLINE void set_fixed(block_ptrs *bp, const batch_inter *f, int geometry, int roll, int axle, int steer)
{
    if (geometry) {
        bp->L = f->L;
        bp->mf = f->mf;
        bp->mr = f->mr;
        bp->ff = f->ff;
        bp->fr = f->fr;
    }
    if (roll) {
        bp->kp = f->kp;
        bp->rst = f->rst;
        bp->lt[0] = f->lt[0];
        bp->lt[1] = f->lt[1];
    }
    for (int ax = 0; ax < 2; ax++)
        if (axle & (1 << ax)) {
            bp->inv[ax] = f->inv[ax];
            bp->tyre[ax] = f->tyre[ax];
            bp->cg[ax] = f->cg[ax];
            bp->st[ax] = f->st[ax];
            bp->cgam[ax] = f->cgam[ax];
            bp->c0[ax] = f->c0[ax];
        }
    if (steer) {
        bp->sc[0] = f->sc[0];
        bp->sc[1] = f->sc[1];
        bp->sst = f->sst;
    }
}

/* One pass over the block; fast: returns nonzero, having written nothing, unless every design
 * passes (stage_budget), and then writes the status KCS_OK. */
INLINE int block_pass(const batch_plan *p, const double *const *in, double *const *out, int *status,
                      size_t start, size_t count, const int fast)
{
    batch_inter loc;
    block_ptrs bp;
    /* Stages that depend on no free field read the plan's values. */
    set_fixed(&bp, &loc, 1, 1, 3, 1);
    set_fixed(&bp, &p->fixed, !p->run_geometry, !p->run_roll,
              (!p->run_axle[0]) | (!p->run_axle[1]) << 1, !p->run_steer);
    if (p->run_geometry)
        stage_geometry(&loc, in);
    if (p->run_roll)
        stage_roll(&loc, bp.L, bp.mf, bp.mr, p, in, fast);
    for (int ax = 0; ax < 2; ax++)
        if (p->run_axle[ax])
            stage_axle(&loc, ax, ax ? bp.mr : bp.mf, p, in);
    if (p->run_steer)
        stage_steer(&loc, p, in);
    double o[OUT_COUNT][B], st[B], ok[B], cf[B], cr[B];
    if (stage_budget(o, st, ok, cf, cr, &bp, p, in, fast))
        return 1;
    if (p->run_margins)
        stage_margins(o, cf, cr, bp.L, in);
    if (p->run_modes)
        stage_modes(o, cf, cr, bp.L, p->speed, p->run_damped, in);
    if (p->run_gains)
        stage_gains(o, cf, cr, bp.L, p->speed, in);
    for (size_t k = 0; k < p->nmetrics; k++) {
        const double *restrict x = o[p->metric_out[k]];
        const double scale = p->metric_scale[k], div = p->metric_div[k];
        double *restrict y = out[k] + start;
        /* Multiplying by 1.0 changes no value (not even -0): no branch, no select. Fast: every
         * ok is 1.0. */
        if (fast && div != 0.0)
            for (size_t i = 0; i < count; i++)
                y[i] = x[i] * scale / div;
        else if (fast)
            for (size_t i = 0; i < count; i++)
                y[i] = x[i] * scale;
        else if (div != 0.0)
            for (size_t i = 0; i < count; i++)
                y[i] = x[i] * scale / div * ok[i];
        else
            for (size_t i = 0; i < count; i++)
                y[i] = x[i] * scale * ok[i];
    }
    if (status)
        for (size_t i = 0; i < count; i++)
            status[start + i] = fast ? KCS_OK : (int)st[i];
    return 0;
}

INLINE void block_body(const batch_plan *p, const double *const *in, double *const *out, int *status,
                       size_t start, size_t count)
{
    if (!p->fast || block_pass(p, in, out, status, start, count, 1))
        block_pass(p, in, out, status, start, count, 0);
}

void kcs_batch__block_baseline(const batch_plan *p, const double *const *in, double *const *out,
                               int *status, size_t start, size_t count)
{
    block_body(p, in, out, status, start, count);
}

#ifdef KCS_BATCH_X86
__attribute__((target("avx2")))
void kcs_batch__block_avx2(const batch_plan *p, const double *const *in, double *const *out,
                           int *status, size_t start, size_t count)
{
    block_body(p, in, out, status, start, count);
}

__attribute__((target(KCS_BATCH_AVX512_TARGET)))
void kcs_batch__block_avx512(const batch_plan *p, const double *const *in, double *const *out,
                             int *status, size_t start, size_t count)
{
    block_body(p, in, out, status, start, count);
}
#endif

void kcs_batch__intermediates(batch_inter *w, const batch_plan *p, const double *const *in)
{
    stage_geometry(w, in);
    stage_roll(w, w->L, w->mf, w->mr, p, in, 0);
    stage_axle(w, 0, w->mf, p, in);
    stage_axle(w, 1, w->mr, p, in);
    stage_steer(w, p, in);
}
