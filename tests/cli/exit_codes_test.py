#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# The README's "Exit status" table, command by command: every command is run with inputs
# that produce each status that applies to it, and the status and message are asserted.
#   0 ok, 1 bad input (including a design that passes check but cannot be analysed),
#   2 usage, 3 targets not met / no result, 4 output not written.
# (70 internal errors have no input that triggers them; 130 is tested with the interrupts.)
# usage: exit_codes_test.py KCSTEER SOURCE_ROOT       (TAP output)
import os
import re
import shlex
import subprocess
import sys
import tempfile
import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
BAD = "tests/data/bad/magnitude-mass-tiny.yaml"          # refused by the loader
UNANALYSABLE = "tests/data/unanalysable/rear-compliance-negative.yaml"  # passes check
BAD_SPEC = "tests/data/bad-spec/design-invalid.yaml"
NOWHERE = "/nonexistent-kcsteer-dir/out"


def read(rel):
    return open(os.path.join(ROOT, rel), encoding="utf-8").read()


def run(*args):
    cmd = shlex.split(os.environ.get("KCS_WRAP", "")) + [KCS, *args]
    p = subprocess.run(cmd, cwd=ROOT, stdin=subprocess.DEVNULL, capture_output=True, text=True,
                       timeout=300)
    return p.returncode, p.stdout, p.stderr


def expect(name, args, status, err=None, err_re=None, out_re=None):
    rc, out, e = run(*args)
    ok = rc == status
    if err is not None:
        ok = ok and e == err
    if err_re is not None:
        ok = ok and re.search(err_re, e) is not None
    if out_re is not None:
        ok = ok and re.search(out_re, out) is not None
    check("%s: exit %d" % (name, status), ok,
          "got exit %d\nargs %s\nstderr:\n%s" % (rc, " ".join(args), e))


def usage(cmd):
    return "kcsteer %s: unknown option '--bogus'\nTry 'kcsteer %s --help'.\n" % (cmd, cmd)


# Commands that analyse a design, with the arguments of a quick successful run.
DESIGN_COMMANDS = {
    "budget": [],
    "trim": ["--speed", "20m/s", "--ay", "0.3"],
    "dynamics": ["--speeds", "20,30m/s"],
    "response": ["--speed", "20m/s"],
    "roll": [],
    "sweep": ["--step", "0.25"],
    "steering": [],
    "oncentre": [],
    "sensitivity": [],
}


def test_design_commands():
    bad_err = read(BAD.replace(".yaml", ".err"))
    una_err = read(UNANALYSABLE.replace(".yaml", ".err"))
    for cmd, extra in DESIGN_COMMANDS.items():
        expect(cmd + " ok", [cmd, "designs/sedan.yaml"] + extra, 0)
        expect(cmd + " bad design", [cmd, BAD] + extra, 1, err=bad_err)
        if cmd != "roll":  # roll needs no cornering compliance: it analyses this design
            expect(cmd + " unanalysable design", [cmd, UNANALYSABLE] + extra, 1, err=una_err)
        expect(cmd + " unknown option", [cmd, "designs/sedan.yaml", "--bogus"], 2, err=usage(cmd))
        expect(cmd + " unwritable -o", [cmd, "designs/sedan.yaml", "-o", NOWHERE] + extra, 4,
               err_re=re.escape(NOWHERE))
    # No result for a valid design: the inner front wheel lifts below 9 g.
    first = "designs/sedan.yaml: error: the inner front wheel is unloaded at 9.000 g: load " \
            "transfer 3.162e+04 N per wheel against a static load of 4877 N\n"
    expect("budget --ay 9", ["budget", "designs/sedan.yaml", "--ay", "9"], 3, err=first)
    expect("compare --ay 9", ["compare", "designs/sedan.yaml", "designs/sedan.yaml", "--ay", "9"],
           3, err=first + "note: in vehicle 1 of the comparison\n")
    # Options outside the range where the model means anything: usage.
    expect("trim --speed 1e300", ["trim", "designs/buick-1949.yaml", "--speed", "1e300m/s", "--ay",
                                  "0.3"], 2, err_re=r"^kcsteer trim: --speed 1e300m/s: must be "
                                                    r"between 1 and 100 m/s \(")
    expect("response above the critical speed",
           ["response", "designs/arbitrary-oversteer.yaml", "--speed", "50m/s"], 2,
           err="kcsteer response: --speed 50 m/s: must be below the critical speed 40.70 m/s of "
               "this design (the 2-DOF model is unstable at and above it)\n"
               "Try 'kcsteer response --help'.\n")


def test_check_and_schema():
    expect("check ok", ["check", "designs/sedan.yaml"], 0)
    expect("check bad design", ["check", BAD], 1, err=read(BAD.replace(".yaml", ".err")))
    expect("check missing file", ["check"], 2, err_re=r"^kcsteer check: ")
    expect("check-spec ok", ["check-spec", "specs/sedan-targets.yaml"], 0)
    expect("check-spec bad spec", ["check-spec", BAD_SPEC], 1,
           err=read(BAD_SPEC.replace(".yaml", ".err")))
    expect("check-spec unknown option", ["check-spec", "specs/sedan-targets.yaml", "--bogus"], 2,
           err_re=r"^kcsteer check-spec: ")
    expect("schema ok", ["schema"], 0, out_re=r"vehicle\.mass")
    expect("schema unknown argument", ["schema", "--bogus"], 2,
           err="kcsteer schema: unknown argument '--bogus'\nTry 'kcsteer schema --help'.\n")


def test_spec_commands():
    spec_err = read(BAD_SPEC.replace(".yaml", ".err"))
    expect("optimise ok", ["optimise", "specs/sedan-targets.yaml"], 0)
    expect("optimise targets not met", ["optimise", "specs/sedan-infeasible.yaml"], 3,
           out_re=r"NOT MET")
    expect("optimise bad spec", ["optimise", BAD_SPEC], 1, err=spec_err)
    expect("optimise unknown option", ["optimise", "specs/sedan-targets.yaml", "--bogus"], 2,
           err=usage("optimise"))
    expect("optimise unwritable -o", ["optimise", "specs/sedan-targets.yaml", "-o", NOWHERE], 4,
           err_re=r"^kcsteer optimise: cannot ")
    ex = ["--method", "montecarlo", "--samples", "10"]
    expect("explore ok", ["explore", "specs/sedan-tolerance.yaml"] + ex, 0)
    expect("explore bad spec", ["explore", BAD_SPEC] + ex, 1, err=spec_err)
    expect("explore unknown option", ["explore", "specs/sedan-tolerance.yaml", "--bogus"], 2,
           err=usage("explore"))
    expect("explore unwritable -o", ["explore", "specs/sedan-tolerance.yaml", "-o", NOWHERE] + ex,
           4, err_re=re.escape(NOWHERE))
    # A valid spec whose base design cannot be analysed: bad input, at the design's key.
    una_spec = "tests/data/unanalysable-spec/base-unanalysable.yaml"
    una_err = read(UNANALYSABLE.replace(".yaml", ".err"))
    expect("check-spec of a spec with an unanalysable base", ["check-spec", una_spec], 0)
    expect("optimise unanalysable base", ["optimise", una_spec], 1, err=una_err)
    expect("sensitivity unanalysable base", ["sensitivity", una_spec], 1, err=una_err)
    with tempfile.TemporaryDirectory() as d:
        expect("report unanalysable base", ["report", una_spec, "-o", os.path.join(d, "r")], 1,
               err=una_err)
    # explore studies the samples: every one fails, so no statistic exists.
    expect("explore unanalysable base: runs, no statistic",
           ["explore", una_spec, "--method", "montecarlo", "--samples", "5"], 0,
           err_re=r"K_deg_per_g +0 g, 100 km/h +none +none +none +none +none +none +0\.0000\n"
                  r"all targets met: 0\.0000\nnone: no sample gave a finite value \(the metric "
                  r"does not exist for these designs, or they could not be analysed\)\n$")
    expect("sensitivity of a spec ok", ["sensitivity", "specs/sedan-tolerance.yaml"], 0)
    expect("sensitivity bad spec", ["sensitivity", BAD_SPEC], 1, err=spec_err)


def test_compare_and_report():
    expect("compare ok", ["compare", "designs/buick-1949.yaml", "designs/ferrari-monza.yaml"], 0)
    expect("compare bad design", ["compare", "designs/sedan.yaml", BAD], 1,
           err=read(BAD.replace(".yaml", ".err")))
    # The design's plausibility warnings, its located error (not the notes at other keys),
    # and which vehicle of the comparison it is.
    una = [l for l in read(UNANALYSABLE.replace(".yaml", ".err")).splitlines() if ": note: " not in l]
    expect("compare unanalysable design", ["compare", UNANALYSABLE, "designs/sedan.yaml"], 1,
           err="\n".join(una) + "\nnote: in vehicle 1 of the comparison\n")
    expect("compare one file", ["compare", "designs/sedan.yaml"], 2,
           err_re=r"^kcsteer compare: needs at least two design files \(got one\)\n")
    expect("compare unwritable -o",
           ["compare", "designs/buick-1949.yaml", "designs/ferrari-monza.yaml", "-o", NOWHERE], 4,
           err_re=re.escape(NOWHERE))
    with tempfile.TemporaryDirectory() as d:
        expect("report ok", ["report", "designs/buick-1949.yaml", "-o", os.path.join(d, "a")], 0,
               err_re=r"^kcsteer report: wrote ")
        expect("report bad design", ["report", BAD, "-o", os.path.join(d, "b")], 1,
               err=read(BAD.replace(".yaml", ".err")))
        expect("report unanalysable design", ["report", UNANALYSABLE, "-o", os.path.join(d, "c")],
               1, err=read(UNANALYSABLE.replace(".yaml", ".err")))
        expect("report bad spec", ["report", BAD_SPEC, "-o", os.path.join(d, "d")], 1,
               err=read(BAD_SPEC.replace(".yaml", ".err")))
        expect("report unknown option", ["report", "designs/sedan.yaml", "--bogus"], 2,
               err=usage("report"))
        expect("report unwritable -o", ["report", "designs/buick-1949.yaml", "-o",
                                        NOWHERE + "/deeper"], 4, err_re=r"nonexistent-kcsteer-dir")


def test_missing_inputs():
    """An input that cannot be read is bad input (1) in every command, never 4 (an output
    that could not be written): check, check-spec, explore, optimise and report said 4."""
    gone = "designs/nope.yaml"
    err = gone + ": error: cannot open: No such file or directory\n"
    for cmd, extra in list(DESIGN_COMMANDS.items()) + [("check", []), ("gg", []),
                                                        ("report", ["-o", NOWHERE])]:
        expect(cmd + " missing design", [cmd, gone] + extra, 1, err=err)
    for cmd in ["check-spec", "optimise", "explore", "sensitivity"]:
        expect(cmd + " missing spec", [cmd, "specs/nope.yaml"], 1,
               err="specs/nope.yaml: error: cannot open: No such file or directory\n")
    expect("compare missing design", ["compare", "designs/sedan.yaml", gone], 1, err=err)


def main():
    for t in [test_check_and_schema, test_design_commands, test_spec_commands,
              test_compare_and_report, test_missing_inputs]:
        t()
    return 1 if tap.emit(max_lines=12) else 0


if __name__ == "__main__":
    sys.exit(main())
