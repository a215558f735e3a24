# a wrong value through an alias is reported at the key
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: &low 0 m, max: 8 %}
  rear.roll_steer: {min: -8 %, max: 0 %}
  steering.torsion_bar_stiffness: {min: *low, max: 2.5 N*m/deg}
targets:
  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1}
