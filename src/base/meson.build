# The base layer: error records, file output, units, curves, the JSON and CSV writers, the libyaml
# front end of the loaders, the root finder (docs/architecture.md).
kcs_base_sources = files(
  'error.c',
  'message.c',
  'fileio.c',
  'units.c',
  'curve.c',
  'json.c',
  'csv.c',
  'numfmt.c',
  'yaml_doc.c',
  'roots.c',
)
