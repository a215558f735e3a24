#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# The physics tells the truth: the derived steering ratio is used by every command, a value
# that does not exist is printed as such with its reason (never nan or inf), and inputs
# outside the model's range are refused with that range.
# usage: physics_test.py KCSTEER SOURCE_ROOT       (TAP output)
import json
import math
import os
import re
import shlex
import subprocess
import sys
import tempfile
import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
NONLIN = "designs/sedan-nonlinear.yaml"
# Hand derivation: designs/sedan-nonlinear.yaml gives steering_arm 118.4 mm and
# rack_c_factor 48 mm/rev, so the ratio is 0.1184 m / (0.048 m / 2 pi) = 15.4985.
RATIO = 0.1184 / (0.048 / (2.0 * math.pi))
G, DEG = 9.80665, 180.0 / math.pi


def run(*args, cwd=ROOT):
    cmd = shlex.split(os.environ.get("KCS_WRAP", "")) + [KCS, *args]
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def test_derived_ratio():
    rc, out, err = run("dynamics", NONLIN, "--speeds", "27.78m/s", "--format", "json")
    check("ratio: dynamics json exits 0", rc == 0, err)
    s = json.loads(out)["speeds"][0] if rc == 0 else {}
    ay = s.get("lateral_acceleration_gain_mps2_per_rad")
    ss = s.get("steering_sensitivity_g_per_100deg_swa")
    want = 100.0 * ay / (G * RATIO * DEG) if ay else None
    check("ratio: dynamics SS from the derived ratio 15.4985",
          ss is not None and want and abs(ss - want) < 1e-9 * want, f"{ss} vs {want}")
    r = s.get("yaw_rate_gain_deg_per_s_per_deg_swa")
    check("ratio: dynamics yaw gain per SWA from the derived ratio",
          r is not None and abs(r - s["yaw_rate_gain_per_s"] / RATIO) < 1e-12, f"{r}")
    rc, out, err = run("dynamics", NONLIN, "--speeds", "27.78m/s")
    row = [l for l in out.splitlines() if l.strip().startswith("27.78")]
    check("ratio: dynamics text SS column is a number",
          rc == 0 and row and re.search(r"\s1\.\d{3}\s*$", row[0]), out + err)
    rc, out, err = run("trim", NONLIN, "--speed", "20m/s", "--ay", "0.3", "--format", "json")
    j = json.loads(out) if rc == 0 else {}
    swa, steer = j.get("steering_wheel_angle_deg"), j.get("steer_angle_deg")
    check("ratio: trim steering-wheel angle = 15.4985 x road-wheel steer",
          swa is not None and steer and abs(swa - RATIO * steer) < 1e-9 * abs(swa), f"{swa} {steer}")
    rc, out, err = run("trim", NONLIN, "--speed", "20m/s", "--ay", "0.3")
    check("ratio: trim text shows the steering-wheel angle", "steering-wheel angle" in out, out + err)
    rc, out, err = run("compare", "designs/sedan.yaml", NONLIN, "--format", "json")
    check("ratio: compare json exits 0", rc == 0, err)
    txt = out
    rc, out, err = run("compare", "designs/sedan.yaml", NONLIN)
    rows = [l for l in out.splitlines() if "_swa" in l]
    check("ratio: compare gives every _swa metric for the derived ratio",
          rows and all("n/a" not in l for l in rows), "\n".join(rows))
    rc, out, err = run("sensitivity", NONLIN, "--metric", "steering_sensitivity_g_per_100deg_swa",
                       "--format", "json")
    check("ratio: sensitivity of a _swa metric on the derived ratio exits 0", rc == 0, err)


# Hand derivation, designs/arbitrary-oversteer.yaml: m 1000 kg, a 1.35 m, b 1.15 m,
# Cf = Cr = 53 kN/rad, L 2.5 m: K1 = m (b Cr - a Cf)/(L Cf Cr) = -200/132500 rad/(m/s^2), so
# Ucrit = sqrt(L/-K1) = sqrt(1656.25) = 40.6970... m/s.
OVER = "designs/arbitrary-oversteer.yaml"
UCRIT = math.sqrt(2.5 / (200.0 / 132500.0))
BADNUM = re.compile(r"(?<![A-Za-z_])(-?nan|-?inf(inity)?)(?![A-Za-z_])", re.I)


def test_dynamics_at_critical_speed():
    u = "%.12gm/s" % UCRIT
    rc, out, err = run("dynamics", OVER, "--speeds", u)
    row = [l for l in out.splitlines() if l.strip().startswith("40.70")]
    check("crit: dynamics exits 0", rc == 0, err)
    check("crit: the gains and zeta are printed as infinite",
          row and re.search(r"0\.000\s+0\.000\s+\u221e\s+\u221e\s+\u221e\s+n/a\s*$", row[0]), out)
    check("crit: the reason is printed", "\u221e: at the critical speed 40.70 m/s\n" in out, out)
    check("crit: no ratio is printed as n/a with its reason",
          "n/a: no steering ratio (give steering.ratio, or steering_arm with rack_c_factor)\n" in out,
          out)
    rc, out, err = run("dynamics", OVER, "--speeds", u, "--format", "json")
    s = json.loads(out)["speeds"][0]
    check("crit: JSON gains null with a reason",
          s["yaw_rate_gain_per_s"] is None and
          s["yaw_rate_gain_per_s_reason"] == "at the critical speed 40.70 m/s" and
          s["damping_ratio"] is None and
          s["damping_ratio_reason"] == "at the critical speed 40.70 m/s (a zero eigenvalue)", s)
    check("crit: JSON natural frequency 0 Hz", s["natural_frequency_hz"] == 0, s)
    rc, out, err = run("dynamics", OVER, "--speeds", u, "--format", "csv")
    line = out.splitlines()[1].split(",")
    check("crit: CSV gains empty", line[7:] == ["", "", "", "", "", ""], out)
    rc, out, err = run("dynamics", OVER, "--speeds", "50m/s")
    check("above crit: no natural frequency or damping, with the reason",
          re.search(r"\snone\s+none\s", out) and
          "none: unstable above the critical speed 40.70 m/s (no natural frequency or damping)"
          in out, out)


def usage(cmd, msg):
    return "kcsteer %s: %s\nTry 'kcsteer %s --help'.\n" % (cmd, msg, cmd)


SPEED_WHY = ("(the vehicle models' range: tyres need a rolling speed, and 100 m/s is 360 "
             "km/h)")


def test_option_ranges():
    for v, shown in (("1e300m/s", "1e300m/s"), ("1e-300m/s", "1e-300m/s")):
        rc, out, err = run("trim", "designs/buick-1949.yaml", "--speed", v, "--ay", "0.3")
        check("range: trim --speed %s refused with the range" % v,
              rc == 2 and out == "" and err == usage(
                  "trim", "--speed %s: must be between 1 and 100 m/s %s" % (shown, SPEED_WHY)),
              err)
    rc, out, err = run("response", "designs/buick-1949.yaml", "--speed", "30m/s", "--frequencies",
                       "1e300")
    check("range: response --frequencies 1e300 refused with the range",
          rc == 2 and out == "" and err == usage(
              "response", "--frequencies 1e+300: must be between 0.001 and 100 Hz (the 2-DOF "
              "model's modes are near 1 Hz)"), err)
    # Buick: a 1.488 m + b 1.712 m = 3.2 m wheelbase, so twice it is 6.4 m.
    for opt, v, msg in (
            ("--ay", "1e300", "--ay 1e+300 g: must be at most 2 g in size (the linear tyre has no "
             "limit, road tyres give no more than about 1.5 g)"),
            ("--radius", "1e-300", "--radius 1e-300 m: must be at least 6.4 m in size, twice the "
             "wheelbase (the 2-DOF model's steer angles are small)"),
            ("--steer", "1e300", "--steer 1e+300 deg: must be at most 30 deg in size (the 2-DOF "
             "model's steer angles are small)")):
        rc, out, err = run("trim", "designs/buick-1949.yaml", "--speed", "20m/s", opt, v)
        check("range: trim %s %s refused with the range" % (opt, v),
              rc == 2 and out == "" and err == usage("trim", msg), err)
    rc, out, err = run("trim", OVER, "--speed", "%.12gm/s" % UCRIT, "--steer", "1")
    check("range: trim --steer at the critical speed refused",
          rc == 2 and err == usage("trim", "--speed 40.6971 m/s: no steady turn holds a steer "
                                   "angle at the critical speed 40.70 m/s of this design; give "
                                   "--ay or --radius, or another speed"), err)
    rc, out, err = run("trim", OVER, "--speed", "%.12gm/s" % UCRIT, "--ay", "0.3", "--format", "json")
    j = json.loads(out) if rc == 0 else {}
    # At Ucrit, L + K1 U^2 = 0: delta = (L + K1 U^2) r / U = 0 for any ay.
    check("range: trim --ay at the critical speed needs no steer",
          rc == 0 and abs(j.get("steer_angle_deg", 1)) < 1e-9, out + err)


def oversteer_with_ratio(d):
    path = os.path.join(d, "oversteer-steered.yaml")
    with open(os.path.join(ROOT, OVER)) as f, open(path, "w") as g:
        g.write(f.read() + "steering:\n  ratio: 16\n")
    return path


def test_oncentre_near_critical():
    with tempfile.TemporaryDirectory() as d:
        path = oversteer_with_ratio(d)
        rc, out, err = run("oncentre", path, "--speed", "40.69m/s")
        # The last of 3 cycles at 0.2 Hz starts at 10 s: the slowest mode must decay to 1 % by
        # then, a time constant of at most 10 / ln(100) = 2.17 s.
        check("oncentre just below Ucrit: refused, the weave cannot settle",
              rc == 2 and out == "" and re.fullmatch(
                  r"kcsteer oncentre: --speed 40\.69 m/s: the weave cannot settle: the slowest mode "
                  r"of the 2-DOF model decays with a time constant of [0-9.e+]+ s, and the last of "
                  r"3 cycles at 0\.2 Hz starts at 10 s \(needs at most 2\.17 s; lower the speed, "
                  r"or raise --cycles\)\nTry 'kcsteer oncentre --help'\.\n", err), err)
        rc, out, err = run("oncentre", path, "--speed", "41m/s")
        check("oncentre above Ucrit: refused with the critical speed",
              rc == 2 and err == usage("oncentre", "--speed 41 m/s: must be below the critical "
                                       "speed 40.70 m/s of this design (the 2-DOF model is "
                                       "unstable at and above it)"), err)
        rc, out, err = run("oncentre", path, "--speed", "30m/s")
        check("oncentre well below Ucrit: runs, no nan", rc == 0 and not BADNUM.search(out),
              out + err)


def test_steering_lock():
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "lock4.yaml")
        text = open(os.path.join(ROOT, NONLIN)).read().replace("lock: 38 deg", "lock: 4 deg")
        open(path, "w").write(text)
        why = "the lock, 4.0 deg, is short of the 6 deg where the plateau starts"
        rc, out, err = run("steering", path)
        check("lock 4 deg: the plateau is none, with the reason",
              rc == 0 and ("plateau none (%s)" % why) in out and not BADNUM.search(out), out + err)
        rc, out, err = run("steering", path, "--format", "json")
        p = json.loads(out)["parking"] if rc == 0 else {}
        check("lock 4 deg: JSON plateau null with a reason",
              p.get("plateau_steering_wheel_torque_Nm", 0) is None and
              p.get("plateau_steering_wheel_torque_Nm_reason") == why, p)
        path = os.path.join(d, "lock-tiny.yaml")
        open(path, "w").write(text.replace("lock: 4 deg", "lock: 1e-300 deg"))
        rc, out, err = run("steering", path)
        check("lock 1e-300 deg: refused at the key with the range",
              rc == 1 and err == "%s:71:9: error: steering.lock: 1e-300 deg is outside the sizes "
              "the model computes with (1e-12 to 1e+12 rad, or 0)\n" % path, err)


def test_sweep_rack_c_factor():
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "rcf.yaml")
        text = open(os.path.join(ROOT, NONLIN)).read()
        open(path, "w").write(text.replace("rack_c_factor: 48 mm/rev", "rack_c_factor: 1e300"))
        rc, out, err = run("sweep", path)
        check("rack_c_factor 1e300: sweep refuses it at the key",
              rc == 1 and out == "" and err.startswith(
                  "%s:60:18: error: steering.rack_c_factor: 1e300 is outside the sizes the model "
                  "computes with (1e-12 to 1e+12 m/rad, or 0)\n" % path), err)
        # 1e9 mm/rev is a valid size, but steering_arm / (c / 2 pi) = 0.1184 * 2 pi / 1e6 is a
        # ratio of 7.44e-07: outside 1 to 100.
        open(path, "w").write(text.replace("rack_c_factor: 48 mm/rev", "rack_c_factor: 1e9 mm/rev"))
        rc, out, err = run("sweep", path)
        check("rack_c_factor 1e9 mm/rev: the derived ratio is refused with its range",
              rc == 1 and out == "" and err == "%s:60:18: error: steering.steering_arm / "
              "rack_c_factor gives a steering ratio of 7.439e-07; the ratio must be 1 to 100 "
              "(steering-wheel angle per road-wheel angle)\n" % path, err)


def test_budget_speed_reasons():
    rc, out, err = run("budget", OVER, "--format", "json")
    j = json.loads(out)
    check("budget: no characteristic speed for an oversteering car, with the reason",
          j["characteristic_speed_mps"] is None and
          j["characteristic_speed_mps_reason"] == "oversteer (K < 0)" and
          "critical_speed_mps_reason" not in j and abs(j["critical_speed_mps"] - UCRIT) < 1e-9, j)
    rc, out, err = run("budget", "designs/buick-1949.yaml", "--format", "json")
    j = json.loads(out)
    check("budget: no critical speed for an understeering car, with the reason",
          j["critical_speed_mps"] is None and
          j["critical_speed_mps_reason"] == "understeer (K > 0)", j)


def test_light_car_reconciles():
    """A 2 kg Buick (cornering stiffness 40 000 times its weight): the numerical solve that
    checks the budget converges; K = m (b Cr - a Cf)/(L Cf Cr) by hand."""
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "light.yaml")
        text = open(os.path.join(ROOT, "designs/buick-1949.yaml")).read()
        open(path, "w").write(text.replace("mass: 2.045 t", "mass: 2.045 kg"))
        check("light car: the Buick gives its mass as 2.045 t", "mass: 2.045 t" in text)
        rc, out, err = run("budget", path, "--format", "json")
        j = json.loads(out) if rc == 0 else {}
        m, a, b, cf, cr = 2.045, 1.488, 1.712, 77850.0, 76510.0
        k = m * (b * cr - a * cf) / ((a + b) * cf * cr) * (180.0 / math.pi) * G
        check("light car: budget exits 0 with K by hand and a small residual",
              rc == 0 and abs(j["K_deg_per_g"] - k) < 1e-9 * abs(k) + 1e-12 and
              j["reconciliation"]["residual"] < 1e-6, out + err)


def test_no_nan_anywhere():
    """Every command's text, JSON and CSV on the cases above and the bundled designs."""
    cases = []
    for design in sorted(os.listdir(os.path.join(ROOT, "designs"))):
        p = "designs/" + design
        cases += [["budget", p], ["trim", p, "--speed", "20m/s", "--ay", "0.3"],
                  ["dynamics", p, "--speeds", "20,40.6970514902,50m/s"], ["roll", p],
                  ["response", p, "--speed", "20m/s"], ["sweep", p, "--step", "0.25"],
                  ["steering", p], ["oncentre", p], ["sensitivity", p]]
    cases += [["dynamics", OVER, "--speeds", "%.12gm/s" % UCRIT],
              ["trim", OVER, "--speed", "%.12gm/s" % UCRIT, "--ay", "0.3"],
              ["compare", "designs/sedan.yaml", OVER, "designs/buick-1949.yaml"]]
    found = []
    n = 0
    for c in cases:
        for fmt in ("text", "json", "csv"):
            rc, out, err = run(*c, "--format", fmt)
            n += 1
            if rc not in (0, 1, 2):  # 1: no ratio for steering/oncentre; 2: above Ucrit
                found.append("%s --format %s: exit %d %s" % (" ".join(c), fmt, rc, err[:200]))
            for stream, text in (("stdout", out), ("stderr", err)):
                m = BADNUM.search(text)
                if m:
                    i = m.start()
                    found.append("%s --format %s: %s has %r in ...%s..." % (
                        " ".join(c), fmt, stream, m.group(0), text[max(0, i - 60):i + 20]))
    check("no nan/inf in %d outputs of every command" % n, not found, "\n".join(found))


def main():
    for t in [v for k, v in sorted(globals().items()) if k.startswith("test_")]:
        t()
    return 1 if tap.emit(max_lines=30) else 0


if __name__ == "__main__":
    sys.exit(main())
