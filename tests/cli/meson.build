# CLI-level tests (diagnostics, yaml-test-suite, golden) are registered here.
python3 = find_program('python3')

# tests/data/bad/*.yaml: one file per diagnostic rule, exact expected stderr in *.err.
test('diagnostics', python3,
     args : [files('diagnostics.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'diagnostics', timeout : 120)

# The official YAML test suite as hostile input (skipped when the suite is absent).
test('yaml-suite', python3,
     args : [files('yaml_suite.py'), kcs_cli,
             meson.project_source_root() / '..' / 'shared' / 'yaml-test-suite'],
     protocol : 'tap', suite : 'fuzz', timeout : 600)

# The commands end to end: JSON against seed 000, fixed names, usage errors, exit statuses,
# atomic output files.
test('cli', python3, args : [files('cli_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 120)

# docs/design-format.md's key reference is generated from the schema table.
test('docs-sync', python3, args : [files('docs_sync.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli')

# The README's tour shows real output.
test('readme', python3, args : [files('readme_sync.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 120)

# Hostile inputs generated at run time: billion laughs, deep nesting, huge files and scalars,
# NUL bytes, invalid UTF-8, extreme numbers, repeated keys; 10 s and 1 GiB each.
test('limits', python3, args : [files('limits.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'fuzz', timeout : 300)

# tests/data/bad-spec/*.yaml: one target spec per diagnostic rule, run through
# `kcsteer check-spec`; exact expected stderr in *.err.
test('spec-diagnostics', python3,
     args : [files('diagnostics.py'), kcs_cli, meson.project_source_root(), 'check-spec',
             'tests/data/bad-spec'],
     protocol : 'tap', suite : 'diagnostics', timeout : 120)

# kcsteer explore under mpirun (only in a -Dmpi=true build).
if get_option('mpi')
  test('mpi-explore', python3, args : [files('mpi_test.py'), kcs_cli, meson.project_source_root()],
       protocol : 'tap', suite : 'mpi', timeout : 300)
endif

# The same suite through the spec loader.
test('yaml-suite-spec', python3,
     args : [files('yaml_suite.py'), kcs_cli,
             meson.project_source_root() / '..' / 'shared' / 'yaml-test-suite', '--command', 'check-spec'],
     protocol : 'tap', suite : 'fuzz', timeout : 600)

# kcsteer report: files, labelled charts, headless Chromium rendering, numbers, atomicity.
test('report', python3, args : [files('report_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 300)

# The example reports in reports/ are golden: regenerated and compared number by number.
test('report-sync', python3, args : [files('report_sync.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 300)

# Item: one steering-ratio accessor. No source outside kcs_steering_ratio() reads the field.
test('ratio-access', python3, args : [files('ratio_access.py'), meson.project_source_root()],
     protocol : 'tap', suite : 'cli')

# Derived steering ratio everywhere; values that do not exist printed with their reason;
# inputs outside the model's range refused.
test('physics', python3, args : [files('physics_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 300)

# tests/data/unanalysable/*.yaml: designs that pass check but cannot be analysed; every
# analysis command exits 1 with the exact located message in *.err.
test('unanalysable', python3,
     args : [files('unanalysable.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'diagnostics', timeout : 300)

# The README's exit-status table against every command.
test('exit-codes', python3,
     args : [files('exit_codes_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 600)
