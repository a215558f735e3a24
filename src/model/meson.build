# The model layer: roll, steering statics, the budget, the bicycle model
# (docs/architecture.md).
kcs_model_sources = files(
  'roll.c',
  'steering.c',
  'budget.c',
  'budget_traction.c',
  'bicycle.c',
  'bicycle_numeric.c',
)
