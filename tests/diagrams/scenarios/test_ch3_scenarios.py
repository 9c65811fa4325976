"""thesis.ch3 scenarios: the hexagon reaches its offsets; Table 3.1's ranking."""

import numpy as np
import pytest

from diagrams.scenarios import get, run_scenario
from diagrams.scenarios.thesis.ch3 import THESIS_TABLE_3_1


@pytest.fixture(scope="module")
def hexagon():
    return run_scenario("thesis.ch3.hexagon", {"t_end": 12.0}, figures=False)


def test_every_follower_reaches_its_offset(hexagon):
    for c, row in hexagon["metrics"]["variants"].items():
        fe = np.array(list(row["final_position_error_m"].values()))
        print(c, "final |z_i - z_n - f_i| per robot [m]:", np.round(np.abs(fe).max(axis=1), 4))
        # SOCA has no leader-acceleration feed-forward: it lags the sinusoidal leader, and the
        # lag adds up along the tree (depth 4); DSMC and ADFOFTSMC cancel it.
        assert np.abs(fe).max() < {"SOCA": 0.3, "DSMC": 0.05, "ADFOFTSMC": 0.02}[c], c


def test_table_3_1_ranking_adfoftsmc_best(hexagon):
    v = hexagon["metrics"]["variants"]
    for idx in ("RMSE", "ISE", "ITSE", "ITAE", "IAE"):
        got = {c: v[c][idx]["E"] for c in v}
        print(idx, {c: f"{x:.4g}" for c, x in got.items()},
              "thesis", {c: THESIS_TABLE_3_1[c][idx]["E"] for c in v})
        assert got["ADFOFTSMC"] < got["DSMC"] < got["SOCA"], idx


def test_metrics_shape_and_thesis_table(hexagon):
    m = hexagon["metrics"]
    assert set(m["variants"]) == {"SOCA", "DSMC", "ADFOFTSMC"}
    assert set(m["thesis"]) == set(m["variants"])
    for c in m["thesis"]:
        assert set(m["thesis"][c]) == {"RMSE", "ISE", "ITSE", "ITAE", "IAE"}
    assert "indices" in m["readings"]
    assert get("thesis.ch3.hexagon").params()["t_end"] == 15.0


def test_scale_scenario_with_n(tmp_path):
    out = run_scenario("thesis.ch3.scale", {"n": 40, "t_end": 0.5, "topology": "ring"}, out_dir=tmp_path)
    assert out["results"]["ADFOFTSMC"]["robots.z"].shape[1] == 80
    assert any(str(p).endswith(".png") for p in out["files"])
