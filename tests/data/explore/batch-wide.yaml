# kcsteer spec for the explore tests: free fields and targets the batch path takes, with
# bounds wide enough that some samples oversteer (no characteristic speed, a critical one)
# and some understeer (no critical speed: beyond every speed), at two target speeds.
name: Wide sedan box on the batch path
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: -10 %, max: 10 %}
  rear.roll_steer: {min: -10 %, max: 20 %}
  vehicle.mass: {min: 1300 kg, max: 1800 kg}
  rear.tyre.cornering_stiffness.c1: {min: 0.2 1/deg, max: 0.36 1/deg}
  front.lateral_force_steer: {min: -0.05 deg/kN, max: 0.08 deg/kN}
targets:
  - {metric: K_deg_per_g, min: 0.5, max: 4}
  - {metric: characteristic_speed_mps, min: 60 km/h, max: 120 km/h}
  - {metric: critical_speed_mps, min: 200 km/h}
  - {metric: yaw_damping_ratio, at_speed: 120 km/h, min: 0.5}
  - {metric: yaw_natural_frequency_hz, at_speed: 120 km/h, min: 0.8}
  - {metric: yaw_rate_gain_per_s, at_speed: 60 km/h, max: 3}
  - {metric: K_deg_per_g, max: 3}
