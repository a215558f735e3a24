#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# kcsteer report as a document a programme team takes as it is: the front page (key figures
# in programme units, "none" with a reason, a spec's targets), the linked table of contents,
# labels that are names with units, a frictionless design's torque chart and loop widths,
# chart axes (a limit clipped and marked, a degenerate range, marker labels clear of the
# curves, legends inside the page, captions as sentences) measured in headless Chromium, and
# the print layout (CSS rules, A4 table widths measured, a printed PDF without blank pages).
# usage: report_front_test.py KCSTEER SOURCE_ROOT       (TAP output)
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import zlib
import tap
from tap import check
from fixtures import md_table, read_text

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def run(*args, timeout=300):
    return tap.run(KCS, *args, cwd=ROOT, timeout=timeout)


def close(a, b, rel):
    return a is not None and b is not None and abs(a - b) <= rel * max(abs(a), abs(b))


def num(cell):
    m = re.match(r"^[-+]?[0-9.]+(e[-+]?[0-9]+)?", cell or "")
    return float(m.group(0)) if m else None


def report(tmp, name, *args):
    out = os.path.join(tmp, name)
    rc, _, err = run("report", *args, "-o", out)
    check(f"{name}: report written", rc in (0, 3) and os.path.isfile(os.path.join(out, "report.md")), err)
    md = read_text(os.path.join(out, "report.md"))
    page = read_text(os.path.join(out, "index.html"))
    return out, md, page


def two_dof(m, iz, a, b, cf, cr, u):
    """Natural frequency (Hz) and damping of the 2-DOF (sideslip, yaw) state matrix, written
    out from the equations of motion (Gillespie ch. 6): x' = A x, x = (v, r)."""
    a11 = -(cf + cr) / (m * u)
    a12 = -(a * cf - b * cr) / (m * u) - u
    a21 = -(a * cf - b * cr) / (iz * u)
    a22 = -(a * a * cf + b * b * cr) / (iz * u)
    det, tr = a11 * a22 - a12 * a21, a11 + a22
    wn = math.sqrt(det)
    return wn / (2 * math.pi), -tr / (2 * wn)


def test_key_figures_buick(tmp):
    """The Buick (linear 2-DOF, axle stiffnesses only): K, the characteristic speed and the
    yaw mode at 100 km/h by hand; no steering, no roll data, linear tyres: "none" and why."""
    _, md, _ = report(tmp, "buick", "designs/buick-1949.yaml")
    rows = {r[0]: r for r in md_table(md, "figure | unit | value")}
    check("buick: key figures table", len(rows) == 8, list(rows))
    m, iz, a, b, cf, cr, g = 2045.0, 5428.0, 1.488, 1.712, 77850.0, 76510.0, 9.80665
    L = a + b
    k = m / L * (b / cf - a / cr)  # rad/(m/s^2): the front minus rear axle compliance
    k_deg_g = k * g * 180 / math.pi
    r = rows.get("understeer gradient K")
    check("buick: K in deg/g by hand (0.913, the notes' 0.91)",
          r and r[1] == "deg/g" and close(num(r[2]), k_deg_g, 1e-3) and "(understeer)" in r[2], (r, k_deg_g))
    r = rows.get("characteristic or critical speed")
    vch = math.sqrt(L / k) * 3.6
    check("buick: characteristic speed sqrt(L/K) in km/h",
          r and r[1] == "km/h" and close(num(r[2]), vch, 1e-3) and "(characteristic)" in r[2], (r, vch))
    fn, zeta = two_dof(m, iz, a, b, cf, cr, 100 / 3.6)
    r = rows.get("yaw natural frequency at 100 km/h")
    check("buick: yaw natural frequency at 100 km/h from the state matrix",
          r and r[1] == "Hz" and close(num(r[2]), fn, 1e-3), (r, fn))
    r = rows.get("yaw damping ratio at 100 km/h")
    check("buick: yaw damping at 100 km/h from the state matrix", r and close(num(r[2]), zeta, 1e-3), (r, zeta))
    for key in ("steering sensitivity at 0 g", "torque gradient at 0 g"):
        check(f"buick: {key} is none: no steering ratio",
              rows.get(key, [0, 0, ""])[2] == "none (no steering ratio in the design)", rows.get(key))
    check("buick: roll gradient none, with why",
          rows.get("roll gradient", [0, 0, ""])[2] == "none (no roll gradient or roll stiffness in the design)",
          rows.get("roll gradient"))
    check("buick: no limit with linear tyres, said so",
          rows.get("limit lateral acceleration at 100 km/h", [0, 0, ""])[2] == "none (linear tyres: no axle saturates)",
          rows.get("limit lateral acceleration at 100 km/h"))
    check("buick: the key figures come before the first section",
          md.find("## Key figures") >= 0 and md.find("## Key figures") < md.find("## Design summary"))


def test_key_figures_sedan(tmp, md):
    """The sedans against the calculator's other commands (oncentre, roll, sweep)."""
    rows = {r[0]: r for r in md_table(md, "figure | unit | value")}
    oc = json.loads(run("oncentre", "designs/sedan.yaml", "--format", "json")[1])["quasi_static"]
    r = rows.get("steering sensitivity at 0 g")
    check("sedan: steering sensitivity in g/100 deg as oncentre gives it",
          r and r[1] == "g/100 deg" and close(num(r[2]), oc["steering_sensitivity_0g_g_per_100deg"], 1e-3), r)
    r = rows.get("torque gradient at 0 g")
    check("sedan: torque gradient in N*m/g as oncentre gives it",
          r and r[1] == "N*m/g" and close(num(r[2]), oc["torque_gradient_0g_Nm_per_g"], 1e-3), r)
    sw = json.loads(run("sweep", "designs/sedan-nonlinear.yaml", "--test", "constant-speed",
                        "--format", "json")[1])["summary"]
    _, nmd, _ = report(tmp, "nonlinear", "designs/sedan-nonlinear.yaml")
    nrows = {r[0]: r for r in md_table(nmd, "figure | unit | value")}
    r = nrows.get("limit lateral acceleration at 100 km/h")
    check("nonlinear: limit ay and the axle as the constant-speed sweep finds them",
          r and r[1] == "g" and close(num(r[2]), sw["limit_ay_g"], 1e-3) and
          "the front axle saturates first (plough, limit understeer)" in r[2] and sw["limiting_axle"] == "front",
          (r, sw))
    return nmd


def test_key_figures_spec(tmp):
    """A spec: baseline and optimised columns and the targets with pass/fail and margin, all
    before the contents."""
    _, md, _ = report(tmp, "spec", "specs/sedan-targets.yaml", "--explore", "none")
    check("spec: key figures with baseline and optimised",
          bool(md_table(md, "figure | unit | baseline | optimised")))
    head = md.split("## Contents", 1)[0]
    check("spec: targets, pass/fail and margin before the contents",
          "| metric | at (ay, speed, frequency) | target | baseline | achieved | margin | result |" in head)
    rows = md_table(md, "metric | at (ay, speed, frequency) | target")
    k = [r for r in rows if r[0] == "`K_deg_per_g`"]
    # K is held on its lower limit (3 - 0.1 deg/g): the optimiser's ~1e-9 is no shortfall.
    check("spec: a met target on its limit reads margin 0, not a negative number",
          k and k[0][5] == "0 deg/g (on the limit)" and k[0][6] == "pass", k)


def slug_github(text, seen):
    """GitHub's heading anchors (github-slugger): lower case, punctuation removed but '-'
    and '_', spaces to '-', a repeat gets -1, -2, ..."""
    s = re.sub(r"[^\w\- ]", "", text.replace("`", "").lower()).replace(" ", "-")
    n = seen.get(s, 0)
    seen[s] = n + 1
    return s if n == 0 else f"{s}-{n}"


def test_contents(name, md, page):
    # the document's own ids (the inlined charts' clip-path ids are PLplot's)
    ids = set(re.findall(r'<(?:h[1-6]|figure|nav) id="([^"]+)"', page))
    nav = re.search(r'<nav class="toc" id="contents">(.*?)</nav>', page, re.S)
    check(f"{name}: HTML contents", nav is not None)
    hrefs = re.findall(r'href="#([^"]+)"', nav.group(1)) if nav else []
    check(f"{name}: every contents link has its anchor", hrefs and all(h in ids for h in hrefs),
          [h for h in hrefs if h not in ids])
    after = page.split("</nav>", 1)[-1]
    h2 = re.findall(r'<h[12] id="([^"]+)"', after)
    check(f"{name}: every section after the contents is listed", h2 == hrefs, (h2, hrefs))
    check(f"{name}: ids are unique", len(re.findall(r'<(?:h[1-6]|figure|nav) id="', page)) == len(ids))
    seen, slugs = {}, set()
    for line in md.splitlines():
        m = re.match(r"^#{1,6} (.*)$", line)
        if m:
            slugs.add(slug_github(re.sub(r"\\(.)", r"\1", m.group(1)), seen))
    toc = md.split("## Contents\n", 1)[-1].strip().split("\n\n", 1)[0] if "## Contents\n" in md else ""
    links = re.findall(r"\]\(#([^)]+)\)", toc)
    check(f"{name}: Markdown contents link every listed section", len(links) == len(hrefs), (links, hrefs))
    check(f"{name}: every Markdown link goes to a heading's anchor", links and all(l in slugs for l in links),
          [l for l in links if l not in slugs])


def test_labels(md, cmp_md):
    """What a person reads is a name with a unit: no key (a word with '_') in the first
    column of the key figures, on-centre, traction and side-by-side tables."""
    for header in ("figure | unit | value", "metric | unit | quasi-static | weave",
                   "row (deg/g) | front at +0.20 g"):
        rows = md_table(md, header)
        check(f"'{header}' rows are names", rows and not any("_" in r[0] for r in rows),
              [r[0] for r in rows if "_" in r[0]])
    rows = md_table(cmp_md, "row or metric | unit | sedan")
    keys = json.loads(run("compare", "designs/sedan.yaml", "designs/sedan-nonlinear.yaml",
                          "--format", "json")[1])
    check("side by side: every metric named in words", rows and not any("_" in r[0] for r in rows),
          [r[0] for r in rows if "_" in r[0]])
    check("side by side: a row for each metric of kcsteer compare", len(rows) >= 40, (len(rows), list(keys)[:5]))


def test_frictionless(tmp, md, nmd):
    d = os.path.join(tmp, "sedan")
    t = json.load(open(os.path.join(d, "data", "torque-vs-ay.json")))
    check("frictionless sedan: one torque line, not three identical",
          len(t["series"]) == 1, [s["label"] for s in t["series"]])
    check("and the caption says why", "The design has no steering friction, so the winding and "
          "returning branches are this same line." in md)
    n = json.load(open(os.path.join(tmp, "nonlinear", "data", "torque-vs-ay.json")))
    check("a design with friction keeps its winding and returning branches", len(n["series"]) == 3,
          [s["label"] for s in n["series"]])
    rows = {r[0]: r for r in md_table(md, "metric | unit | quasi-static | weave")}
    check("frictionless: the reversed deadband is 'none (no friction)', no negative width",
          rows.get("torque deadband", [""] * 4)[3] == "none (no friction)" and
          not re.search(r"deadband -[0-9]", md), rows.get("torque deadband"))


def svg_ticks(path, axis):
    """Tick labels of a PLplot chart: numbers drawn along the left (y) or bottom (x) edge."""
    svg = open(path).read()
    out = []
    for m in re.finditer(r"<text[^>]*transform=\"matrix\(([^)]*)\)\"[^>]*>(?:<tspan>)?([^<]*)<", svg):
        text = m.group(2).strip()
        if not re.fullmatch(r"-?[0-9.]+", text):
            continue
        e, f = [float(x) for x in m.group(1).split()[4:6]]
        out.append((e, f, text))
    if not out:
        return []
    if axis == "y":
        left = min(e for e, _, _ in out)
        return [t for e, _, t in out if abs(e - left) < 20]
    low = min(f for _, f, _ in out)  # the frame is drawn flipped: the bottom edge has the least f
    return [t for _, f, t in out if abs(f - low) < 5]


def test_axes(tmp, nmd):
    d = os.path.join(tmp, "nonlinear")
    ys = [float(t) for t in svg_ticks(os.path.join(d, "plots", "k-vs-ay.svg"), "y")]
    data = json.load(open(os.path.join(d, "data", "k-vs-ay.json")))
    k0 = data["series"][0]["y"][0]
    check("nonlinear K vs ay: the axis shows the useful range, not the runaway at the limit",
          ys and max(ys) <= 10 * k0 and max(max(s["y"]) for s in data["series"]) > 50 * k0, (ys, k0))
    sw = json.loads(run("sweep", "designs/sedan-nonlinear.yaml", "--format", "json")[1])["summary"]
    svg = open(os.path.join(d, "plots", "k-vs-ay.svg")).read()
    check("and the limit is marked with its value", f"limit {sw['limit_ay_g']:.3g} g (front axle)" in svg,
          sw["limit_ay_g"])
    check("and the caption says the axis is cut", "K grows without bound as the front axle saturates" in nmd)
    caps = re.findall(r"^\*Figure [0-9]+: (.*?)\* Data:", nmd, re.M)
    check("every caption is a sentence (ends with a full stop)", caps and all(c.endswith(".") for c in caps),
          [c for c in caps if not c.endswith(".")])
    spec = os.path.join(tmp, "spec-explore")
    rc, _, err = run("report", "specs/sedan-targets.yaml", "--samples", "64", "-o", spec)
    names = [json.load(open(os.path.join(spec, "data", f)))["xlabel"]
             for f in sorted(os.listdir(os.path.join(spec, "data"))) if f.startswith("hist-") and f.endswith(".json")]
    check("histograms: each target's metric named in words (a budget row too)",
          len(names) >= 5 and not any("_" in x for x in names) and
          "front roll steer budget row (deg/g)" in names, names)
    hist = json.load(open(os.path.join(spec, "data", "hist-2.json")))
    xs = hist["series"][0]["x"]
    ticks = svg_ticks(os.path.join(spec, "plots", "hist-2.svg"), "x")
    check("torque-gradient histogram: its samples are all but equal", max(xs) - min(xs) < 1e-4 * max(xs), xs[:3])
    check("so its axis gets a range with distinct tick labels",
          len(ticks) >= 3 and len(set(ticks)) == len(ticks), ticks)


# Runs in the page: every text of every chart inside its SVG, and each marker-line label
# (speeds, limits, target lines) clear of the curves and of the other labels.
CHART_JS = r"""<script>
var bad=[];
function inside(p,r){return p.x>r.left&&p.x<r.right&&p.y>r.top&&p.y<r.bottom;}
document.querySelectorAll('figure svg').forEach(function(svg){
  var id=svg.parentNode.id, box=svg.getBoundingClientRect(), texts=svg.querySelectorAll('text');
  texts.forEach(function(t){var r=t.getBoundingClientRect();
    if(r.width>0&&(r.right>box.right+0.5||r.left<box.left-0.5))bad.push(id+': "'+t.textContent+'" outside the chart');});
  var marks=[];
  texts.forEach(function(t){if(/^(characteristic speed|critical speed|limit |target )/.test(t.textContent))marks.push(t);});
  var curves=[];
  svg.querySelectorAll('path,polyline').forEach(function(p){var s=(p.getAttribute('stroke')||'').toUpperCase();
    if(s&&s!='#DDDDDD'&&s!='#000000'&&s!='NONE'&&(p.getAttribute('fill')||'none')=='none')curves.push(p);});
  marks.forEach(function(t,i){var r=t.getBoundingClientRect();
    curves.forEach(function(c){var m=c.getScreenCTM(),n=c.getTotalLength();
      for(var l=0;l<=n;l+=1){var q=c.getPointAtLength(l),p=svg.createSVGPoint();p.x=q.x;p.y=q.y;
        p=p.matrixTransform(m);if(inside(p,r)){bad.push(id+': "'+t.textContent+'" over a curve');return;}}});
    marks.forEach(function(u,j){if(j<=i)return;var s=u.getBoundingClientRect();
      if(r.left<s.right&&s.left<r.right&&r.top<s.bottom&&s.top<r.bottom)bad.push(id+': "'+t.textContent+'" over "'+u.textContent+'"');});
  });
});
document.body.setAttribute('data-bad',JSON.stringify(bad));
</script>"""


def chromium_dom(path, page, width=1200, extra_css=""):
    tmp = os.path.join(os.path.dirname(path), ".measure.html")
    with open(tmp, "w") as f:
        f.write(page.replace("</style>", extra_css + "\n</style>", 1).replace("</main>", "</main>" + CHART_JS + FIT_JS, 1))
    try:
        p = subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", f"--window-size={width},1000",
                            "--dump-dom", "file://" + tmp], capture_output=True, text=True, timeout=240)
    finally:
        os.unlink(tmp)
    return p.stdout


def dom_attr(dom, name):
    m = re.search(name + r'="([^"]*)"', dom)
    return json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&")) if m else None


def test_chart_text(name, path, page):
    dom = chromium_dom(path, page)
    bad = dom_attr(dom, "data-bad")
    check(f"{name}: chart texts inside their charts, marker labels clear of curves and labels",
          bad == [], bad)


# Runs in the page with the print rules applied at A4's text width: each table within the page.
FIT_JS = r"""<script>
var mm=document.querySelector('main').getBoundingClientRect(),fit=[];
document.querySelectorAll('table').forEach(function(t,i){var r=t.getBoundingClientRect();
  if(r.right>mm.right+1)fit.push([i,t.rows[0].cells.length,Math.round(r.right-mm.right)]);});
document.body.setAttribute('data-fit',JSON.stringify(fit));
</script>"""


def pdf_pages(path):
    """Per page of Chromium's (Skia) PDF: text-showing and painting operators in its content."""
    data = open(path, "rb").read()
    objs = {int(m.group(1)): m.group(2) for m in re.finditer(rb"(\d+) 0 obj\s*(.*?)endobj", data, re.S)}

    def stream(n):
        body = objs.get(n, b"")
        m = re.search(rb"stream\r?\n(.*?)\r?\nendstream", body, re.S)
        if not m:
            return b""
        # The dictionary's /Length, where it is a number, bounds the data: compressed bytes
        # may end in a CR, which the end-of-line pattern above would take away.
        n = re.search(rb"/Length\s+(\d+)(?!\s+\d+\s+R)", body[:m.start()])
        data = body[m.start(1):m.start(1) + int(n.group(1))] if n else m.group(1)
        return zlib.decompress(data) if b"/FlateDecode" in body[:m.start()] else data
    pages = []
    for n, body in sorted(objs.items()):
        if re.search(rb"/Type\s*/Page(?!s)", body):
            c = re.search(rb"/Contents\s*(\[[^\]]*\]|\d+ 0 R)", body)
            ops = b"".join(stream(int(r)) for r in re.findall(rb"(\d+) 0 R", c.group(1))) if c else b""
            pages.append((len(re.findall(rb"\bT[jJ]\b", ops)),
                          len(re.findall(rb"(?<![A-Za-z])(?:f\*?|S|B\*?|Do)(?![A-Za-z])", ops))))
    return pages


def test_print(name, path, page):
    check(f"{name}: print rules: @page margins, @media print", "@page{" in page and "@media print{" in page)
    css = re.search(r"@media print\{(.*)\}\n</style>", page, re.S)
    rules = css.group(1) if css else ""
    check(f"{name}: charts and captions do not split across pages", "figure," in rules and
          "break-inside:avoid" in rules)
    check(f"{name}: wide tables wrap their cells in print", "overflow-wrap:anywhere" in rules)
    # A4 less 12 mm margins is 186 mm = 703 CSS px: every table must fit that width.
    fit = dom_attr(chromium_dom(path, page, 703, rules), "data-fit")
    check(f"{name}: every table fits A4's width with the print rules", fit == [], fit)
    pdf = os.path.join(os.path.dirname(path), ".print.pdf")
    subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--no-pdf-header-footer",
                    "--print-to-pdf=" + pdf, "file://" + path], capture_output=True, timeout=240)
    pages = pdf_pages(pdf) if os.path.isfile(pdf) else []
    if os.path.isfile(pdf):
        os.unlink(pdf)
    figures = page.count("<figure ")
    check(f"{name}: printed to PDF, a sane page count (charts two or three a page)",
          figures / 3 <= len(pages) <= figures + 12, (len(pages), figures))
    check(f"{name}: no blank page (the last included)", pages and all(t > 0 for t, _ in pages), pages)


def main():
    tmp = tempfile.mkdtemp(prefix="kcs-front-")
    try:
        out, md, page = report(tmp, "sedan", "designs/sedan.yaml")
        test_key_figures_buick(tmp)
        nmd = test_key_figures_sedan(tmp, md)
        test_key_figures_spec(tmp)
        test_contents("sedan", md, page)
        cout, cmd_md, cpage = report(tmp, "compare", "designs/sedan.yaml", "--compare", "designs/sedan-nonlinear.yaml")
        test_contents("compare", cmd_md, cpage)
        check("compare: key figures per design", bool(md_table(cmd_md, "figure | unit | sedan | sedan-nonlinear")))
        sout, smd, spage = report(tmp, "spec-toc", "specs/sedan-targets.yaml", "--samples", "64")
        test_contents("spec", smd, spage)
        test_labels(md, cmd_md)
        test_frictionless(tmp, md, nmd)
        test_axes(tmp, nmd)
        if CHROMIUM:
            npage = open(os.path.join(tmp, "nonlinear", "index.html")).read()
            for name, d, pg in (("sedan", out, page), ("nonlinear", os.path.join(tmp, "nonlinear"), npage),
                                ("spec", sout, spage)):
                test_chart_text(name, os.path.join(d, "index.html"), pg)
            test_print("sedan", os.path.join(out, "index.html"), page)
            test_print("spec", os.path.join(sout, "index.html"), spage)
        else:
            check("# SKIP chromium not installed: chart text and print checks", True)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 1 if tap.emit() else 0


if __name__ == "__main__":
    sys.exit(main())
