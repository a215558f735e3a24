# free path that names a table
name: bad spec
design: ../../../designs/sedan.yaml
free:
  steering.valve_curve: {min: 0.5, max: 2}
targets:
  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1}
