# an empty free mapping
name: bad spec
design: ../../../designs/sedan.yaml
free: {}
targets:
  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1}
