bench_budget = executable('bench-budget', 'bench_budget.c', dependencies : kcs_core_dep,
  c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"'])
benchmark('budget', bench_budget, args : ['5000000'], timeout : 300)
# The same loops at ax = 0.2 g (the traction rows), then the ratio to ax = 0 in CPU time,
# alternated (the issue's target: within 1.5x).
benchmark('budget-ax', bench_budget, args : ['5000000', meson.project_source_root() / 'designs/sedan.yaml',
                                            '0.2'], timeout : 300)
bench_gg = executable('bench-gg', 'bench_gg.c', dependencies : kcs_core_dep,
  c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"'])
benchmark('gg', bench_gg, args : ['200'], timeout : 300)
# On saturating tyres (the Magic Formula): the tyre inversions at every trial.
benchmark('gg-nonlinear', bench_gg,
          args : ['20', meson.project_source_root() / 'designs/sedan-nonlinear.yaml'], timeout : 600)
bench_sweep = executable('bench-sweep', 'bench_sweep.c', dependencies : kcs_core_dep,
  c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"'])
benchmark('sweep', bench_sweep, args : ['2000'], timeout : 300)
bench_oncentre = executable('bench-oncentre', 'bench_oncentre.c', dependencies : kcs_core_dep,
  c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"'])
benchmark('oncentre', bench_oncentre, args : ['20'], timeout : 300)
bench_optimise = executable('bench-optimise', 'bench_optimise.c', dependencies : kcs_core_dep,
  include_directories : include_directories('../tests/harness'),
  c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"'])
benchmark('optimise', bench_optimise, args : ['10'], timeout : 300)
bench_report = executable('bench-report', 'bench_report.c', dependencies : kcs_core_dep,
  c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"'])
benchmark('report', bench_report, args : ['5', meson.project_source_root() / 'specs/sedan-targets.yaml',
                                         meson.current_build_dir() / 'bench-report.out'], timeout : 300)
# -O3 -fno-math-errno -fno-trapping-math: the divider loops vectorise like the batch kernel.
bench_batch = executable('bench-batch', 'bench_batch.c', dependencies : kcs_core_dep,
  c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"', '-O3', '-fno-math-errno',
            '-fno-trapping-math'])
benchmark('batch', bench_batch, args : ['4000000', '7'], timeout : 300)
bench_kcdata = executable('bench-kcdata', 'bench_kcdata.c', dependencies : kcs_core_dep)
benchmark('kcdata', bench_kcdata, args : ['10', '100000'], timeout : 300)
# Design.evaluate from Python on 1e6 designs beside a numpy peer (bench/python_evaluate.py);
# only when the Python module is built (-Dpython).
if is_variable('kcs_py_ext')
  benchmark('python', py, args : [files('python_evaluate.py'), meson.project_source_root(), '1000000', '7'],
            env : {'PYTHONPATH' : meson.project_build_root() / 'python'},
            depends : [kcs_py_ext, kcs_py_files], timeout : 600)
endif
# A 20-point trade-off front of specs/sedan-steering-feel.yaml with --jobs 1 and 2 (docs/optimise.md).
bench_front = executable('bench-front', 'bench_front.c', dependencies : kcs_core_dep,
  c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"'])
benchmark('front', bench_front, args : ['20'], timeout : 600)
bench_numfmt = executable('bench-numfmt', 'bench_numfmt.c', dependencies : kcs_core_dep)
benchmark('numfmt', bench_numfmt, args : ['2000000'], timeout : 300)
# explore at 1e6 samples (docs/explore.md "Speed"): statistics only, every row, --jobs 2.
benchmark('explore', find_program('python3'), args : [files('bench_explore.py'), kcs_cli, meson.project_source_root()],
          timeout : 600)
# The benchmarks refuse a count below 1 (tests/cli/bench_args.py).
test('bench-args', find_program('python3'), args : [meson.project_source_root() / 'tests/cli/bench_args.py',
                                                  bench_gg, bench_budget],
     env : ['PYTHONPATH=' + meson.project_source_root() / 'tests/cli'], protocol : 'tap', suite : 'cli',
     timeout : 300)
