# Sedan understeer and on-centre targets (format: docs/spec-format.md). Raise the
# reference sedan's understeer from 2.6 to 3.0 deg/g, keep its characteristic speed in
# the band of current cars (docs/physics.md 8.3: 65-100 km/h), bring the on-centre steering
# sensitivity at 0.1 g down into 1.45-1.6 g/100deg and keep the 0 g torque gradient,
# changing the design as little as possible.
#
# The targets are achievable inside the bounds (kcs_metric_eval, 100 km/h):
#                                          K deg/g  Uchar m/s  Tgrad0 N*m/g  sens0.1 g/100deg
#   base design                             2.642     24.29      26.59        1.625 (too high)
#   torsion bar 1.1 N*m/deg, rest as base   3.058     22.58      26.59        1.561   all met
#   torsion bar 1.3 N*m/deg and front
#     aligning_torque_steer 0.40 deg/100Nm  3.026     22.70      26.59        1.519   all met
# Each bound alone moves K by 0.03 (roll camber) to 0.45 (torsion bar) deg/g. The torque
# gradient at 0 g does not depend on any of these parameters in the model (it follows
# trail, ratio and assist gain), so that target only guards the base value.
name: Sedan understeer and on-centre targets
design: ../designs/sedan.yaml
objective: least_change
free:                            # bounds around the docs/physics.md 10 design ranges
  front.roll_steer: {min: 0 %, max: 8 %}
  rear.roll_steer: {min: -8 %, max: 0 %}
  front.roll_camber: {min: 70 %, max: 95 %}
  rear.roll_camber: {min: 40 %, max: 75 %}
  front.lateral_force_steer: {min: 0 deg/kN, max: 0.06 deg/kN}
  rear.lateral_force_steer: {min: -0.05 deg/kN, max: 0.01 deg/kN}
  front.aligning_torque_steer: {min: 0.1 deg/100Nm, max: 0.5 deg/100Nm}
  rear.aligning_torque_steer: {min: 0.02 deg/100Nm, max: 0.15 deg/100Nm}
  front.roll_stiffness: {min: 1000 N*m/deg, max: 1800 N*m/deg}
  rear.roll_stiffness: {min: 500 N*m/deg, max: 1100 N*m/deg}
  steering.torsion_bar_stiffness: {min: 1.0 N*m/deg, max: 2.5 N*m/deg}  # docs/physics.md 7.5
  # The roll stiffness distribution is free through the two axle stiffnesses: the sedan
  # gives front and rear roll_stiffness, so roll.stiffness_distribution_front is derived
  # (62.8 %) and is not a field of this design. The torsion bar scales the assist (assist
  # vs twist); the valve curve itself can be freed through its knots instead
  # (specs/sedan-steering-feel.yaml, docs/spec-format.md "Valve curves").
targets:
  - {metric: K_deg_per_g, at_ay: 0 g, value: 3.0, tolerance: 0.1}
  - {metric: characteristic_speed_mps, min: 70 km/h, max: 95 km/h}
  - {metric: torque_gradient_0g_Nm_per_g, at_speed: 100 km/h, min: 20, max: 28}
  - {metric: steering_sensitivity_0_1g_g_per_100deg, at_speed: 100 km/h, min: 1.45, max: 1.6}
  # An understeering car has no critical speed, so this holds for every K >= 0 (it is
  # K >= -L/Ucrit^2) and guards the box against oversteer below 250 km/h at 0.4 g.
  - {metric: critical_speed_mps, at_ay: 0.4 g, min: 250 km/h}
  # A single budget row: front roll steer (front.roll_steer times the roll gradient) kept
  # under 0.3 deg/g, so the added understeer does not all come from roll steer (0.144 deg/g
  # in the base design, at most 0.29 deg/g inside the roll_steer bound).
  - {metric: budget_front_roll_steer_deg_per_g, at_ay: 0.4 g, max: 0.3 deg/g}
