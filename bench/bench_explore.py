#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# kcsteer explore at scale (docs/explore.md "Speed"): 1e6 Monte Carlo samples of
# specs/sedan-tolerance.yaml (the batch path), statistics only (--no-rows --summary), every
# row to standard output (> /dev/null) and to a file; best of REPEAT runs by the wall clock
# and by the CPU time of kcsteer and its workers, with the load average.
#
# Then --jobs 2 against --jobs 1, in paired runs (1, 2, 1, 2, ...), for the three cases of
# the target ("--jobs 2 >= 1.8x faster than --jobs 1 on an idle machine"): every row
# to -o FILE (the file of the previous run removed first, outside the timing: replacing an
# existing file adds its deletion to any writer), every row to standard output > /dev/null,
# and the statistics only. Printed: the speed-up by the wall clock, best / median, and by
# the CPU time the serial fraction s = (CPU time of the --jobs 2 parent: start-up, fork,
# merging the blocks' statistics and writing their rows) / (CPU time of the --jobs 1 run),
# with the speed-up Amdahl gives for it, 1 / (s + (1 - s) / 2), and the bound of two idle
# cores, T1 / max(parent, (parent + workers) / 2), which counts the workers' extra work too.
# The parent's own CPU time is read from /proc/PID/schedstat once it has exited and before
# it is reaped (Linux); elsewhere those figures are not shown. The ratios mean something
# only on an idle machine (the load average is printed before and after).
# usage: bench_explore.py KCSTEER SOURCE_ROOT [SAMPLES] [REPEAT]
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
SAMPLES = sys.argv[3] if len(sys.argv) > 3 else "1000000"
REPEAT = int(sys.argv[4]) if len(sys.argv) > 4 else 5


def once(args, fresh=None):
    """(wall s, CPU s of kcsteer and its workers, CPU s of kcsteer itself or None); the file
    @p fresh removed first."""
    if fresh and os.path.exists(fresh):
        os.remove(fresh)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.Popen([KCS, "explore", "specs/sedan-tolerance.yaml", "--samples", SAMPLES, *args], cwd=ROOT,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    own = None
    try:
        os.waitid(os.P_PID, p.pid, os.WEXITED | os.WNOWAIT)
        wall = time.perf_counter() - t0
        with open(f"/proc/{p.pid}/schedstat") as f:
            own = int(f.read().split()[0]) * 1e-9
    except (AttributeError, OSError, ValueError, IndexError):
        wall = None
    rc = p.wait()
    if wall is None:
        wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if rc != 0:
        sys.exit(f"kcsteer explore {' '.join(args)}: exit {rc}")
    return wall, cpu, own


def best(args, fresh=None):
    runs = [once(args, fresh) for _ in range(REPEAT)]
    return min(r[0] for r in runs), min(r[1] for r in runs)


def paired(name, args, fresh=None):
    """--jobs 1 and --jobs 2 alternated, REPEAT pairs: best and median of each figure."""
    one, two = [], []
    for _ in range(REPEAT):
        one.append(once([*args, "--jobs", "1"], fresh))
        two.append(once([*args, "--jobs", "2"], fresh))
    print(f"  {name}, --jobs 2 against --jobs 1, {REPEAT} paired runs (best / median):")
    w1, w2 = [r[0] for r in one], [r[0] for r in two]
    print(f"    wall: --jobs 1 {min(w1):.3f} / {statistics.median(w1):.3f} s, --jobs 2 {min(w2):.3f} / "
          f"{statistics.median(w2):.3f} s; speed-up {min(w1) / min(w2):.2f}x / "
          f"{statistics.median(w1) / statistics.median(w2):.2f}x")
    t1 = [r[1] for r in one]
    c2 = [r[1] for r in two]
    par = [r[2] for r in two if r[2] is not None]
    if len(par) != len(two):
        print("    CPU: the parent's own CPU time is not readable here (/proc/PID/schedstat)")
        return
    def figures(T1, total2, parent):
        s = parent / T1
        return s, 1.0 / (s + (1.0 - s) / 2.0), T1 / max(parent, total2 / 2.0)
    sb, ab, bb = figures(min(t1), min(c2), min(par))
    sm, am, bm = figures(statistics.median(t1), statistics.median(c2), statistics.median(par))
    print(f"    CPU: --jobs 1 {min(t1):.3f} / {statistics.median(t1):.3f} s; --jobs 2 parent {min(par):.3f} / "
          f"{statistics.median(par):.3f} s, workers {min(c2) - min(par):.3f} / "
          f"{statistics.median(c2) - statistics.median(par):.3f} s")
    print(f"    serial fraction s = {sb:.3f} / {sm:.3f}; Amdahl 1/(s + (1-s)/2) = {ab:.2f}x / {am:.2f}x; "
          f"two idle cores at most {bb:.2f}x / {bm:.2f}x")


def main():
    with tempfile.TemporaryDirectory() as d:
        summary = ["--no-rows", "--summary", os.path.join(d, "s.json")]
        out = os.path.join(d, "ex.csv")
        cases = [
            ("every row, -o FILE", ["-o", out], out),
            ("every row, stdout > /dev/null", [], None),
            ("statistics only (--no-rows --summary)", summary, None),
        ]
        print(f"kcsteer explore specs/sedan-tolerance.yaml --samples {SAMPLES}, best of {REPEAT}; "
              f"load average before: {os.getloadavg()[0]:.2f}, {os.cpu_count()} CPUs")
        for name, args, fresh in cases:
            wall, cpu = best(args, fresh)
            print(f"  {name:42s} {wall:7.3f} s wall  {cpu:7.3f} s CPU (kcsteer and its workers)")
        for name, args, fresh in cases:
            paired(name, args, fresh)
        print(f"  load average after: {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
