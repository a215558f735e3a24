# SPDX-License-Identifier: MIT
# kcsteer: suspension K&C and steering-system design calculator.
project('kcsteer', 'c',
  version : '0.1.0',
  meson_version : '>= 1.0',
  license : 'MIT',
  default_options : ['c_std=c11', 'warning_level=3', 'buildtype=debugoptimized',
                     'b_ndebug=if-release'])

cc = meson.get_compiler('c')
# -std=c11 hides POSIX declarations (clock_gettime, strdup, fileno...).
add_project_arguments('-D_POSIX_C_SOURCE=200809L', language : 'c')
add_project_arguments(cc.get_supported_arguments([
  '-Wundef', '-Wshadow', '-Wstrict-prototypes', '-Werror=missing-prototypes',
  '-Werror=implicit-function-declaration', '-Werror=vla', '-Wpointer-arith',
  '-Wformat=2', '-Wmissing-declarations', '-Wdouble-promotion',
  '-ffp-contract=off']), language : 'c')

m_dep = cc.find_library('m', required : false)
gsl_dep = dependency('gsl', version : '>= 2.7')
yaml_dep = dependency('yaml-0.1', version : '>= 0.2.5')
ipopt_dep = dependency('ipopt', version : '>= 3.11')
plplot_dep = dependency('plplot', version : '>= 5.13')

kcs_public_inc = include_directories('include')
# The tests, benches and fuzz targets are white-box: they also see each layer's headers.
inc = include_directories('include', 'src/base', 'src/design', 'src/model', 'src/steady',
                          'src/study', 'src/report')

subdir('include/kcsteer')
subdir('src')
subdir('python')
subdir('tests')
subdir('bench')

# `meson compile -C build reports`: regenerate the example reports in reports/.
run_target('reports', command : ['sh', files('tools/reports.sh'), kcs_cli])
