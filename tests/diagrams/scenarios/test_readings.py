"""The thesis' open readings: the scoring against hand-made tables, the rule, the CLI verb end to end
on the small grid (short runs), its refusals, and the scenario defaults tied to the chosen readings."""

import csv
import json
import math

import pytest

from diagrams.__main__ import main
from diagrams.scenarios import get
from diagrams.scenarios import readings as rd
from diagrams.scenarios.report import readings_section


def _scaled(name, f):
    """The thesis' own table of scenario ``name`` with every figure passed through ``f``."""
    return {v: {i: {c: f(x) for c, x in comps.items()} for i, comps in idx.items()}
            for v, idx in get(name).thesis.items()}


@pytest.mark.parametrize("name, claims, columns", [("thesis.ch2.comparison", 36, 6),
                                                   ("thesis.ch4.comparison", 5, 5)])
def test_score_of_the_thesis_own_table_and_of_its_reversal(name, claims, columns):
    same = rd.score(name, _scaled(name, lambda x: x))
    assert (same["claims_held"], same["claims"], same["best_held"], same["columns"]) == (claims, claims, columns,
                                                                                         columns)
    assert same["log_distance"] == 0.0
    doubled = rd.score(name, _scaled(name, lambda x: 2 * x))  # the order kept, every figure a factor 2 off
    assert doubled["claims_held"] == claims and doubled["log_distance"] == pytest.approx(math.log(2))
    reversed_ = rd.score(name, _scaled(name, lambda x: 1 / x))  # every order reversed
    assert reversed_["claims_held"] == 0 and reversed_["best_held"] == 0
    assert all(c["held"] == 0 for c in reversed_["column"].values())


def test_score_by_hand_on_one_column_of_table_2_2():
    t = _scaled("thesis.ch2.comparison", lambda x: x)
    # IAE x_e: ISM best, then FFOISM, FISM, ISMC (thesis: FFOISM < FISM < ISMC < ISM)
    for v, x in (("ISM", 0.01), ("ISMC", 0.4), ("FISM", 0.3), ("FFOISM", 0.2)):
        t[v]["IAE"]["x_e"] = x
    s = rd.score("thesis.ch2.comparison", t)
    # held: FFOISM<FISM, FFOISM<ISMC, FISM<ISMC; not: the three "< ISM"
    assert s["column"]["IAE.x_e"] == {"held": 3, "claims": 6, "best": 0}
    assert s["claims_held"] == 33 and s["best_held"] == 5
    logs = [math.log(x / get("thesis.ch2.comparison").thesis[v]["IAE"]["x_e"])
            for v, x in (("ISM", 0.01), ("ISMC", 0.4), ("FISM", 0.3), ("FFOISM", 0.2))]
    assert s["log_distance"] == pytest.approx(sum(map(abs, logs)) / 24)


def test_table_4_1_distance_leaves_the_mse_out():
    t = _scaled("thesis.ch4.comparison", lambda x: x)
    t["DSM"]["MSE"]["E_f"] *= 100.0
    s = rd.score("thesis.ch4.comparison", t)
    assert s["log_distance"] == 0.0 and s["claims_held"] == 5


def test_the_rule_sound_first_then_claims_then_distance_then_previous():
    row = lambda label, sound, held, dist, prev=False: dict(label=label, sound=sound, claims_held=held,  # noqa
                                                            log_distance=dist, previous=prev)
    rows = [row("unsound", False, 36, 0.0), row("few", True, 10, 0.1), row("far", True, 20, 2.0),
            row("near", True, 20, 1.0), row("not run", True, None, None)]
    assert rd.choose(rows)["label"] == "near"
    rows.append(row("previous", True, 20, 1.0 + rd.TIE, prev=True))  # within the margin: kept
    assert rd.choose(rows)["label"] == "previous"
    rows[-1]["log_distance"] = 1.0 + 1.01 * rd.TIE  # beyond it: the closer one
    assert rd.choose(rows)["label"] == "near"
    rows.append(dict(row("two changes", True, 20, 1.0 - rd.TIE / 2), changed=2))
    assert rd.choose(rows)["label"] == "near"  # within the margin: the fewest changes ("near": 1)
    rows[-1]["log_distance"] = 1.0 - 1.01 * rd.TIE
    assert rd.choose(rows)["label"] == "two changes"
    assert rd.choose([row("unsound", False, 36, 0.0)]) is None


def test_grids_previous_and_chosen_readings_and_the_scenario_defaults():
    for name, t in rd.TABLES.items():
        full = rd.combinations(name, "full")
        assert len(full) == math.prod(len(r.values) for r in t.readings) <= 60
        assert t.previous in full and t.chosen in full and not rd.is_sound(t, t.chosen)
        small = rd.combinations(name, "small")
        assert small[0] == t.previous and small[-1] == t.chosen
        sc = get(name)
        for k, v in rd.chosen_overrides(name).items():  # the defaults are the chosen reading
            assert sc.defaults[k] == (tuple(v) if isinstance(sc.defaults[k], tuple) else v), (name, k)
        sc.params(rd.previous_overrides(name))  # the previous defaults are valid parameter values


def test_previous_overrides_give_the_previous_scenario_values():
    assert rd.previous_overrides("thesis.ch2.comparison") == {"fuzzy_peak": [10.0, 2.0], "fuzzy_s_max": [0.1, 0.1]}
    assert rd.previous_overrides("thesis.ch4.comparison") == {"Ts": 0.05, "equivalent": "hold", "dpsm_limits": True,
                                                              "dsm_limits": False, "t_end": 50.0}


@pytest.mark.parametrize("args, message", [
    (["thesis.ch3.hexagon"], "no declared readings for 'thesis.ch3.hexagon'; tables with readings: "
                             "thesis.ch2.comparison, thesis.ch4.comparison"),
    (["nope"], "no declared readings for 'nope'"),
    (["thesis.ch2.comparison", "--grid-size", "medium"], "grid size 'medium' must be one of small, full"),
    (["thesis.ch4.comparison", "--set", "t_end=5.0"], "t_end is swept by the readings of 'thesis.ch4.comparison'"),
    (["thesis.ch2.comparison", "--set", "K=[-1.0, 2.0]"], "parameter K = [-1.0, 2.0] must be a list of 2 finite"),
    (["thesis.ch4.comparison", "--workers", "0"], "--workers 0 must be a positive integer"),
])
def test_cli_readings_errors_name_the_value_and_write_nothing(args, message, tmp_path, capsys):
    assert main(["readings", *args, "--out", str(tmp_path / "X")]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "X").exists()


def test_report_section_refuses_a_missing_folder_and_points_to_the_command(tmp_path, capsys):
    from diagrams.scenarios.report import reproduce

    with pytest.raises(rd.ReadingsError, match="--readings .*nowhere: no such folder"):
        reproduce(tmp_path / "out", ["thesis.ch2.comparison"], progress=False, readings_dir=tmp_path / "nowhere")
    argv = ["reproduce", "--out", str(tmp_path / "out"), "--only", "examples.pid_msd", "--readings",
            str(tmp_path / "nowhere")]
    assert main(argv) == 2 and "no such folder" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
    lines = "\n".join(readings_section("thesis.ch4.comparison", tmp_path))
    assert "python -m diagrams readings thesis.ch4.comparison --out DIR/thesis.ch4.comparison" in lines
    assert "Chosen reading (the scenario's defaults): Ts = " in lines
    assert readings_section("thesis.ch3.hexagon") == []


def test_cli_readings_small_grid_end_to_end_resumes_and_feeds_the_report(tmp_path, capsys):
    """ch4's small grid, runs shortened to 1 s: every combination scored, the score the same as
    the run's own figures give, the same command again runs nothing, the report includes it."""
    name, folder = "thesis.ch4.comparison", tmp_path / "rd" / "thesis.ch4.comparison"
    argv = ["readings", name, "--out", str(folder), "--grid-size", "small", "--workers", "1", "--set", "t_end=1.0"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    n = len(rd.combinations(name, "small"))
    assert f"{n} runs executed, 0 already done, 0 failed" in out and "chosen by the rule: " in out
    info = json.loads((folder / "readings.json").read_text())
    assert [r["label"] for r in info["rows"]] == [rd._label(c) for c in rd.combinations(name, "small")]
    for r in info["rows"]:
        figures = {v: {i: {"E_f": r["figures"][f"{v}.{i}.E_f"]} for i in get(name).thesis[v]}
                   for v in get(name).thesis}
        s = rd.score(name, figures)
        assert (r["claims_held"], r["log_distance"]) == (s["claims_held"], s["log_distance"])
        values = {x.name: r[x.name] for x in rd.table(name).readings}
        assert r["sound"] == (not rd.is_sound(rd.table(name), values))
    with open(folder / "readings.csv") as f:
        table = list(csv.DictReader(f))
    assert len(table) == n and set(table[0]) >= {"Ts", "limits", "claims_held", "log_distance", "held.ISE"}
    md = (folder / "readings.md").read_text()
    assert "| Ts | equivalent | limits | t_end | sound | claims held |" in md and '{"t_end": 1.0}' in md
    assert (folder / "readings.png").stat().st_size > 1000
    assert main(argv) == 0
    assert f"0 runs executed, {n} already done" in capsys.readouterr().out
    section = "\n".join(readings_section(name, tmp_path / "rd", tmp_path / "report"))
    assert "#### Readings of Table 4.1" in section and (tmp_path / "report" / name / "readings.png").exists()
    assert "![readings](thesis.ch4.comparison/readings.png)" in section
