/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the study engine's evaluation — apply a spec's free parameters to a working
 * copy of a design and evaluate the spec's targets, with one budget per design state.
 * Optimise, explore, sensitivity and the report all evaluate through it.
 *
 * The roll and steering statics a budget rests on (kcs_budget_state, budget.h) are solved
 * once for the whole run when none of the free parameters feeds them (K&C gradients and
 * tyre stiffnesses, as a tolerance study frees), and once per sample otherwise.
 */
#ifndef KCSTEER_STUDY_H
#define KCSTEER_STUDY_H

#include <stddef.h>

#include "common.h"
#include "design.h"
#include "error.h"
#include "spec.h"

/** An evaluator of one spec: a working copy of the base design and the solved states. */
typedef struct kcs_spec_evaluator kcs_spec_evaluator;

/**
 * A new evaluator of @p spec's targets on @p base (NULL: the spec's base design). The
 * spec and the base must outlive it. Free with kcs_spec_evaluator_free().
 *
 * @return KCS_OK; KCS_ENOMEM
 */
KCS_API int kcs_spec_evaluator_new(kcs_spec_evaluator **out, const kcs_spec *spec,
                                   const kcs_vehicle *base, kcs_error *err);

KCS_API void kcs_spec_evaluator_free(kcs_spec_evaluator *ev);

/**
 * Apply the free parameters @p x (spec->n_free values, SI; NULL: keep the values applied last, at first the base's) and
 * evaluate every target's metric into @p values (spec->n_targets; NaN where a metric fails
 * or does not exist). The free parameters stay applied until the next call.
 *
 * @param status  optional, spec->n_targets: each target's status (KCS_OK or the error code)
 * @param err     optional: the error of the first target, in the spec's order, that failed
 * @return the number of targets that failed (a value that is NaN without an error, such as
 *         the characteristic speed of an oversteering design, is not a failure)
 */
KCS_API size_t kcs_spec_eval(double *values, int *status, kcs_spec_evaluator *ev,
                             const double *x, kcs_error *err);

/**
 * As kcs_spec_eval(), and also each target's constrained quantity into @p q (optional,
 * spec->n_targets): the metric itself, or q = K/L for a speed target, which is finite and
 * smooth across neutral steer (kcs_spec_target_eval()). Speed targets' @p values are then
 * speeds, HUGE_VAL where the speed lies beyond every speed (the critical speed of an
 * understeering design).
 */
KCS_API size_t kcs_spec_eval_targets(double *q, double *values, int *status,
                                     kcs_spec_evaluator *ev, const double *x, kcs_error *err);

/** The working model: the base with the last free parameters applied (borrowed). */
KCS_API const kcs_vehicle *kcs_spec_evaluator_vehicle(const kcs_spec_evaluator *ev);

#endif /* KCSTEER_STUDY_H */
