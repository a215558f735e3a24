kcs_cli_deps = [gsl_dep, m_dep]
kcs_cli_args = []

kcs_cli = executable('kcsteer',
  'main.c', 'output.c', 'args.c', 'options.c', 'cmd_check.c', 'cmd_budget.c', 'cmd_trim.c', 'cmd_dynamics.c',
  'cmd_response.c', 'cmd_schema.c', 'cmd_roll.c', 'cmd_steering.c', 'cmd_sweep.c',
  'cmd_sensitivity.c', 'cmd_compare.c',
  'cmd_oncentre.c', 'values.c',
  'cmd_check_spec.c', 'cmd_gg.c', 'cmd_optimise.c',
  'cmd_optimise_front.c', 'cmd_explore.c', 'cmd_report.c',
  'cmd_identify.c', 'cmd_tyre.c', 'cmd_kc.c', 'kc_sources.c', 'cli_message.c', 'explore_run.c', 'explore_eval.c', 'explore_write.c',
  include_directories : include_directories('../../include'),
  link_with : libkcsteer,
  c_args : kcs_cli_args,
  dependencies : kcs_cli_deps,
  install : true)
