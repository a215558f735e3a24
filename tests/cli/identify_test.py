#!/usr/bin/env python3
"""`kcsteer identify` end to end (TAP).

usage: identify_test.py KCSTEER SOURCE_ROOT

Test files are generated here from the linear 2-DOF model with known parameters (identify_gen.py,
independent of kcsteer's code) and seeded noise; the expected numbers are the generating
parameters or closed forms written below. Also runs tests/data/bad-identify/*.csv: exit status 1
and stderr byte-for-byte equal to the .err beside it.
"""
import json
import math
import os
import shlex
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import identify_gen as gen  # noqa: E402
import tap
from tap import check

G = gen.G
DEG = gen.DEG
DEG_PER_G = 1.0 / DEG * G  # rad/(m/s^2) -> deg/g

EXE = ROOT = TMP = None


def ok(cond, name, *diag):
    check(name, cond, "\n".join(str(d) for d in diag))


def run(*args, cwd=None):
    cmd = shlex.split(os.environ.get("KCS_WRAP", "")) + [EXE, *args]
    return subprocess.run(cmd, cwd=cwd or ROOT, stdin=subprocess.DEVNULL, capture_output=True,
                          timeout=120)


def identify(text, *extra, name="t.csv"):
    path = os.path.join(TMP, name)
    with open(path, "w") as f:
        f.write(text)
    r = run("identify", path, "--format", "json", *extra)
    if r.returncode != 0:
        return None, r.stderr.decode()
    return json.loads(r.stdout), ""


NOISE_FREE = dict(swa_deg=0, yaw_deg_s=0, ay_g=0, speed_kmh=0, beta_deg=0)


def test_exact_methods():
    """Noise-free data: every method returns the generating K (and Dr) to the CSV's 5 digits.

    The files round angles to 1e-5 deg; over a 0.3 g window that moves a slope by far less than
    1e-3 deg/g, the tolerance used.
    """
    truth_k = gen.SEDAN["K"] * DEG_PER_G
    truth_dr = gen.SEDAN["Dr"] * DEG_PER_G
    for method in ("constant_speed", "constant_radius", "constant_steer"):
        text, _ = gen.generate(method, 1, noise=NOISE_FREE)
        j, err = identify(text)
        if j is None:
            ok(False, "noise-free %s identifies" % method, err)
            continue
        ok(abs(j["K_deg_per_g"] - truth_k) < 1e-3, "noise-free %s: K = %.4f deg/g" % (method, truth_k),
           "got %r" % j["K_deg_per_g"])
        ok(abs(j["Dr_deg_per_g"] - truth_dr) < 1e-3,
           "noise-free %s: Dr = %.4f deg/g (sideslip with the b/U^2 term)" % (method, truth_dr),
           "got %r" % j["Dr_deg_per_g"])
        ok(abs(j["Df_deg_per_g"] - (truth_k + truth_dr)) < 2e-3,
           "noise-free %s: Df = K + Dr" % method, "got %r" % j["Df_deg_per_g"])
        if method == "constant_speed":
            # d(delta_sw)/d(ay) = N (57.3 g L / U^2 + K), steering sensitivity = 100 / that
            u = 80 / 3.6
            s = gen.SEDAN["N"] * (gen.SEDAN["L"] / u ** 2 * DEG_PER_G + truth_k)
            ok(abs(j["swa_gradient_deg_per_g"] - s) < 1e-2,
               "constant speed: SWA gradient N (57.3 g L/U^2 + K) = %.3f deg/g" % s,
               "got %r" % j["swa_gradient_deg_per_g"])
            ok(abs(j["steering_sensitivity_g_per_100deg"] - 100 / s) < 1e-4,
               "constant speed: steering sensitivity 100/S = %.4f g/100deg" % (100 / s),
               "got %r" % j["steering_sensitivity_g_per_100deg"])
            ok(j["linear_range_g"] is None, "a linear model is linear to the end of the data",
               "got %r" % j["linear_range_g"])
        if method == "constant_radius":
            # constant radius: d(delta_sw)/d(ay) = N K
            ok(abs(j["swa_gradient_deg_per_g"] - gen.SEDAN["N"] * truth_k) < 1e-2,
               "constant radius: SWA gradient N K", "got %r" % j["swa_gradient_deg_per_g"])


def test_low_speed_sideslip():
    """At 40 km/h g b/U^2 is 57.3 * 9.81 * 1.70 / 11.1^2 = 7.75 deg/g: leaving it out would put
    Dr 7.75 deg/g off; with it Dr comes back to 1e-3."""
    text, _ = gen.generate("constant_speed", 2, noise=NOISE_FREE, u=40 / 3.6, swa_max_deg=100)
    j, err = identify(text)
    term = G * gen.SEDAN["b"] / (40 / 3.6) ** 2 / DEG
    truth = gen.SEDAN["Dr"] * DEG_PER_G
    ok(j is not None and abs(j["Dr_deg_per_g"] - truth) < 1e-3 and term > 7,
       "40 km/h: Dr = %.3f deg/g, the g b/U^2 term (%.2f deg/g) included" % (truth, term),
       err or "got %r" % j["Dr_deg_per_g"])


def test_roll_accelerometer():
    """A body-fixed accelerometer reads A cos(phi) + g sin(phi), phi = 4 deg/g * A: 7 % high at
    low ay. K is fitted against U r, so it is unchanged (to 1e-3 deg/g)."""
    text, _ = gen.generate("constant_speed", 3, noise=NOISE_FREE)
    lines = text.splitlines()
    hdr = next(i for i, l in enumerate(lines) if l.startswith("time_s"))
    out = lines[:hdr + 1]
    for l in lines[hdr + 1:]:
        c = l.split(",")
        a = float(c[4]) * G
        phi = 4 * DEG * a / G
        c[4] = "%.5f" % ((a * math.cos(phi) + G * math.sin(phi)) / G)
        out.append(",".join(c))
    j, err = identify("\n".join(out) + "\n")
    ok(j is not None and abs(j["K_deg_per_g"] - gen.SEDAN["K"] * DEG_PER_G) < 1e-3,
       "a roll-contaminated accelerometer does not change K", err or j["K_deg_per_g"])


def test_extra_columns():
    """Columns that are not channels are ignored, also those that start like one
    (steering_wheel_angle_rate_deg_s, speed_limit_kmh): K is the generating K, and a ratio
    written 1.52e1 is a plain number."""
    text, _ = gen.generate("constant_speed", 6, noise=NOISE_FREE)
    lines = text.splitlines()
    hdr = next(i for i, l in enumerate(lines) if l.startswith("time_s"))
    lines = [l.replace("# steering_ratio: 15.2", "# steering_ratio: 1.52e1") for l in lines[:hdr]] + \
        [lines[hdr] + ",steering_wheel_angle_rate_deg_s,speed_limit_kmh,roll_angle_deg"] + \
        [l + ",1.0,100,0.5" for l in lines[hdr + 1:]]
    j, err = identify("\n".join(lines) + "\n")
    ok(j is not None and abs(j["K_deg_per_g"] - gen.SEDAN["K"] * DEG_PER_G) < 1e-3,
       "extra columns are ignored; a ratio in exponent form is a number", err)


def test_no_nan_printed():
    """A constant-steer test without a ratio or a sideslip channel has quantities that do not
    exist: text says why ('-'), JSON has null, CSV an empty cell; never nan or inf."""
    text, _ = gen.generate("constant_steer", 7, sideslip=False)
    text = "".join(l for l in text.splitlines(True) if not l.startswith("# steering_ratio"))
    path = os.path.join(TMP, "steer.csv")
    with open(path, "w") as f:
        f.write(text)
    outs = [run("identify", path, "--format", fmt) for fmt in ("text", "json", "csv")]
    bad = [o.stdout.decode() for o in outs
           if o.returncode != 0 or any(w in o.stdout.decode().lower() for w in ("nan", "inf"))]
    j = json.loads(outs[1].stdout) if outs[1].returncode == 0 else {}
    ok(not bad and j.get("Dr_deg_per_g", 0) is None and j.get("steering_ratio", 0) is None
       and j.get("steering_sensitivity_g_per_100deg", 0) is None,
       "constant steer without ratio or sideslip: no nan or inf in text, JSON or CSV", *bad)


def test_coverage():
    """200 seeded noise draws of a constant-speed ramp steer: the 95 % interval of K holds the
    generating K in at least 95 % of them (the issue's criterion)."""
    truth = gen.SEDAN["K"] * DEG_PER_G
    hits = dr_hits = 0
    n = 200
    widths = []
    for seed in range(1000, 1000 + n):
        text, _ = gen.generate("constant_speed", seed, duration=30.0)
        j, err = identify(text, name="cov.csv")
        if j is None:
            ok(False, "coverage draw %d identifies" % seed, err)
            return
        hits += abs(j["K_deg_per_g"] - truth) <= j["K_deg_per_g_ci95"]
        dr_hits += abs(j["Dr_deg_per_g"] - gen.SEDAN["Dr"] * DEG_PER_G) <= j["Dr_deg_per_g_ci95"]
        widths.append(j["K_deg_per_g_ci95"])
    ok(hits >= 0.95 * n, "K within its 95 %% interval in >= 95 %% of %d draws (%d)" % (n, hits),
       "%d of %d; mean half-width %.4f deg/g" % (hits, n, sum(widths) / n))
    ok(dr_hits >= 0.95 * n, "Dr within its 95 %% interval in >= 95 %% of %d draws (%d)" % (n, dr_hits),
       "%d of %d" % (dr_hits, n))


def test_methods_agree():
    """The three methods on the same (noisy) model agree: two independent estimates differ by
    less than 3.29 sqrt(s1^2 + s2^2) (two-sided 99.9 %), s = ci95 / 1.96 (normal approximation;
    the t quantile at these sample sizes is 1.96 to 3 digits)."""
    res = {}
    for k, method in enumerate(("constant_speed", "constant_radius", "constant_steer")):
        text, _ = gen.generate(method, 50 + k)
        j, err = identify(text, name=method + ".csv")
        if j is None:
            ok(False, "%s identifies" % method, err)
            return
        res[method] = j
    names = sorted(res)
    for i in range(len(names)):
        for k in range(i + 1, len(names)):
            a, b = res[names[i]], res[names[k]]
            tol = 3.29 * math.hypot(a["K_deg_per_g_ci95"], b["K_deg_per_g_ci95"]) / 1.96
            d = abs(a["K_deg_per_g"] - b["K_deg_per_g"])
            ok(d < tol, "%s and %s agree on K" % (names[i], names[k]),
               "difference %.4f deg/g, tolerance %.4f" % (d, tol))


def test_linear_range():
    """delta = L/R + K A + k3 A^3 with k3 = 0.1 K / A*^2: the cubic term reaches 10 % of K A at
    A* = 0.35 g. The 0.1 g fit window absorbs k3 (3/5) W^2 = 0.1 K (0.6)(0.1/0.35)^2 = 0.0049 K
    of slope, so the departure rule (residual > 10 % of K A) fires at
    A = A* sqrt(1 + 0.049) = 0.358 g; bins are 0.02 g wide (centre reported), so 0.358 +/- 0.03 g."""
    a_star = 0.35 * G
    k3 = 0.1 * gen.SEDAN["K"] / a_star ** 2
    text, _ = gen.generate("constant_speed", 4, noise=NOISE_FREE, k3=k3, swa_max_deg=90)
    j, err = identify(text, "--window", "0.1g")
    want = 0.35 * math.sqrt(1.049)
    ok(j is not None and j["linear_range_g"] is not None and abs(j["linear_range_g"] - want) < 0.03,
       "linear range where a cubic term reaches 10 %% of K ay: %.3f g" % want,
       err or "got %r" % j["linear_range_g"])


def test_correlation():
    """With --design, the least relative change is the least-norm solution: per constraint
    c = (test - model) on an axle, d_i = row_i^2 c / sum row_j^2 (the rows of `kcsteer budget`
    as the inputs). Checked to 1e-5 deg/g, and the changed rows reproduce the test."""
    text, _ = gen.generate("constant_speed", 5)
    path = os.path.join(TMP, "corr.csv")
    with open(path, "w") as f:
        f.write(text)
    r = run("identify", path, "--design", "designs/sedan.yaml", "--format", "json")
    b = run("budget", "designs/sedan.yaml", "--format", "json")
    if r.returncode != 0 or b.returncode != 0:
        ok(False, "identify --design runs", r.stderr.decode(), b.stderr.decode())
        return
    j = json.loads(r.stdout)
    bud = json.loads(b.stdout)
    c = j["correlation"]
    rows = {}
    for term in bud.get("terms", []):
        for axle in ("front", "rear"):
            v = term.get(axle + "_deg_per_g")
            if isinstance(v, (int, float)) and v != 0:
                rows["%s.%s" % (axle, term["name"])] = v
    if not rows:
        ok(False, "budget JSON has per-axle rows", sorted(bud)[:20])
        return
    got = {x["row"]: x["change_deg_per_g"] for x in c["rows"]}
    worst = 0.0
    for axle, test_key, model_key in (("front", "Df_deg_per_g", "Df_model_deg_per_g"),
                                      ("rear", "Dr_deg_per_g", "Dr_model_deg_per_g")):
        mine = {k: v for k, v in rows.items() if k.startswith(axle + ".")}
        cdelta = j[test_key] - c[model_key]
        s2 = sum(v * v for v in mine.values())
        for k, v in mine.items():
            want = v * v * cdelta / s2
            worst = max(worst, abs(got.get(k, float("nan")) - want))
    ok(worst < 1e-5, "correlation = the closed-form least relative change", "worst %.3g deg/g" % worst)
    ok(set(got) == set(rows), "every non-zero budget row may move, no other",
       sorted(set(got) ^ set(rows)))


def test_bad_files():
    bad = os.path.join("tests", "data", "bad-identify")
    names = sorted(os.listdir(os.path.join(ROOT, bad)))
    stems = {n.rsplit(".", 1)[0] for n in names}
    for stem in sorted(stems):
        rel = os.path.join(bad, stem + ".csv")
        errf = os.path.join(ROOT, bad, stem + ".err")
        if not os.path.exists(os.path.join(ROOT, rel)) or not os.path.exists(errf):
            ok(False, rel, "needs both %s.csv and %s.err" % (stem, stem))
            continue
        with open(errf, "rb") as f:
            want = f.read()
        r = run("identify", rel)
        ok(r.returncode == 1 and r.stderr == want, "bad file %s" % rel,
           "exit %d" % r.returncode, "want: %r" % want, "got:  %r" % r.stderr)


def test_usage():
    r = run("identify")
    ok(r.returncode == 2 and r.stderr.decode().startswith(
        "kcsteer identify: missing test file (TEST.csv)\n"), "no test file: usage error", r.stderr)
    r = run("identify", "data/sedan-ramp-steer.csv", "--method", "skidpad")
    ok(r.returncode == 2 and r.stderr.decode().startswith(
        "kcsteer identify: unknown method 'skidpad' (constant_radius, constant_speed or "
        "constant_steer)\n"), "unknown --method: usage error", r.stderr)
    r = run("identify", "data/sedan-ramp-steer.csv", "-o", "data/sedan-ramp-steer.csv")
    ok(r.returncode == 4, "an output equal to the test file is refused (exit 4)", r.stderr)
    r = run("identify", "data/sedan-ramp-steer.csv")
    ok(r.returncode == 0 and b"understeer gradient K" in r.stdout and b"deg/g" in r.stdout,
       "the bundled sample identifies", r.stderr)


def test_report():
    """report --test: a correlation section with the test's K beside the model's; a test file
    that cannot be identified is a located input error (exit 1) and no report."""
    out = os.path.join(TMP, "rep")
    r = run("report", "designs/sedan.yaml", "--test", "data/sedan-ramp-steer.csv", "-o", out)
    md = open(os.path.join(out, "report.md")).read() if r.returncode == 0 else ""
    j, _ = identify(open(os.path.join(ROOT, "data", "sedan-ramp-steer.csv")).read(), name="s.csv")
    sec = md[md.find("## Correlation with vehicle tests"):]
    ok(r.returncode == 0 and "### Test `data/sedan-ramp-steer.csv`" in sec and j is not None
       and "| understeer gradient K | deg/g | %.4g +/- " % j["K_deg_per_g"] in sec,
       "report --test has the correlation section with the identified K", r.stderr)
    bad = os.path.join("tests", "data", "bad-identify", "nan-cell.csv")
    r = run("report", "designs/sedan.yaml", "--test", bad, "-o", os.path.join(TMP, "rep2"))
    want = open(os.path.join(ROOT, bad[:-4] + ".err"), "rb").read()
    ok(r.returncode == 1 and r.stderr == want and not os.path.exists(os.path.join(TMP, "rep2")),
       "report --test with a bad test file: its diagnostic, exit 1, no report", r.stderr)


def main():
    global EXE, ROOT, TMP
    EXE, ROOT = os.path.abspath(sys.argv[1]), sys.argv[2]
    with tempfile.TemporaryDirectory() as TMP:
        for t in (test_exact_methods, test_low_speed_sideslip, test_roll_accelerometer,
                  test_methods_agree, test_linear_range, test_correlation, test_bad_files,
                  test_usage, test_report, test_extra_columns, test_no_nan_printed, test_coverage):
            t()
    tap.emit(max_lines=1000)
    return 0


if __name__ == "__main__":
    sys.exit(main())
