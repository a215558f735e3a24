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
if get_option('b_sanitize') != 'none'
  # The extension is loaded by an uninstrumented python3: ASan would need LD_PRELOAD of
  # libasan and reports Python's own leaks; the C paths it calls have their unit tests.
  message('the python test is skipped in this sanitizer build (python3 is not instrumented)')
  subdir_done()
endif
if run_command(py, '-c', 'import pytest', check : false).returncode() != 0
  warning('the python test is skipped: python3-pytest is missing (tools/deps.sh with KCS_TEST=1)')
  subdir_done()
endif
test('python', py,
     args : ['-m', 'pytest', '-q', '-p', 'no:cacheprovider', meson.current_source_dir() / 'tests'],
     env : {'PYTHONPATH' : meson.current_build_dir(), 'PYTHONDONTWRITEBYTECODE' : '1',
            'KCS_CLI' : kcs_cli.full_path(), 'KCS_SOURCE_ROOT' : meson.project_source_root()},
     depends : [kcs_py_ext, kcs_py_files, kcs_cli], workdir : meson.current_build_dir(),
     suite : 'python', timeout : 600)
