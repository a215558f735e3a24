#!/bin/sh
# SPDX-License-Identifier: MIT
# Set up a fresh Debian 12 machine for kcsteer, build it, and run the main job on a bundled
# design: the target-setting report reports/NAME/index.html (open it in a browser).
# usage: sh tools/demo.sh [DESIGN_OR_SPEC]      (default designs/sedan.yaml)
set -eu
cd "$(dirname "$0")/.."
. tools/deps.sh
[ -f build/build.ninja ] || meson setup build >/dev/null
meson compile -C build >/dev/null
file=${1:-designs/sedan.yaml}
name=$(basename "$file" .yaml)
status=0
build/src/cli/kcsteer report "$file" -o "reports/$name" || status=$?
[ "$status" -eq 0 ] || [ "$status" -eq 3 ] || exit "$status" # 3: a spec's targets conflict
echo "report written: reports/$name/index.html (and report.md beside it)"
