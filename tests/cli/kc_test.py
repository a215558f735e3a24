#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""K&C rig data end to end (TAP): kcsteer kc and designs with {from: ...}.

usage: kc_test.py KCSTEER SOURCE_ROOT

* tests/data/bad-kc/X.csv: `kcsteer kc` exits 1 with stderr byte for byte X.err;
* a noiseless file written here from hand gradients: the JSON values to 1e-12;
* the synthetic data/ files: every gradient within 5 standard errors of the value derived
  here from designs/sedan.yaml, the generator's stated nonlinearity and noise;
* --design-snippet lines load as a design and give the table's values;
* designs/sedan-measured.yaml against designs/sedan.yaml: every K&C budget row scales with
  its coefficient, and the K difference is what those rows add up to.
"""
import json
import math
import os
import shlex
import subprocess
import sys
import tempfile
import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
DEG = math.pi / 180.0


def run(*args, cwd=ROOT):
    cmd = shlex.split(os.environ.get("KCS_WRAP", "")) + [KCS, *args]
    p = subprocess.run(cmd, cwd=cwd, stdin=subprocess.DEVNULL, capture_output=True, text=True,
                       timeout=120)
    return p.returncode, p.stdout, p.stderr


def rel(a, b):
    return abs(a - b) / max(abs(b), 1e-300)


# ---- bad files ----------------------------------------------------------------------------
bad = os.path.join("tests", "data", "bad-kc")
for n in sorted(os.listdir(os.path.join(ROOT, bad))):
    if not n.endswith(".csv"):
        continue
    want = open(os.path.join(ROOT, bad, n[:-4] + ".err"), encoding="utf-8").read()
    rc, out, err = run("kc", os.path.join(bad, n))
    check("bad-kc/%s: exit 1 and the exact diagnostic" % n, rc == 1 and err == want and out == "",
          "status %d\n got: %r\nwant: %r" % (rc, err, want))

# ---- a noiseless file, by hand --------------------------------------------------------------
# Rig convention (docs/kc-data.md): body roll + puts the right wheel in jounce, a left turn.
# Hand values: front left toe-in +0.05 deg/deg (inner wheel toes in = points right = out of
# the turn: roll steer +0.05), front right toe-in -0.03 deg/deg (outer wheel toes out =
# points right: +0.03); the axle value is the mean 0.04 = 4 %. Camber to the body, top out:
# right (outer) -0.2 deg/deg -> ground lean out 1 - 0.2 = 0.8; left +0.1 -> 1 - 0.1 = 0.9.
hand = {"front_toe_left": 0.05, "front_toe_right": -0.03, "front_camber_left": 0.1,
        "front_camber_right": -0.2}
want = {"roll steer": (0.05, 0.03, 0.04), "roll camber": (0.9, 0.8, 0.85)}
xs = [i / 20 for i in range(0, 61)] + [3 - i / 20 for i in range(1, 121)] + [-3 + i / 20 for i in range(1, 61)]
with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "roll.csv")
    with open(path, "w") as f:
        f.write("# test: roll\nbody_roll_deg," + ",".join(c + "_deg" for c in hand) + "\n")
        for x in xs:
            f.write(repr(x) + "," + ",".join(repr(g * x + 0.01) for g in hand.values()) + "\n")
    rc, out, err = run("kc", path, "--format", "json")
    got = {g["quantity"]: g for g in json.loads(out)["gradients"]} if rc == 0 else {}
    for q, (l, r, m) in want.items():
        g = got.get(q, {})
        ok = g and rel(g["left"], 100 * l) < 1e-12 and rel(g["right"], 100 * r) < 1e-12 and \
            rel(g["axle_value"], 100 * m) < 1e-12 and g["unit"] == "%" and abs(g["residual"]) < 1e-12
        check("noiseless roll file: %s left, right, axle to 1e-12 (hand values)" % q, ok,
              "%s %s" % (err, g))
    g = got.get("roll steer", {})
    check("noiseless: the fit window holds +-1 deg: 41 + 41 points, two strokes, no hysteresis",
          g.get("points") == 42 + 41 and abs(g.get("hysteresis", 1)) < 1e-12, str(g))
    # The same file, right wheel exported in the other sign: a left/right mismatch.
    with open(path, "w") as f:
        f.write("# test: roll\nbody_roll_deg,toe_left_deg,toe_right_deg\n")
        for x in xs:
            f.write("%r,%r,%r\n" % (x, 0.04 * x, 0.04 * x))
    rc, out, err = run("kc", path)
    check("right wheel in the other sign convention: mismatch, exit 1",
          rc == 1 and "left/right mismatch in test 'roll': toe_left gives 4 %, toe_right -4 %" in err, err)

# ---- the synthetic data files against designs/sedan.yaml ------------------------------------
# The generator's stated parameters (data file headers, tools/gen_kc_data.py): cubic term 8 %
# of the linear change at the stroke end X, noise sigma 0.003 deg toe / 0.005 deg camber /
# 0.01 mm displacement, hysteresis 0.01 deg / 0.02 deg / 0.05 mm, one cycle 0 -> X -> -X -> 0.
NONLIN = 0.08
SIGMA = {"toe": 0.003, "camber": 0.005, "lateral_displacement": 0.01}   # deg or mm
SWEEP = {"roll": (3.0, 0.05, 1.0), "lateral_parallel": (2000.0, 50.0, 1000.0),
         "lateral_opposed": (2000.0, 50.0, 1000.0), "aligning_parallel": (200.0, 5.0, 100.0)}
# designs/sedan.yaml, display units (%, deg/kN, deg/100Nm); opposed: 0.8 / 0.9 of parallel
SEDAN = {("front", "roll steer"): 4.0, ("front", "roll camber"): 85.0,
         ("rear", "roll steer"): -5.0, ("rear", "roll camber"): 60.0,
         ("front", "lateral-force steer"): 0.03, ("front", "lateral-force camber"): 0.25,
         ("rear", "lateral-force steer"): -0.025, ("rear", "lateral-force camber"): 0.20,
         ("front", "aligning-torque steer"): 0.25, ("front", "aligning-torque camber"): 0.05,
         ("rear", "aligning-torque steer"): 0.08, ("rear", "aligning-torque camber"): 0.03,
         ("front", "lateral compliance"): 0.6, ("rear", "lateral compliance"): 0.8}
OPPOSED = {"front": 0.8, "rear": 0.9}
OPP_LAT = {"front": 0.5, "rear": 0.7}


def window_stats(test):
    """S2, S4 of the window points of one stroke, and the stroke end X (input units)."""
    end, step, w = SWEEP[test]
    pts = [i * step for i in range(-int(w / step), int(w / step) + 1)]
    return sum(x * x for x in pts), sum(x ** 4 for x in pts), end


for test in SWEEP:
    fname = "data/sedan-kc-%s.csv" % test.replace("_", "-")
    rc, out, err = run("kc", fname, "--format", "json")
    if rc != 0:
        check("%s: kcsteer kc reads it" % fname, False, err)
        continue
    s2, s4, end = window_stats(test)
    # Least squares over a symmetric window: slope of g x + c x^3 is g + c S4/S2, and the
    # generator's c = NONLIN g / X^2: the fitted rig slope is g (1 + NONLIN S4/(S2 X^2)).
    bias = 1 + NONLIN * s4 / (s2 * end * end)
    for g in json.loads(out)["gradients"]:
        key = (g["axle"], g["quantity"])
        v = SEDAN[key]
        if test == "lateral_opposed":
            v = OPP_LAT[g["axle"]] if g["quantity"] == "lateral compliance" else v * OPPOSED[g["axle"]]
        # roll camber = 1 + (rig camber slope): only the rig part is biased
        expect = 100 + (v - 100) * bias if g["quantity"] == "roll camber" else v * bias
        # one wheel: each stroke's slope has sd sigma / sqrt(S2) (input units), averaged over
        # two strokes: / sqrt 2; converted to the display unit of the gradient
        q = "toe" if "steer" in g["quantity"] else "lateral_displacement" if "compliance" in g["quantity"] else "camber"
        sd = SIGMA[q] / math.sqrt(2 * s2)
        scale = {"roll": 100.0, "lateral_parallel": 1e3, "lateral_opposed": 1e3, "aligning_parallel": 100.0}[test]
        sd *= scale
        ok = all(abs(g[k] - expect) < 5 * sd for k in ("left", "right"))
        ok = ok and abs(g["axle_value"] - expect) < 5 * sd / math.sqrt(2)
        # residual: the noise (the cubic leaves < 1e-4 deg in the window); hysteresis: the
        # generator's loop width within 5 sd of an intercept (sigma sqrt(2/n))
        hyst = {"toe": 0.01, "camber": 0.02, "lateral_displacement": 0.05}[q]
        n = g["points"] / 2
        ok = ok and 0.7 * SIGMA[q] < g["residual"] < 1.3 * SIGMA[q]
        ok = ok and abs(g["hysteresis"] - hyst) < 5 * SIGMA[q] * math.sqrt(2 / n)
        check("%s %s %s: %.5g within 5 sd (%.2g) of %.5g %s" % (test, g["axle"], g["quantity"],
              g["axle_value"], sd, expect, g["unit"]), ok, json.dumps(g))

# ---- the design snippet loads and gives the same values ------------------------------------
rc, out, err = run("kc", "data/sedan-kc.csv", "--design-snippet")
check("--design-snippet: 12 lines, one per K&C key and axle", rc == 0 and out.count("{from: ") == 12, out + err)
with tempfile.TemporaryDirectory(dir=ROOT) as tmp:
    body = "".join(l for l in out.splitlines(True) if not l.startswith("#")).replace(
        "from: data/", "from: ../data/")
    base = ("vehicle: {mass: 1600 kg, yaw_inertia: 2650 kg*m^2, cg_to_front_axle: 1.05 m, "
            "wheelbase: 2.775 m}\nroll: {gradient: 3.6 deg/g}\n")
    body = body.replace("front:\n", "front:\n  axle_cornering_stiffness: 150 kN/rad\n  tyre: {pneumatic_trail: 28 mm, camber_stiffness: 50 N/deg}\n")
    body = body.replace("rear:\n", "rear:\n  axle_cornering_stiffness: 100 kN/rad\n  tyre: {pneumatic_trail: 25 mm, camber_stiffness: 40 N/deg}\n")
    d = os.path.join(tmp, "snippet.yaml")
    with open(d, "w") as f:
        f.write(base + body)
    rc2, out2, err2 = run("budget", d, "--format", "json")
    src = {s["key"]: s for s in json.loads(out2)["kc_sources"]} if rc2 == 0 else {}
    vals = {}
    for l in out.splitlines():
        if "{from:" in l:
            vals.setdefault(l.split(":")[0].strip(), []).append(float(l.split("#")[1].split()[0]))
    ok = rc2 == 0 and len(src) == 12 and all(
        rel(src[("front." if i == 0 else "rear.") + k]["value"], v[i]) < 1e-3
        for k, v in vals.items() for i in range(2))
    check("snippet as a design: 12 sources in budget JSON, the snippet's values", ok, err2 + out2[:300])

# ---- sedan-measured against sedan ----------------------------------------------------------
def tyre_blocks(text):
    """The `  tyre:` blocks of a design's text (the key line and the lines indented deeper)."""
    blocks, cur = [], None
    for l in text.splitlines(True):
        if l.startswith("  tyre:"):
            cur = [l]
            blocks.append(cur)
        elif cur is not None and (l.startswith("   ") or not l.strip()):
            cur.append(l)
        else:
            cur = None
    return ["".join(b) for b in blocks]


# sedan-measured takes its tyres from a .tir file, sedan types them: the K&C rows (which
# carry the tyre's cornering and camber stiffness) are compared on a copy of sedan-measured
# with sedan's typed tyre blocks, written here.
measured = open(os.path.join(ROOT, "designs/sedan-measured.yaml"), encoding="utf-8").read()
typed = open(os.path.join(ROOT, "designs/sedan.yaml"), encoding="utf-8").read()
tb_m, tb_t = tyre_blocks(measured), tyre_blocks(typed)
check("sedan-measured: both axles take their tyres from data/205-55R16-mf61.tir",
      len(tb_m) == 2 and all("property_file: ../data/205-55R16-mf61.tir" in t for t in tb_m), str(tb_m))
rc1, o1, e1 = run("budget", "designs/sedan.yaml", "--format", "json")
with tempfile.TemporaryDirectory(dir=os.path.join(ROOT, "designs")) as tmp:
    copy_text = measured
    for m_blk, t_blk in zip(tb_m, tb_t):
        copy_text = copy_text.replace(m_blk, t_blk, 1)
    with open(os.path.join(tmp, "measured-typed-tyres.yaml"), "w", encoding="utf-8") as f:
        f.write(copy_text.replace("../data/", "../../data/"))
    rc2, o2, e2 = run("budget", os.path.join(tmp, "measured-typed-tyres.yaml"), "--format", "json")
if rc1 == 0 and rc2 == 0 and len(tb_m) == 2:
    a, b = json.loads(o1), json.loads(o2)
    ra = {t["name"]: t for t in a["terms"]}
    rb = {t["name"]: t for t in b["terms"]}
    srcs = {s["key"]: s["value"] for s in b["kc_sources"]}
    coef = {"roll_steer": 4.0, "roll_camber": 85.0, "lateral_force_steer": 0.03,
            "lateral_force_camber": 0.25, "aligning_torque_steer": 0.25, "aligning_torque_camber": 0.05}
    coef_r = {"roll_steer": -5.0, "roll_camber": 60.0, "lateral_force_steer": -0.025,
              "lateral_force_camber": 0.20, "aligning_torque_steer": 0.08, "aligning_torque_camber": 0.03}
    # Each K&C row is its coefficient times factors that do not depend on it (roll gradient,
    # Cg, axle mass, trail; docs/conventions.md): measured row = sedan row x coefficient ratio.
    ok, diag, explained = True, [], 0.0
    for axle, cf, col in (("front", coef, "front_deg_per_g"), ("rear", coef_r, "rear_deg_per_g")):
        for k, c in cf.items():
            want_row = ra[k][col] * srcs["%s.%s" % (axle, k)] / c
            if rel(rb[k][col], want_row) > 1e-9:
                ok = False
                diag.append("%s %s: %r vs %r" % (axle, k, rb[k][col], want_row))
            explained += (rb[k][col] - ra[k][col]) * (1 if axle == "front" else -1)
    for k in ("tyre", "load_transfer", "steering_compliance"):
        ok = ok and ra[k]["front_deg_per_g"] == rb[k]["front_deg_per_g"] and ra[k]["rear_deg_per_g"] == rb[k]["rear_deg_per_g"]
    check("sedan-measured: every K&C row = sedan's row x (measured / typed coefficient)", ok, "; ".join(diag))
    dk = b["K_deg_per_g"] - a["K_deg_per_g"]
    # The rest is the aligning_torque_shift row, whose compliance sum moves with the K&C
    # values by ~1 %: a few 1e-4 deg/g.
    check("sedan-measured: K differs from sedan's by %.4f deg/g, the K&C rows give %.4f" % (dk, explained),
          abs(dk - explained) < 1e-3 and abs(dk) < 0.05, "%r %r" % (dk, explained))
else:
    check("budgets of sedan and sedan-measured", False, e1 + e2)

# The measured design's tyre rows from the .tir by hand. MF 6.1 (4.E25) at zero camber and
# INFLPRES = NOMPRES (dpi = 0): |Kya| = |PKY1| Fz0' sin(PKY4 atan(Fz/(PKY2 Fz0'))) LKY with
# Fz0' = FNOMIN LFZO; the tyre row is W/(2 |Kya(W/2)|) per axle, W = m g (b or a)/L.
tir = {}
for l in open(os.path.join(ROOT, "data/205-55R16-mf61.tir"), encoding="utf-8"):
    l = l.split("$")[0]
    if "=" in l:
        k, v = (x.strip() for x in l.split("=", 1))
        try:
            tir[k.upper()] = float(v)
        except ValueError:
            pass
fz0 = tir["FNOMIN"] * tir.get("LFZO", 1.0)
check("the .tir file is MF 6.1 at its nominal pressure (the hand formula's conditions)",
      tir["FITTYP"] == 61 and tir["INFLPRES"] == tir["NOMPRES"], str(tir.get("FITTYP")))


def kya(fz):
    return abs(tir["PKY1"]) * fz0 * math.sin(tir["PKY4"] * math.atan(fz / (tir["PKY2"] * fz0))) * tir.get("LKY", 1.0)


G, M, L, A = 9.80665, 1600.0, 2.775, 1.050     # designs/sedan-measured.yaml's vehicle block
rc, o, e = run("budget", "designs/sedan-measured.yaml", "--format", "json")
rows = {t["name"]: t for t in json.loads(o)["terms"]} if rc == 0 else {}
for axle, w in (("front", M * G * (L - A) / L), ("rear", M * G * A / L)):
    want_row = w / (2 * kya(w / 2)) / DEG
    got = rows.get("tyre", {}).get(axle + "_deg_per_g", float("nan"))
    check("sedan-measured %s tyre row %.6f deg/g = W/(2 Kya) from the .tir by hand (%.6f)"
          % (axle, got, want_row), rel(got, want_row) < 1e-9, e)

# ---- provenance in check, compare and the report ------------------------------------------
rc, out, err = run("check", "designs/sedan-measured.yaml")
lines = [l for l in out.splitlines() if l.startswith("  front.") or l.startswith("  rear.")]
check("check lists the 12 rig-file values with file, test, channel, window, residual",
      rc == 0 and len(lines) == 12 and all("test " in l and "window +-" in l and "residual " in l for l in lines)
      and "front.roll_steer" in lines[0] and "data/sedan-kc.csv" in lines[0], out + err)
rc, out, err = run("compare", "designs/sedan.yaml", "designs/sedan-measured.yaml", "--format", "json")
ds = json.loads(out)["designs"] if rc == 0 else []
check("compare JSON: no kc_sources for the typed design, 12 for the measured one",
      len(ds) == 2 and ds[0]["kc_sources"] == [] and len(ds[1]["kc_sources"]) == 12 and
      ds[1]["kc_sources"][0]["path"] == "data/sedan-kc.csv", err)
with tempfile.TemporaryDirectory() as tmp:
    rd = os.path.join(tmp, "rep")
    rc, out, err = run("report", "designs/sedan-measured.yaml", "-o", rd)
    md = open(os.path.join(rd, "report.md"), encoding="utf-8").read() if rc == 0 else ""
    charts = sorted(f for f in os.listdir(os.path.join(rd, "plots")) if f.startswith("kc-")) if rc == 0 else []
    check("report: a K&C section with the sources table and one chart per value (12)",
          "## K&C from rig data" in md and "| front.roll_steer | 3.973 % | data/sedan-kc.csv |" in md
          and len(charts) == 12, err + str(charts))
    # The chart's fit line: its slope is the table's rig slope (left wheel: roll steer = +slope).
    series = json.load(open(os.path.join(rd, "data", "kc-front-roll_steer.json"))) if rc == 0 else {}
    txt = json.dumps(series)
    check("report: the front roll steer chart's data has both wheels and both fit lines",
          "front_toe_left, measured" in txt and "front_toe_right, measured" in txt and
          "left, fit over the window" in txt and "right, fit over the window" in txt, txt[:300])

# ---- usage ----------------------------------------------------------------------------------
rc, out, err = run("kc")
check("kc without a file: usage error, exit 2", rc == 2, err)
rc, out, err = run("kc", "data/sedan-kc.csv", "--design-snippet", "--format", "json")
check("--design-snippet with --format: exit 2", rc == 2 and "--design-snippet prints YAML" in err, err)
rc, out, err = run("kc", "data/none.csv")
check("a missing data file: exit 1, located", rc == 1 and err.startswith("data/none.csv: error: cannot open"), err)

with tempfile.TemporaryDirectory() as tmp:
    fifo = os.path.join(tmp, "rig.csv")
    os.mkfifo(fifo)
    rc, out, err = run("kc", fifo)
    check("a FIFO as the data file: refused without blocking, exit 1",
          rc == 1 and err == "%s: error: cannot open: not a regular file (a FIFO)\n" % fifo, err)
    copy = os.path.join(tmp, "roll.csv")
    with open(copy, "w") as f:
        f.write(open(os.path.join(ROOT, "data/sedan-kc-roll.csv")).read())
    before = open(copy).read()
    rc, out, err = run("kc", copy, "-o", copy)
    check("-o onto the data file: refused (exit 4), the file unchanged",
          rc == 4 and open(copy).read() == before, err)

tap.emit(max_lines=20)
