# an unknown objective
name: bad spec
design: ../../../designs/sedan.yaml
objective: least_changes
free:
  front.roll_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1}
