# more than 32 targets
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
  - {metric: K_deg_per_g, min: 2}
