# The base layer: error records, file output, units, curves (docs/architecture.md).
kcs_base_sources = files(
  'error.c',
  'fileio.c',
  'units.c',
  'curve.c',
)
