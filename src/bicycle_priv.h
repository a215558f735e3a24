/* SPDX-License-Identifier: MIT */
/* kcsteer internal: the step response with explicit work bounds (for the unit tests). */
#ifndef KCS_BICYCLE_PRIV_H
#define KCS_BICYCLE_PRIV_H

#include <gsl/gsl_odeiv2.h>

#include <kcsteer/bicycle.h>

/**
 * gsl_odeiv2_driver_apply() from *t to @p t1 (> *t) with a least step: fails with
 * GSL_ENOPROG when an accepted step that does not end at t1 is shorter than @p hmin.
 * (The driver's own hmin does not fail: it clamps the step and accepts its error.)
 * The step-count bound is the caller's, in its right-hand side.
 */
int kcs_bicycle__ode_advance(gsl_odeiv2_driver *d, double *t, double t1, double y[],
                             double hmin);

/**
 * kcs_bicycle_step_response() held to at most @p max_evaluations right-hand-side
 * evaluations (0: the default budget, proportional to the samples and to t_end over the
 * fastest mode's time constant) and to steps of at least @p min_step_s (0: the default,
 * 1e-9 of the shorter of dt and that time constant). Either bound, when hit, fails with
 * KCS_ENOCONVERGE; the stop flag (kcs_stop_flag_set) with KCS_EINTR.
 */
int kcs_bicycle__step_response_bounded(kcs_step_result *out, const kcs_bicycle *v,
                                       double speed_mps, double steer_rad, double t_end_s,
                                       double dt_s, double *t_s, double *yaw_rate_radps,
                                       double *lateral_acceleration_mps2, double *sideslip_rad,
                                       size_t capacity, size_t max_evaluations,
                                       double min_step_s, kcs_error *err);

#endif
