# bounds without max; bounds that are not a mapping
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 0 %}
  rear.roll_steer: -5 %
targets:
  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1}
