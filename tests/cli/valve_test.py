#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Steering-feel synthesis (issue 17): a valve curve freed through its knot increments,
# written back into the user's file, and trade-off fronts.
#
# The closed form: tests/data/valve/one-knot.yaml is designs/sedan.yaml with the valve
# curve P = k T (two points, the straight line). The rack balance T/r_p + A_p k T = F gives
# T = r_p F / (1 + c k), c = r_p A_p, so the frictionless torque gradient is
# G(k) = G(0) / (1 + c k) whatever the geometry behind G(0): G(k) = G(k0) (1 + c k0)/(1 + c k).
# r_p = 48 mm/rev / 2 pi (rack_c_factor), A_p = 804 mm^2, k0 = 0.4 MPa / 4 N*m.
# usage: valve_test.py KCSTEER SOURCE_ROOT       (TAP output)
import json
import math
import os
import sys
import tempfile

import tap
from tap import check
from fixtures import write

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
RP, AP = 0.048 / (2 * math.pi), 804e-6
C = RP * AP
K0 = 0.4e6 / 4.0
ONE_KNOT = os.path.join(ROOT, "tests", "data", "valve", "one-knot.yaml")


def k_for(g, g0):
    """The valve slope (Pa per N*m) that gives gradient g, from the base's g0 at K0."""
    return (g0 * (1 + C * K0) / g - 1) / C


def run(*args):
    return tap.run(KCS, *args, cwd=ROOT, timeout=600)


def spec_text(targets):
    return ("design: %s\nfree:\n  steering.valve_curve: {shape: increments, min: 0 bar, max: 40 bar}\n"
            "targets:\n%s" % (ONE_KNOT, targets))


def base_gradient(d):
    """G(k0) as the tool evaluates the base design (optimise's base column)."""
    s = write(d, "probe.yaml", spec_text("  - {metric: torque_gradient_0g_Nm_per_g, min: -1000}\n"))
    rc, out, err = run("optimise", s, "--format", "json")
    return json.loads(out)["targets"][0]["base"] if rc == 0 else float("nan")


def test_write_back(d, g0):
    # G* for k* = 0.8 MPa / 4 N*m: the least change puts the knot at 0.8 MPa.
    gs = g0 * (1 + C * K0) / (1 + C * 0.8e6 / 4)
    s = write(d, "s.yaml", spec_text("  - {metric: torque_gradient_0g_Nm_per_g, min: %.12g, max: %.12g}\n"
                                     % (gs, gs)))
    out_path = os.path.join(d, "out.yaml")
    rc, out, err = run("optimise", s, "-o", out_path)
    check("one-knot curve: the target met (exit 0)", rc == 0, err)
    body = open(out_path).read().splitlines(True) if os.path.exists(out_path) else []
    want = open(ONE_KNOT).read().replace("pressure: [0, 0.4]                # MPa",
                                         "pressure: [0, 0.8]                # MPa")
    # After kcsteer's header comment, the file is the user's with only the knot's value
    # changed, in the unit written, its comment in its column.
    got = "".join(body[len(body) - want.count("\n"):])
    check("one-knot curve: only the knot changes, 0.4 -> 0.8 MPa (hand derivation)",
          got == want and all(ln.startswith("#") for ln in body[:len(body) - want.count("\n")]), got)


def test_family(d):
    rc, out, err = run("check-spec", "specs/sedan-steering-feel.yaml")
    check("sedan-steering-feel: 18 knot parameters, 11 targets and 3 relief constraints",
          rc == 0 and "18 free parameters, 14 targets" in out, out + err)
    out_path = os.path.join(d, "feel.yaml")
    rc, out, err = run("optimise", "specs/sedan-steering-feel.yaml", "--format", "json", "-o", out_path)
    r = json.loads(out) if rc == 0 else {}
    check("sedan-steering-feel: every target met", rc == 0 and r.get("status") == "met", err)
    base = open(os.path.join(ROOT, "designs", "sedan-nonlinear.yaml")).read().splitlines()
    new = open(out_path).read().splitlines() if os.path.exists(out_path) else []
    new = new[len(new) - len(base):]  # after kcsteer's header comment
    changed = [(a, b) for a, b in zip(base, new) if a != b]
    check("sedan-steering-feel: only the valve curves' lines change",
          len(base) == len(new) and changed and all("pressure: [" in a for a, _ in changed), changed)
    ok = True
    for _, b in changed:
        p = [float(x) for x in b[b.index("pressure: [") + 11:b.index("]", b.index("pressure: ["))].split(",")]
        ok = ok and all(p[i] <= p[i + 1] for i in range(len(p) - 1)) and p[-1] <= 9.5 + 1e-9
    check("sedan-steering-feel: written curves monotone and within relief (9.5 MPa)", ok, changed)
    rc, out, err = run("check", out_path)
    check("sedan-steering-feel: the written design is valid", rc == 0, err)


def test_front(d, g0):
    # One parameter: holding G at B fixes k (closed form), so each point's knot is known.
    lo, hi = g0 * (1 + C * K0) / (1 + C * 1.2e6 / 4), g0 * (1 + C * K0) / (1 + C * 0.2e6 / 4)
    s = write(d, "front.yaml", spec_text(
        "  - {metric: torque_gradient_0g_Nm_per_g, min: %.12g, max: %.12g}\n"
        "  - {metric: steering_wheel_torque_Nm, at_ay: 0.3 g, max: 100}\n" % (lo, hi)))
    fronts = []
    for jobs in ("1", "2"):
        rc, out, err = run("optimise", s, "--front",
                           "steering_wheel_torque_Nm,torque_gradient_0g_Nm_per_g",
                           "--points", "5", "--jobs", jobs, "--format", "json")
        fronts.append(json.loads(out) if rc == 0 else None)
        check("front --jobs %s: exit 0" % jobs, rc == 0, err)
    f = fronts[0] or {"points": []}
    pts = f["points"]
    check("front: 5 points across the wanted range of B", len(pts) == 5 and
          abs(f.get("b_from", 0) - lo) < 1e-6 * lo and abs(f.get("b_to", 0) - hi) < 1e-6 * hi, f)
    ok = len(pts) == 5
    for p in pts:
        k = k_for(p["b_held"], g0)
        ok = ok and p["status"] == "ok" and abs(p["b"] - p["b_held"]) < 1e-6 * p["b_held"]
        ok = ok and abs(p["parameters"][0]["value"] - k * 4 / 1e5) < 1e-5 * k * 4 / 1e5
    check("front: each point's knot is the closed form of its held gradient", ok, pts)
    g = fronts[1] or {"points": []}
    check("front: --jobs 2 gives the same points", len(g["points"]) == 5 and all(
        abs(a["a"] - b["a"]) < 1e-6 * abs(a["a"]) for a, b in zip(pts, g["points"])), g)
    rc, out, err = run("optimise", s, "--front", "steering_wheel_torque_Nm", "--points", "3",
                       "--format", "csv")
    check("front: one metric is a usage error", rc == 2 and err.startswith(
        "kcsteer optimise: --front takes two metrics: --front METRIC_A,METRIC_B\n"), err)
    rc, out, err = run("optimise", s, "--front", "K_deg_per_g,torque_gradient_0g_Nm_per_g")
    check("front: a metric not in the targets is refused (exact message, exit 2)", rc == 2 and err.startswith(
        "kcsteer optimise: --front: K_deg_per_g is not a metric of the spec's targets\n"), err)
    rc, out, err = run("optimise", s, "--front", "steering_wheel_torque_Nm,torque_gradient_0g_Nm_per_g",
                       "--points", "3", "--format", "csv")
    rows = out.splitlines()
    check("front: CSV has a header and one row per point, with the parameter and active bounds",
          rc == 0 and len(rows) == 4 and rows[0].endswith("steering.valve_curve.increment[1] (bar),active_bounds"),
          out + err)


def main():
    with tempfile.TemporaryDirectory() as d:
        g0 = base_gradient(d)
        check("base gradient evaluated", math.isfinite(g0) and g0 > 0, g0)
        test_write_back(d, g0)
        test_family(d)
        test_front(d, g0)
    tap.emit(max_lines=30)
    return 0


if __name__ == "__main__":
    sys.exit(main())
