kcs_py_ext = py.extension_module('_kcsteer',
  '_kcsteer.c', 'design_obj.c', 'analyses.c', 'evaluate.c', 'studies.c',
  include_directories : [kcs_public_inc, include_directories(numpy_inc, is_system : true)],
  c_args : ['-DNPY_NO_DEPRECATED_API=NPY_1_7_API_VERSION'],
  link_with : libkcsteer,
  dependencies : [py_dep.as_system()],
  install : true, subdir : 'kcsteer')

kcs_py_files = []
foreach f : ['__init__.py', '_results.py']
  kcs_py_files += import('fs').copyfile(f)
endforeach
py.install_sources('__init__.py', '_results.py', subdir : 'kcsteer', pure : false)
