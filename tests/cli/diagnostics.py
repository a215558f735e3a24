#!/usr/bin/env python3
"""Bad-input diagnostics suite (TAP).

usage: diagnostics.py KCSTEER SOURCE_ROOT [COMMAND DIR]

For every DIR/X.yaml (default tests/data/bad), runs `KCSTEER COMMAND DIR/X.yaml`
(default command: check; tests/data/bad-spec uses check-spec, tests/data/warn
`check --strict`: COMMAND is split at spaces) with cwd = SOURCE_ROOT
and requires exit status 1 and stderr byte-for-byte equal to DIR/X.err. Every .yaml
needs a .err and every .err a .yaml.
"""
import difflib
import os
import subprocess
import sys
import tap
from tap import check, kcs_command

BAD = os.path.join("tests", "data", "bad")


def main():
    if len(sys.argv) not in (3, 5):
        print("usage: diagnostics.py KCSTEER SOURCE_ROOT [COMMAND DIR]", file=sys.stderr)
        print("1..0 # SKIP bad arguments")
        return 0
    exe = os.path.abspath(sys.argv[1])
    root = sys.argv[2]
    command, bad = (sys.argv[3], sys.argv[4]) if len(sys.argv) == 5 else ("check", BAD)
    bad_dir = os.path.join(root, bad)
    names = sorted(os.listdir(bad_dir)) if os.path.isdir(bad_dir) else []
    stems_yaml = {n[:-5] for n in names if n.endswith(".yaml")}
    stems_err = {n[:-4] for n in names if n.endswith(".err")}

    for stem in sorted(stems_yaml | stems_err):
        rel = os.path.join(bad, stem + ".yaml")
        if stem not in stems_err:
            check(rel, False, "missing expected-output file %s.err" % stem)
            continue
        if stem not in stems_yaml:
            check(rel, False, "%s.err has no %s.yaml" % (stem, stem))
            continue
        with open(os.path.join(bad_dir, stem + ".err"), "rb") as f:
            want = f.read()
        diag = []
        try:
            r = subprocess.run(kcs_command(exe, *command.split(), rel), cwd=root, stdin=subprocess.DEVNULL,
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=30)
        except subprocess.TimeoutExpired:
            check(rel, False, "timed out after 30 s")
            continue
        got = r.stderr
        if r.returncode != 1:
            if r.returncode < 0:
                diag.append("killed by signal %d (expected exit status 1)" % -r.returncode)
            else:
                diag.append("exit status %d (expected 1)" % r.returncode)
        if got != want:
            diag.append("stderr differs from %s.err:" % stem)
            w = want.decode("utf-8", "backslashreplace").splitlines()
            g = got.decode("utf-8", "backslashreplace").splitlines()
            diag.extend(difflib.unified_diff(w, g, "expected", "actual", lineterm=""))
            if w == g:
                diag.append("(differs only in the final newline or line endings)")
        check(rel, not diag, "\n".join(diag))

    tap.emit(max_lines=100000)
    sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
