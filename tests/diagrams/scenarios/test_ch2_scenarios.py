"""Chapter 2 scenarios: the full 2.5.2 comparison (about 10 s) and a shortened 2.5.1 triangle."""

import time

import numpy as np
import pytest

from diagrams.scenarios import get, run_scenario
from diagrams.scenarios.readings import previous_overrides, score

COLS = [(i, c) for i in ("IAE", "ITAE") for c in ("x_e", "y_e", "theta_e")]


@pytest.fixture(scope="module")
def comparison(tmp_path_factory):
    out = tmp_path_factory.mktemp("ch2cmp")
    times = {}
    t0 = [time.perf_counter()]

    def tick(v):
        times[v] = time.perf_counter() - t0[0]
        t0[0] = time.perf_counter()

    run = run_scenario("thesis.ch2.comparison", out_dir=out, progress=tick)
    met = run["metrics"]["variants"]
    thesis = get("thesis.ch2.comparison").thesis
    print("\nvariant  wall[s] " + " ".join(f"{i}:{c:>7}" for i, c in COLS) + "   TV_tau")
    for v, mv in met.items():
        print(f"{v:7} {times[v]:6.1f}  " + " ".join(f"{mv[i][c]:11.4f}" for i, c in COLS)
              + f"   {mv['TV_tau'][0]:.0f}/{mv['TV_tau'][1]:.0f}   final {mv['final_error']}")
        print(f"{'(thesis)':7} {'':6}  " + " ".join(f"{thesis[v][i][c]:11.4f}" for i, c in COLS))
    return run, out


def test_comparison_files_and_shape(comparison):
    run, out = comparison
    met = run["metrics"]
    assert set(met["variants"]) == {"ISM", "ISMC", "FISM", "FFOISM"}
    for v in met["variants"].values():
        assert set(v["IAE"]) == {"x_e", "y_e", "theta_e"} and len(v["TV_tau"]) == 2
    assert set(met["thesis"]["ISM"]["IAE"]) == {"x_e", "y_e", "theta_e"}
    assert "leader" in met["readings"]
    for name in ("fig2_9_trajectories.png", "fig2_10_12_errors.png", "fig2_13_torques.png", "fig2_14_velocities.png"):
        assert (out / name).stat().st_size > 1000


def test_follower_converges_in_every_variant(comparison):
    run, _ = comparison
    for v, res in run["results"].items():
        e = res["f1form.e"]
        fin = np.abs(e[-1])
        print(v, "final |e| =", fin)
        assert fin[0] < 5e-3 and fin[1] < 5e-3 and fin[2] < 0.03, v
        assert np.abs(e[: len(e) // 10]).max() > 10 * fin[:2].max()


def test_ism_chatters_most(comparison):
    run, _ = comparison
    tv = {v: sum(m["TV_tau"]) for v, m in run["metrics"]["variants"].items()}
    assert all(tv["ISM"] > 2.0 * tv[v] for v in ("ISMC", "FISM", "FFOISM")), tv


def test_table_2_2_ranking_under_the_chosen_readings(comparison):
    """Pinned (defaults: fuzzy peak = 2 K, s_max = 0.1; 28 of the thesis' 36 ordered pairs): FFOISM <
    FISM < ISMC in every column; FFOISM and FISM below ISM on y_e and theta_e (IAE, ITAE). Not
    holding (no sound reading of the sweep gives them): any variant below ISM on x_e, and ISMC
    below ISM on y_e: the constant-gain sgn law keeps the smallest x_e."""
    met = comparison[0]["metrics"]["variants"]
    assert comparison[0]["params"]["fuzzy_peak"] == [20.0, 4.0]
    for i, c in COLS:
        assert met["FFOISM"][i][c] < met["FISM"][i][c] < met["ISMC"][i][c], (i, c)
    for i in ("IAE", "ITAE"):
        for c in ("y_e", "theta_e"):
            assert met["FFOISM"][i][c] < met["FISM"][i][c] < met["ISM"][i][c], (i, c)
        assert met["ISM"][i]["x_e"] < met["FFOISM"][i]["x_e"], i  # the thesis' claim that does not hold
        assert met["ISM"][i]["y_e"] < met["ISMC"][i]["y_e"], i
    assert score("thesis.ch2.comparison", met)["claims_held"] == 28


@pytest.fixture(scope="module")
def previous():
    """The comparison under the previous defaults (fuzzy peak = K, s_max = 0.1): the parameter set
    ``readings.previous_overrides``."""
    return run_scenario("thesis.ch2.comparison", previous_overrides("thesis.ch2.comparison"), figures=False)


def test_table_2_2_ranking_under_the_previous_readings(previous):
    """Pinned (previous defaults): FFOISM best against ISMC and FISM in every column, and against ISM in
    theta_e (IAE and ITAE). Not holding: FFOISM vs ISM on x_e and y_e (with c_B = K the fuzzy gain
    never exceeds ISM's constant K, and ISM's discontinuous switching rejects the disturbance
    better, at ~3x the torque total variation), FISM vs ISMC on theta_e IAE."""
    met = previous["metrics"]["variants"]
    assert previous["params"]["fuzzy_peak"] == [10.0, 2.0]
    for i, c in COLS:
        assert met["FFOISM"][i][c] < met["ISMC"][i][c], (i, c)
        assert met["FFOISM"][i][c] < met["FISM"][i][c] * 1.0001, (i, c)
    for i, c in [("IAE", "theta_e"), ("ITAE", "theta_e")]:
        assert met["FFOISM"][i][c] < met["ISM"][i][c], (i, c)


def test_triangle_short(tmp_path):
    run = run_scenario("thesis.ch2.triangle", {"t_end": 4.0}, out_dir=tmp_path)
    met = run["metrics"]["variants"]
    res = run["results"]["FFOISM"]
    for i in (1, 2):
        e = res[f"f{i}form.e"]
        print(f"follower {i}: final e = {e[-1]}, IAE = {met[f'follower{i}']['IAE']}")
        assert np.abs(e[-1, :2]).max() < 0.02
    assert (tmp_path / "fig2_5_trajectories.png").exists()
    assert get("thesis.ch2.triangle").defaults["follower_x0"] == -6.0
