#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# The g-g diagram is the envelope of the sweep's steady states (docs/traction.md, "The g-g
# diagram"): on every bundled design its pure-ay points are the limit ay of `kcsteer sweep`
# (both computed by kcsteer, but by different searches: the sweep steps up the ay grid and
# bisects between its last two points, the g-g doubles the radius from 0.25 g and bisects;
# each to 1e-13 relative), and a design whose sweep has no limit has no pure-ay g-g point.
# With a drive and brakes added (sedan-nonlinear, sedan-measured): the pure-ay point is
# unchanged and `gg --ax` at +-0.2 g is the limit of the constant-speed sweep at 100 km/h at
# that ax. The sweep's limits themselves are checked against hand derivations elsewhere
# (sweep and traction tests); here the two constructions must agree.
# usage: gg_sweep_test.py KCSTEER SOURCE_ROOT       (TAP output)
import glob
import json
import os
import sys
import tempfile

import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
# Both limits are bisected to 1e-13 relative; the JSON has 12 significant digits.
REL = 1e-10


def run(*args):
    rc, out, err = tap.run(KCS, *args, "--format", "json", cwd=ROOT)
    return rc, (json.loads(out) if rc == 0 else None), err


def close(a, b):
    return a is not None and b is not None and abs(a - b) <= REL * abs(b)


def pure_ay(gg):
    pts = {round(p["direction_deg"], 6): p for p in gg["points"]}
    return pts[90.0], pts[270.0]


def compare(name, path):
    rc, sw, e = run("sweep", path, "--ay-max", "3")
    check("%s: sweep runs" % name, rc == 0, e)
    rc2, gg, e2 = run("gg", path, "--directions", "8")
    check("%s: gg runs" % name, rc2 == 0, e2)
    if not sw or not gg:
        return None
    lim = sw["summary"].get("limit_ay_g")
    up, down = pure_ay(gg)
    if lim is None:
        check("%s: no sweep limit (%s), no pure-ay g-g point" % (name, sw["summary"]["stop"]),
              up["ay_g"] is None and down["ay_g"] is None and up["limiting_axle"] == "none",
              "g-g %s" % up)
        return None
    check("%s: g-g pure-ay point = the sweep's limit ay (%.9f g)" % (name, lim),
          close(up["ay_g"], lim) and close(-down["ay_g"], lim) and up["ax_g"] == 0,
          "g-g %s / %s, sweep %r" % (up["ay_g"], down["ay_g"], lim))
    check("%s: the same axle limits (%s)" % (name, sw["summary"]["limiting_axle"]),
          up["limiting_axle"] == sw["summary"]["limiting_axle"])
    return lim


def main():
    designs = sorted(glob.glob(os.path.join(ROOT, "designs", "*.yaml")))
    with_limit = 0
    for path in designs:
        if compare(os.path.relpath(path, ROOT), path) is not None:
            with_limit += 1
    check("at least three bundled designs have a limit (%d)" % with_limit, with_limit >= 3)
    # Without a limit: the text says why, and a limit asked for is not reached (exit 3).
    cmd = ["gg", "designs/buick-1949.yaml", "--directions", "4"]
    _, out, _ = tap.run(KCS, *cmd, cwd=ROOT)
    check("no limit: the text names the reason",
          "        90.0          -          -            -  not computed (no grip limit: linear "
          "tyres)\n" in out, out)
    rc, out, err = tap.run(KCS, *cmd, "--ax", "0", cwd=ROOT)
    check("no limit: gg --ax 0 exits 3 with the exact message",
          rc == 3 and out == "" and err ==
          "designs/buick-1949.yaml: error: no limit ay at ax = 0.000 g: the tyres have no grip "
          "limit (linear, no magic_formula) and no inner wheel unloads below 10 g\n",
          "%d %r" % (rc, err))

    # A drive and brakes added: the pure-ay point stays the sweep's limit; at ax = +-0.2 g
    # the g-g limit is the constant-speed (100 km/h) sweep's at that ax.
    with tempfile.TemporaryDirectory() as tmp:
        for base in ("sedan-nonlinear", "sedan-measured"):
            src = os.path.join(ROOT, "designs", base + ".yaml")
            text = open(src).read().replace("../data/", os.path.join(ROOT, "data") + "/")
            for layout in ("FWD", "RWD"):
                path = os.path.join(tmp, "%s-%s.yaml" % (base, layout))
                with open(path, "w") as f:
                    if "\ndrive:\n  layout: FWD\n" in text:  # the design has the sedan's own
                        f.write(text.replace("\ndrive:\n  layout: FWD\n", "\ndrive:\n  layout: %s\n" % layout))
                    else:
                        f.write(text + "\ndrive: {layout: %s}\nbrakes: {front_share: 70 %%}\n" % layout)
                name = "%s + %s" % (base, layout)
                lim0 = compare(name, path)
                check("%s: the pure-ay limit does not depend on the drive" % name,
                      lim0 is not None and close(lim0, compare(base, src)))
                for ax in ("0.2", "-0.2"):
                    rc, sw, e = run("sweep", path, "--ax", ax, "--test", "constant-speed",
                                    "--speed", "100km/h", "--ay-max", "3")
                    rc2, gg, e2 = run("gg", path, "--directions", "4", "--ax", ax)
                    ok = rc == 0 and rc2 == 0
                    lim = sw["summary"].get("limit_ay_g") if ok else None
                    g = gg["limit"]["ay_g"] if ok else None
                    check("%s: gg --ax %s limit = the constant-speed sweep's at that ax (%s g)"
                          % (name, ax, lim), ok and close(g, lim) and
                          gg["limit"]["limiting_axle"] == sw["summary"]["limiting_axle"],
                          "%s%s g-g %s sweep %s" % (e, e2, g, lim))
    tap.emit(max_lines=1000)
    return 0


if __name__ == "__main__":
    sys.exit(main())
