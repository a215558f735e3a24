/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: design fields addressed by path and named scalar metrics — the two
 * vocabularies of target optimisation and design-space studies (docs/metrics.md).
 *
 * A field path is a design-file key ("front.roll_steer", "steering.stiffness",
 * "front.tyre.cornering_stiffness.c1"); kcs_vehicle_field_lookup() resolves it to the
 * double it sets in kcs_vehicle, with its SI unit, the default unit of a bare number
 * in a design file and the valid range. Values pass in and out in SI (radians).
 *
 * A metric is a scalar the calculator reports, named like the command line's JSON
 * keys with the unit in the name ("K_deg_per_g", "yaw_natural_frequency_hz");
 * kcs_metric_eval() returns it in that unit.
 */
#ifndef KCSTEER_METRICS_H
#define KCSTEER_METRICS_H

#include <stddef.h>

#include "common.h"
#include "design.h"
#include "error.h"

/**
 * A numeric design field, resolved. Every pointer is static. Setting a field writes
 * only its own member; in particular:
 *  - vehicle.cg_to_front_axle / vehicle.cg_to_rear_axle are a and b: setting one keeps
 *    the other, so the wheelbase a + b changes with it (vehicle.wheelbase is not a
 *    field: it is a + b, not stored);
 *  - a K&C gradient (front.roll_steer, ...) is used only while its table is empty;
 *  - front.tyre.cornering_stiffness (and its c1, c2) and front.axle_cornering_stiffness
 *    act only under the stiffness model the vehicle uses, front.tyre.camber_stiffness
 *    only under KCS_CAMBER_TYRE; the field does not switch the model;
 *  - "not given" markers (0, or < 0 for roll.gradient) are ordinary values here.
 */
typedef struct kcs_field_ref {
    const char *path;          ///< the schema path, "front.roll_steer"
    size_t offset;             ///< byte offset of the double in kcs_vehicle
    const char *si_unit;       ///< unit of the stored value, "rad/N"
    const char *default_unit;  ///< unit of a bare number in a design file, "deg/kN"; "" = 1
    double default_scale;      ///< SI value of one default unit: si = number * default_scale
    double lo, hi;             ///< valid range in SI (may be -HUGE_VAL / HUGE_VAL)
    int lo_open, hi_open;      ///< 1: the bound itself is excluded
    const char *range;         ///< the range in words ("> 0", "-1 to 1")
} kcs_field_ref;

/**
 * Resolve the design path @p path to a numeric field: a number, a K&C gradient (the
 * number form of a number-or-table key), the scalar form of a cornering or camber
 * stiffness, or the c1/c2 coefficients. Lists, tables, mappings, booleans, text,
 * vehicle.wheelbase and the per-item steering.valve_curves.speed are not fields.
 *
 * @param[out] out  the field (unchanged on failure)
 * @param[in]  path NUL-terminated
 * @param[out] err  optional; messages such as "steering.valve_curve names a table, not
 *                  a number" or "unknown design field 'front.rol_steer'; did you mean
 *                  'front.roll_steer'?"
 * @return KCS_OK or KCS_EINVAL
 */
KCS_API int kcs_vehicle_field_lookup(kcs_field_ref *out, const char *path, kcs_error *err);

/** The value of field @p f of @p v, SI. */
KCS_API double kcs_vehicle_field_get(const kcs_vehicle *v, const kcs_field_ref *f);

/** Store @p si in field @p f of @p v. No range check: compare with f->lo, f->hi. */
KCS_API void kcs_vehicle_field_set(kcs_vehicle *v, const kcs_field_ref *f, double si);

/** Which arguments of kcs_metric_args a metric depends on (flags). */
typedef enum kcs_metric_arg {
    KCS_METRIC_ARG_AY = 1u,     ///< reference lateral acceleration of the budget
    KCS_METRIC_ARG_SPEED = 2u,  ///< forward speed
} kcs_metric_arg;

/** Arguments of kcs_metric_eval(); zero fields take the defaults. */
typedef struct kcs_metric_args {
    double ay_mps2;     ///< budget reference lateral acceleration, >= 0; default 0 g
    double speed_mps;   ///< forward speed, >= 0; 0: KCS_REFERENCE_SPEED_MPS (100 km/h)
} kcs_metric_args;

/** One named scalar metric; static storage, listed by kcs_metric_at(). */
typedef struct kcs_metric {
    const char *name;         ///< "K_deg_per_g": the unit is the name's suffix
    const char *unit;         ///< the value's unit, "deg/g"; "" = dimensionless
    unsigned args;            ///< kcs_metric_arg flags the value depends on
    const char *description;  ///< one line
} kcs_metric;

/** Number of metrics. */
KCS_API size_t kcs_metric_count(void);

/** Metric @p i (< kcs_metric_count()), or NULL. */
KCS_API const kcs_metric *kcs_metric_at(size_t i);

/**
 * Find a metric by name.
 *
 * @param[out] out  the metric, or NULL on failure
 * @param[out] err  optional: "unknown metric 'K_deg_per'; did you mean 'K_deg_per_g'?"
 * @return KCS_OK or KCS_EINVAL
 */
KCS_API int kcs_metric_lookup(const kcs_metric **out, const char *name, kcs_error *err);

/**
 * Evaluate metric @p m of @p v, in the unit its name states. A metric that does not
 * exist for this vehicle is KCS_OK with NaN: the critical speed of an understeering car,
 * the characteristic speed of an oversteering one, frequencies and damping of an
 * unstable 2-DOF model, friction loop widths without friction. Each call computes what
 * the metric needs (a budget, or the quasi-static on-centre metrics); nothing is cached.
 *
 * @param[out] out  the value
 * @param[in]  m    from kcs_metric_lookup() or kcs_metric_at()
 * @param[in]  v    the vehicle
 * @param[in]  args NULL for the defaults
 * @param[out] err  optional
 * @return KCS_OK; KCS_EINVAL (a metric not from this table, negative or non-finite
 *         arguments, a steering-wheel metric without steering.ratio); the errors of
 *         kcs_budget_compute_at() and kcs_oncentre_quasi_static(), passed through
 */
KCS_API int kcs_metric_eval(double *out, const kcs_metric *m, const kcs_vehicle *v,
                            const kcs_metric_args *args, kcs_error *err);

#endif /* KCSTEER_METRICS_H */
