#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# kcsteer explore's statistics show where each target is evaluated, as optimise and the
# report do: an "at" column in the text table (the conditions as the spec writes them, the
# defaults 0 g and 100 km/h where a metric depends on a condition the spec leaves out, "-"
# where it depends on none) and "conditions" per target in the JSON summary.
# usage: explore_at_test.py KCSTEER SOURCE_ROOT      (TAP output)
import json
import os
import sys
import tempfile
import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
SPEC = "tests/data/explore/conditions.yaml"

# The spec's four targets and their conditions, written out by hand from the spec file.
WANT = [
    ("K_deg_per_g", "0.3 g, 120 km/h"),          # at_ay: 0.3 g, at_speed: 120 km/h
    ("yaw_damping_ratio", "0 g, 33.3 m/s"),      # at_speed: 33.3 m/s, ay at its default
    ("characteristic_speed_mps", "0 g, 100 km/h"),  # both at the defaults
    ("parking_effort_Nm", ""),                   # depends on no condition
]
HEADER = ("metric                                   at                           min          P5"
          "         P50         P95         max      stddev    P(met)")


def test_text_and_json():
    with tempfile.TemporaryDirectory() as d:
        summ = os.path.join(d, "s.json")
        rc, out, err = tap.run(KCS, "explore", SPEC, "--method", "grid", "--samples", "3",
                               "--no-rows", "--summary", summ, cwd=ROOT)
        check("explore exits 0", rc == 0, err)
        lines = err.splitlines()
        check("the table header has the at column", HEADER in lines, err)
        for metric, at in WANT:
            # metric in 40 columns, a space, the conditions ("-" for none) in 20 columns
            prefix = f"{metric:<40} {at or '-':<20} "
            row = [ln for ln in lines if ln.startswith(metric + " ")]
            check(f"text row of {metric} is at '{at or '-'}'",
                  len(row) == 1 and row[0].startswith(prefix), err)
        with open(summ) as f:
            targets = json.load(f)["targets"]
        check("the JSON summary has the four targets", len(targets) == 4, targets)
        for (metric, at), t in zip(WANT, targets):
            check(f"JSON conditions of {metric} are '{at}'",
                  t["metric"] == metric and t.get("conditions") == at, t)


tap.run_tests(test_text_and_json)
sys.exit(1 if tap.emit() else 0)
