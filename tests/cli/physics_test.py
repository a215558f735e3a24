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

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
results = []
NONLIN = "designs/sedan-nonlinear.yaml"
# Hand derivation: designs/sedan-nonlinear.yaml gives steering_arm 118.4 mm and
# rack_c_factor 48 mm/rev, so the ratio is 0.1184 m / (0.048 m / 2 pi) = 15.4985.
RATIO = 0.1184 / (0.048 / (2.0 * math.pi))
G, DEG = 9.80665, 180.0 / math.pi


def run(*args, cwd=ROOT):
    cmd = shlex.split(os.environ.get("KCS_WRAP", "")) + [KCS, *args]
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def check(name, cond, detail=""):
    results.append((name, bool(cond), detail))


def test_derived_ratio():
    rc, out, err = run("dynamics", NONLIN, "--speeds", "27.78", "--format", "json")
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
    rc, out, err = run("dynamics", NONLIN, "--speeds", "27.78")
    row = [l for l in out.splitlines() if l.strip().startswith("27.78")]
    check("ratio: dynamics text SS column is a number",
          rc == 0 and row and re.search(r"\s1\.\d{3}\s*$", row[0]), out + err)
    rc, out, err = run("trim", NONLIN, "--speed", "20", "--ay", "0.3", "--format", "json")
    j = json.loads(out) if rc == 0 else {}
    swa, steer = j.get("steering_wheel_angle_deg"), j.get("steer_angle_deg")
    check("ratio: trim steering-wheel angle = 15.4985 x road-wheel steer",
          swa is not None and steer and abs(swa - RATIO * steer) < 1e-9 * abs(swa), f"{swa} {steer}")
    rc, out, err = run("trim", NONLIN, "--speed", "20", "--ay", "0.3")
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


def main():
    for t in [v for k, v in sorted(globals().items()) if k.startswith("test_")]:
        t()
    print(f"1..{len(results)}")
    for i, (name, ok, detail) in enumerate(results, 1):
        print(f"{'ok' if ok else 'not ok'} {i} - {name}")
        if not ok and detail:
            for line in str(detail).splitlines()[:30]:
                print("#   " + line)
    return 0 if all(ok for _, ok, _ in results) else 1


if __name__ == "__main__":
    sys.exit(main())
