/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: vehicle designs — the physical model (kcs_vehicle, SI units) and the
 * YAML design files it is loaded from (kcs_design).
 *
 * Sign conventions (docs/conventions.md): steer coefficients are positive when the
 * axle steers OUT OF THE TURN; camber coefficients are relative to the ground and
 * positive when the wheel leans toward the outside of the turn; lateral-force and
 * aligning-torque compliances are per wheel, parallel load case (the force or moment
 * at each wheel per g is half the axle's). Angles are radians internally.
 */
#ifndef KCSTEER_DESIGN_H
#define KCSTEER_DESIGN_H

#include <stddef.h>

#include "common.h"
#include "curve.h"
#include "error.h"
#include "kcdata.h"

/** How an axle's cornering stiffness is given. */
/** Sizes of the numbers a design may give, in SI units (0 is always allowed): products of
 *  several such values stay finite in double precision, and every road vehicle's values lie
 *  well inside. The loader refuses a value outside with its location. */
#define KCS_MAGNITUDE_MIN 1e-12
#define KCS_MAGNITUDE_MAX 1e12

/** Range of the overall steering ratio, given or derived (steering_arm / rack gain): from a
 *  direct 1:1 steering to the slowest truck box, with room to spare. */
#define KCS_RATIO_MIN 1.0
#define KCS_RATIO_MAX 100.0

typedef enum kcs_stiffness_model {
    KCS_STIFFNESS_AXLE = 0,     ///< axle_cornering_stiffness (both tyres), load independent
    KCS_STIFFNESS_TYRE = 1,     ///< per tyre value, load independent
    KCS_STIFFNESS_COEFF = 2,    ///< per tyre C = c1 Fz + c2 Fz^2 (c2 = 0: cornering coefficient)
} kcs_stiffness_model;

/** How a tyre's camber stiffness is given. */
typedef enum kcs_camber_model {
    KCS_CAMBER_NONE = 0,        ///< no camber thrust
    KCS_CAMBER_TYRE = 1,        ///< per tyre value, N/rad
    KCS_CAMBER_COEFF = 2,       ///< per tyre C_gamma = k Fz, k in 1/rad
} kcs_camber_model;

/** A saturating lateral tyre characteristic (Magic-Formula type, Pacejka ch. 4):
 *  Fy = D sin(C atan(B a - E (B a - atan(B a)))), D = mu(Fz) Fz, B C D = C_alpha(Fz),
 *  mu(Fz) = peak_friction (1 + friction_load_sensitivity (Fz - Fz_nom)/Fz_nom). */
typedef struct kcs_magic_formula {
    int enabled;                           ///< 0: the linear tyre (the default)
    double peak_friction;                  ///< mu at the nominal load
    double friction_load_sensitivity;      ///< d(mu)/mu per unit (Fz - Fz_nom)/Fz_nom, usually < 0
    double nominal_load_n;                 ///< Fz_nom
    double shape;                          ///< C, 1 < C < 2 (lateral ~1.3)
    double curvature;                      ///< E, <= 1
} kcs_magic_formula;

/** An anti-roll bar between the wheels of one axle. */
typedef struct kcs_anti_roll_bar {
    double diameter_m;                     ///< 0 = no bar
    double inner_diameter_m;               ///< 0 = solid bar
    double length_m;                       ///< effective torsion length
    double lever_arm_m;                    ///< arm length at the drop link
    double motion_ratio;                   ///< drop-link travel per wheel travel (default 1)
    double shear_modulus_pa;               ///< default 79.3 GPa (spring steel)
} kcs_anti_roll_bar;

/** One axle: tyres, geometry and K&C gradients. Each K&C term is a gradient or, when
 *  its table has points, a tabulated curve (odd-extended, Steffen-interpolated) that
 *  replaces the gradient. */
typedef struct kcs_axle {
    double track_m;                        ///< 0 = not given
    double roll_centre_height_m;           ///< may be negative (below ground)
    double roll_stiffness_nm_per_rad;      ///< suspension roll stiffness given directly; 0 = not given
    double spring_rate_n_per_m;            ///< corner spring rate; 0 = not given
    double spring_motion_ratio;            ///< spring travel per wheel travel; 0 = 1
    kcs_anti_roll_bar anti_roll_bar;
    kcs_stiffness_model stiffness_model;
    double axle_cornering_stiffness_n_per_rad; ///< KCS_STIFFNESS_AXLE
    double tyre_cornering_stiffness_n_per_rad; ///< KCS_STIFFNESS_TYRE
    double cornering_c1_per_rad;           ///< KCS_STIFFNESS_COEFF: N/rad per N of load
    double cornering_c2_per_rad_n;         ///< KCS_STIFFNESS_COEFF: <= 0
    kcs_camber_model camber_model;
    double camber_stiffness_n_per_rad;     ///< KCS_CAMBER_TYRE
    double camber_coefficient_per_rad;     ///< KCS_CAMBER_COEFF
    double pneumatic_trail_m;              ///< tyre force acts this far behind the contact centre
    double roll_steer;                     ///< rad of axle steer out of the turn per rad of roll
    double roll_camber;                    ///< rad of camber (ground, leaning out) per rad of roll
    double lateral_force_steer_rad_per_n;  ///< per wheel, parallel; out of the turn
    double lateral_force_camber_rad_per_n; ///< per wheel, parallel; leaning out
    double aligning_torque_steer_rad_per_nm;  ///< per wheel; out of the turn per N*m of Mz
    double aligning_torque_camber_rad_per_nm; ///< per wheel
    kcs_curve roll_steer_table;            ///< steer out (rad) vs roll angle (rad)
    kcs_curve roll_camber_table;           ///< camber (rad) vs roll angle (rad)
    kcs_curve lateral_force_steer_table;   ///< steer (rad) vs lateral force per wheel (N)
    kcs_curve lateral_force_camber_table;  ///< camber (rad) vs lateral force per wheel (N)
    kcs_curve aligning_torque_steer_table; ///< steer (rad) vs aligning torque per wheel (N*m)
    kcs_curve aligning_torque_camber_table;///< camber (rad) vs aligning torque per wheel (N*m)
    kcs_magic_formula magic_formula;       ///< saturating tyre option
    double parking_torque_nm;              ///< scrub torque of a non-rolling tyre at static load
    double friction;                       ///< friction coefficient of the ellipse; 0 = not given
    double tyre_lateral_stiffness_n_per_m; ///< carcass lateral stiffness per tyre; 0 = not given
    /** The property file's tyre (tyre_mf.h), borrowed from the design; NULL without one.
     *  With it the sweep takes each wheel's aligning moment from the file's Mz. */
    const struct kcs_tyre_mf *tyre_mf;
} kcs_axle;

/** Most curves in a speed-indexed valve family. */
#define KCS_VALVE_FAMILY_MAX 6

/** The steering system (front axle steers). */
typedef struct kcs_steering {
    double ratio;                          ///< steering-wheel angle per road-wheel angle; 0 = not given
    double caster_trail_m;                 ///< mechanical trail at the ground
    double stiffness_nm_per_rad;           ///< kingpin moment (both wheels) per rad of road-wheel
                                           ///< steer, steering wheel held; 0 = derive or rigid
    double torsion_bar_stiffness_nm_per_rad; ///< 0 = not given
    double rack_gain_m_per_rad;            ///< rack travel per rad of pinion (c-factor / 2 pi); 0 = not given
    double rack_piston_area_m2;            ///< 0 = no hydraulic assist
    kcs_curve valve_curve;                 ///< assist pressure (Pa) vs torsion-bar torque (N*m)
    size_t valve_family_n;                 ///< > 0: valve_family replaces valve_curve
    double valve_family_speed_mps[KCS_VALVE_FAMILY_MAX]; ///< increasing
    kcs_curve valve_family[KCS_VALVE_FAMILY_MAX]; ///< curve at each speed (linear in speed between)
    double relief_pressure_pa;             ///< assist pressure limit; 0 = the curve's end value
    double steering_arm_m;                 ///< effective steering-arm length; 0 = ratio * rack gain
    double kingpin_inclination_rad;
    double kingpin_offset_m;               ///< scrub radius at the ground
    double column_stiffness_nm_per_rad;    ///< steering column, in series with the torsion bar; 0 = rigid
    double gear_stiffness_nm_per_rad;      ///< gear and mounts, referred to the pinion; 0 = rigid
    double column_friction_nm;             ///< upstream (steering-wheel side) friction torque
    double rack_friction_n;                ///< downstream (rack) friction force
    double lock_rad;                       ///< road-wheel angle at full lock; 0 = not given
    int kc_includes_steering_compliance;   ///< 1: K&C steer was measured with the wheel held
} kcs_steering;

/** Roll behaviour of the whole vehicle. */
typedef struct kcs_roll {
    double gradient_rad_per_mps2;          ///< roll angle per lateral acceleration; < 0 = derive
    double stiffness_distribution_front;   ///< front share of roll stiffness, 0..1; < 0 = derive
} kcs_roll;

/** Which axles drive (design key drive.layout); docs/traction.md. */
typedef enum kcs_drive_layout {
    KCS_DRIVE_NONE = 0,                    ///< not given: no longitudinal analysis
    KCS_DRIVE_FWD,
    KCS_DRIVE_RWD,
    KCS_DRIVE_AWD,
} kcs_drive_layout;

/** Drive and brake force split between the axles. */
typedef struct kcs_drive {
    kcs_drive_layout layout;
    double front_torque_share;             ///< front share of the tractive force (AWD); FWD 1, RWD 0
    double brake_front_share;              ///< front share of the braking force; 0 = not given
    /* drive.driveshaft (FWD/AWD front axle; docs/traction.md "Torque steer"): static joint
     * angles in front view, positive wheel end down; lengths joint to joint. */
    double shaft_angle_left_rad, shaft_angle_right_rad;
    double shaft_length_left_m, shaft_length_right_m; ///< 0 = driveshaft not given
    double drive_wheel_radius_m;           ///< loaded radius: drive torque = Fx r
} kcs_drive;

/** The physical model of a vehicle, SI units, angles in radians. */
typedef struct kcs_vehicle {
    double mass_kg;
    double yaw_inertia_kgm2;
    double a_m;                            ///< CG to front axle
    double b_m;                            ///< CG to rear axle
    double cg_height_m;                    ///< 0 = not given
    kcs_axle front;
    kcs_axle rear;
    kcs_roll roll;
    kcs_steering steering;
    kcs_drive drive;                       ///< traction and braking (docs/traction.md)
} kcs_vehicle;

/** A loaded design file: name, model and where every value came from. Opaque. */
typedef struct kcs_design kcs_design;
typedef struct kcs_tyre_mf kcs_tyre_mf; /* kcsteer/tyre_mf.h */

/**
 * Load and validate a design file.
 *
 * Every schema and range problem is added to @p diags (up to KCS_DIAG_MAX); a YAML
 * syntax error ends the parse and is the only finding.
 *
 * @param[out] out   the design, or NULL on failure; free with kcs_design_free()
 * @param[in]  path  file to read (copied)
 * @param[out] diags findings, optional
 * @return KCS_OK; KCS_EIO (cannot read), KCS_ESYNTAX, KCS_ESCHEMA, KCS_ERANGE (the
 *         first finding's code), KCS_ENOMEM; KCS_EINTR (no finding added) when the stop
 *         flag (kcs_stop_flag_set) is set while the YAML is parsed. The model's own
 *         check (kcs_design_check_analysable(), roll.h) is not run here.
 */
KCS_API int kcs_design_load_file(kcs_design **out, const char *path, kcs_diag_list *diags);

/**
 * As kcs_design_load_file() for a memory buffer. @p name is used in locations; the
 * findings borrow it, so it must outlive @p diags.
 */
KCS_API int kcs_design_parse(kcs_design **out, const char *buf, size_t len, const char *name,
                             kcs_diag_list *diags);

/** Release a design; NULL is a no-op. */
KCS_API void kcs_design_free(kcs_design *d);

/** The model. Owned by @p d; valid until kcs_design_free(). */
KCS_API const kcs_vehicle *kcs_design_vehicle(const kcs_design *d);

/** The design's `name:` (or the file name). Owned by @p d. */
KCS_API const char *kcs_design_name(const kcs_design *d);

/** The path the design was loaded from. Owned by @p d. */
KCS_API const char *kcs_design_path(const kcs_design *d);

/** The Magic Formula tyre of the front (@p rear 0) or rear axle's tyre.property_file,
 *  owned by the design; NULL when that axle has none. */
KCS_API const kcs_tyre_mf *kcs_design_tyre_mf(const kcs_design *d, int rear);

/** That axle's tyre.property_file as written in the design, or NULL. */
KCS_API const char *kcs_design_tyre_file(const kcs_design *d, int rear);

/** The same resolved against the design file's folder (the path that was read), or NULL. */
KCS_API const char *kcs_design_tyre_path(const kcs_design *d, int rear);

/**
 * Give an analysis error of this design's model a location: when @p err names design
 * keys (kcs_error.key) and has no location yet, `where` becomes the value of the first
 * key in the file (or, for a key left to its default, the nearest enclosing mapping that
 * was given), and a second key given in the file becomes the note "KEY is here".
 * Errors without keys get the design's path, so they still say which file.
 */
KCS_API void kcs_design_locate_error(const kcs_design *d, kcs_error *err);

/**
 * Check a model against the physical ranges and cross-field rules of
 * docs/design-format.md (the loader calls this; kcs_vehicle_validate() in roll.h adds the
 * model's check). Findings carry no location.
 *
 * @return KCS_OK or the first finding's code
 */
KCS_API int kcs_vehicle_check_rules(const kcs_vehicle *v, kcs_diag_list *diags);

/** Number of K&C values the design took from rig files (`{from: FILE, ...}`). */
KCS_API size_t kcs_design_kc_source_count(const kcs_design *d);

/** Provenance of K&C value @p i (< kcs_design_kc_source_count()); owned by @p d. */
KCS_API const kcs_kc_source *kcs_design_kc_source(const kcs_design *d, size_t i);

/** Roll stiffness of one axle from the design (given, or springs plus bar); 0 if unknown. */
KCS_API double kcs_roll_axle_stiffness(const kcs_axle *ax, double *spring_part, double *bar_part);

/** Wheelbase a + b, m. */
KCS_API double kcs_vehicle_wheelbase(const kcs_vehicle *v);

/** Description of one numeric design field, for documentation and addressing. */
typedef struct kcs_field_info {
    const char *path;          ///< "front.roll_steer"
    const char *type;          ///< "number", "text", "boolean", "list of numbers", "number or mapping"
    const char *default_unit;  ///< unit of a bare number ("deg/kN"); "" if dimensionless
    const char *si_unit;       ///< the SI unit stored in kcs_vehicle
    const char *range;         ///< valid range in words ("> 0", "0 to 1")
    const char *default_value; ///< "required", "0", or a rule
    const char *doc;           ///< meaning and sign convention
} kcs_field_info;

/** Number of documented design fields. */
KCS_API size_t kcs_design_field_count(void);

/**
 * Describe field @p i (< kcs_design_field_count()); the strings are static.
 *
 * @return KCS_OK, or KCS_EINVAL when @p i is out of range
 */
KCS_API int kcs_design_field(kcs_field_info *out, size_t i);

/*
 * Design fields addressed by path (the vocabulary of targets, specs and studies,
 * docs/metrics.md). A field path is a design-file key ("front.roll_steer",
 * "steering.stiffness", "front.tyre.cornering_stiffness.c1"); kcs_vehicle_field_lookup()
 * resolves it to the double it sets in kcs_vehicle, with its SI unit, the default unit of
 * a bare number in a design file and the valid range. Values pass in and out in SI
 * (radians).
 */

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
    int kind;                  ///< kcs_field_kind: 0 the double at @c offset; else a valve-curve parameter
    int curve;                 ///< valve parameter: -1 steering.valve_curve, i steering.valve_curves[i]
    size_t knot;               ///< valve parameter: the knot whose interval it sets, 1 to n - 1
} kcs_field_ref;

/** What a field addresses (kcs_field_ref.kind). */
typedef enum kcs_field_kind {
    /** a number of kcs_vehicle (every kcs_vehicle_field_lookup() field) */
    KCS_FIELD_NUMBER = 0,
    /** p[k] - p[k-1] of a valve curve's pressures, >= 0 keeps the curve monotone: setting
     *  it moves knot k and every knot after it by the same amount */
    KCS_FIELD_VALVE_INCREMENT = 1,
    /** h[k] (s[k] - s[k-1]) of a valve curve, s[k] = (p[k] - p[k-1])/h[k] the slope of
     *  interval k (s[0] = 0) and h[k] its torque width: the pressure interval k rises
     *  above the previous interval's slope; >= 0 keeps the curve monotone and convex */
    KCS_FIELD_VALVE_CONVEX = 2,
} kcs_field_kind;

/**
 * A valve-curve parameter as a field (docs/spec-format.md "Valve curves"): knot @p knot
 * (1 to n - 1; knot 0 is the curve's (0, 0)) of steering.valve_curve (@p curve -1) or of
 * steering.valve_curves[curve], as a pressure @p kind (KCS_FIELD_VALVE_INCREMENT or
 * KCS_FIELD_VALVE_CONVEX) in Pa. kcs_vehicle_field_get() and kcs_vehicle_field_set() then
 * read and write it, and setting it prepares the curve again (kcs_curve_prepare_odd()).
 * The field's path is the pressure list's schema path ("steering.valve_curves.pressure").
 *
 * @return KCS_OK; KCS_EINVAL (no such curve or knot; the message says what exists)
 */
KCS_API int kcs_vehicle_valve_field(kcs_field_ref *out, const kcs_vehicle *v, int curve,
                                    size_t knot, int kind, kcs_error *err);

/** The valve curve @p curve of @p v (-1: steering.valve_curve), or NULL when it has none. */
KCS_API const kcs_curve *kcs_vehicle_valve_curve(const kcs_vehicle *v, int curve);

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

/**
 * A range of values seen on production vehicles. A value outside it is legal (the design
 * loads and is analysed as given) but most likely a slip: a wrong unit, a misplaced
 * decimal point. docs/design-format.md "Plausible ranges" lists them with their sources.
 */
typedef struct kcs_plausible_info {
    const char *key;      ///< "steering.rack_friction"; under front and rear when per_axle ("track")
    int per_axle;         ///< 1: the key is checked under front: and under rear:
    const char *form;     ///< "" or the form of the value checked ("as a value", "per N of load", "every point")
    const char *unit;     ///< unit of lo, hi and of the value in a warning; "" if dimensionless
    double lo, hi;        ///< the range, in @c unit, both ends included
    const char *typical;  ///< typical production values, in words
    const char *source;   ///< where the range comes from (short references, see the docs)
} kcs_plausible_info;

/** Number of plausible ranges. */
KCS_API size_t kcs_design_plausible_count(void);

/**
 * Describe plausible range @p i (< kcs_design_plausible_count()); the strings are static.
 *
 * @return KCS_OK, or KCS_EINVAL when @p i is out of range
 */
KCS_API int kcs_design_plausible_range(kcs_plausible_info *out, size_t i);

/**
 * Add a warning to @p out for every value of @p d outside its plausible range, in file
 * order: "KEY: VALUE UNIT is outside the range seen on production vehicles (LO..HI UNIT)",
 * located at the value. The findings have code KCS_ERANGE but are warnings: the design
 * stays valid and nothing is changed. Format them with kcs_warning_format().
 *
 * @return the number of warnings added (stored or dropped)
 */
KCS_API size_t kcs_design_warnings(kcs_diag_list *out, const kcs_design *d);

#endif /* KCSTEER_DESIGN_H */
