#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# The example reports in reports/ (listed in reports/examples.txt) are golden files: each is
# regenerated in a temporary directory and compared with the committed one. Kept are the
# files a git host shows (report.md, plots/*.svg, data/*.csv, the manifest); index.html
# (which inlines the same SVGs) and data/*.json (the CSV again) are made here and by
# tools/demo.sh, never kept. Compared: the same kept files; the Markdown word for word, with
# every number within one unit of its last printed digit (tables print 4 to 6 digits: a
# rounding flip is tolerated, a change is not); the CSV files with every number within 1e-6
# relative. reports/ stays within 4 MB. `meson compile -C build reports` regenerates them
# after an intended change.
# usage: report_sync.py KCSTEER SOURCE_ROOT       (TAP output)
import os
import re
import shlex
import subprocess
import sys
import tempfile
import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
# Made from the same run, not kept in reports/ (tools/reports.sh removes them).
GENERATED_ONLY = re.compile(r"^(index\.html|data/[^/]+\.json)$")
SIZE_LIMIT = 4_000_000  # bytes of reports/, the target
NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def ulp(token):
    """One unit in the last printed digit of a number as written: 0.001 for "2.507"."""
    mant, _, exp = token.lower().partition("e")
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    return 10.0 ** ((int(exp) if exp else 0) - decimals)


def split(text):
    """The text with its numbers taken out, and the numbers with their last-digit units."""
    tokens = NUMBER.findall(text)
    return NUMBER.sub("#", text), [(float(x), ulp(x)) for x in tokens]


def compare(a, b, rel, abs_=1e-9):
    """None when a and b agree: same words, numbers within tolerance; else where they differ.
    rel None: within one unit of the last printed digit (tables round to 4-6 digits)."""
    ta, na = split(a)
    tb, nb = split(b)
    if ta != tb:
        la, lb = ta.splitlines(), tb.splitlines()
        for i, (x, y) in enumerate(zip(la, lb)):
            if x != y:
                return f"line {i + 1}: {x[:160]!r} != {y[:160]!r}"
        return f"{len(la)} lines != {len(lb)} lines"
    for i, ((x, ux), (y, uy)) in enumerate(zip(na, nb)):
        tol = 1.01 * max(ux, uy) if rel is None else rel * max(abs(x), abs(y))
        if abs(x - y) > abs_ + tol:
            return f"number {i}: {x} != {y}"
    return None


def files_of(top):
    out = []
    for d, _, fs in os.walk(top):
        out += [os.path.relpath(os.path.join(d, f), top) for f in fs]
    return sorted(out)


def main():
    examples = []
    for line in open(os.path.join(ROOT, "reports", "examples.txt")):
        if line.strip() and not line.startswith("#"):
            name, *args = line.split()
            examples.append((name, args))
    check("examples listed", len(examples) >= 5, examples)
    with tempfile.TemporaryDirectory() as tmp:
        for name, args in examples:
            kept, made = os.path.join(ROOT, "reports", name), os.path.join(tmp, name)
            cmd = shlex.split(os.environ.get("KCS_WRAP", "")) + [KCS, "report", *args, "-o", made]
            p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300)
            check(f"{name}: regenerated", p.returncode in (0, 3) and os.path.isdir(made), p.stderr)
            if not os.path.isdir(made):
                continue
            check(f"{name}: committed in reports/", os.path.isdir(kept))
            if not os.path.isdir(kept):
                continue
            fm_all = files_of(made)
            fk = [f for f in files_of(kept) if not GENERATED_ONLY.match(f)]
            fm = [f for f in fm_all if not GENERATED_ONLY.match(f)]
            check(f"{name}: the same files", fk == fm, sorted(set(fk) ^ set(fm)))
            check(f"{name}: index.html made, charts inlined",
                  "index.html" in fm_all and open(os.path.join(made, "index.html")).read().count("<svg")
                  == sum(f.startswith("plots/") for f in fm))
            json_made = sorted(f[:-5] for f in fm_all if f.startswith("data/") and f.endswith(".json"))
            csv_kept = sorted(f[:-4] for f in fk if f.startswith("data/") and f.endswith(".csv"))
            check(f"{name}: each data/*.json made has its data/*.csv kept", json_made == csv_kept,
                  sorted(set(json_made) ^ set(csv_kept)))
            for rel in fm:
                if rel not in fk or rel.endswith(".svg") or rel == ".kcsteer-report":
                    continue
                a = open(os.path.join(kept, rel)).read()
                b = open(os.path.join(made, rel)).read()
                diff = compare(a, b, None if rel == "report.md" else 1e-6)
                check(f"{name}/{rel} in sync", diff is None,
                      f"{diff}; run `meson compile -C build reports` after an intended change")
    kept_bytes = 0
    for d, _, fs in os.walk(os.path.join(ROOT, "reports")):
        for f in fs:
            rel = os.path.relpath(os.path.join(d, f), os.path.join(ROOT, "reports"))
            if not GENERATED_ONLY.match(rel.split(os.sep, 1)[-1]):
                kept_bytes += os.path.getsize(os.path.join(d, f))
    check(f"reports/ is at most {SIZE_LIMIT} bytes", kept_bytes <= SIZE_LIMIT, kept_bytes)
    return 1 if tap.emit() else 0


sys.exit(main())
