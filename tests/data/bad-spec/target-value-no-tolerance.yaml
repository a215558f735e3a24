# value without tolerance; tolerance without value; both forms
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: K_deg_per_g, value: 3.0}
  - {metric: K_deg_per_g, tolerance: 0.1, min: 2}
  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1, max: 3.5}
