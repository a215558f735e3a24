#!/bin/sh
# SPDX-License-Identifier: MIT
# Install the Debian 12 packages kcsteer builds and tests with, if any is missing.
# Sourced by tools/test.sh and tools/demo.sh; uses sudo when not run as root.
# python3-dev and python3-numpy build the Python module (python/). Sourced with KCS_TEST=1
# (tools/test.sh), it adds what the tests need: headless Chromium renders the HTML reports,
# python3-pil decodes its screenshots, python3-pytest runs the Python module's tests.
# KCS_EXTRA_PACKAGES names more that the sourcing script needs (tools/fuzz.sh: clang).
KCS_PACKAGES="build-essential meson ninja-build pkg-config python3 libgsl-dev libyaml-dev coinor-libipopt-dev libplplot-dev fonts-dejavu-core python3-dev python3-numpy"
[ "${KCS_TEST:-0}" = 1 ] && KCS_PACKAGES="$KCS_PACKAGES chromium python3-pil python3-pytest"
KCS_PACKAGES="$KCS_PACKAGES ${KCS_EXTRA_PACKAGES:-}"
kcs_missing=""
for p in $KCS_PACKAGES; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || kcs_missing="$kcs_missing $p"
done
if [ -n "$kcs_missing" ]; then
    if [ "$(id -u)" -eq 0 ]; then kcs_sudo=""; else kcs_sudo="sudo"; fi
    echo "kcsteer: installing:$kcs_missing" >&2
    $kcs_sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $kcs_sudo apt-get install -y -qq $kcs_missing >/dev/null
fi
