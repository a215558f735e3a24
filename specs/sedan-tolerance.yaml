# kcsteer spec (docs/spec-format.md) for a tolerance study of the reference sedan's K&C:
# `kcsteer explore specs/sedan-tolerance.yaml --method montecarlo` varies each K&C gradient
# around its nominal value (the bounds are the +/- 3 sigma production band of a normal
# distribution; roll steer is notoriously sensitive to build tolerances) and reports how often the understeer targets are still met.
name: Sedan K&C build tolerances against the understeer targets
design: ../designs/sedan.yaml
objective: least_change
free:
  front.roll_steer: {min: 3 %, max: 5 %}          # nominal 4 %
  rear.roll_steer: {min: -6 %, max: -4 %}         # nominal -5 %
  front.roll_camber: {min: 80 %, max: 90 %}       # nominal 85 %
  rear.roll_camber: {min: 55 %, max: 65 %}        # nominal 60 %
  front.lateral_force_steer: {min: 0.02 deg/kN, max: 0.04 deg/kN}
  rear.lateral_force_steer: {min: -0.035 deg/kN, max: -0.015 deg/kN}
  front.aligning_torque_steer: {min: 0.2 deg/100Nm, max: 0.3 deg/100Nm}
  rear.aligning_torque_steer: {min: 0.06 deg/100Nm, max: 0.1 deg/100Nm}
targets:
  - {metric: K_deg_per_g, min: 2.2, max: 2.8}
  - {metric: characteristic_speed_mps, min: 80 km/h, max: 100 km/h}
