#!/bin/sh
# SPDX-License-Identifier: MIT
# Build the libFuzzer targets (tests/fuzz/fuzz_*.c) with clang, ASan and UBSan in build-fuzz/
# and run each for SECONDS (default 60) on a copy of the committed corpus. Prints each
# target's executions and exec/s; a crash, leak, timeout or OOM is copied to
# build-fuzz/crashes/ and makes the script exit 1. Writes build-fuzz/fuzz-result.json
# (one meson testlog-style JSON line) for .ci/run's summary.
# Usage: sh tools/fuzz.sh [SECONDS]
set -eu
cd "$(dirname "$0")/.."
secs=${1:-60}
case $secs in
    '' | *[!0-9]*) echo "usage: sh tools/fuzz.sh [SECONDS]" >&2; exit 2 ;;
esac
dir=build-fuzz
targets="design units spec physics"

mkdir -p "$dir"
result="$dir/fuzz-result.json"
rm -f "$result"
fuzz_ok=0
# Whatever stops the script early (missing tools, a build error) is recorded as a failure.
trap 'if [ "$fuzz_ok" = 1 ]; then r=OK; else r=FAIL; fi
      printf "{\"name\": \"fuzz\", \"result\": \"%s\"}\n" "$r" > "$result"' EXIT

KCS_EXTRA_PACKAGES="clang libclang-rt-14-dev" . tools/deps.sh

opts="-Dfuzzing=true -Db_sanitize=address,undefined -Db_lundef=false"
if [ -f "$dir/build.ninja" ]; then
    CC=clang meson setup --reconfigure "$dir" $opts >/dev/null
else
    CC=clang meson setup "$dir" $opts >/dev/null
fi
ninja -C "$dir" $(for t in $targets; do printf 'tests/fuzz/fuzz-%s ' "$t"; done) >/dev/null

# UBSan findings must stop the fuzzer (by default it prints and goes on).
UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:abort_on_error=1:print_stacktrace=1}
export UBSAN_OPTIONS

work="$dir/fuzz"
crashes="$dir/crashes"
failed=0
for t in $targets; do
    corpus="$work/corpus-$t"
    artifacts="$work/artifacts-$t"
    log="$work/fuzz-$t.log"
    mkdir -p "$corpus"
    rm -rf "$artifacts"
    mkdir -p "$artifacts"
    # A copy: the fuzzer adds files to its corpus, and never in the source tree.
    cp tests/fuzz/corpus/"$t"/* "$corpus"/
    for f in tests/fuzz/regressions/"$t"/*; do
        if [ -f "$f" ]; then cp "$f" "$corpus"/; fi
    done
    dict=""
    if [ -f "tests/fuzz/$t.dict" ]; then dict="-dict=tests/fuzz/$t.dict"; fi
    echo "== fuzz-$t: $secs s"
    rc=0
    # physics reads at most 1 + 8 x 12 bytes (fuzz_physics.c): longer inputs waste mutations.
    maxlen=65536
    if [ "$t" = physics ]; then maxlen=128; fi
    "$dir/tests/fuzz/fuzz-$t" -max_total_time="$secs" -max_len="$maxlen" -timeout=60 \
        -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" $dict \
        "$corpus" >"$log" 2>&1 || rc=$?
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
    rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -n 1)
    echo "fuzz-$t: ${execs:-?} executions, ${rate:-?} exec/s, peak RSS ${rss:-?} MB," \
         "corpus $(ls "$corpus" | wc -l) files (log: $log)"
    found=$(ls "$artifacts")
    if [ "$rc" -ne 0 ] || [ -n "$found" ]; then
        failed=1
        echo "fuzz-$t: FAILED (libFuzzer exit status $rc)" >&2
        grep -E 'ERROR|runtime error|SUMMARY|invariant broken|==[0-9]+==' "$log" | head -n 20 >&2 || true
        if [ -n "$found" ]; then
            mkdir -p "$crashes"
            for a in $found; do
                cp "$artifacts/$a" "$crashes/$t-$a"
                echo "  artifact: $crashes/$t-$a" >&2
                echo "    reproduce: $dir/tests/fuzz/fuzz-$t $crashes/$t-$a" >&2
                echo "    add it: cp $crashes/$t-$a tests/fuzz/regressions/$t/<what-it-is>" >&2
            done
        fi
    fi
done

if [ "$failed" -ne 0 ]; then
    echo "fuzz: FAILED; add each artifact under tests/fuzz/regressions/<target>/ once it is fixed" >&2
    exit 1
fi
fuzz_ok=1
echo "fuzz: no crash in $secs s per target"
