# The base layer: error records, file output, units, curves (docs/architecture.md).
kcs_base_sources = files(
  'error.c',
  'message.c',
  'fileio.c',
  'units.c',
  'curve.c',
)
