# The Python module `kcsteer` (docs/python.md): the extension kcsteer._kcsteer over the public
# library and the thin pure-Python package around it, laid out in the build folder as
# build/python/kcsteer/ so that PYTHONPATH=build/python imports it without installing.
pymod = import('python')
# The first python3 on PATH may be one without numpy (a pyenv shim): then Debian's.
py = pymod.find_installation('python3', modules : ['numpy'], required : false)
if not py.found()
  py = pymod.find_installation('/usr/bin/python3', modules : ['numpy'], required : false)
endif
py_dep = py.found() ? py.dependency(required : false) : dependency('', required : false)
if not py.found() or not py_dep.found()
  if get_option('python').enabled()
    error('-Dpython=enabled needs python3-dev and python3-numpy (tools/deps.sh installs them)')
  endif
  message('the Python module is not built: python3-dev or python3-numpy is missing')
  subdir_done()
endif
if get_option('python').disabled()
  subdir_done()
endif

numpy_inc = run_command(py, '-c', 'import numpy; print(numpy.get_include())',
                        check : true).stdout().strip()

subdir('kcsteer')

if get_option('tests').disabled()
  subdir_done()
endif
py_test_env = {'PYTHONPATH' : meson.current_build_dir(), 'PYTHONDONTWRITEBYTECODE' : '1',
               'KCS_CLI' : kcs_cli.full_path(), 'KCS_SOURCE_ROOT' : meson.project_source_root()}
if get_option('b_sanitize') != 'none'
  # python3 is not instrumented: the ASan runtime must come first (LD_PRELOAD), with
  # libstdc++ so that it intercepts the C++ exceptions Ipopt throws inside a solve; the
  # interpreter's own allocations at exit are not leaks of ours (detect_leaks=0).
  libasan = cc.get_id() == 'gcc' and get_option('b_sanitize').contains('address') ? run_command(
    cc.cmd_array(), '-print-file-name=libasan.so', check : true).stdout().strip() : ''
  libstdcxx = libasan != '' ? run_command(cc.cmd_array(), '-print-file-name=libstdc++.so.6',
                                          check : true).stdout().strip() : ''
  if libasan == '' or not import('fs').is_absolute(libasan) or not import('fs').exists(libasan) or not import('fs').exists(libstdcxx)
    message('the python test is skipped in this sanitizer build: python3 is not instrumented and ' +
            'no libasan.so of gcc was found to preload')
    subdir_done()
  endif
  py_test_env += {'LD_PRELOAD' : libasan + ' ' + libstdcxx,
                  'ASAN_OPTIONS' : 'halt_on_error=1:abort_on_error=1:print_summary=1:detect_leaks=0'}
endif
if run_command(py, '-c', 'import pytest', check : false).returncode() != 0
  warning('the python test is skipped: python3-pytest is missing (tools/deps.sh with KCS_TEST=1)')
  subdir_done()
endif
test('python', py,
     args : ['-m', 'pytest', '-q', '-p', 'no:cacheprovider', meson.current_source_dir() / 'tests'],
     env : py_test_env,
     depends : [kcs_py_ext, kcs_py_files, kcs_cli], workdir : meson.current_build_dir(),
     suite : 'python', timeout : 900)
