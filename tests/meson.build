if get_option('tests').disabled()
  subdir_done()
endif

harness = static_library('kcstest', 'harness/kcstest.c', include_directories : inc,
  dependencies : kcs_core_dep)
harness_dep = declare_dependency(link_with : harness, include_directories : [inc, include_directories('harness')],
  dependencies : kcs_core_dep)

kcs_unit_tests = []
foreach n : ['fileio', 'units', 'curve', 'design', 'design_write', 'budget', 'bicycle', 'seeds', 'roll', 'steering', 'steady',
             'oncentre', 'optim', 'metrics', 'spec', 'target', 'explore', 'sensitivity', 'compare', 'report',
             'plausible', 'batch', 'traction', 'identify', 'json', 'error', 'roots', 'tyre_mf', 'kcdata', 'study', 'splice', 'numfmt', 'csv']
  if import('fs').exists('unit/test_' + n + '.c')
    kcs_unit_tests += n
  endif
endforeach
foreach name : kcs_unit_tests
  exe = executable('test-' + name, 'unit/test_' + name + '.c', dependencies : harness_dep)
  test(name, exe, suite : 'unit', protocol : 'tap', workdir : meson.current_build_dir(),
       env : ['KCS_SOURCE_ROOT=' + meson.project_source_root()], timeout : 600)
endforeach

subdir('cli')
subdir('json')

# Every public header compiles on its own.
foreach h : ['kcsteer.h', 'common.h', 'error.h', 'fileio.h', 'json.h', 'csv.h', 'numfmt.h', 'units.h', 'curve.h', 'design.h', 'design_write.h', 'bicycle.h', 'roll.h', 'kcdata.h',
             'steering.h', 'steering_curves.h', 'sweep.h', 'oncentre.h',
             'budget.h', 'reconcile.h', 'optim.h', 'metrics.h', 'spec.h', 'target.h', 'explore.h', 'sensitivity.h', 'compare.h', 'report.h', 'batch.h', 'traction.h', 'identify.h', 'tyre_mf.h', 'study.h', 'message.h', 'pool.h', 'design_splice.h', 'target_grid.h', 'target_front.h']
  src = configure_file(input : 'headers/header_test.c.in', output : 'header_' + h + '.c',
                       configuration : {'HEADER' : h})
  exe = executable('header-' + h.replace('.h', ''), src,
                   include_directories : include_directories('../include'))
  test('header-' + h, exe, suite : 'headers')
endforeach

subdir('fuzz')

# meson test -C build --setup valgrind: every test binary under memcheck, and the kcsteer runs
# of the python-driven CLI tests too (they prepend $KCS_WRAP). The fuzz suite (corpus replay,
# resource limits, yaml-test-suite) is left out: add `--suite fuzz` to run it anyway.
add_test_setup('valgrind',
  exe_wrapper : ['valgrind', '--error-exitcode=1', '--leak-check=full',
                 '--errors-for-leak-kinds=definite', '--track-origins=no', '-q'],
  env : ['KCS_WRAP=valgrind --error-exitcode=99 -q --leak-check=full --errors-for-leak-kinds=definite'],
  timeout_multiplier : 20, exclude_suites : ['fuzz'])
