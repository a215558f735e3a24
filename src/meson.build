# The library in layers, lowest first (docs/architecture.md):
#   base -> design -> model -> steady -> study -> report (-> cli, the command)
# Each folder lists its sources in its own meson.build and is compiled with include/ and its
# own folder only: a layer reaches a lower one through include/kcsteer/ or that layer's
# interface header (src/base/base.h, src/model/model.h), never through a *_priv.h.
# Ipopt and PLplot are loaded on first use (ipopt_lazy.c, plplot_lazy.c; below), except in a
# sanitizer build, which links them at start: GCC 12's LeakSanitizer crashes at exit scanning
# the dynamic thread-local storage of a library loaded by dlopen (Ipopt's MUMPS and Fortran
# runtime). tests/cli/startup_test.py is told which.
kcs_libraries_at_start = get_option('b_sanitize') != 'none'
subdir('base')
subdir('design')
subdir('model')
subdir('steady')
subdir('study')
subdir('report')

kcs_layers = [
  ['base', kcs_base_sources],
  ['design', kcs_design_sources],
  ['model', kcs_model_sources],
  ['steady', kcs_steady_sources],
  ['study', kcs_study_sources],
  ['report', kcs_report_sources],
]
kcs_sources = []
foreach l : kcs_layers
  kcs_sources += l[1]
endforeach

# Ipopt and PLplot are not linked: src/study/ipopt_lazy.c and src/report/plplot_lazy.c load
# them (dlopen, by the sonames read from the libraries here) on first use, so a command that
# neither optimises nor plots does not load them and their 25 libraries (MUMPS, BLAS,
# LAPACK, the Fortran and C++ runtimes, fonts, PNG, ...) at start: about 9 ms of the 15 ms
# an explore run's start took on the project's machine.
soname_of = 'objdump -p "$1" 2>/dev/null | sed -n "s/^ *SONAME *//p"'
ipopt_soname = run_command('sh', '-c', soname_of, 'sh',
  ipopt_dep.get_variable(pkgconfig : 'libdir') / 'libipopt.so', check : false).stdout().strip()
if ipopt_soname == ''
  ipopt_soname = 'libipopt.so.1'
endif
plplot_soname = run_command('sh', '-c', soname_of, 'sh',
  plplot_dep.get_variable(pkgconfig : 'libdir') / 'libplplot.so', check : false).stdout().strip()
if plplot_soname == ''
  plplot_soname = 'libplplot.so.17'
endif
dl_dep = cc.find_library('dl', required : false)
kcs_deps = [gsl_dep, yaml_dep, ipopt_dep.partial_dependency(compile_args : true, includes : true),
  plplot_dep.partial_dependency(compile_args : true, includes : true), m_dep, dl_dep]
if kcs_libraries_at_start
  kcs_deps += [ipopt_dep, plplot_dep]
endif
# -Dmpi=true: the worker pool (src/study/pool_stream.c) gains its MPI backend. Open MPI
# comes first: the sequential MUMPS under Ipopt carries MPI_Init stubs of its own, and the
# first library in the search order provides the symbol.
kcs_layer_args = ['-fvisibility=hidden', '-DKCS_IPOPT_SONAME="' + ipopt_soname + '"',
  '-DKCS_PLPLOT_SONAME="' + plplot_soname + '"']
if get_option('mpi')
  kcs_deps = [dependency('mpi', language : 'c')] + kcs_deps
  kcs_layer_args += '-DKCS_WITH_MPI'
endif

# The batch kernel is built apart: -O3 vectorises its loops (the project builds -O2) and
# -fno-math-errno and -fno-trapping-math let sqrt and the selects vectorise (no FP traps or
# errno are used); its results do not change (batch_kernel.c).
kcs_batch_kernel = static_library('kcs_batch_kernel', kcs_study_kernel_sources,
  include_directories : [kcs_public_inc, include_directories('study')],
  implicit_include_directories : false,
  c_args : ['-fvisibility=hidden', '-O3', '-fno-math-errno', '-fno-trapping-math'])

kcs_layer_libs = []
foreach l : kcs_layers
  kcs_layer_libs += static_library('kcs_' + l[0], l[1],
    include_directories : [kcs_public_inc, include_directories(l[0])],
    implicit_include_directories : false,
    c_args : kcs_layer_args,
    dependencies : kcs_deps)
endforeach

kcs_core = static_library('kcs_core',
  link_whole : kcs_layer_libs + [kcs_batch_kernel],
  dependencies : kcs_deps)

kcs_core_dep = declare_dependency(link_with : kcs_core, include_directories : inc,
  dependencies : kcs_deps)

libkcsteer = library('kcsteer', link_whole : kcs_core, dependencies : kcs_deps,
  version : meson.project_version(), install : true)

pkg = import('pkgconfig')
pkg.generate(libkcsteer, name : 'kcsteer', description : 'Suspension K&C and steering design calculator',
  subdirs : '')

subdir('cli')
