# Steering-feel synthesis on designs/sedan-nonlinear.yaml: the speed-sensitive valve family
# is free (every knot of each of its three curves, through non-negative pressure increments:
# the curves stay monotone) and the on-centre and parking targets are set at the speeds an
# engineer tunes at: standstill (parking: the 0 km/h curve), 60 km/h (town: the 60 km/h
# curve), 100 km/h (between the 60 and 120 km/h curves, linear in speed) and 130 km/h
# (motorway: above its last speed the family holds the 120 km/h curve). Lighter at parking
# and in town, firmer on the motorway, the torque still building at 0.3 g; the on-centre
# deadband and hysteresis of the weave, the steering sensitivity and the budget's steering
# compliance row kept where they are. Every target is met (kcsteer optimise): the parking
# curve ends on the relief pressure. The relief valve (9.5 MPa) bounds every curve: kcsteer adds one
# relief constraint per curve whose bounds could pass it (docs/spec-format.md "Valve curves").
name: Sedan steering feel (speed-sensitive valve family)
design: ../designs/sedan-nonlinear.yaml
objective: least_change
free:
  steering.valve_curves: {shape: increments, min: 0 MPa, max: 4 MPa}
targets:
  - {metric: torque_gradient_0g_Nm_per_g, at_speed: 60 km/h, min: 22, max: 25}
  - {metric: torque_gradient_0g_Nm_per_g, at_speed: 100 km/h, min: 25, max: 28}
  - {metric: torque_gradient_0g_Nm_per_g, at_speed: 130 km/h, min: 28.5}
  - {metric: torque_gradient_at_ay_Nm_per_g, at_ay: 0.3 g, at_speed: 100 km/h, min: 4}
  - {metric: steering_sensitivity_0_1g_g_per_100deg, at_speed: 100 km/h, min: 1.5, max: 1.8}
  - {metric: torque_deadband_deg, at_speed: 100 km/h, max: 6.5}
  - {metric: steering_hysteresis_deg, at_speed: 100 km/h, max: 1.5}
  - {metric: steering_wheel_torque_Nm, at_ay: 0.3 g, at_speed: 100 km/h, min: 3, max: 3.6}
  - {metric: steering_wheel_torque_Nm, at_ay: 0.5 g, at_speed: 60 km/h, max: 3.6}
  - {metric: parking_effort_Nm, max: 4.5}
  - {metric: budget_front_steering_compliance_deg_per_g, at_speed: 100 km/h, max: 1.3}
# The report also draws the trade-off front of the 0.5 g steering-wheel torque at 60 km/h
# (minimised) against the 0 g torque gradient at 60 km/h (held across 22 to 25 N*m/g).
front: {metrics: ["targets[8]", "targets[0]"], points: 8}
