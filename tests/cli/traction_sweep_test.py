#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# `sweep --ax` and `steering --ax` end to end (docs/traction.md, "Sweeps and the steering
# curves at ax"): the steady turn of a design without K&C at a constant ax against the
# closed form re-derived here, ax = 0 output unchanged, the exact messages, and the signs
# the texts give on the bundled designs (FWD more understeer under power, RWD less,
# braking on a front-biased split loosens the car).
# usage: traction_sweep_test.py KCSTEER SOURCE_ROOT       (TAP output)
import json
import math
import os
import re
import sys
import tempfile
import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
G = 9.80665


def run(*args):
    return tap.run(KCS, *args, cwd=ROOT)


def close(a, b, rel=1e-9, abs_=1e-12):
    return a is not None and b is not None and abs(a - b) <= rel * abs(b) + abs_


def sweep_json(*args):
    rc, out, e = run("sweep", *args, "--format", "json")
    return (json.loads(out) if rc == 0 else None), rc, e


# A design without roll, K&C, trails or steering compliance: the tyres carry the axle
# forces alone, so the turn at ax has a closed form.
M, A_, B_, H = 1000.0, 1.35, 1.15, 0.5
CF, CR = 53000.0, 60000.0
L = A_ + B_
SIMPLE = f"""vehicle:
  mass: {M} kg
  yaw_inertia: 1500 kg*m^2
  cg_to_front_axle: {A_} m
  cg_to_rear_axle: {B_} m
  cg_height: {H} m
front:
  axle_cornering_stiffness: {CF / 1000} kN/rad
rear:
  axle_cornering_stiffness: {CR / 1000} kN/rad
steering: {{ratio: 16}}
"""


def hand(ax_g, front_share):
    """Axle stiffnesses with the friction ellipse (mu 1) and the front force Fx_f.
    W_f = m g b/L - m ax h/L, W_r = m g a/L + m ax h/L, g_i = sqrt(1 - (Fx_i/W_i)^2)."""
    ax = ax_g * G
    wf = M * G * B_ / L - M * ax * H / L
    wr = M * G * A_ / L + M * ax * H / L
    fxf, fxr = front_share * M * ax, (1 - front_share) * M * ax
    cf = CF * math.sqrt(1 - (fxf / wf) ** 2)
    cr = CR * math.sqrt(1 - (fxr / wr) ** 2)
    return cf, cr, fxf


def delta(ay, kappa, cf, cr, fxf):
    """Lateral balance with Fx_f delta at the front axle (no trails: all of it off the front
    tyres): Yf = m b/L ay - Fx_f delta, Yr = m a/L ay; delta = L kappa + Yf/cf - Yr/cr, so
    delta (1 + Fx_f/cf) = L kappa + (m b/L/cf - m a/L/cr) ay."""
    return (L * kappa + (M * B_ / L / cf - M * A_ / L / cr) * ay) / (1 + fxf / cf)


with tempfile.TemporaryDirectory() as tmp:
    def design(name, extra):
        p = os.path.join(tmp, name)
        open(p, "w").write(SIMPLE + extra)
        return p

    bare = design("bare.yaml", "")
    fwd = design("fwd.yaml", "drive: {layout: FWD}\nbrakes: {front_share: 70 %}\n")
    rwd = design("rwd.yaml", "drive: {layout: RWD}\n")

    rc, out, e = run("sweep", bare, "--ax", "0.2")
    check("sweep --ax without drive: says what to add, exit 1", rc == 1 and e ==
          f"{bare}:1:1: error: an analysis under power (ax > 0) needs the drive layout: add "
          "drive: {layout: FWD, RWD or AWD} to the design\n", f"{rc} {e!r}")
    rc, out, e = run("steering", bare, "--ax", "-0.2")
    check("steering --ax braking without brakes: says what to add, exit 1", rc == 1 and e ==
          f"{bare}:1:1: error: an analysis under braking (ax < 0) needs the brake balance: add "
          "brakes: {front_share: ...} to the design\n", f"{rc} {e!r}")
    rc, out, e = run("sweep", fwd, "--ax", "2")
    check("sweep --ax out of range is a usage error", rc == 2 and e ==
          "kcsteer sweep: --ax 2: must be between -1.5 and 1.5 g (the range of road-vehicle "
          "traction and braking)\nTry 'kcsteer sweep --help'.\n", f"{rc} {e!r}")

    for fmt in ("text", "json", "csv"):
        a = run("sweep", "designs/sedan.yaml", "--ay-max", "0.3", "--step", "0.1", "--format", fmt)
        b = run("sweep", "designs/sedan.yaml", "--ay-max", "0.3", "--step", "0.1", "--format", fmt,
                "--ax", "0")
        check(f"sweep --ax 0 leaves the {fmt} output unchanged", a == b and a[0] == 0)
    a = run("steering", "designs/sedan.yaml", "--format", "json")
    b = run("steering", "designs/sedan.yaml", "--format", "json", "--ax", "0")
    check("steering --ax 0 leaves the output unchanged", a == b and a[0] == 0)

    # Constant radius 100 m: every point's steer against the closed form.
    for name, path, ax_g, share in (("FWD power", fwd, 0.2, 1.0), ("FWD braking 70 %", fwd, -0.3, 0.7),
                                    ("RWD power", rwd, 0.2, 0.0)):
        j, rc, e = sweep_json(path, "--ax", str(ax_g), "--ay-max", "0.5", "--step", "0.1")
        cf, cr, fxf = hand(ax_g, share)
        pts = j["points"] if j else []
        ok = len(pts) == 6 and all(
            close(p["steer_deg"], math.degrees(delta(p["ay_mps2"], 0.01, cf, cr, fxf))) for p in pts)
        check(f"{name}: sweep steer on 100 m = (L/R + (m_f/C_f' - m_r/C_r') ay)/(1 + Fx_f/C_f')", ok,
              str([(p["ay_g"], p["steer_deg"]) for p in pts[:2]]))
        k = math.degrees((M * B_ / L / cf - M * A_ / L / cr) / (1 + fxf / cf)) * G
        check(f"{name}: K tangent at constant radius by hand ({k:.6f} deg/g)",
              pts and all(close(p["K_tangent_deg_per_g"], k, 1e-7) for p in pts))
        check(f"{name}: reconciled to rounding (residual < 1e-9)",
              j and j["summary"]["max_residual"] < 1e-9, j and j["summary"]["max_residual"])

    # Constant speed 20 m/s: kappa = ay/U^2 in delta, so K along the test is
    # d(delta - L ay/U^2)/d(ay) = (L/U^2 + K'')/(1 + S) - L/U^2 (the path dependence).
    cf, cr, fxf = hand(0.2, 1.0)
    j, rc, e = sweep_json(fwd, "--ax", "0.2", "--test", "constant-speed", "--speed", "20m/s",
                          "--ay-max", "0.4", "--step", "0.2")
    kpp = M * B_ / L / cf - M * A_ / L / cr
    kspeed = math.degrees((L / 400 + kpp) / (1 + fxf / cf) - L / 400) * G
    pts = j["points"] if j else []
    check("FWD power at constant speed: steer with kappa = ay/U^2 by hand",
          len(pts) == 3 and all(close(p["steer_deg"], math.degrees(delta(p["ay_mps2"], p["ay_mps2"] / 400,
                                                                          cf, cr, fxf))) for p in pts))
    check(f"FWD power at constant speed: K along the test by hand ({kspeed:.6f} deg/g)",
          pts and all(close(p["K_tangent_deg_per_g"], kspeed, 1e-7) for p in pts[1:]))

    # steering --ax at 20 m/s: the road-wheel angle (L/U^2 + K'') ay/(1 + Fx_f/C_f').
    rc, out, e = run("steering", fwd, "--ax", "0.2", "--speed", "20m/s", "--step", "0.25", "--format", "json")
    sj = json.loads(out) if rc == 0 else {}
    got = sj.get("vs_ay", {}).get("road_wheel_angle_deg", [])
    want = [math.degrees((L / 400 + kpp) * i * 0.25 * G / (1 + fxf / cf)) for i in range(len(got))]
    check("steering --ax 0.2: road-wheel angle at 20 m/s by hand",
          len(got) == 5 and all(close(g_, w) for g_, w in zip(got, want)), f"{got} {want}")

    # report --ax: the traction rows at the given ax beside +/-0.2 g. combined_slip of the
    # constant-stiffness front: m_f/(g_f C_f) - m_f/C_f (docs/traction.md, S with C' = 0).
    out_dir = os.path.join(tmp, "rep")
    rc, out, e = run("report", fwd, "--ax", "0.35", "-o", out_dir)
    md = open(os.path.join(out_dir, "report.md")).read() if rc == 0 else ""
    cf, cr, fxf = hand(0.35, 1.0)
    cs = math.degrees(M * B_ / L / cf - M * B_ / L / CF) * G
    line = next((ln for ln in md.splitlines() if ln.startswith("| combined slip |")), "")
    cellv = line.split("|")[6].strip() if line.count("|") >= 8 else ""
    check("report --ax 0.35: a column pair at +0.35 g beside +/-0.2 g",
          "| front at +0.20 g | rear at +0.20 g | front at -0.20 g | rear at -0.20 g | "
          "front at +0.35 g | rear at +0.35 g |" in md, rc)
    check(f"report --ax 0.35: combined_slip front by hand ({cs:.4g} deg/g)",
          cellv and abs(float(cellv) - cs) <= 1e-3 * abs(cs), f"{cellv!r}")
    # The limit ay comes from the g-g, the envelope of the sweep's turns: the linear tyres
    # have no grip limit, so none is listed; on saturating tyres it is.
    check("report --ax 0.35, linear tyres: no limit ay listed (they have none)",
          rc == 0 and "the limit ay is" not in md)
    tyre = "  tyre: {cornering_stiffness: 0.2 1/deg, magic_formula: {peak_friction: 1, shape: 1.3}}\n"
    mft = os.path.join(tmp, "fwd-mf.yaml")
    open(mft, "w").write(open(fwd).read().replace(f"  axle_cornering_stiffness: {CF / 1000} kN/rad\n", tyre)
                         .replace(f"  axle_cornering_stiffness: {CR / 1000} kN/rad\n", tyre))
    rc, out, e = run("report", mft, "--ax", "0.35", "-o", os.path.join(tmp, "rep-mf"))
    md = open(os.path.join(tmp, "rep-mf", "report.md")).read() if rc == 0 else ""
    check("report --ax 0.35, saturating tyres: the limit ay at that ax is listed",
          "- at ax = +0.35 g the limit ay is " in md, e)
    rc, out, e = run("report", bare, "--ax", "0.2", "-o", os.path.join(tmp, "rep2"))
    check("report --ax without drive: says what to add, exit 1, nothing written", rc == 1 and e ==
          f"{bare}:1:1: error: an analysis under power (ax > 0) needs the drive layout: add "
          "drive: {layout: FWD, RWD or AWD} to the design\n" and not os.path.exists(
              os.path.join(tmp, "rep2")), f"{rc} {e!r}")
    rc, out, e = run("report", "specs/sedan-targets.yaml", "--ax", "0.2", "-o", os.path.join(tmp, "rep3"))
    check("report --ax on a spec is a usage error", rc == 2 and e ==
          "kcsteer report: --ax is for a design report (a spec's targets give at_ax)\n"
          "Try 'kcsteer report --help'.\n", f"{rc} {e!r}")

    # A spec target at_ax: K at 0.2 g of power, (m_f/C_f' - m_r/C_r)/(1 + Fx_f/C_f'), with
    # the rear stiffness free; the base value and the optimum C_r by hand.
    spec = os.path.join(tmp, "ax.yaml")
    open(spec, "w").write("name: at_ax\ndesign: fwd.yaml\nobjective: least_change\nfree:\n"
                          "  rear.axle_cornering_stiffness: {min: 40 kN/rad, max: 90 kN/rad}\n"
                          "targets:\n  - {metric: K_deg_per_g, at_ax: 0.2 g, value: 1.0, "
                          "tolerance: 0.0001}\n")
    rc, out, e = run("optimise", spec, "--format", "json")
    oj = json.loads(out) if rc == 0 else {}
    cf, cr, fxf = hand(0.2, 1.0)
    kbase = math.degrees((M * B_ / L / cf - M * A_ / L / CR) / (1 + fxf / cf)) * G
    tg = (oj.get("targets") or [{}])[0]
    check(f"spec at_ax 0.2 g: the base K by hand ({kbase:.6f} deg/g, not the 0 g value)",
          close(tg.get("base"), kbase, 1e-9), f"{rc} {e!r} {tg}")
    k_si = tg.get("achieved", 0.0) / math.degrees(1) / G
    cr_want = M * A_ / L / (M * B_ / L / cf - k_si * (1 + fxf / cf))
    fr = (oj.get("free") or [{}])[0]
    check(f"spec at_ax 0.2 g: the optimum rear stiffness by hand ({cr_want:.1f} N/rad)",
          close(fr.get("optimum"), cr_want, 1e-8), f"{fr}")

# The signs of the texts on the bundled designs, at 0.3 g on the 100 m circle. The coupe's
# load-sensitive tyres make the longitudinal transfer an understeer effect at every layout;
# at 0.4 g of power its rear combined_slip outweighs it (the budget: K 1.59 -> 0.89 deg/g).
def k_at(path, ax, ay=0.3):
    j, rc, e = sweep_json(path, "--ax", str(ax), "--ay-max", str(ay), "--step", str(ay))
    return j["points"][-1]["K_tangent_deg_per_g"] if j else None


for path, ax, sign, what in (("designs/sedan.yaml", 0.2, 1, "sedan (FWD) under power: more understeer"),
                             ("designs/coupe-rwd.yaml", 0.4, -1, "coupe (RWD) under power: less understeer"),
                             ("designs/sedan.yaml", -0.2, -1, "sedan braking on 70 % front: the rear loosens")):
    k0, k1 = k_at(path, 0), k_at(path, ax)
    check(f"sweep --ax {ax}: {what} ({k0} -> {k1} deg/g)", k0 is not None and k1 is not None and
          sign * (k1 - k0) > 0.05)

j, rc, e = sweep_json("designs/sedan.yaml", "--ax", "0.2", "--ay-max", "0.3", "--step", "0.1")
pts = j["points"] if j else []
check("sedan --ax 0.2: the 0 g point reconciles to rounding", pts and pts[0]["residual"] < 1e-9,
      pts and pts[0]["residual"])
check("sedan --ax 0.2: traction rows in the JSON budget", pts and
      "combined_slip_deg_per_g" in pts[1]["budget"]["front"] and
      pts[1]["budget"]["front"]["combined_slip_deg_per_g"] > 0)

# Without a front longitudinal force (RWD under power) the sweep's solve and the budget are
# the same linearisation: the coupe, with its tables and load-sensitive tyres, reconciles
# to rounding at every ay (the 1e-3 at ay > 0 elsewhere is Fx_f delta's, docs/traction.md).
j, rc, e = sweep_json("designs/coupe-rwd.yaml", "--ax", "0.2", "--ay-max", "0.6", "--step", "0.1")
check("coupe (RWD) --ax 0.2: reconciled to rounding at every ay",
      j and j["summary"]["max_residual"] < 1e-9 and len(j["points"]) == 7,
      j and j["summary"]["max_residual"])

# With a front longitudinal force (FWD under power, any front braking) each sweep point's
# budget is taken at the point's own road-wheel steer (kcs_budget_compute_ax_turn()), so the
# constant-ax sweep meets the sweep's own standard (docs/sweep.md, "Reconciliation"):
# typically 1e-12 to 1e-9, at most 2e-5 where a point lies within the difference step of a
# table or valve-curve knot. (It was of order 1e-3 at ay > 0, 1.6e-2 on the sedan at +0.2 g.)
with tempfile.TemporaryDirectory() as tmp:
    rwd_sedan = os.path.join(tmp, "sedan-rwd.yaml")
    # as RWD the sedan's driveshafts (a driven front axle's) go
    open(rwd_sedan, "w").write(re.sub(r"\n  driveshaft: \{[^}]*\}", "",
                                      open(os.path.join(ROOT, "designs", "sedan.yaml")).read())
                               .replace("layout: FWD", "layout: RWD"))
    for path, what in (("designs/sedan.yaml", "sedan (FWD)"), ("designs/coupe-rwd.yaml", "coupe (RWD)"),
                       (rwd_sedan, "sedan as RWD")):
        for ax in ("0.2", "-0.2"):
            for test in (("--test", "constant-radius"), ("--test", "constant-speed", "--speed", "80km/h")):
                j, rc, e = sweep_json(path, "--ax", ax, "--ay-max", "0.7", "--step", "0.05", *test)
                res = [p["residual"] for p in j["points"]] if j else []
                typical = sum(r <= 1e-9 for r in res)
                check(f"{what} --ax {ax} {test[1]}: reconciled as at ax = 0 (max {max(res or [1]):.2g}, "
                      f"{typical}/{len(res)} points <= 1e-9)",
                      len(res) >= 10 and max(res) <= 2e-5 and typical >= len(res) - 2, e)

# The 0 g point of a constant-radius sweep under power (issue 13): K tangent is the limit
# of the tangents from the right, checked against an independent one-sided difference of
# the printed steer, the second-order forward formula on three points 0, h, 2h:
#   e'(0) ~ (-3 e(0) + 4 e(h) - e(2h)) / (2 h),  e = delta - L/R.
# (The path difference about 0 g took the mirrored turn at -h, whose e is not the
# continuation when e(0) != 0 under power: -2003 deg/g on the nonlinear sedan.) At 0 g the
# secant (delta - L/R)/ay has no value there: null with the reason.
NO_SECANT = ("at 0 g delta differs from L/R (the front force balances Fx_f delta), "
             "so (delta - L/R)/ay has no value")
for path, ax, hg in (("designs/sedan-nonlinear.yaml", "0.2", 0.005),
                     ("designs/sedan.yaml", "0.2", 0.005),
                     ("designs/sedan.yaml", "-0.2", 0.005)):
    j, rc, e = sweep_json(path, "--ax", ax, "--step", str(hg), "--ay-max", str(2 * hg))
    P = j["points"] if j else []
    ok = len(P) == 3
    if ok:
        ee = [p["steer_deg"] - p["ackermann_steer_deg"] for p in P]
        fwd = (-3 * ee[0] + 4 * ee[1] - ee[2]) / (2 * hg)
        k0 = P[0]["K_tangent_deg_per_g"]
        ok = k0 is not None and abs(k0 - fwd) <= 0.01 * abs(fwd)
    check(f"{path} --ax {ax}: K tangent at 0 g within 1 % of the one-sided difference",
          ok, P and (P[0]["K_tangent_deg_per_g"], fwd if len(P) == 3 else None, e))
    check(f"{path} --ax {ax}: K secant at 0 g is null with the reason, defined beyond",
          len(P) == 3 and P[0]["K_secant_deg_per_g"] is None and P[0].get("K_secant_none") == NO_SECANT
          and P[1]["K_secant_deg_per_g"] is not None and "K_secant_none" not in P[1], e)
rc, out, e = run("sweep", "designs/sedan-nonlinear.yaml", "--ax", "0.2", "--step", "0.01", "--ay-max", "0.01")
rows = [l.split() for l in out.splitlines() if re.match(r"^ 0\.0[01]0 ", l)]
check("sweep text --ax 0.2: Ksec 'none' at 0 g with the reason, a number at 0.01 g",
      rc == 0 and len(rows) >= 2 and rows[0][11] == "none" and rows[1][11] != "none"
      and f"Ksec none: {NO_SECANT}" in out.splitlines(), out[-400:] + e)
# RWD under power has no front force, so delta(0) = L/R and the secant at 0 g is the tangent.
j, rc, e = sweep_json("designs/coupe-rwd.yaml", "--ax", "0.2", "--step", "0.01", "--ay-max", "0.01")
check("coupe (RWD) --ax 0.2: K secant at 0 g = K tangent (delta(0) = L/R)",
      j and j["points"][0]["K_secant_deg_per_g"] == j["points"][0]["K_tangent_deg_per_g"]
      and abs(j["points"][0]["handling_L_over_R_minus_steer_deg"]) < 1e-12, e)

sys.exit(1 if tap.emit() else 0)
