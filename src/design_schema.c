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
     AX " axle cornering stiffness, both tyres, load independent (seed-style designs)"},           \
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
    {#ax ".roll_steer", SK_NUMBER, "", "rad/rad", OFF(ax.roll_steer), -1.0, 1.0, 0, 0, 0,          \
     "-1 to 1", "0",                                                                               \
     "axle steer OUT OF THE TURN per roll angle (deg/deg, %); from a K&C report: minus the "       \
     "toe-in change of the outer (jounce) wheel per roll angle"},                                  \
    {#ax ".roll_camber", SK_NUMBER, "", "rad/rad", OFF(ax.roll_camber), -2.0, 2.0, 0, 0, 0,        \
     "-2 to 2", "0",                                                                               \
     "camber relative to the GROUND per roll angle, positive leaning toward the outside of "      \
     "the turn (%); a wheel that keeps its camber to the body is 100 %, a rigid axle 0 %"},                                                       \
    {#ax ".lateral_force_steer", SK_NUMBER, "deg/kN", "rad/N",                                     \
     OFF(ax.lateral_force_steer_rad_per_n), ANY, 0, "any", "0",                                    \
     "steer out of the turn per lateral force, per wheel, parallel load case"},                    \
    {#ax ".lateral_force_camber", SK_NUMBER, "deg/kN", "rad/N",                                    \
     OFF(ax.lateral_force_camber_rad_per_n), ANY, 0, "any", "0",                                   \
     "camber (leaning out) per lateral force, per wheel, parallel load case"},                     \
    {#ax ".aligning_torque_steer", SK_NUMBER, "deg/100Nm", "rad/(N*m)",                            \
     OFF(ax.aligning_torque_steer_rad_per_nm), ANY, 0, "any", "0",                                 \
     "steer out of the turn per aligning torque, per wheel, parallel load case"},                  \
    {#ax ".aligning_torque_camber", SK_NUMBER, "deg/100Nm", "rad/(N*m)",                           \
     OFF(ax.aligning_torque_camber_rad_per_nm), ANY, 0, "any", "0",                                \
     "camber (leaning out) per aligning torque, per wheel, parallel load case"}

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
    {"steering.ratio", SK_NUMBER, "", "1", OFF(steering.ratio), POS, 0, "> 0",
     "needed for steering-wheel outputs", "overall ratio: steering-wheel angle per road-wheel angle"},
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
    {"steering.valve_curve.torque", SK_LIST_X, "N*m", "N*m", OFF(steering.valve_curve), ANY, 1,
     "starts at 0, strictly increasing", "required in the mapping", "torsion-bar torque points"},
    {"steering.valve_curve.pressure", SK_LIST_Y, "MPa", "Pa", OFF(steering.valve_curve), ANY, 1,
     "starts at 0, non-decreasing", "required in the mapping", "assist pressure at each torque"},
    {"steering.kc_includes_steering_compliance", SK_BOOL, "", "",
     OFF(steering.kc_includes_steering_compliance), ANY, 0, "true or false", "false",
     "true when the K&C steer values were measured with the steering wheel held: the "
     "steering_compliance budget row is then skipped"},
};

const size_t kcs_schema_count = sizeof kcs_schema / sizeof kcs_schema[0];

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
                [SK_CAMBER] = "number", [SK_LIST_X] = "list of numbers",
                [SK_LIST_Y] = "list of numbers", [SK_BOOL] = "boolean", [SK_STRING] = "text"};
            *out = (kcs_field_info){s->path, types[s->kind], s->unit, s->si_unit, s->range_text,
                                    s->default_text, s->doc};
            return KCS_OK;
        }
    }
    return KCS_EINVAL;
}
