/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: identify the understeer gradient K and the cornering compliances Df, Dr from
 * steady-state vehicle tests (ISO 4138 constant radius, constant speed / slow ramp steer,
 * constant steering-wheel angle). docs/identify.md describes the file format and the
 * method; in short, in ISO 8855 signs (left turn: steering-wheel angle, yaw rate, ay and
 * the low-speed sideslip positive) and small angles:
 *
 *   steady-state ay      A = U r                       (not the body-fixed accelerometer)
 *   understeer           delta_sw/N - L r/U = K A + c  (one form for all three methods:
 *                        constant radius dd/dA = K, constant speed dd/dA - L/U^2 = K,
 *                        constant steer -L d(1/R)/dA = K)
 *   rear compliance      beta - (b + x_s) r/U = -Dr A + c,   Df = K + Dr
 *                        (x_s: the sideslip sensor's distance ahead of the CG)
 *
 * Every channel is low-passed with the same zero-phase filter; the quasi-steady samples
 * (away from the filter's edges, |ay_measured - U r| within tolerance, speed or steer or
 * radius held as the method says) inside the fit window |A| <= window are fitted by least
 * squares with an intercept, which removes sensor offsets and fits left and right turns
 * jointly. The 95 % interval is Student's t times the slope's standard error inflated by
 * the residuals' integrated autocorrelation time (the filter correlates the noise).
 */
#ifndef KCSTEER_IDENTIFY_H
#define KCSTEER_IDENTIFY_H

#include <stddef.h>

#include "budget.h"
#include "common.h"
#include "error.h"
#include "sweep.h"

/** The ISO 4138 method of a test: kcs_sweep_test of sweep.h (the same three procedures). */
typedef kcs_sweep_test kcs_test_method;

/** No method given (the file's `# method:` line decides). */
#define KCS_TEST_METHOD_UNKNOWN ((kcs_test_method)-1)

/** "constant_radius", "constant_speed", "constant_steer"; static storage. */
KCS_API const char *kcs_test_method_name(kcs_test_method m);

#define KCS_IDENTIFY_OPTIONS_VERSION 1

/** Options of kcs_identify_load_file(). Start from KCS_IDENTIFY_OPTIONS_INIT. */
typedef struct kcs_identify_options {
    int version;            ///< KCS_IDENTIFY_OPTIONS_VERSION
    kcs_test_method method; ///< UNKNOWN: from the file's `# method:` line
    double cutoff_hz;       ///< zero-phase low-pass cut-off; default 2 Hz
    double window_mps2;     ///< fit window |A| <= window; default 0.3 g
    double wheelbase_m;     ///< used when the file has no `# wheelbase:`; NaN = none
    double cg_to_rear_axle_m; ///< used when the file has no `# cg_to_rear_axle:`; NaN = none
    double steering_ratio;  ///< used when the file has no `# steering_ratio:`; NaN = none
} kcs_identify_options;

#define KCS_IDENTIFY_OPTIONS_INIT {KCS_IDENTIFY_OPTIONS_VERSION, KCS_TEST_METHOD_UNKNOWN, 2.0, \
                                   0.3 * 9.80665, (double)NAN, (double)NAN, (double)NAN}

/** A fitted gradient with its 95 % confidence half-width (NaN when not identified). */
typedef struct kcs_fit_value {
    double value;
    double ci95;            ///< half-width of the 95 % interval, same unit
} kcs_fit_value;

/** What kcs_identify_load_file() found. Angles rad, SI throughout. */
typedef struct kcs_identify_result {
    kcs_test_method method;
    double wheelbase_m, cg_to_rear_axle_m, steering_ratio; ///< as used (file, else options)
    double sensor_ahead_m;            ///< sideslip sensor ahead of the CG
    double cutoff_hz, window_mps2;
    double sample_rate_hz;
    size_t rows;                      ///< data rows read
    size_t quasi_steady;              ///< quasi-steady samples (all of |A|)
    size_t fitted;                    ///< quasi-steady samples inside the window
    double speed_mean_mps;            ///< mean speed of the fitted samples
    double ay_max_mps2;               ///< largest quasi-steady |A|
    kcs_fit_value k_rad_per_mps2;     ///< understeer gradient K
    kcs_fit_value swa_gradient_rad_per_mps2; ///< d(delta_sw)/dA (constant speed and radius; NaN for constant steer)
    double steering_sensitivity_per_rad; ///< (dA/d(delta_sw))/g, constant speed only (else NaN): 1/(g rad)
    int has_sideslip;
    kcs_fit_value dr_rad_per_mps2;    ///< rear compliance Dr (NaN without sideslip)
    kcs_fit_value df_rad_per_mps2;    ///< Df = K + Dr (interval from both, as independent)
    double residual_rms_rad;          ///< rms residual of the K fit (road-wheel angle)
    double autocorrelation_time;      ///< the inflation factor^2 applied to the standard error
    double linear_range_mps2;         ///< |A| where the fit departs; NaN = not within the data
    double max_swa_rad;               ///< largest |delta_sw| in the file
} kcs_identify_result;

/**
 * Fill the fallbacks of @p opts from the design a test is correlated with: its wheelbase,
 * its CG-to-rear-axle distance and its overall steering ratio (left NaN when the design
 * gives none). The other options are left as they are.
 */
KCS_API void kcs_identify_options_from_vehicle(kcs_identify_options *opts, const kcs_vehicle *v);

/**
 * Read a test file (CSV, docs/identify.md), filter it, keep the quasi-steady samples and fit.
 *
 * @param[out] out   the result
 * @param[in]  path  the CSV file (borrowed; err->where.file points to it)
 * @param[in]  opts  options, or NULL for KCS_IDENTIFY_OPTIONS_INIT
 * @param[out] err   optional: the first problem, located at FILE:LINE:COL
 * @return KCS_OK; KCS_EIO (cannot read); KCS_ESCHEMA (header, columns, units, metadata,
 *         method); KCS_ERANGE (a cell not a finite number, time not increasing, too few
 *         quasi-steady points); KCS_ENOMEM
 */
KCS_API int kcs_identify_load_file(kcs_identify_result *out, const char *path,
                                   const kcs_identify_options *opts, kcs_error *err);

/** As kcs_identify_load_file() for a memory buffer @p buf of @p len bytes named @p name. */
KCS_API int kcs_identify_parse(kcs_identify_result *out, const char *buf, size_t len,
                               const char *name, const kcs_identify_options *opts,
                               kcs_error *err);

/** The budget rows a correlation may move (one axle's rows, then the other's). */
#define KCS_CORRELATION_MAX_ROWS (2 * KCS_ROW_COUNT)

/** One budget row's change in a correlation. */
typedef struct kcs_correlation_row {
    int rear;                 ///< 0 front, 1 rear
    kcs_budget_row row;
    double model_rad_per_mps2;   ///< the row in the model's budget
    double change_rad_per_mps2;  ///< the change the test asks for
} kcs_correlation_row;

/** Result of kcs_identify_correlate(). */
typedef struct kcs_correlation {
    int uses_sideslip;        ///< 1: matched Df and Dr; 0: matched K only
    double k_model, df_model, dr_model;   ///< rad/(m/s^2)
    double k_test, df_test, dr_test;      ///< rad/(m/s^2); Df, Dr NaN without sideslip
    size_t n;                 ///< rows that may move (non-zero in the model)
    kcs_correlation_row rows[KCS_CORRELATION_MAX_ROWS]; ///< sorted by |relative change|, largest first
    double objective;         ///< sum (change/model)^2 at the optimum
    const char *solver_status; ///< Ipopt's status name; static
} kcs_correlation;

/**
 * The least relative change of the model's non-zero budget rows that matches the test:
 *
 *   min sum_i (d_i / row_i)^2  s.t.  sum_front d = Df_test - Df_model,
 *                                    sum_rear  d = Dr_test - Dr_model   (with sideslip)
 *   or                               sum_front d - sum_rear d = K_test - K_model  (without)
 *
 * solved through the same Ipopt layer as optimise (kcs_optim_nlp_run()). A row the design
 * does not model (zero) is not moved. Not thread-safe (Ipopt).
 *
 * @return KCS_OK; KCS_EINFEASIBLE (no row of a needed axle may move); an Ipopt failure
 */
KCS_API int kcs_identify_correlate(kcs_correlation *out, const kcs_budget *model,
                                   const kcs_identify_result *test, kcs_error *err);

#endif /* KCSTEER_IDENTIFY_H */
