# a metric that does not exist
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: K_deg_per_gg, value: 3.0, tolerance: 0.1}
  - {metric: characteristic_speed, min: 70 km/h}
