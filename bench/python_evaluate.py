#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Benchmark: Design.evaluate from Python (the batch API through kcsteer._kcsteer) on 1e6
designs, beside a numpy peer of the same computation (`meson benchmark -C build python`).

usage: python_evaluate.py SOURCE_ROOT [DESIGNS] [REPETITIONS]

Problems, each timed as the best and the median of the repetitions, by the wall clock and
by this thread's CPU time (which leaves out the time other processes had the core):
  A  bench-batch's: the sedan with mass, CG position, tyre c1, axle stiffness, roll steer and
     lateral-force steer free (+/- 10 %); K, Df, Dr, characteristic and critical speed, yaw
     natural frequency and damping out (compare `meson benchmark -C build batch`); once
     into fresh output arrays per call, once into preallocated ones (out=), whose pages
     are not faulted in again on every call;
  B  the tolerance study of specs/sedan-tolerance.yaml: the eight K&C gradients free; K, Df,
     Dr, characteristic speed, yaw natural frequency and damping out. The numpy peer: with
     the gradients' tables empty, Df and Dr are affine in them (the budget's rows,
     include/kcsteer/budget.h), so the peer takes the base budget and one library slope
     per gradient and computes the rest with vectorised numpy (sqrt(L/K), the 2-DOF
     modes with C_eff = m_i/D_i); its values are checked against evaluate's.
The machine is shared: the CPU-time best is the closer estimate of one core's rate.
"""

import math
import os
import statistics
import sys
import time

import numpy as np

import kcsteer

FIELDS_A = ["vehicle.mass", "vehicle.cg_to_front_axle", "vehicle.cg_to_rear_axle",
            "front.tyre.cornering_stiffness.c1", "rear.tyre.cornering_stiffness.c1",
            "front.axle_cornering_stiffness", "rear.axle_cornering_stiffness", "front.roll_steer",
            "rear.roll_steer", "front.lateral_force_steer", "rear.lateral_force_steer"]
METRICS_A = ["K_deg_per_g", "Df_deg_per_g", "Dr_deg_per_g", "characteristic_speed_mps",
             "critical_speed_mps", "yaw_natural_frequency_hz", "yaw_damping_ratio"]
FIELDS_B = ["front.roll_steer", "rear.roll_steer", "front.roll_camber", "rear.roll_camber",
            "front.lateral_force_steer", "rear.lateral_force_steer", "front.aligning_torque_steer",
            "rear.aligning_torque_steer"]
METRICS_B = ["K_deg_per_g", "Df_deg_per_g", "Dr_deg_per_g", "characteristic_speed_mps",
             "yaw_natural_frequency_hz", "yaw_damping_ratio"]
G = 9.80665
DEG_PER_G = 180.0 / math.pi * G


def timed(fn, reps):
    wall, cpu, out = [], [], None
    for _ in range(reps):
        w0, c0 = time.perf_counter(), time.thread_time()
        out = fn()
        cpu.append(time.thread_time() - c0)
        wall.append(time.perf_counter() - w0)
    return out, (min(wall), statistics.median(wall), min(cpu), statistics.median(cpu))


def report(label, n, t):
    print("%-44s best %7.2f M designs/s (%6.1f ns), median %7.2f M/s; CPU time: best %7.2f M/s, "
          "median %7.2f M/s" % (label, n / t[0] / 1e6, t[0] / n * 1e9, n / t[1] / 1e6,
                                n / t[2] / 1e6, n / t[3] / 1e6))


def peer_setup(d):
    """The base budget's Df, Dr and their slope per unit of each gradient (library values)."""
    b0 = d.budget()
    base = np.array([d[f] for f in FIELDS_B])
    slopes = []
    for f, x0 in zip(FIELDS_B, base):
        h = max(abs(x0), 1e-6) * 1e-3
        d[f] = x0 + h
        b = d.budget()
        slopes.append(((b["total"]["front_deg_per_g"] - b0["total"]["front_deg_per_g"]) / h,
                       (b["total"]["rear_deg_per_g"] - b0["total"]["rear_deg_per_g"]) / h))
        d[f] = x0
    return b0, base, np.array(slopes)


def peer(d, setup, x):
    """numpy: the six metrics of problem B for the columns of x (one row per gradient)."""
    b0, base, slopes = setup
    dx = x - base[:, None]
    df = b0["total"]["front_deg_per_g"] + slopes[:, 0] @ dx
    dr = b0["total"]["rear_deg_per_g"] + slopes[:, 1] @ dx
    k = df - dr
    m, iz = d["vehicle.mass"], d["vehicle.yaw_inertia"]
    a, b = d["vehicle.cg_to_front_axle"], d["vehicle.cg_to_rear_axle"]
    l = a + b
    u = 100.0 / 3.6
    cf = (m * b / l) / (df / DEG_PER_G)  # C_eff = m_i / D_i, D in rad/(m/s^2)
    cr = (m * a / l) / (dr / DEG_PER_G)
    with np.errstate(invalid="ignore", divide="ignore"):
        uchar = np.where(k > 0, np.sqrt(l / (k / DEG_PER_G)), np.nan)
        two_zeta_wn = (cf + cr) / (m * u) + (a * a * cf + b * b * cr) / (iz * u)
        wn2 = cf * cr * l * l / (m * iz * u * u) + (b * cr - a * cf) / iz
        wn = np.where(wn2 > 0, np.sqrt(wn2), np.nan)
    return {"K_deg_per_g": k, "Df_deg_per_g": df, "Dr_deg_per_g": dr, "characteristic_speed_mps": uchar,
            "yaw_natural_frequency_hz": wn / (2 * math.pi), "yaw_damping_ratio": two_zeta_wn / (2 * wn)}


def main():
    root = sys.argv[1]
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 1_000_000
    reps = int(sys.argv[3]) if len(sys.argv) > 3 else 7
    d = kcsteer.load(os.path.join(root, "designs", "sedan.yaml"))
    rng = np.random.default_rng(1)
    print("python-evaluate: designs/sedan.yaml, %d designs, %d repetitions, numpy %s" % (n, reps, np.__version__))

    pa = {f: d[f] * rng.uniform(0.9, 1.1, n) for f in FIELDS_A}
    r, t = timed(lambda: d.evaluate(pa, METRICS_A, chunk=n), reps)
    assert r.path == "batch"
    report("A: evaluate, 11 fields, 7 metrics", n, t)
    fresh = r
    out = {m: np.empty(n) for m in METRICS_A}
    r, t = timed(lambda: d.evaluate(pa, METRICS_A, chunk=n, out=out), reps)
    assert all(np.array_equal(r[m], fresh[m], equal_nan=True) for m in METRICS_A)
    report("A: the same into out= (preallocated arrays)", n, t)
    r, t = timed(lambda: d.evaluate(pa, METRICS_A), reps)
    report("A: the same in 65536-design chunks (Ctrl-C)", n, t)

    pb = {f: d[f] * rng.uniform(0.9, 1.1, n) for f in FIELDS_B}
    r, t = timed(lambda: d.evaluate(pb, METRICS_B), reps)
    report("B: evaluate, 8 K&C gradients, 6 metrics", n, t)
    setup = peer_setup(d)
    x = np.array([pb[f] for f in FIELDS_B])
    p, tp = timed(lambda: peer(d, setup, x), reps)
    report("B: numpy peer (affine budget, 2-DOF modes)", n, tp)
    worst = 0.0
    for m in METRICS_B:
        fin = np.isfinite(r[m])
        assert np.array_equal(fin, np.isfinite(p[m])), m
        worst = max(worst, float(np.max(np.abs(p[m][fin] - r[m][fin]) / np.abs(r[m][fin]))))
    print("B: numpy peer against evaluate: largest relative difference %.1e (finite-difference slopes)" % worst)
    print("B: evaluate / numpy peer: %.1fx (best wall), %.1fx (best CPU)" % (tp[0] / t[0], tp[2] / t[2]))
    return 0 if worst < 1e-6 else 1


if __name__ == "__main__":
    sys.exit(main())
