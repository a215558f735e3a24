#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Designs that pass `check` but cannot be analysed (TAP).

usage: unanalysable.py KCSTEER SOURCE_ROOT

Every tests/data/unanalysable/X.yaml is schema-valid (`kcsteer check` exits 0) and every
analysis refuses it the same way: exit status 1 (bad input) and stderr byte-for-byte equal to
X.err, a GNU-style FILE:LINE:COL diagnostic at the design key most responsible (with a note
at the second key), never 'nan' or 'inf'. `compare` names the vehicle instead of the second
key; a refused `report` leaves no directory.
"""
import os
import re
import shlex
import subprocess
import sys
import tempfile
import tap
from tap import check

DIR = os.path.join("tests", "data", "unanalysable")
COMMANDS = [["budget"], ["trim", "--speed", "20m/s", "--ay", "0.3"], ["dynamics", "--speeds", "20m/s"],
            ["response", "--speed", "20m/s"], ["budget", "--ay", "0"], ["sweep"],
            ["steering"], ["oncentre"], ["sensitivity"]]
BADNUM = re.compile(r"(?<![A-Za-z_])(-?nan|-?inf(inity)?)(?![A-Za-z_])", re.I)


def run(exe, root, args):
    cmd = shlex.split(os.environ.get("KCS_WRAP", "")) + [exe] + args
    p = subprocess.run(cmd, cwd=root, stdin=subprocess.DEVNULL, capture_output=True, text=True,
                       timeout=120)
    return p.returncode, p.stdout, p.stderr


def main():
    exe, root = os.path.abspath(sys.argv[1]), sys.argv[2]
    names = sorted(f[:-5] for f in os.listdir(os.path.join(root, DIR)) if f.endswith(".yaml"))
    for stem in names:
        rel = os.path.join(DIR, stem + ".yaml")
        want = open(os.path.join(root, DIR, stem + ".err"), encoding="utf-8").read()
        rc, out, err = run(exe, root, ["check", rel])
        check("%s passes check" % stem, rc == 0, err)
        # The plausibility warnings of the design's values (docs/design-format.md) come
        # first, then the located error.
        lines = want.splitlines()
        warnings = [l for l in lines if re.match(re.escape(rel) + r":\d+:\d+: warning: ", l)]
        error = lines[len(warnings)] if len(lines) > len(warnings) else ""
        check("%s.err is located, no nan/inf" % stem,
              re.match(re.escape(rel) + r":\d+:\d+: error: ", error) is not None
              and lines[:len(warnings)] == warnings and not BADNUM.search(want), want)
        for c in COMMANDS:
            args = [c[0].split()[-1], rel] + c[1:]
            rc, out, err = run(exe, root, args)
            check("%s: %s exits 1 with the located message" % (stem, args[0]),
                  rc == 1 and err == want and not BADNUM.search(out), "exit %d\n%s" % (rc, err))
        rc, out, err = run(exe, root, ["compare", rel, "designs/sedan.yaml"])
        first = "".join(w + "\n" for w in warnings) + error + "\nnote: in vehicle 1 of the comparison\n"
        check("%s: compare exits 1 naming the vehicle" % stem, rc == 1 and err == first,
              "exit %d\n%s" % (rc, err))
        with tempfile.TemporaryDirectory() as d:
            dest = os.path.join(d, "r")
            rc, out, err = run(exe, root, ["report", rel, "-o", dest])
            check("%s: report exits 1, writes nothing" % stem,
                  rc == 1 and err == want and not os.path.exists(dest), "exit %d\n%s" % (rc, err))
    return 1 if tap.emit(max_lines=8) else 0


if __name__ == "__main__":
    sys.exit(main())
