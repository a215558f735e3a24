#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# `--ax` and `kcsteer gg` end to end (docs/traction.md): the exact messages when a design
# lacks what ax needs, option ranges, ax = 0 output unchanged, and numbers against hand
# derivations re-implemented here from the formulas of docs/traction.md.
# usage: traction_test.py KCSTEER SOURCE_ROOT       (TAP output)
import json
import math
import os
import sys
import tempfile
import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
G = 9.80665


def run(*args):
    return tap.run(KCS, *args, cwd=ROOT)


def expect(name, args, status, err):
    rc, out, e = run(*args)
    check(name, rc == status and e == err, f"status {rc}, stderr {e!r}")


SIMPLE = """vehicle:
  mass: 1000 kg
  yaw_inertia: 1500 kg*m^2
  cg_to_front_axle: 1.35 m
  cg_to_rear_axle: 1.15 m
  cg_height: 0.5 m
front:
  axle_cornering_stiffness: 53 kN/rad
rear:
  axle_cornering_stiffness: 60 kN/rad
"""

with tempfile.TemporaryDirectory() as tmp:
    bare = os.path.join(tmp, "bare.yaml")
    open(bare, "w").write(SIMPLE)
    fwd = os.path.join(tmp, "fwd.yaml")
    open(fwd, "w").write(SIMPLE + "drive: {layout: FWD}\nbrakes: {front_share: 70 %}\n")

    expect("power without drive: says what to add, exit 1", ["budget", bare, "--ax", "0.2"], 1,
           f"{bare}:1:1: error: an analysis under power (ax > 0) needs the drive layout: add "
           "drive: {layout: FWD, RWD or AWD} to the design\n")
    expect("braking without brakes: says what to add, exit 1", ["budget", bare, "--ax", "-0.2"], 1,
           f"{bare}:1:1: error: an analysis under braking (ax < 0) needs the brake balance: add "
           "brakes: {front_share: ...} to the design\n")
    expect("--ax out of range is a usage error", ["budget", fwd, "--ax", "2"], 2,
           "kcsteer budget: --ax 2: must be between -1.5 and 1.5 g (the range of road-vehicle "
           "traction and braking)\nTry 'kcsteer budget --help'.\n")
    # m ax = 4903 N against W_f = 1000 g 1.15/2.5 - 1000 (0.5 g) 0.5/2.5 = 3530 N.
    expect("--ax beyond the front's traction: no steady turn, exit 3", ["budget", fwd, "--ax", "0.5"], 3,
           f"{fwd}: error: the front axle cannot transmit 4903 N of tractive force on 3530 N of "
           "load (friction 1) at ax = 0.500 g\n")
    expect("--directions outside 4..3600", ["gg", fwd, "--directions", "3"], 2,
           "kcsteer gg: --directions 3: must be a whole number from 4 to 3600\n"
           "Try 'kcsteer gg --help'.\n")

    # ax = 0 prints today's budget, byte for byte, in every format.
    for fmt in ("text", "json", "csv"):
        a = run("budget", "designs/sedan.yaml", "--format", fmt)
        b = run("budget", "designs/sedan.yaml", "--format", fmt, "--ax", "0")
        check(f"--ax 0 leaves the {fmt} budget unchanged", a == b and a[0] == 0)

    # FWD at 0.2 g by hand (docs/traction.md): W_f = m g b/L - m ax h/L, g_f from the
    # ellipse, K = (m_f/(g_f C_f) - m_r/C_r)/(1 + Fx/(g_f C_f)) at constant radius.
    rc, out, e = run("budget", fwd, "--ax", "0.2", "--format", "json")
    j = json.loads(out) if rc == 0 else {}
    m, a, b, h, L, ax = 1000.0, 1.35, 1.15, 0.5, 2.5, 0.2 * G
    wf = m * G * b / L - m * ax * h / L
    fx = m * ax
    cf = 53000.0 * math.sqrt(1 - (fx / wf) ** 2)
    k = (m * b / L / cf - m * a / L / 60000.0) / (1 + fx / cf)
    u = 180 / math.pi * G
    check("FWD 0.2 g: K by hand", rc == 0 and abs(j["K_deg_per_g"] - k * u) < 1e-9 * abs(k * u),
          f"{j.get('K_deg_per_g')} vs {k * u}")
    rows = {t["name"]: t for t in j.get("traction_terms", [])}
    check("FWD 0.2 g: combined_slip row by hand",
          abs(rows.get("combined_slip", {}).get("front_deg_per_g", 0)
              - (m * b / L) * (1 / cf - 1 / 53000.0) * u) < 1e-9)
    check("FWD 0.2 g: tractive_lateral row by hand",
          abs(rows.get("tractive_lateral", {}).get("front_deg_per_g", 0) + fx * k / cf * u) < 1e-9)
    check("FWD 0.2 g: reconciled", rc == 0 and j["reconciliation"]["residual"] < 1e-6)
    # At ay > 0 with a front longitudinal force the rows are taken at the turn's own front
    # force F_f A - k_f Fx_f delta: the ax = 0 standard (it was ~1e-4 at F_f A).
    for axg, ayg in (("0.2", "0.3"), ("-0.3", "0.1")):
        rc2, out2, _ = run("budget", "designs/sedan.yaml", "--ax", axg, "--ay", ayg, "--format", "json")
        res = json.loads(out2)["reconciliation"]["residual"] if rc2 == 0 else 1.0
        check(f"sedan ax {axg} g, ay {ayg} g: reconciled to rounding", res < 1e-9, f"{res}")

    # The g-g diagram is the envelope of the sweep's steady states, so it needs tyres with
    # a grip limit: the same car on saturating tyres (Magic Formula, C proportional to Fz,
    # mu = 1 at every load, no trails, no camber thrust). By hand: pure ay = mu g (each axle
    # needs m_i ay and has mu m_i g); full power (a straight line: no lateral force)
    # ax = mu g (b/L)/(1 + mu h/L); braking, 70 % front: the front limits at
    # mu g (b/L)/(0.7 - mu h/L).
    mft = os.path.join(tmp, "mf.yaml")
    tyre = "  tyre: {cornering_stiffness: 0.2 1/deg, magic_formula: {peak_friction: 1, shape: 1.3}}\n"
    open(mft, "w").write(SIMPLE.replace("  axle_cornering_stiffness: 53 kN/rad\n", tyre)
                         .replace("  axle_cornering_stiffness: 60 kN/rad\n", tyre)
                         + "drive: {layout: FWD}\nbrakes: {front_share: 70 %}\n")
    open(os.path.join(tmp, "bare-mf.yaml"), "w").write(
        SIMPLE.replace("  axle_cornering_stiffness: 53 kN/rad\n", tyre)
        .replace("  axle_cornering_stiffness: 60 kN/rad\n", tyre))
    rc, out, e = run("gg", mft, "--directions", "4", "--format", "json")
    pts = json.loads(out)["points"] if rc == 0 else []
    check("g-g: four directions", len(pts) == 4, e)
    if len(pts) == 4:
        check("g-g: full power by hand", abs(pts[0]["ax_g"] - (b / L) / (1 + h / L)) < 1e-9
              and pts[0]["limiting_axle"] == "front")
        check("g-g: pure ay = mu g", abs(pts[1]["ay_g"] - 1.0) < 1e-9 and pts[1]["ax_g"] == 0)
        check("g-g: braking by hand", abs(-pts[2]["ax_g"] - (b / L) / (0.7 - h / L)) < 1e-9
              and pts[2]["limiting_axle"] == "front")
    rc, out, e = run("gg", bare.replace("bare.yaml", "bare-mf.yaml"), "--directions", "4")
    check("g-g without drive or brakes: only the pure-ay directions",
          rc == 0 and "not computed (no drive: in the design)" in out
          and "not computed (no brakes: in the design)" in out and "nan" not in out.lower(), out)

    # trim --ax: the 2-DOF turn with the budget's effective stiffnesses at ax. Steady
    # state at U, ay: delta = L/R + K ay (constant radius and speed alike for the 2-DOF
    # model), with K the FWD 0.2 g gradient derived above.
    rc, out, e = run("trim", fwd, "--speed", "20m/s", "--ay", "0.3", "--ax", "0.2", "--format", "json")
    t = json.loads(out) if rc == 0 else {}
    ay = 0.3 * G
    want = math.degrees(L / (20.0 ** 2 / ay) + k * ay)
    check("trim --ax: steer = L/R + K ay with the traction K", rc == 0
          and abs(t["steer_angle_deg"] - want) < 1e-9 * want
          and t["longitudinal_acceleration_g"] == 0.2, f"{t.get('steer_angle_deg')} vs {want}")
    expect("trim --ax without drive: what to add", ["trim", bare, "--speed", "20m/s", "--ay", "0.3",
                                                    "--ax", "0.1"], 1,
           f"{bare}:1:1: error: an analysis under power (ax > 0) needs the drive layout: add "
           "drive: {layout: FWD, RWD or AWD} to the design\n")

    # gg --ax: the limit ay at ax = 0.2 g, FWD, with the tractive force's lateral part
    # counted at the converged steer. No trails, so k_f = 1, k_r = 0: the front tyres give
    # m_f ay - Fx delta and have at most the peak of their curve scaled by the ellipse,
    # g_f mu W_f' = sqrt((mu W_f')^2 - Fx^2), W_f' = m g b/L - m ax h/L (mu 1, no lateral
    # transfer without tracks), reached at the peak slip tan(pi/(2C))/B of the Magic
    # Formula D sin(C atan(B alpha)), B = C_alpha/(C D) = (0.2/deg)/1.3. At 100 km/h delta
    # = L ay/U^2 + alpha_f - alpha_r, alpha_r from m_r ay = mu W_r' sin(C atan(B alpha_r)).
    # The limit solves m_f ay - Fx (L ay/U^2 + alpha_peak - alpha_r(ay)) = g_f mu W_f'
    # (bisected here); the rear would hold up to mu W_r'/m_r. Without the lateral part
    # (delta = 0: the model before) it was sqrt(W_f'^2 - Fx^2)/m_f = 0.8029 g.
    wf2 = m * G * b / L - m * ax * h / L
    wr2 = m * G * a / L + m * ax * h / L
    gf2 = math.sqrt(1 - (m * ax / wf2) ** 2)
    bmf = 0.2 * 180 / math.pi / 1.3
    apk = math.tan(math.pi / 2.6) / bmf
    U = 100 / 3.6

    def front_margin(ay):
        alpha_r = math.tan(math.asin((m * a / L) * ay / wr2) / 1.3) / bmf
        return (m * b / L) * ay - m * ax * (L * ay / U ** 2 + apk - alpha_r) - gf2 * wf2

    lo_ay, hi_ay = 0.5 * G, wr2 / (m * a / L)
    for _ in range(200):
        mid = 0.5 * (lo_ay + hi_ay)
        lo_ay, hi_ay = (mid, hi_ay) if front_margin(mid) < 0 else (lo_ay, mid)
    want_lim = lo_ay / G
    rc, out, e = run("gg", mft, "--directions", "4", "--ax", "0.2", "--format", "json")
    lim = json.loads(out).get("limit", {}) if rc == 0 else {}
    check("gg --ax: limit ay with Fx_f delta at the converged steer, by an independent solve",
          abs(lim.get("ay_g", 0) - want_lim) < 1e-9 and want_lim > 0.85
          and lim.get("limiting_axle") == "front" and lim.get("limit_behaviour") == "plough",
          f"{lim} vs {want_lim}")
    rc, out, e = run("sweep", mft, "--ax", "0.2", "--test", "constant-speed", "--speed", "100km/h",
                     "--step", "0.05", "--ay-max", "1.5", "--format", "json")
    sw = json.loads(out) if rc == 0 else {}
    pts = sw.get("points", [])
    check("sweep --ax: the same limit and axle", rc == 0
          and abs(sw["summary"].get("limit_ay_g", 0) - want_lim) < 1e-9
          and sw["summary"].get("limiting_axle") == "front", out[-400:] + e)
    # The last point before the limit (0.85 g) is past where the turn exists with delta = 0
    # (0.8029 g): its steer solves delta = L ay/U^2 + alpha_f - alpha_r with the front
    # giving m_f ay - Fx delta (alpha_f on the rising branch, bisected here).
    ay85 = 0.85 * G
    alpha_r85 = math.tan(math.asin((m * a / L) * ay85 / wr2) / 1.3) / bmf

    def steer_gap(d):
        y = ((m * b / L) * ay85 - m * ax * d) / (gf2 * wf2)
        alpha_f = math.tan(math.asin(y) / 1.3) / bmf if y < 1 else apk
        return d - (L * ay85 / U ** 2 + alpha_f - alpha_r85)

    dlo, dhi = ((m * b / L) * ay85 - gf2 * wf2) / (m * ax), 0.5
    for _ in range(200):
        mid = 0.5 * (dlo + dhi)
        dlo, dhi = (mid, dhi) if steer_gap(mid) < 0 else (dlo, mid)
    p85 = [p for p in pts if abs(p.get("ay_g", 0) - 0.85) < 1e-12]
    check("sweep --ax 0.2 at 0.85 g (beyond the old limit): the steer of an independent solve",
          len(p85) == 1 and abs(p85[0]["steer_deg"] - math.degrees(dlo)) < 1e-7,
          f"{p85} vs {math.degrees(dlo)}")

    # AWD: the split shares Fx; with 40 % front the combined_slip row is in both axles.
    awd = os.path.join(tmp, "awd.yaml")
    open(awd, "w").write(SIMPLE + "drive: {layout: AWD, front_torque_share: 40 %}\n")
    rc, out, e = run("budget", awd, "--ax", "0.2", "--format", "json")
    rows = {t["name"]: t for t in json.loads(out).get("traction_terms", [])} if rc == 0 else {}
    wr = m * G * a / L + m * ax * h / L
    gf = math.sqrt(1 - (0.4 * fx / wf) ** 2)
    gr = math.sqrt(1 - (0.6 * fx / wr) ** 2)
    check("AWD 40 %: combined_slip rows by hand",
          abs(rows.get("combined_slip", {}).get("front_deg_per_g", 0)
              - (m * b / L) * (1 / (53000.0 * gf) - 1 / 53000.0) * u) < 1e-9
          and abs(rows.get("combined_slip", {}).get("rear_deg_per_g", 0)
                  - (m * a / L) * (1 / (60000.0 * gr) - 1 / 60000.0) * u) < 1e-9, out + e)

    # Torque steer (docs/traction.md "Torque steer"), re-derived here: T = (Fx_f/2) r per
    # wheel, the rack moment M = T (sin thR - sin thL), the road wheels turn M/K_ss with the
    # wheel held (to the right: the larger angle) and the driver holds M/ratio; in roll
    # the right end rises z = phi t/2, dM/day = -T kp (t/2) (cos thR/lR + cos thL/lL),
    # steer out of the turn dM/day / K_ss.
    shaft = os.path.join(tmp, "shaft.yaml")
    open(shaft, "w").write(
        SIMPLE.replace("front:\n", "front:\n  track: 1.5 m\n")
        + "roll: {gradient: 4 deg/g}\n"
        + "steering: {stiffness: 416 N*m/deg, caster_trail: 20 mm, ratio: 16}\n"
        + "drive:\n  layout: FWD\n  driveshaft: {angle_left: 3 deg, angle_right: 7 deg, "
          "length_left: 450 mm, length_right: 650 mm, wheel_radius: 300 mm}\n"
        + "brakes: {front_share: 70 %}\n")
    D = math.pi / 180
    T = 0.5 * 1000 * 0.2 * G * 0.3
    kss = 416 / D
    M = T * (math.sin(7 * D) - math.sin(3 * D))
    kp = 4 * D / G
    dm = -T * kp * 0.75 * (math.cos(7 * D) / 0.65 + math.cos(3 * D) / 0.45)
    rc, out, e = run("budget", shaft, "--ax", "0.2", "--format", "json")
    ts = json.loads(out).get("torque_steer", {}) if rc == 0 else {}
    check("torque steer row and pull by hand (JSON)",
          abs(ts.get("front_deg_per_g", 0) - dm / kss / D * G) < 1e-9
          and abs(ts.get("pull_road_wheel_angle_deg", 0) + M / kss / D) < 1e-9
          and abs(ts.get("pull_steering_wheel_torque_Nm", 0) - M / 16) < 1e-9, out + e)
    rc, out, e = run("budget", shaft, "--ax", "0.2")
    line = [l for l in out.splitlines() if l.startswith("torque-steer pull")]
    check("torque steer pull in the text, with its side and units",
          rc == 0 and line == [f"torque-steer pull            {M / kss / D:.4f} deg road-wheel "
                               "angle to the right with the steering wheel held straight; "
                               f"holding torque {M / 16:.3f} N*m"], out + e)
    # torque_steer is a listed front row: the JSON terms and traction terms then sum to Df
    # and Dr, as every other row does (it was in Df without being listed).
    rc, out, e = run("budget", shaft, "--ax", "0.2", "--format", "json")
    j = json.loads(out) if rc == 0 else {}
    rows = j.get("terms", []) + j.get("traction_terms", [])
    tsr = [t for t in j.get("traction_terms", []) if t["name"] == "torque_steer"]
    check("torque_steer listed in the budget's traction terms (JSON), front only, by hand",
          len(tsr) == 1 and abs(tsr[0]["front_deg_per_g"] - dm / kss / D * G) < 1e-9
          and tsr[0]["rear_deg_per_g"] == 0, out + e)
    check("the listed rows sum to Df and Dr with torque steer (JSON)", rc == 0
          and abs(sum(t["front_deg_per_g"] for t in rows) - j["Df_deg_per_g"]) < 1e-9
          and abs(sum(t["rear_deg_per_g"] for t in rows) - j["Dr_deg_per_g"]) < 1e-9, out + e)
    rc, out, e = run("budget", shaft, "--ax", "0.2", "--format", "csv")
    csvrows = {l.split(",")[0]: l.split(",") for l in out.splitlines()}
    check("torque_steer row in the budget CSV with its unit",
          rc == 0 and csvrows.get("torque_steer", [""])[-1] == "deg/g"
          and abs(float(csvrows["torque_steer"][1]) - dm / kss / D * G) < 1e-9, out + e)
    rc, out, e = run("sweep", shaft, "--ax", "0.2", "--step", "0.1", "--ay-max", "0.3",
                     "--format", "json")
    pts = json.loads(out)["points"] if rc == 0 else []
    sums_ok = len(pts) == 4
    for p in pts:
        fr, rr = p["budget"]["front"], p["budget"]["rear"]
        sums_ok = sums_ok and "torque_steer_deg_per_g" in fr and "torque_steer_deg_per_g" not in rr \
            and abs(sum(fr.values()) - p["Df_deg_per_g"]) < 1e-9 \
            and abs(sum(rr.values()) - p["Dr_deg_per_g"]) < 1e-9
    check("sweep --ax: torque_steer listed at each point (front), rows sum to Df and Dr",
          sums_ok and pts[0]["budget"]["front"]["torque_steer_deg_per_g"] < 0, out[-300:] + e)
    rc, out, e = run("sweep", shaft, "--ax", "0.2", "--step", "0.1", "--ay-max", "0.3",
                     "--format", "csv")
    head = out.splitlines()[0].split(",") if rc == 0 else []
    check("sweep --ax CSV: a front_torque_steer_deg_per_g column, no rear one",
          "front_torque_steer_deg_per_g" in head and "rear_torque_steer_deg_per_g" not in head, e)
    rc, out, e = run("sweep", shaft, "--ax", "-0.2", "--step", "0.1", "--ay-max", "0.3",
                     "--format", "csv")
    check("sweep braking: no torque_steer column (the row applies under power only)",
          rc == 0 and "front_torque_steer_deg_per_g" not in out.splitlines()[0].split(","), e)
    for args in (["--ax", "0"], ["--ax", "-0.2"], []):
        rc, out, e = run("budget", shaft, *args)
        check(f"no torque steer row or pull at {args or 'no --ax'}",
              rc == 0 and not [l for l in out.splitlines() if l.startswith("torque")], out + e)

    # The report's traction table is the budget of `budget --ax` (the rows at the turn's own
    # steer), so its torque-steer row and Df equal the CLI's JSON and its reconciliation
    # residual is as small (it was 1.9e-4 when the report took the straight-running point).
    import fixtures
    rdir = os.path.join(tmp, "sedan-report")
    rc, out, e = run("report", "designs/sedan.yaml", "-o", rdir)
    rows = {r[0]: r for r in fixtures.md_table(fixtures.read_text(os.path.join(rdir, "report.md")),
                                               "row (deg/g)")}
    rc2, out2, e2 = run("budget", "designs/sedan.yaml", "--ax", "0.2", "--format", "json")
    j = json.loads(out2) if rc2 == 0 else {}
    ts = {t["name"]: t["front_deg_per_g"] for t in j.get("traction_terms", [])}.get("torque_steer")
    ok = rc == 0 and rc2 == 0 and "torque steer" in rows and ts is not None
    check("report traction table: torque steer and Df at +0.2 g as budget --ax",
          ok and abs(float(rows["torque steer"][1]) - ts) <= 5e-4 * abs(ts)
          and abs(float(rows["Df, Dr (all rows)"][1]) - j["Df_deg_per_g"]) <= 5e-4 * j["Df_deg_per_g"],
          f"{rows.get('torque steer')} {ts} {e}{e2}")
    check("report traction table: reconciliation residual at +0.2 g below 1e-6",
          ok and float(rows["reconciliation residual"][1]) < 1e-6
          and float(rows["reconciliation residual"][2]) < 1e-6, str(rows.get("reconciliation residual")))

# designs/sedan-measured.yaml (property files, FWD, 70 % front brakes): the combined_slip row
# takes the file's combined-slip functions; the texts' signs; a force beyond the file's
# longitudinal peak. By hand at 0.6 g: W_f = 1600 g 1.725/2.775 - 1600 (0.6 g) 0.55/2.775
# = 9753.7 - 1865.9 = 7888 N, Fx_f = 1600 (0.6 g) = 9414 N; per wheel 4707 N against the
# peak Dx + SVx = 1.151 x 3944 + 48 = 4588 N (PDX1 1.15, PDX2 -0.08, PVX1 0.012).
def budget_json(*args):
    rc, out, e = run("budget", "designs/sedan-measured.yaml", "--format", "json", *args)
    return rc, (json.loads(out) if rc == 0 else {}), e


rc0, j0, e0 = budget_json()
rcp, jp, ep = budget_json("--ax", "0.2")
rcb, jb, eb = budget_json("--ax", "-0.2")
ok = rc0 == 0 and rcp == 0 and rcb == 0
tp = {t["name"]: t for t in jp.get("traction_terms", [])}
check("sedan-measured --ax 0.2: more understeer under power (FWD), combined_slip front > 0",
      ok and jp["K_deg_per_g"] > j0["K_deg_per_g"]
      and tp["combined_slip"]["front_deg_per_g"] > 0 and tp["combined_slip"]["rear_deg_per_g"] == 0,
      f"{e0}{ep}{eb}")
check("sedan-measured --ax -0.2: braking on a front-biased split loosens the rear",
      ok and jb["Dr_deg_per_g"] > j0["Dr_deg_per_g"] and jb["K_deg_per_g"] < j0["K_deg_per_g"])
check("sedan-measured --ax +-0.2: reconciled to rounding",
      ok and jp["reconciliation"]["residual"] < 1e-9 and jb["reconciliation"]["residual"] < 1e-9)
expect("sedan-measured --ax 0.6: beyond the property file's longitudinal peak, exit 3",
       ["budget", "designs/sedan-measured.yaml", "--ax", "0.6"], 3,
       "designs/sedan-measured.yaml: error: the front axle cannot transmit 9414 N of tractive "
       "force on 7888 N of load (longitudinal peak friction 1.15 of its property file) at "
       "ax = 0.600 g\n")

tap.emit()
