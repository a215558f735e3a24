# kcsteer spec for the explore test of the "at" column (tests/cli/explore_at_test.py): a
# target at a written ay and speed, one at a speed in m/s, one at the defaults, and one
# that depends on no condition.
name: Sedan targets at written conditions
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 3 %, max: 5 %}
targets:
  - {metric: K_deg_per_g, at_ay: 0.3 g, at_speed: 120 km/h, min: 2}
  - {metric: yaw_damping_ratio, at_speed: 33.3 m/s, min: 0.5}
  - {metric: characteristic_speed_mps, min: 70 km/h}
  - {metric: parking_effort_Nm, max: 20 N*m}
