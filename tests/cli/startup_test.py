#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# kcsteer loads Ipopt and PLplot only when a command uses them (src/study/ipopt_lazy.c,
# src/report/plplot_lazy.c): budget, explore and check start without them and their
# libraries (the larger part of a start-up), optimise loads Ipopt and gives its result,
# report loads PLplot and draws its charts. Which libraries a process initialises is read
# from the dynamic loader's own trace (LD_DEBUG=libs, glibc).
# A sanitizer build links both at start (src/meson.build: LeakSanitizer and dlopen), so there
# only the results are checked and the load-on-use points are skipped with that reason.
# usage: startup_test.py KCSTEER SOURCE_ROOT [lazy|linked]      (TAP output)
import os
import subprocess
import sys
import tempfile
import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
LAZY = (sys.argv[3] if len(sys.argv) > 3 else "lazy") == "lazy"
SKIPS = []


def check_lazy(name, ok, detail):
    """A load-on-use point: checked in a normal build, skipped where the build links both."""
    if LAZY:
        check(name, ok, detail)
    else:
        SKIPS.append((name, "a sanitizer build links Ipopt and PLplot at start (src/meson.build)"))


def loaded(*args):
    """(exit status, stderr without the trace, the libraries the loader initialised)."""
    env = dict(os.environ, LD_DEBUG="libs")
    p = subprocess.run(tap.kcs_command(KCS, *args), cwd=ROOT, env=env, stdin=subprocess.DEVNULL,
                       capture_output=True, text=True, timeout=600)  # a hang guard only
    rc, err = p.returncode, p.stderr
    libs, rest = set(), []
    for line in err.splitlines():
        if "calling init:" in line:
            libs.add(os.path.basename(line.split("calling init:")[1].strip()))
        elif not line.lstrip().split(":")[0].strip().isdigit():
            rest.append(line)
    return rc, "\n".join(rest), libs


def has(libs, stem):
    return any(lib.startswith(stem + ".so") for lib in libs)


def test_no_solver_or_plotting_at_start():
    with tempfile.TemporaryDirectory() as d:
        for args in (["budget", "designs/sedan.yaml"],
                     ["check", "designs/sedan.yaml"],
                     ["explore", "specs/sedan-tolerance.yaml", "--samples", "100", "--jobs", "2",
                      "-o", os.path.join(d, "x.csv")]):
            rc, err, libs = loaded(*args)
            name = " ".join(args[:2])
            check(f"{name} exits 0", rc == 0, err)
            check(f"{name} initialises libkcsteer (the trace is read)", has(libs, "libkcsteer"), sorted(libs))
            check_lazy(f"{name} does not load Ipopt", not has(libs, "libipopt"), sorted(libs))
            check_lazy(f"{name} does not load MUMPS or the Fortran runtime",
                  not has(libs, "libdmumps_seq-5.5") and not has(libs, "libgfortran"), sorted(libs))
            check_lazy(f"{name} does not load PLplot", not has(libs, "libplplot"), sorted(libs))


def test_loaded_when_used():
    rc, err, libs = loaded("optimise", "specs/sedan-targets.yaml", "--format", "json")
    check("optimise exits 0 (targets met)", rc == 0, err)
    check_lazy("optimise loads Ipopt", has(libs, "libipopt"), sorted(libs))
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "rep")
        rc, err, libs = loaded("report", "specs/sedan-targets.yaml", "-o", out)
        check("report exits 0", rc == 0, err)
        check_lazy("report loads PLplot", has(libs, "libplplot"), sorted(libs))
        plots = os.path.join(out, "plots")
        charts = [f for f in os.listdir(plots) if f.endswith(".svg")] if os.path.isdir(plots) else []
        check("report draws its charts (plots/*.svg)", len(charts) >= 10, err)


tap.run_tests(test_no_solver_or_plotting_at_start, test_loaded_when_used)
sys.exit(1 if tap.emit(skips=SKIPS) else 0)
