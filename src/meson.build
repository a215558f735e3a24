# Module order (each includes only those before it):
# error -> fileio -> units -> curve -> design (schema, yaml) -> budget -> bicycle -> solve -> cli
# (batch: after budget and metrics)
kcs_sources = files(
  'error.c',
  'fileio.c',
  'units.c',
  'curve.c',
  'roll.c',
  'steering.c',
  'design_schema.c',
  'design.c',
  'design_yaml.c',
  'design_plausible.c',
  'design_write.c',
  'budget.c',
  'bicycle.c',
  'bicycle_numeric.c',
  'solve.c',
  'steady.c',
  'oncentre.c',
  'optim_ipopt.c',
  'metrics.c',
  'spec_yaml.c',
  'spec_target.c',
  'target.c',
  'sensitivity.c',
  'compare.c',
  'explore.c',
  'plot.c',
  'report_doc.c',
  'report_dir.c',
  'report_contrib.c',
  'report.c',
  'batch.c',
)

kcs_deps = [gsl_dep, yaml_dep, ipopt_dep, plplot_dep, m_dep]

# The batch kernel is built apart: -O3 vectorises its loops (the project builds -O2) and
# -fno-math-errno and -fno-trapping-math let sqrt and the selects vectorise (no FP traps or
# errno are used); its results do not change (batch_kernel.c).
kcs_batch_kernel = static_library('kcs_batch_kernel', 'batch_kernel.c',
  include_directories : inc,
  c_args : ['-fvisibility=hidden', '-O3', '-fno-math-errno', '-fno-trapping-math'])

kcs_core = static_library('kcs_core', kcs_sources,
  include_directories : inc,
  c_args : ['-fvisibility=hidden'],
  link_whole : kcs_batch_kernel,
  dependencies : kcs_deps)

kcs_core_dep = declare_dependency(link_with : kcs_core, include_directories : inc,
  dependencies : kcs_deps)

libkcsteer = library('kcsteer', link_whole : kcs_core, dependencies : kcs_deps,
  version : meson.project_version(), install : true)

pkg = import('pkgconfig')
pkg.generate(libkcsteer, name : 'kcsteer', description : 'Suspension K&C and steering design calculator',
  subdirs : '')

subdir('cli')
