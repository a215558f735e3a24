/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: a generic smooth nonlinear-programming layer over Ipopt.
 *
 *     minimise f(x)  over x in R^n
 *     subject to  g_lower <= g(x) <= g_upper   (m constraints, a range each)
 *                 x_lower <= x    <= x_upper
 *
 * f and g come from caller callbacks. Exact first derivatives are optional: without
 * them the wrapper differentiates f and g by finite differences. The Hessian of the
 * Lagrangian is always Ipopt's limited-memory quasi-Newton (L-BFGS) approximation.
 * No Ipopt type appears here; the backend is src/study/optim_ipopt.c. docs/optimiser.md
 * describes the options, the status meanings and the process rule below.
 *
 * NOT THREAD-SAFE: Debian's Ipopt 3.11 + sequential MUMPS keep Fortran module
 * globals, so two solves running at the same time in one process crash. Run one
 * solve at a time per process; parallel runs use worker processes (fork()).
 */
#ifndef KCSTEER_OPTIM_H
#define KCSTEER_OPTIM_H

#include <signal.h>
#include <stddef.h>

#include "common.h"
#include "error.h"

/**
 * Caller callbacks. Each returns KCS_OK, or a negative kcs_status to report an
 * evaluation failure. The wrapper also treats a non-finite output as a failure.
 * Ipopt may recover from a failure: it shortens the step and tries again.
 * Callbacks are only ever called with x_lower <= x <= x_upper.
 */
typedef struct kcs_optim_callbacks {
    /** Objective: *obj = f(x). Required. */
    int (*f)(const double *x, double *obj, void *payload);
    /** Constraints: gx[0..m-1] = g(x). Required when m > 0. */
    int (*g)(const double *x, double *gx, void *payload);
    /** Optional gradient: grad[i] = df/dx_i. NULL: finite differences. */
    int (*grad_f)(const double *x, double *grad, void *payload);
    /** Optional dense Jacobian, row-major m x n: jac[j*n + i] = dg_j/dx_i.
     *  NULL: finite differences. */
    int (*jac_g)(const double *x, double *jac, void *payload);
} kcs_optim_callbacks;

/**
 * A problem description, all borrowed: every array must stay valid for the call to
 * kcs_optim_nlp_run() only. The wrapper does not keep any pointer after it returns.
 *
 * A bound of -HUGE_VAL / +HUGE_VAL (or anything with magnitude >= 1e19, Ipopt's
 * infinity) means "no bound". x_lower[i] == x_upper[i] fixes a variable, and
 * g_lower[j] == g_upper[j] makes an equality.
 *
 * Finite-difference step for variable i:
 *     h_i = cbrt(DBL_EPSILON) * max(|x_i|, x_typical[i])       (about 6.1e-6 relative)
 * The derivative is the central difference (F(x + h e_i) - F(x - h e_i)) / 2h. When
 * x_i +/- h_i would leave [x_lower, x_upper], it becomes the one-sided second-order
 * difference (-3 F(x) + 4 F(x + s h e_i) - F(x + 2 s h e_i)) / (2 s h), with s = +1
 * at a lower bound and -1 at an upper bound. When the bounds are closer together
 * than 2 h_i, the step shrinks to fit. Both formulas have O(h^2) error.
 */
typedef struct kcs_optim_nlp {
    size_t n;                 ///< number of variables, >= 1
    size_t m;                 ///< number of constraints, >= 0; n * m must fit in an int
    const double *x_lower;    ///< [n] lower bounds
    const double *x_upper;    ///< [n] upper bounds, >= x_lower
    const double *x_start;    ///< [n] finite start point (Ipopt pushes it inside the bounds)
    const double *x_typical;  ///< [n] typical magnitudes (> 0, units of x_i) that set the
                              ///< finite-difference step near x_i = 0; NULL means 1 for all
    const double *g_lower;    ///< [m] constraint lower bounds (NULL allowed when m == 0)
    const double *g_upper;    ///< [m] constraint upper bounds (NULL allowed when m == 0)
    kcs_optim_callbacks cb;   ///< evaluation callbacks
    void *payload;            ///< passed unchanged to every callback
    const double *x_scale;    ///< [n] optional variable scales (> 0, finite, units of x): Ipopt
                              ///< then works on y = (x - o)/x_scale, o = x_lower when finite and
                              ///< x_start is within 1e3 scales of it, else o = x_start, whatever
                              ///< the bounds (a y bound of magnitude >= 1e19 is no bound; the
                              ///< bound on x still holds). Overrides scale_bounds. NULL: as
                              ///< scale_bounds says
} kcs_optim_nlp;

/** Current version of kcs_optim_options; set by KCS_OPTIM_OPTIONS_INIT. */
#define KCS_OPTIM_OPTIONS_VERSION 1

/** Solver options. Start from KCS_OPTIM_OPTIONS_INIT and change fields. */
typedef struct kcs_optim_options {
    int version;          ///< KCS_OPTIM_OPTIONS_VERSION
    double tol;           ///< Ipopt `tol`: convergence tolerance of the scaled NLP error; 1e-8
    int max_iter;         ///< Ipopt `max_iter`, >= 0; 200
    int scale_bounds;     ///< 1: each variable with two finite, distinct bounds is mapped
                          ///< to [0, 1] (x = lower + (upper - lower) y) before Ipopt sees it.
                          ///< Results are reported in x. Default 1
    int progress;         ///< 1: print "iteration, objective, infeasibility" to stderr
                          ///< after every Ipopt iteration. Default 0
    int derivative_test;  ///< 1: run Ipopt's first-order derivative checker at the
                          ///< start point, echo its report to stderr and store the error
                          ///< count in kcs_optim_result.derivative_errors. The report is
                          ///< in Ipopt's variables: 0-based indices, and with scale_bounds
                          ///< derivatives by y (times the bound width). Default 0
    const volatile sig_atomic_t *stop; ///< optional: when *stop becomes non-zero (a signal handler
                          ///< sets it) the solve ends after the current iteration with
                          ///< User_Requested_Stop and the last iterate. Default NULL
} kcs_optim_options;

/** Default options. */
#define KCS_OPTIM_OPTIONS_INIT { KCS_OPTIM_OPTIONS_VERSION, 1e-8, 200, 1, 0, 0, NULL }

/** backend_status when Ipopt was not run (invalid arguments, out of memory). */
#define KCS_OPTIM_BACKEND_NONE (-1000)

/** One entry of the iteration history, as Ipopt reports it to its intermediate callback. */
typedef struct kcs_optim_iter {
    double objective;           ///< f at the iterate (unscaled)
    double infeasibility;       ///< inf_pr: max-norm constraint violation
    double dual_infeasibility;  ///< inf_du: max-norm of the scaled Lagrangian gradient
    int restoration;            ///< 1 during Ipopt's feasibility-restoration phase
} kcs_optim_iter;

/**
 * What a solve produced. Caller-allocated: start from KCS_OPTIM_RESULT_INIT (or
 * kcs_optim_result_init()), then pass to kcs_optim_nlp_run(), then release the
 * arrays with kcs_optim_result_dispose(). kcs_optim_nlp_run() disposes old contents
 * first, so one result can be reused.
 *
 * x and the multipliers are a solution only when status is KCS_OK. After
 * KCS_ENOCONVERGE or KCS_EINFEASIBLE they hold Ipopt's last iterate, for diagnosis.
 * After an evaluation failure (KCS_ENUMERIC or a callback's code) or a failure
 * before the solve, the arrays may be NULL. Do not use them.
 */
typedef struct kcs_optim_result {
    int status;                      ///< kcs_status, the same as the return value
    int backend_status;              ///< Ipopt's ApplicationReturnStatus, or
                                     ///< KCS_OPTIM_BACKEND_NONE
    const char *backend_status_name; ///< "Solve_Succeeded", ...; static, never NULL
    const char *message;             ///< plain English meaning of backend_status; static
    int acceptable_only;             ///< 1 if Ipopt met only its looser "acceptable"
                                     ///< tolerances (status is still KCS_OK)
    size_t iterations;               ///< Ipopt iterations performed
    double objective;                ///< f(x) at the final point
    size_t n;                        ///< length of x, mult_x_lower, mult_x_upper
    size_t m;                        ///< length of g, mult_g
    double *x;                       ///< [n] final point, within the bounds
    double *g;                       ///< [m] g(x) at the final point
    double *mult_g;                  ///< [m] constraint multipliers lambda (Ipopt sign:
                                     ///< grad f + J^T lambda - z_L + z_U = 0)
    double *mult_x_lower;            ///< [n] lower-bound multipliers z_L >= 0
    double *mult_x_upper;            ///< [n] upper-bound multipliers z_U >= 0
    kcs_optim_iter *history;         ///< [history_len] entry k is iteration k; entry 0
                                     ///< is the start point
    size_t history_len;              ///< iterations + 1 once Ipopt has started; 0 before
                                     ///< that and when the arrays are NULL (see above)
    int derivative_errors;           ///< entries flagged by the derivative checker; -1 if
                                     ///< it was not run
    size_t eval_failures;            ///< callback calls that failed or gave non-finite
                                     ///< values (Ipopt may have recovered)
    size_t f_evals;                  ///< calls of cb.f, finite differences included
    size_t g_evals;                  ///< calls of cb.g, finite differences included
} kcs_optim_result;

/** Static initialiser of an empty result. */
#define KCS_OPTIM_RESULT_INIT { 0, KCS_OPTIM_BACKEND_NONE, "not run", "the solver was not run", \
                                0, 0, 0.0, 0, 0, NULL, NULL, NULL, NULL, NULL, NULL, 0, -1,   \
                                0, 0, 0 }

/** Set @p r to an empty result (the same as KCS_OPTIM_RESULT_INIT). */
KCS_API void kcs_optim_result_init(kcs_optim_result *r);

/**
 * Free the arrays of @p r and reset it to empty. The struct itself stays the
 * caller's. NULL-safe, and safe to call twice.
 */
KCS_API void kcs_optim_result_dispose(kcs_optim_result *r);

/**
 * Solve @p nlp with Ipopt.
 *
 * Ipopt options are always set explicitly: print_level 0, sb yes (no banner),
 * option_file_name "" (a stray ./ipopt.opt is ignored), linear_solver mumps,
 * hessian_approximation limited-memory, mu_strategy adaptive, tol, max_iter. Nothing
 * is written to stdout.
 *
 * Not thread-safe. At most one solve may run in a process at a time (see above).
 *
 * @param[out] out  the result (initialised by the caller); its arrays are allocated
 *                  here, and the caller frees them with kcs_optim_result_dispose()
 * @param[in]  nlp  the problem; borrowed for the duration of the call
 * @param[in]  opts options, or NULL for KCS_OPTIM_OPTIONS_INIT; borrowed
 * @param[out] err  optional: the first error, with Ipopt's status in backend_status
 * @return KCS_OK            converged (check out->acceptable_only);
 *         KCS_ENOCONVERGE   iteration or CPU limit, step too small, restoration failed;
 *         KCS_EINFEASIBLE   Ipopt found the constraints locally infeasible;
 *         KCS_ENUMERIC      a callback gave a non-finite value and Ipopt could not
 *                           recover (err says which callback, and where);
 *         a callback's own negative code, when that callback's failure stopped the solve;
 *         KCS_EINVAL        invalid problem or options (err names the field);
 *         KCS_ENOMEM        allocation failed (here or in Ipopt);
 *         KCS_EIO           the derivative checker's temporary file failed;
 *         KCS_ERROR         any other Ipopt failure (see out->backend_status)
 */
KCS_API int kcs_optim_nlp_run(kcs_optim_result *out, const kcs_optim_nlp *nlp,
                              const kcs_optim_options *opts, kcs_error *err);

#endif /* KCSTEER_OPTIM_H */
