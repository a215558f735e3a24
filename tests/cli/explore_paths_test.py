#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# kcsteer explore's evaluation paths and row format: the batch path (include/kcsteer/batch.h)
# and the scalar path (kcs_spec_eval, forced with KCSTEER_EXPLORE_SCALAR=1) give the same
# bytes, rows and summary, for any --jobs; every number in a row is the shortest decimal
# that reads back to the same double (checked against Python's repr, which is David Gay's
# shortest round trip, an independent implementation); --no-rows writes the statistics
# only; the output directory and TMPDIR never hold more than the one output file.
# usage: explore_paths_test.py KCSTEER SOURCE_ROOT      (TAP output)
import json
import os
import re
import subprocess
import sys
import tempfile
import time

import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
WIDE = "tests/data/explore/batch-wide.yaml"


def run(*args, scalar=False, show=False):
    env = dict(os.environ)
    env.pop("KCSTEER_EXPLORE_SCALAR", None)
    if scalar:
        env["KCSTEER_EXPLORE_SCALAR"] = "1"
    if show:
        env["KCSTEER_EXPLORE_SHOW_PATH"] = "1"
    p = subprocess.run([KCS, *args], cwd=ROOT, capture_output=True, timeout=600, env=env)
    return p.returncode, p.stdout, p.stderr.decode()


def outputs(d, tag, args, scalar=False):
    o, s = os.path.join(d, tag + ".rows"), os.path.join(d, tag + ".json")
    rc, _, err = run(*args, "-o", o, "--summary", s, scalar=scalar)
    if rc != 0:
        return None, None, err
    return open(o, "rb").read(), open(s, "rb").read(), err


def test_paths(d):
    """The batch path and the scalar path give the same bytes."""
    for spec, samples, methods in (("specs/sedan-tolerance.yaml", "20000", ("montecarlo", "lhs")),
                                   (WIDE, "6000", ("montecarlo", "lhs", "grid", "sobol"))):
        for fmt in ("csv", "json"):
            for m in methods:
                args = ("explore", spec, "--samples", samples, "--method", m, "--format", fmt)
                rb, sb, eb = outputs(d, "b", args)
                rs, ss, es = outputs(d, "s", args, scalar=True)
                name = f"{os.path.basename(spec)} {m} {fmt}"
                check(f"{name}: batch and scalar paths, the same rows", rb and rb == rs, (eb[-300:], es[-300:]))
                check(f"{name}: batch and scalar paths, the same summary and text", sb and sb == ss and eb == es)


def test_wide_covers_both_sides(d):
    """The wide spec has understeering samples (no critical speed: an empty cell) and
    oversteering ones (no characteristic speed), so both speed-target cases are compared."""
    rc, out, err = run("explore", WIDE, "--samples", "6000", "--method", "lhs")
    rows = out.decode().splitlines()
    head = rows[0].split(",")
    ic, iu = head.index("characteristic_speed_mps"), head.index("critical_speed_mps")
    cells = [r.split(",") for r in rows[1:]]
    no_char = sum(1 for c in cells if c[ic] == "")
    no_crit = sum(1 for c in cells if c[iu] == "")
    check("wide spec: understeering and oversteering samples both present",
          rc == 0 and len(cells) == 6000 and no_char > 50 and no_crit > 50 and no_char + no_crit <= 6000,
          (rc, no_char, no_crit, err[-300:]))


def test_which_path(d):
    """KCSTEER_EXPLORE_SHOW_PATH says when and why the scalar path is taken."""
    rc, _, err = run("explore", "specs/sedan-tolerance.yaml", "--samples", "10", show=True)
    check("sedan-tolerance takes the batch path", rc == 0 and "scalar path" not in err, err[-300:])
    rc, _, err = run("explore", "specs/sedan-targets.yaml", "--samples", "10", show=True)
    check("sedan-targets takes the scalar path, saying why",
          rc == 0 and err.startswith("kcsteer explore: the scalar path: target 5 (critical_speed_mps) is not at "
                                     "ay = 0\n"), err[-300:])
    rc, _, err = run("explore", "specs/sedan-infeasible.yaml", "--samples", "10", show=True)
    check("sedan-infeasible takes the scalar path (a steering-system field is free)",
          rc == 0 and err.startswith("kcsteer explore: the scalar path: the batch path cannot vary "
                                     "'steering.torsion_bar_stiffness' (it needs a per-design roll or "
                                     "steering-system solve); evaluate such designs one at a time\n"), err[-300:])


def test_jobs(d):
    """--jobs 1, 2, 3 give the same bytes on the batch path, CSV and JSON."""
    for fmt in ("csv", "json"):
        got = []
        for jobs in ("1", "2", "3"):
            got.append(outputs(d, "j" + jobs, ("explore", "specs/sedan-tolerance.yaml", "--samples", "30000",
                                               "--format", fmt, "--jobs", jobs))[:2])
        check(f"sedan-tolerance {fmt}: --jobs 1, 2, 3 give the same rows and summary",
              got[0][0] and got[0] == got[1] == got[2])


def test_jobs_through_pipes(d):
    """With 40 workers a worker's shared slots (16 MiB over all of them) are smaller than its
    chunk of three blocks' rows, so the chunks go through the pipes instead: the same bytes
    as --jobs 1, and so for the statistics alone (--no-rows: chunks of 16 blocks)."""
    one = outputs(d, "p1", ("explore", "specs/sedan-tolerance.yaml", "--samples", "150000", "--jobs", "1"))[:2]
    many = outputs(d, "p40", ("explore", "specs/sedan-tolerance.yaml", "--samples", "150000", "--jobs", "40"))[:2]
    check("sedan-tolerance: --jobs 40 (chunks through the pipes) gives the rows and summary of --jobs 1",
          one[0] and one == many)
    got = []
    for jobs in ("1", "2", "7"):
        summ = os.path.join(d, f"nr{jobs}.json")
        rc, _, err = run("explore", "specs/sedan-tolerance.yaml", "--samples", "70001", "--no-rows", "--summary", summ,
                         "--jobs", jobs)
        with open(summ, "rb") as f:
            got.append((rc, f.read(), err))
    check("--no-rows: --jobs 1, 2, 7 give the same summary (70001 samples: a short last group)",
          got[0][0] == 0 and b'"done": 70001' in got[0][1] and got[0] == got[1] == got[2], got[0][2][-300:])


def digits(s):
    """Significant digits of a decimal string."""
    m = s.lstrip("-").split("e")[0].replace(".", "").lstrip("0").rstrip("0")
    return m


def test_shortest(d):
    """Every number in the rows is as short as Python's shortest round trip (repr) of the
    value it reads as, and the rows carry the digits a round trip needs: a random double
    wants 15 to 17 significant digits, so most cells have more than 12 (%.12g, which does not
    round-trip, never had more). The formatter's round trip itself is test_numfmt.c's."""
    bad, count, long_cells = [], 0, 0
    for spec in ("specs/sedan-tolerance.yaml", WIDE):
        rc, out, err = run("explore", spec, "--samples", "3000", "--method", "lhs")
        for row in out.decode().splitlines()[1:]:
            for cell in row.split(",")[1:]:
                if cell == "":
                    continue
                count += 1
                v = float(cell)
                long_cells += len(digits(cell)) > 12
                if digits(cell) != digits(repr(v)) and len(bad) < 5:
                    bad.append((cell, repr(v)))
    check("rows: every number is the shortest round trip (as repr)", count > 30000 and not bad, (count, bad))
    check("rows: most numbers need more than 12 significant digits to read back", long_cells > count // 2,
          (long_cells, count))


def test_no_rows(d):
    """--no-rows: nothing on standard output, the same statistics as a run with rows."""
    args = ("explore", WIDE, "--samples", "5000")
    s1, s2 = os.path.join(d, "rows.json"), os.path.join(d, "norows.json")
    rc1, out1, err1 = run(*args, "--summary", s1)
    rc2, out2, err2 = run(*args, "--summary", s2, "--no-rows")
    check("--no-rows: exit 0, no rows", rc1 == 0 and rc2 == 0 and out2 == b"" and out1.count(b"\n") == 5001,
          err2[-300:])
    check("--no-rows: the same summary and text statistics",
          rc2 == 0 and open(s1, "rb").read() == open(s2, "rb").read() and err1 == err2)
    rc, out, err = run(*args, "--no-rows", "-o", os.path.join(d, "x.csv"))
    check("--no-rows with -o: a usage error",
          rc == 2 and err == f"kcsteer explore: --no-rows writes no rows: -o '{d}/x.csv' has nothing to hold\n"
          "Try 'kcsteer explore --help'.\n" and not os.path.exists(os.path.join(d, "x.csv")), (rc, err))


def test_file_count(d):
    """While 300 000 samples stream (--jobs 1 and 3), the output directory holds at most
    one file (the output's temporary) and TMPDIR none; after the run, the output only."""
    for jobs in ("1", "3"):
        outdir, tmp = os.path.join(d, "out" + jobs), os.path.join(d, "tmp" + jobs)
        os.mkdir(outdir)
        os.mkdir(tmp)
        env = dict(os.environ, TMPDIR=tmp)
        p = subprocess.Popen([KCS, "explore", "specs/sedan-tolerance.yaml", "--samples", "300000", "--jobs", jobs,
                              "-o", os.path.join(outdir, "mc.csv")], cwd=ROOT, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, env=env)
        most_out, most_tmp, polls = 0, 0, 0
        while p.poll() is None:
            most_out = max(most_out, len(os.listdir(outdir)))
            most_tmp = max(most_tmp, len(os.listdir(tmp)))
            polls += 1
            time.sleep(0.01)
        check(f"--jobs {jobs}: at most one file in the output directory, none in TMPDIR, during the run",
              p.returncode == 0 and most_out <= 1 and most_tmp == 0, (p.returncode, polls, most_out, most_tmp))
        check(f"--jobs {jobs}: the output alone after the run",
              os.listdir(outdir) == ["mc.csv"] and os.listdir(tmp) == [], (os.listdir(outdir), os.listdir(tmp)))


def main():
    with tempfile.TemporaryDirectory() as d:
        tap.run_in_dirs(d, test_paths, test_wide_covers_both_sides, test_which_path, test_jobs,
                        test_jobs_through_pipes, test_shortest, test_no_rows, test_file_count)
    tap.emit(max_lines=8, last_lines=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
