#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# kcsteer optimise -o into another folder, from a base design with a tyre property file and
# K&C values from rig data (designs/sedan-measured.yaml):
#  - the written design is valid (`check` exits 0): its relative file names are rewritten
#    for the new folder, and a free field the base gives by a data source ({from: ...}) is
#    written as the optimised number in that source's place, not added a second time;
#  - the written design is the optimum: its K (kcsteer budget) equals the K optimise
#    reports, within the rounding optimise writes with (1 % of the target's tolerance);
#  - written beside the base design, every file name stays as written.
# usage: optimise_paths_test.py KCSTEER SOURCE_ROOT       (TAP output)
import json
import os
import re
import subprocess
import sys
import tempfile
import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
BASE = os.path.join(ROOT, "designs", "sedan-measured.yaml")


def run(*args, cwd=ROOT):
    p = subprocess.run([KCS, *args], cwd=cwd, stdin=subprocess.DEVNULL, capture_output=True,
                       text=True, timeout=600)
    return p.returncode, p.stdout, p.stderr


def spec_text(design):
    # K 2.9 to 3.1 deg/g by the front and rear roll steer, both given by rig data in the base.
    return ("name: paths\n"
            "design: %s\n"
            "objective: least_change\n"
            "free:\n"
            "  front.roll_steer: {min: -5 %%, max: 8 %%}\n"
            "  rear.roll_steer: {min: -8 %%, max: 5 %%}\n"
            "targets:\n"
            "  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1}\n" % design)


def k_of(path):
    rc, out, err = run("budget", path, "--format", "json")
    return json.loads(out)["K_deg_per_g"] if rc == 0 else None


def test_other_folder():
    with tempfile.TemporaryDirectory() as d:
        spec = os.path.join(d, "spec.yaml")
        with open(spec, "w", encoding="utf-8") as f:
            f.write(spec_text(BASE))
        os.mkdir(os.path.join(d, "out"))
        target = os.path.join(d, "out", "opt.yaml")
        rc, out, err = run("optimise", spec, "-o", target, "--format", "json")
        check("optimise -o into another folder: exit 0", rc == 0, err)
        if rc != 0:
            return
        k_opt = [t for t in json.loads(out)["targets"] if t["metric"] == "K_deg_per_g"][0]
        text = open(target, encoding="utf-8").read()
        rc, _, err = run("check", target)
        check("the written design is valid from its new folder", rc == 0, err)
        check("front.roll_steer: the number in place of its data source",
              "\n  roll_steer: {from:" not in text.split("\nrear:")[0] and
              text.count("\n  roll_steer:") == 2, text)
        body = "\n".join(l for l in text.splitlines() if not l.lstrip().startswith("#"))
        names = re.findall(r"(?:from|property_file): ([^,}\s#]+)", body)
        where = os.path.join(d, "out")
        check("every file name (%d) read from the new folder names an existing file" % len(names),
              len(names) >= 8 and all(os.path.isfile(os.path.join(where, n)) for n in names),
              names)
        k = k_of(target)
        # optimise writes each value to the digits that move no target by more than 1 % of
        # its tolerance (0.2 deg/g wide here): the budget of the file within 0.002 deg/g.
        value = k_opt["achieved"]
        check("budget of the written design = the optimum's K within 0.002 deg/g",
              k is not None and abs(k - value) <= 0.002, (k, value))


def test_same_folder():
    with tempfile.TemporaryDirectory() as d:
        base = os.path.join(d, "base.yaml")
        with open(BASE, encoding="utf-8") as f:
            body = f.read().replace("../data/", os.path.join(ROOT, "data") + "/")
        with open(base, "w", encoding="utf-8") as f:
            f.write(body)
        spec = os.path.join(d, "spec.yaml")
        with open(spec, "w", encoding="utf-8") as f:
            f.write(spec_text("base.yaml"))
        target = os.path.join(d, "opt.yaml")
        rc, _, err = run("optimise", spec, "-o", target, cwd=d)
        check("optimise -o beside the base: exit 0", rc == 0, err)
        text = open(target, encoding="utf-8").read() if rc == 0 else ""
        check("absolute file names kept as written",
              text.count(os.path.join(ROOT, "data") + "/") == body.count(os.path.join(ROOT, "data") + "/") - 2,
              text)
        rc, _, err = run("check", target, cwd=d)
        check("the written design is valid", rc == 0, err)


tap.run_tests(test_other_folder, test_same_folder)
sys.exit(1 if tap.emit(max_lines=12) else 0)
