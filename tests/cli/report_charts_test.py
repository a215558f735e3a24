#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# kcsteer report's curve charts: overlays (--compare designs, a spec's baseline under its
# optimised design) with one series per design in the legend and the data files; the
# charts an engineer expects (roll and wheel loads, rack force, parking effort, curvature
# and sideslip gains, the normalised frequency response, the simple tyre) against the
# calculator's own commands (`sweep`, `steering`, `dynamics`, `response --format json`) or
# the design file's numbers; and, in headless Chromium, that no two text boxes of a chart
# overlap (getBBox() of every SVG <text>, measured by a page script, read back with
# --dump-dom).
# usage: report_charts_test.py KCSTEER SOURCE_ROOT       (TAP output)
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
SVG_NS = "{http://www.w3.org/2000/svg}"
G = 9.80665
# The chart palette (src/report/plot.c, Okabe-Ito): design j of an overlay draws in colour j.
PALETTE = ["#0072B2", "#D55E00", "#009E73", "#E69F00", "#CC79A7"]
# Curve charts of every design, and those of the designs with a steering ratio (the
# steering-wheel angle too: one axis does not mix it with a road-wheel steer).
CURVES = ["k-vs-ay", "handling-diagram", "roll-vs-ay", "yaw-gain", "ay-gain",
          "curvature-gain", "sideslip-gain", "root-locus", "bode-yaw-gain", "bode-yaw-phase",
          "bode-ay-gain", "bode-ay-phase", "bode-normalised", "step"]
STEER = ["swa-vs-ay", "torque-vs-ay", "steering-understeer", "rack-force-vs-ay", "rack-force-vs-torque",
         "parking-effort", "weave-torque-ay", "weave-torque-swa", "weave-ay-swa"]
# Two series per design (two speeds, two quantities or two eigenvalues), else one.
TWO = {"root-locus", "bode-yaw-gain", "bode-yaw-phase", "bode-ay-gain", "bode-ay-phase",
       "bode-normalised", "step"}
# Text overlaps in charts whose labels another part of issue 16 places (axis labels,
# target-line labels): reported as TODO, not failed, until that work lands.
KNOWN_OVERLAPS = {"fig-hist-0": "target-line labels on histograms (label placement)"}


def run(*args, timeout=300):
    return tap.run(KCS, *args, cwd=ROOT, timeout=timeout)


def cli_json(*args):
    """`kcsteer ARGS`'s JSON output, or {} when the command fails."""
    rc, out, err = run(*args)
    try:
        return json.loads(out) if rc == 0 else {}
    except ValueError:
        return {}


def close(a, b, rel=1e-6, abs_=1e-9):
    return a is not None and b is not None and abs(a - b) <= abs_ + rel * max(abs(a), abs(b))


def series(d, fig):
    """{label: [(x, y), ...]} of a chart's CSV, read back from its wide form: the x column
    and a "LABEL: Y" column per series, or "LABEL: X", "LABEL: Y" pairs (docs/report.md)."""
    out, path = {}, os.path.join(d, "data", fig + ".csv")
    if not os.path.isfile(path):
        return out
    meta = json.load(open(os.path.join(d, "data", fig + ".json")))
    with open(path) as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    value = lambda c: float(c) if c else math.nan

    def label(col, axis):
        return "" if col == axis else col[:-len(": " + axis)] if col.endswith(": " + axis) else None

    try:
        if head[0] == meta["xlabel"]:
            for k in range(1, len(head)):
                out[label(head[k], meta["ylabel"])] = [(value(r[0]), value(r[k])) for r in body]
        else:
            for k in range(0, len(head), 2):
                out[label(head[k + 1], meta["ylabel"])] = [(value(r[k]), value(r[k + 1]))
                                                           for r in body if r[k] or r[k + 1]]
    except (ValueError, IndexError):  # not the wide form: nothing to compare
        return {}
    return out


def svg(d, fig):
    return ET.parse(os.path.join(d, "plots", fig + ".svg")).getroot()


def svg_texts(root):
    return ["".join(t.itertext()) for t in root.iter(SVG_NS + "text")]


def stroked(root, colour):
    """How many lines are drawn in @colour at the series width (curves and legend samples)."""
    return sum(1 for el in root.iter() if el.get("stroke", "").upper() == colour
               and el.get("stroke-width") == "2" and (el.get("points") or el.get("d")))


def report(d, what, *args):
    """`kcsteer report ARGS -o D`, checked as "WHAT report exits 0"; 1 when it did."""
    rc, _, err = run("report", *args, "-o", d)
    check(f"{what} report exits 0", rc == 0, err)
    return rc == 0


def test_compare(tmp):
    d = os.path.join(tmp, "cmp")
    names = ["sedan", "sedan-nonlinear", "buick-1949"]
    rc, _, err = run("report", "designs/sedan.yaml", "--compare", "designs/sedan-nonlinear.yaml",
                     "--compare", "designs/buick-1949.yaml", "-o", d)
    check("report with two --compare designs exits 0", rc == 0, err)
    if rc != 0:
        return d
    for fig in CURVES + STEER:
        want = names if fig in CURVES else names[:2]  # the Buick has no steering ratio
        if not os.path.isfile(os.path.join(d, "plots", fig + ".svg")):
            check(f"--compare: {fig} drawn", False)
            continue
        root = svg(d, fig)
        texts = svg_texts(root)
        legend = [n for n in names if any(t == n or t.startswith(n + ": ") for t in texts)]
        check(f"--compare: {fig}: the legend names each design", legend == want, (legend, texts[-8:]))
        k = 2 if fig in TWO else 1
        drawn = [stroked(root, PALETTE[j]) for j in range(len(names))]
        check(f"--compare: {fig}: each design's curves and legend lines in its colour, none for the others",
              all(n >= k + 1 for n in drawn[:len(want)]) and all(n == 0 for n in drawn[len(want):]), drawn)
        labels = list(series(d, fig))
        per = {n: [l for l in labels if l == n or l.startswith(n + ": ")] for n in names}
        check(f"--compare: {fig}: the data file has {k} series per design",
              all(len(per[n]) == k for n in want) and all(not per[n] for n in names if n not in want)
              and sum(len(v) for v in per.values()) == len(labels), labels)
    # Each design's curve is its own: K tangent against `kcsteer sweep` of that design.
    s = series(d, "k-vs-ay")
    for n in names:
        pts = cli_json("sweep", f"designs/{n}.yaml", "--format", "json").get("points", [])
        ref = {round(p["ay_g"], 6): p["K_tangent_deg_per_g"] for p in pts}
        got = s.get(n, [])
        bad = [(x, y, ref.get(round(x, 6))) for x, y in got if not close(y, ref.get(round(x, 6)), 1e-6)]
        check(f"--compare: k-vs-ay of {n} is `kcsteer sweep {n}`'s K tangent",
              got and not bad and len(got) == len(pts), (len(got), len(pts), bad[:3]))
    # The Buick's yaw-rate gain against `kcsteer dynamics` at three of the chart's speeds.
    s = series(d, "yaw-gain").get("buick-1949") or [(1.0, math.nan)] * 80
    picks = [s[9], s[39], s[59]]
    speeds = ",".join(f"{x:.9g}km/h" for x, _ in picks)
    j = cli_json("dynamics", "designs/buick-1949.yaml", "--speeds", speeds, "--format", "json")
    got = [y for _, y in picks]
    ref = [sp["yaw_rate_gain_per_s"] for sp in j.get("speeds", [])]
    check("--compare: the Buick's yaw-rate gain is `kcsteer dynamics`'",
          len(ref) == 3 and all(map(close, got, ref)), (got, ref))
    return d


def test_spec_overlay(tmp):
    d = os.path.join(tmp, "spec")
    if not report(d, "spec", "specs/sedan-targets.yaml"):
        return d
    for fig in ("k-vs-ay", "torque-vs-ay", "handling-diagram", "yaw-gain", "bode-yaw-gain", "step",
                "weave-torque-swa"):
        labels = list(series(d, fig))
        both = [n for n in ("optimised", "baseline")
                if any(l == n or l.startswith(n + ": ") for l in labels)]
        texts = svg_texts(svg(d, fig))
        check(f"spec: {fig}: optimised and baseline in the data and the legend",
              both == ["optimised", "baseline"] and all(
                  any(t == n or t.startswith(n + ": ") for t in texts) for n in both), (labels, texts[-6:]))
    # The baseline curve is the spec's base design (specs/sedan-targets.yaml: designs/sedan.yaml).
    pts = cli_json("sweep", "designs/sedan.yaml", "--format", "json").get("points", [])
    base = series(d, "k-vs-ay").get("baseline", [])
    check("spec: the baseline's K tangent is `kcsteer sweep designs/sedan.yaml`'",
          base and all(close(y, p["K_tangent_deg_per_g"]) for (x, y), p in zip(base, pts))
          and len(base) == len(pts), (base[:2], len(pts)))
    return d


def test_new_charts(tmp):
    """A design report's charts against the commands that compute the same quantities."""
    d = os.path.join(tmp, "sedan")
    if not report(d, "sedan", "designs/sedan.yaml"):
        return d
    sw = cli_json("sweep", "designs/sedan.yaml", "--format", "json").get("points", [])
    check("`kcsteer sweep` gives the constant-radius points", len(sw) > 50, len(sw))
    roll = series(d, "roll-vs-ay").get("", [])
    check("roll-vs-ay is `kcsteer sweep`'s roll_deg at each ay",
          len(roll) == len(sw) > 50 and all(close(x, p["ay_g"]) and close(y, p["roll_deg"])
                                       for (x, y), p in zip(roll, sw)), roll[:3])
    loads = series(d, "wheel-loads-vs-ay")
    for label, key in (("front outer", "front_outer_load_N"), ("front inner", "front_inner_load_N"),
                       ("rear outer", "rear_outer_load_N"), ("rear inner", "rear_inner_load_N")):
        got = loads.get(label, [])
        check(f"wheel-loads-vs-ay: {label} is `kcsteer sweep`'s {key}",
              len(got) == len(sw) > 50 and all(close(y, p[key]) for (_, y), p in zip(got, sw)), got[:2])
    # Hand check from designs/sedan.yaml's comment: inner wheels keep 2070 N (f), 1170 N (r) at 0.8 g.
    fi, ri = dict(loads.get("front inner", [])), dict(loads.get("rear inner", []))
    check("wheel loads at 0.8 g: the design file's hand check (2070 N, 1170 N inner)",
          abs(fi.get(0.8, 0) - 2070) < 10 and abs(ri.get(0.8, 0) - 1170) < 10, (fi.get(0.8), ri.get(0.8)))
    st = cli_json("steering", "designs/sedan.yaml", "--format", "json")
    va = st.get("vs_ay", {"ay_g": []})
    # `steering` steps 0.05 g, the report 0.01 g: compared where the ay grids meet.
    at = {round(x, 6): i for i, x in enumerate(va["ay_g"])}
    rack = series(d, "rack-force-vs-ay")
    boost = series(d, "rack-force-vs-torque").get("rack force", [])
    ay_grid = [x for x, _ in rack.get("rack force", [])]
    met = [(k, at[round(x, 6)]) for k, x in enumerate(ay_grid) if round(x, 6) in at]
    check("rack-force-vs-ay: 0 to 1 g, every `steering` point met", len(met) == len(va["ay_g"]) == 21, len(met))
    for lab, key in (("rack force", "total_steering_force_N"), ("assist force", "assist_force_N"),
                     ("manual force", "manual_force_N")):
        got = rack.get(lab, [])
        check(f"rack-force-vs-ay: {lab} is `kcsteer steering`'s {key} (kN)",
              len(met) == 21 and len(got) == len(ay_grid) and all(close(got[k][1] * 1e3, va[key][i], 1e-6, 1e-6) for k, i in met),
              [(got[k], va[key][i]) for k, i in met[:3]] if got else list(rack))
    check("rack-force-vs-torque: rack force against `steering`'s frictionless torque",
          len(met) == 21 and len(boost) == len(ay_grid) and all(
              close(boost[k][0], va["torsion_bar_torque_Nm"][i], 1e-6, 1e-9) and
              close(boost[k][1] * 1e3, va["total_steering_force_N"][i], 1e-6, 1e-6) for k, i in met),
          boost[:3])
    park = series(d, "parking-effort").get("", [])
    pc = st.get("parking", {}).get("curve", {"steering_wheel_angle_deg": []})
    check("parking-effort is `kcsteer steering`'s parking curve",
          len(park) == len(pc["steering_wheel_angle_deg"]) > 10 and all(
              close(x, pc["steering_wheel_angle_deg"][i]) and close(y, pc["steering_wheel_torque_Nm"][i])
              for i, (x, y) in enumerate(park)), park[:3])
    for fig, key, scale in (("curvature-gain", "curvature_gain_per_m_rad", 1.0),
                            ("sideslip-gain", "sideslip_gain", 1.0)):
        s = (list(series(d, fig).values()) or [[(1.0, math.nan)] * 80])[0]
        picks = [s[4], s[29], s[69]]
        j = cli_json("dynamics", "designs/sedan.yaml", "--speeds",
                           ",".join(f"{x:.9g}km/h" for x, _ in picks), "--format", "json")
        ref = [sp[key] * scale for sp in j.get("speeds", [])]
        check(f"{fig} is `kcsteer dynamics`' {key}",
              len(ref) == 3 and all(close(y, r) for (_, y), r in zip(picks, ref)),
              (picks, ref))
    # Curvature gain at walking pace is 1/L (L = 2.775 m): the closed form 1/(L + K U^2).
    s = (list(series(d, "curvature-gain").values()) or [[(0, math.nan)]])[0]
    check("curvature gain at the lowest speed is about 1/L = 0.3604 1/m per rad",
          abs(s[0][1] - 1 / 2.775) < 0.002, s[0])
    # Normalised response at 120 km/h: response's gain over dynamics' steady-state gain.
    norm = series(d, "bode-normalised")
    yaw = norm.get("yaw rate, 120 km/h", [])
    picks = [yaw[0], yaw[50], yaw[99]] if len(yaw) == 100 else []
    resp = cli_json("response", "designs/sedan.yaml", "--speed", "120km/h", "--frequencies",
                          ",".join(f"{x:.9g}" for x, _ in picks) or "1", "--table", "frequency",
                          "--format", "json").get("frequency_response", [])
    ss = cli_json("dynamics", "designs/sedan.yaml", "--speeds", "120km/h", "--format",
                        "json").get("speeds", [{}])[0].get("yaw_rate_gain_per_s")
    check("bode-normalised: yaw-rate gain over the steady-state gain (`response`, `dynamics`)",
          picks and ss and len(resp) == 3 and
          all(close(y, r["yaw_rate_gain_per_s"] / ss) for (_, y), r in zip(picks, resp)),
          (picks, resp))
    check("bode-normalised: 1 at 0.05 Hz (the steady state)", picks and abs(picks[0][1] - 1) < 0.01, picks)
    # The simple tyre from designs/sedan.yaml's numbers: C(Fz) = c1 Fz + c2 Fz^2 per tyre,
    # c1 and c2 read from the file, Fz at half, once and 1.5 times the static load.
    text = open(os.path.join(ROOT, "designs", "sedan.yaml")).read()
    c = re.findall(r"cornering_stiffness: \{c1: ([-\d.e]+) 1/deg, c2: ([-\d.e]+) 1/\(deg\*N\)\}", text)
    m = float(re.search(r"mass: ([\d.]+) kg", text).group(1))
    a = float(re.search(r"cg_to_front_axle: ([\d.]+) m", text).group(1))
    L = float(re.search(r"wheelbase: ([\d.]+) m", text).group(1))
    fz0 = 0.5 * m * G * (L - a) / L  # front static wheel load (4877 N in the file's hand check)
    check("sedan: static front wheel load 4877 N (the design file's hand check)", abs(fz0 - 4877) < 1, fz0)
    tyre = series(d, "tyre-fy")
    c1, c2 = float(c[0][0]) * 180 / math.pi, float(c[0][1]) * 180 / math.pi
    ok, detail = bool(c), []
    for i, k in enumerate((0.5, 1.0, 1.5)):
        fz = k * fz0
        got = tyre.get(f"front, Fz {fz:.0f} N", [])
        want = [(c1 * fz + c2 * fz * fz) * math.radians(x) for x, _ in got]
        ok &= len(got) > 10 and all(close(y, w) for (_, y), w in zip(got, want))
        detail.append((fz, got[-1:] if got else None, want[-1:]))
    check("tyre-fy: the simple tyre is (c1 Fz + c2 Fz^2) x slip at three front loads", ok, detail)
    trail = series(d, "tyre-trail")
    check("tyre-trail: the design's constant pneumatic trail (28 mm front)",
          trail.get("front, every load") and all(y == 28.0 for _, y in trail["front, every load"]),
          list(trail))
    return d


OVERLAP_JS = r"""
(function () {
  var out = [], figs = document.querySelectorAll('svg');
  for (var f = 0; f < figs.length; f++) {
    var svg = figs[f], fig = svg.closest('figure'), id = fig ? fig.id : 'svg' + f;
    var texts = svg.querySelectorAll('text'), boxes = [];
    for (var i = 0; i < texts.length; i++) {
      var t = texts[i], s = t.textContent.trim();
      if (!s || (s.length == 1 && !/[A-Za-z0-9]/.test(s))) continue; /* markers are glyphs */
      var b = t.getBBox(), m = t.getCTM(), xs = [], ys = [];
      [[b.x, b.y], [b.x + b.width, b.y], [b.x, b.y + b.height],
       [b.x + b.width, b.y + b.height]].forEach(function (c) {
        xs.push(m.a * c[0] + m.c * c[1] + m.e);
        ys.push(m.b * c[0] + m.d * c[1] + m.f);
      });
      boxes.push({s: s, x0: Math.min.apply(null, xs), x1: Math.max.apply(null, xs),
                  y0: Math.min.apply(null, ys), y1: Math.max.apply(null, ys)});
    }
    for (var i = 0; i < boxes.length; i++)
      for (var j = i + 1; j < boxes.length; j++) {
        var a = boxes[i], c = boxes[j];
        var w = Math.min(a.x1, c.x1) - Math.max(a.x0, c.x0);
        var h = Math.min(a.y1, c.y1) - Math.max(a.y0, c.y0);
        if (w > 1 && h > 1)
          out.push({chart: id, a: a.s, b: c.s, w: +w.toFixed(1), h: +h.toFixed(1)});
      }
  }
  var pre = document.createElement('pre');
  pre.id = 'kcs-overlaps';
  pre.textContent = JSON.stringify({charts: figs.length, texts: document.querySelectorAll('svg text').length,
                                    overlaps: out});
  document.body.appendChild(pre);
})();
"""


def measure_overlaps(exe, page_html, work):
    """Chromium's measure of a page with the script: {charts, texts, overlaps} or None."""
    page = os.path.join(work, "overlap.html")
    with open(page, "w") as f:
        f.write(page_html.replace("</body>", "<script>" + OVERLAP_JS + "</script></body>"))
    cmd = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           "--user-data-dir=" + os.path.join(work, "chrome"), "--dump-dom", "file://" + page]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
    m = re.search(r'<pre id="kcs-overlaps">(.*?)</pre>', p.stdout, re.S)
    return json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&")) if m else None


def test_overlaps(tmp, reports):
    exe = shutil.which("chromium")
    check("chromium is installed (tools/deps.sh installs it for the tests)", exe)
    if not exe:
        return
    # The measure itself: two labels drawn on top of each other must be reported, two apart not.
    probe = ('<html><body><figure id="probe"><svg xmlns="http://www.w3.org/2000/svg" width="300" '
             'height="100"><text x="10" y="50" font-size="15">overlapping label</text>'
             '<text x="40" y="55" font-size="15">another label</text>'
             '<text x="10" y="90" font-size="15">apart</text></svg></figure></body></html>')
    r = measure_overlaps(exe, probe, tmp)
    check("the overlap measure finds two texts drawn over each other, and only them",
          r and [(o["a"], o["b"]) for o in r["overlaps"]] == [("overlapping label", "another label")], r)
    for name, d in reports:
        page = os.path.join(d, "index.html")
        if not os.path.isfile(page):
            check(f"{name}: index.html to measure", False)
            continue
        r = measure_overlaps(exe, open(page).read(), tmp)
        n_svg = len(os.listdir(os.path.join(d, "plots")))
        check(f"{name}: Chromium measured every chart's text", r and r["charts"] == n_svg and r["texts"] > 10 * n_svg,
              r and (r["charts"], n_svg, r["texts"]))
        if not r:
            continue
        known = [o for o in r["overlaps"] if o["chart"] in KNOWN_OVERLAPS]
        other = [o for o in r["overlaps"] if o["chart"] not in KNOWN_OVERLAPS]
        check(f"{name}: no two text boxes of a chart overlap", not other, other[:6])
        for chart in sorted({o["chart"] for o in known}):
            check(f"{name}: {chart}: text boxes overlap", False,
                  [o for o in known if o["chart"] == chart][:3], todo=KNOWN_OVERLAPS[chart])


def decode_path(d):
    """Absolute points of an SVG path of M, L, l, h and v steps (the report's relative form)."""
    pts, x, y = [], 0.0, 0.0
    for cmd, args in re.findall(r"([MLlhv])([^MLlhv]*)", d):
        v = [float(t) for t in re.findall(r"-?[0-9.]+", args)]
        if cmd in "ML":
            x, y = v[0], v[1]
        elif cmd == "l":
            x, y = x + v[0], y + v[1]
        elif cmd == "h":
            x += v[0]
        else:
            y += v[0]
        pts.append((x, y))
    return pts


def test_relative_paths(sedan_dir):
    """Chart paths are written as relative steps: decoded, every point stays on the page, and
    the K tangent curve of the sedan runs left to right inside the plot frame, one point per
    drawn sample (the frame is the axis box path, 'M81,70h512' and its sides)."""
    outside, bad_cmd = [], []
    for f in sorted(os.listdir(os.path.join(sedan_dir, "plots"))):
        svg = open(os.path.join(sedan_dir, "plots", f)).read()
        for d in re.findall(r' d="([^"]*)"', svg):
            if re.search(r"[^MLlhv0-9.,\- ]", d):
                bad_cmd.append((f, d[:40]))
                continue
            outside += [(f, p) for p in decode_path(d) if not (-0.05 <= p[0] <= 900.05 and -0.05 <= p[1] <= 500.05)]
    check("chart paths: only M, L, l, h, v steps", not bad_cmd, bad_cmd[:3])
    check("chart paths decoded: every point on the 900 x 500 pt page", not outside, outside[:3])
    svg = open(os.path.join(sedan_dir, "plots", "k-vs-ay.svg")).read()
    frame = [decode_path(d) for d in re.findall(r'stroke="#000000" fill="none" d="([^"]*)"', svg)]
    xs = [p[0] for pts in frame for p in pts]
    ys = [p[1] for pts in frame for p in pts]
    curve = [decode_path(d) for d in re.findall(r'stroke-width="2" stroke="#0072B2" fill="none" d="([^"]*)"', svg)]
    pts = curve[0] if curve else []
    check("k-vs-ay: the K tangent curve decodes left to right inside the frame",
          len(pts) > 10 and all(b[0] > a[0] for a, b in zip(pts, pts[1:])) and
          all(min(xs) - 0.05 <= x <= max(xs) + 0.05 and min(ys) - 0.05 <= y <= max(ys) + 0.05 for x, y in pts),
          (len(pts), pts[:3], pts[-3:]))


def test_usage():
    rc, out, _ = run("report", "--help")
    check("--compare is in the usage line", rc == 0 and re.match(
        r"usage: kcsteer report \(DESIGN \| SPEC\) \[-o DIR\] \[--compare FILE\]\.\.\.", out), out[:200])


def main():
    with tempfile.TemporaryDirectory() as tmp:
        test_usage()
        cmp_dir = test_compare(tmp)
        spec_dir = test_spec_overlay(tmp)
        sedan_dir = test_new_charts(tmp)
        test_relative_paths(sedan_dir)
        nl = os.path.join(tmp, "nl")
        report(nl, "sedan-nonlinear", "designs/sedan-nonlinear.yaml")
        test_overlaps(tmp, [("sedan", sedan_dir), ("sedan-nonlinear", nl), ("sedan-targets", spec_dir),
                            ("--compare", cmp_dir)])
    return 1 if tap.emit() else 0


sys.exit(main())
