#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Plausibility warnings (docs/design-format.md "Plausible ranges"): every tests/data/warn
# file loads (exit 0) with exactly its warnings on stderr (X.err, which the `warnings`
# diagnostics test checks as errors under `check --strict`, with "error:" for "warning:");
# the warnings reach stderr from the analysis commands and from a spec's base design too;
# they change no result (a 16 t car's K against the hand formula); the bundled designs and
# specs give none; the JSON of check lists them; the doc's table is the generated one.
# usage: warnings_test.py KCSTEER SOURCE_ROOT       (TAP output)
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
WARN = os.path.join("tests", "data", "warn")


def kcs_command(*args):
    """The kcsteer command line, behind $KCS_WRAP when it is set."""
    return tap.kcs_command(KCS, *args)


def run(*args, cwd=ROOT):
    p = subprocess.run(kcs_command(*args), cwd=cwd, capture_output=True, text=True,
                       stdin=subprocess.DEVNULL, timeout=300)
    return p.returncode, p.stdout, p.stderr


def warnings_of(stem):
    """The expected warnings of tests/data/warn/STEM.yaml: its .err with error -> warning."""
    with open(os.path.join(ROOT, WARN, stem + ".err"), encoding="utf-8") as f:
        return re.sub(r"(?m)^([^ ]+:\d+:\d+): error: ", r"\1: warning: ", f.read())


def test_warn_files():
    stems = sorted(n[:-5] for n in os.listdir(os.path.join(ROOT, WARN)) if n.endswith(".yaml"))
    check("tests/data/warn has the cases", len(stems) >= 7, stems)
    for stem in stems:
        rel = os.path.join(WARN, stem + ".yaml")
        rc, out, err = run("check", rel)
        want = warnings_of(stem)
        check("%s: check exits 0 with exactly its warnings" % stem,
              rc == 0 and err == want and out.startswith(rel + ": ok: "),
              "exit %d\ngot:\n%s\nwant:\n%s" % (rc, err, want))


def test_exact_examples():
    # The two examples of the issue, spelled out here as well as in the .err files.
    rc, _, err = run("check", os.path.join(WARN, "valve-curve-75MPa.yaml"))
    check("75 MPa valve curve: the exact warning", err == (
        "tests/data/warn/valve-curve-75MPa.yaml:14:15: warning: steering.valve_curve.pressure: "
        "75 MPa is outside the range seen on production vehicles (0..16 MPa)\n"), err)
    rc, _, err = run("check", "--strict", os.path.join(WARN, "rack-friction-1e5.yaml"))
    check("1e5 N rack friction under --strict: an error, exit 1", rc == 1 and err == (
        "tests/data/warn/rack-friction-1e5.yaml:8:18: error: steering.rack_friction: 100000 N "
        "is outside the range seen on production vehicles (0..2000 N)\n"), err)
    # 1080 bare is N/rad per tyre: 1080 * pi / 180 = 18.8496 N/deg.
    check("a bare tyre stiffness is shown in N/deg: 1080 N/rad = 18.8496 N/deg",
          "front.tyre.cornering_stiffness: %.4f N/deg" % (1080 * math.pi / 180)
          in warnings_of("tyre-stiffness-per-rad"))


def test_commands_warn():
    rel = os.path.join(WARN, "mass-16t.yaml")
    want = warnings_of("mass-16t")
    for args in (["budget", rel], ["roll", rel], ["dynamics", rel, "--speeds", "20m/s"],
                 ["trim", rel, "--speed", "20m/s", "--ay", "0.1"],
                 ["sensitivity", rel, "--metric", "K_deg_per_g"]):
        rc, out, err = run(*args)
        check("%s prints the warning and succeeds" % args[0], rc == 0 and err == want and out,
              "exit %d: %s" % (rc, err))
    rc, out, err = run("compare", rel, "designs/buick-1949.yaml")
    check("compare warns about the design that has the value", rc == 0 and err == want, err)


def test_results_unchanged():
    """K of a 16 t car (a slip for 1.6 t) from the hand formula: the value is used as given."""
    rc, out, err = run("budget", os.path.join(WARN, "mass-16t.yaml"), "--format", "json")
    m, a, L, cf, cr = 16000.0, 1.05, 2.775, 120e3, 110e3
    b = L - a
    # K = Df - Dr with D = axle load per g / axle cornering stiffness (rad/g -> deg/g).
    k = (m * 9.80665 * b / L / cf - m * 9.80665 * a / L / cr) * 180 / math.pi
    got = json.loads(out)["K_deg_per_g"] if rc == 0 else None
    check("warned design: K = %.6f deg/g by hand" % k, got is not None and abs(got - k) < 1e-9 * abs(k),
          "got %r (exit %d, %s)" % (got, rc, err))
    # The rack friction does not enter the budget: the 1e5 N file's budget is that of the
    # same file with a plausible friction.
    with open(os.path.join(ROOT, WARN, "rack-friction-1e5.yaml"), encoding="utf-8") as f:
        text = f.read()
    with tempfile.TemporaryDirectory(prefix="kcs-warn-") as tmp:
        plain = os.path.join(tmp, "rack-friction-150.yaml")
        with open(plain, "w", encoding="utf-8") as f:
            f.write(text.replace("rack_friction: 1e5 N", "rack_friction: 150 N")
                    .replace("name: rack friction 1e5 N", "name: rack friction 150 N"))
        rc1, o1, e1 = run("budget", os.path.join(WARN, "rack-friction-1e5.yaml"), "--format", "json")
        rc2, o2, e2 = run("budget", plain, "--format", "json")
        j1, j2 = (json.loads(o) if o else {} for o in (o1, o2))
        for j in (j1, j2):  # the file and design names differ, and only they may
            j.pop("file", None)
            j.pop("design", None)
        check("a warning does not alter the output", rc1 == 0 and rc2 == 0 and j1 == j2 and j1
              and e1 and not e2, e1 + e2)


def test_bundled_clean():
    for name in sorted(os.listdir(os.path.join(ROOT, "designs"))):
        if name.endswith(".yaml"):
            rc, out, err = run("check", "--strict", os.path.join("designs", name))
            check("designs/%s: no warning" % name, rc == 0 and err == "", err)
    for name in sorted(os.listdir(os.path.join(ROOT, "specs"))):
        if name.endswith(".yaml"):
            rc, out, err = run("check-spec", "--strict", os.path.join("specs", name))
            check("specs/%s: no warning" % name, rc == 0 and err == "", err)


def test_spec_base_design():
    """A spec's base design warns through check-spec and optimise; --strict refuses it."""
    with tempfile.TemporaryDirectory(prefix="kcs-warn-") as tmp:
        with open(os.path.join(ROOT, "designs", "sedan.yaml"), encoding="utf-8") as f:
            design = f.read()
        design = design.replace("  rack_piston_area: 804 mm^2", "  rack_piston_area: 804 mm^2\n"
                                "  rack_friction: 1e5 N", 1)
        with open(os.path.join(tmp, "sedan.yaml"), "w", encoding="utf-8") as f:
            f.write(design)
        line = design[:design.index("rack_friction: 1e5")].count("\n") + 1
        with open(os.path.join(ROOT, "specs", "sedan-targets.yaml"), encoding="utf-8") as f:
            spec = re.sub(r"(?m)^design: .*$", "design: sedan.yaml", f.read())
        with open(os.path.join(tmp, "spec.yaml"), "w", encoding="utf-8") as f:
            f.write(spec)
        want = ("sedan.yaml:%d:18: warning: steering.rack_friction: 100000 N is outside the range "
                "seen on production vehicles (0..2000 N)\n" % line)
        rc, out, err = run("check-spec", "spec.yaml", cwd=tmp)
        check("check-spec: the base design's warning, exit 0", rc == 0 and err == want, err)
        rc, out, err = run("check-spec", "--strict", "spec.yaml", cwd=tmp)
        check("check-spec --strict: an error, exit 1", rc == 1 and err == want.replace(
            ": warning: ", ": error: ") and out == "", err)
        rc, out, err = run("optimise", "spec.yaml", "--format", "json", cwd=tmp)
        check("optimise prints the base design's warning", err.startswith(want) and rc == 0,
              "exit %d: %s" % (rc, err[:500]))


def test_json():
    rel = os.path.join(WARN, "rack-friction-1e5.yaml")
    rc, out, err = run("check", rel, "--format", "json")
    j = json.loads(out) if out else {}
    w = j.get("warnings") or [{}]
    check("check --format json: valid, the warning listed", rc == 0 and j["valid"] is True
          and j["diagnostics"] == [] and len(j.get("warnings", [])) == 1 and w[0].get("line") == 8
          and w[0].get("column") == 18 and w[0].get("message", "").startswith("steering.rack_friction: 100000 N"), out)
    rc, out, err = run("check", rel, "--strict", "--format", "json")
    j = json.loads(out) if out else {}
    check("check --strict --format json: invalid, the warning is a diagnostic",
          rc == 1 and j.get("valid") is False and len(j.get("diagnostics", [])) == 1
          and j.get("warnings") == [], out)


def test_doc_table():
    rc, table, err = run("schema", "--plausible", "--format", "md")
    with open(os.path.join(ROOT, "docs", "design-format.md"), encoding="utf-8") as f:
        doc = f.read()
    begin = "<!-- generated by: kcsteer schema --plausible --format md; do not edit this table -->\n"
    end = "<!-- end of the generated plausible ranges -->\n"
    inside = doc.split(begin, 1)[1].split(end, 1)[0] if begin in doc and end in doc else None
    check("docs/design-format.md's plausible ranges are `kcsteer schema --plausible --format md`",
          rc == 0 and inside == table, "regenerate the table between the markers")
    rows = [r for r in table.splitlines()[2:] if r.startswith("| ")]
    check("every plausible range has a source", rows and all(r.rstrip(" |").split(" | ")[-1].strip()
                                                             for r in rows))


def main():
    test_warn_files()
    test_exact_examples()
    test_commands_warn()
    test_results_unchanged()
    test_bundled_clean()
    test_spec_base_design()
    test_json()
    test_doc_table()
    tap.emit(max_lines=40)
    return 0


if __name__ == "__main__":
    sys.exit(main())
