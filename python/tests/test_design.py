# SPDX-License-Identifier: MIT
"""kcsteer.load, fields by path, and errors with their exact diagnostics."""

import glob
import math
import os
import subprocess
import sys

import pytest

import kcsteer

from conftest import ROOT


def test_load_file_and_read_fields_in_si(sedan_path):
    d = kcsteer.load(sedan_path)
    assert d.path == sedan_path
    # designs/sedan.yaml: roll_steer: 4 % -> 0.04 rad/rad; lateral_force_steer: 0.03 deg/kN
    # -> 0.03 * pi/180 / 1000 rad/N; cornering c1 0.28 1/deg -> 0.28 * 180/pi per rad.
    assert d["front.roll_steer"] == pytest.approx(0.04, rel=1e-15)
    assert d["rear.roll_steer"] == pytest.approx(-0.05, rel=1e-15)
    assert d["front.lateral_force_steer"] == pytest.approx(0.03 * math.pi / 180 / 1000, rel=1e-14)
    assert d["front.tyre.cornering_stiffness.c1"] == pytest.approx(0.28 * 180 / math.pi, rel=1e-14)
    info = d.field_info("front.lateral_force_steer")
    assert info["si_unit"] == "rad/N" and info["default_unit"] == "deg/kN"
    assert "front.roll_steer" in d.fields()


def test_load_text_equals_file(sedan_path):
    with open(sedan_path) as f:
        text = f.read()
    a = kcsteer.load(sedan_path)
    b = kcsteer.load(text.replace("../", os.path.dirname(ROOT) + "/"), name="sedan-text.yaml")
    assert b.path == "sedan-text.yaml"
    assert b.budget()["total"] == a.budget()["total"]


def test_write_field_changes_the_budget_row(sedan_path):
    d = kcsteer.load(sedan_path)
    b0 = d.budget()
    kp = b0.summary["roll_gradient_deg_per_g"]
    # budget.h: the roll_steer row is eps_i * Kp; with Kp in deg/g the row is eps * Kp deg/g.
    assert b0["roll_steer"]["front_deg_per_g"] == pytest.approx(0.04 * kp, rel=1e-12)
    d["front.roll_steer"] = 0.07
    assert d["front.roll_steer"] == 0.07
    b1 = d.budget()
    assert b1["roll_steer"]["front_deg_per_g"] == pytest.approx(0.07 * kp, rel=1e-12)
    # K moves by the change of that row alone.
    assert b1.K_deg_per_g - b0.K_deg_per_g == pytest.approx(0.03 * kp, rel=1e-9)
    d.reset()
    assert d["front.roll_steer"] == pytest.approx(0.04, rel=1e-15)


def test_unknown_field_is_a_key_error_with_a_suggestion(sedan_path):
    d = kcsteer.load(sedan_path)
    with pytest.raises(KeyError) as e:
        d["front.rol_steer"]
    assert e.value.args[0] == "unknown design field 'front.rol_steer'; did you mean 'front.roll_steer'?"
    with pytest.raises(KeyError) as e:
        d["front.rol_steer"] = 0.1
    assert e.value.args[0] == "unknown design field 'front.rol_steer'; did you mean 'front.roll_steer'?"


def test_out_of_range_write_is_refused(sedan_path):
    d = kcsteer.load(sedan_path)
    with pytest.raises(kcsteer.Error) as e:
        d["vehicle.mass"] = -5.0
    info = d.field_info("vehicle.mass")
    assert str(e.value) == "vehicle.mass: -5.0 kg is outside its range (%s kg)" % info["range"]
    assert d["vehicle.mass"] > 0


def test_error_is_a_value_error_with_located_diagnostics(tmp_path, sedan_path):
    with open(sedan_path) as f:
        text = f.read()
    assert "\n  roll_steer: 4 %" in text
    bad = text.replace("\n  roll_steer: 4 %", "\n  rol_steer: 4 %", 1)
    line = bad[:bad.index("rol_steer")].count("\n") + 1
    want = "bad.yaml:%d:3: error: unknown key 'rol_steer' in 'front'; did you mean 'roll_steer'?" % line
    with pytest.raises(ValueError) as e:
        kcsteer.load(bad, name="bad.yaml")
    assert isinstance(e.value, kcsteer.Error)
    assert e.value.diagnostics == [want]
    assert str(e.value) == want


def test_missing_file():
    with pytest.raises(kcsteer.Error) as e:
        kcsteer.load("no-such-design.yaml")
    assert e.value.diagnostics[0].startswith("no-such-design.yaml: error: ")


def bad_designs():
    return sorted(glob.glob(os.path.join(ROOT, "tests", "data", "bad", "*.yaml")))


def test_every_bad_design_gives_the_diagnostics_of_kcsteer_check(monkeypatch):
    """tests/data/bad/X.err is the exact stderr of `kcsteer check X.yaml` (hand-checked):
    kcsteer.load raises with the same lines."""
    monkeypatch.chdir(ROOT)
    wrong = []
    files = bad_designs()
    assert len(files) > 100
    for path in files:
        rel = os.path.relpath(path, ROOT)
        with open(path[:-5] + ".err", encoding="utf-8") as f:
            want = f.read().splitlines()
        try:
            kcsteer.load(rel)
            wrong.append("%s: loaded" % rel)
        except kcsteer.Error as e:
            if e.diagnostics != want:
                wrong.append("%s: %r != %r" % (rel, e.diagnostics, want))
    assert not wrong, "\n".join(wrong)


def test_warnings_are_those_of_kcsteer_check(monkeypatch):
    """tests/data/warn/X.err is the exact stderr of `kcsteer check --strict X.yaml` (the
    warnings as errors); Design.warnings() gives the same lines as warnings."""
    monkeypatch.chdir(ROOT)
    files = sorted(glob.glob(os.path.join(ROOT, "tests", "data", "warn", "*.yaml")))
    assert len(files) >= 5
    for path in files:
        rel = os.path.relpath(path, ROOT)
        with open(path[:-5] + ".err", encoding="utf-8") as f:
            want = [ln.replace(": error: ", ": warning: ", 1) for ln in f.read().splitlines()
                    if ": error: " in ln]
        assert kcsteer.load(rel).warnings() == want, rel


def test_load_takes_a_path_object(sedan_path):
    import pathlib
    d = kcsteer.load(pathlib.Path(sedan_path))
    assert d.path == sedan_path and d["rear.roll_steer"] == pytest.approx(-0.05, rel=1e-15)
    with pytest.raises(TypeError):
        kcsteer.load(b"designs/sedan.yaml")


def test_failed_loads_do_not_leak(root):
    """A failed load frees its diagnostics: each of them used to keep its error list (about
    4.8 kB a call, 96 MB over 20000 failed loads). Peak memory of a fresh interpreter after
    2000 failed loads and after 20000 more: a leak of even 1 kB a call would add 20 MB."""
    if "libasan" in os.environ.get("LD_PRELOAD", ""):
        pytest.skip("AddressSanitizer keeps freed memory in quarantine: peak memory is no "
                    "measure of a leak there")
    code = (
        "import resource, sys, kcsteer\n"
        "def fail(n):\n"
        "    for _ in range(n):\n"
        "        try:\n"
        "            kcsteer.load(sys.argv[1])\n"
        "        except kcsteer.Error:\n"
        "            pass\n"
        "        else:\n"
        "            raise SystemExit('the bad design loaded')\n"
        "fail(2000)\n"
        "before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
        "fail(20000)\n"
        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before)\n")
    bad = os.path.join(root, "tests", "data", "bad", "a-negative.yaml")
    r = subprocess.run([sys.executable, "-c", code, bad], capture_output=True, text=True,
                       timeout=600, env=dict(os.environ))
    assert r.returncode == 0, r.stderr
    assert int(r.stdout) < 20000, "peak memory grew by %s kB over 20000 failed loads" % r.stdout
