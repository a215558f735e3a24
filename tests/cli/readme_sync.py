#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# The README's tour shows real output: rerun every "    $ kcsteer ..." example from the
# source root and compare with the indented block under it.
# usage: readme_sync.py KCSTEER SOURCE_ROOT      (TAP output)
import os
import re
import shlex
import subprocess
import sys
from tap import kcs_command


def main():
    kcs, root = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    lines = open(os.path.join(root, "README.md"), encoding="utf-8").read().splitlines()
    cases = []
    i = 0
    while i < len(lines):
        m = re.match(r"^    \$ (kcsteer .*)$", lines[i])
        if not m:
            i += 1
            continue
        cmd, block = m.group(1), []
        i += 1
        while i < len(lines) and (lines[i].startswith("    ") or lines[i] == ""):
            if lines[i] == "" and (i + 1 >= len(lines) or not lines[i + 1].startswith("    ")):
                break
            block.append(lines[i][4:])
            i += 1
        cases.append((cmd, "\n".join(block).rstrip("\n")))
    print(f"1..{len(cases)}")
    for n, (cmd, want) in enumerate(cases, 1):
        shell = cmd.replace("kcsteer", shlex.join(kcs_command(kcs)), 1) + " 2>&1"
        got = subprocess.run(shell, shell=True, cwd=root, capture_output=True, text=True,
                             timeout=60).stdout.rstrip("\n")
        if got == want:
            print(f"ok {n} - README: {cmd}")
        else:
            print(f"not ok {n} - README: {cmd} (output differs; regenerate the README example)")
            for a, b in zip(want.splitlines(), got.splitlines()):
                if a != b:
                    print(f"# README: {a}\n# actual: {b}")
                    break
    return 0

if __name__ == "__main__":
    sys.exit(main())
