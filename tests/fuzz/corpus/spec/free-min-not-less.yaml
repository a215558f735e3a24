# min >= max
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 8 %, max: 0 %}
  rear.roll_steer: {min: -5 %, max: -5 %}
targets:
  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1}
