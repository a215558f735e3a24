#!/bin/sh
# SPDX-License-Identifier: MIT
# Regenerate the example reports listed in reports/examples.txt with the kcsteer given
# (default build/src/cli/kcsteer). Run by `meson compile -C build reports`.
# Each is kept once, in the form a git host shows: report.md, plots/*.svg, data/*.csv and
# the manifest. The self-contained index.html inlines the same SVGs and data/*.json repeats
# the CSV, so both are removed here; tools/demo.sh and the report-sync test make them.
# usage: sh tools/reports.sh [KCSTEER]
set -eu
cd "$(dirname "$0")/.."
k=${1:-build/src/cli/kcsteer}
case $k in /*) ;; *) k=$PWD/$k ;; esac
grep -v '^#' reports/examples.txt | while read -r name args; do
    [ -n "$name" ] || continue
    # shellcheck disable=SC2086
    "$k" report $args -o "reports/$name" || [ $? -eq 3 ] # 3: a spec whose targets conflict
    rm -f "reports/$name/index.html" "reports/$name"/data/*.json
done
