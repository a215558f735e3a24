#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# The g-g envelope of `kcsteer gg` (72 directions, searched along each ray from the
# neighbouring direction's radius with steps on a continuous margin) against an
# independent dense reference: for each direction with ay != 0 the constant-speed sweep at
# 100 km/h at that point's ax (`sweep --ax`, which steps up its ay grid and bisects between
# its last two points to 1e-13) must end at that point's ay, with the same limiting axle.
# The g-g radius is to 1e-10 relative and the JSON has 12 significant digits, so the two
# ay agree to 1e-8 relative; the lower half-plane is the mirror of the upper one (the turn
# depends on |ay|), checked against the same sweeps. Designs: the FWD sedan (linear tyres:
# the limit is an inner wheel lifting or the driven axle's traction), sedan-nonlinear
# (saturating tyres, FWD under power, front-biased braking), coupe-rwd. The sweep applies
# where the envelope is a function ay(ax): not on or next to the vertical edge where the
# driven axle's traction is the limit (the point's ax within 0.001 g of the pure-ax
# point's: there the set of steady turns at one ax need not be an interval), and only
# where the sweep ends at a grip limit (its stop is not the steer or the model's domain);
# at least 30 directions must apply (38 do). The bisection before this search failed it
# at 100 deg on sedan-nonlinear (0.9449 g, front, against the sweep's 0.9511 g, rear).
# usage: gg_envelope_test.py KCSTEER SOURCE_ROOT       (TAP output)
import json
import os
import sys

import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
REL = 1e-8
N = 72
STEP = 1  # every direction with ay > 0 (0 < direction < 180), and the mirrors


def run(*args):
    rc, out, err = tap.run(KCS, *args, "--format", "json", cwd=ROOT)
    return rc, (json.loads(out) if rc == 0 else None), err


def design(name):
    rc, gg, e = run("gg", "designs/%s.yaml" % name, "--directions", str(N))
    check("%s: gg --directions %d runs" % (name, N), rc == 0 and len(gg["points"]) == N, e)
    if not gg:
        return
    pts = gg["points"]
    edges = [pts[0]["ax_g"], pts[N // 2]["ax_g"]]
    applied = 0
    for k in range(STEP, N // 2, STEP):
        p, q = pts[k], pts[N - k]
        if p["ay_g"] is None or any(x is not None and abs(p["ax_g"] - x) <= 1e-3 for x in edges):
            continue  # no drive or brakes that way, or on the traction edge
        rc, sw, e = run("sweep", "designs/%s.yaml" % name, "--ax", repr(p["ax_g"]),
                        "--test", "constant-speed", "--speed", "100km/h", "--ay-max", "3")
        lim = sw["summary"].get("limit_ay_g") if sw else None
        if lim is None:
            continue  # the sweep stopped before a grip limit (steer, the model's domain)
        applied += 1
        check("%s, %.0f deg: g-g ay = the sweep's limit ay at ax = %.6f g (%s g)"
              % (name, p["direction_deg"], p["ax_g"], lim),
              lim is not None and abs(p["ay_g"] - lim) <= REL * abs(lim) and
              p["limiting_axle"] == sw["summary"]["limiting_axle"],
              "%sg-g %r (%s), sweep %r (%s)" % (e, p["ay_g"], p["limiting_axle"], lim,
                                                sw["summary"]["limiting_axle"] if sw else "-"))
        check("%s, %.0f deg: the mirror point at %.0f deg" % (name, p["direction_deg"],
                                                            q["direction_deg"]),
              lim is not None and q["ax_g"] == p["ax_g"] and
              abs(-q["ay_g"] - lim) <= REL * abs(lim) and q["limiting_axle"] == p["limiting_axle"],
              "%r / %r" % (p, q))
    return applied


def main():
    applied = sum(design(name) or 0 for name in ("sedan", "sedan-nonlinear", "coupe-rwd"))
    check("the sweep applies to at least 30 directions (%d)" % applied, applied >= 30)
    tap.emit(max_lines=1000)
    return 0


if __name__ == "__main__":
    sys.exit(main())
