/* SPDX-License-Identifier: MIT */
/* kcsteer: what target.c shares with the screening of multi-start points (target_screen.c). */
#ifndef KCS_TARGET_PRIV_H
#define KCS_TARGET_PRIV_H

#include <signal.h>
#include <stddef.h>

#include <kcsteer/study.h>
#include <kcsteer/target.h>

/** A free parameter's scale (target.h): its bound span, capped at 100 magnitudes. */
double kcs_target__param_scale(const kcs_spec_param *p);

/** A target's scale (target.h), from the base design's constrained quantity. */
double kcs_target__target_scale(const kcs_spec_target *t, double base_q);

/** How far @p q lies outside the target's [q_min, q_max]; 0 inside. */
double kcs_target__excess(const kcs_spec_target *t, double q);

/**
 * The screening merit of @p count points (row-major, spec->n_free each): the least change
 * sum ((x - base)/pscale)^2 plus the scaled violation sum excess_j / tscale_j, HUGE_VAL
 * where a target cannot be evaluated. The batch path (kcs_batch_eval()) where @p path
 * allows and the spec's fields and metrics do, kcs_spec_eval_targets() on @p ev otherwise.
 * @p batched says which was used. Once @p stop (optional) is set, the points left to
 * evaluate one by one get HUGE_VAL.
 */
int kcs_target__merits(double *merit, int *batched, const kcs_spec *spec, kcs_spec_evaluator *ev,
                       const double *pscale, const double *tscale, const double *x, size_t count,
                       kcs_target_screen_path path, const volatile sig_atomic_t *stop,
                       kcs_error *err);

/**
 * The starts a multi-start run solves: the base (index 0) and the @p keep - 1 Sobol points
 * of lowest @p merit (ties: the lower index), in ascending index order into @p sel
 * (@p keep entries). @return how many (keep, at most count), or 0 out of memory.
 */
size_t kcs_target__select(size_t *sel, const double *merit, size_t count, size_t keep);

#endif
