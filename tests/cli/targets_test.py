#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Targets that mean what engineers mean (issue 11):
#  - critical and characteristic speed targets across neutral steer. Ucrit >= X is
#    K >= -L/X^2 and Uchar <= X is K >= L/X^2 (K in rad/(m/s^2)), so an understeering car
#    meets a Ucrit >= X target, and the optimum of an oversteering 2-DOF car is the closed
#    form below, not a number the optimiser printed;
#  - targets echoed in the unit written, with the conditions they are evaluated at;
#  - conflicting targets: -o writes the best compromise, marked, exit 3.
# usage: targets_test.py KCSTEER SOURCE_ROOT       (TAP output)
import json
import os
import sys
import tempfile
import tap
from tap import check
from fixtures import check_report_rows, read_text, write

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])

# designs/arbitrary-oversteer.yaml, read by hand: m = 1000 kg, a = 1.35 m, b = 1.15 m,
# Cf = Cr = 53 kN/rad, L = 2.5 m. K = m (b Cr - a Cf) / (L Cf Cr) = -1.509e-3 rad/(m/s^2),
# Ucrit = sqrt(-L/K) = 40.70 m/s.
M, A, B, CR, L = 1000.0, 1.35, 1.15, 53000.0, 2.5


def cf_for_k(k):
    """The front axle stiffness that gives understeer gradient k (rad/(m/s^2)) with Cr
    held: K = m b/(L Cf) - m a/(L Cr), solved for Cf."""
    return M * B / (L * (k + M * A / (L * CR)))


def run(*args):
    return tap.run(KCS, *args, cwd=ROOT)


def target(doc, metric):
    return next(t for t in doc["targets"] if t["metric"] == metric)


def test_ucrit_understeer(d):
    sedan = os.path.join(ROOT, "designs", "sedan.yaml")
    for objective in ("least_change", "weighted_errors"):
        p = write(d, "ucrit-%s.yaml" % objective,
                 "design: %s\nobjective: %s\nfree:\n  front.roll_steer: {min: 0, max: 0.2}\n"
                 "targets:\n  - {metric: critical_speed_mps, min: 60 m/s}\n" % (sedan, objective))
        rc, out, err = run("optimise", p)
        line = next((l for l in out.splitlines() if l.startswith("critical_speed_mps")), "")
        check("%s: understeering sedan meets Ucrit >= 60 m/s at the baseline, exit 0" % objective,
              rc == 0 and "none: understeer" in line and "NOT MET" not in line
              and "result: every target met" in out, (rc, err, out[-800:]))
        check("%s: no nan or inf shown" % objective,
              "nan" not in out.lower() and " inf" not in out.lower(), out)
        rc, out, err = run("optimise", p, "--format", "json")
        t = target(json.loads(out), "critical_speed_mps") if rc == 0 else {}
        check("%s json: achieved null with the reason" % objective,
              t.get("achieved", 0) is None and t.get("achieved_reason") == "none: understeer"
              and t.get("met") is True and t.get("wanted") == ">= 60 m/s", (rc, err, t))
    # Near neutral steer: Ucrit >= 2000 m/s is K >= -L/2000^2, met by every understeering car.
    p = write(d, "ucrit-2000.yaml",
             "design: %s\nfree:\n  front.roll_steer: {min: 0, max: 0.2}\n"
             "targets:\n  - {metric: critical_speed_mps, min: 2000 m/s}\n" % sedan)
    rc, out, err = run("optimise", p)
    check("Ucrit >= 2000 m/s on the understeering sedan: met, exit 0", rc == 0, (rc, err))


def test_new_metrics(d):
    """Budget row, LLTD, rate distribution and limit targets, values by hand or by identity."""
    sedan = os.path.join(ROOT, "designs", "sedan.yaml")
    p = write(d, "row.yaml",
             "design: %s\nfree:\n  front.roll_steer: {min: 0 %%, max: 8 %%}\ntargets:\n"
             "  - {metric: budget_front_roll_steer_deg_per_g, max: 0.3 deg/g}\n"
             "  - {metric: budget_rear_roll_steer_share_pct, max: 50 %%}\n" % sedan)
    rc, out, err = run("optimise", p, "--format", "json")
    doc = json.loads(out) if rc == 0 else {"targets": []}
    rc2, bout, _ = run("budget", sedan, "--format", "json")
    kp = json.loads(bout)["roll_gradient_deg_per_g"] if rc2 == 0 else float("nan")
    t = next((t for t in doc["targets"] if t["metric"] == "budget_front_roll_steer_deg_per_g"), {})
    # designs/sedan.yaml: front.roll_steer 4 %; the row is eps_f times the roll gradient
    check("budget row target: base = 0.04 x roll gradient", rc == 0 and t.get("base") is not None
          and abs(t["base"] - 0.04 * kp) < 1e-9, (rc, err, t, kp))
    nonlin = os.path.join(ROOT, "designs", "sedan-nonlinear.yaml")
    p = write(d, "lim.yaml",
             "design: %s\nfree:\n  front.roll_steer: {min: 0 %%, max: 8 %%}\ntargets:\n"
             "  - {metric: limit_ay_g, at_speed: 100 km/h, min: 0.85 g}\n"
             "  - {metric: limit_axle, value: 0, tolerance: 0.5}\n"
             "  - {metric: wheel_rate_distribution_front_pct, max: 70 %%}\n" % nonlin)
    rc, out, err = run("optimise", p, "--format", "json")
    doc = json.loads(out) if rc == 0 else {"targets": []}
    t = next((t for t in doc["targets"] if t["metric"] == "wheel_rate_distribution_front_pct"), {})
    # springs 30 and 25 N/mm, spring motion ratios 0.95 and 0.75: wheel rate k MR^2
    kf, kr = 30 * 0.95 ** 2, 25 * 0.75 ** 2
    check("wheel rate distribution target: base by hand", rc == 0 and t.get("base") is not None
          and abs(t["base"] - 100 * kf / (kf + kr)) < 1e-9, (rc, err, t))
    t = next((t for t in doc["targets"] if t["metric"] == "limit_axle"), {})
    # the sweep of this design ends with the front axle saturating (kcsteer sweep: plough)
    check("limit axle target: front (0) and met", t.get("base") == 0 and t.get("met") is True,
          (rc, err, t))
    rc, out, err = run("optimise", p)
    check("limit targets: text shows no nan", rc == 0 and "nan" not in out.lower(), (rc, err, out))


def test_report_table(d):
    sedan = os.path.join(ROOT, "designs", "sedan.yaml")
    check_report_rows("report: the targets table shows the conditions and the units as written",
                      run, d, sedan, "front.roll_steer: {min: 0, max: 0.2}", {
        "{metric: critical_speed_mps, min: 60 m/s}": "| `critical_speed_mps` | 0 g, 100 km/h | >= 60 m/s | none: understeer | none: understeer | unbounded | pass |",
        "{metric: characteristic_speed_mps, at_ay: 0.1 g, min: 70 km/h, max: 95 km/h}": "| `characteristic_speed_mps` | 0.1 g, 100 km/h | 70 to 95 km/h |"})


def optimum(out, path):
    doc = json.loads(out)
    f = next(x for x in doc["free"] if x["path"] == path)
    scale = {"N/rad": 1.0, "kN/rad": 1000.0}[f["unit"]]
    return f["optimum"] * scale, doc


def test_oversteer_moved(d):
    over = os.path.join(ROOT, "designs", "arbitrary-oversteer.yaml")
    free = "free:\n  front.axle_cornering_stiffness: {min: 30 kN/rad, max: 53 kN/rad}\n"
    # Ucrit >= 216 km/h = 60 m/s: the constraint is active, K = -L/60^2.
    p = write(d, "over-ucrit.yaml", "design: %s\n%stargets:\n"
             "  - {metric: critical_speed_mps, min: 216 km/h}\n" % (over, free))
    rc, out, err = run("optimise", p, "--format", "json")
    want = cf_for_k(-L / 60.0 ** 2)  # 48451 N/rad
    cf, doc = optimum(out, "front.axle_cornering_stiffness") if rc == 0 else (0.0, {})
    check("oversteering car moved onto Ucrit >= 60 m/s: Cf = m b/(L (K + m a/(L Cr))) = %.1f N/rad" % want,
          rc == 0 and abs(cf - want) <= 1e-5 * want, (rc, err, cf, want))
    t = target(doc, "critical_speed_mps") if doc else {}
    check("... achieved 60 m/s in SI, wanted echoed in km/h",
          abs(t.get("achieved", 0) - 60.0) < 1e-4 and t.get("wanted") == ">= 216 km/h"
          and t.get("written_unit") == "km/h" and t.get("at") == "0 g, 100 km/h", t)
    rc, out, err = run("optimise", p)
    line = next((l for l in out.splitlines() if l.startswith("critical_speed_mps")), "")
    # sqrt(2.5/1.509434e-3) = 40.697 m/s = 146.51 km/h at the base; 216 km/h at the optimum.
    check("... text: base 146.51 km/h, achieved 216 km/h, conditions shown",
          "146.51 km/h" in line and " 216 km/h" in line and "0 g, 100 km/h" in line, line)

    # From the other side of neutral steer: Uchar <= 30 m/s is K >= L/30^2 > 0.
    p = write(d, "over-uchar.yaml", "design: %s\n%stargets:\n"
             "  - {metric: characteristic_speed_mps, max: 30 m/s}\n" % (over, free))
    rc, out, err = run("optimise", p, "--format", "json")
    want = cf_for_k(L / 30.0 ** 2)  # 35477 N/rad
    cf, doc = optimum(out, "front.axle_cornering_stiffness") if rc == 0 else (0.0, {})
    check("oversteering start converges onto Uchar <= 30 m/s across neutral steer: Cf = %.1f N/rad"
          % want, rc == 0 and abs(cf - want) <= 1e-5 * want, (rc, err, cf, want))
    t = target(doc, "characteristic_speed_mps") if doc else {}
    check("... the base has no characteristic speed: null, 'none: oversteer'",
          t.get("base", 0) is None and t.get("base_reason") == "none: oversteer", t)

    # weighted_errors, Ucrit >= 300 m/s met: a result line and exit 0.
    p = write(d, "over-weighted.yaml", "design: %s\nobjective: weighted_errors\n%stargets:\n"
             "  - {metric: critical_speed_mps, min: 300 m/s}\n" % (over, free))
    rc, out, err = run("optimise", p)
    check("weighted_errors with a met Ucrit target: result printed, exit 0",
          rc == 0 and "result: every target met" in out, (rc, err, out[:600]))


def test_explore_all_understeer(d):
    sedan = os.path.join(ROOT, "designs", "sedan.yaml")
    p = write(d, "ex.yaml", "design: %s\nfree:\n  front.roll_steer: {min: 0 %%, max: 8 %%}\n"
             "targets:\n  - {metric: critical_speed_mps, min: 60 m/s}\n" % sedan)
    summ = os.path.join(d, "summary.json")
    rc, out, err = run("explore", p, "--samples", "64", "--method", "sobol", "-o",
                       os.path.join(d, "ex.csv"), "--summary", summ)
    doc = json.load(open(summ)) if rc == 0 and os.path.exists(summ) else {}
    t = doc.get("targets", [{}])[0]
    # Every roll steer in 0..8 % leaves the sedan understeering (K 2.5 to 2.8 deg/g).
    check("explore: P(met) of Ucrit >= 60 m/s is 1 for an all-understeer sample",
          rc == 0 and t.get("probability") == 1, (rc, err, t))


def test_conflict_writes_compromise(d):
    out_path = os.path.join(d, "compromise.yaml")
    rc, out, err = run("optimise", "specs/sedan-infeasible.yaml", "-o", out_path)
    text = read_text(out_path)
    head = "".join(l for l in text.splitlines(True) if l.startswith("#"))
    check("conflicting targets: exit 3 and the compromise written",
          rc == 3 and text and "best compromise (does NOT meet every target) written to" in err,
          (rc, err))
    check("... its header says it does NOT meet every target and lists the violation",
          "does NOT meet every target" in head and
          "NOT MET: characteristic_speed_mps >= 100 km/h at 0 g, 100 km/h:" in head, head)
    rc2, _, err2 = run("check", out_path)
    check("... and it is a valid design", rc2 == 0, err2)


def golden(f, lo, hi):
    g = (5 ** 0.5 - 1) / 2
    for _ in range(200):
        x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
        if f(x1) < f(x2):
            hi = x2
        else:
            lo = x1
    return (lo + hi) / 2


def test_splice(d):
    """optimise -o keeps the user's file: the whole output against a file written by hand.
    The optimum, derived independently: least change ((Cf - 53k)/23k)^2 + ((Cr - 53k)/10k)^2
    on K(Cf, Cr) = -L/60^2 (Ucrit >= 216 km/h, active), Cf from the constraint, Cr by golden
    section: Cf = 49152.5 N/rad, Cr = 53714.9 N/rad. Five significant digits are the fewest
    with which the target moves by at most 1 % of its tolerance (5 % of 1/60^2 s^2/m^2, so
    1.4e-7 s^2/m^2): with four (49150 and 53710 N/rad) q = K/L moves by
    (m b 2.5/Cf^2 - m a 4.9/Cr^2)/L^2 = -1.8e-7 s^2/m^2."""
    def cf_of(cr):
        return M * B / (L * (-L / 60.0 ** 2 + M * A / (L * cr)))
    cr = golden(lambda c: ((cf_of(c) - 53e3) / 23e3) ** 2 + ((c - 53e3) / 10e3) ** 2, 50e3, 60e3)
    check("splice: the independent optimum is the one the expected file writes",
          round(cf_of(cr)) == 49153 and round(cr / 1000, 3) == 53.715, (cf_of(cr), cr))
    out = os.path.join(d, "car-out.yaml")
    rc, _, err = run("optimise", "tests/data/splice/car-spec.yaml", "-o", out)
    got = read_text(out)
    want = open(os.path.join(ROOT, "tests", "data", "splice", "car-expected.yaml")).read()
    check("splice: the whole output file equals tests/data/splice/car-expected.yaml",
          rc == 0 and got == want, (rc, err, got))


def ucrit(cf, cr=CR):
    """Critical speed of the 2-DOF car, m/s: sqrt(-L/K), K = m b/(L Cf) - m a/(L Cr)."""
    return (-L / (M * B / (L * cf) - M * A / (L * cr))) ** 0.5


def test_buildable(d):
    """step: / values: on the front axle stiffness of the oversteering car with Ucrit >=
    216 km/h (60 m/s): the continuous optimum is Cf = 48450.5 N/rad (cf_for_k above); a
    smaller Cf adds understeer, so the grid point below it meets the target and the one
    above misses."""
    over = os.path.join(ROOT, "designs", "arbitrary-oversteer.yaml")
    cases = (
        # step 1 kN/rad: 48 and 49 searched; 48 meets, Ucrit(48 kN/rad) = 64.26 m/s.
        ("step: 1 kN/rad", 0, "48 kN/rad", True, (ucrit(48e3) - 60.0) * 3.6),
        # values 46, 48.5, 50: 48.5 (nearest) misses (Ucrit 59.58 m/s), 46 meets (115 m/s).
        ("values: [46 kN/rad, 48.5 kN/rad, 50 kN/rad]", 0, "46 kN/rad", True, (ucrit(46e3) - 60.0) * 3.6),
        # values 49, 50: nothing below the optimum, 49 misses by 60 - 55.87 m/s.
        ("values: [49 kN/rad, 50 kN/rad]", 3, "49 kN/rad", False, (60.0 - ucrit(49e3)) * 3.6),
    )
    for k, (grid, status, value, met, margin_kmh) in enumerate(cases):
        p = write(d, "grid%d.yaml" % k, "design: %s\nfree:\n  front.axle_cornering_stiffness: "
                 "{min: 30 kN/rad, max: 53 kN/rad, %s}\ntargets:\n"
                 "  - {metric: critical_speed_mps, min: 216 km/h}\n" % (over, grid))
        out_path = os.path.join(d, "grid%d-out.yaml" % k)
        rc, out, err = run("optimise", p, "-o", out_path)
        lines = out.split("Buildable values", 1)[-1].splitlines()
        want_line = ("the rounded design meets every target; smallest margin %.4g km/h (critical_speed_mps)"
                     if met else
                     "the rounded design does NOT meet every target: critical_speed_mps misses by %.4g km/h") % margin_kmh
        check("%s: exit %d, rounded to %s, %s" % (grid, status, value, want_line),
              rc == status and any(l.strip().endswith("-> " + value) for l in lines)
              and any(l.strip() == want_line for l in lines), (rc, err, lines[:5]))
        rc, out, err = run("optimise", p, "--format", "json")
        r = json.loads(out).get("rounded", {}) if out else {}
        kn = float(value.split()[0])
        check("%s json: rounded x and met" % grid,
              r.get("met") is met and abs(r.get("x", [0])[0] - kn * 1000) < 1e-6, r)
        text = read_text(out_path)
        check("%s: the written design holds the grid value" % grid,
              "axle_cornering_stiffness: %g kN/rad" % kn in text and
              (met or "does NOT meet every target" in text), text[:900])


def main():
    with tempfile.TemporaryDirectory() as d:
        test_ucrit_understeer(d)
        test_oversteer_moved(d)
        test_explore_all_understeer(d)
        test_report_table(d)
        test_new_metrics(d)
        test_splice(d)
        test_buildable(d)
        test_conflict_writes_compromise(d)
    tap.emit()
    return 0


if __name__ == "__main__":
    sys.exit(main())
