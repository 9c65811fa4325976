"""Unbounded work from small inputs, refused before anything runs: a sweep's size (grid points x
seeds) against its limit, the worker count, the scheduler's address; workers beyond the cores said once."""

import contextlib

import pytest

from diagrams.__main__ import main
from diagrams.scenarios import sweep as sweep_module
from diagrams.scenarios.sweep import MAX_RUNS, SweepError, SweepWarning, sweep
from sweep_targets import quick


@pytest.mark.parametrize("args, message", [
    (["thesis.ch2.comparison", "--seeds", "1000000000"],
     f"the sweep has 1e+09 runs (grid points x seeds), more than the limit of {MAX_RUNS}; raise it with --max-runs N"),
    (["thesis.ch2.comparison", "--seeds", str(10 ** 12), "--grid", "m=1.0,2.0"], "the sweep has 2e+12 runs"),
    (["thesis.ch2.comparison", "--seeds", "5", "--max-runs", "4"], "the sweep has 5 runs"),
    (["thesis.ch2.comparison", "--seeds", "5", "--max-runs", "0"], "--max-runs 0 must be a positive integer"),
    (["examples.pid_msd", "--scheduler", ""], "--scheduler '' is not a Dask scheduler address: tcp://HOST:PORT"),
    (["examples.pid_msd", "--scheduler", "tcp://127.0.0.1"], "--scheduler 'tcp://127.0.0.1' is not a Dask"),
    (["examples.pid_msd", "--scheduler", "tcp://:8786"], "is not a Dask scheduler address"),
    (["examples.pid_msd", "--scheduler", "127.0.0.1:99999"], "is not a Dask scheduler address"),
    (["examples.pid_msd", "--scheduler", "http://x y:1"], "is not a Dask scheduler address"),
    (["examples.pid_msd", "--workers", "-1"], "--workers -1 must be a positive integer"),
])
def test_a_sweep_too_large_or_a_bad_cluster_is_refused_at_once_with_one_line(args, message, tmp_path, capsys):
    assert main(["sweep", *args, "--out", str(tmp_path / "X")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]
    assert not (tmp_path / "X").exists()


def test_the_size_limit_is_the_api_s_too_and_can_be_raised(tmp_path):
    with pytest.raises(SweepError, match=r"the sweep has 1e\+06 runs"):
        sweep(quick, tmp_path / "a", {"k": list(range(1000))}, seeds=1000)
    with pytest.raises(SweepError, match="the sweep has 3 runs .* limit of 2"):
        sweep(quick, tmp_path / "b", {"k": [1, 2, 3]}, max_runs=2)
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()


class _Stop(Exception):
    pass


@contextlib.contextmanager
def _no_cluster(*args):
    raise _Stop("no cluster in this test")
    yield


def test_workers_beyond_the_cores_are_said_once(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(sweep_module.os, "cpu_count", lambda: 2)
    monkeypatch.setattr(sweep_module, "_connect", _no_cluster)
    with pytest.warns(SweepWarning) as seen, pytest.raises(_Stop):
        sweep(quick, tmp_path / "a", {"k": [1, 2]}, workers=6)
    assert [str(w.message) for w in seen if w.category is SweepWarning] == [
        "--workers 6 is more than the 2 cores of this machine: the runs share them, each takes longer"]
    monkeypatch.setattr(sweep_module, "_connect", lambda *a: (_ for _ in ()).throw(SweepError("stopped here")))
    assert main(["sweep", "examples.pid_msd", "--grid", "kp=1,2", "--workers", "3", "--out", str(tmp_path / "b")]) == 2
    assert capsys.readouterr().err.splitlines() == [
        "warning: --workers 3 is more than the 2 cores of this machine: the runs share them, each takes longer",
        "error: stopped here"]


def test_a_hung_run_is_a_failed_run_after_the_timeout_and_the_sweep_goes_on(client, tmp_path):
    import json
    import os

    from sweep_targets import sleepy

    before = set(client.run(os.getpid).values())
    out = sweep(sleepy, tmp_path, seeds=5, overrides={"hang": [1], "sleep": 30.0}, client=client, run_timeout=2.0)
    assert out["failed"] == ["seed=1"] and sorted(out["executed"]) == sorted(out["runs"]) and out["lost"] == []
    rec = json.loads((tmp_path / "runs" / "seed=1.json").read_text())
    assert rec["error"] == "RunTimeout: the run took longer than the run timeout of 2 s; stopped"
    assert rec["timed_out"] is True and 2.0 <= rec["seconds"] < 20.0 and "metrics" not in rec and "worker" not in rec
    for seed in (0, 2, 3, 4):
        assert json.loads((tmp_path / "runs" / f"seed={seed}.json").read_text())["metrics"] == {"value": float(seed)}
    assert "| seed=1 | RunTimeout: the run took longer" in (tmp_path / "summary.md").read_text()
    client.wait_for_workers(2, timeout=60)
    assert len(before - set(client.run(os.getpid).values())) == 1  # the hung run's worker was restarted


@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf"])
def test_a_run_timeout_that_is_not_a_positive_time_is_refused(value, tmp_path, capsys):
    assert main(["sweep", "examples.pid_msd", "--grid", "kp=1,2", "--run-timeout", value,
                 "--out", str(tmp_path / "X")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"--run-timeout {float(value)!r} must be a positive number of seconds" in err[0]
    assert not (tmp_path / "X").exists()
