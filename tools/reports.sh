#!/bin/sh
# SPDX-License-Identifier: MIT
# Regenerate the example reports listed in reports/examples.txt with the kcsteer given
# (default build/src/cli/kcsteer). Run by `meson compile -C build reports`.
# usage: sh tools/reports.sh [KCSTEER]
set -eu
cd "$(dirname "$0")/.."
k=${1:-build/src/cli/kcsteer}
case $k in /*) ;; *) k=$PWD/$k ;; esac
grep -v '^#' reports/examples.txt | while read -r name args; do
    [ -n "$name" ] || continue
    # shellcheck disable=SC2086
    "$k" report $args -o "reports/$name" || [ $? -eq 3 ] # 3: a spec whose targets conflict
done
