# The report layer: plots, the report document and its sections, the report directory
# (docs/architecture.md).
kcs_report_sources = files(
  'plot.c', 'plot_svg.c',
  'report_doc.c',
  'report_dir.c',
  'report_contrib.c',
  'report_traction.c',
  'report_correlation.c',
  'report_tyre.c', 'report_kc.c',
  'report.c',
  'report_vehicle.c', 'report_steering.c', 'report_dynamics.c',
  'report_spec.c',
  'report_front.c',
)
if not kcs_libraries_at_start
  kcs_report_sources += files('plplot_lazy.c') # PLplot loaded on first use (src/meson.build)
endif
