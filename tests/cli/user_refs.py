#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# What a user reads cites only what a user can find: this repository, a textbook, a
# standard. Scanned: README, docs/, designs/, specs/, the public headers, tools/, the CLI
# sources (their --help texts) and the report writers (captions), the kept example reports
# (Markdown and chart text), and the --help output of every command. A line fails when it
#  * names a path that leaves the repository ("../x" above the root, /work/ of the build machine),
#  * names a Markdown file that is not in the repository (a notes file kept elsewhere), or
#  * cites a seed text ("seed 000", "(seed 001)", "seed-style", "the seed's ...", "[S2]").
# "--seed S" and "random seed" (the exploration's random seed) are not citations.
# usage: user_refs.py KCSTEER SOURCE_ROOT       (TAP output)
import glob
import os
import re
import subprocess
import sys
import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])

SEED = re.compile(r"\bseed[ -]?0\d\d|\bseed[- ](?:style|designs?|texts?|tables?|plots?|curves?|notes?)\b"
                  r"|\bthe seeds?\b(?!\s+(?:S\b|of the random))|\bseeds/|\[S[0-2]\]", re.I)
OUTSIDE = re.compile(r"(?<![\w.])/work/|\.\./[\w.-]+")
MARKDOWN = re.compile(r"[\w./-]*[\w-]\.md\b")
# Output files a report writes (docs describe them), not files of the repository.
OUTPUT_MD = {"report.md"}
# The one test-environment path allowed: the README says where the yaml-suite tests look
# for the YAML test suite by default (a checkout beside the source tree, not a citation).
ALLOWED = [("README.md", "../shared/yaml-test-suite")]


def problems(text, where, base_dir):
    """The offending citations in @p text: (line number, what, the text)."""
    out = []
    for no, line in enumerate(text.splitlines(), 1):
        for a_file, allowed in ALLOWED:
            if where == a_file:
                line = line.replace(allowed, "")
        for m in SEED.finditer(line):
            out.append((no, "seed text", m.group(0)))
        for m in OUTSIDE.finditer(line):
            tok = m.group(0)
            if tok.startswith(".."):
                dest = os.path.normpath(os.path.join(base_dir, tok))
                if dest == ROOT or dest.startswith(ROOT + os.sep):
                    continue
            out.append((no, "path outside the repository", tok))
        for m in MARKDOWN.finditer(line):
            tok = m.group(0)
            if os.path.basename(tok) in OUTPUT_MD:
                continue
            cands = [os.path.join(ROOT, tok), os.path.join(base_dir, tok),
                     os.path.join(ROOT, "docs", tok)]
            if not any(os.path.isfile(c) for c in cands):
                out.append((no, "Markdown file not in the repository", tok))
    return out


def user_files():
    pats = ["README.md", "docs/**/*.md", "designs/*.yaml", "specs/*", "include/kcsteer/*.h",
            "tools/*.sh", "src/cli/*.c", "src/cli/*.h", "src/report/*.c",
            "reports/README.md", "reports/examples.txt", "reports/*/report.md",
            "reports/*/plots/*.svg"]
    files = []
    for p in pats:
        files += glob.glob(os.path.join(ROOT, p), recursive=True)
    return sorted(set(f for f in files if os.path.isfile(f)))


def main():
    # The detector itself: each kind of bad citation is caught, the legitimate ones are not.
    bad = ["Handling diagram (seed 001): ay vs L/R - delta",
           "name: 1949 Buick (seed 000)",
           "sources as in sedan.yaml ([P..] = ../shared/PHYSICS.md section, [S2] = seed 002)",
           "[P10]  /work/shared/PHYSICS.md section 10",
           "torsion bars 1.5-2.5 N*m/deg (TOOLCHAIN.md G7)",
           "when comparing with the seed plot use compliance_steer_deg",
           "A seed-style design needs only the 2-DOF data"]
    for s in bad:
        check(f"detector flags {s!r}", problems(s, "x", ROOT))
    good = ["kcsteer explore --method montecarlo --seed S", "random seed (default 1)",
            "see docs/physics.md section 3.4 and reports/README.md", "Gillespie (SAE, 1992) ch. 6",
            "writes NAME/report.md", "kcsteer report FILE -o /tmp/kcsteer-report"]
    for s in good:
        check(f"detector passes {s!r}", not problems(s, "x", ROOT), problems(s, "x", ROOT))

    files = user_files()
    check("user-facing files found", len(files) > 50, len(files))
    for f in files:
        rel = os.path.relpath(f, ROOT)
        found = problems(open(f, encoding="utf-8", errors="replace").read(), rel, os.path.dirname(f))
        check(f"{rel} cites only what a user can find", not found,
              "; ".join(f"{rel}:{no}: {what}: {tok!r}" for no, what, tok in found[:8]))

    top = subprocess.run([KCS, "--help"], capture_output=True, text=True, timeout=60)
    commands = re.findall(r"^  ([a-z][a-z-]+) ", top.stdout, re.M)
    check("kcsteer --help lists the commands", top.returncode == 0 and len(commands) >= 10, commands)
    for cmd in [None] + commands:
        args = [KCS, "--help"] if cmd is None else [KCS, cmd, "--help"]
        p = subprocess.run(args, capture_output=True, text=True, timeout=60)
        found = problems(p.stdout + p.stderr, "--help", ROOT)
        name = "kcsteer --help" if cmd is None else f"kcsteer {cmd} --help"
        check(f"{name} cites only what a user can find", p.returncode == 0 and not found,
              (p.returncode, found[:8]))

    return 1 if tap.emit() else 0


sys.exit(main())
