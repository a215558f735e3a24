# The report layer: plots, the report document and its sections, the report directory
# (docs/architecture.md).
kcs_report_sources = files(
  'plot.c',
  'report_doc.c',
  'report_dir.c',
  'report_contrib.c',
  'report.c',
)
