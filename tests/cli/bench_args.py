#!/usr/bin/env python3
"""The benchmarks' counts: bench-gg and bench-budget refuse a count that is not a whole
number >= 1 with their usage line on stderr and exit 2 (a count of 0 used to print
"inf ms each"). Run from bench/meson.build as bench_args.py BENCH_GG BENCH_BUDGET.
"""
import sys

import tap
from tap import check


def main():
    gg, budget = sys.argv[1], sys.argv[2]
    for arg in ["0", "-3", "x", "2.5"]:
        rc, out, err = tap.run(gg, arg)
        check(f"bench-gg {arg}: exit 2", rc == 2, (rc, out, err))
        check(f"bench-gg {arg}: usage message",
              err == "usage: bench-gg [DIAGRAMS] [DESIGN.yaml]: DIAGRAMS must be a whole number "
                     f">= 1 (got '{arg}')\n", err)
        check(f"bench-gg {arg}: no figure on stdout", out == "", out)
        rc, out, err = tap.run(budget, arg)
        check(f"bench-budget {arg}: exit 2", rc == 2, (rc, out, err))
        check(f"bench-budget {arg}: usage message",
              err == "usage: bench-budget [EVALUATIONS] [DESIGN.yaml] [AX_G] [REPETITIONS]: "
                     f"EVALUATIONS must be a whole number >= 1 (got '{arg}')\n", err)
    rc, out, err = tap.run(gg, "1")
    check("bench-gg 1: one diagram, exit 0", rc == 0, (rc, err))
    check("bench-gg 1: a finite figure", "ms CPU (best of 5)" in out and "inf" not in out, out)
    sys.exit(1 if tap.emit() else 0)


main()
