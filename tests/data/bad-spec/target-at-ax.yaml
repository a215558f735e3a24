# at_ax: outside the range of road-vehicle traction and braking; on a metric without ax
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: K_deg_per_g, at_ax: 2 g, min: 2}
  - {metric: torque_gradient_0g_Nm_per_g, at_ax: 0.2 g, min: 18}
  - {metric: K_deg_per_g, at_ax: 0.2 km, min: 2}
