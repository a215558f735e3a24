# The design layer: the vehicle model, the schema, YAML load and write, plausibility,
# fields by path (docs/architecture.md).
kcs_design_sources = files(
  'kcdata.c',
  'kcdata_fit.c',
  'kcdata_value.c',
  'design_schema.c',
  'design.c',
  'design_yaml.c',
  'design_kc.c',
  'design_plausible.c',
  'design_write.c',
  'design_splice.c',
  'design_field.c',
  'design_valve.c',
  'tir.c',
  'tyre_mf.c',
  'design_tyre.c',
)
