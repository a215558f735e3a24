# the base design has its own errors
name: x
design: ../bad/unknown-key-suggestion.yaml
free:
  front.roll_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1}
