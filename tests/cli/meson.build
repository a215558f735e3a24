# CLI-level tests (diagnostics, yaml-test-suite, golden) are registered here.
python3 = find_program('python3')

# The official YAML test suite as hostile input: in $KCS_YAML_TEST_SUITE (relative to the
# source root) or else ../shared/yaml-test-suite beside the source root; a TAP skip that
# says where it looked when it is absent.
yaml_suite_default = meson.project_source_root() / '..' / 'shared' / 'yaml-test-suite'
yaml_suite_env = ['KCS_SOURCE_ROOT=' + meson.project_source_root()]
# yaml-suite-spec: the same suite through the spec loader.
foreach t : [['yaml-suite', []], ['yaml-suite-spec', ['--command', 'check-spec']]]
  test(t[0], python3, args : [files('yaml_suite.py'), kcs_cli, yaml_suite_default] + t[1],
       env : yaml_suite_env, protocol : 'tap', suite : 'fuzz', timeout : 600)
endforeach

# kcsteer explore under mpirun (only in a -Dmpi=true build).
if get_option('mpi')
  test('mpi-explore', python3, args : [files('mpi_test.py'), kcs_cli, meson.project_source_root()],
       protocol : 'tap', suite : 'mpi', timeout : 300)
endif

# The python-driven tests, run as SCRIPT KCSTEER SOURCE_ROOT [ARGS...] with a TAP stream:
# [name, script, suite, timeout in s, extra arguments].
cli_tap_tests = [
  # tests/data/bad/*.yaml: one file per diagnostic rule, exact expected stderr in *.err.
  ['diagnostics', 'diagnostics.py', 'diagnostics', 600, []],
  # The commands end to end: JSON against seed 000, fixed names, usage errors, exit statuses,
  # atomic output files.
  ['cli', 'cli_test.py', 'cli', 600, []],
  # Where outputs go: an input is never overwritten, links written through, devices and
  # /dev/stdout in place, full devices and FIFO inputs (tests/cli/output_test.py).
  ['output', 'output_test.py', 'cli', 300, []],
  # docs/design-format.md's key reference is generated from the schema table.
  ['docs-sync', 'docs_sync.py', 'cli', 600, []],
  # The README's tour shows real output.
  ['readme', 'readme_sync.py', 'cli', 600, []],
  # Hostile inputs generated at run time: billion laughs, deep nesting, huge files and scalars,
  # NUL bytes, invalid UTF-8, extreme numbers, repeated keys; 1 GiB each, CPU time linear in
  # the size (full over quarter size < 8), oversized inputs refused unread; a 120 s hang guard.
  ['limits', 'limits.py', 'fuzz', 900, []],
  # tests/data/bad-spec/*.yaml: one target spec per diagnostic rule, run through
  # `kcsteer check-spec`; exact expected stderr in *.err.
  ['spec-diagnostics', 'diagnostics.py', 'diagnostics', 600, ['check-spec', 'tests/data/bad-spec']],
  # kcsteer report: files, labelled charts, headless Chromium rendering, numbers, atomicity.
  ['report', 'report_test.py', 'cli', 300, []],
  # kcsteer report's curve charts: overlays of --compare designs and a spec's baseline, the
  # added charts against sweep/steering/dynamics/response, no overlapping text in Chromium.
  ['report-charts', 'report_charts_test.py', 'cli', 300, []],
  # kcsteer report as a document: the front page, contents, labels, axes and label placement
  # measured in headless Chromium, and the print layout (A4 widths, a printed PDF).
  ['report-front', 'report_front_test.py', 'cli', 900, []],
  # What a user reads (README, docs, designs, specs, --help, report text) cites only what a
  # user can find: no path outside the repository, no notes file or seed text kept elsewhere.
  ['user-refs', 'user_refs.py', 'cli', 600, []],
  # The example reports in reports/ are golden: regenerated and compared number by number.
  ['report-sync', 'report_sync.py', 'cli', 300, []],
  # kcsteer report deletes only what it wrote: the manifest, refusals with their messages,
  # -o through links, stale temporaries, names escaped in report.md and index.html.
  ['report-dir', 'report_dir_test.py', 'cli', 600, []],
  # kcsteer optimise on badly scaled specs (equality targets, absurdly wide bounds, a weighted
  # optimum where a metric stops existing) and its JSON keys; optima derived by hand.
  ['optimise-scaling', 'optimise_scaling.py', 'cli', 300, []],
  # Command-line rules with exact messages: repeated options, empty list elements, "did you
  # mean" for commands, the YAML test suite's skip.
  ['cli-args', 'args_test.py', 'cli', 300, []],
  # Plausibility warnings: tests/data/warn/*.yaml under `check --strict` with the exact
  # messages (as errors), and the same files as warnings through every kind of command.
  ['warnings', 'diagnostics.py', 'diagnostics', 600, ['check --strict', 'tests/data/warn']],
  ['warnings-cli', 'warnings_test.py', 'cli', 300, []],
  # Bounded work and interrupts: option ranges (exact messages), a weave too stiff to
  # integrate, SIGINT/SIGTERM mid-run (exit 130, no file left).
  ['bounds', 'bounds_test.py', 'cli', 300, []],
  # Worker processes: they die with their parent (kill -9), explore streams without
  # temporary files and gives the same bytes for any --jobs, sample counts are range-checked.
  ['workers', 'workers_test.py', 'cli', 600, []],
  # explore's batch and scalar paths give the same bytes for any --jobs; rows hold the shortest
  # round-trip numbers; --no-rows; the output directory and TMPDIR hold no more than the output.
  ['explore-paths', 'explore_paths_test.py', 'cli', 600, []],
  # explore's statistics show each target's conditions: the text table's at column, JSON
  # "conditions".
  ['explore-at', 'explore_at_test.py', 'cli', 300, []],
  # Ipopt and PLplot are loaded only by the commands that use them (the dynamic loader's
  # trace): budget, check and explore start without them; optimise and report load them.
  ['startup', 'startup_test.py', 'cli', 600, [kcs_libraries_at_start ? 'linked' : 'lazy']],
  # Derived steering ratio everywhere; values that do not exist printed with their reason;
  # inputs outside the model's range refused.
  ['physics', 'physics_test.py', 'cli', 300, []],
  # tests/data/unanalysable/*.yaml: designs that pass check but cannot be analysed; every
  # analysis command exits 1 with the exact located message in *.err.
  ['unanalysable', 'unanalysable.py', 'diagnostics', 300, []],
  # The README's exit-status table against every command.
  ['exit-codes', 'exit_codes_test.py', 'cli', 600, []],
  # --ax and kcsteer gg: exact messages, ranges, ax = 0 unchanged, numbers by hand.
  ['traction', 'traction_test.py', 'cli', 600, []],
  # kcsteer identify: test files generated from the 2-DOF model with known parameters and
  # seeded noise (identify_gen.py), 200-draw interval coverage, the three ISO 4138 methods,
  # the correlation's closed form, and tests/data/bad-identify/*.csv with exact diagnostics.
  ['identify', 'identify_test.py', 'cli', 600, []],
  # kcsteer tyre: the MF 5.2 and 6.1 equations re-implemented in Python on a grid, a closed-form
  # .tir, the public files in ../shared/tir (skipped when absent) and tests/data/bad-tir.
  ['tyre', 'tyre_test.py', 'cli', 300, []],
  # The sweep's aligning moment and steering-wheel torque from the .tir Mz at each wheel's
  # slip and load, against the MF equations in tyre_test.py and the rack-force chain.
  ['trail', 'trail_test.py', 'cli', 600, []],
  # K&C rig data: tests/data/bad-kc/*.csv with exact diagnostics, hand-made noiseless files,
  # the synthetic data/ files against designs/sedan.yaml, designs/sedan-measured.yaml.
  ['kc', 'kc_test.py', 'cli', 600, []],
  # Targets as engineers mean them (issue 11): speed targets across neutral steer (closed
  # forms of the 2-DOF car), units as written, the conditions of each target, the best
  # compromise written when targets conflict.
  ['targets', 'targets_test.py', 'cli', 300, []],
  # optimise -o into another folder: file names rewritten, data sources replaced by the value.
  ['optimise-paths', 'optimise_paths_test.py', 'cli', 600, []],
  # The steering-system and frequency-response targets (swa gradient, torque at ay, phase
  # lag at a frequency against the 2-DOF equations solved in the test), limit_axle as a
  # word, sensitivity of a speed that does not exist.
  ['targets-steer', 'targets_steer_test.py', 'cli', 300, []],
  # sweep --ax and steering --ax: closed forms by hand, ax = 0 unchanged, the signs.
  # The g-g envelope is the sweep's: pure-ay points = the sweep's limit on every bundled design.
  ['gg-sweep', 'gg_sweep_test.py', 'cli', 300, []],
  # The fast g-g search against the constant-speed sweep at each direction's ax (dense reference).
  ['gg-envelope', 'gg_envelope_test.py', 'cli', 300, []],
  ['traction-sweep', 'traction_sweep_test.py', 'cli', 600, []],
  # Steering-feel synthesis (issue 17): a one-knot valve curve whose optimum and write-back are
  # derived by hand, the sedan-nonlinear valve family tuned and written back, trade-off fronts.
  ['valve', 'valve_test.py', 'cli', 600, []],
]
foreach t : cli_tap_tests
  test(t[0], python3, args : [files(t[1]), kcs_cli, meson.project_source_root()] + t[4],
       protocol : 'tap', suite : t[2], timeout : t[3])
endforeach

# The source checks, run as SCRIPT SOURCE_ROOT.
source_tap_tests = [
  # Item: one steering-ratio accessor. No source outside kcs_steering_ratio() reads the field.
  ['ratio-access', 'ratio_access.py', 'cli', 600, []],
  # The layer folders of docs/architecture.md, from the #include lines: private headers stay
  # in their folder, no layer includes a higher one, no include cycle between modules.
  ['layout', 'layout_test.py', 'cli', 600, []],
  # Function and file sizes under src/: at most 150 and 800 lines.
  ['sizes', 'sizes_test.py', 'cli', 600, []],
]
foreach t : source_tap_tests
  test(t[0], python3, args : [files(t[1]), meson.project_source_root()] + t[4],
       protocol : 'tap', suite : t[2], timeout : t[3])
endforeach
