"""Chapter-4 scenarios: convergence, chattering, Table 4.1's ranking under our readings.

Shortened t_end (the error has decayed well before): comparison 20 s, figure-eight 30 s.
"""

import json
import math

import numpy as np
import pytest

from diagrams.scenarios import get, names, run_scenario
from diagrams.scenarios.readings import previous_overrides
from diagrams.scenarios.thesis.ch4 import INDEX_NAMES, TABLE_4_1

T_CMP, T_EIGHT = 20.0, 30.0


@pytest.fixture(scope="module")
def comparison():
    return run_scenario("thesis.ch4.comparison", {"t_end": T_CMP}, figures=False)


@pytest.fixture(scope="module")
def comparison_unlimited():
    return run_scenario("thesis.ch4.comparison", {"t_end": T_CMP, "dpsm_limits": False}, figures=False)


def _table(title, variants):
    print(f"\n{title}")
    print(f"{'':>14}" + "".join(f"{n:>10}" for n in INDEX_NAMES))
    for k, v in variants.items():
        print(f"{k:>14}" + "".join(f"{v[n]['E_f']:10.4f}" for n in INDEX_NAMES))


def test_registered():
    assert {"thesis.ch4.figure_eight", "thesis.ch4.comparison"} <= set(names())
    sc = get("thesis.ch4.comparison")
    assert sc.thesis == TABLE_4_1 and sc.readings
    assert sc.defaults["circle_omega"] == pytest.approx(2 * math.pi / 50)
    assert sc.defaults["Ts"] == 0.1 and get("thesis.ch4.figure_eight").defaults["Ts"] == 0.05


def test_comparison_converges_and_chatter(comparison):
    v = comparison["metrics"]["variants"]
    for k in ("DSM", "DPSM"):
        print(f"\n{k}: final E_f = {v[k]['final_error']:.3e}, final e = {v[k]['final_e']}, "
              f"TV_U = {v[k]['TV_U']}, TV_U (2nd half) = {v[k]['TV_U_second_half']}, "
              f"max|U| = {v[k]['U_max_abs']}")
        assert v[k]["final_error"] < 1e-4
        assert v[k]["max_E_f_last_window"] < 1e-4
    # DPSM (with (4.27)) chatters less: smaller total variation of both commands
    assert all(a < b for a, b in zip(v["DPSM"]["TV_U"], v["DSM"]["TV_U"]))
    # ... but only through the transient: once converged neither law chatters (eps Ts
    # sign(S) is ~1e-3 per step here) and the second-half variations are the same.
    np.testing.assert_allclose(v["DPSM"]["TV_U_second_half"], v["DSM"]["TV_U_second_half"], rtol=0.05)
    assert v["DPSM"]["U_max_abs"][0] <= 0.4 + 1e-12 and v["DPSM"]["U_max_abs"][1] <= 1.8 + 1e-12


def test_table_4_1_ranking_under_our_reading(comparison, comparison_unlimited):
    """Table 4.1 ranks DPSM better in every index.  Under our readings it does
    NOT hold: with (4.27) the DPSM's v is held at 0.4 m/s for the first ~4 s
    while the unlimited DSM commands up to ~3.8 m/s, 13 rad/s, so the DSM
    converges faster and wins every index; without limits the two laws are
    nearly the same (DSM marginally better).  Pinned so a change is noticed."""
    v = comparison["metrics"]["variants"]
    u = comparison_unlimited["metrics"]["variants"]
    _table("Table 4.1 (thesis)", TABLE_4_1)
    _table(f"ours, t_end = {T_CMP} s, DPSM with (4.27)", v)
    _table(f"ours, t_end = {T_CMP} s, DPSM unlimited", u)
    for n in INDEX_NAMES:
        assert v["DSM"][n]["E_f"] < v["DPSM"][n]["E_f"], n      # thesis' ranking reversed
        assert u["DPSM"][n]["E_f"] == pytest.approx(u["DSM"][n]["E_f"], rel=0.03), n  # README: within 3 % (ITSE 2.7 %)


def test_table_4_1_ranking_under_the_previous_readings():
    """The previous defaults (Ts = 0.05 s, the parameter set ``readings.previous_overrides``): the same
    reversal, DSM better in every index."""
    prev = previous_overrides("thesis.ch4.comparison")
    assert prev["Ts"] == 0.05 != get("thesis.ch4.comparison").defaults["Ts"]
    v = run_scenario("thesis.ch4.comparison", {**prev, "t_end": T_CMP}, figures=False)["metrics"]["variants"]
    _table(f"ours, t_end = {T_CMP} s, previous readings (Ts = 0.05 s)", v)
    for n in INDEX_NAMES:
        assert v["DSM"][n]["E_f"] < v["DPSM"][n]["E_f"], n


def test_figure_eight_converges_within_limits(tmp_path):
    out = run_scenario("thesis.ch4.figure_eight", {"t_end": T_EIGHT}, out_dir=tmp_path)
    v = out["metrics"]["variants"]["DPSM"]
    print(f"\nfigure-eight DPSM: final E_f = {v['final_error']:.3e}, TV_U = {v['TV_U']}, "
          f"max|U| = {v['U_max_abs']}")
    assert v["final_error"] < 1e-4
    U = out["results"]["DPSM"]["ctrl.U"]
    assert np.all(np.abs(U) <= np.array([0.4, 1.8]) + 1e-12)
    files = {p.name for p in out["files"]}
    assert {"fig4_2_trajectory.png", "fig4_3_errors.png", "fig4_4_velocities.png",
            "metrics.json"} <= files
    met = json.loads((tmp_path / "metrics.json").read_text())
    assert "readings" in met and met["variants"]["DPSM"]["MSE"]["E_f"] > 0


def test_comparison_files(tmp_path):
    out = run_scenario("thesis.ch4.comparison", {"t_end": 5.0}, out_dir=tmp_path)
    files = {p.name for p in out["files"]}
    assert {"fig4_5_trajectories.png", "fig4_6_errors.png", "fig4_7_velocities.png",
            "result_DSM.csv", "result_DPSM.csv"} <= files
    met = json.loads((tmp_path / "metrics.json").read_text())
    assert set(met["thesis"]) == {"DSM", "DPSM"} and set(met["thesis"]["DSM"]) == set(INDEX_NAMES)


@pytest.mark.parametrize("name", ["thesis.ch4.figure_eight", "thesis.ch4.comparison"])
def test_error_series_is_formation_error_at_every_logged_row(name):
    """error_series (the metrics' e) row by row from the logged arrays, with and without dU_l."""
    from blocks.thesis.ch4.error_model import formation_error
    from diagrams.scenarios.thesis.ch4 import error_series

    run = run_scenario(name, {"t_end": 0.5}, figures=False)
    p = run["params"]
    for res in run["results"].values():
        dU = res["leader.dU"] if "leader.dU" in res else np.zeros_like(res["leader.U"])
        want = [formation_error(res["leader.q"][i], res["leader.U"][i], res["follower.q"][i], p["L_d"], p["psi_d"],
                                dU[i]).e for i in range(len(res.time))]
        got = error_series(res, p)
        assert got.shape == (len(res.time), 3) and np.array_equal(got, np.array(want))
