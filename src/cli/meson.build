kcs_cli = executable('kcsteer',
  'main.c', 'output.c', 'args.c', 'cmd_check.c', 'cmd_budget.c', 'cmd_trim.c', 'cmd_dynamics.c',
  'cmd_response.c', 'cmd_schema.c', 'cmd_roll.c', 'cmd_steering.c', 'cmd_sweep.c',
  'cmd_oncentre.c',
  'cmd_check_spec.c', 'cmd_optimise.c', 'cmd_explore.c',
  include_directories : include_directories('../../include'),
  link_with : libkcsteer,
  dependencies : [gsl_dep, m_dep],
  install : true)
