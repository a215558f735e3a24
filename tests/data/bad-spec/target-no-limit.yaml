# a target with neither value nor min/max
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: K_deg_per_g, at_ay: 0.1 g}
