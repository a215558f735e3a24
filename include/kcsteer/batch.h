/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: batch evaluation of the linear budget and the 2-DOF metrics for many
 * parameter vectors at once (docs/batch.md).
 *
 * A plan fixes a base vehicle, the free fields (design paths, as kcs_vehicle_field_lookup())
 * and the metrics (as kcs_metric_lookup()). Everything that does not depend on a free
 * field is computed once, when the plan is made: K&C table slopes, the steering
 * compliance, and whichever of the axle loads, roll gradient and axle stiffnesses the free
 * fields leave fixed. kcs_batch_eval() then takes one array per free field and writes one
 * array per metric (structure of arrays), blocks of designs at a time, vectorised.
 *
 * Each value equals what kcs_metric_eval() gives for the base vehicle with the free
 * fields set (the same operations in the same order: bit-identical in practice, tested
 * to 1e-12 relative), including NaN for a metric that does not exist (the critical speed
 * of an understeering design, ...). A design the scalar path refuses (a body that would
 * roll over with no roll gradient given, a cornering compliance or stiffness that is not
 * positive or not finite, an unloaded wheel, a non-finite axle force, roll or steering
 * result) gets its kcs_status in @c status and NaN in every metric.
 *
 * The batch path covers the budget at the reference lateral acceleration 0 (the linear
 * budget) and the budget, mode and gain metrics; kcs_batch_create() refuses, with a message
 * naming the field or metric, what it does not cover (a free field that needs a per-design
 * roll-stiffness or steering-system solve, the on-centre metrics, ay > 0): use
 * kcs_metric_eval() for those.
 */
#ifndef KCSTEER_BATCH_H
#define KCSTEER_BATCH_H

#include <stddef.h>

#include "common.h"
#include "design.h"
#include "error.h"
#include "metrics.h"

/** Instruction sets of the kernel. */
typedef enum kcs_batch_isa {
    KCS_BATCH_ISA_AUTO = 0,   ///< the widest this CPU runs (chosen at kcs_batch_create())
    KCS_BATCH_ISA_BASELINE,   ///< the build's baseline (SSE2 on x86-64): runs everywhere
    KCS_BATCH_ISA_AVX2,       ///< 256-bit vectors (x86-64 only)
    KCS_BATCH_ISA_AVX512,     ///< 512-bit vectors, AVX-512 F/DQ/VL (x86-64 only)
} kcs_batch_isa;

/** Name of @p isa ("baseline", "avx2", "avx512", "auto"); static storage. */
KCS_API const char *kcs_batch_isa_name(kcs_batch_isa isa);

/** 1 when this build and CPU can run @p isa (AUTO and BASELINE always). */
KCS_API int kcs_batch_isa_supported(kcs_batch_isa isa);

/** A batch plan. Opaque; read-only during kcs_batch_eval(), so threads may share one. */
typedef struct kcs_batch kcs_batch;

/**
 * Make a plan.
 *
 * @param[out] out      the plan, or NULL on failure; free with kcs_batch_free()
 * @param[in]  base     the vehicle the free fields vary (copied: it may be freed after)
 * @param[in]  fields   @p nfields design paths ("front.roll_steer"); no repeats; may be 0
 * @param[in]  metrics  @p nmetrics metrics from kcs_metric_lookup() / kcs_metric_at()
 * @param[in]  args     NULL for the defaults; ay_mps2 must be 0
 * @param[out] err      optional
 * @return KCS_OK; KCS_EINVAL (an unknown or repeated field, a field or metric the batch
 *         path does not cover, ay > 0, a bad speed, a steering-wheel metric without
 *         a steering ratio, given or derived: kcs_steering_ratio()); KCS_ENOMEM
 */
KCS_API int kcs_batch_create(kcs_batch **out, const kcs_vehicle *base,
                             const char *const *fields, size_t nfields,
                             const kcs_metric *const *metrics, size_t nmetrics,
                             const kcs_metric_args *args, kcs_error *err);

/** Release a plan; NULL is a no-op. */
KCS_API void kcs_batch_free(kcs_batch *b);

/**
 * Choose the kernel's instruction set (the default is KCS_BATCH_ISA_AUTO). The results do
 * not depend on it.
 *
 * @return KCS_OK, or KCS_EINVAL when this build or CPU cannot run @p isa
 */
KCS_API int kcs_batch_set_isa(kcs_batch *b, kcs_batch_isa isa, kcs_error *err);

/** The instruction set kcs_batch_eval() uses (never AUTO). */
KCS_API kcs_batch_isa kcs_batch_get_isa(const kcs_batch *b);

/**
 * Evaluate @p n designs.
 *
 * @param[out] out    one array of @p n values per metric, in the plan's metric order,
 *                    in the unit of the metric's name; NaN where the metric does not
 *                    exist or the design failed
 * @param[out] status optional: @p n kcs_status codes, KCS_OK or the code the scalar
 *                    path returns for that design (KCS_ERANGE, KCS_EINVAL)
 * @param[in]  b      the plan
 * @param[in]  in     one array of @p n values per free field, in the plan's field order,
 *                    SI (as kcs_vehicle_field_set()); no range check
 * @param[in]  n      number of designs; 0 is allowed
 * @param[out] err    optional
 * @return KCS_OK (a failed design is not an error of the call); KCS_EINVAL for NULL
 *         arrays where @p n > 0
 */
KCS_API int kcs_batch_eval(double *const *out, int *status, const kcs_batch *b,
                           const double *const *in, size_t n, kcs_error *err);

#endif /* KCSTEER_BATCH_H */
