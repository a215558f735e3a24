# the base design's value outside the bounds
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 5 %, max: 8 %}
  steering.torsion_bar_stiffness: {min: 0.5 N*m/deg, max: 1.2 N*m/deg}
targets:
  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1}
