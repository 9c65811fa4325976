"""Every script in ``examples/`` runs, as a user would run it, in a temporary working folder.

Each is run in this process by :func:`runpy.run_path` as ``__main__`` (the imports of numpy, SciPy,
python-control and matplotlib paid once for all of them, not once a script), with matplotlib's
file-only backend; the test checks what the script prints and the files it writes. The examples
that build FMUs, start a cluster or run a long simulation are marked slow (run by default; deselect
with ``-m 'not slow'``).
"""

from __future__ import annotations

import re
import runpy
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def run_example(name: str, folder: Path, monkeypatch, capsys) -> tuple[dict, str]:
    """Run ``examples/<name>`` as a script with ``folder`` as the working folder; (its globals, what it printed)."""
    monkeypatch.chdir(folder)
    monkeypatch.setattr("sys.argv", [str(EXAMPLES / name)])
    try:
        namespace = runpy.run_path(str(EXAMPLES / name), run_name="__main__")
    finally:
        plt.close("all")
    return namespace, capsys.readouterr().out


def number(pattern: str, text: str) -> float:
    found = re.search(pattern, text)
    assert found, f"{pattern!r} not in:\n{text}"
    return float(found.group(1))


def test_every_example_is_run_here():
    tested = set(re.findall(r'run_example\("([a-z_]+\.py)"', Path(__file__).read_text()))
    assert tested == {p.name for p in EXAMPLES.glob("*.py")}


def test_pid_loop(tmp_path, monkeypatch, capsys):
    _, out = run_example("pid_loop.py", tmp_path, monkeypatch, capsys)
    assert number(r"back-calculation\s*: overshoot\s+([\d.]+) %", out) < 1.0
    assert number(r"none\s*: overshoot\s+([\d.]+) %", out) > 10.0  # the integral winds up at the limit
    assert (tmp_path / "pid_loop.png").stat().st_size > 10_000


def test_linearize_lqr(tmp_path, monkeypatch, capsys):
    _, out = run_example("linearize_lqr.py", tmp_path, monkeypatch, capsys)
    assert "{'pendulum': 'exact'}" in out
    assert "K = [[7.26 1.88]]" in out
    assert number(r"torque that holds 0.2 rad: (-?[\d.]+) N.m", out) == pytest.approx(-0.5847, abs=1e-4)
    assert abs(number(r"final angle (\S+) rad", out)) < 1e-3
    assert number(r"largest torque ([\d.]+) N.m", out) <= 3.0
    assert (tmp_path / "linearize_lqr.png").is_file()


def test_own_block(tmp_path, monkeypatch, capsys):
    namespace, out = run_example("own_block.py", tmp_path, monkeypatch, capsys)
    assert "Drag: contract, feedthrough, reset, parameters passed" in out
    assert "ForgetfulLag refused:" in out and "output 'y' declares a direct dependency on input 'u'" in out
    assert number(r"at t = tau: ([\d.]+)", out) == pytest.approx(0.6321, abs=1e-4)
    for name in ("test_drag", "test_lag", "test_a_wrong_declaration_is_found"):  # the user's own tests pass
        namespace[name]()


@pytest.mark.slow
def test_export_fmu(tmp_path, monkeypatch, capsys):
    _, out = run_example("export_fmu.py", tmp_path, monkeypatch, capsys)
    assert "fmpy.validation: passed" in out
    assert number(r"FMPy co-simulation\s+against the native run: (\S+) m", out) < 1e-9
    assert number(r"FMPy model exchange\s+against the native run: (\S+) m", out) < 1e-6
    assert number(r"FmuBlock \(ME, RK4\)\s+against the native run: (\S+) m", out) < 1e-9
    assert (tmp_path / "msd.fmu").is_file()


@pytest.mark.slow
def test_external_fmu(tmp_path, monkeypatch, capsys):
    _, out = run_example("external_fmu.py", tmp_path, monkeypatch, capsys)
    if out.startswith("skipped:"):
        pytest.skip(out.strip())
    assert number(r"level between ([\d.]+)", out) == pytest.approx(1.0, abs=0.01)
    assert number(r"and ([\d.]+) m after the first fill", out) == pytest.approx(3.0, abs=0.01)
    assert number(r"own result over its 1 s: (\S+) m", out) < 1e-9
    assert (tmp_path / "external_fmu.png").is_file()


@pytest.mark.slow
def test_ssp_round_trip(tmp_path, monkeypatch, capsys):
    _, out = run_example("ssp_round_trip.py", tmp_path, monkeypatch, capsys)
    assert "resources/pendulum.fmu" in out and "resources/pendulum.ssv" in out
    assert "'dt': 0.001" in out
    assert number(r"largest difference (\S+) rad", out) < 1e-9


@pytest.mark.slow
def test_small_sweep(tmp_path, monkeypatch, capsys):
    _, out = run_example("small_sweep.py", tmp_path, monkeypatch, capsys)
    assert "executed 6 runs, failed 0" in out
    assert "the same call again: 0 executed, 6 skipped" in out
    assert "Monte-Carlo: 8 runs, failed 0" in out
    assert len(list((tmp_path / "sweep_gains" / "runs").glob("*.json"))) == 6
    for name in ("summary.csv", "summary.md", "summary.png"):
        assert (tmp_path / "sweep_gains" / name).is_file()
