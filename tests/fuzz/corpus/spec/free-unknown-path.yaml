# free path that names no design field
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.rol_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1}
