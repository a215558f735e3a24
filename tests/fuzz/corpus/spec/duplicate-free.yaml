# the same free parameter twice
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 0 %, max: 8 %}
  rear.roll_steer: {min: -8 %, max: 0 %}
  front.roll_steer: {min: 1 %, max: 6 %}
targets:
  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1}
