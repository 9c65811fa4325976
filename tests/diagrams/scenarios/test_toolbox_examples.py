"""The control toolbox's worked examples: each run as a scenario, its metrics against closed forms or
python-control, its figure written."""

import json
import math

import control
import numpy as np
import pytest

from diagrams.scenarios import get, run_scenario


def test_dc_motor_anti_windup_removes_the_overshoot_that_windup_causes(tmp_path):
    out = run_scenario("examples.dc_motor", {"t_end": 3.0}, tmp_path)
    m = json.loads((tmp_path / "metrics.json").read_text())["variants"]
    assert m == json.loads(json.dumps(out["metrics"]["variants"]))
    for aw in ("back-calculation", "clamping"):
        assert m[aw]["overshoot_percent"] < 0.5 and m[aw]["settling_time_s"] < 1.5
        assert abs(m[aw]["final_error_rad_s"]) < 1e-3 and m[aw]["saturated_s"] > 0.3  # the limit is reached
    assert m["no anti-windup"]["overshoot_percent"] > 10.0 and m["no anti-windup"]["settling_time_s"] is None
    assert (tmp_path / "step_response.png").stat().st_size > 10000
    # the motor's DC gain K / (b R + K^2): the steady command holds 1 rad/s at 10.01 V
    res = out["results"]["clamping"]
    assert res["pid.u"][-1, 0] == pytest.approx((0.1 * 1.0 + 0.01 ** 2) / 0.01, rel=1e-3)


def test_thermostat_switchings_match_the_closed_form_to_1e_9_s(tmp_path):
    from diagrams.scenarios.examples.thermostat import closed_form_switches

    out = run_scenario("examples.thermostat", {}, tmp_path)
    m = out["metrics"]["variants"]["relay"]
    p = get("examples.thermostat").params()
    assert m["switchings"] == len(closed_form_switches(p, p["t_end"])) >= 10
    assert m["max_error_vs_closed_form_s"] < 1e-9
    # the period of the limit cycle: tau (ln((Ta+K-lo)/(Ta+K-hi)) + ln((hi-Ta)/(lo-Ta)))
    period = 2.0 * (math.log((25 - 19) / (25 - 21)) + math.log((21 - 15) / (19 - 15)))
    assert m["period_s"] == pytest.approx(period, abs=1e-9)
    assert (tmp_path / "temperature.png").exists()


def test_pendulum_lqr_gain_is_python_controls_on_the_hand_linearised_pendulum(tmp_path):
    out = run_scenario("examples.pendulum_lqr", {}, tmp_path)
    m = out["metrics"]["variants"]["LQR"]
    mass, l, g, c = 0.5, 0.6, 9.81, 0.02
    A = [[0, 1], [g / l, -c / (mass * l * l)]]
    B = [[0], [1 / (mass * l * l)]]
    K, _, _ = control.lqr(A, B, np.diag([10.0, 1.0]), [[1.0]])
    np.testing.assert_allclose(m["K"], np.ravel(K), rtol=1e-9)
    assert max(m["closed_loop_poles_real"]) < 0 < max(m["open_loop_poles"])
    assert abs(m["final_angle_rad"]) < 1e-4 and m["max_torque_N_m"] <= 3.0
    assert (tmp_path / "pendulum.png").exists()


def test_an_exported_fmu_under_the_native_pid_runs_as_the_native_plant(tmp_path):
    pytest.importorskip("fmpy")
    out = run_scenario("examples.fmu_pid", {"t_end": 1.0}, tmp_path)
    assert list(out["metrics"]["variants"]) == ["native plant", "FMU plant (FMI 2.0 ME)"]
    assert out["metrics"]["max_speed_difference_rad_s"] < 1e-9
    assert (tmp_path / "step_response.png").exists()
