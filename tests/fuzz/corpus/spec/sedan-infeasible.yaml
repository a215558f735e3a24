# A spec whose targets cannot all be met, for the optimiser's infeasibility report
# (format: docs/spec-format.md). It asks the reference sedan for strong understeer,
# K >= 3.5 deg/g, AND a characteristic speed of at least 100 km/h. They contradict each
# other whatever the free parameters do, because the characteristic speed is a function
# of K and the wheelbase alone:
#   Uchar = sqrt(L / K_rad) = sqrt(57.3 g L / K_deg_per_g)
#   K = 3.5 deg/g, L = 2.775 m: Uchar = sqrt(57.3 * 9.81 * 2.775 / 3.5) = 21.1 m/s = 76 km/h
#   Uchar >= 100 km/h = 27.8 m/s needs K <= 57.3 * 9.81 * 2.775 / 27.8^2 = 2.0 deg/g.
# No free parameter changes the wheelbase. Each target ALONE is achievable in the box
# (kcs_metric_eval at the corners): the understeer corner (roll steer 8 % / -8 %, Fy steer
# 0.06 / -0.05 deg/kN, Mz steer 0.5 / 0.02 deg/100Nm, torsion bar 1.0 N*m/deg) gives
# K 3.88 deg/g (Uchar 72 km/h); the oversteer corner gives K 1.27 deg/g (Uchar 126 km/h).
# It is the pair that is not.
name: Sedan, contradictory understeer and characteristic-speed targets
design: ../designs/sedan.yaml
objective: least_change
free:
  front.roll_steer: {min: 0 %, max: 8 %}
  rear.roll_steer: {min: -8 %, max: 0 %}
  front.lateral_force_steer: {min: 0 deg/kN, max: 0.06 deg/kN}
  rear.lateral_force_steer: {min: -0.05 deg/kN, max: 0.01 deg/kN}
  front.aligning_torque_steer: {min: 0.1 deg/100Nm, max: 0.5 deg/100Nm}
  rear.aligning_torque_steer: {min: 0.02 deg/100Nm, max: 0.15 deg/100Nm}
  steering.torsion_bar_stiffness: {min: 1.0 N*m/deg, max: 2.5 N*m/deg}
targets:
  - {metric: K_deg_per_g, at_ay: 0 g, min: 3.5}
  - {metric: characteristic_speed_mps, min: 100 km/h, weight: 2}
