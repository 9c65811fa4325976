"""Impossible runs refused before anything runs (diagrams.engine.limits): times that are not finite, a
master step longer than the run, a log larger than the memory; and the command line's exit code 2."""

import math

import pytest

from blocks import Constant, Integrator
from diagrams import Diagram, simulate
from diagrams.__main__ import main
from diagrams.engine.compile import compile_diagram
from diagrams.engine.limits import available_memory, check_log_size
from diagrams.errors import RunRequestError


def _integrator():
    d = Diagram()
    d.add("c", Constant(1.0))
    d.add("i", Integrator())
    d.connect("c.y", "i.u")
    return d


@pytest.mark.parametrize("t0, t_end", [(0.0, math.inf), (0.0, math.nan), (-math.inf, 1.0), (0.0, "1")])
def test_times_that_are_not_finite_numbers_are_refused(t0, t_end):
    with pytest.raises(RunRequestError, match="must be a finite number of seconds"):
        simulate(_integrator(), t_end, 0.1, t0=t0)


def test_a_master_step_longer_than_the_run_is_refused():
    """One RK4 step over the whole run is no simulation (the issue: dt = 20 s for a 10 s run)."""
    with pytest.raises(RunRequestError, match=r"dt = 20 s is longer than the run \(t_end - t0 = 10 s\)"):
        simulate(_integrator(), 10.0, 20.0)
    res = simulate(_integrator(), 10.0, 10.0)  # exactly one step is the run's own length: accepted
    assert res["i.y"][-1, 0] == pytest.approx(10.0)


def test_a_log_larger_than_the_memory_is_refused_with_how_to_log_less():
    with pytest.raises(RunRequestError, match=r"log fewer points \(log_interval.*signals=\[\.\.\.\]"):
        simulate(_integrator(), 1e9, 1e-3)
    with pytest.raises(RunRequestError, match="log_interval"):
        simulate(_integrator(), 1e6, 1e-3)


def test_a_run_of_more_steps_than_the_limit_is_refused_even_logging_little():
    with pytest.raises(RunRequestError, match=r"1e\+297 master steps of dt = 1e-300 s, more than the limit of 1e\+10"):
        simulate(_integrator(), 1e-3, 1e-300, log_interval=1e-3)


def test_the_log_estimate_counts_the_kept_signals_and_the_loop():
    c = compile_diagram(_integrator(), 0.1, backend="python")
    check_log_size(c, 1000, None, native=True, memory=10 ** 6)  # 1000 points x 3 values x 8 bytes: fits
    with pytest.raises(RunRequestError, match=r"1e\+05 points of 2 values"):
        check_log_size(c, 1e5, None, native=True, memory=10 ** 6)
    with pytest.raises(RunRequestError, match="points of 1 values"):  # rows of Python lists cost more
        check_log_size(c, 1e4, [1], native=False, memory=10 ** 6)
    assert available_memory() is None or available_memory() > 0


def test_a_bad_log_interval_is_a_request_error():
    for bad in (0.15, -0.1, math.inf, "0.1"):
        with pytest.raises(RunRequestError, match="log_interval"):
            simulate(_integrator(), 1.0, 0.1, log_interval=bad)


@pytest.mark.parametrize("setting", ["dt=20", "t_end=1e9", "dt=1e-300"])
def test_the_command_line_refuses_an_impossible_run_with_exit_2(setting, capsys, tmp_path):
    assert main(["run", "examples.pid_msd", "--set", setting, "--out", str(tmp_path), "--no-figures"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and "Traceback" not in err[0]
    assert not any(tmp_path.iterdir())  # refused before anything was written
