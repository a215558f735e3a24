#!/bin/sh
# SPDX-License-Identifier: MIT
# Set up a fresh Debian 12 machine for kcsteer, build with warnings as errors, and run the
# whole test suite. Usage: sh tools/test.sh [BUILD_DIR] [extra meson setup options...]
set -eu
cd "$(dirname "$0")/.."
KCS_TEST=1 . tools/deps.sh
dir=${1:-build}
[ $# -gt 0 ] && shift
if [ -f "$dir/build.ninja" ]; then
    meson setup --reconfigure --werror "$dir" "$@" >/dev/null
else
    meson setup --werror "$dir" "$@" >/dev/null
fi
meson compile -C "$dir"
meson test -C "$dir" --print-errorlogs
