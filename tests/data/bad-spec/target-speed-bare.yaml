# Rule: a speed needs a unit (at_speed: 120 was meant as km/h and read as m/s)
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: torque_gradient_0g_Nm_per_g, at_speed: 120, min: 20, max: 28}
  - {metric: characteristic_speed_mps, min: 70, max: 95 km/h}
  - {metric: critical_speed_mps, value: 30, tolerance: 1 m/s}
