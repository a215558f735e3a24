#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Hostile-but-schema-valid designs: vary each numeric value of the bundled designs over
decades (0, 1e-300, 1e300, negatives, x1e3, x1e-3), keep those that pass `kcsteer check`,
run the analyses on them and classify what comes out.

usage: hostile.py KCSTEER [--designs sedan,sedan-nonlinear,...] [--out DIR] [--limit N]
Prints one line per finding and a summary: inputs that pass check, and of those how many are
analysed, refused with a located message, refused without a location, print nan/inf, or exit
with a status outside the README's table.
"""
import argparse
import os
import re
import subprocess
import sys

COMMANDS = [["budget"], ["trim", "--speed", "20m/s", "--ay", "0.3"], ["dynamics", "--speeds", "20,30m/s"],
            ["response", "--speed", "20m/s"], ["roll"], ["sweep", "--step", "0.25"], ["steering"],
            ["oncentre"]]
VARIANTS = ["0", "1e-300", "1e300", "-1", "NEG", "X1e3", "X1e-3"]
NUM = re.compile(r"^(\s*(?:- )?[a-z_0-9]+:\s+)(-?[0-9][0-9.e+-]*)(\s*[^#\n{\[]*)(.*)$")
BADNUM = re.compile(r"(?<![A-Za-z_])(-?nan|-?inf(inity)?)(?![A-Za-z_])", re.I)
LOCATED = re.compile(r"^[^:\s]+\.yaml:\d+:\d+: (error|warning|note): ", re.M)


def variants(text):
    lines = text.split("\n")
    for i, line in enumerate(lines):
        m = NUM.match(line)
        if not m:
            continue
        v = float(m.group(2))
        for var in VARIANTS:
            if var == "NEG":
                new = repr(-v) if v else None
            elif var.startswith("X"):
                new = repr(v * float(var[1:])) if v else None
            else:
                new = var
            if new is None or new == m.group(2):
                continue
            out = list(lines)
            out[i] = m.group(1) + new + m.group(3) + m.group(4)
            yield "%d:%s:%s" % (i + 1, line.strip().split(":")[0], var), "\n".join(out)


def run(exe, args, path):
    try:
        p = subprocess.run([exe, args[0], path] + args[1:], capture_output=True, text=True,
                           timeout=120)
        return p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired:
        return -999, "", "timeout"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("kcsteer")
    ap.add_argument("--designs", default="sedan,sedan-nonlinear,buick-1949,arbitrary-oversteer")
    ap.add_argument("--out", default="/tmp/kcsteer-hostile")
    ap.add_argument("--limit", type=int, default=0)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    counts = dict(valid=0, analysed=0, located=0, unlocated=0, nan=0, badexit=0, mixed=0)
    n = 0
    for name in a.designs.split(","):
        text = open(os.path.join(root, "designs", name + ".yaml")).read()
        for tag, body in variants(text):
            n += 1
            if a.limit and n > a.limit:
                break
            path = os.path.join(a.out, "%s-%s.yaml" % (name, re.sub(r"[^A-Za-z0-9.-]", "_", tag)))
            with open(path, "w") as f:
                f.write(body)
            rc, _, _ = run(a.kcsteer, ["check"], path)
            if rc != 0:
                os.remove(path)
                continue
            counts["valid"] += 1
            statuses, problems = set(), []
            for cmd in COMMANDS:
                rc, out, err = run(a.kcsteer, cmd, path)
                statuses.add(rc)
                if BADNUM.search(out) or BADNUM.search(err):
                    problems.append("%s: nan/inf in output (exit %d): %s" % (cmd[0], rc, (
                        BADNUM.search(err) and err.strip().splitlines()[0][:160]) or "stdout"))
                if rc not in (0, 1, 2, 3, 4, 70, 130):
                    problems.append("%s: exit %d %s" % (cmd[0], rc, err.strip()[:160]))
                # Bad input (1) must be located; usage (2, an option out of range for this
                # design) and no result (3) name the option or the file.
                if rc == 1 and not LOCATED.search(err):
                    problems.append("%s: exit %d, no location: %s" % (cmd[0], rc, err.strip()[:200]))
            if problems:
                print("%s:\n  %s" % (os.path.basename(path), "\n  ".join(problems)))
            if statuses == {0}:
                counts["analysed"] += 1
            if any("nan/inf" in p for p in problems):
                counts["nan"] += 1
            if any("no location" in p for p in problems):
                counts["unlocated"] += 1
            elif 0 not in statuses or len(statuses) > 1:
                counts["located"] += 1
            if len(statuses - {0}) > 1:
                counts["mixed"] += 1
    print("summary: %(valid)d pass check; %(analysed)d analysed by every command; "
          "%(unlocated)d refused as bad input (exit 1) somewhere without a location; "
          "%(nan)d print nan/inf; %(mixed)d get different failure statuses from different "
          "commands" % counts)
    return 0


if __name__ == "__main__":
    sys.exit(main())
