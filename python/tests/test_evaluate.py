# SPDX-License-Identifier: MIT
"""Design.evaluate: the batch path against the scalar path (kcs_metric_eval one design at a
time) and against the command line, zero-copy inputs, the fallback, and Ctrl-C."""

import os
import signal
import threading
import traceback

import numpy as np
import pytest

import kcsteer

from conftest import ROOT, cli_json, close

# bench-batch's problem: the sedan with mass, CG position, tyre c1, axle stiffness, roll
# steer and lateral-force steer free.
FIELDS = ["vehicle.mass", "vehicle.cg_to_front_axle", "vehicle.cg_to_rear_axle",
          "front.tyre.cornering_stiffness.c1", "rear.tyre.cornering_stiffness.c1",
          "front.axle_cornering_stiffness", "rear.axle_cornering_stiffness", "front.roll_steer",
          "rear.roll_steer", "front.lateral_force_steer", "rear.lateral_force_steer"]
METRICS = ["K_deg_per_g", "Df_deg_per_g", "Dr_deg_per_g", "characteristic_speed_mps",
           "critical_speed_mps", "yaw_natural_frequency_hz", "yaw_damping_ratio",
           "static_margin", "yaw_rate_gain_per_s"]


def sedan():
    return kcsteer.load(os.path.join(ROOT, "designs", "sedan.yaml"))


def random_params(d, n, seed, spread=0.1):
    rng = np.random.default_rng(seed)
    p = {f: d[f] * (1 + spread * rng.uniform(-1, 1, n)) for f in FIELDS}
    # Rear roll steer from strongly into the turn to strongly out of it: understeer,
    # neutral and oversteer designs in one batch (out of the turn at the rear adds oversteer).
    p["rear.roll_steer"] = rng.uniform(-0.1, 0.6, n)
    return p


def same(a, b, rel=1e-12):
    a, b = np.asarray(a), np.asarray(b)
    fa, fb = np.isfinite(a), np.isfinite(b)
    assert np.array_equal(fa, fb), "NaN in different places"
    err = np.abs(a[fa] - b[fb]) / np.maximum(np.abs(b[fb]), 1e-300)
    return err.size == 0 or err.max() <= rel


def test_batch_equals_scalar_on_random_batches():
    d = sedan()
    p = random_params(d, 3000, 7)
    batch = d.evaluate(p, METRICS)
    scalar = d.evaluate(p, METRICS, path="scalar")
    assert batch.path == "batch" and scalar.path == "scalar"
    k = batch["K_deg_per_g"]
    assert (k > 0).any() and (k < 0).any(), "the batch has understeer and oversteer designs"
    assert np.isnan(batch["critical_speed_mps"][k > 0]).all()
    assert np.isnan(batch["characteristic_speed_mps"][k < 0]).all()
    assert np.array_equal(batch.status, scalar.status)
    for m in METRICS:
        assert same(batch[m], scalar[m]), m


def test_batch_equals_the_metric_of_the_edited_design():
    d = sedan()
    p = random_params(d, 25, 3)
    got = d.evaluate(p, METRICS)
    for i in range(25):
        for f in FIELDS:
            d[f] = p[f][i]
        for m in METRICS:
            want = d.metric(m)
            assert (np.isnan(want) and np.isnan(got[m][i])) or close(got[m][i], want, rel=1e-12), (m, i)


def test_evaluate_matches_cli_json_of_the_edited_file(tmp_path):
    """front.roll_steer = 6 % and rear.roll_steer = -2 % written into a copy of the design
    file: `kcsteer budget` of that file against evaluate on the original."""
    with open(os.path.join(ROOT, "designs", "sedan.yaml")) as f:
        text = f.read()
    assert "\n  roll_steer: 4 %" in text and "\n  roll_steer: -5 %" in text
    text = text.replace("\n  roll_steer: 4 %", "\n  roll_steer: 6 %").replace(
        "\n  roll_steer: -5 %", "\n  roll_steer: -2 %").replace("../", ROOT + "/")
    path = tmp_path / "edited.yaml"
    path.write_text(text)
    want = cli_json("budget", str(path))
    got = sedan().evaluate({"front.roll_steer": np.array([0.06]), "rear.roll_steer": np.array([-0.02])},
                           ["K_deg_per_g", "Df_deg_per_g", "Dr_deg_per_g", "characteristic_speed_mps"])
    for m in got:
        assert close(got[m][0], want[m]), m


def test_contiguous_float64_inputs_are_not_copied():
    d = sedan()
    x = np.linspace(0.0, 0.08, 1000)
    y = np.linspace(-0.08, 0.0, 1000)
    before = kcsteer._kcsteer.input_copies()
    r1 = d.evaluate({"front.roll_steer": x, "rear.roll_steer": y}, ["K_deg_per_g"])
    assert kcsteer._kcsteer.input_copies() == before
    # A strided view, float32 and a list must be converted: counted, same values.
    wide = np.repeat(x, 2)[::2]
    assert not wide.flags.c_contiguous or wide.base is not None
    strided = np.empty(2000)[::2]
    strided[:] = x
    r2 = d.evaluate({"front.roll_steer": strided, "rear.roll_steer": list(y)}, ["K_deg_per_g"])
    assert kcsteer._kcsteer.input_copies() == before + 2
    assert np.array_equal(r1["K_deg_per_g"], r2["K_deg_per_g"])
    r3 = d.evaluate({"front.roll_steer": x.astype(np.float32), "rear.roll_steer": y}, ["K_deg_per_g"])
    assert kcsteer._kcsteer.input_copies() == before + 3
    assert same(r3["K_deg_per_g"], d.evaluate({"front.roll_steer": x.astype(np.float32).astype(float),
                                               "rear.roll_steer": y}, ["K_deg_per_g"])["K_deg_per_g"])


def test_scalars_are_repeated():
    d = sedan()
    x = np.linspace(0.0, 0.08, 10)
    r = d.evaluate({"front.roll_steer": x, "rear.roll_steer": -0.02}, ["K_deg_per_g"])
    r2 = d.evaluate({"front.roll_steer": x, "rear.roll_steer": np.full(10, -0.02)}, ["K_deg_per_g"])
    assert np.array_equal(r["K_deg_per_g"], r2["K_deg_per_g"])
    one = d.evaluate({}, ["K_deg_per_g"])
    assert one["K_deg_per_g"].shape == (1,) and close(one["K_deg_per_g"][0], d.metric("K_deg_per_g"), 1e-13)


def test_fallback_where_the_batch_plan_refuses():
    d = sedan()
    x = np.linspace(0.02, 0.06, 7)
    r = d.evaluate({"front.roll_steer": x}, ["K_deg_per_g", "roll_gradient_deg_per_g"], ay=0.3)
    assert r.path == "scalar"
    for i in range(7):
        d["front.roll_steer"] = x[i]
        assert r["K_deg_per_g"][i] == d.metric("K_deg_per_g", ay=0.3)
    d.reset()
    with pytest.raises(kcsteer.Error) as e:
        d.evaluate({"front.roll_steer": x}, ["K_deg_per_g"], ay=0.3, path="batch")
    assert str(e.value) == "the batch path evaluates the budget at ay = 0 only (got 2.94199 m/s^2)"
    # A field that needs a roll solve per design, and a metric outside the batch path.
    r = d.evaluate({"front.track": np.array([1.5, 1.6])}, ["K_deg_per_g"])
    assert r.path == "scalar"
    for i, t in enumerate([1.5, 1.6]):
        d["front.track"] = t
        assert r["K_deg_per_g"][i] == d.metric("K_deg_per_g")
    d.reset()
    with pytest.raises(kcsteer.Error) as e:
        d.evaluate({"front.track": np.array([1.5, 1.6])}, ["K_deg_per_g"], path="batch")
    assert str(e.value) == ("the batch path cannot vary 'front.track' (it needs a per-design "
                            "roll or steering-system solve); evaluate such designs one at a time")
    r = d.evaluate({"front.roll_steer": x[:2]}, ["K_deg_per_g", "torque_gradient_0g_Nm_per_g"])
    assert r.path == "scalar"
    assert r["torque_gradient_0g_Nm_per_g"][0] == pytest.approx(
        kcsteer.load(os.path.join(ROOT, "designs", "sedan.yaml")).metric("torque_gradient_0g_Nm_per_g"))


def test_bad_arguments():
    d = sedan()
    with pytest.raises(KeyError) as e:
        d.evaluate({"front.rol_steer": np.zeros(3)}, ["K_deg_per_g"])
    assert e.value.args[0] == "unknown design field 'front.rol_steer'; did you mean 'front.roll_steer'?"
    with pytest.raises(KeyError) as e:
        d.evaluate({"front.roll_steer": np.zeros(3)}, ["K_deg_per"])
    assert e.value.args[0] == "unknown metric 'K_deg_per'; did you mean 'K_deg_per_g'?"
    with pytest.raises(kcsteer.Error) as e:
        d.evaluate({"front.roll_steer": np.zeros(3), "rear.roll_steer": np.zeros(4)}, ["K_deg_per_g"])
    assert str(e.value) == "'rear.roll_steer' has 4 values, the fields before it 3"
    with pytest.raises(ValueError):
        d.evaluate({"front.roll_steer": np.zeros((2, 2))}, ["K_deg_per_g"])


def test_threads_share_a_design():
    """The GIL is released while the library computes: two threads at once, right values."""
    d = sedan()
    p = random_params(d, 20000, 11)
    want = d.evaluate(p, METRICS, path="scalar")
    out = [None, None]

    def work(k):
        out[k] = d.evaluate(p, METRICS, path="batch" if k else "scalar", chunk=1000)

    ts = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join(120)
    for k in range(2):
        for m in METRICS:
            assert same(out[k][m], want[m]), m


def test_ctrl_c_stops_a_long_evaluate():
    """SIGINT to this process during a long evaluate: KeyboardInterrupt from inside it (the
    check between chunks). 4e6 designs on the scalar path take many seconds; the signal
    comes after 0.3 s."""
    d = sedan()
    n = 4_000_000
    x = np.full(n, 0.04)
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt) as e:
            d.evaluate({"front.roll_steer": x}, ["K_deg_per_g"], path="scalar", chunk=4096)
    finally:
        timer.cancel()
    frames = traceback.extract_tb(e.value.__traceback__)
    assert frames[-1].name == "evaluate" and frames[-1].filename.endswith(
        os.path.join("kcsteer", "__init__.py"))


def test_out_arrays_are_written_in_place_with_the_fresh_and_scalar_values():
    d = sedan()
    p = random_params(d, 2000, 11)
    fresh = d.evaluate(p, METRICS)
    scalar = d.evaluate(p, METRICS, path="scalar")
    out = {m: np.full(2000, 123.0) for m in METRICS}
    for _ in range(2):  # the second call reuses the arrays the first one filled
        r = d.evaluate(p, METRICS, out=out, chunk=512)
        assert r.path == "batch"
        for m in METRICS:
            assert r[m] is out[m]
            assert np.array_equal(out[m], fresh[m], equal_nan=True), m
            assert same(out[m], scalar[m]), m
        assert np.array_equal(r.status, scalar.status)
    # The scalar path writes into out= too.
    out2 = {m: np.zeros(2000) for m in METRICS}
    r = d.evaluate(p, METRICS, out=out2, path="scalar")
    for m in METRICS:
        assert r[m] is out2[m] and np.array_equal(out2[m], scalar[m], equal_nan=True), m


def test_out_is_checked_with_exact_messages():
    d = sedan()
    p = {"front.roll_steer": np.linspace(0.0, 0.2, 10)}
    ms = ["K_deg_per_g", "Df_deg_per_g"]

    def err(exc, out):
        with pytest.raises(exc) as e:
            d.evaluate(p, ms, out=out)
        return str(e.value)

    ok = lambda: np.zeros(10)  # noqa: E731
    assert err(TypeError, [ok(), ok()]) == "out must be a dict of numpy arrays, one per metric, not list"
    assert err(ValueError, {"K_deg_per_g": ok()}) == "out has no array for the metric 'Df_deg_per_g'"
    assert err(ValueError, {"K_deg_per_g": ok(), "Df_deg_per_g": ok(), "x": ok()}) == \
        "out has 'x', which is not one of the metrics"
    assert err(TypeError, {"K_deg_per_g": [0.0] * 10, "Df_deg_per_g": ok()}) == \
        "out['K_deg_per_g'] must be a numpy array, not list"
    assert err(TypeError, {"K_deg_per_g": np.zeros(10, np.float32), "Df_deg_per_g": ok()}) == \
        "out['K_deg_per_g'] must have dtype float64 (native byte order), not float32"
    assert err(TypeError, {"K_deg_per_g": ok(), "Df_deg_per_g": np.zeros(10, ">f8")}) == \
        "out['Df_deg_per_g'] must have dtype float64 (native byte order), not >f8"
    assert err(ValueError, {"K_deg_per_g": np.zeros(9), "Df_deg_per_g": ok()}) == \
        "out['K_deg_per_g'] must have shape (10,), one value per design"
    assert err(ValueError, {"K_deg_per_g": np.zeros((10, 1)), "Df_deg_per_g": ok()}) == \
        "out['K_deg_per_g'] must have shape (10,), one value per design"
    assert err(ValueError, {"K_deg_per_g": np.zeros(20)[::2], "Df_deg_per_g": ok()}) == \
        "out['K_deg_per_g'] must be contiguous"
    ro = ok()
    ro.flags.writeable = False
    assert err(ValueError, {"K_deg_per_g": ok(), "Df_deg_per_g": ro}) == "out['Df_deg_per_g'] is read-only"
    both = ok()
    assert err(ValueError, {"K_deg_per_g": both, "Df_deg_per_g": both}) == \
        "out['Df_deg_per_g'] shares memory with out['K_deg_per_g']"
    assert err(ValueError, {"K_deg_per_g": p["front.roll_steer"], "Df_deg_per_g": ok()}) == \
        "out['K_deg_per_g'] shares memory with the input 'front.roll_steer'"
    block = np.zeros(19)
    assert err(ValueError, {"K_deg_per_g": block[:10], "Df_deg_per_g": block[9:]}) == \
        "out['Df_deg_per_g'] shares memory with out['K_deg_per_g']"
    # A refused out= leaves the arrays untouched; out=None is the fresh-array path.
    keep = {"K_deg_per_g": np.full(10, 5.0), "Df_deg_per_g": np.zeros(9)}
    err(ValueError, keep)
    assert (keep["K_deg_per_g"] == 5.0).all()
    assert d.evaluate(p, ms, out=None)["K_deg_per_g"].shape == (10,)
