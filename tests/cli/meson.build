# CLI-level tests (diagnostics, yaml-test-suite, golden) are registered here.
python3 = find_program('python3')

# tests/data/bad/*.yaml: one file per diagnostic rule, exact expected stderr in *.err.
test('diagnostics', python3,
     args : [files('diagnostics.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'diagnostics', timeout : 120)

# The official YAML test suite as hostile input: in $KCS_YAML_TEST_SUITE (relative to the
# source root) or else ../shared/yaml-test-suite beside the source root; a TAP skip that
# says where it looked when it is absent.
yaml_suite_default = meson.project_source_root() / '..' / 'shared' / 'yaml-test-suite'
yaml_suite_env = ['KCS_SOURCE_ROOT=' + meson.project_source_root()]
test('yaml-suite', python3,
     args : [files('yaml_suite.py'), kcs_cli, yaml_suite_default],
     env : yaml_suite_env, protocol : 'tap', suite : 'fuzz', timeout : 600)

# The commands end to end: JSON against seed 000, fixed names, usage errors, exit statuses,
# atomic output files.
test('cli', python3, args : [files('cli_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 120)

# Where outputs go: an input is never overwritten, links written through, devices and
# /dev/stdout in place, full devices and FIFO inputs (tests/cli/output_test.py).
test('output', python3, args : [files('output_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 300)

# docs/design-format.md's key reference is generated from the schema table.
test('docs-sync', python3, args : [files('docs_sync.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli')

# The README's tour shows real output.
test('readme', python3, args : [files('readme_sync.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 120)

# Hostile inputs generated at run time: billion laughs, deep nesting, huge files and scalars,
# NUL bytes, invalid UTF-8, extreme numbers, repeated keys; 1 GiB each, CPU time linear in
# the size (full over quarter size < 8), oversized inputs refused unread; a 120 s hang guard.
test('limits', python3, args : [files('limits.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'fuzz', timeout : 900)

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
     args : [files('yaml_suite.py'), kcs_cli, yaml_suite_default, '--command', 'check-spec'],
     env : yaml_suite_env, protocol : 'tap', suite : 'fuzz', timeout : 600)

# kcsteer report: files, labelled charts, headless Chromium rendering, numbers, atomicity.
test('report', python3, args : [files('report_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 300)

# kcsteer report's curve charts: overlays of --compare designs and a spec's baseline, the
# added charts against sweep/steering/dynamics/response, no overlapping text in Chromium.
test('report-charts', python3, args : [files('report_charts_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 300)
# kcsteer report as a document: the front page, contents, labels, axes and label placement
# measured in headless Chromium, and the print layout (A4 widths, a printed PDF).
test('report-front', python3,
     args : [files('report_front_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 900)

# What a user reads (README, docs, designs, specs, --help, report text) cites only what a
# user can find: no path outside the repository, no notes file or seed text kept elsewhere.
test('user-refs', python3, args : [files('user_refs.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 120)

# The example reports in reports/ are golden: regenerated and compared number by number.
test('report-sync', python3, args : [files('report_sync.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 300)

# kcsteer report deletes only what it wrote: the manifest, refusals with their messages,
# -o through links, stale temporaries, names escaped in report.md and index.html.
test('report-dir', python3, args : [files('report_dir_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 120)
# kcsteer optimise on badly scaled specs (equality targets, absurdly wide bounds, a weighted
# optimum where a metric stops existing) and its JSON keys; optima derived by hand.
test('optimise-scaling', python3,
     args : [files('optimise_scaling.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 300)

# Command-line rules with exact messages: repeated options, empty list elements, "did you
# mean" for commands, the YAML test suite's skip.
test('cli-args', python3, args : [files('args_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 300)

# Plausibility warnings: tests/data/warn/*.yaml under `check --strict` with the exact
# messages (as errors), and the same files as warnings through every kind of command.
test('warnings', python3,
     args : [files('diagnostics.py'), kcs_cli, meson.project_source_root(), 'check --strict',
             'tests/data/warn'],
     protocol : 'tap', suite : 'diagnostics', timeout : 120)
test('warnings-cli', python3, args : [files('warnings_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 300)

# Bounded work and interrupts: option ranges (exact messages), a weave too stiff to
# integrate, SIGINT/SIGTERM mid-run (exit 130, no file left).
test('bounds', python3, args : [files('bounds_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 300)
# Worker processes: they die with their parent (kill -9), explore streams without
# temporary files and gives the same bytes for any --jobs, sample counts are range-checked.
test('workers', python3, args : [files('workers_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 600)

# explore's batch and scalar paths give the same bytes for any --jobs; rows hold the shortest
# round-trip numbers; --no-rows; the output directory and TMPDIR hold no more than the output.
test('explore-paths', python3, args : [files('explore_paths_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 600)

# explore's statistics show each target's conditions: the text table's at column, JSON
# "conditions".
test('explore-at', python3, args : [files('explore_at_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 300)

# Item: one steering-ratio accessor. No source outside kcs_steering_ratio() reads the field.
test('ratio-access', python3, args : [files('ratio_access.py'), meson.project_source_root()],
     protocol : 'tap', suite : 'cli')

# The layer folders of docs/architecture.md, from the #include lines: private headers stay
# in their folder, no layer includes a higher one, no include cycle between modules.
test('layout', python3, args : [files('layout_test.py'), meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 120)

# Function and file sizes under src/: at most 150 and 800 lines.
test('sizes', python3, args : [files('sizes_test.py'), meson.project_source_root()],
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

# --ax and kcsteer gg: exact messages, ranges, ax = 0 unchanged, numbers by hand.
test('traction', python3, args : [files('traction_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 120)
# kcsteer identify: test files generated from the 2-DOF model with known parameters and
# seeded noise (identify_gen.py), 200-draw interval coverage, the three ISO 4138 methods,
# the correlation's closed form, and tests/data/bad-identify/*.csv with exact diagnostics.
test('identify', python3, args : [files('identify_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 600)
# kcsteer tyre: the MF 5.2 and 6.1 equations re-implemented in Python on a grid, a closed-form
# .tir, the public files in ../shared/tir (skipped when absent) and tests/data/bad-tir.
test('tyre', python3, args : [files('tyre_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 300)
# The sweep's aligning moment and steering-wheel torque from the .tir Mz at each wheel's
# slip and load, against the MF equations in tyre_test.py and the rack-force chain.
test('trail', python3, args : [files('trail_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 120)
# K&C rig data: tests/data/bad-kc/*.csv with exact diagnostics, hand-made noiseless files,
# the synthetic data/ files against designs/sedan.yaml, designs/sedan-measured.yaml.
test('kc', python3, args : [files('kc_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 120)
# Targets as engineers mean them (issue 11): speed targets across neutral steer (closed
# forms of the 2-DOF car), units as written, the conditions of each target, the best
# compromise written when targets conflict.
test('targets', python3, args : [files('targets_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 300)

# The steering-system and frequency-response targets (swa gradient, torque at ay, phase
# lag at a frequency against the 2-DOF equations solved in the test), limit_axle as a
# word, sensitivity of a speed that does not exist.
test('targets-steer', python3, args : [files('targets_steer_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 300)

# sweep --ax and steering --ax: closed forms by hand, ax = 0 unchanged, the signs.
# The g-g envelope is the sweep's: pure-ay points = the sweep's limit on every bundled design.
test('gg-sweep', python3, args : [files('gg_sweep_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 300)
test('traction-sweep', python3, args : [files('traction_sweep_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 120)

# Steering-feel synthesis (issue 17): a one-knot valve curve whose optimum and write-back are
# derived by hand, the sedan-nonlinear valve family tuned and written back, trade-off fronts.
test('valve', python3, args : [files('valve_test.py'), kcs_cli, meson.project_source_root()],
     protocol : 'tap', suite : 'cli', timeout : 600)
