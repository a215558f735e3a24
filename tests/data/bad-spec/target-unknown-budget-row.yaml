# a budget row metric misspelt
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: budget_front_roll_stear_deg_per_g, max: 0.3 deg/g}
  - {metric: load_transfer_distribution_front, max: 60 %}
