#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# kcsteer explore at scale (docs/explore.md "Speed"): 1e6 Monte Carlo samples of
# specs/sedan-tolerance.yaml (the batch path), statistics only (--no-rows --summary), every
# row to /dev/null and to a file, and --jobs 2 against --jobs 1; best of REPEAT runs, by the
# wall clock and by the CPU time of kcsteer and its workers, with the load average.
# usage: bench_explore.py KCSTEER SOURCE_ROOT [SAMPLES] [REPEAT]
import os
import resource
import subprocess
import sys
import tempfile
import time

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
SAMPLES = sys.argv[3] if len(sys.argv) > 3 else "1000000"
REPEAT = int(sys.argv[4]) if len(sys.argv) > 4 else 3


def once(args):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run([KCS, "explore", "specs/sedan-tolerance.yaml", "--samples", SAMPLES, *args], cwd=ROOT,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if p.returncode != 0:
        sys.exit(f"kcsteer explore {' '.join(args)}: exit {p.returncode}")
    return wall, cpu


def best(args):
    runs = [once(args) for _ in range(REPEAT)]
    return min(r[0] for r in runs), min(r[1] for r in runs)


def main():
    with tempfile.TemporaryDirectory() as d:
        cases = [
            ("statistics only (--no-rows --summary)", ["--no-rows", "--summary", os.path.join(d, "s.json")]),
            ("every row, -o /dev/null", ["-o", "/dev/null"]),
            ("every row, -o FILE", ["-o", os.path.join(d, "mc.csv")]),
            ("every row, -o /dev/null, --jobs 2", ["-o", "/dev/null", "--jobs", "2"]),
        ]
        print(f"kcsteer explore specs/sedan-tolerance.yaml --samples {SAMPLES}, best of {REPEAT}; "
              f"load average before: {os.getloadavg()[0]:.2f}, {os.cpu_count()} CPUs")
        res = {}
        for name, args in cases:
            wall, cpu = best(args)
            res[name] = wall
            print(f"  {name:42s} {wall:7.3f} s wall  {cpu:7.3f} s CPU (kcsteer and its workers)")
        j1, j2 = res["every row, -o /dev/null"], res["every row, -o /dev/null, --jobs 2"]
        print(f"  --jobs 2 against --jobs 1 (wall): {j1 / j2:.2f}x; load average after: {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
