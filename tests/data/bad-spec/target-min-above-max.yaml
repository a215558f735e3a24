# min > max, in different units
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: characteristic_speed_mps, min: 95 km/h, max: 70 km/h}
