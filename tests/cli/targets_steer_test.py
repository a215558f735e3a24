#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# The remaining targetable metrics of issue 11, each against a value derived here by hand
# or by an independent method, never one kcsteer printed:
#  - swa_gradient_deg_per_g = N (L/U^2 + K), K = m (b Cr - a Cf)/(L Cf Cr) of a 2-DOF-only
#    design (the seed-style closed form; 1 rad/(m/s^2) = (180/pi) g deg/g);
#  - steering_wheel_torque_Nm of a manual rack: T = F_f ay (p_f + t_c) / N with
#    F_f = m (b + p_r)/(L + p_r - p_f) (docs/steering.md), and on the assisted sedan the
#    `steering` command's torque at the same ay;
#  - yaw_rate_phase_lag_deg / lateral_acceleration_phase_lag_deg at at_frequency: the 2-DOF
#    equations of motion solved at s = j w by Cramer's rule below (not kcsteer's transfer
#    function polynomials), 1 Hz written as Hz and as rad/s;
#  - limit_axle written as a word, shown as a word, JSON with both;
#  - `sensitivity` of a critical speed that does not exist.
# usage: targets_steer_test.py KCSTEER SOURCE_ROOT       (TAP output)
import cmath
import json
import math
import os
import sys
import tempfile

import tap
from tap import check
from fixtures import check_report_rows, write

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
G = 9.80665
DEG_PER_G = 180.0 / math.pi * G

# designs/arbitrary-understeer.yaml read by hand: m 1000 kg, Iz 1500 kg m^2, a 1.15 m,
# b 1.35 m, Cf = Cr = 53 kN/rad; here with a steering ratio N = 16 added.
M, IZ, A, B, CF, CR, N = 1000.0, 1500.0, 1.15, 1.35, 53000.0, 53000.0, 16.0
L = A + B
BASE = """name: arbitrary understeer with a ratio
vehicle:
  mass: 1 t
  yaw_inertia: 1.5 t*m^2
  cg_to_front_axle: 1.15 m
  cg_to_rear_axle: 1.35 m
front:
  axle_cornering_stiffness: 53 kN/rad
%s
rear:
  axle_cornering_stiffness: 53 kN/rad
steering:
  ratio: 16
%s
"""


def run(*args):
    return tap.run(KCS, *args, cwd=ROOT)


def spec_json(d, name, design, targets, free="vehicle.mass: {min: 900 kg, max: 1100 kg}"):
    """optimise --format json of a spec with one free parameter; the targets are read at
    the base design."""
    p = write(d, name, "design: %s\nfree:\n  %s\n"
              "targets:\n%s" % (design, free, "".join("  - %s\n" % t for t in targets)))
    rc, out, err = run("optimise", p, "--format", "json")
    try:
        return rc, json.loads(out), err
    except ValueError:
        return rc, {"targets": []}, err + out


def base_of(doc, metric, k=0):
    ts = [t for t in doc["targets"] if t["metric"] == metric]
    return ts[k].get("base") if len(ts) > k else None


def near(x, want, rel=1e-9):
    return x is not None and abs(x - want) <= rel * abs(want)


def response(u, f):
    return response_of(u, f, A, B)


def response_of(u, f, A, B):
    """r/delta and ay/delta of the 2-DOF model at s = j 2 pi f, from its equations of
    motion in lateral velocity v and yaw rate r:
      m (s v + U r) = Fyf + Fyr,  Iz s r = a Fyf - b Fyr,
      Fyf = Cf (delta - (v + a r)/U),  Fyr = -Cr (v - b r)/U."""
    s = 2j * math.pi * f
    a11, a12 = M * s + (CF + CR) / u, M * u + (A * CF - B * CR) / u
    a21, a22 = (A * CF - B * CR) / u, IZ * s + (A * A * CF + B * B * CR) / u
    b1, b2 = CF, A * CF
    det = a11 * a22 - a12 * a21
    v = (b1 * a22 - a12 * b2) / det
    r = (a11 * b2 - a21 * b1) / det
    return r, u * r + s * v


def lag_deg(h):
    return -math.degrees(cmath.phase(h))


def test_swa_gradient(d):
    design = write(d, "au.yaml", BASE % ("", ""))
    k = M * (B * CR - A * CF) / (L * CF * CR)  # rad/(m/s^2)
    rc, doc, err = spec_json(d, "swa.yaml", design, [
        "{metric: swa_gradient_deg_per_g, at_speed: 20 m/s, min: 1 deg/g}",
        "{metric: swa_gradient_deg_per_g, at_speed: 120 km/h, at_ay: 0.3 g, min: 1 deg/g}"])
    for i, u in enumerate((20.0, 120 / 3.6)):
        want = N * (L / u ** 2 + k) * DEG_PER_G
        got = base_of(doc, "swa_gradient_deg_per_g", i)
        check("swa gradient at %.4g m/s = N (L/U^2 + K) = %.6g deg/g" % (u, want),
              rc == 0 and near(got, want), (rc, err, got))


def test_torque(d):
    pf, tc, ay = 0.030, 0.020, 0.3 * G
    design = write(d, "man.yaml", BASE % ("  tyre:\n    pneumatic_trail: 30 mm",
                                          "  caster_trail: 20 mm"))
    ff = M * B / (L - pf)  # rear pneumatic trail 0
    want = ff * ay * (pf + tc) / N
    rc, doc, err = spec_json(d, "tq.yaml", design, [
        "{metric: steering_wheel_torque_Nm, at_ay: 0.3 g, max: 100 N*m}"])
    got = base_of(doc, "steering_wheel_torque_Nm")
    check("manual rack: torque at 0.3 g = F_f ay (p_f + t_c)/N = %.6g N*m" % want,
          rc == 0 and near(got, want), (rc, err, got))
    # The assisted sedan: the torque of `kcsteer steering` at 0.3 g (its default 0.05 g steps).
    sedan = os.path.join(ROOT, "designs", "sedan.yaml")
    rc, doc, err = spec_json(d, "tq2.yaml", sedan, [
        "{metric: steering_wheel_torque_Nm, at_ay: 0.3 g, max: 100 N*m}"],
        "front.roll_steer: {min: 0 %, max: 8 %}")
    got = base_of(doc, "steering_wheel_torque_Nm")
    rc2, out, _ = run("steering", sedan)
    row = next((l.split() for l in out.splitlines() if l.split()[:1] == ["0.300"]), [])
    # columns: ay Fyf Mkp Frack Ttb valve P Fassist Fman Tsw+ ...; friction 0: Tsw+ is T
    check("sedan: torque at 0.3 g is the steering command's (%s N*m)" % (row[9:10] or "?"),
          rc == 0 and rc2 == 0 and got is not None and len(row) > 9
          and abs(got - float(row[9])) <= 5e-4, (rc, err, got, row))
    rc, out, err = run("optimise", write(d, "tq3.yaml", "design: %s\nfree:\n"
                                         "  vehicle.mass: {min: 900 kg, max: 1100 kg}\n"
                                         "targets:\n  - {metric: steering_wheel_torque_Nm, "
                                         "max: 100 N*m}\n" % design))
    check("torque target without at_ay: refused, exit 1",
          rc == 1 and "tq3.yaml:5:5: error: targets[0] (steering_wheel_torque_Nm): give at_ay, "
          "the lateral acceleration of the torque (at 0 g it is 0 N*m)" in err, (rc, err))


def test_phase(d):
    design = write(d, "au.yaml", BASE % ("", ""))
    cases = [("1 Hz", 20.0, "at_speed: 20 m/s", 1.0),
             ("6.283185307179586 rad/s", 120 / 3.6, "at_speed: 120 km/h", 1.0),
             ("0.5 Hz", 27.0, "at_speed: 27 m/s", 0.5)]
    for text, u, at, f in cases:
        rc, doc, err = spec_json(d, "ph.yaml", design, [
            "{metric: yaw_rate_phase_lag_deg, %s, at_frequency: %s, max: 90 deg}" % (at, text),
            "{metric: lateral_acceleration_phase_lag_deg, %s, at_frequency: %s, max: 180 deg}"
            % (at, text)])
        r, ay = response(u, f)
        got_r = base_of(doc, "yaw_rate_phase_lag_deg")
        got_a = base_of(doc, "lateral_acceleration_phase_lag_deg")
        check("phase lag at %s, %.4g m/s: yaw rate %.6g deg, ay %.6g deg (2-DOF solved here)"
              % (text, u, lag_deg(r), lag_deg(ay)),
              rc == 0 and near(got_r, lag_deg(r), 1e-8) and near(got_a, lag_deg(ay), 1e-8),
              (rc, err, got_r, got_a))
        t = next((t for t in doc["targets"] if t["metric"] == "yaw_rate_phase_lag_deg"), {})
        check("the at column shows the frequency as written (%s)" % text,
              t.get("at") == "0 g, %s, %s" % (at.split(": ")[1], text), t.get("at"))
    # Default frequency 1 Hz; the text table shows it.
    p = write(d, "ph-text.yaml", "design: %s\nfree:\n  vehicle.mass: {min: 900 kg, max: 1100 kg}\n"
              "targets:\n  - {metric: yaw_rate_phase_lag_deg, at_speed: 20 m/s, max: 90 deg}\n"
              % design)
    rc, out, err = run("optimise", p)
    line = next((l for l in out.splitlines() if l.startswith("yaw_rate_phase_lag_deg")), "")
    check("text: the default frequency is shown: 0 g, 20 m/s, 1 Hz",
          rc == 0 and " 0 g, 20 m/s, 1 Hz " in line and "%.5g deg" % lag_deg(response(20.0, 1.0)[0])
          in line, (rc, err, line))
    # Above the critical speed there is no steady sinusoidal response: none, not a number
    # (optimise says so, as for the damping ratio there, and stops with exit 3).
    over = os.path.join(ROOT, "designs", "arbitrary-oversteer.yaml")
    rc, doc, err = spec_json(d, "ph-over.yaml", over, [
        "{metric: yaw_rate_phase_lag_deg, at_speed: 50 m/s, max: 90 deg}"])
    check("oversteer above Ucrit (40.7 m/s): the phase lag does not exist, exit 3",
          rc == 3 and "yaw_rate_phase_lag_deg does not exist at this design (not finite)" in err
          and "nan" not in err, (rc, err))
    rc, doc, err = spec_json(d, "ph-over2.yaml", over, [
        "{metric: yaw_rate_phase_lag_deg, at_speed: 30 m/s, max: 90 deg}"])
    r, _ = response_of(30.0, 1.0, 1.35, 1.15)
    check("oversteer below Ucrit (30 m/s): the lag exists, %.6g deg" % lag_deg(r),
          rc == 0 and near(base_of(doc, "yaw_rate_phase_lag_deg"), lag_deg(r), 1e-8), (rc, err))


def test_limit_axle_word(d):
    nonlin = os.path.join(ROOT, "designs", "sedan-nonlinear.yaml")
    for word, axle, met in (("front", 0, True), ("plough", 0, True), ("spin", 1, False)):
        p = write(d, "ax-%s.yaml" % word, "design: %s\nfree:\n  front.roll_steer: {min: 0 %%, "
                  "max: 8 %%}\ntargets:\n  - {metric: limit_axle, value: %s}\n" % (nonlin, word))
        rc, out, err = run("optimise", p, "--format", "json")
        t = json.loads(out)["targets"][0] if out.startswith("{") else {}
        # the sweep of this design ends with the front axle saturating (kcsteer sweep: plough)
        check("limit_axle: %s is %s, json keeps the number and the word" % (word, axle),
              t.get("min") == axle - 0.5 and t.get("max") == axle + 0.5 and t.get("base") == 0
              and t.get("base_word") == "front" and t.get("met") is met
              and t.get("wanted") == ("front (plough)" if axle == 0 else "rear (spin)"),
              (rc, err, t))
    rc, out, err = run("optimise", os.path.join(d, "ax-front.yaml"))
    line = next((l for l in out.splitlines() if l.startswith("limit_axle")), "")
    check("limit_axle text: wanted and values as words",
          rc == 0 and "front (plough)" in line and line.split()[-4:-2] == ["front", "front"],
          (rc, err, line))


def test_report_words(d):
    nonlin = os.path.join(ROOT, "designs", "sedan-nonlinear.yaml")
    check_report_rows("report: limit_axle as words, the phase lag's frequency in the at column",
                      run, d, nonlin, "front.roll_steer: {min: 0 %, max: 8 %}", {
        "{metric: limit_axle, value: plough}":
            "| `limit_axle` | 100 km/h | front (plough) | front | front | 0.5 | pass |",
        "{metric: yaw_rate_phase_lag_deg, at_frequency: 1 Hz, max: 60 deg}":
            "| `yaw_rate_phase_lag_deg` | 0 g, 100 km/h, 1 Hz | <= 60 deg |"})


def test_sensitivity_none(d):
    sedan = os.path.join(ROOT, "designs", "sedan.yaml")
    rc, out, err = run("sensitivity", sedan)
    check("sensitivity text: critical speed of the understeering sedan is none: understeer",
          rc == 0 and "\ncritical_speed_mps = none: understeer: " in out and "nan" not in out,
          (rc, err, [l for l in out.splitlines() if l.startswith("critical")]))
    rc, out, err = run("sensitivity", sedan, "--format", "json")
    m = next((m for m in json.loads(out)["metrics"] if m["name"] == "critical_speed_mps"), {}) \
        if rc == 0 else {}
    check("sensitivity json: base null with the reason",
          "base" in m and m["base"] is None and m.get("base_reason") == "none: understeer",
          (rc, err, {k: v for k, v in m.items() if k != "tornado"}))
    # Where the speed exists its derivative is the chain rule through q = K/L: Ucrit =
    # (-q)^(-1/2), so dUcrit/dp = (1/2) (-q)^(-3/2) dq/dp = (1/2) (-q)^(-3/2) (dK/dp)/L.
    over = os.path.join(ROOT, "designs", "arbitrary-oversteer.yaml")
    rc, out, err = run("sensitivity", over, "--format", "json")
    doc = json.loads(out) if rc == 0 else {"metrics": []}
    mk = next((m for m in doc["metrics"] if m["name"] == "K_deg_per_g"), None)
    mu = next((m for m in doc["metrics"] if m["name"] == "critical_speed_mps"), None)
    ok = mk is not None and mu is not None
    if ok:
        q = mk["base"] / DEG_PER_G / 2.5
        for ek in mk["tornado"]:
            eu = next(e for e in mu["tornado"] if e["parameter"] == ek["parameter"])
            if ek["parameter"].startswith("vehicle.cg_to_"):
                continue  # a and b change L too
            # both are central differences: O(h^2) apart
            want = 0.5 * (-q) ** -1.5 * ek["derivative_si"] / DEG_PER_G / 2.5
            ok = ok and eu["derivative_si"] is not None and abs(eu["derivative_si"] - want) <= \
                1e-3 * abs(want)
    check("sensitivity of Ucrit where it exists = (1/2)(-q)^(-3/2) dK/dp / L", ok,
          (rc, err, mu and mu["tornado"][:3]))


def main():
    with tempfile.TemporaryDirectory() as d:
        test_swa_gradient(d)
        test_torque(d)
        test_phase(d)
        test_limit_axle_word(d)
        test_report_words(d)
        test_sensitivity_none(d)
    tap.emit(max_lines=1000)
    return 0


if __name__ == "__main__":
    sys.exit(main())
