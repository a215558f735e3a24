# an argument the metric does not depend on; speed 0
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: torque_gradient_0g_Nm_per_g, at_ay: 0.1 g, min: 18}
  - {metric: K_deg_per_g, at_speed: 0 km/h, min: 2}
