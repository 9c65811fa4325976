"""The command line and the scenario registry, end to end on the example scenario."""

import json
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest

from diagrams import scenarios
from diagrams.__main__ import main
from diagrams.bench.unicycle import diagram_run, numpy_loop, pure_python_loop
from diagrams.draw import to_dot
from diagrams.scenarios.examples import pid_mass_spring_damper
from diagrams.scenarios.report import reproduce, table_markdown


def test_list_names_the_example(capsys):
    assert main(["list"]) == 0
    assert "examples.pid_msd" in capsys.readouterr().out


def test_run_writes_csv_metrics_and_figures(tmp_path):
    assert main(["run", "examples.pid_msd", "--out", str(tmp_path), "--set", "t_end=2.0"]) == 0
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["scenario"] == "examples.pid_msd" and metrics["parameters"]["t_end"] == 2.0
    assert set(metrics["variants"]["PID"]) >= {"IAE", "ITAE", "ISE", "ITSE"}
    header = (tmp_path / "result.csv").read_text().splitlines()[0]
    assert header.startswith("time,") and "plant.y" in header
    assert (tmp_path / "position.png").stat().st_size > 1000


def test_pid_scenario_matches_python_control():
    import control
    p = scenarios.get("examples.pid_msd").params({"t_end": 3.0})
    out = scenarios.run_scenario("examples.pid_msd", {"t_end": 3.0})
    pid = control.tf([p["kp"]], [1]) + control.tf([p["ki"]], [1, 0]) + control.tf([p["kd"], 0], [p["tau"], 1])
    cl = control.feedback(pid * control.tf([1], [p["mass"], p["damping"], p["stiffness"]]))
    res = out["results"]["PID"]
    ref = control.forced_response(cl, res.time, np.ones_like(res.time)).outputs
    np.testing.assert_allclose(res["plant.y"][:, 0], ref, atol=1e-8)


@pytest.mark.parametrize("argv, message", [
    (["run", "nope", "--out", "X"], "unknown scenario 'nope'; registered:"),
    (["run", "examples.pid_msd", "--out", "X", "--set", "kq=1"], "has no parameter 'kq'"),
    (["run", "examples.pid_msd", "--out", "X", "--set", "kp"], "--set 'kp' must be written name=value"),
    (["draw", "examples.pid_msd", "--out", "X.dot", "--variant", "PI"], "has no variant 'PI'; variants: PID"),
])
def test_cli_errors_exit_non_zero_with_message(argv, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "X").exists()


def test_overrides_parse_python_literals():
    assert scenarios.parse_overrides(["a=2", "b=[1, 2]", "c=fast", "d=1e-3"]) == {"a": 2, "b": [1, 2], "c": "fast", "d": 1e-3}


def test_draw_dot_names_blocks_ports_and_units(tmp_path):
    dot = to_dot(pid_mass_spring_damper(scenarios.get("examples.pid_msd").params()))
    assert '"plant":"o_y" -> "err":"i_u2" [label="1 m"]' in dot
    assert "TransferFunction (2 states)" in dot
    assert main(["draw", "examples.pid_msd", "--out", str(tmp_path / "w.dot")]) == 0
    assert (tmp_path / "w.dot").read_text() == dot
    if shutil.which("dot"):
        assert main(["draw", "examples.pid_msd", "--out", str(tmp_path / "w.svg")]) == 0
        assert (tmp_path / "w.svg").read_text().lstrip().startswith(("<?xml", "<svg"))


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz's dot program is not installed")
def test_draw_renders_pdf_and_png(tmp_path):
    assert main(["draw", "examples.pid_msd", "--out", str(tmp_path / "w.pdf")]) == 0
    assert (tmp_path / "w.pdf").read_bytes().startswith(b"%PDF")
    assert main(["draw", "examples.pid_msd", "--out", str(tmp_path / "w.png")]) == 0
    assert (tmp_path / "w.png").read_bytes().startswith(b"\x89PNG")


def test_draw_refuses_a_suffix_it_cannot_write_and_writes_nothing(tmp_path, capsys):
    assert main(["draw", "examples.pid_msd", "--out", str(tmp_path / "w.jpeg")]) == 2
    assert "cannot draw to" in (err := capsys.readouterr().err) and "one of .dot, .svg, .png, .pdf" in err
    assert list(tmp_path.iterdir()) == []


def test_report_tables_set_thesis_beside_ours():
    md = table_markdown({"variants": {"A": {"IAE": {"x_e": 1.23456}}}, "thesis": {"A": {"IAE": {"x_e": 2.0}}}})
    assert "| A | IAE | x_e | 1.235 | 2 |" in md


def test_reproduce_runs_the_named_scenarios(tmp_path):
    path = reproduce(tmp_path, ["examples.pid_msd"], progress=False)
    text = path.read_text()
    assert "## examples.pid_msd" in text and "| PID | IAE | e |" in text
    assert (tmp_path / "examples.pid_msd" / "metrics.json").exists()


def test_bench_ways_agree_on_a_short_run():
    q_diagram = diagram_run(t_end=2.0)
    q_python = pure_python_loop(t_end=2.0)
    q_numpy = numpy_loop(t_end=2.0)
    np.testing.assert_allclose(q_diagram, q_python, atol=1e-12)
    np.testing.assert_allclose(q_numpy, q_python, atol=1e-12)


def test_module_entry_point_runs():
    out = subprocess.run([sys.executable, "-m", "diagrams", "list"], capture_output=True, text=True, check=True)
    assert "examples.pid_msd" in out.stdout


def test_cli_run_that_fails_exits_1_and_a_bad_value_exits_2(capsys, tmp_path):
    argv = ["run", "examples.pid_msd", "--out", str(tmp_path / "r"), "--no-figures", "--set", "t_end=1"]
    assert main([*argv, "--set", "tau=1e-7"]) == 1  # a filter far faster than dt: RK4 diverges, the run fails
    assert "non-finite value in signal 'plant.y'" in capsys.readouterr().err
    assert main(["run", "thesis.ch2.comparison", "--out", str(tmp_path / "c"), "--no-figures",
                 "--set", "t_end=0.01", "--set", "d=-0.1"]) == 2  # a parameter out of its range
    assert "scenario 'thesis.ch2.comparison': parameter d = -0.1 must be a finite number > 0 m" in capsys.readouterr().err


@pytest.mark.parametrize("setting, message", [
    ("kp=abc", "parameter kp = 'abc' must be a finite number >= 0 N/m"),
    ("mass=nan", "parameter mass = nan must be a finite number > 0 kg"),
    ("mass=-1", "parameter mass = -1 must be a finite number > 0 kg"),
    ("t_end=[1, 2]", "parameter t_end = [1, 2] must be a finite number > 0 s"),
])
def test_cli_set_is_checked_against_the_declared_parameter(setting, message, capsys, tmp_path):
    assert main(["run", "examples.pid_msd", "--out", str(tmp_path / "X"), "--set", setting]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "X").exists()


@pytest.mark.parametrize("name, setting, message", [
    ("thesis.ch2.comparison", "disturbance=wind", "must be a word (one of torque, acceleration)"),
    ("thesis.ch2.comparison", "K=[1.0]", "parameter K = [1.0] must be a list of 2 finite numbers each >= 0"),
    ("thesis.ch3.hexagon", "robot=car", "must be a word (one of dynamic, double_integrator)"),
    ("thesis.ch3.hexagon", "discrete=1", "parameter discrete = 1 must be True or False"),
    ("thesis.ch4.comparison", "Ts=0", "parameter Ts = 0 must be a finite number > 0 s"),
    ("thesis.ch2.comparison", "seed=1.5", "parameter seed = 1.5 must be None or a whole number"),
])
def test_thesis_parameters_are_checked_by_their_kind_and_range(name, setting, message):
    from diagrams.scenarios import ScenarioError, get, parse_overrides
    with pytest.raises(ScenarioError, match=re.escape(message)):
        get(name).params(parse_overrides([setting]))


def test_show_lists_parameters_with_units_ranges_and_the_variants(capsys):
    assert main(["show", "thesis.ch2.comparison"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("thesis.ch2.comparison: Thesis 2.5.2")
    assert "  m  " in out and "a finite number > 0 kg" in out and "robot mass (2.5)" in out
    assert "a word (one of torque, acceleration)" in out
    assert out.rstrip().endswith("variants: ISM, ISMC, FISM, FFOISM")
    assert main(["show", "nope"]) == 2
    assert "unknown scenario 'nope'" in capsys.readouterr().err


def test_a_run_shows_simulated_time_on_stderr(capsys, tmp_path):
    assert main(["run", "examples.pid_msd", "--out", str(tmp_path), "--no-figures", "--set", "t_end=2.0"]) == 0
    err = capsys.readouterr().err
    shown = [line for line in err.replace("\r", "\n").splitlines() if line.startswith("  PID: t = ")]
    assert 50 <= len(shown) <= 102 and shown[-1] == "  PID: t = 2 of 2 s"
    times = [float(line.split()[3]) for line in shown]
    assert times == sorted(times)


def test_simulate_progress_is_called_up_to_t_end():
    from diagrams import simulate
    seen = []
    d = pid_mass_spring_damper(scenarios.get("examples.pid_msd").params())
    simulate(d, t_end=1.0005, dt=1e-3, progress=lambda t, t_end: seen.append((t, t_end)))
    assert seen[0] == (0.0, 1.0005) and seen[-1] == (1.0005, 1.0005) and len(seen) <= 102
