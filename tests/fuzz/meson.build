# SPDX-License-Identifier: MIT
# Fuzz targets. Every build compiles each target with replay.c into fuzz-replay-TARGET and
# replays the seed corpus and the regressions through it (suite 'fuzz'). With
# -Dfuzzing=true (clang only) each target is also built as a libFuzzer binary fuzz-TARGET:
#   CC=clang meson setup build-fuzz -Dfuzzing=true -Db_sanitize=address,undefined -Db_lundef=false
# tools/fuzz.sh does that and runs them.
fuzz_targets = ['design', 'units', 'spec', 'physics']
fuzz_args = ['-DSOURCE_ROOT="' + meson.project_source_root() + '"']

foreach t : fuzz_targets
  replay = executable('fuzz-replay-' + t, 'fuzz_' + t + '.c', 'replay.c',
                      dependencies : kcs_core_dep, c_args : fuzz_args)
  test('fuzz-replay-' + t, replay, suite : 'fuzz', protocol : 'tap', timeout : 120,
       args : [meson.current_source_dir() / 'corpus' / t,
               meson.current_source_dir() / 'regressions' / t])
endforeach

if get_option('fuzzing')
  if cc.get_id() != 'clang'
    error('-Dfuzzing=true needs clang for libFuzzer (-fsanitize=fuzzer); this build uses '
          + cc.get_id() + '. Configure a separate build dir: CC=clang meson setup build-fuzz '
          + '-Dfuzzing=true -Db_sanitize=address,undefined -Db_lundef=false')
  endif
  if not cc.links('''#include <stddef.h>
#include <stdint.h>
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return (int)(data != NULL && size > 0); }
''', args : ['-fsanitize=fuzzer'], name : 'libFuzzer')
    error('clang cannot link -fsanitize=fuzzer: install libclang-rt-14-dev')
  endif
  # kcs_core itself carries no coverage instrumentation, and without it libFuzzer is blind:
  # the fuzzers link a copy of the same sources built with -fsanitize=fuzzer-no-link.
  kcs_core_fuzz = static_library('kcs_core_fuzz', kcs_sources, include_directories : inc,
    c_args : ['-fvisibility=hidden', '-fsanitize=fuzzer-no-link'], dependencies : kcs_deps)
  kcs_core_fuzz_dep = declare_dependency(link_with : kcs_core_fuzz, include_directories : inc,
    dependencies : kcs_deps)
  foreach t : fuzz_targets
    executable('fuzz-' + t, 'fuzz_' + t + '.c', dependencies : kcs_core_fuzz_dep,
               c_args : ['-fsanitize=fuzzer'] + fuzz_args, link_args : ['-fsanitize=fuzzer'])
  endforeach
endif
