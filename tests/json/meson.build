# The one JSON writer (kcsteer/json.h): escaping and layout checked by Python's json module.
json_dump = executable('json-dump', 'json_dump.c', dependencies : kcs_core_dep)
test('json-escape', python3, args : [files('json_escape.py'), json_dump],
     protocol : 'tap', suite : 'unit', timeout : 60)
