/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: measured K&C (kinematics and compliance) rig data — CSV files of rig tests,
 * gradients fitted the way rig reports do, and the sign conversion from the rig's
 * convention to kcsteer's. The file layout, channels, units and signs are documented in
 * docs/kc-data.md.
 *
 * Rig convention (the columns): toe-in positive on each wheel, camber top-out positive
 * (relative to the body), body roll positive with the right wheel in jounce (as in a left
 * turn), wheel travel positive in jounce, lateral force and aligning torque ISO (+y left,
 * +z up) at the left wheel; in the parallel tests the right wheel has the same force, in the
 * opposed tests the opposite one. kcsteer convention (the design keys): steer positive OUT
 * OF THE TURN, camber relative to the ground positive leaning toward the outside of the
 * turn, per wheel, parallel load case (docs/conventions.md).
 */
#ifndef KCSTEER_KCDATA_H
#define KCSTEER_KCDATA_H

#include <stddef.h>

#include "common.h"
#include "error.h"

/** The standard rig tests; the test names a file or its `test` column uses. */
typedef enum kcs_kc_test {
    KCS_KC_BUMP = 0,              ///< "bump" (also "heave", "bounce"): input wheel_travel
    KCS_KC_ROLL = 1,              ///< "roll": input body_roll
    KCS_KC_LATERAL_PARALLEL = 2,  ///< "lateral_parallel": input lateral_force, same at both wheels
    KCS_KC_LATERAL_OPPOSED = 3,   ///< "lateral_opposed": left +F, right -F
    KCS_KC_ALIGNING_PARALLEL = 4, ///< "aligning_parallel": input aligning_torque, same at both
    KCS_KC_ALIGNING_OPPOSED = 5,  ///< "aligning_opposed": left +M, right -M
    KCS_KC_TEST_COUNT = 6,
} kcs_kc_test;

/** The measured wheel quantity of a channel. */
typedef enum kcs_kc_quantity {
    KCS_KC_TOE = 0,            ///< toe_left, toe_right: toe-in positive, angle
    KCS_KC_CAMBER = 1,         ///< camber_left, camber_right: top out positive, to the body
    KCS_KC_LATERAL_DISP = 2,   ///< lateral_displacement_left/right: wheel centre along +y, length
} kcs_kc_quantity;

/** The wheel of a channel. */
typedef enum kcs_kc_side { KCS_KC_LEFT = 0, KCS_KC_RIGHT = 1 } kcs_kc_side;

/**
 * Convert a rig gradient (channel per input, SI: rad/rad, rad/m, rad/N, rad/(N*m), m/N) of
 * one wheel to kcsteer's convention: roll steer and roll camber (ground) per roll angle,
 * lateral-force and aligning-torque steer and camber out of the turn, lateral compliance.
 * The bump test has no kcsteer key: its gradients stay in the rig convention (toe-in per
 * jounce). docs/kc-data.md tables every case.
 *
 * @return KCS_OK, or KCS_EINVAL for a combination with no meaning (out untouched)
 */
KCS_API int kcs_kc_to_kcsteer(double *out, kcs_kc_test test, kcs_kc_quantity q, kcs_kc_side side,
                              double rig_gradient);

/** The inverse of kcs_kc_to_kcsteer(): the rig gradient of one wheel for a kcsteer value. */
KCS_API int kcs_kc_to_rig(double *out, kcs_kc_test test, kcs_kc_quantity q, kcs_kc_side side,
                          double kcsteer_value);

/** The standard name of a test ("roll"); NULL when out of range. */
KCS_API const char *kcs_kc_test_name(kcs_kc_test test);

/** The input channel of a test ("body_roll"). */
KCS_API const char *kcs_kc_test_input(kcs_kc_test test);

/** The default fit window (half-width around the design position, SI) of a test:
 *  20 mm, 1 deg, 1 kN, 100 N*m. */
KCS_API double kcs_kc_default_window(kcs_kc_test test);

/** A loaded K&C CSV file: its tests and columns (SI). Opaque. */
typedef struct kcs_kcdata kcs_kcdata;

/**
 * Read a K&C CSV file (docs/kc-data.md): `#` comment lines (`# test: NAME` names the test
 * of a one-test file), a header of channels with unit suffixes (`toe_left_deg`), an
 * optional `test` column, numeric rows.
 *
 * @param[out] err the first problem, located FILE:LINE:COL (@p path is borrowed into it)
 * @return KCS_OK, KCS_EIO, KCS_ESCHEMA (layout, units, cells), KCS_ENOMEM
 */
KCS_API int kcs_kcdata_load_file(kcs_kcdata **out, const char *path, kcs_error *err);

/** As kcs_kcdata_load_file() for a buffer; @p name (borrowed) is used in locations. */
KCS_API int kcs_kcdata_parse(kcs_kcdata **out, const char *buf, size_t len, const char *name,
                             kcs_error *err);

/** Release; NULL is a no-op. */
KCS_API void kcs_kcdata_free(kcs_kcdata *d);

/** Number of tests in the file, and test @p i's kind and name (as written). */
KCS_API size_t kcs_kcdata_test_count(const kcs_kcdata *d);
KCS_API kcs_kc_test kcs_kcdata_test_kind(const kcs_kcdata *d, size_t i);
KCS_API const char *kcs_kcdata_test_label(const kcs_kcdata *d, size_t i);

/** Rows of the file (all tests). */
KCS_API size_t kcs_kcdata_row_count(const kcs_kcdata *d);

/**
 * Index of the test named @p name (a standard name or alias), or (size_t)-1. A file of one
 * test matches any name of that test's kind.
 */
KCS_API size_t kcs_kcdata_find_test(const kcs_kcdata *d, const char *name);

/**
 * 1 when test @p test has the channel @p channel ("toe_left", "front_toe_left"): a column
 * of that name, with any unit.
 */
KCS_API int kcs_kcdata_has_channel(const kcs_kcdata *d, const char *channel);

/** A fitted gradient of one channel of one test, rig convention, SI. */
typedef struct kcs_kc_fit {
    double slope;          ///< mean of the up- and down-stroke slopes (channel per input)
    double slope_up, slope_down; ///< each stroke's least-squares slope; NAN when absent
    double intercept;      ///< mean value at the design position (input 0)
    double residual;       ///< RMS of the points about their stroke's line, channel SI
    double hysteresis;     ///< |up - down| at the design position, channel SI; NAN: one stroke
    double window;         ///< half-width used, input SI
    double x_min, x_max;   ///< range of the input in the test
    size_t points;         ///< points in the window (both strokes)
    char input[64];        ///< the input column ("body_roll_deg")
    char column[64];       ///< the channel column ("toe_left_deg")
    kcs_srcloc at;         ///< the channel's header cell (file borrowed from the data)
} kcs_kc_fit;

/**
 * Fit @p channel of test @p test (kcs_kcdata_find_test()) over |input| <= @p window: a
 * least-squares line per stroke direction (up: input rising, down: falling), the slopes
 * averaged. The input is the test's input channel with the channel's axle prefix
 * ("front_body_roll") if the file has it, else unprefixed.
 *
 * @return KCS_OK; KCS_ESCHEMA (missing channel, with a "did you mean"), KCS_ERANGE (a window
 *         wider than the data, too few points, the input turning back inside the window);
 *         @p err located in the CSV file
 */
KCS_API int kcs_kcdata_fit(kcs_kc_fit *out, const kcs_kcdata *d, size_t test, const char *channel,
                           double window, kcs_error *err);

/**
 * The samples of @p channel of test @p test as (input, value) pairs in file order, SI, and
 * each sample's stroke (+1 up, -1 down, 0 unknown): the curves of the report. Writes at most
 * @p cap; returns the number of samples the test has (0 when the channel is absent).
 */
KCS_API size_t kcs_kcdata_samples(const kcs_kcdata *d, size_t test, const char *channel, double *x,
                                  double *y, int *stroke, size_t cap);

/** Where a K&C value came from: a design key given as `{from: FILE, ...}`. */
typedef struct kcs_kc_source {
    char key[64];          ///< "front.roll_steer"
    char file[256];        ///< as written in the design (relative to it)
    char path[512];        ///< the file as opened
    char test[32];         ///< the test name
    char channel[64];      ///< "toe" (both wheels averaged), "toe_left", ...
    kcs_kc_test test_kind;
    double window;         ///< half-width, input SI
    double value;          ///< the kcsteer value (SI), the mean of the wheels used
    double value_left, value_right; ///< per wheel (kcsteer convention); NAN when not used
    double residual;       ///< largest RMS fit residual of the wheels used, channel SI
    double hysteresis;     ///< largest hysteresis of the wheels used, channel SI; NAN: none
    size_t points;         ///< points in the window, per wheel
    char chan[2][80];      ///< the channels fitted, left and right ("front_toe_left"); "" unused
    double rig_slope[2];   ///< their fitted slopes, rig convention, SI
    double rig_intercept[2]; ///< their fitted values at the design position, SI
} kcs_kc_source;

/**
 * The kcsteer value of one K&C characteristic from test @p test of @p d: @p channel is
 * "toe", "camber" or "lateral_displacement" (both wheels, averaged), or with "_left" /
 * "_right" (one wheel), optionally prefixed "front_" / "rear_"; without a prefix the
 * columns of @p axle ("front", "rear" or "") are used when the file has them, else the
 * unprefixed ones. Each wheel is fitted (kcs_kcdata_fit()) and converted
 * (kcs_kc_to_kcsteer()); @p out gets the value and its provenance (file and key left
 * empty).
 *
 * @return KCS_OK, or the fit's status; KCS_ESCHEMA for an unknown channel, or when the two
 *         wheels disagree (differ by more than half the larger: "left/right mismatch")
 */
KCS_API int kcs_kc_value(kcs_kc_source *out, const kcs_kcdata *d, size_t test, const char *axle,
                         const char *channel, double window, kcs_error *err);

/**
 * A kcsteer value (or bump gradient) of @p q in @p test in the units rig reports use:
 * % (roll steer and camber), deg/m (bump), deg/kN (lateral force), deg/100Nm (aligning
 * torque), mm/kN (lateral compliance). Sets *@p unit to the unit's name.
 */
KCS_API double kcs_kc_display(double si, kcs_kc_test test, kcs_kc_quantity q, const char **unit);

#endif /* KCSTEER_KCDATA_H */
