bench_budget = executable('bench-budget', 'bench_budget.c', dependencies : kcs_core_dep,
  c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"'])
benchmark('budget', bench_budget, args : ['5000000'], timeout : 300)
bench_sweep = executable('bench-sweep', 'bench_sweep.c', dependencies : kcs_core_dep,
  c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"'])
benchmark('sweep', bench_sweep, args : ['2000'], timeout : 300)
bench_oncentre = executable('bench-oncentre', 'bench_oncentre.c', dependencies : kcs_core_dep,
  c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"'])
benchmark('oncentre', bench_oncentre, args : ['20'], timeout : 300)
bench_optimise = executable('bench-optimise', 'bench_optimise.c', dependencies : kcs_core_dep,
  c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"'])
benchmark('optimise', bench_optimise, args : ['10'], timeout : 300)
