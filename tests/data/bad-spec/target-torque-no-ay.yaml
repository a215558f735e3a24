# Rule: a steering-wheel torque target gives at_ay (the steady-state torque at 0 g is 0)
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: steering_wheel_torque_Nm, max: 4 N*m}
  - {metric: steering_wheel_torque, at_ay: 0.3 g, max: 4 N*m}
  - {metric: swa_gradient, min: 60 deg/g}
  - {metric: yaw_rate_phase_lag, max: 40 deg}
