#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# kcsteer report end to end: the files a report is made of, every chart labelled with units,
# the HTML rendered by headless Chromium (no errors, a screenshot that is not blank), the
# report's numbers against the calculator's own commands and seed 000, and atomic writing.
# usage: report_test.py KCSTEER SOURCE_ROOT       (TAP output)
import csv
import html
import json
import math
import os
import re
import resource
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import tap
from tap import check
from fixtures import md_table

try:
    from PIL import Image
except ImportError:  # python3-pil is Debian's: run under Debian's python3 when this one lacks it
    if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != "/usr/bin/python3":
        os.execv("/usr/bin/python3", ["/usr/bin/python3", *sys.argv])
    Image = None

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
SVG_NS = "{http://www.w3.org/2000/svg}"


def run(*args, cwd=ROOT, preexec=None, timeout=120):
    cmd = shlex.split(os.environ.get("KCS_WRAP", "")) + [KCS, *args]
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout,
                       preexec_fn=preexec)
    return p.returncode, p.stdout, p.stderr


def close(a, b, rel=1e-6, abs_=1e-9):
    return a is not None and b is not None and abs(a - b) <= abs_ + rel * max(abs(a), abs(b))


def num(cell):
    m = re.match(r"^[-+]?[0-9.]+(e[-+]?[0-9]+)?", cell.replace("`", ""))
    return float(m.group(0)) if m else None


def png_pixels(path):
    """An RGB screenshot's size and pixels, decoded by Pillow (python3-pil)."""
    with Image.open(path) as im:
        rgb = im.convert("RGB")
        return rgb.size, rgb.load()


def svg_texts(path):
    root = ET.parse(path).getroot()
    return [html.unescape("".join(t.itertext())) for t in root.iter(SVG_NS + "text")]


UNIT = re.compile(r"\([^()]+\)\s*$")


def test_spec_report(tmp):
    out = os.path.join(tmp, "sedan-targets")
    rc, _, err = run("report", "specs/sedan-targets.yaml", "-o", out)
    check("spec report exits 0 (targets met)", rc == 0, err)
    for f in ("index.html", "report.md", ".kcsteer-report"):
        check(f"spec report has {f}", os.path.isfile(os.path.join(out, f)))
    md = open(os.path.join(out, "report.md")).read()
    page = open(os.path.join(out, "index.html")).read()
    figures = re.findall(r"!\[[^\]]*\]\(plots/([a-z0-9-]+)\.svg\)", md)
    svgs = sorted(f[:-4] for f in os.listdir(os.path.join(out, "plots")))
    check("every chart in plots/ is in the Markdown", sorted(figures) == svgs, (figures, svgs))
    check("the HTML inlines every chart", page.count("<figure id=") == len(figures) and
          page.count("<svg") == len(figures), (page.count("<svg"), len(figures)))
    check("the spec report has the charts it promises",
          {"budget", "k-vs-ay", "swa-vs-ay", "handling-diagram", "torque-vs-ay", "valve-torque",
           "valve-angle", "steering-understeer", "yaw-gain", "ay-gain", "root-locus",
           "bode-yaw-gain", "bode-yaw-phase", "bode-ay-gain", "bode-ay-phase", "step",
           "weave-torque-ay", "weave-torque-swa", "weave-ay-swa", "history", "hist-0"}
          <= set(figures), set(figures))
    check("no network in the page", not re.search(r"(src|href)=\"(https?:)?//", page))
    # Well-formed: the page parses as XML (it is written as XHTML-compatible HTML5).
    try:
        ET.fromstring(page.replace("<!DOCTYPE html>", ""))
        check("index.html is well-formed", True)
    except ET.ParseError as e:
        check("index.html is well-formed", False, str(e))
    # Every chart: title, axis labels with units, as drawn text, and its series as data.
    for fig in figures:
        meta = json.load(open(os.path.join(out, "data", fig + ".json")))
        texts = svg_texts(os.path.join(out, "plots", fig + ".svg"))
        check(f"{fig}: title drawn", meta["title"] in texts, (meta["title"], texts[-4:]))
        check(f"{fig}: x label with unit", meta["xlabel"] in texts and UNIT.search(meta["xlabel"]),
              meta["xlabel"])
        if "ylabel" in meta:
            check(f"{fig}: y label with unit", meta["ylabel"] in texts and UNIT.search(meta["ylabel"]),
                  meta["ylabel"])
            series = meta["series"]
            n_finite = sum(1 for s in series for x, y in zip(s["x"], s["y"])
                           if x is not None and y is not None)
            check(f"{fig}: series with data", n_finite >= 2, n_finite)
            if len(series) > 1:
                check(f"{fig}: legend", all(s["label"] in texts for s in series),
                      [s["label"] for s in series])
        else:  # a bar chart: the categories label the other axis
            check(f"{fig}: categories drawn", all(c in texts for c in meta["categories"]))
        with open(os.path.join(out, "data", fig + ".csv")) as f:
            rows = list(csv.reader(f))
        check(f"{fig}: CSV header names the axes", len(rows) > 1 and
              (meta.get("ylabel", "") in rows[0][-1] or meta["xlabel"] in rows[0][-1]), rows[0])
    return out, md


def test_chromium(out, n_figures):
    exe = shutil.which("chromium")
    check("chromium is installed (tools/deps.sh installs it for the tests)", exe)
    if not exe:
        return
    page = "file://" + os.path.join(out, "index.html")
    base = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
            "--enable-logging=stderr", "--v=0", "--user-data-dir=" + os.path.join(out, "..", "chrome")]
    p = subprocess.run(base + ["--dump-dom", page], capture_output=True, text=True, timeout=120)
    check("chromium renders the page", p.returncode == 0, p.stderr[-400:])
    dom = p.stdout
    check("the rendered DOM has every chart", dom.count("<svg") == n_figures, dom.count("<svg"))
    check("no parser errors in the DOM", "parsererror" not in dom)
    console = [l for l in p.stderr.splitlines() if "CONSOLE" in l]
    check("no console errors", not console, console[:3])
    shot = os.path.join(out, "..", "shot.png")
    p = subprocess.run(base + ["--window-size=1100,2400", "--screenshot=" + shot, page],
                       capture_output=True, text=True, timeout=120)
    check("chromium takes a screenshot", p.returncode == 0 and os.path.isfile(shot), p.stderr[-400:])
    if not os.path.isfile(shot):
        return
    check("python3-pil decodes the screenshot (tools/deps.sh installs it for the tests)", Image)
    if not Image:
        return
    (w, h), px = png_pixels(shot)
    colours, inked, total = set(), 0, 0
    for y in range(0, h, 4):
        for x in range(0, w, 4):
            c = px[x, y]
            colours.add(c)
            inked += c != (255, 255, 255) and c != (250, 250, 250)
            total += 1
    check("screenshot is not blank", inked > 0.05 * total and len(colours) > 20,
          (inked, total, len(colours)))


def test_numbers(tmp, md):
    """The spec report's tables against `kcsteer optimise` and its budget against `budget`."""
    rc, out, err = run("optimise", "specs/sedan-targets.yaml", "--format", "json")
    j = json.loads(out)
    targets = {r[0].strip("`"): r for r in md_table(md, "metric") if r[0].startswith("`")}
    # Columns: metric, at, target, baseline, achieved, margin, result, multiplier; values in
    # the unit the spec wrote (km/h for the speeds, 1 km/h = 1/3.6 m/s).
    per_unit = {"km/h": 1 / 3.6}
    for t in j["targets"]:
        row = targets.get(t["metric"])
        if t["achieved"] is None:
            ok = row and row[4] == t["achieved_reason"]
        else:
            ok = row and close(num(row[4]) * per_unit.get(t["written_unit"], 1.0), t["achieved"], 1e-4)
        check(f"target {t['metric']} achieved as optimise says", ok, (row, t["achieved"]))
        check(f"target {t['metric']} pass/fail as optimise says",
              row and row[6] == ("pass" if t["met"] else "FAIL"), row)
        check(f"target {t['metric']} conditions as optimise says", row and row[1] == t["at"], row)
    d = os.path.join(tmp, "sedan")
    rc, _, err = run("report", "designs/sedan.yaml", "-o", d)
    check("design report exits 0", rc == 0, err)
    md = open(os.path.join(d, "report.md")).read()
    rc, out, _ = run("budget", "designs/sedan.yaml", "--format", "json")
    b = json.loads(out)
    rows = {r[0]: r for r in md_table(md, "row")}
    for term in b["terms"]:
        r = rows.get(term["name"].replace("_", " "))  # the report names the rows in words
        check(f"budget row {term['name']} as `budget` gives it",
              r and close(num(r[1]), term["front_deg_per_g"], 1e-4) and
              close(num(r[2]), term["rear_deg_per_g"], 1e-4), (r, term))
    tot = rows.get("total: Df, Dr, K")
    check("budget totals Df, Dr, K", tot and close(num(tot[1]), b["Df_deg_per_g"], 1e-4) and
          close(num(tot[3]), b["K_deg_per_g"], 1e-4), tot)
    # The K-vs-ay series against `kcsteer sweep`.
    series = json.load(open(os.path.join(d, "data", "k-vs-ay.json")))["series"][0]
    rc, out, _ = run("sweep", "designs/sedan.yaml", "--format", "json")
    pts = json.loads(out)["points"]
    ks = [p["K_tangent_deg_per_g"] for p in pts]
    check("K vs ay series is the sweep's", len(ks) == len(series["y"]) and
          all(close(a, b2, 1e-7) for a, b2 in zip(series["y"], ks)), (len(ks), len(series["y"])))
    # Buick (seed 000): K = 0.91 deg/g as printed, characteristic speed by hand.
    d = os.path.join(tmp, "buick")
    run("report", "designs/buick-1949.yaml", "-o", d)
    md = open(os.path.join(d, "report.md")).read()
    m = re.search(r"K = ([0-9.]+) deg/g = .*characteristic speed ([0-9.]+) km/h \(([0-9.]+) m/s\)", md)
    check("Buick K in the report is seed 000's 0.91 deg/g", m and abs(float(m.group(1)) - 0.91) <= 0.005,
          m and m.group(0))
    ma, a, b_, cf, cr = 2045.0, 1.488, 1.712, 77850.0, 76510.0
    L = a + b_
    k1 = ma * (b_ * cr - a * cf) / (L * cf * cr)
    check("Buick characteristic speed by hand", m and close(float(m.group(3)), math.sqrt(L / k1), 1e-3),
          m and m.group(3))
    ycsv = json.load(open(os.path.join(d, "data", "yaw-gain.json")))
    u, g = ycsv["series"][0]["x"], ycsv["series"][0]["y"]
    # r/delta = U / (L + K1 U^2): its peak is at the characteristic speed.
    ok = all(close(gi, (ui / 3.6) / (L + k1 * (ui / 3.6) ** 2), 1e-6) for ui, gi in zip(u, g))
    check("Buick yaw-rate gain curve is U/(L + K1 U^2)", ok)


def test_labels(tmp, spec_md):
    """Labels a person reads are names with units (the JSON keeps the keys); a loop width
    that is negative (a loop opened the other way) reads "none" with the signed value in
    words; the optimised design is named after its spec. Run after test_numbers, which
    writes tmp/sedan."""
    d = os.path.join(tmp, "sedan")
    md = open(os.path.join(d, "report.md")).read()
    rows = {r[0]: r for r in md_table(md, "metric | unit | quasi-static | weave")}
    check("on-centre table: names, not keys", rows and not any("_" in k or "`" in k for k in rows),
          list(rows))
    rc, out, _ = run("oncentre", "designs/sedan.yaml", "--format", "json")
    oc = json.loads(out)
    want = {"steering sensitivity at 0 g": ("g/100 deg", "steering_sensitivity_0g_g_per_100deg"),
            "torque gradient at 0 g": ("N*m/g", "torque_gradient_0g_Nm_per_g"),
            "steering hysteresis": ("deg", "steering_hysteresis_deg")}
    for name, (unit, key) in want.items():
        r = rows.get(name)
        check(f"on-centre '{name}' in {unit} as `oncentre` gives it",
              r and r[1] == unit and close(num(r[3]), oc["weave"][key], 1e-3), (r, oc["weave"][key]))
    # The frictionless sedan's weave opens the torque-SWA loop backward: oncentre says
    # negative (docs/oncentre.md); the report must not print a negative width as a band.
    tdb = oc["weave"]["torque_deadband_deg"]
    r = rows.get("torque deadband")
    check("frictionless sedan: oncentre gives a negative torque deadband", tdb < 0, tdb)
    check("negative torque deadband of a frictionless design reads 'none (no friction)'",
          r and r[1] == "deg" and r[3] == "none (no friction)", r)
    check("and no negative width is printed as a value",
          f"{tdb:.4g}" not in md and "Signed widths" not in md, re.findall(r"Signed widths[^\n]*", md))
    check("and the reason is said in words",
          "The design has no steering friction (`steering.column_friction` and "
          "`steering.rack_friction` are 0)" in md)
    check("a zero width is still a number", r and r[2] == "0", r)
    # Tornado charts: title, axis and caption name the metric with its unit.
    texts = svg_texts(os.path.join(d, "plots", "tornado-k-deg-per-g.svg"))
    check("tornado title names K", "Contribution to the understeer gradient K" in texts, texts[:4])
    k = json.loads(run("budget", "designs/sedan.yaml", "--format", "json")[1])["K_deg_per_g"]
    check("tornado axis: name, value and unit",
          f"change of the understeer gradient K from {k:.4g} deg/g (deg/g)" in texts,
          (k, [t for t in texts if t.startswith("change")]))
    check("tornado bars: parameters in words", "vehicle mass" in texts and
          not any(re.fullmatch(r"[a-z]+\.[a-z_.]+", t) for t in texts), texts)
    check("no metric key in a tornado caption",
          not re.search(r"Tornado chart of `", md), re.findall(r"Tornado chart of [^:]*", md))
    # The spec report's last part is the optimised design, named after the spec file.
    spec_name = re.search(r"^name: (.*)$", open(os.path.join(ROOT, "specs", "sedan-targets.yaml")).read(),
                          re.M).group(1)
    tail = spec_md.split("\n# The optimised design\n", 1)
    check("optimised design section named", len(tail) == 2 and
          f"Design `{spec_name}, optimised`: the base design" in tail[1].split("\n## ", 2)[1],
          tail[-1][:400])


def test_explore(tmp):
    d = os.path.join(tmp, "tol")
    rc, _, err = run("report", "specs/sedan-tolerance.yaml", "--explore", "montecarlo",
                     "--samples", "2000", "-o", d)
    check("tolerance report exits 0", rc == 0, err)
    md = open(os.path.join(d, "report.md")).read()
    summ = os.path.join(tmp, "summary.json")
    rc, _, err = run("explore", "specs/sedan-tolerance.yaml", "--method", "montecarlo",
                     "--samples", "2000", "-o", os.devnull, "--summary", summ)
    s = json.load(open(summ))
    m = re.search(r"Probability of meeting every target: ([0-9.]+) %", md)
    check("P(all met) as `explore` finds it", m and close(float(m.group(1)) / 100, s["probability_all"], 1e-3),
          (m and m.group(1), s.get("probability_all")))
    rows = {r[0].strip("`"): r for r in md_table(md, "metric | target | P(met)")}
    for t in s["targets"]:
        r = rows.get(t["metric"])
        check(f"P({t['metric']} met) as `explore` finds it",
              r and close(float(r[2].split()[0]) / 100, t["probability"], 1e-3), (r, t["probability"]))
        want = [t["min"], t["P5"], t["P50"], t["P95"], t["max"]]
        check(f"{t['metric']}: min, P5, P50, P95, max as `explore` finds them",
              r and all(close(num(c), v, 1e-4) for c, v in zip(r[3:8], want)), (r, want))


def test_infeasible(tmp):
    d = os.path.join(tmp, "inf")
    rc, _, err = run("report", "specs/sedan-infeasible.yaml", "-o", d)
    check("infeasible spec: report written, exit 3", rc == 3 and os.path.isfile(os.path.join(d, "index.html")),
          (rc, err))
    check("infeasible spec: says so on stderr", "targets are not met" in err, err)
    md = open(os.path.join(d, "report.md")).read()
    first = md.split("## ")[1]
    check("infeasible spec: the diagnosis is the first section",
          first.startswith("Outcome") and "**FAIL:**" in first and
          "limited by the conflicting target K_deg_per_g" in first, first[:600])


def test_atomic(tmp):
    rc, _, err = run("report", "designs/sedan.yaml", "-o", os.path.join(tmp, "no", "such", "dir"))
    check("missing parent directory: exit 4", rc == 4, (rc, err))
    check("missing parent directory: message", "cannot create the report" in err, err)
    check("missing parent directory: nothing made", not os.path.exists(os.path.join(tmp, "no")))
    other = os.path.join(tmp, "photos")
    os.mkdir(other)
    open(os.path.join(other, "keep.jpg"), "w").write("x")
    rc, _, err = run("report", "designs/sedan.yaml", "-o", other)
    check("a directory that is not a report is never replaced: exit 4", rc == 4, (rc, err))
    check("... with the exact message", err == f"kcsteer report: '{other}' exists and is not a kcsteer "
          "report (no .kcsteer-report); not replacing it\n", err)
    check("... and it is untouched", os.listdir(other) == ["keep.jpg"])
    rep = os.path.join(tmp, "rep")
    run("report", "designs/sedan.yaml", "-o", rep)
    before = open(os.path.join(rep, "index.html")).read()
    rc, _, err = run("report", "designs/sedan-nonlinear.yaml", "-o", rep + "/")
    after = open(os.path.join(rep, "index.html")).read()
    check("an old report is replaced", rc == 0 and after != before and "nonlinear" in after.lower(), err)
    check("no temporary directories left", not [f for f in os.listdir(tmp) if ".tmp" in f],
          os.listdir(tmp))
    # A write that fails half-way (file size limit: EFBIG) leaves the old report whole.
    def limit():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (20000, 20000))
    rc, _, err = run("report", "designs/sedan.yaml", "-o", rep, preexec=limit)
    check("a failed write exits 4", rc == 4, (rc, err))
    check("a failed write says what failed", err.startswith("kcsteer report: cannot write"), err)
    check("a failed write leaves the old report", open(os.path.join(rep, "index.html")).read() == after)
    check("a failed write leaves no temporary directory",
          not [f for f in os.listdir(tmp) if ".tmp" in f], os.listdir(tmp))
    # Ctrl-C during a long exploration: exit 130, nothing new, the old report whole. The
    # signal goes once the run has reported working on the samples (not after a fixed sleep).
    cmd = shlex.split(os.environ.get("KCS_WRAP", "")) + [
        KCS, "report", "specs/sedan-targets.yaml", "--samples", "1000000", "--progress", "-o", rep]
    p = subprocess.Popen(cmd, cwd=ROOT, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    seen = []
    for line in p.stderr:
        seen.append(line)
        if line.startswith("kcsteer report: design space: "):
            p.send_signal(signal.SIGINT)
            break
    rest = p.stderr.read()
    rc = p.wait(timeout=120)
    check("Ctrl-C: exit 130", rc == 130, (rc, seen[-2:], rest))
    check("Ctrl-C: says nothing was written", rest.endswith(
        f"kcsteer report: interrupted; no report written (an existing {rep} is left as it was)\n"), rest)
    check("Ctrl-C: the old report is whole", open(os.path.join(rep, "index.html")).read() == after)
    check("Ctrl-C: no temporary directory left", not [f for f in os.listdir(tmp) if ".tmp" in f],
          os.listdir(tmp))
    mode = os.stat(rep).st_mode & 0o777
    check("the report directory is 0777 less the umask", mode == 0o777 & ~0o022, oct(mode))


def test_compare_section(tmp):
    d = os.path.join(tmp, "self")
    rc, _, err = run("report", "designs/sedan.yaml", "--compare", "designs/sedan.yaml", "-o", d)
    check("report --compare exits 0", rc == 0, err)
    md = open(os.path.join(d, "report.md")).read()
    rows = md_table(md, "row or metric | unit | sedan | sedan | sedan - sedan")
    check("self-comparison section has every row", len(rows) >= 23 + 30, len(rows))
    check("a design beside itself: every difference is 0 or n/a",
          rows and all(r[4] in ("0", "n/a") for r in rows), [r for r in rows if r[4] not in ("0", "n/a")][:3])
    d = os.path.join(tmp, "two")
    rc, _, err = run("report", "designs/sedan.yaml", "--compare", "designs/buick-1949.yaml", "-o", d)
    md = open(os.path.join(d, "report.md")).read()
    rows = {r[0].strip("`"): r for r in md_table(md, "row or metric | unit | sedan | buick-1949")}
    ks = [json.loads(run("budget", f, "--format", "json")[1])["K_deg_per_g"]
          for f in ("designs/sedan.yaml", "designs/buick-1949.yaml")]
    k = rows.get("K")
    check("K side by side as `budget` gives it", k and close(num(k[2]), ks[0], 1e-4) and
          close(num(k[3]), ks[1], 1e-4) and close(num(k[4]), ks[1] - ks[0], 1e-3), (k, ks))
    check("the side-by-side chart is drawn", os.path.isfile(os.path.join(d, "plots", "compare-shares.svg")))
    rc, _, err = run("report", "specs/sedan-targets.yaml", "--compare", "designs/sedan.yaml")
    check("--compare with a spec: usage error", rc == 2 and err.startswith(
        "kcsteer report: --compare is for a design report (a spec report compares the baseline "
        "with the optimised design)\n"), err)
    rc, _, err = run("report", "designs/sedan.yaml", *(["--compare", "designs/sedan.yaml"] * 5))
    check("--compare at most 4 times", rc == 2 and err.startswith(
        "kcsteer report: --compare is given at most 4 times\n"), err)
    rc, _, err = run("report", "designs/sedan.yaml", "--compare", "designs/none.yaml", "-o",
                     os.path.join(tmp, "nocmp"))
    check("--compare with a missing file: exit 1, no report",
          rc == 1 and not os.path.exists(os.path.join(tmp, "nocmp")), (rc, err))


def test_valve_family(tmp):
    """sedan-nonlinear: its ratio comes from the rack c-factor and steering arm, and its assist
    from a speed-indexed valve family (designs/sedan-nonlinear.yaml, pressures in MPa)."""
    d = os.path.join(tmp, "nl")
    rc, _, err = run("report", "designs/sedan-nonlinear.yaml", "-o", d)
    figs = set(f[:-4] for f in os.listdir(os.path.join(d, "plots")))
    check("a derived steering ratio still gives the steering and on-centre charts",
          {"valve-torque", "torque-vs-ay", "weave-torque-ay"} <= figs, figs)
    if "valve-torque" not in figs:
        return
    series = {s["label"]: s for s in json.load(open(os.path.join(d, "data", "valve-torque.json")))["series"]}
    def at(label, t):
        s = series.get(label)
        return s and next((y for x, y in zip(s["x"], s["y"]) if abs(x - t) < 1e-9), None)
    # At a knot the curve is the table's value; at 100 km/h, linear in speed between
    # the 60 and 120 km/h curves: at 4 N*m 2.6 + (40/60)(1.6 - 2.6) MPa = 19.333 bar.
    for label, t, bar in (("family curve at 0 km/h", 3.0, 15.0), ("family curve at 60 km/h", 5.0, 54.0),
                          ("family curve at 120 km/h", 4.0, 16.0),
                          ("valve curve at 100 km/h", 4.0, 10 * (2.6 + 40 / 60 * (1.6 - 2.6)))):
        check(f"{label}, {t} N*m: {bar:.4g} bar from the design's table", close(at(label, t), bar, 1e-8),  # data files carry 9 digits
              at(label, t))


def test_usage(tmp):
    rc, _, err = run("report")
    check("no file: usage error", rc == 2 and err == "kcsteer report: missing design or spec file\n"
          "Try 'kcsteer report --help'.\n", err)
    rc, _, err = run("report", "designs/sedan.yaml", "--explore", "mc")
    check("bad --explore: exact message", rc == 2 and err.startswith(
        "kcsteer report: unknown --explore method 'mc' (sobol, lhs, montecarlo or none)"), err)
    rc, _, err = run("report", "designs/sedan.yaml", "--format", "json")
    check("--format does not apply", rc == 2 and "--format does not apply" in err, err)
    bad = os.path.join(tmp, "bad.yaml")
    open(bad, "w").write("vehicle:\n  mass: 1500 kg\n  masss: 3\n")
    rc, _, err = run("report", bad, "-o", os.path.join(tmp, "bad-report"))
    check("invalid design: exit 1 with file:line:column", rc == 1 and f"{bad}:3:3:" in err, err)
    check("invalid design: no report", not os.path.exists(os.path.join(tmp, "bad-report")))
    rc, out, _ = run("report", "--help")
    check("--help teaches", rc == 0 and "index.html" in out and "Exit status" in out)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        out, md = test_spec_report(tmp)
        test_chromium(out, len(re.findall(r"!\[[^\]]*\]\(plots/", md)))
        test_numbers(tmp, md)
        test_labels(tmp, md)
        test_explore(tmp)
        test_infeasible(tmp)
        test_atomic(tmp)
        test_compare_section(tmp)
        test_valve_family(tmp)
        test_usage(tmp)
    return 1 if tap.emit() else 0


sys.exit(main())
