# a target limit and an argument in the wrong unit
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: characteristic_speed_mps, min: 70 km, max: 95 km/h}
  - {metric: K_deg_per_g, at_ay: 0.1 m, value: 3, tolerance: 0.1}
