# Rule: limit_axle's value is front, rear, plough or spin (or 0, 1); a misspelt word gets a
# suggestion; a word is only for limit_axle
name: bad spec
design: ../../../designs/sedan-nonlinear.yaml
free:
  front.roll_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: limit_axle, value: frnt}
  - {metric: limit_axle, value: sideways}
  - {metric: limit_ay_g, value: front, tolerance: 0.1 g}
