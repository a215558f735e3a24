# SPDX-License-Identifier: MIT
"""The analyses of a Design against the command line's JSON of the same design."""

import math
import os

import numpy as np
import pytest

import kcsteer

from conftest import ROOT, cli_json, close

DESIGNS = ["sedan", "buick-1949", "arbitrary-oversteer", "arbitrary-neutral", "coupe-rwd"]
DEG = 180.0 / math.pi


def design(name):
    return kcsteer.load(os.path.join(ROOT, "designs", name + ".yaml"))


@pytest.mark.parametrize("name", DESIGNS)
@pytest.mark.parametrize("ay", [0.0, 0.3])
def test_budget_matches_cli_json(name, ay):
    want = cli_json("budget", "designs/%s.yaml" % name, "--ay", str(ay))
    b = design(name).budget(ay=ay)
    for t in want["terms"]:
        assert close(b[t["name"]]["front_deg_per_g"], t["front_deg_per_g"]), t
        assert close(b[t["name"]]["rear_deg_per_g"], t["rear_deg_per_g"]), t
    assert list(b)[:len(want["terms"])] == [t["name"] for t in want["terms"]]
    for key in ["K_deg_per_g", "Df_deg_per_g", "Dr_deg_per_g", "characteristic_speed_mps",
                "critical_speed_mps", "static_margin", "stability_margin_Nm_per_rad",
                "neutral_steer_point_behind_front_axle_m", "roll_gradient_deg_per_g",
                "front_effective_cornering_stiffness_N_per_rad", "steering_stiffness_Nm_per_rad"]:
        assert close(b.summary[key], want[key]), key
    assert close(b["total"]["K_share_deg_per_g"], want["K_deg_per_g"])
    # The rows sum to Df and Dr (budget.h).
    rows = [r for k, r in b.items() if k != "total"]
    assert sum(r["front_deg_per_g"] for r in rows) == pytest.approx(want["Df_deg_per_g"], rel=1e-9)
    assert sum(r["rear_deg_per_g"] for r in rows) == pytest.approx(want["Dr_deg_per_g"], rel=1e-9)


def test_budget_records_are_flat_rows():
    b = design("sedan").budget()
    rec = b.records()
    assert len(rec) == len(b) == 11
    assert rec[0] == {"contribution": "tyre", **b["tyre"]}
    assert set(rec[-1]) == {"contribution", "front_deg_per_g", "rear_deg_per_g", "K_share_deg_per_g"}


def test_budget_with_traction_rows_matches_cli():
    want = cli_json("budget", "designs/sedan.yaml", "--ax", "0.2")
    b = design("sedan").budget(ax=0.2)
    assert close(b.K_deg_per_g, want["K_deg_per_g"])
    assert close(b.summary["longitudinal_accel_g"], 0.2)
    assert len(want["traction_terms"]) == 5  # the sedan's driveshafts: torque_steer listed
    for t in want["terms"] + want["traction_terms"]:
        assert close(b[t["name"]]["front_deg_per_g"], t["front_deg_per_g"]), t
        assert close(b[t["name"]]["rear_deg_per_g"], t["rear_deg_per_g"]), t
    assert len(b) == 10 + 5 + 1


def test_metric_agrees_with_budget():
    d = design("arbitrary-oversteer")
    b = d.budget()
    assert close(d.metric("K_deg_per_g"), b.K_deg_per_g, rel=1e-13)
    assert b.summary["characteristic_speed_mps"] is None  # oversteer: none
    assert math.isnan(d.metric("characteristic_speed_mps"))
    assert close(d.metric("critical_speed_mps"), b.summary["critical_speed_mps"], rel=1e-13)
    with pytest.raises(KeyError) as e:
        d.metric("K_deg_per")
    assert e.value.args[0] == "unknown metric 'K_deg_per'; did you mean 'K_deg_per_g'?"


@pytest.mark.parametrize("name", ["sedan", "arbitrary-oversteer"])
def test_dynamics_matches_cli_json(name):
    want = cli_json("dynamics", "designs/%s.yaml" % name, "--speeds", "10m/s,20m/s,100km/h,40m/s")
    got = design(name).dynamics([10, 20, "100 km/h", 40.0])
    assert isinstance(got["natural_frequency_hz"], np.ndarray)
    for k, w in enumerate(want["speeds"]):
        assert close(got["speed_mps"][k], w["speed_mps"])
        assert close(got["eigenvalue_1_re_per_s"][k], w["eigenvalues"][0]["re"])
        assert close(got["eigenvalue_2_im_per_s"][k], w["eigenvalues"][1]["im"])
        assert bool(got["stable"][k]) == w["stable"]
        for key in ["yaw_rate_gain_per_s", "lateral_acceleration_gain_mps2_per_rad",
                    "curvature_gain_per_m_rad", "sideslip_gain", "natural_frequency_hz",
                    "damping_ratio", "damped_frequency_hz"]:
            if w[key] is None:
                assert not np.isfinite(got[key][k]) or not w["stable"], key
            else:
                assert close(got[key][k], w[key]), (key, k)


def test_sweep_matches_cli_json():
    want = cli_json("sweep", "designs/sedan-nonlinear.yaml", "--step", "0.05")
    got = design("sedan-nonlinear").sweep(ay_step=0.05)
    pts = want["points"]
    assert len(got["ay_mps2"]) == len(pts)
    assert got["summary"]["stop"] == want["summary"]["stop"]
    for k, p in enumerate(pts):
        assert close(got["ay_mps2"][k], p["ay_mps2"])
        assert close(got["speed_mps"][k], p["speed_mps"])
        assert close(got["steer_rad"][k] * DEG, p["steer_deg"])
        assert close(got["sideslip_rad"][k] * DEG, p["sideslip_deg"])
        assert close(got["roll_rad"][k] * DEG, p["roll_deg"])
        assert close(got["front_slip_rad"][k] * DEG, p["front_slip_deg"])
        assert close(got["k_tangent_rad_per_mps2"][k] * DEG * 9.80665, p["K_tangent_deg_per_g"], rel=1e-9)


def test_sweep_other_tests_and_bad_name():
    d = design("sedan")
    want = cli_json("sweep", "designs/sedan.yaml", "--test", "constant-speed", "--speed", "80km/h",
                    "--step", "0.1")
    got = d.sweep("constant-speed", speed="80 km/h", ay_step=0.1)
    assert [close(a, p["radius_m"]) for a, p in zip(got["radius_m"][1:], want["points"][1:])] == \
        [True] * (len(want["points"]) - 1)
    with pytest.raises(kcsteer.Error) as e:
        d.sweep("constant-radus")
    assert str(e.value) == "test is constant-radius, constant-speed or constant-steer, not 'constant-radus'"


def test_steering_matches_cli_json():
    want = cli_json("steering", "designs/sedan.yaml")
    got = design("sedan").steering()
    w = want["vs_ay"]
    assert len(got["vs_ay"]["ay_mps2"]) == len(w["ay_g"])
    for k in range(len(w["ay_g"])):
        assert close(got["vs_ay"]["ay_mps2"][k] / 9.80665, w["ay_g"][k])
        assert close(got["vs_ay"]["torsion_bar_torque_nm"][k], w["torsion_bar_torque_Nm"][k])
        assert close(got["vs_ay"]["assist_pressure_pa"][k] / 1e6, w["assist_pressure_MPa"][k])
        assert close(got["vs_ay"]["steering_wheel_angle_rad"][k] * DEG, w["steering_wheel_angle_deg"][k])
    v = want["valve"]
    for k in range(len(v["torsion_bar_torque_Nm"])):
        assert close(got["valve"]["total_force_n"][k], v["total_force_N"][k])
    assert close(got["torque_gradient_0g_nm_per_mps2"] * 9.80665, want["torque_gradient_0g_Nm_per_g"])


def test_analysis_error_is_located(monkeypatch):
    """A model the analyses refuse: the error carries the key's place in the design file."""
    monkeypatch.chdir(ROOT)
    d = kcsteer.load("designs/sedan.yaml")
    # c1 ~ 0 leaves C = 2 c2 Fz^2 per axle (both tyres), c2 = -1.2e-5 1/(deg*N) of the
    # design, Fz = 4877 N per wheel: 2 * (-1.2e-5 * 180/pi) * 4877^2 = -3.27e4 N/rad.
    assert 2 * (-1.2e-5 * DEG) * 4877 ** 2 == pytest.approx(-3.27e4, rel=1e-3)
    d["front.tyre.cornering_stiffness.c1"] = 1e-9
    with pytest.raises(kcsteer.Error) as e:
        d.budget()
    assert e.value.diagnostics == [
        "designs/sedan.yaml:48:47: error: the front axle cornering stiffness is -3.27e+04 N/rad at "
        "the static load of 4877 N per wheel, not positive: c2 Fz^2 outweighs c1 Fz",
        "designs/sedan.yaml:37:9: note: vehicle.mass is here"]
