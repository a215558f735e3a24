# a bound outside the field's valid range
name: bad spec
design: ../../../designs/sedan.yaml
free:
  steering.torsion_bar_stiffness: {min: 0 N*m/deg, max: 2.5 N*m/deg}
  front.roll_steer: {min: -150 %, max: 8 %}
targets:
  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1}
