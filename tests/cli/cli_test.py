#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# End-to-end tests of the kcsteer command: JSON outputs against seed 000's tables, the
# fixed JSON names, CSV shape, usage errors, exit statuses and atomic output files.
# usage: cli_test.py KCSTEER SOURCE_ROOT       (TAP output)
import re
import json
import math
import os
import shlex
import subprocess
import sys
import tempfile
import tap
from tap import check, kcs_command, results

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])


def run(*args, cwd=ROOT):
    p = subprocess.run(kcs_command(KCS, *args), cwd=cwd, capture_output=True, text=True, timeout=60)
    return p.returncode, p.stdout, p.stderr

def near(got, printed, ulp, slack=0.0):
    return got is not None and abs(got - printed) <= 0.5 * ulp + slack

def test_budget_json():
    rc, out, err = run("budget", "designs/buick-1949.yaml", "--format", "json")
    check("budget json exits 0", rc == 0, err)
    j = json.loads(out)
    for key in ("K_deg_per_g", "Df_deg_per_g", "Dr_deg_per_g", "characteristic_speed_mps",
                "critical_speed_mps", "static_margin", "stability_margin_Nm_per_rad",
                "reference_ay_g", "terms"):
        check(f"budget json has {key}", key in j)
    check("Buick K 0.91 deg/g", near(j["K_deg_per_g"], 0.91, 0.01))
    check("understeering car: critical speed is null", j["critical_speed_mps"] is None)
    # Characteristic speed by hand: sqrt(L / K1), K1 = m (b Cr - a Cf)/(L Cf Cr).
    m, a, b, cf, cr = 2045.0, 1.488, 1.712, 77850.0, 76510.0
    L = a + b
    k1 = m * (b * cr - a * cf) / (L * cf * cr)
    check("Buick characteristic speed", abs(j["characteristic_speed_mps"] - math.sqrt(L / k1)) < 1e-6)
    names = [t["name"] for t in j["terms"]]
    check("budget rows in DESIGN.md order", names == [
        "tyre", "load_transfer", "roll_steer", "roll_camber", "lateral_force_steer",
        "lateral_force_camber", "aligning_torque_shift", "aligning_torque_steer",
        "aligning_torque_camber", "steering_compliance"], names)
    total_f = sum(t["front_deg_per_g"] for t in j["terms"])
    check("rows sum to Df", abs(total_f - j["Df_deg_per_g"]) < 1e-9)
    check("reconciliation residual reported", j["reconciliation"]["residual"] < 1e-6)
    rc, out, _ = run("budget", "designs/arbitrary-oversteer.yaml", "--format", "json")
    j = json.loads(out)
    check("oversteer: characteristic speed is null", j["characteristic_speed_mps"] is None)
    check("oversteer: critical speed 41 m/s", near(j["critical_speed_mps"], 41.0, 1.0))

def test_budget_ay():
    rc, out, _ = run("budget", "designs/sedan.yaml", "--ay", "0.4", "--format", "json")
    j = json.loads(out)
    lt = [t for t in j["terms"] if t["name"] == "load_transfer"][0]
    check("load transfer row non-zero above 0 g", lt["front_deg_per_g"] > 0 and lt["rear_deg_per_g"] > 0)
    check("reference ay stated", abs(j["reference_ay_g"] - 0.4) < 1e-12)
    rc2, out2, _ = run("budget", "designs/sedan.yaml", "--ay", "3.92266m/s^2", "--format", "json")
    check("--ay accepts units", rc2 == 0 and abs(json.loads(out2)["K_deg_per_g"] - j["K_deg_per_g"]) < 1e-9)
    rc, out, _ = run("budget", "designs/sedan.yaml", "--format", "json")
    lt0 = [t for t in json.loads(out)["terms"] if t["name"] == "load_transfer"][0]
    check("load transfer row zero at 0 g", lt0["front_deg_per_g"] == 0 and lt0["rear_deg_per_g"] == 0)

def test_trim_json():
    rc, out, err = run("trim", "designs/buick-1949.yaml", "--speed", "72km/h", "--ay", "0.3",
                       "--format", "json")
    check("trim json exits 0", rc == 0, err)
    j = json.loads(out)
    want = {"lateral_velocity_mps": (-0.48, 0.01), "steer_angle_deg": (1.62, 0.01),
            "front_slip_angle_deg": (-2.37, 0.01), "rear_slip_angle_deg": (-2.09, 0.01),
            "front_lateral_force_N": (3220.0, 10.0), "rear_lateral_force_N": (2800.0, 10.0),
            "radius_m": (136.0, 1.0)}
    # rear slip: the seed's rounded inputs give -2.0950; allow the input-rounding slack
    # computed in tests/unit/test_bicycle.c (0.00135 deg).
    for key, (printed, ulp) in want.items():
        slack = 0.00135 if key == "rear_slip_angle_deg" else 0.0
        check(f"Buick trim {key} {printed}", near(j.get(key), printed, ulp, slack), j.get(key))
    rc, out, _ = run("trim", "designs/buick-1949.yaml", "--speed", "20m/s", "--radius",
                     str(j["radius_m"]), "--format", "json")
    check("trim by radius matches trim by ay", abs(json.loads(out)["steer_angle_deg"] - j["steer_angle_deg"]) < 1e-9)
    rc, out, _ = run("trim", "designs/buick-1949.yaml", "--speed", "20m/s", "--steer",
                     repr(j["steer_angle_deg"]) + "deg", "--format", "json")
    check("trim by steer matches trim by ay", abs(json.loads(out)["lateral_acceleration_g"] - 0.3) < 1e-9)

def test_dynamics_json():
    rc, out, err = run("dynamics", "designs/buick-1949.yaml", "--speeds", "20,30,50m/s", "--format", "json")
    check("dynamics json exits 0", rc == 0, err)
    j = json.loads(out)
    table = [(-3.71, 1.65, 0.26, 0.91), (-2.48, 1.66, 0.26, 0.83), (-1.49, 1.67, 0.27, 0.67)]
    for s, (re, im, fd, z) in zip(j["speeds"], table):
        for key in ("speed_mps", "eigenvalues", "damped_frequency_hz", "natural_frequency_hz",
                    "damping_ratio", "yaw_rate_gain_per_s", "lateral_acceleration_gain_mps2_per_rad"):
            check(f"dynamics has {key}", key in s)
        e = s["eigenvalues"][0]
        check(f"Buick {s['speed_mps']} m/s eigenvalue", near(e["re"], re, 0.01) and near(abs(e["im"]), im, 0.01))
        check(f"Buick {s['speed_mps']} m/s fd, zeta", near(s["damped_frequency_hz"], fd, 0.01) and near(s["damping_ratio"], z, 0.01))
        # r/delta = U/(L + K1 U^2) by hand
        U = s["speed_mps"]
        m, a, b, cf, cr = 2045.0, 1.488, 1.712, 77850.0, 76510.0
        L = a + b
        k1 = m * (b * cr - a * cf) / (L * cf * cr)
        check(f"yaw gain at {U} m/s", abs(s["yaw_rate_gain_per_s"] - U / (L + k1 * U * U)) < 1e-9)
    rc, out, _ = run("dynamics", "designs/arbitrary-oversteer.yaml", "--speeds", "50m/s", "--format", "json")
    s = json.loads(out)["speeds"][0]
    check("oversteer beyond Ucrit: unstable, null frequency", s["stable"] is False and s["natural_frequency_hz"] is None)

def test_response_json():
    rc, out, err = run("response", "designs/buick-1949.yaml", "--speed", "50m/s", "--format", "json")
    check("response json exits 0", rc == 0, err)
    j = json.loads(out)
    fr = j["frequency_response"]
    check("frequency response points", len(fr) == 31)
    st = j["step"]
    check("step sized for 0.3 g", abs(st["steady_lateral_acceleration_g"] - 0.3) < 1e-9)
    last = st["time_history"][-1]
    check("step settles to steady state", abs(last["lateral_acceleration_g"] - 0.3) < 1e-3)
    check("Buick at 50 m/s overshoots", st["yaw_rate_overshoot_percent"] > 5)
    rc, out, _ = run("response", "designs/buick-1949.yaml", "--speed", "50m/s", "--format", "csv", "--table", "step")
    lines = out.splitlines()
    check("step csv header", lines[0] == "t_s,yaw_rate_deg_per_s,lateral_acceleration_g,sideslip_deg")
    check("step csv rows", len(lines) > 400)

def test_roll_json():
    rc, out, err = run("roll", "designs/sedan.yaml", "--format", "json")
    check("roll json exits 0", rc == 0, err)
    j = json.loads(out)
    # designs/sedan.yaml: 1350 and 800 N*m/deg
    check("roll stiffness distribution by hand", abs(j["roll_stiffness_distribution_front_percent"] - 100 * 1350 / 2150) < 1e-9)
    check("total roll stiffness", abs(j["total_roll_stiffness_Nm_per_deg"] - 2150) < 1e-9)
    for key in ("roll_gradient_deg_per_g", "front_load_transfer_N_per_g", "rear_load_transfer_N_per_g", "lltd_front_percent"):
        check(f"roll json has {key}", key in j)
    rc, out, _ = run("budget", "designs/sedan.yaml", "--format", "json")
    check("roll gradient agrees with the budget", abs(json.loads(out)["roll_gradient_deg_per_g"] - j["roll_gradient_deg_per_g"]) < 1e-9)
    check("roll stiffness distribution rear", abs(j["roll_stiffness_distribution_rear_percent"] - 100 * 800 / 2150) < 1e-9)
    # designs/sedan.yaml gives no corner springs: no spring or wheel rate distribution
    check("no spring rate distribution without springs", j["spring_rate_distribution_front_percent"] is None)
    rc, out, err = run("roll", "designs/sedan-nonlinear.yaml", "--format", "json")
    check("roll json nonlinear exits 0", rc == 0, err)
    j = json.loads(out)
    # designs/sedan-nonlinear.yaml: springs 30 and 25 N/mm, spring motion ratios 0.95 and 0.75;
    # wheel rate k MR^2
    kf, kr = 30 * 0.95 ** 2, 25 * 0.75 ** 2
    for key, want in (("spring_rate_distribution_front_percent", 100 * 30 / 55),
                      ("spring_rate_distribution_rear_percent", 100 * 25 / 55),
                      ("wheel_rate_distribution_front_percent", 100 * kf / (kf + kr)),
                      ("wheel_rate_distribution_rear_percent", 100 * kr / (kf + kr))):
        check(f"roll {key} by hand", abs(j[key] - want) < 1e-9, j.get(key))
    rc, out, _ = run("roll", "designs/sedan-nonlinear.yaml")
    check("roll text shows the wheel rate distribution",
          re.search(r"^wheel rate distribution, front +65\.82 %$", out, re.M) is not None, out)
    rc, out, _ = run("roll", "designs/sedan.yaml")
    check("roll text hides a distribution that does not exist", "spring rate" not in out and "nan" not in out, out)

def test_sweep_json():
    rc, out, err = run("sweep", "designs/sedan.yaml", "--format", "json", "--ay-max", "0.3")
    check("sweep json exits 0", rc == 0, err)
    j = json.loads(out)
    pts = j["points"]
    check("sweep 0 to 0.3 g in 0.01 g steps", len(pts) == 31 and abs(pts[-1]["ay_g"] - 0.3) < 1e-9, len(pts))
    rc, out, _ = run("budget", "designs/sedan.yaml", "--format", "json")
    b = json.loads(out)
    check("sweep at 0 g reproduces the linear budget", abs(pts[0]["K_deg_per_g"] - b["K_deg_per_g"]) < 1e-9)
    check("sweep reports the reconciliation residual", max(p["residual"] for p in pts) < 1e-6)
    rc, out, err = run("sweep", "designs/sedan-nonlinear.yaml", "--format", "json")
    j = json.loads(out)
    check("Magic-Formula sweep finds the limit and the axle", j["summary"]["stop"] == "saturation"
          and j["summary"]["limiting_axle"] in ("front", "rear")
          and j["summary"]["limit_behaviour"] in ("plough", "spin"), j["summary"])
    for test in ("constant-radius", "constant-speed", "constant-steer"):
        rc, out, err = run("sweep", "designs/sedan.yaml", "--test", test, "--format", "csv", "--ay-max", "0.2")
        check(f"sweep --test {test}", rc == 0 and out.count("\n") > 5, err)
    rc, _, err = run("sweep", "designs/sedan.yaml", "--test", "figure-eight")
    check("sweep with an unknown test: exit 2", rc == 2, err)

def test_oncentre_json():
    rc, out, err = run("oncentre", "designs/sedan.yaml", "--format", "json")
    check("oncentre json exits 0", rc == 0, err)
    j = json.loads(out)
    q = j["quasi_static"]
    for key in ("steering_sensitivity_g_per_100deg", "torque_gradient_0g_Nm_per_g",
                "torque_gradient_0_1g_Nm_per_g", "torque_at_0_1g_Nm", "steering_stiffness_Nm_per_deg",
                "yaw_rate_gain_deg_per_s_per_deg", "minimum_steering_sensitivity_g_per_100deg"):
        check(f"oncentre has {key}", key in q and q[key] is not None)
    for key in ("torque_deadband_deg", "lateral_acceleration_deadband_g", "steering_hysteresis_deg", "torque_at_0g_Nm"):
        check(f"oncentre weave has {key}", key in j["weave"])
    # PHYSICS.md 7.3: the torque gradient falls as the assist builds.
    check("torque gradient at 0 g above that at 0.1 g", q["torque_gradient_0g_Nm_per_g"] > q["torque_gradient_0_1g_Nm_per_g"])
    rc, out, _ = run("steering", "designs/sedan.yaml", "--format", "json")
    check("steering json exits 0", rc == 0)
    # One definition of the 0 g torque gradient: the two commands print the same number, and
    # it is the hand value F_f (p + t_c)/arm/(1/r_p + A_p P'(0)) with P'(0) = 0.025 MPa/(N*m)
    # (tests/unit/test_steering.c): 26.5924 N*m/g.
    s = json.loads(out)
    for d in ("designs/sedan.yaml", "designs/sedan-nonlinear.yaml"):
        _, o1, _ = run("steering", d, "--format", "json")
        _, o2, _ = run("oncentre", d, "--format", "json")
        g1 = json.loads(o1)["torque_gradient_0g_Nm_per_g"]
        g2 = json.loads(o2)["quasi_static"]["torque_gradient_0g_Nm_per_g"]
        check(f"{d}: steering and oncentre give one 0 g torque gradient ({g1} vs {g2})", g1 == g2)
    r = 0.048 / (2 * 3.141592653589793)
    hand = 1600 * 1.75 / 2.772 * 0.048 / (15.5 * r) / (1 / r + 804e-6 * 0.025e6) * 9.80665
    check(f"sedan 0 g torque gradient by hand ({s['torque_gradient_0g_Nm_per_g']} vs {hand:.6g})",
          abs(s["torque_gradient_0g_Nm_per_g"] - hand) < 1e-6 * hand)

def test_oncentre_work_bound():
    # A yaw inertia of 0.5 kg*m^2 makes the weave stiff (fuzz_physics): it stops at its capped
    # evaluation budget, 20000 + 20 x 3 cycles x 360 samples + 3 cycles x 5 s x 10000 1/s = 191600
    # (docs/oncentre.md "Bounds"), with exit status 3, after the warning about the inertia.
    text = open(os.path.join(ROOT, "designs/sedan.yaml"), encoding="utf-8").read()
    text = re.sub(r"(?m)^  yaw_inertia: .*$", "  yaw_inertia: 0.5 kg*m^2", text)
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "stiff.yaml")
        open(path, "w", encoding="utf-8").write(text)
        rc, out, err = run("oncentre", path)
        lines = err.splitlines()
        check("stiff weave exits 3", rc == 3, err)
        check("stiff weave: the inertia is warned about", len(lines) == 2 and lines[0].endswith(
              ": warning: vehicle.yaw_inertia: 0.5 kg*m^2 is outside the range seen on production "
              "vehicles (200..12000 kg*m^2)"), err)
        check("stiff weave message", len(lines) == 2 and
              lines[1].startswith(path + ": error: weave integration stopped at t = ") and
              lines[1].endswith(" s of 15 s: it needs more than 191600 evaluations (its dynamics "
                                "are too fast for the weave: check the steering's frictions and "
                                "stiffnesses and the vehicle's inertia)"), err)
        check("stiff weave prints no result", out == "")

def wait_for_progress(p, pattern):
    """Read @p p's stderr progress until a line matches: the run has done some work, so a
    SIGINT now tests an interruption mid-run, however slow the machine (or valgrind)."""
    seen = ""
    while True:
        line = p.stderr.readline()  # text mode: a '\r' ends a line too
        seen += line
        if not line or re.search(pattern, line):
            return seen

def test_optimise():
    rc, out, err = run("check-spec", "specs/sedan-targets.yaml")
    check("check-spec on the bundled spec", rc == 0 and "ok" in out, err)
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "opt.yaml")
        rc, out, err = run("optimise", "specs/sedan-targets.yaml", "--format", "json", "-o", path)
        check("optimise the bundled spec: exit 0", rc == 0, err)
        j = json.loads(out)
        check("optimise: every target met", j["status"] == "met" and all(t["met"] for t in j["targets"]))
        check("optimise: within 50 iterations", j["iterations"] <= 50, j["iterations"])
        check("optimise: bounds respected", all(f["lower"] - 1e-9 <= f["optimum"] <= f["upper"] + 1e-9 for f in j["free"]))
        rc, out2, err = run("budget", path, "--format", "json")
        check("the optimised design is a valid design", rc == 0, err)
        k = [t for t in j["targets"] if t["metric"] == "K_deg_per_g"][0]
        # The values are written to the digits that move no target by more than 1 % of its
        # tolerance (docs/optimise.md): K's is 0.1 deg/g.
        check("the optimised design has the achieved K",
              rc == 0 and abs(json.loads(out2)["K_deg_per_g"] - k["achieved"]) <= 1e-3 + 1e-9)
        check("the optimised design says what changed", open(path).read().startswith("# Optimised by kcsteer optimise"))
        rc1, o1, _ = run("optimise", "specs/sedan-targets.yaml", "--starts", "6", "--jobs", "1", "--format", "json")
        rc2, o2, _ = run("optimise", "specs/sedan-targets.yaml", "--starts", "6", "--jobs", "2", "--format", "json")
        check("optimise --jobs 1 and --jobs 2 give identical results", rc1 == 0 and rc2 == 0 and o1 == o2)
        check("multi-start reports its local optima", rc1 == 0 and len(json.loads(o1)["local_optima"]) >= 1)
        j1 = json.loads(o1) if rc1 == 0 else {}
        # Six starts: all solved (the default is min(N, 8 + N/100)); speeds and on-centre
        # metrics are beyond the batch path, so each start is evaluated on its own.
        check("multi-start: screened and solved counts, scalar screening",
              (j1.get("starts"), j1.get("starts_solved"), j1.get("screening")) == (6, 6, "scalar"), o1[:300])
        rc, o3, err = run("optimise", "specs/sedan-targets.yaml", "--starts", "1000")
        check("--starts 1000: 1000 screened, Ipopt from 8 + 1000/100 = 18",
              rc == 0 and "Multi-start: 1000 starts screened (scalar evaluation), Ipopt run from 18, " in o3, err)
        rc, _, err = run("optimise", "specs/sedan-targets.yaml", "--solve", "3")
        check("--solve without --starts: exit 2, exact message",
              rc == 2 and err.startswith("kcsteer optimise: --solve needs --starts N with N > 1\n"), err)
        lin = os.path.join(d, "linear.yaml")
        with open(lin, "w") as f:
            f.write("design: %s\nfree:\n  front.roll_steer: {min: 0 %%, max: 20 %%}\n"
                    "  rear.lateral_force_steer: {min: -0.1 deg/kN, max: 0.1 deg/kN}\n"
                    "targets:\n  - {metric: K_deg_per_g, value: 2.8, tolerance: 0.05}\n"
                    % os.path.join(ROOT, "designs", "sedan.yaml"))
        rc1, o1, err = run("optimise", lin, "--starts", "300", "--solve", "5", "--format", "json")
        rc2, o2, _ = run("optimise", lin, "--starts", "300", "--solve", "5", "--jobs", "2", "--format", "json")
        j1 = json.loads(o1) if rc1 == 0 else {}
        check("a budget-only spec is screened through the batch path, --solve honoured",
              (j1.get("starts"), j1.get("starts_solved"), j1.get("screening")) == (300, 5, "batch"), err)
        check("batch-screened multi-start: --jobs 1 and 2 identical", rc2 == 0 and o1 == o2)
        import signal, time
        partial = os.path.join(d, "partial.yaml")
        p = subprocess.Popen(kcs_command(KCS, "optimise", "specs/sedan-targets.yaml", "--starts", "500", "--solve", "500",
                                         "--jobs", "2", "-o", partial, "--progress"),
                             cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        seen = wait_for_progress(p, r"optimise: start [1-9][0-9]*/500 finished, [1-9]")
        p.send_signal(signal.SIGINT)
        out_i, err_i = p.communicate(timeout=120)
        err_i = seen + err_i
        check("optimise interrupted: exit 130, marked partial, no design written",
              p.returncode == 130 and "PARTIAL" in out_i and not os.path.exists(partial)
              and "starts clean" in err_i, (p.returncode, err_i[-300:]))
        bad = os.path.join(d, "bad.yaml")
        rc, out, err = run("optimise", "specs/sedan-infeasible.yaml", "-o", bad)
        check("infeasible spec: exit 3, the compromise written and marked",
              rc == 3 and os.path.exists(bad) and "does NOT meet every target" in open(bad).read(), err)
        check("infeasible spec: the conflict is reported", "cannot all be met" in out and "short" in out, out[-400:])

def test_csv():
    rc, out, _ = run("budget", "designs/sedan.yaml", "--format", "csv")
    lines = out.splitlines()
    check("budget csv header", lines[0] == "quantity,front,rear,unit")
    check("budget csv rows", all(len(l.split(",")) == 4 for l in lines), lines[:3])

def test_usage_and_status():
    rc, _, err = run("budget")
    check("missing file: exit 2", rc == 2 and "missing design file" in err, err)
    rc, _, err = run("trim", "designs/sedan.yaml", "--ay", "0.3")
    check("trim without speed: exit 2", rc == 2 and "missing --speed" in err, err)
    rc, _, err = run("trim", "designs/sedan.yaml", "--speed", "20m/s", "--ay", "0.3", "--radius", "100")
    check("trim with two inputs: exit 2", rc == 2, err)
    rc, _, err = run("budget", "designs/sedan.yaml", "--ay", "0.3kg")
    check("wrong unit on the command line: exit 2", rc == 2 and "wrong unit" in err, err)
    rc, _, err = run("budget", "designs/sedan.yaml", "--format", "xml")
    check("unknown format: exit 2", rc == 2, err)
    rc, _, err = run("frobnicate")
    check("unknown command: exit 2", rc == 2, err)
    rc, out, _ = run("--help")
    check("--help lists the commands", rc == 0 and "budget" in out and "dynamics" in out)
    for cmd in ("check", "budget", "trim", "dynamics", "response", "schema", "roll"):
        rc, out, _ = run(cmd, "--help")
        check(f"{cmd} --help", rc == 0 and out.startswith("usage: kcsteer " + cmd))
    rc, _, err = run("budget", "designs/does-not-exist.yaml")
    check("missing design: exit 1 with a message", rc == 1 and "cannot open" in err, err)

def test_output_files():
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "b.json")
        rc, out, _ = run("budget", "designs/sedan.yaml", "--format", "json", "-o", path)
        check("-o writes the file, nothing on stdout", rc == 0 and out == "" and json.load(open(path))["K_deg_per_g"] > 0)
        check("-o leaves no temporary file", os.listdir(d) == ["b.json"], os.listdir(d))
        mask = os.umask(0o022); os.umask(mask)  # the test runner's umask, inherited by kcsteer
        mode = os.stat(path).st_mode & 0o777
        check("-o file mode is 0666 less the umask, not mkstemp's 0600", mode == 0o666 & ~mask, oct(mode))
        rc, _, err = run("budget", "designs/sedan.yaml", "-o", os.path.join(d, "missing-dir", "x.txt"))
        check("unwritable output: exit 4", rc == 4 and "cannot write" in err, err)
        rc, _, err = run("budget", "designs/sedan.yaml", "-o", os.path.join(d, "b.json"), "--ay", "9")
        check("failed run keeps the previous output intact", rc == 3 and json.load(open(path))["reference_ay_g"] == 0, err)
    if os.path.exists("/dev/full"):
        rc, _, err = run("budget", "designs/sedan.yaml", "-o", "/dev/full")
        check("-o on a full disk (/dev/full): exit 4", rc == 4 and "No space left" in err, err)
        check("/dev/full is still a device", not os.path.isfile("/dev/full"))
    if os.path.exists("/dev/null"):
        rc, _, err = run("roll", "designs/sedan.yaml", "-o", "/dev/null")
        check("-o /dev/null writes in place and leaves the device", rc == 0 and not os.path.isfile("/dev/null"), err)
        cmd = shlex.join(kcs_command(KCS, "budget", "designs/sedan.yaml")) + " > /dev/full"
        p = subprocess.run(cmd, shell=True, cwd=ROOT, capture_output=True, text=True)
        check("full disk on stdout: exit 4", p.returncode == 4, p.stderr)

def test_explore():
    import signal
    import time
    with tempfile.TemporaryDirectory() as d:
        a, b, sa, sb = (os.path.join(d, n) for n in ("a.csv", "b.csv", "a.json", "b.json"))
        base = ("explore", "specs/sedan-targets.yaml", "--samples", "3000", "--seed", "5")
        rc1, _, err1 = run(*base, "--jobs", "1", "-o", a, "--summary", sa)
        rc2, _, err2 = run(*base, "--jobs", "2", "-o", b, "--summary", sb)
        check("explore exits 0", rc1 == 0 and rc2 == 0, err1 + err2)
        check("explore: --jobs 1 and --jobs 2 give identical rows", open(a, "rb").read() == open(b, "rb").read())
        check("explore: identical summaries", open(sa, "rb").read() == open(sb, "rb").read())
        lines = open(a).read().splitlines()
        check("explore: header and 3000 rows", lines[0].startswith("sample,front.roll_steer") and len(lines) == 3001)
        j = json.load(open(sa))
        t = {x["metric"]: x for x in j["targets"]}
        check("explore: summary not partial", j["partial"] is False and j["done"] == 3000)
        check("explore: torque gradient target always met", t["torque_gradient_0g_Nm_per_g"]["probability"] == 1.0)
        k = t["K_deg_per_g"]
        check("explore: percentiles ordered", k["min"] <= k["P1"] <= k["P5"] <= k["P50"] <= k["P95"] <= k["P99"] <= k["max"], k)
        check("explore: histogram counts sum", sum(k["histogram"]["counts"]) == k["count"])
        rc, out, _ = run("explore", "specs/sedan-targets.yaml", "--samples", "10", "--method", "grid", "--format", "json")
        rows = [json.loads(l) for l in out.splitlines()]
        check("explore grid: 2^11 samples, JSON lines", rc == 0 and rows[0]["explore"]["samples"] == 2048 and len(rows) == 2049)
        rc, _, err = run("explore", "specs/sedan-targets.yaml", "--method", "halton")
        check("explore: unknown method is a usage error", rc == 2, err)
        # A real SIGINT: the rows done so far, marked partial, a valid prefix, exit 130.
        out = os.path.join(d, "p.csv")
        p = subprocess.Popen(kcs_command(KCS, "explore", "specs/sedan-targets.yaml", "--samples", "10000000",
                                         "--jobs", "2", "-o", out, "--summary", sa, "--progress"),
                             cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        seen = wait_for_progress(p, r"explore: [1-9][0-9]*/")
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=120)
        err = seen + err
        check("explore SIGINT: exit 130", p.returncode == 130, err)
        lines = open(out).read().splitlines()
        # Rows are streamed as they are merged, so the marker is the last line.
        check("explore SIGINT: partial marker", lines[-1].startswith("# PARTIAL: interrupted after "), lines[-1:])
        n = int(lines[-1].split()[4])
        idx = [int(l.split(",")[0]) for l in lines[1:-1]]
        check("explore SIGINT: rows are the prefix 0..K-1", idx == list(range(n)) and n > 0, (n, len(idx)))
        check("explore SIGINT: summary partial", json.load(open(sa))["partial"] is True)
        check("explore SIGINT: no temporary files left", sorted(os.listdir(d)) == ["a.csv", "a.json", "b.csv", "b.json", "p.csv"], os.listdir(d))

def sedan_variant(d, name, old, new):
    """A copy of designs/sedan.yaml in directory d with the line fragment old replaced."""
    text = open(os.path.join(ROOT, "designs", "sedan.yaml")).read()
    assert text.count(old) == 1, old
    path = os.path.join(d, name)
    with open(path, "w") as f:
        f.write(text.replace(old, new))
    return path

def budget_k(path):
    rc, out, err = run("budget", path, "--format", "json")
    if rc != 0:
        raise RuntimeError(err)
    return json.loads(out)

def test_sensitivity():
    rc, out, err = run("sensitivity", "designs/sedan.yaml", "--format", "json", "--metric", "K_deg_per_g",
                       "--metric", "Df_deg_per_g")
    check("sensitivity json exits 0", rc == 0, err)
    j = json.loads(out)
    check("sensitivity: spec null, 10 % swing", j["spec"] is None and j["swing_fraction"] == 0.1)
    check("sensitivity: the two metrics asked for", [m["name"] for m in j["metrics"]] == ["K_deg_per_g", "Df_deg_per_g"])
    k = j["metrics"][0]
    rows = {r["parameter"]: r for r in k["tornado"]}
    params = {p["path"]: p for p in j["parameters"]}
    swings = [abs(r["swing"]) for r in k["tornado"] if r["swing"] is not None]
    check("sensitivity: tornado order, largest |swing| first", swings == sorted(swings, reverse=True))
    check("sensitivity: yaw inertia is inert for steady metrics", "vehicle.yaw_inertia" in j["inert"]
          and "vehicle.yaw_inertia" not in rows)
    check("sensitivity: derived roll gradient is not set", "roll.gradient" in j["not_set"])
    # Finite differences done here: a copy of the design with one value changed, run through
    # `kcsteer budget`, K differenced. Steps differ from the command's (5e-3 of the value).
    cases = [("front.roll_steer", "roll_steer: 4 %", "roll_steer: {} %", 4.0, 0.01, "deg/g per 1"),
             ("vehicle.mass", "mass: 1600 kg", "mass: {} kg", 1600.0, 1.0, "deg/g per kg"),
             ("steering.torsion_bar_stiffness", "torsion_bar_stiffness: 1.5 N*m/deg",
              "torsion_bar_stiffness: {} N*m/deg", 1.5, 1.0, "deg/g per N*m/deg")]
    with tempfile.TemporaryDirectory() as d:
        for path, old, fmt, value, scale, unit in cases:
            h = 5e-3 * value
            hi = budget_k(sedan_variant(d, "hi.yaml", old, fmt.format(repr(value + h))))
            lo = budget_k(sedan_variant(d, "lo.yaml", old, fmt.format(repr(value - h))))
            deriv = (hi["K_deg_per_g"] - lo["K_deg_per_g"]) / (2 * h * scale)
            r = rows.get(path)
            check(f"sensitivity: dK/d({path}) = finite difference of kcsteer budget",
                  r is not None and abs(r["derivative"] - deriv) <= 1e-4 * abs(deriv), (r, deriv))
            check(f"sensitivity: dK/d({path}) unit", r is not None and r["derivative_unit"] == unit, r)
            dfd = (hi["Df_deg_per_g"] - lo["Df_deg_per_g"]) / (2 * h * scale)
            rdf = {x["parameter"]: x for x in j["metrics"][1]["tornado"]}[path]
            check(f"sensitivity: dDf/d({path})", abs(rdf["derivative"] - dfd) <= 1e-4 * abs(dfd), (rdf, dfd))
            base = budget_k(os.path.join(ROOT, "designs", "sedan.yaml"))["K_deg_per_g"]
            el = deriv * value * scale / base
            check(f"sensitivity: elasticity of K to {path}", abs(r["elasticity"] - el) <= 1e-4 * abs(el), (r, el))
            # The swing: K at value -+ 10 %, evaluated here.
            khi = budget_k(sedan_variant(d, "hi.yaml", old, fmt.format(repr(value * 1.1))))["K_deg_per_g"]
            klo = budget_k(sedan_variant(d, "lo.yaml", old, fmt.format(repr(value * 0.9))))["K_deg_per_g"]
            check(f"sensitivity: swing of K over {path} -+ 10 %", abs(r["swing"] - (khi - klo)) <= 1e-9, (r, khi - klo))
            check(f"sensitivity: range of {path}", abs(params[path]["lo"] - 0.9 * value * scale) < 1e-12 * value * scale
                  and params[path]["range_source"] == "fraction", params[path])
    # A spec: only its free parameters, over their bounds.
    rc, out, err = run("sensitivity", "specs/sedan-tolerance.yaml", "--format", "json", "--metric", "K_deg_per_g")
    j = json.loads(out)
    check("sensitivity of a spec: exit 0, the spec named", rc == 0 and j["spec"] == "specs/sedan-tolerance.yaml", err)
    check("sensitivity of a spec: its 8 free parameters only",
          sorted(p["path"] for p in j["parameters"]) == sorted([
              "front.roll_steer", "rear.roll_steer", "front.roll_camber", "rear.roll_camber",
              "front.lateral_force_steer", "rear.lateral_force_steer", "front.aligning_torque_steer",
              "rear.aligning_torque_steer"]) and all(p["range_source"] == "spec" for p in j["parameters"]))
    p = {x["path"]: x for x in j["parameters"]}["front.roll_steer"]
    check("sensitivity of a spec: bounds 3 % to 5 %", abs(p["lo"] - 0.03) < 1e-12 and abs(p["hi"] - 0.05) < 1e-12, p)
    rc, out, err = run("sensitivity", "designs/sedan.yaml", "--format", "csv", "--metric", "K_deg_per_g")
    lines = out.splitlines()
    check("sensitivity csv header", rc == 0 and lines[0].startswith("metric,metric_unit,parameter,parameter_unit,value,lo,hi"), lines[:1])
    check("sensitivity csv: 15 fields a row", all(len(l.split(",")) == 15 for l in lines), lines[:3])
    rc, out, err = run("sensitivity", "designs/sedan.yaml", "--metric", "K_deg_per_g", "--swing", "20")
    rc2, out2, _ = run("sensitivity", "designs/sedan.yaml", "--metric", "K_deg_per_g", "--swing", "20%")
    check("sensitivity: --swing 20 and --swing 20% are the same", rc2 == 0 and out2 == out)
    check("sensitivity text: units and the swing", rc == 0 and "deg/g per deg/kN" in out and "-+ 20 %" in out, err)
    rc, out, _ = run("sensitivity", "--help")
    check("sensitivity --help teaches elasticity", rc == 0 and out.startswith("usage: kcsteer sensitivity")
          and "elasticity" in out and "default unit" in out)

def test_compare():
    rc, out, err = run("compare", "designs/sedan.yaml", "designs/sedan.yaml", "--format", "json")
    check("compare json exits 0", rc == 0, err)
    j = json.loads(out)
    budget_rows = ["tyre", "load_transfer", "roll_steer", "roll_camber", "lateral_force_steer",
                   "lateral_force_camber", "aligning_torque_shift", "aligning_torque_steer",
                   "aligning_torque_camber", "steering_compliance"]
    names = [r["name"] for r in j["rows"]]
    check("compare rows: front and rear budget rows, Df, Dr, K, then metrics",
          names[:23] == [f"front.{n}" for n in budget_rows] + [f"rear.{n}" for n in budget_rows] + ["Df", "Dr", "K"]
          and "K_deg_per_g" in names[23:] and "torque_gradient_0g_Nm_per_g" in names[23:], names[:25])
    bad = [r["name"] for r in j["rows"] if
           not all(d == 0 for d in r["differences"]) and not (r["values"][0] is None and r["differences"] == [None, None])]
    check("compare of a design with itself: every difference zero (or n/a with the value)", bad == [] and len(j["rows"]) > 40, bad)
    crit = [r for r in j["rows"] if r["name"] == "critical_speed_mps"][0]
    check("compare: a metric that does not exist is null", crit["values"] == [None, None] and crit["differences"] == [None, None])
    # One known change: front roll steer 4 % -> 5 %. The roll-steer row is eps_f Kp, so
    # front.roll_steer, Df and K move by 0.01 Kp; Kp by hand from the design's numbers:
    # Kp = m h1 / (Kf + Kr - m g h1), h1 = h - (hf + (hr - hf) a / L).
    m, a, L, h, hf, hr = 1600.0, 1.05, 2.775, 0.55, 0.070, 0.110
    kf, kr = 1350.0 * 180 / math.pi, 800.0 * 180 / math.pi
    h1 = h - (hf + (hr - hf) * a / L)
    kp = m * h1 / (kf + kr - m * 9.80665 * h1) * 9.80665 * 180 / math.pi
    with tempfile.TemporaryDirectory() as d:
        b = sedan_variant(d, "b.yaml", "roll_steer: 4 %", "roll_steer: 5 %")
        rc, out, err = run("compare", "designs/sedan.yaml", b, "--format", "json")
        check("compare with a changed copy exits 0", rc == 0, err)
        rows = {r["name"]: r for r in json.loads(out)["rows"]}
        changed = sorted(n for n in rows if n.split(".")[0] in ("front", "rear") or n in ("Df", "Dr", "K")
                         if rows[n]["differences"][1] != 0)
        check("compare: exactly front.roll_steer, Df and K change in the budget", changed == ["Df", "K", "front.roll_steer"], changed)
        for n in ("front.roll_steer", "Df", "K", "K_deg_per_g"):
            check(f"compare: {n} moves by 0.01 Kp", abs(rows[n]["differences"][1] - 0.01 * kp) < 1e-9, (rows[n], 0.01 * kp))
        check("compare: differences are B - A", abs(rows["K"]["values"][1] - rows["K"]["values"][0] - rows["K"]["differences"][1]) < 1e-10)
        high = sedan_variant(d, "high.yaml", "cg_height: 0.55 m", "cg_height: 0.66 m")
        rc, out, err = run("compare", "designs/sedan.yaml", high, "--ay", "1.1")
        check("compare: a budget that fails names the file, exit 3", rc == 3 and out == ""
              and err.startswith(high + ": error: the inner rear wheel is unloaded at 1.100 g")
              and "note: in vehicle 2 of the comparison" in err, (rc, err))
        rc, out, _ = run("compare", "designs/sedan.yaml", b, "--format", "md")
        check("compare md: a table with the roll steer row", rc == 0 and "| quantity | unit | A | B | d B-A |" in out
              and "| front.roll_steer | deg/g |" in out)
        rc, out, _ = run("compare", "designs/sedan.yaml", b, "--format", "csv")
        lines = out.splitlines()
        check("compare csv: header and one line a row", rc == 0 and lines[0].startswith("quantity,unit,designs/sedan.yaml,")
              and len(lines) == 1 + len(rows) and all(len(l.split(",")) == 5 for l in lines), lines[:2])
    rc, out, _ = run("compare", "designs/sedan.yaml", "designs/buick-1949.yaml")
    check("compare text: n/a for on-centre metrics of a design without steering", rc == 0 and "n/a" in out
          and "d B-A" in out)
    rc, out, _ = run("compare", "--help")
    check("compare --help", rc == 0 and out.startswith("usage: kcsteer compare"))

def test_sensitivity_compare_usage():
    try_s = "Try 'kcsteer sensitivity --help'.\n"
    try_c = "Try 'kcsteer compare --help'.\n"
    cases = [
        (("compare", "designs/sedan.yaml"), 2, "kcsteer compare: needs at least two design files (got one)\n" + try_c),
        (("compare",), 2, "kcsteer compare: missing design files (at least two)\n" + try_c),
        (("compare", "designs/sedan.yaml", "designs/sedan.yaml", "--format", "xml"), 2,
         "kcsteer compare: unknown format 'xml' (text, json, csv or md)\n" + try_c),
        (("compare", "designs/sedan.yaml", "designs/sedan.yaml", "--bogus"), 2,
         "kcsteer compare: unknown option '--bogus'\n" + try_c),
        (("compare", "designs/sedan.yaml", "designs/nope.yaml"), 1,
         "designs/nope.yaml: error: cannot open: No such file or directory\n"),
        (("sensitivity",), 2, "kcsteer sensitivity: missing design or spec file\n" + try_s),
        (("sensitivity", "designs/sedan.yaml", "--metric", "K_deg_per"), 2,
         "kcsteer sensitivity: unknown metric 'K_deg_per'; did you mean 'K_deg_per_g'?\n" + try_s),
        (("sensitivity", "designs/sedan.yaml", "--swing", "0"), 2,
         "kcsteer sensitivity: --swing must be > 0 and <= 1000 (per cent)\n" + try_s),
        (("sensitivity", "designs/nope.yaml"), 1, "designs/nope.yaml: error: cannot open: No such file or directory\n"),
        (("sensitivity", "specs/nope.yaml"), 1, "specs/nope.yaml: error: cannot open: No such file or directory\n"),
    ]
    for args, want_rc, want_err in cases:
        rc, out, err = run(*args)
        check(f"usage: kcsteer {' '.join(args)} -> exit {want_rc}", rc == want_rc and err == want_err and out == "",
              (rc, err))

tap.run_tests(test_sensitivity, test_compare, test_sensitivity_compare_usage, test_explore, test_budget_json, test_budget_ay, test_roll_json, test_sweep_json, test_oncentre_json, test_oncentre_work_bound, test_optimise, test_trim_json, test_dynamics_json, test_response_json,
              test_csv, test_usage_and_status, test_output_files)

tap.emit(max_lines=10)
