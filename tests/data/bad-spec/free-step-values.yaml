# Rule: step > 0; step or values, not both; values increasing and within min and max
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 0 %, max: 8 %, step: 0 %}
  rear.roll_steer: {min: -8 %, max: 0 %, step: 0.5 %, values: [-6 %, -5 %]}
  front.roll_camber: {min: 70 %, max: 90 %, values: [80 %, 75 %]}
  rear.roll_camber: {min: 50 %, max: 65 %, values: [55 %, 70 %]}
targets:
  - {metric: K_deg_per_g, min: 2 deg/g}
