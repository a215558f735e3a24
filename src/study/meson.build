# The study layer: metrics, specs, the optimiser, targets, sensitivity, compare, explore,
# batch evaluation (docs/architecture.md). The batch kernel is built apart (src/meson.build).
kcs_study_sources = files(
  'optim.c',
  'optim_ipopt.c',
  'metrics.c',
  'spec_eval.c',
  'pool.c',
  'pool_stream.c',
  'spec_yaml.c',
  'spec_free.c',
  'spec_valve.c',
  'spec_front.c',
  'spec_targets.c', 'spec_target.c',
  'target.c', 'target_screen.c',
  'target_grid.c',
  'target_front.c',
  'sensitivity.c',
  'compare.c',
  'identify.c',
  'identify_fit.c',
  'identify_correlate.c',
  'explore.c',
  'batch.c',
)
kcs_study_kernel_sources = files('batch_kernel.c')
if not kcs_libraries_at_start
  kcs_study_sources += files('ipopt_lazy.c') # Ipopt loaded on first use (src/meson.build)
endif
