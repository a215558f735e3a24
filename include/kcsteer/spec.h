/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: target specs — a base design, the free design parameters with their bounds,
 * the targets on named scalar metrics and the objective of an optimisation run.
 *
 * The file format is docs/spec-format.md. A spec refers to design fields by their
 * design path (front.roll_steer, steering.torsion_bar_stiffness) and to metrics by
 * their registered name (K_deg_per_g), through <kcsteer/design.h> and <kcsteer/metrics.h>.
 *
 * Units: free-parameter values (bounds, base value, typical scale) are SI, as stored in
 * kcs_vehicle (radians, N*m/rad, fractions). Target values (min, max, value, tolerance)
 * are in the METRIC's own unit, the one its name ends with (deg/g for K_deg_per_g, m/s
 * for characteristic_speed_mps), because that is what kcs_metric_eval() returns. The
 * metric arguments (reference lateral acceleration and speed) are SI.
 */
#ifndef KCSTEER_SPEC_H
#define KCSTEER_SPEC_H

#include <stddef.h>

#include "common.h"
#include "design.h"
#include "error.h"
#include "metrics.h"

/** Most free parameters in a spec. */
#define KCS_SPEC_MAX_FREE 32
/** Most `values:` of a free parameter. */
#define KCS_SPEC_MAX_VALUES 32
/** Most targets in a spec. */
#define KCS_SPEC_MAX_TARGETS 32

/** What an optimisation run minimises while it meets the targets. */
typedef enum kcs_spec_objective {
    /** sum over the free parameters of ((x - base) / s)^2: the least change from the
     *  base design, each parameter normalised by its scale s, the bound range (or 100
     *  times the parameter's magnitude when the range is wider; docs/optimise.md). */
    KCS_SPEC_LEAST_CHANGE = 0,
    /** sum over the targets of weight * (distance outside [min, max] / scale)^2; the
     *  targets become soft. */
    KCS_SPEC_WEIGHTED_ERRORS = 1,
} kcs_spec_objective;

/** One free design parameter. */
typedef struct kcs_spec_param {
    char *path;          ///< design path as written ("front.roll_steer"); owned by the spec
    kcs_field_ref field; ///< the addressed field (default unit, valid range, get/set)
    double lower;        ///< lower bound, SI (lower < upper)
    double upper;        ///< upper bound, SI
    double base;         ///< the base design's value, SI; lower <= base <= upper
    double typical;      ///< scale of the parameter, SI, > 0; 0 when not given
    kcs_srcloc where;    ///< the path key in the spec file
    char unit[24];       ///< the unit the bounds were written in ("mm"); "" = the field's default
    double unit_scale;   ///< SI value of one @c unit (the field's default_scale when unit is "")
    double step;         ///< `step:`, SI, > 0: buildable values are whole multiples; 0 = none
    size_t n_values;     ///< `values:` (catalogue parts): how many, 0 = none
    double values[KCS_SPEC_MAX_VALUES]; ///< ascending, SI, within [lower, upper]
} kcs_spec_param;

/** How a target is evaluated (kcs_spec_target_eval()). */
typedef enum kcs_target_form {
    /** the metric itself, limits min and max */
    KCS_TARGET_FORM_METRIC = 0,
    /** critical or characteristic speed, through q = K/L (K in rad/(m/s^2), L the
     *  wheelbase; s^2/m^2): -1/Ucrit^2 when K < 0, 1/Uchar^2 when K > 0. q is smooth and
     *  finite across neutral steer, where the speeds stop existing: Ucrit >= X is
     *  q >= -1/X^2 (met by every understeering car), Uchar <= X is q >= 1/X^2. */
    KCS_TARGET_FORM_INVERSE_SPEED2 = 1,
    /** the last-knot pressure of one valve curve (kcs_spec_target.valve_curve), MPa: the
     *  relief constraint the loader adds for a freed curve whose bounds could pass
     *  steering.relief_pressure (docs/spec-format.md "Valve curves") */
    KCS_TARGET_FORM_VALVE_END = 2,
} kcs_target_form;

/** One target on a scalar metric: lower <= metric <= upper. */
typedef struct kcs_spec_target {
    const kcs_metric *metric; ///< from the metric registry (static)
    const char *name;         ///< the metric's name (static, owned by the registry)
    kcs_metric_args args;     ///< reference ay, speed, ax and frequency (Hz), SI
    double min;               ///< in the metric's unit; -HUGE_VAL when there is no lower limit
    double max;               ///< in the metric's unit; HUGE_VAL when there is no upper limit
    int has_value;            ///< 1: given as value +- tolerance (min = value - tolerance, ...)
    double value;             ///< with has_value: the nominal value, metric's unit
    double tolerance;         ///< with has_value: > 0, metric's unit
    double weight;            ///< > 0, default 1; used by KCS_SPEC_WEIGHTED_ERRORS
    kcs_srcloc where;         ///< the target's list item in the spec file
    kcs_target_form form;     ///< what the optimiser constrains (kcs_spec_target_eval())
    double q_min, q_max;      ///< the limits of that quantity (min, max for the metric form)
    char unit[24];            ///< the unit the limits were written in ("km/h"); "" = the metric's
    double unit_scale;        ///< the metric-unit value of one @c unit (1 when unit is "")
    char conditions[64];      ///< where it is evaluated, as written: "0.3 g, 120 km/h", "0 g, 20 m/s, 1 Hz"; "" = none
    int valve_curve;          ///< KCS_TARGET_FORM_VALVE_END: the curve (-1 steering.valve_curve)
} kcs_spec_target;

/** A loaded spec. Every member is owned by the spec and valid until kcs_spec_free(). */
typedef struct kcs_spec {
    char *path;                   ///< the spec file (or the name given to kcs_spec_parse)
    char *name;                   ///< `name:`, or the file name when absent
    char *design_path;            ///< the base design's path, resolved against the spec's directory
    kcs_design *base;             ///< the loaded base design
    kcs_spec_objective objective; ///< default KCS_SPEC_LEAST_CHANGE
    size_t n_free;                ///< 1 to KCS_SPEC_MAX_FREE
    kcs_spec_param free[KCS_SPEC_MAX_FREE];
    size_t n_targets;             ///< 1 to KCS_SPEC_MAX_TARGETS
    kcs_spec_target targets[KCS_SPEC_MAX_TARGETS];
    size_t front_points;          ///< `front:` its points (2 to 100); 0 = the spec asks for no front
    size_t front_target[2];       ///< `front:` targets A and B (include/kcsteer/target_front.h)
} kcs_spec;

/**
 * Load a spec file and its base design.
 *
 * The base design (`design:`, relative to the spec file's directory) is loaded too; its
 * own findings go into @p diags and point into the design file. Findings are in file
 * order, the base design's after the spec finding that introduces them.
 *
 * @param[out] out   the spec; NULL on failure. The caller owns it: kcs_spec_free().
 * @param[in]  path  the spec file; the findings borrow it, so it must outlive @p diags
 * @param[out] diags findings, optional
 * @return KCS_OK; KCS_EIO (cannot read the spec), KCS_ESYNTAX, KCS_ESCHEMA, KCS_ERANGE
 *         (the first finding's code), KCS_ENOMEM; KCS_EINTR (a finding "interrupted")
 *         when the stop flag (kcs_stop_flag_set) is set while the YAML is parsed
 */
KCS_API int kcs_spec_load_file(kcs_spec **out, const char *path, kcs_diag_list *diags);

/**
 * As kcs_spec_load_file() for a memory buffer; @p name is the spec's file name, used in
 * locations and to resolve a relative `design:` path (against the directory of @p name).
 * The findings borrow @p name, so it must outlive @p diags.
 */
KCS_API int kcs_spec_parse(kcs_spec **out, const char *buf, size_t len, const char *name,
                           kcs_diag_list *diags);

/**
 * Evaluate target @p t of @p v: @p q is the quantity its limits q_min, q_max apply to
 * (smooth and finite for a speed target across neutral steer) and @p value the metric.
 * For a speed target, @p value is HUGE_VAL where the speed lies beyond every finite
 * speed (the critical speed of an understeering or neutral car, the characteristic
 * speed of a neutral one) and NaN where it does not exist (the characteristic speed of
 * an oversteering car); kcs_spec_target_none() says why.
 *
 * @param[out] q     may be NULL
 * @param[out] value may be NULL
 * @return KCS_OK or the metric's error (kcs_metric_eval())
 */
KCS_API int kcs_spec_target_eval(double *q, double *value, const kcs_spec_target *t,
                                 const kcs_vehicle *v, kcs_error *err);

/** Fill @p t's form and q_min, q_max from its metric and min, max (the loader does). */
KCS_API void kcs_spec_target_set_form(kcs_spec_target *t);

/** Why @p t's metric has no finite value at q (from kcs_spec_target_eval()):
 *  "none: understeer", "none: oversteer", "none: neutral steer"; NULL when it has one. */
KCS_API const char *kcs_spec_target_none(const kcs_spec_target *t, double q);

/** A value of @p t's metric (metric unit) as text in the unit the target was written in:
 *  "80.3 km/h"; @p digits significant digits. A non-finite value gives "none". */
KCS_API void kcs_spec_target_format(char *buf, size_t size, const kcs_spec_target *t, double value,
                                    int digits);

/** The word for a value of @p t's metric where it has one: "front" (0) or "rear" (1) for
 *  limit_axle; NULL otherwise. */
KCS_API const char *kcs_spec_target_word(const kcs_spec_target *t, double value);

/** @p t's wanted range as written (an axle as "front (plough)" or "rear (spin)"): "70 to 95 km/h", ">= 60 m/s", "3 +/- 0.1 deg/g". */
KCS_API void kcs_spec_target_range_text(char *buf, size_t size, const kcs_spec_target *t);

/** For a speed target met (or not) at q with metric @p value: the margin and violation in
 *  the metric's unit (+-HUGE_VAL where the speed does not exist), and @p multiplier (per
 *  unit of q on entry) converted to per m/s of the nearer limit. */
KCS_API void kcs_spec_target_speed_outcome(double *margin, double *violation, double *multiplier,
                                           const kcs_spec_target *t, double q, double value, int met);

/** Release a spec and its base design; NULL is a no-op. */
KCS_API void kcs_spec_free(kcs_spec *spec);

/** The static name of an objective ("least_change", "weighted_errors"). */
KCS_API const char *kcs_spec_objective_name(kcs_spec_objective objective);

#endif /* KCSTEER_SPEC_H */
