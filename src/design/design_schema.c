/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the design-file schema — every key, its default unit, range, default and
 * meaning. docs/design-format.md's key reference is generated from this table
 * (`kcsteer schema`), and a test keeps the two in sync.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "design_priv.h"

#define OFF(member) offsetof(kcs_vehicle, member)
#define INF HUGE_VAL
/* Range helpers: {lo, hi, lo_open, hi_open}. */
#define POS 0.0, INF, 1, 0
#define NONNEG 0.0, INF, 0, 0
#define ANY -INF, INF, 0, 0

#define AXLE(ax, AX)                                                                               \
    {#ax, SK_MAP, "", "", 0, ANY, 1, "", "required",                                               \
     AX " axle: tyres, geometry and K&C gradients"},                                               \
    {#ax ".track", SK_NUMBER, "m", "m", OFF(ax.track_m), POS, 0, "> 0",                            \
     "needed for load transfer", AX " track width"},                                               \
    {#ax ".roll_centre_height", SK_NUMBER, "m", "m", OFF(ax.roll_centre_height_m), ANY, 0,         \
     "any (negative = below ground)", "0", AX " roll-centre height above ground"},                 \
    {#ax ".roll_stiffness", SK_NUMBER, "N*m/deg", "N*m/rad", OFF(ax.roll_stiffness_nm_per_rad),    \
     POS, 0, "> 0", "not given",                                                                   \
     AX " suspension roll stiffness (springs and anti-roll bar)"},                                 \
    {#ax ".axle_cornering_stiffness", SK_NUMBER, "N/rad", "N/rad",                                 \
     OFF(ax.axle_cornering_stiffness_n_per_rad), POS, 0, "> 0",                                    \
     "one of this or tyre.cornering_stiffness",                                                    \
     AX " axle cornering stiffness, both tyres, load independent (2-DOF-only designs)"},           \
    {#ax ".tyre", SK_MAP, "", "", 0, ANY, 0, "", "", AX " tyre, one of the pair"},                \
    {#ax ".tyre.cornering_stiffness", SK_STIFFNESS, "N/rad", "N/rad",                              \
     OFF(ax.tyre_cornering_stiffness_n_per_rad), POS, 0, "> 0",                                    \
     "one of this or axle_cornering_stiffness",                                                    \
     "per tyre: a stiffness (N/rad, N/deg), a cornering coefficient per N of load (1/deg), "      \
     "or {c1, c2} for C(Fz) = c1 Fz + c2 Fz^2"},                                                   \
    {#ax ".tyre.cornering_stiffness.c1", SK_NUMBER, "1/deg", "1/rad",                              \
     OFF(ax.cornering_c1_per_rad), POS, 1, "> 0", "required in the mapping",                       \
     "linear load coefficient of C(Fz) = c1 Fz + c2 Fz^2"},                                        \
    {#ax ".tyre.cornering_stiffness.c2", SK_NUMBER, "1/(deg*N)", "1/(rad*N)",                      \
     OFF(ax.cornering_c2_per_rad_n), -INF, 0.0, 0, 0, 0, "<= 0", "0",                              \
     "quadratic load coefficient (load sensitivity; <= 0 so load transfer lowers axle stiffness)"}, \
    {#ax ".tyre.camber_stiffness", SK_CAMBER, "N/rad", "N/rad",                                    \
     OFF(ax.camber_stiffness_n_per_rad), POS, 0, "> 0", "0 (no camber thrust)",                   \
     "per tyre: camber thrust per camber angle (N/rad, N/deg), or per N of load (1/deg)"},         \
    {#ax ".tyre.pneumatic_trail", SK_NUMBER, "m", "m", OFF(ax.pneumatic_trail_m), NONNEG, 0,      \
     ">= 0", "0", "distance the tyre lateral force acts behind the contact centre"},               \
    AXLE_TYRE_EXTRA(ax, AX),                                                                       \
    AXLE_SPRINGS(ax, AX),                                                                          \
    AXLE_KC(ax, AX)

#define KC_TABLE(ax, key, member, table, unit, si, range, lo, hi, doc, xname, xunit, xsi, yname, xdoc) \
    {#ax "." key, SK_TABLE, unit, si, OFF(ax.member), lo, hi, 0, 0, 0, range, "0",                \
     doc "; or a table {" xname ": [...], " yname ": [...]} (from 0, odd-extended); or measured, " \
     "{from: FILE, test, channel, window} (docs/kc-data.md)"},                                     \
    {#ax "." key "." xname, SK_LIST_X, xunit, xsi, OFF(ax.table), ANY, 1, "starts at 0, increasing", \
     "required in the table", xdoc},                                                               \
    {#ax "." key "." yname, SK_LIST_Y, "deg", "rad", OFF(ax.table), ANY, 1, "starts at 0, monotone", \
     "required in the table", "the " yname " at each point (deg by default)"}

#define AXLE_KC(ax, AX)                                                                            \
    KC_TABLE(ax, "roll_steer", roll_steer, roll_steer_table, "", "rad/rad", "-1 to 1", -1.0, 1.0, \
             "axle steer OUT OF THE TURN per roll angle (deg/deg, %); from a K&C report: minus "  \
             "the toe-in change of the outer (jounce) wheel per roll angle",                       \
             "roll", "deg", "rad", "steer", "body roll angle points"),                             \
    KC_TABLE(ax, "roll_camber", roll_camber, roll_camber_table, "", "rad/rad", "-2 to 2", -2.0,   \
             2.0,                                                                                  \
             "camber relative to the GROUND per roll angle, positive leaning toward the outside "  \
             "of the turn (%); a wheel that keeps its camber to the body is 100 %, a rigid axle 0 %", \
             "roll", "deg", "rad", "camber", "body roll angle points"),                            \
    KC_TABLE(ax, "lateral_force_steer", lateral_force_steer_rad_per_n, lateral_force_steer_table, \
             "deg/kN", "rad/N", "any", -INF, INF,                                                  \
             "steer out of the turn per lateral force, per wheel, parallel load case",             \
             "force", "N", "N", "steer", "lateral force per wheel"),                               \
    KC_TABLE(ax, "lateral_force_camber", lateral_force_camber_rad_per_n,                          \
             lateral_force_camber_table, "deg/kN", "rad/N", "any", -INF, INF,                      \
             "camber (leaning out) per lateral force, per wheel, parallel load case",              \
             "force", "N", "N", "camber", "lateral force per wheel"),                              \
    KC_TABLE(ax, "aligning_torque_steer", aligning_torque_steer_rad_per_nm,                       \
             aligning_torque_steer_table, "deg/100Nm", "rad/(N*m)", "any", -INF, INF,              \
             "steer out of the turn per aligning torque, per wheel, parallel load case",           \
             "torque", "N*m", "N*m", "steer", "aligning torque per wheel"),                        \
    KC_TABLE(ax, "aligning_torque_camber", aligning_torque_camber_rad_per_nm,                     \
             aligning_torque_camber_table, "deg/100Nm", "rad/(N*m)", "any", -INF, INF,             \
             "camber (leaning out) per aligning torque, per wheel, parallel load case",            \
             "torque", "N*m", "N*m", "camber", "aligning torque per wheel")

#define AXLE_SPRINGS(ax, AX)                                                                       \
    {#ax ".spring_rate", SK_NUMBER, "N/mm", "N/m", OFF(ax.spring_rate_n_per_m), POS, 0, "> 0",     \
     "not given", AX " corner spring rate (one spring); with the anti-roll bar it gives the "     \
     "roll stiffness Kphi = 1/2 k MR^2 t^2 + bar"},                                                \
    {#ax ".spring_motion_ratio", SK_NUMBER, "", "1", OFF(ax.spring_motion_ratio), POS, 0, "> 0",   \
     "1", "spring travel per wheel travel"},                                                       \
    {#ax ".anti_roll_bar", SK_MAP, "", "", 0, ANY, 0, "", "no bar",                                \
     AX " anti-roll bar: Kphi = G J/l (MR/lever)^2 t^2, J = pi (D^4 - d^4)/32"},                   \
    {#ax ".anti_roll_bar.diameter", SK_NUMBER, "mm", "m", OFF(ax.anti_roll_bar.diameter_m), POS, 1, \
     "> 0", "required in the mapping", "outer bar diameter"},                                      \
    {#ax ".anti_roll_bar.inner_diameter", SK_NUMBER, "mm", "m",                                   \
     OFF(ax.anti_roll_bar.inner_diameter_m), NONNEG, 0, ">= 0, < diameter", "0 (solid)",           \
     "bore of a tubular bar"},                                                                     \
    {#ax ".anti_roll_bar.length", SK_NUMBER, "mm", "m", OFF(ax.anti_roll_bar.length_m), POS, 1,    \
     "> 0", "required in the mapping", "effective torsion length"},                                \
    {#ax ".anti_roll_bar.lever_arm", SK_NUMBER, "mm", "m", OFF(ax.anti_roll_bar.lever_arm_m), POS, \
     1, "> 0", "required in the mapping", "arm length from the bar axis to the drop link"},        \
    {#ax ".anti_roll_bar.motion_ratio", SK_NUMBER, "", "1", OFF(ax.anti_roll_bar.motion_ratio),    \
     POS, 0, "> 0", "1", "drop-link travel per wheel travel"},                                     \
    {#ax ".anti_roll_bar.shear_modulus", SK_NUMBER, "GPa", "Pa",                                  \
     OFF(ax.anti_roll_bar.shear_modulus_pa), POS, 0, "> 0", "79.3 GPa", "bar material shear modulus"}

#define AXLE_TYRE_EXTRA(ax, AX)                                                                    \
    {#ax ".tyre.property_file", SK_STRING, "", "", 0, ANY, 0, "path", "not given",                  \
     "Magic Formula property file (.tir, MF 5.2 or 6.1), relative to the design file: the "      \
     "tyre's stiffnesses, trail and saturating curve at the static wheel load"},                  \
    {#ax ".tyre.parking_torque", SK_NUMBER, "N*m", "N*m", OFF(ax.parking_torque_nm), POS, 0, "> 0", \
     "not given", "scrub torque of a non-rolling tyre at static load (parking effort)"},           \
    {#ax ".tyre.magic_formula", SK_MAP, "", "", 0, ANY, 0, "", "linear tyre",                      \
     "saturating lateral force Fy = D sin(C atan(B a - E (B a - atan(B a)))), B C D = C_alpha(Fz)"}, \
    {#ax ".tyre.magic_formula.peak_friction", SK_NUMBER, "", "1",                                 \
     OFF(ax.magic_formula.peak_friction), POS, 1, "> 0", "required in the mapping",                \
     "peak friction coefficient mu at the nominal load"},                                          \
    {#ax ".tyre.magic_formula.friction_load_sensitivity", SK_NUMBER, "", "1",                     \
     OFF(ax.magic_formula.friction_load_sensitivity), -1.0, 1.0, 0, 0, 0, "-1 to 1", "0",          \
     "relative change of mu per unit (Fz - Fz_nom)/Fz_nom (usually negative)"},                    \
    {#ax ".tyre.magic_formula.nominal_load", SK_NUMBER, "N", "N",                                 \
     OFF(ax.magic_formula.nominal_load_n), POS, 0, "> 0", "the static tyre load", "Fz_nom"},       \
    {#ax ".tyre.magic_formula.shape", SK_NUMBER, "", "1", OFF(ax.magic_formula.shape), 1.0, 2.0,   \
     1, 1, 0, "> 1 and < 2", "1.3", "shape factor C"},                                             \
    {#ax ".tyre.magic_formula.curvature", SK_NUMBER, "", "1", OFF(ax.magic_formula.curvature),     \
     -INF, 1.0, 0, 0, 0, "<= 1", "0", "curvature factor E"},                                  \
    {#ax ".tyre.friction", SK_NUMBER, "", "1", OFF(ax.friction), POS, 0, "> 0",                   \
     "magic_formula.peak_friction, else 1", "tyre-road friction coefficient of the friction "   \
     "ellipse (longitudinal-force analyses, docs/traction.md)"},                               \
    {#ax ".tyre.lateral_stiffness", SK_NUMBER, "N/mm", "N/m", OFF(ax.tyre_lateral_stiffness_n_per_m), \
     POS, 0, "> 0", "not given (no tractive_aligning row)", "lateral carcass stiffness: the "     \
     "contact patch moves Fy/k, the lever of the tractive force about the wheel's steer axis"}

const schema_node kcs_schema[] = {
    {"name", SK_STRING, "", "", 0, ANY, 0, "text", "the file name", "design name used in reports"},
    {"description", SK_STRING, "", "", 0, ANY, 0, "text", "empty", "free text"},
    {"vehicle", SK_MAP, "", "", 0, ANY, 1, "", "required", "mass, inertia and CG position"},
    {"vehicle.mass", SK_NUMBER, "kg", "kg", OFF(mass_kg), POS, 1, "> 0", "required",
     "total vehicle mass"},
    {"vehicle.yaw_inertia", SK_NUMBER, "kg*m^2", "kg*m^2", OFF(yaw_inertia_kgm2), POS, 1, "> 0",
     "required", "yaw moment of inertia about the CG"},
    {"vehicle.cg_to_front_axle", SK_NUMBER, "m", "m", OFF(a_m), POS, 0, "> 0",
     "two of a, b, wheelbase", "a: horizontal distance from the CG to the front axle"},
    {"vehicle.cg_to_rear_axle", SK_NUMBER, "m", "m", OFF(b_m), POS, 0, "> 0",
     "two of a, b, wheelbase", "b: horizontal distance from the CG to the rear axle"},
    {"vehicle.wheelbase", SK_NUMBER, "m", "m", 0, POS, 0, "> 0, = a + b within 0.5 mm",
     "two of a, b, wheelbase", "L = a + b"},
    {"vehicle.cg_height", SK_NUMBER, "m", "m", OFF(cg_height_m), POS, 0, "> 0",
     "needed for load transfer and derived roll gradient", "CG height above ground"},
    AXLE(front, "front"),
    AXLE(rear, "rear"),
    {"roll", SK_MAP, "", "", 0, ANY, 0, "", "", "body roll"},
    {"roll.gradient", SK_NUMBER, "deg/g", "rad/(m/s^2)", OFF(roll.gradient_rad_per_mps2), NONNEG,
     0, ">= 0",
     "derived from roll stiffnesses, cg_height and roll centres (gravity term included)",
     "body roll angle per lateral acceleration, toward the outside of the turn"},
    {"roll.stiffness_distribution_front", SK_NUMBER, "", "1",
     OFF(roll.stiffness_distribution_front), 0.0, 1.0, 1, 1, 0, "> 0 and < 1",
     "from front/rear roll_stiffness; else 0.5",
     "front share of total roll stiffness (fraction or %)"},
    {"steering", SK_MAP, "", "", 0, ANY, 0, "", "", "the steering system"},
    {"steering.ratio", SK_NUMBER, "", "1", OFF(steering.ratio), KCS_RATIO_MIN, KCS_RATIO_MAX, 0, 0, 0,
     "1 to 100", "needed for steering-wheel outputs",
     "overall ratio: steering-wheel angle per road-wheel angle (given, or steering_arm / rack gain, "
     "which must lie in the same range)"},
    {"steering.caster_trail", SK_NUMBER, "m", "m", OFF(steering.caster_trail_m), ANY, 0, "any",
     "0", "mechanical (caster) trail at the ground, positive behind the kingpin axis"},
    {"steering.stiffness", SK_NUMBER, "N*m/deg", "N*m/rad", OFF(steering.stiffness_nm_per_rad),
     POS, 0, "> 0", "from torsion_bar_stiffness and ratio; else rigid",
     "kingpin moment of both wheels per road-wheel steer, steering wheel held"},
    {"steering.torsion_bar_stiffness", SK_NUMBER, "N*m/deg", "N*m/rad",
     OFF(steering.torsion_bar_stiffness_nm_per_rad), POS, 0, "> 0", "not given",
     "valve torsion-bar stiffness"},
    {"steering.rack_c_factor", SK_NUMBER, "mm/rev", "m/rad", OFF(steering.rack_gain_m_per_rad),
     POS, 0, "> 0", "needed with a valve curve", "rack travel per pinion revolution"},
    {"steering.rack_piston_area", SK_NUMBER, "mm^2", "m^2", OFF(steering.rack_piston_area_m2), POS,
     0, "> 0", "needed with a valve curve", "effective area of the power-steering rack piston"},
    {"steering.valve_curve", SK_MAP, "", "", OFF(steering.valve_curve), ANY, 0, "",
     "no assist", "assist pressure vs torsion-bar torque (both lists, same length, 2 to 64 points)"},
    {"steering.valve_curve.torque", SK_LIST_X, "N*m", "N*m", OFF(steering.valve_curve), ANY, 0,
     "starts at 0, strictly increasing", "torque or angle required", "torsion-bar torque points"},
    {"steering.valve_curve.pressure", SK_LIST_Y, "MPa", "Pa", OFF(steering.valve_curve), ANY, 1,
     "starts at 0, non-decreasing", "required in the mapping", "assist pressure at each torque"},
    {"steering.valve_curve.angle", SK_LIST_X, "deg", "rad", OFF(steering.valve_curve), ANY, 0,
     "starts at 0, strictly increasing", "instead of torque",
     "valve (torsion-bar twist) angle points; torque = torsion_bar_stiffness * angle"},
    {"steering.valve_curves", SK_SEQ, "", "", OFF(steering.valve_family), ANY, 0, "", "none",
     "a family of valve curves indexed by vehicle speed (2 to 6 items, increasing speed; "
     "pressure is interpolated linearly in speed between them); replaces valve_curve"},
    {"steering.valve_curves.speed", SK_NUMBER, "km/h", "m/s", OFF(steering.valve_family_speed_mps),
     NONNEG, 1, ">= 0, increasing", "required in each item", "vehicle speed of this curve"},
    {"steering.valve_curves.torque", SK_LIST_X, "N*m", "N*m", OFF(steering.valve_family), ANY, 0,
     "starts at 0, strictly increasing", "torque or angle required", "torsion-bar torque points"},
    {"steering.valve_curves.angle", SK_LIST_X, "deg", "rad", OFF(steering.valve_family), ANY, 0,
     "starts at 0, strictly increasing", "torque or angle required", "valve angle points"},
    {"steering.valve_curves.pressure", SK_LIST_Y, "MPa", "Pa", OFF(steering.valve_family), ANY, 1,
     "starts at 0, non-decreasing", "required in each item", "assist pressure at each point"},
    {"steering.relief_pressure", SK_NUMBER, "MPa", "Pa", OFF(steering.relief_pressure_pa), POS, 0,
     "> 0, >= every valve-curve pressure", "the curve's end value",
     "relief-valve pressure: the assist pressure never exceeds it"},
    {"steering.steering_arm", SK_NUMBER, "mm", "m", OFF(steering.steering_arm_m), POS, 0, "> 0",
     "ratio * rack c-factor / (2 pi)",
     "effective steering-arm length (rack force = kingpin moment / arm); with rack_c_factor it "
     "gives the ratio when ratio is not given"},
    {"steering.kingpin_inclination", SK_NUMBER, "deg", "rad", OFF(steering.kingpin_inclination_rad),
     -0.5, 0.5, 0, 0, 0, "-28.6 to 28.6 deg", "0", "kingpin (steering-axis) inclination"},
    {"steering.kingpin_offset", SK_NUMBER, "mm", "m", OFF(steering.kingpin_offset_m), ANY, 0, "any",
     "0", "scrub radius at the ground, positive outboard of the steering axis"},
    {"steering.column_stiffness", SK_NUMBER, "N*m/deg", "N*m/rad",
     OFF(steering.column_stiffness_nm_per_rad), POS, 0, "> 0", "rigid",
     "steering column torsional stiffness, in series with the torsion bar"},
    {"steering.gear_stiffness", SK_NUMBER, "N*m/deg", "N*m/rad",
     OFF(steering.gear_stiffness_nm_per_rad), POS, 0, "> 0", "rigid",
     "steering gear, rack mounts and tie rods, as a torsional stiffness at the pinion"},
    {"steering.column_friction", SK_NUMBER, "N*m", "N*m", OFF(steering.column_friction_nm), NONNEG,
     0, ">= 0", "0", "upstream friction torque (column bearings, valve), at the steering wheel"},
    {"steering.rack_friction", SK_NUMBER, "N", "N", OFF(steering.rack_friction_n), NONNEG, 0,
     ">= 0", "0", "downstream friction force at the rack (seals, yoke)"},
    {"steering.lock", SK_NUMBER, "deg", "rad", OFF(steering.lock_rad), 0.0, 1.5707963267948966,
     1, 1, 0, "> 0 and < 90 deg", "40 deg",
     "road-wheel angle at full lock (parking-effort sweep; the kingpin moment's lever is cos of it)"},
    {"steering.kc_includes_steering_compliance", SK_BOOL, "", "",
     OFF(steering.kc_includes_steering_compliance), ANY, 0, "true or false", "false",
     "true when the K&C steer values were measured with the steering wheel held: the "
     "steering_compliance budget row is then skipped"},
    {"drive", SK_MAP, "", "", 0, ANY, 0, "", "not given (no --ax analyses)",
     "which axles drive, for analyses at a longitudinal acceleration (docs/traction.md)"},
    {"drive.layout", SK_STRING, "", "", OFF(drive.layout), ANY, 1, "FWD, RWD or AWD",
     "required in the mapping", "driven axles: front, rear or both"},
    {"drive.front_torque_share", SK_NUMBER, "", "1", OFF(drive.front_torque_share), 0.0, 1.0, 1,
     1, 0, "> 0 and < 1", "required with AWD", "front share of the tractive force (fraction or %)"},
    {"drive.driveshaft", SK_MAP, "", "", 0, ANY, 0, "", "not given (no torque-steer row)",
     "front driveshafts (FWD, AWD), for the torque-steer row and pull (docs/traction.md)"},
    {"drive.driveshaft.angle_left", SK_NUMBER, "deg", "rad", OFF(drive.shaft_angle_left_rad),
     -0.5, 0.5, 0, 0, 1, "-28.6 to 28.6 deg", "required in the mapping",
     "left shaft static joint angle in front view, positive wheel end down"},
    {"drive.driveshaft.angle_right", SK_NUMBER, "deg", "rad", OFF(drive.shaft_angle_right_rad),
     -0.5, 0.5, 0, 0, 1, "-28.6 to 28.6 deg", "required in the mapping",
     "right shaft static joint angle in front view, positive wheel end down"},
    {"drive.driveshaft.length_left", SK_NUMBER, "mm", "m", OFF(drive.shaft_length_left_m), POS, 1,
     "> 0", "required in the mapping", "left shaft length, joint to joint"},
    {"drive.driveshaft.length_right", SK_NUMBER, "mm", "m", OFF(drive.shaft_length_right_m), POS,
     1, "> 0", "required in the mapping", "right shaft length, joint to joint"},
    {"drive.driveshaft.wheel_radius", SK_NUMBER, "mm", "m", OFF(drive.drive_wheel_radius_m), POS, 1,
     "> 0", "required in the mapping", "loaded radius of the front tyres: drive torque = Fx r"},
    {"brakes", SK_MAP, "", "", 0, ANY, 0, "", "not given (no braking analyses)",
     "brake balance, for analyses under braking (--ax < 0)"},
    {"brakes.front_share", SK_NUMBER, "", "1", OFF(drive.brake_front_share), 0.0, 1.0, 1, 1, 0,
     "> 0 and < 1", "required in the mapping", "front share of the braking force (fraction or %)"},
};

const size_t kcs_schema_count = sizeof kcs_schema / sizeof kcs_schema[0];
_Static_assert(sizeof kcs_schema / sizeof kcs_schema[0] <= KCS_SCHEMA_MAX,
               "KCS_SCHEMA_MAX in design_priv.h is too small for the schema");

size_t kcs_schema__find(const char *path, size_t len)
{
    for (size_t i = 0; i < kcs_schema_count; i++)
        if (strlen(kcs_schema[i].path) == len && memcmp(kcs_schema[i].path, path, len) == 0)
            return i;
    return (size_t)-1;
}

size_t kcs_design_field_count(void)
{
    size_t n = 0;
    for (size_t i = 0; i < kcs_schema_count; i++)
        n += kcs_schema[i].kind != SK_MAP;
    return n;
}

int kcs_design_field(kcs_field_info *out, size_t i)
{
    for (size_t k = 0; k < kcs_schema_count; k++) {
        const schema_node *s = &kcs_schema[k];
        if (s->kind == SK_MAP)
            continue;
        if (i-- == 0) {
            static const char *const types[] = {
                [SK_NUMBER] = "number", [SK_STIFFNESS] = "number or mapping",
                [SK_TABLE] = "number or table", [SK_SEQ] = "list of mappings",
                [SK_CAMBER] = "number", [SK_LIST_X] = "list of numbers",
                [SK_LIST_Y] = "list of numbers", [SK_BOOL] = "boolean", [SK_STRING] = "text"};
            *out = (kcs_field_info){s->path, types[s->kind], s->unit, s->si_unit, s->range_text,
                                    s->default_text, s->doc};
            return KCS_OK;
        }
    }
    return KCS_EINVAL;
}
