# a free mass or CG position on a design whose tyres come from a .tir file is refused
name: bad spec
design: ../../../designs/sedan-measured.yaml
free:
  vehicle.mass: {min: 1500 kg, max: 1700 kg}
  front.roll_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1}
