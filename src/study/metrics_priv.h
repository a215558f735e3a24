/* SPDX-License-Identifier: MIT */
/* kcsteer internal: evaluating several metrics of one vehicle with shared computations. */
#ifndef KCS_METRICS_PRIV_H
#define KCS_METRICS_PRIV_H

#include <stddef.h>

#include <kcsteer/metrics.h>

/**
 * Evaluate the @p n metrics @p ms of @p v into @p out, computing the budget, the 2-DOF
 * model and the quasi-static on-centre metrics at most once each. Each value equals what
 * kcs_metric_eval() returns for that metric; a metric whose evaluation fails is NaN and
 * the others are still filled.
 *
 * @return the number of metrics that failed (0: every value is what kcs_metric_eval()
 *         would give with KCS_OK, NaN included where a metric does not exist); the
 *         first failure is in @p err (optional)
 */
size_t kcs_metric__eval_set(double *out, const kcs_metric *const *ms, size_t n,
                            const kcs_vehicle *v, const kcs_metric_args *args, kcs_error *err);

#endif
