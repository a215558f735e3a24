/* SPDX-License-Identifier: MIT */
/* kcsteer internal: evaluating several metrics of one vehicle with shared computations. */
#ifndef KCS_METRICS_PRIV_H
#define KCS_METRICS_PRIV_H

#include <stddef.h>

#include <kcsteer/budget.h>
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

/**
 * As kcs_metric__eval_set(), with each metric's status in @p status (optional; KCS_OK or
 * an error code) and the budget on the solved state @p st (optional: NULL solves it here;
 * else made for @p args' ay and speed, the speed 0 read as KCS_REFERENCE_SPEED_MPS).
 */
size_t kcs_metric__eval_state(double *out, int *status, const kcs_metric *const *ms, size_t n,
                              const kcs_vehicle *v, const kcs_metric_args *args,
                              const kcs_budget_state *st, kcs_error *err);

/** 1 if @p m is a metric of the registry (listed or a budget row), else 0. */
int kcs_metric__known(const kcs_metric *m);

#endif
