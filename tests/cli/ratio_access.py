#!/usr/bin/env python3
"""Every steering ratio goes through kcs_steering_ratio() (given, or steering_arm / rack gain).

Fails when a C source outside the accessor reads the kcs_steering 'ratio' field directly:
`x.steering.ratio`, `x->steering.ratio`, or `s->ratio` / `s.ratio` on a variable declared
as a kcs_steering. Allowed: the accessor itself, the validator that checks a given ratio
against steering_arm / rack gain (design.c, which comes before the steering module), and
the schema table that stores the field (design_schema.c).
Usage: ratio_access.py SOURCE_ROOT
"""
import os
import re
import sys

ALLOWED_FILES = {"src/design/design.c", "src/design/design_schema.c"}
ACCESSOR = ("src/model/steering.c", "kcs_steering_ratio")


def strip(code):
    """Drop comments and string literals (keeping newlines) so only code is searched."""
    pat = re.compile(r'//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'', re.S)
    return pat.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), code)


def function_span(code, name):
    """Character range of the body of function NAME (its definition), or None."""
    m = re.search(r"\b%s\s*\([^;{]*\)\s*\{" % name, code)
    if not m:
        return None
    depth, i = 0, m.end() - 1
    while i < len(code):
        depth += {"{": 1, "}": -1}.get(code[i], 0)
        if depth == 0:
            return (m.start(), i)
        i += 1
    return None


def readers(rel, code):
    names = set(re.findall(r"\bkcs_steering\s*\*?\s*(?:const\s+)?\*?\s*(\w+)", code))
    pats = [r"\bsteering\s*(?:\.|->)\s*ratio\b"]
    if names:
        pats.append(r"\b(?:%s)\s*(?:\.|->)\s*ratio\b" % "|".join(sorted(names)))
    span = function_span(code, ACCESSOR[1]) if rel == ACCESSOR[0] else None
    found = []
    for p in pats:
        for m in re.finditer(p, code):
            if span and span[0] <= m.start() <= span[1]:
                continue
            found.append((code.count("\n", 0, m.start()) + 1, m.group(0)))
    return found


def main():
    root = sys.argv[1]
    bad, n_files, accessor_reads = [], 0, 0
    for top in ("src", "bench", "tools"):
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            for f in sorted(files):
                if not f.endswith((".c", ".h")):
                    continue
                path = os.path.join(dirpath, f)
                rel = os.path.relpath(path, root)
                code = strip(open(path, encoding="utf-8").read())
                n_files += 1
                if rel == ACCESSOR[0]:
                    span = function_span(code, ACCESSOR[1])
                    if span:
                        accessor_reads = len(re.findall(r"->\s*ratio\b", code[span[0]:span[1]]))
                if rel in ALLOWED_FILES:
                    continue
                bad += ["%s:%d: reads the steering ratio field directly (%s); use "
                        "kcs_steering_ratio()" % (rel, line, text) for line, text in readers(rel, code)]
    print("1..2")
    print(("ok" if accessor_reads > 0 else "not ok") +
          " 1 - the accessor kcs_steering_ratio() reads the field (%d reads)" % accessor_reads)
    for b in bad:
        print("# " + b)
    print(("not ok" if bad else "ok") + " 2 - no other source of %d reads the ratio field" % n_files)
    return 1 if bad or not accessor_reads else 0


if __name__ == "__main__":
    sys.exit(main())
