#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Bounded work and interrupts, end to end: option ranges with their reasons (exact
# messages), a design whose weave is too stiff to integrate (a clear error, not hours of
# work), and SIGINT/SIGTERM mid-run (exit 130, one exact line, no file left behind).
# Every run has a 60 s hang guard; nothing here is timed more tightly than that.
# usage: bounds_test.py KCSTEER SOURCE_ROOT       (TAP output)
import os
import signal
import subprocess
import sys
import tempfile
import time
import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
GUARD = 60


def kcs_command(*args):
    """The kcsteer command line, behind $KCS_WRAP when it is set."""
    return tap.kcs_command(KCS, *args)


def run(*args, cwd=ROOT):
    p = subprocess.run(kcs_command(*args), cwd=cwd, capture_output=True, text=True, timeout=GUARD)
    return p.returncode, p.stdout, p.stderr


def try_(cmd):
    return f"Try 'kcsteer {cmd} --help'.\n"


SPEED_WHY = "the vehicle models' range: tyres need a rolling speed, and 100 m/s is 360 km/h"
FREQ_WHY = ("slower weaves are the quasi-static column and cost work in proportion to their "
            "period; faster ones are beyond the 2-DOF model")


def test_ranges():
    """Each range rule: exit 2 and the exact message with its reason."""
    sedan = "designs/sedan.yaml"
    cases = [
        (("oncentre", sedan, "--frequency", f),
         f"kcsteer oncentre: --frequency {f}: must be between 0.01 and 10 Hz ({FREQ_WHY})\n")
        for f in ("1e-12", "1e-6", "20")
    ] + [
        (("oncentre", sedan, "--speed", u),
         f"kcsteer oncentre: --speed {u}: must be between 1 and 100 m/s (on-centre feel is a "
         "road-speed test; slower, the weave is too stiff to integrate)\n")
        for u in ("0.5m/s", "400km/h")
    ] + [
        (("oncentre", sedan, "--peak-ay", "2"),
         "kcsteer oncentre: --peak-ay 2: must be between 0.01 and 1 g (on-centre is the linear "
         "range; no tyre holds more than 1 g)\n"),
        (("oncentre", sedan, "--cycles", "5000"),
         "kcsteer oncentre: --cycles 5000: must be a whole number from 2 to 1000 (the loops are "
         "the last cycle, after one or more to settle)\n"),
        (("response", sedan, "--speed", "1e-4m/s"),
         f"kcsteer response: --speed 1e-4m/s: must be between 1 and 100 m/s ({SPEED_WHY})\n"),
        (("response", sedan, "--speed", "30m/s", "--duration", "1e5"),
         "kcsteer response: --duration 1e5: must be between 0.1 and 100 s (the 2-DOF step "
         "response settles within seconds)\n"),
        (("response", sedan, "--speed", "30m/s", "--dt", "1e-9"),
         "kcsteer response: --dt 1e-9: must be between 0.0001 and 5 s (the output interval: at "
         "most the duration, and 0.1 ms resolves the fastest 2-DOF mode)\n"),
        (("response", sedan, "--speed", "30m/s", "--duration", "2", "--dt", "3"),
         "kcsteer response: --dt 3: must be between 0.0001 and 2 s (the output interval: at "
         "most the duration, and 0.1 ms resolves the fastest 2-DOF mode)\n"),
        (("response", sedan, "--speed", "30m/s", "--frequencies", "0.1,1e-12"),
         "kcsteer response: --frequencies 1e-12: must be between 0.001 and 100 Hz (the 2-DOF "
         "model's modes are near 1 Hz)\n"),
        (("response", sedan, "--speed", "30m/s", "--frequencies", "0.5,0.2"),
         "kcsteer response: --frequencies must be increasing\n"),
        (("dynamics", sedan, "--speeds", "20,1e300m/s"),
         f"kcsteer dynamics: --speeds 1e+300: must be between 1 and 100 m/s ({SPEED_WHY})\n"),
        (("dynamics", sedan, "--speeds", "0m/s"),
         f"kcsteer dynamics: --speeds 0: must be between 1 and 100 m/s ({SPEED_WHY})\n"),
        (("trim", sedan, "--speed", "1e300m/s", "--ay", "0.3"),
         f"kcsteer trim: --speed 1e300m/s: must be between 1 and 100 m/s ({SPEED_WHY})\n"),
        (("sweep", sedan, "--test", "constant-speed", "--speed", "1e-300m/s"),
         f"kcsteer sweep: --speed 1e-300m/s: must be between 1 and 100 m/s ({SPEED_WHY})\n"),
        (("budget", sedan, "--speed", "-1m/s"),
         "kcsteer budget: --speed -1m/s: must be between 0 and 100 m/s (the speed of a "
         "speed-sensitive assist: 0 is parking, and 100 m/s is 360 km/h)\n"),
        (("steering", sedan, "--speed", "1e300m/s"),
         "kcsteer steering: --speed 1e300m/s: must be between 0 and 100 m/s (the speed of a "
         "speed-sensitive assist: 0 is parking, and 100 m/s is 360 km/h)\n"),
        (("compare", sedan, "designs/sedan-nonlinear.yaml", "--speed", "0m/s"),
         f"kcsteer compare: --speed 0m/s: must be between 1 and 100 m/s ({SPEED_WHY})\n"),
        (("sensitivity", sedan, "--speed", "1000m/s"),
         f"kcsteer sensitivity: --speed 1000m/s: must be between 1 and 100 m/s ({SPEED_WHY})\n"),
    ]
    for args, want in cases:
        cmd = args[0]
        rc, out, err = run(*args)
        check(f"range: kcsteer {' '.join(args)} -> exit 2, exact message",
              rc == 2 and out == "" and err == want + try_(cmd), (rc, err))
    # The ends of each range are inside it.
    for args in (("oncentre", sedan, "--frequency", "0.01", "--format", "json"),
                 ("oncentre", sedan, "--frequency", "10", "--speed", "1m/s", "--format", "json"),
                 ("response", sedan, "--speed", "100m/s", "--duration", "0.1", "--dt", "0.1",
                  "--frequencies", "0.001,100", "--format", "json"),
                 ("dynamics", sedan, "--speeds", "1,100m/s", "--format", "json")):
        rc, out, err = run(*args)
        check(f"range end accepted: kcsteer {' '.join(args)}",
              rc == 0 and out.startswith("{"), (rc, err))


def stiff_design(d):
    """designs/sedan-nonlinear.yaml with a 1e12 N rack friction (a typing slip for 150 N; 1e12
    is the largest size the loader takes, docs/design-format.md)."""
    src = open(os.path.join(ROOT, "designs", "sedan-nonlinear.yaml")).read()
    lines = src.splitlines(keepends=True)
    n = [i for i, l in enumerate(lines) if l.strip().startswith("rack_friction:")]
    assert len(n) == 1, "sedan-nonlinear.yaml has one rack_friction"
    indent = lines[n[0]][: len(lines[n[0]]) - len(lines[n[0]].lstrip())]
    lines[n[0]] = f"{indent}rack_friction: 1e12 N\n"
    path = os.path.join(d, "stiff.yaml")
    open(path, "w").write("".join(lines))
    return path


def test_stiff_weave():
    """The weave of a 1e12 N rack friction cannot balance the steering: a clear error (exit 3)
    from oncentre, a note in the report, both well within the hang guard (the least step
    and the evaluation budget of a weave are unit-tested in tests/unit/test_oncentre.c)."""
    with tempfile.TemporaryDirectory() as d:
        path = stiff_design(d)
        rc, out, err = run("oncentre", path, cwd=d)
        # The t where the steering loop gave up is the integrator's.
        want_head = f"{path}: error: weave integration failed at t = "
        want_tail = " s: the steering loop did not converge\n"
        check("stiff weave: oncentre exit 3, nothing on stdout", rc == 3 and out == "", (rc, err))
        # The implausible friction is also warned about (docs/design-format.md, plausible
        # ranges) on the line before the error.
        warning, _, error = err.partition("\n")
        check("stiff weave: the friction is warned about",
              warning.endswith(": warning: steering.rack_friction: 1e+12 N is outside the range "
                               "seen on production vehicles (0..2000 N)"), err)
        check("stiff weave: oncentre's exact message", error.startswith(want_head) and
              error.endswith(want_tail) and error.count("\n") == 1, err)
        rep = os.path.join(d, "rep")
        rc, out, err = run("report", path, "-o", rep, cwd=d)
        check("stiff weave: the report is written (exit 0)", rc == 0, (rc, err))
        md = open(os.path.join(rep, "report.md")).read() if rc == 0 else ""
        note = [l for l in md.splitlines() if "on-centre weave could not be computed" in l]
        check("stiff weave: the report notes why the weave is missing",
              len(note) == 1 and note[0].startswith("> **NOTE:** The on-centre weave could not be "
                                                    "computed: weave integration failed at t = ")
              and note[0].endswith(want_tail.strip()), note)


def catches_stop(pid):
    """1 when process @p pid catches SIGINT and SIGTERM (/proc/PID/status SigCgt)."""
    try:
        for line in open(f"/proc/{pid}/status"):
            if line.startswith("SigCgt:"):
                mask = int(line.split()[1], 16)
                return (mask >> (signal.SIGINT - 1)) & (mask >> (signal.SIGTERM - 1)) & 1
    except OSError:
        pass
    return 0


def interrupt(args, sig, d, out_name):
    """Start kcsteer @p args writing -o d/out_name; once it catches the signals (however
    slow its start, e.g. under valgrind), let it work for 0.5 s and send @p sig."""
    before = sorted(os.listdir(d))
    out = ("-o", os.path.join(d, out_name)) if out_name else ()
    p = subprocess.Popen(kcs_command(*args, *out), cwd=ROOT,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    start = time.monotonic()
    while not catches_stop(p.pid) and p.poll() is None and time.monotonic() - start < GUARD:
        time.sleep(0.01)
    time.sleep(0.5)
    running = p.poll() is None
    p.send_signal(sig)
    out, err = p.communicate(timeout=GUARD)
    return running, p.returncode, out, err, before, sorted(os.listdir(d))


def test_interrupts():
    """SIGINT and SIGTERM end a long oncentre, sweep and response: exit 130, the exact line,
    no output file and no temporary file."""
    jobs = [
        ("oncentre", ("oncentre", "designs/sedan-nonlinear.yaml", "--cycles", "1000")),
        ("sweep", ("sweep", "designs/sedan-nonlinear.yaml", "--step", "0.00002")),
        ("response", ("response", "designs/sedan.yaml", "--speed", "30m/s", "--duration", "100",
                      "--dt", "1e-4", "--format", "csv", "--table", "step")),
    ]
    for cmd, args in jobs:
        for sig in (signal.SIGINT, signal.SIGTERM):
            with tempfile.TemporaryDirectory() as d:
                running, rc, out, err, before, after = interrupt(args, sig, d, "out.txt")
                name = f"{cmd} {sig.name}"
                check(f"{name}: still running after 0.5 s (a long enough job)", running)
                check(f"{name}: exit 130, exact message", rc == 130 and
                      err == f"kcsteer {cmd}: interrupted; no output written\n" and out == "",
                      (rc, err[-300:]))
                check(f"{name}: no output or temporary file", after == before, after)


def test_interrupt_loading():
    """A hostile 8 MB design (1000 anchors, a million aliases) takes seconds to parse:
    SIGINT stops check and budget while libyaml reads it, with nothing on stdout."""
    with tempfile.TemporaryDirectory() as d:
        base = open(os.path.join(ROOT, "designs", "sedan.yaml")).read()
        body = "".join("- &a%d x\n" % i for i in range(1000))
        n = ((8 << 20) - len(base) - 20000) // 8
        path = os.path.join(d, "aliases.yaml")
        open(path, "w").write(base + "junk:\n" + body + "- *a999\n" * n)
        for cmd, fmt in (("check", "json"), ("budget", "text")):
            running, rc, out, err, before, after = interrupt((cmd, path, "--format", fmt),
                                                             signal.SIGINT, d, None)
            check(f"loading {cmd}: still running after 0.5 s", running)
            check(f"loading {cmd}: exit 130, exact message, nothing on stdout", rc == 130 and
                  err == f"kcsteer {cmd}: interrupted; no output written\n" and out == "",
                  (rc, out[-200:], err[-300:]))


tap.run_tests(test_ranges, test_stiff_weave, test_interrupts, test_interrupt_loading)

tap.emit(max_lines=10)
