#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# kcsteer optimise on specs that used to break its scaling or its messages: a weighted
# spec whose best point sits where a metric stops existing, an equality target
# (min = max), targets with a limit of 0, a target of 1e-7 +- 1e-9 deg/g, free bounds far wider than the parameter
# (1e15 N/rad, 1e-300..1e300), and JSON output without repeated keys. The expected optima are derived by hand below
# from the 2-DOF bicycle model of designs/arbitrary-oversteer.yaml (m 1 t, Cf = Cr =
# 53 kN/rad, a 1.35 m, b 1.15 m), never from kcsteer itself.
# usage: optimise_scaling.py KCSTEER SOURCE_ROOT       (TAP output)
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
DESIGN = os.path.join(ROOT, "designs", "arbitrary-oversteer.yaml")
G = 9.80665                      # the project's g
M, C, A, B = 1000.0, 53000.0, 1.35, 1.15


def run(*args, cwd=None):
    cmd = shlex.split(os.environ.get("KCS_WRAP", "")) + [KCS, *args]
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr


def no_duplicates(pairs):
    keys = [k for k, _ in pairs]
    dup = sorted({k for k in keys if keys.count(k) > 1})
    if dup:
        raise ValueError("repeated key(s) " + ", ".join(dup))
    return dict(pairs)


def load_json(text):
    """The document, or (None, why) when it is not JSON or repeats a key."""
    try:
        return json.loads(text, object_pairs_hook=no_duplicates), ""
    except ValueError as e:
        return None, str(e)


def spec(d, name, body):
    path = os.path.join(d, name)
    with open(path, "w") as f:
        f.write(f"design: {DESIGN}\n{body}")
    return path


def entry(j, key, name):
    return next((x for x in j[key] if x.get("path", x.get("metric")) == name), None)


def test_weighted_boundary(d):
    # Critical speed 30-35 m/s and yaw damping >= 0.7 at 35 m/s, a free. With b fixed,
    # L = a + b and Cf = Cr = C: Ucrit^2 = L^2 C / (m (a - b)). Ucrit = U = 35 m/s is
    #   C a^2 + (2 b C - m U^2) a + (b^2 C + m U^2 b) = 0,
    # whose root in [0.5, 2] m is the boundary. Below it Ucrit > 35 (first target
    # violated); at and above it the car is not stable at 35 m/s, so the damping ratio
    # does not exist. The weighted optimum is that boundary, approached from below
    # (the damping ratio of the overdamped mode grows without bound there), and both
    # targets are met to the optimiser's tolerance (1e-6 of the target's scale).
    U = 35.0
    qa, qb, qc = C, 2 * B * C - M * U * U, B * B * C + M * U * U * B
    roots = [(-qb + s * math.sqrt(qb * qb - 4 * qa * qc)) / (2 * qa) for s in (1, -1)]
    a_star = [r for r in roots if 0.5 <= r <= 2.0][0]
    path = spec(d, "weighted.yaml", """objective: weighted_errors
free:
  vehicle.cg_to_front_axle: {min: 0.5 m, max: 2 m}
targets:
  - {metric: critical_speed_mps, min: 30 m/s, max: 35 m/s}
  - {metric: yaw_damping_ratio, at_speed: 35 m/s, min: 0.7}
""")
    rc, out, err = run("optimise", path)
    check("weighted: no blank error line",
          all(line.split("optimise:", 1)[1].strip() for line in err.splitlines() if "optimise:" in line),
          err)
    check("weighted: a result, exit 0", rc == 0 and "result: every target met\n" in out, f"{rc} {err}")
    rc, out, err = run("optimise", path, "--format", "json")
    j, why = load_json(out)
    check("weighted json: valid, no repeated key", j is not None, why)
    if j:
        a = entry(j, "free", "vehicle.cg_to_front_axle")
        u = entry(j, "targets", "critical_speed_mps")
        check("weighted: a at the hand-derived boundary", abs(a["optimum"] - a_star) < 1e-5,
              f"{a['optimum']} vs {a_star}")
        check("weighted: critical speed 35 m/s", abs(u["achieved"] - U) < 1e-5, u["achieved"])
        check("weighted: message says what happened", j["message"] == "every target met", j["message"])
    rc, out, err = run("report", path, "-o", os.path.join(d, "report-weighted"))
    check("report on the weighted spec: exit 0, no blank error line",
          rc == 0 and all(line.split("report:", 1)[1].strip() for line in err.splitlines() if "report:" in line),
          f"{rc} {err}")


def k_equal_spec(d):
    return spec(d, "k-equal.yaml", """free:
  vehicle.cg_to_front_axle: {min: 0.5 m, max: 2 m}
targets:
  - {metric: K_deg_per_g, min: 1, max: 1}
""")


def test_equality(d):
    # K = (180/pi) m g (b - a) / (L C) with L = a + b (b fixed): K = 1 deg/g at
    # (b - a)/(a + b) = r, r = (pi/180) C / (m g), so a = b (1 - r)/(1 + r); the least
    # change from a = 1.35 m is that single point.
    r = math.radians(1.0) * C / (M * G)
    a_star = B * (1 - r) / (1 + r)
    path = k_equal_spec(d)
    for starts in ("1", "8"):
        rc, out, err = run("optimise", path, "--starts", starts, "--format", "json")
        j, why = load_json(out)
        check(f"equality target, --starts {starts}: exit 0", rc == 0 and j is not None, err + why)
        if j:
            a = entry(j, "free", "vehicle.cg_to_front_axle")
            k = entry(j, "targets", "K_deg_per_g")
            check(f"equality target, --starts {starts}: met at the hand-derived a",
                  j["status"] == "met" and k["met"] and abs(a["optimum"] - a_star) < 1e-6,
                  f"{a['optimum']} vs {a_star}, {j['message']}")
            check(f"equality target, --starts {starts}: K = 1 deg/g", abs(k["achieved"] - 1.0) < 1e-6,
                  k["achieved"])
    rc, out, err = run("optimise", path)
    check("equality target: no non-finite start value", "non-finite" not in err and "nan" not in out, err)
    rc, out, err = run("report", path, "-o", os.path.join(d, "report-k-equal"))
    check("report on the equality target: exit 0, not 70", rc == 0, f"{rc} {err}")


def test_small_target(d):
    # K = 1e-7 +- 1e-9 deg/g: a = b (1 - r)/(1 + r), r = (pi/180) 1e-7 C / (m g), as in
    # test_equality. Ipopt relaxes a bound by 1e-8 of its magnitude; unscaled, that is
    # ten times this target's tolerance, and the feasible spec was reported infeasible.
    # The multiplier is df/dK = (df/da)/(dK/da) (Ipopt's sign: minus that), with
    # f = ((a - 1.35)/1.5)^2 and dK/da = -(180/pi) (m g / C) 2 b / (a + b)^2.
    r = math.radians(1e-7) * C / (M * G)
    a_star = B * (1 - r) / (1 + r)
    dk_da = -math.degrees(1.0) * (M * G / C) * 2 * B / (a_star + B) ** 2
    lam = -(2 * (a_star - A) / 1.5 ** 2) / dk_da
    path = spec(d, "k-small.yaml", """free:
  vehicle.cg_to_front_axle: {min: 0.5 m, max: 2 m}
targets:
  - {metric: K_deg_per_g, value: 1e-7, tolerance: 1e-9}
""")
    rc, out, err = run("optimise", path, "--format", "json")
    j, why = load_json(out)
    check("target 1e-7 +- 1e-9 deg/g: exit 0", rc == 0 and j is not None, f"{rc} {err} {why}")
    if j:
        k = entry(j, "targets", "K_deg_per_g")
        a = entry(j, "free", "vehicle.cg_to_front_axle")
        check("target 1e-7 +- 1e-9 deg/g: met", j["status"] == "met" and k["met"]
              and abs(k["achieved"] - 1e-7) <= 1e-9, f"{j['message']} {k['achieved']}")
        check("target 1e-7 +- 1e-9 deg/g: a at the hand-derived point", abs(a["optimum"] - a_star) < 1e-6,
              f"{a['optimum']} vs {a_star}")
        check("target 1e-7 +- 1e-9 deg/g: multiplier per deg/g", abs(k["multiplier"] - lam) < 1e-3 * abs(lam),
              f"{k['multiplier']} vs {lam}")


def test_zero_limits(d):
    # K >= 0 and K <= 0 together: neutral steer, K = 0 at a = b (Cf = Cr) = 1.15 m. A
    # limit of 0 used to give the target a scale of 1e-6 deg/g, and the feasible pair
    # was reported as conflicting.
    path = spec(d, "k-zero.yaml", """free:
  vehicle.cg_to_front_axle: {min: 0.5 m, max: 2 m}
targets:
  - {metric: K_deg_per_g, min: 0}
  - {metric: K_deg_per_g, max: 0}
""")
    rc, out, err = run("optimise", path, "--format", "json")
    j, why = load_json(out)
    check("K >= 0 and K <= 0: exit 0, met", rc == 0 and j is not None and j["status"] == "met",
          f"{rc} {err} {why}")
    if j:
        a = entry(j, "free", "vehicle.cg_to_front_axle")
        check("K >= 0 and K <= 0: a = b", abs(a["optimum"] - B) < 1e-6, a["optimum"])
        check("K >= 0 and K <= 0: K = 0", all(abs(t["achieved"]) < 1e-6 for t in j["targets"]),
              [t["achieved"] for t in j["targets"]])


def test_wide_bounds(d):
    # K = (180/pi)(Wf/Cf - Wr/Cr), Wf = m g b/L, Wr = m g a/L. The base K is -0.85
    # deg/g, below 1..2; raising K means lowering Cf, and the least change stops at
    # K = 1: Cf = Wf / (Wr/Cr + pi/180), about 38.4 kN/rad, inside every box below.
    L = A + B
    wf, wr = M * G * B / L, M * G * A / L
    cf_star = wf / (wr / C + math.radians(1.0))
    for name, lo, hi in (("1e15", "10 kN/rad", "1e15 N/rad"), ("1e300", "1e-300 N/rad", "1e300 N/rad")):
        path = spec(d, f"wide-{name}.yaml", f"""free:
  front.axle_cornering_stiffness: {{min: {lo}, max: {hi}}}
targets:
  - {{metric: K_deg_per_g, min: 1, max: 2}}
""")
        rc, out, err = run("optimise", path, "--format", "json")
        j, why = load_json(out)
        check(f"bounds {lo} .. {hi}: exit 0", rc == 0 and j is not None, f"{rc} {err} {why}")
        if j:
            cf = entry(j, "free", "front.axle_cornering_stiffness")
            check(f"bounds {lo} .. {hi}: met", j["status"] == "met", j["message"])
            check(f"bounds {lo} .. {hi}: Cf at the hand-derived optimum",
                  abs(cf["optimum"] - cf_star) < 1e-5 * cf_star, f"{cf['optimum']} vs {cf_star}")
            check(f"bounds {lo} .. {hi}: no bound reported active", cf["active_bound"] == "",
                  cf["active_bound"])
        rc, out, err = run("optimise", path)
        check(f"bounds {lo} .. {hi}: text shows no active bound",
              rc == 0 and "at lower" not in out and "at upper" not in out, out)


def test_json_keys(d):
    # Every optimise JSON document, including multi-start and infeasible ones.
    for args in (("specs/sedan-targets.yaml", "--starts", "3"), ("specs/sedan-infeasible.yaml",),
                 (k_equal_spec(d),)):
        rc, out, err = run("optimise", *args, "--format", "json", cwd=ROOT)
        j, why = load_json(out)
        name = os.path.basename(args[0])
        check(f"optimise {name} --format json: no repeated key", j is not None, why or err)
        if j:
            check(f"optimise {name}: objective names the objective, objective_value is a number",
                  j["objective"] in ("least_change", "weighted_errors")
                  and isinstance(j["objective_value"], float), j.get("objective"))


with tempfile.TemporaryDirectory() as tmp:
    for t in (test_weighted_boundary, test_equality, test_small_target, test_zero_limits, test_wide_bounds,
              test_json_keys):
        try:
            t(tmp)
        except Exception as e:  # a crash of the test is a failure, not a pass
            check(f"{t.__name__} ran", False, repr(e))

tap.emit()
sys.exit(0)
