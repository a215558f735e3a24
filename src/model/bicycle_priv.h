/* SPDX-License-Identifier: MIT */
/* kcsteer internal: the step response with explicit work bounds (for the unit tests), and
 * the mode derivation bicycle.c and bicycle_numeric.c share. */
#ifndef KCS_BICYCLE_PRIV_H
#define KCS_BICYCLE_PRIV_H

#include <stddef.h>

#include <kcsteer/bicycle.h>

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

/**
 * The stability, natural frequency, damping ratio and damped frequency of @p out from the
 * invariants of D(s) = s^2 + 2 zeta wn s + wn^2 (@p wn2, @p two_zeta_wn), its eigenvalues
 * and oscillatory flag already set: one derivation for the closed form and the numeric
 * eigen solve, so the two can only differ in the eigenvalues.
 */
void kcs_bicycle__derive_modes(kcs_modes *out, double wn2, double two_zeta_wn);

#endif
