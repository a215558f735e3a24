#!/usr/bin/env python3
"""kcsteer sweep with Magic Formula property files: the aligning moment and the
steering-wheel torque from the file's Mz at each wheel's slip and load (TAP).

usage: trail_test.py KCSTEER SOURCE_ROOT

On tests/data/tyre/sedan-mf.yaml (manual steering, no assist) at every sweep point:
  - each wheel's aligning moment is the odd part of the file's Mz at the wheel's load and
    the axle's slip, zero inclination: mz = -sgn(dFy/dalpha) (Mz(a) - Mz(-a)) / 2, with
    Mz from the independent MF 5.2 / 6.1 implementation in tyre_test.py;
  - the rack-force chain of docs/steering.md: kingpin moment M = Mz_fo + Mz_fi + Fyf t_c,
    Fyf = m (b + p_r) / (L + p_r - p_f) ay (the zero-slip trails p = -dMz/dFy at the
    static load fix the axle forces), manual steering T = M / N;
  - the front K&C steer: roll steer + lateral-force steer at Fyf/2 + aligning-torque steer
    at the wheels' mean mz + the torsion-bar compliance T / (K_tb N);
  - the torque gradient falls with ay and the peak torque comes before the limit ay;
  - `kcsteer steering` at 100 km/h: its torque at each ay is the constant-speed sweep's at
    100 km/h (checked above against the independent chain), its ay list ends before that
    sweep's limit, and its torque peaks before its last point.
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tap  # noqa: E402
import tyre_test as mfpy  # noqa: E402  the independent MF equations

G = 9.80665


def ok(cond, name, diag=""):
    tap.check(name, cond, diag)


def close(got, want, rel, floor):
    return abs(got - want) <= rel * abs(want) + floor


def odd_mz(t, fz, slip):
    sk = 1.0 if mfpy.lat(t, fz, 1e-6, 0.0)["Fy"] - mfpy.lat(t, fz, -1e-6, 0.0)["Fy"] < 0 else -1.0
    return sk * 0.5 * (mfpy.mz(t, fz, slip, 0.0)["Mz"] - mfpy.mz(t, fz, -slip, 0.0)["Mz"])


def zero_trail(t, fz):
    a = 1e-4
    dfy = mfpy.lat(t, fz, a, 0.0)["Fy"] - mfpy.lat(t, fz, -a, 0.0)["Fy"]
    dmz = mfpy.mz(t, fz, a, 0.0)["Mz"] - mfpy.mz(t, fz, -a, 0.0)["Mz"]
    return -dmz / dfy


def run_json(exe, root, *args):
    rc, out, err = tap.run(exe, *args, "--format", "json", cwd=root, timeout=120)
    ok(rc == 0, " ".join(args[:2]) + " runs", err)
    return json.loads(out) if rc == 0 else None


def steering_check(exe, root):
    f = "tests/data/tyre/sedan-mf.yaml"
    sw = run_json(exe, root, "sweep", f, "--test", "constant-speed", "--speed", "100km/h",
                  "--step", "0.05")
    st = run_json(exe, root, "steering", f, "--speed", "100km/h", "--step", "0.05")
    if not sw or not st:
        return
    want = {round(p["ay_g"], 6): p["steering_wheel_torque_Nm"] for p in sw["points"]}
    v = st["vs_ay"]
    ays, tq = v["ay_g"], v["torsion_bar_torque_Nm"]
    bad = ["%g g: %.9g vs sweep %s" % (a, t, want.get(round(a, 6)))
           for a, t in zip(ays, tq)
           if round(a, 6) not in want or not close(t, want[round(a, 6)], 1e-9, 1e-9)]
    ok(len(ays) > 10 and not bad, "steering torque vs ay = the constant-speed sweep's torque",
       "\n".join(bad))
    lim = sw["summary"]["limit_ay_g"]
    ok(ays[-1] < lim and ays[-1] + 0.05 > lim, "the steering curves end at the last ay before the "
       "limit (%.2f g, limit %.4f g)" % (ays[-1], lim))
    kmax = max(range(len(tq)), key=lambda k: tq[k])
    ok(0 < kmax < len(tq) - 1, "the steering command's torque peaks before its last point "
       "(%.2f N*m at %.2f g)" % (tq[kmax], ays[kmax]))


def main():
    if len(sys.argv) != 3:
        print("1..0 # SKIP usage: trail_test.py KCSTEER SOURCE_ROOT")
        return 0
    exe, root = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    front = mfpy.Tyre(os.path.join(root, "data", "205-55R16-mf61.tir"))
    rear = mfpy.Tyre(os.path.join(root, "data", "205-55R16-mf52.tir"))
    # tests/data/tyre/sedan-mf.yaml
    m, a, L, N, tc, ktb = 1585.0, 1.065, 2.745, 15.8, 0.021, 1.9 * 180.0 / math.pi
    b = L - a
    fzf0, fzr0 = 0.5 * m * G * b / L, 0.5 * m * G * a / L
    pf, pr = zero_trail(front, fzf0), zero_trail(rear, fzr0)
    Ff = m * (b + pr) / (L + pr - pf)
    rc, out, err = tap.run(exe, "sweep", "tests/data/tyre/sedan-mf.yaml", "--step", "0.05",
                           "--format", "json", cwd=root, timeout=120)
    ok(rc == 0, "sweep runs", err)
    d = json.loads(out) if rc == 0 else {"points": [], "summary": {}}
    pts = d["points"]
    ok(len(pts) >= 10, "the sweep has points to the limit (%d)" % len(pts))
    bad_t, bad_kc = [], []
    for p in pts:
        A = p["ay_mps2"]
        sf = math.radians(p["front_slip_deg"])
        mzo = odd_mz(front, p["front_outer_load_N"], sf)
        mzi = odd_mz(front, p["front_inner_load_N"], sf)
        M = mzo + mzi + Ff * A * tc
        T = M / N
        if not close(p["steering_wheel_torque_Nm"], T, 1e-7, 1e-9):
            bad_t.append("%g g: %.12g N*m, expected %.12g" % (p["ay_g"], p["steering_wheel_torque_Nm"], T))
        roll = math.radians(p["roll_deg"])
        kc = (0.045 * roll + math.radians(0.11) / 1e3 * 0.5 * Ff * A
              + math.radians(0.32) / 100.0 * 0.5 * (mzo + mzi) + T / ktb / N)
        if not close(math.radians(p["front_kc_steer_deg"]), kc, 1e-7, 1e-12):
            bad_kc.append("%g g: %.12g deg, expected %.12g" % (p["ay_g"], p["front_kc_steer_deg"],
                                                               math.degrees(kc)))
    ok(pts and not bad_t, "steering-wheel torque = (Mz_fo + Mz_fi + Fyf t_c)/N from the file's Mz at "
       "each point", "\n".join(bad_t))
    ok(pts and not bad_kc, "front K&C steer uses the wheels' Mz and the torsion-bar compliance",
       "\n".join(bad_kc))
    if len(pts) >= 10:
        tq = [p["steering_wheel_torque_Nm"] for p in pts]
        ay = [p["ay_g"] for p in pts]
        grad = [(tq[k + 1] - tq[k]) / (ay[k + 1] - ay[k]) for k in range(len(tq) - 1)]
        ok(all(grad[k + 1] < grad[k] for k in range(1, len(grad) - 1)),
           "the torque gradient falls with ay", " ".join("%.3f" % g for g in grad))
        ok(grad[-1] < 0.5 * grad[0], "the torque gradient near the limit is under half the "
           "on-centre one (%.2f vs %.2f N*m/g)" % (grad[-1], grad[0]))
        kmax = max(range(len(tq)), key=lambda k: tq[k])
        lim = d["summary"].get("limit_ay_g", float("nan"))
        ok(kmax < len(tq) - 1 and ay[kmax] < lim, "the peak torque (%.2f N*m at %.2f g) comes "
           "before the limit (%.4f g)" % (tq[kmax], ay[kmax], lim))
    steering_check(exe, root)
    tap.emit(max_lines=1000)
    return 0


if __name__ == "__main__":
    sys.exit(main())
