# unknown bound key; lower/upper map to min/max
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {lower: 0 %, max: 8 %}
targets:
  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1}
