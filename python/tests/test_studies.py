# SPDX-License-Identifier: MIT
"""kcsteer.optimise and kcsteer.explore against `kcsteer optimise` / `kcsteer explore`, bad
specs with their exact diagnostics, and Ctrl-C during a long explore."""

import glob
import json
import os
import signal
import threading

import numpy as np
import pytest

import kcsteer

from conftest import ROOT, cli_json, cli_run, close


def test_optimise_matches_cli_json():
    want = cli_json("optimise", "specs/sedan-targets.yaml")
    r = kcsteer.optimise(os.path.join(ROOT, "specs", "sedan-targets.yaml"))
    assert r.met is (want["status"] == "met") and r.met
    assert r.violations == {}
    assert [p["path"] for p in r.params] == [p["path"] for p in want["free"]]
    d = kcsteer.load(os.path.join(ROOT, "designs", "sedan.yaml"))
    for p, w in zip(r.params, want["free"]):
        scale = d.field_info(p["path"])["default_scale"]  # the CLI writes design-file units
        assert close(p["optimum"] / scale, w["optimum"], rel=1e-9), p["path"]
        assert r.values[p["path"]] == p["optimum"]
        assert close(p["base"] / scale, w["base"], rel=1e-9)
    for t, w in zip(r.targets, want["targets"]):
        assert t["metric"] == w["metric"] and t["met"] == w["met"] and t["wanted"] == w["wanted"]
        assert close(t["achieved"], w["achieved"], rel=1e-9)
    assert r.iterations == want["iterations"]


def test_optimise_conflicting_targets_reports_violations():
    want = cli_json("optimise", "specs/sedan-infeasible.yaml", codes=(3,))  # 3: not met
    r = kcsteer.optimise(os.path.join(ROOT, "specs", "sedan-infeasible.yaml"))
    assert not r.met and r.elastic
    wv = {t["metric"]: t["violation"] for t in want["targets"] if not t["met"]}
    assert set(r.violations) == set(wv) and wv
    for m in wv:
        assert close(r.violations[m], wv[m], rel=1e-7), m


def test_explore_matches_cli_summary(tmp_path):
    summary = tmp_path / "s.json"
    rows = tmp_path / "rows.csv"
    res = cli_run("explore", "specs/sedan-tolerance.yaml", "--samples", "2000", "--seed", "5",
                  "-o", str(rows), "--summary", str(summary))
    assert res.returncode == 0, res.stderr.decode()
    want = json.loads(summary.read_text())
    r = kcsteer.explore(os.path.join(ROOT, "specs", "sedan-tolerance.yaml"), samples=2000, seed=5)
    assert r.samples.shape == (2000, 8) and r.values.shape == (2000, 2)
    assert close(r.yield_fraction, want["probability_all"], rel=1e-12)
    for t in want["targets"]:
        s = r.stats[t["metric"]]
        assert s["n"] == t["count"] and s["n_nan"] == t["non_finite"]
        for k, wk in [("mean", "mean"), ("std", "stddev"), ("min", "min"), ("max", "max")]:
            assert close(s[k], t[wk], rel=1e-9), (t["metric"], k)
    # Every row of the CLI's CSV: the same samples (design-file units there) and values.
    lines = rows.read_text().splitlines()
    header = lines[0].split(",")
    data = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    d = kcsteer.load(os.path.join(ROOT, "designs", "sedan.yaml"))
    for j, p in enumerate(r.params):
        scale = d.field_info(p)["default_scale"]
        col = data[:, header.index(p if not d.field_info(p)["default_unit"]
                                   else "%s [%s]" % (p, d.field_info(p)["default_unit"]))]
        assert np.allclose(r.samples[:, j] / scale, col, rtol=1e-10, atol=0)
    for j, m in enumerate(r.metrics):
        assert np.allclose(r.values[:, j], data[:, header.index(m)], rtol=1e-10, atol=0)
    assert np.array_equal(r.met, data[:, header.index("met_all")] == 1)
    assert np.array_equal(r.column("K_deg_per_g"), r.values[:, 0])


def test_explore_grid_and_bad_method():
    r = kcsteer.explore(os.path.join(ROOT, "specs", "sedan-tolerance.yaml"), method="grid", samples=256)
    assert r.samples.shape == (256, 8)  # 2 levels of 8 parameters
    with pytest.raises(kcsteer.Error) as e:
        kcsteer.explore(os.path.join(ROOT, "specs", "sedan-tolerance.yaml"), method="montecarl")
    assert str(e.value) == "method is grid, sobol, lhs or montecarlo, not 'montecarl'"


def test_every_bad_spec_gives_the_diagnostics_of_check_spec(monkeypatch):
    """tests/data/bad-spec/X.err is the exact stderr of `kcsteer check-spec X.yaml`."""
    monkeypatch.chdir(ROOT)
    files = sorted(glob.glob(os.path.join(ROOT, "tests", "data", "bad-spec", "*.yaml")))
    assert len(files) > 20
    wrong = []
    for path in files:
        rel = os.path.relpath(path, ROOT)
        with open(path[:-5] + ".err", encoding="utf-8") as f:
            want = f.read().splitlines()
        try:
            kcsteer.optimise(rel, max_iter=1)
            wrong.append("%s: accepted" % rel)
        except kcsteer.Error as e:
            if e.diagnostics != want:
                wrong.append("%s: %r != %r" % (rel, e.diagnostics, want))
    assert not wrong, "\n".join(wrong)


def interrupted_after(delay, study, *args, **kwargs):
    """SIGINT to this process @p delay s into study(*args, **kwargs): KeyboardInterrupt is
    raised, and SIGINT is Python's again afterwards."""
    timer = threading.Timer(delay, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            study(*args, **kwargs)
    finally:
        timer.cancel()
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_ctrl_c_stops_a_long_explore():
    """SIGINT during 1e6 Monte Carlo samples (several seconds): the library's stop flag ends
    the run and KeyboardInterrupt is raised; SIGINT is Python's again afterwards."""
    interrupted_after(0.3, kcsteer.explore, os.path.join(ROOT, "specs", "sedan-tolerance.yaml"),
                      samples=1_000_000)


def test_ctrl_c_stops_a_long_optimise():
    """SIGINT during a 2000-start optimisation (about a minute): the solver's stop pointer
    ends it after the current iteration, and KeyboardInterrupt is raised, no partial result."""
    interrupted_after(0.5, kcsteer.optimise, os.path.join(ROOT, "specs", "sedan-targets.yaml"),
                      starts=2000)
    # The next run is whole again.
    assert kcsteer.optimise(os.path.join(ROOT, "specs", "sedan-targets.yaml")).met


def test_ctrl_c_from_outside_stops_explore():
    """Ctrl-C as a terminal sends it: SIGINT to a python process inside a long explore. It
    ends with KeyboardInterrupt (a traceback; Python then dies of SIGINT, as it does for an
    uncaught KeyboardInterrupt), long before the run's end."""
    import subprocess
    import sys
    code = ("import sys, kcsteer\n"
            "print('started', flush=True)\n"
            "kcsteer.explore(sys.argv[1], samples=20_000_000)\n"
            "print('finished', flush=True)\n")
    p = subprocess.Popen([sys.executable, "-c", code, os.path.join(ROOT, "specs", "sedan-tolerance.yaml")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline() == "started\n"
    threading.Event().wait(0.5)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=300)  # a hang guard only
    assert "finished" not in out
    assert p.returncode in (1, -signal.SIGINT) and err.rstrip().endswith("KeyboardInterrupt"), err
