# a bound in the wrong unit
name: bad spec
design: ../../../designs/sedan.yaml
free:
  steering.torsion_bar_stiffness: {min: 1.0 N*m/deg, max: 2.5 N/deg}
targets:
  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1}
