"""``reproduce --jobs N``: the scenarios in worker processes write what the serial run writes, and a
failure, a worker's death or Ctrl-C end the run as the serial one does (or now, without hanging).

The scenarios registered here are sent to the workers pickled: their functions are this module's
top-level ones (a worker imports this module to find them)."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from diagrams.__main__ import main
from diagrams.engine.native.compiler import CompilerMissing, find_compiler
from diagrams.scenarios import registry
from diagrams.scenarios import workers as rp
from diagrams.scenarios.report import reproduce

_PID = registry.get("examples.pid_msd")


class _Refused(RuntimeError):
    """An error whose constructor takes more than its message (as QPFailure): it does not unpickle."""

    def __init__(self, code: int, where: str):
        super().__init__(f"refused with code {code} at {where}")


def _refuse(params):
    raise _Refused(7, "the build")


def _die(params):
    os._exit(3)  # a worker that crashes (as a segfault in C would)


def _block_until_stopped(params):
    (Path(params["marker"]) / f"{os.getpid()}.pid").write_text("")
    while True:
        time.sleep(0.05)


def _scenario(name, build=None, **defaults):
    """examples.pid_msd shortened to 0.5 s, with its metrics and figures."""
    return registry.Scenario(name=name, description=f"test scenario {name}", build=build or _PID.build,
                             metrics=_PID.metrics, figures=_PID.figures,
                             defaults=dict(_PID.defaults, t_end=0.5, **defaults))


@pytest.fixture
def registered():
    """Registers the scenarios given (by this module's Scenario objects) for one test."""
    names = []

    def add(*scenarios):
        for sc in scenarios:
            registry.register(sc)
            names.append(sc.name)

    yield add
    for name in names:
        registry._REGISTRY.pop(name, None)


def _has_compiler() -> bool:
    try:
        find_compiler()
    except CompilerMissing:
        return False
    return True


def _files(folder: Path) -> dict:
    """Every file's bytes, REPORT.md's without its wall-time lines."""
    out = {}
    for path in sorted(folder.rglob("*")):
        if path.is_file():
            data = path.read_bytes()
            if path.name == "REPORT.md":
                data = b"\n".join(x for x in data.split(b"\n") if not x.startswith(b"Wall time: "))
            out[str(path.relative_to(folder))] = data
    return out


@pytest.mark.slow  # a pool of worker processes: seconds
def test_two_jobs_write_the_serial_runs_files_and_the_bar_counts_each_scenario(registered, tmp_path, capsys,
                                                                               monkeypatch):
    """Both scenarios have the same C library: the two workers build it at once into an empty compile
    cache (the build writes a temporary file and renames it), and both load it."""
    registered(_scenario("test.jobs.b"), _scenario("test.jobs.a", setpoint=2.0))
    names = ["test.jobs.b", "test.jobs.a"]
    reproduce(tmp_path / "serial", names, progress=False, jobs=1)
    monkeypatch.setenv("DIAGRAMS_CACHE", str(tmp_path / "cache"))
    reproduce(tmp_path / "two", names, progress=True, jobs=2)
    if _has_compiler():
        cached = [p.suffix for p in (tmp_path / "cache").rglob("*") if p.is_file()]
        assert cached and set(cached) == {".so", ".json"}  # libraries, C statements; no partial file left
    bar = capsys.readouterr().err
    assert "1/2" in bar and "2/2" in bar
    serial, two = _files(tmp_path / "serial"), _files(tmp_path / "two")
    assert set(serial) == set(two)
    assert {"index.json", "test.jobs.a/metrics.json", "test.jobs.a/position.png"} <= set(serial)
    assert [k for k in serial if serial[k] != two[k]] == []
    head = (tmp_path / "two" / "REPORT.md").read_text().split("## ")[0]
    assert "s in all, 2 jobs (worker processes side by side, `--jobs`)." in head
    assert "s in all, 1 job (one scenario after another" in (tmp_path / "serial" / "REPORT.md").read_text()
    text = (tmp_path / "two" / "REPORT.md").read_text()
    assert text.index("## test.jobs.b") < text.index("## test.jobs.a")  # the order asked for


@pytest.mark.slow  # a pool of worker processes: seconds
@pytest.mark.parametrize("failing, message", [
    (lambda: _scenario("test.jobs.diverges", tau=1e-7), "non-finite value in signal 'plant.y'"),
    (lambda: _scenario("test.jobs.refused", build=_refuse), "refused with code 7 at the build"),
])
def test_a_failing_scenario_fails_with_the_serial_runs_message_and_exit_code(failing, message, registered,
                                                                             tmp_path, capsys):
    bad = failing()
    registered(bad, _scenario("test.jobs.fine"))
    argv = ["reproduce", "--only", "test.jobs.fine", "--only", bad.name]
    assert main([*argv, "--out", str(tmp_path / "one"), "--jobs", "1"]) == 1
    serial = capsys.readouterr().err
    assert main([*argv, "--out", str(tmp_path / "two"), "--jobs", "2"]) == 1
    two = capsys.readouterr().err
    assert two.splitlines()[-1] == serial.splitlines()[-1] and serial.splitlines()[-1].startswith(f"error: {message}")
    assert not (tmp_path / "two" / "REPORT.md").exists()


def test_an_error_that_does_not_unpickle_comes_back_as_its_nearest_class_with_its_message(monkeypatch):
    # tblib (imported with dask.distributed by other tests) makes _Refused unpickle in this process;
    # a worker process has it not, as the end-to-end test above shows
    crosses = rp._crosses
    monkeypatch.setattr(rp, "_crosses", lambda exc: type(exc) is not _Refused and crosses(exc))
    back = rp._portable(_Refused(7, "the build"))
    assert type(back) is RuntimeError and str(back) == "refused with code 7 at the build"
    plain = ValueError("kept")
    assert rp._portable(plain) is plain


@pytest.mark.slow  # a pool of worker processes: seconds
def test_a_worker_that_dies_fails_the_run_naming_the_unfinished_scenarios(registered, tmp_path, capsys):
    registered(_scenario("test.jobs.dies", build=_die), _scenario("test.jobs.fine"))
    argv = ["reproduce", "--out", str(tmp_path), "--only", "test.jobs.dies", "--only", "test.jobs.fine", "--jobs", "2"]
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert "error: a worker process died while running one of " in err and "test.jobs.dies" in err
    assert not (tmp_path / "REPORT.md").exists()


@pytest.mark.slow  # a pool of worker processes: seconds
def test_ctrl_c_ends_the_running_workers(registered, tmp_path):
    """The parent's KeyboardInterrupt (here raised by the progress callback once a scenario is done
    and the other has started) ends the worker still running a scenario that never ends."""
    marker = tmp_path / "started"
    marker.mkdir()
    registered(_scenario("test.jobs.blocks", build=_block_until_stopped, marker=str(marker)),
               _scenario("test.jobs.fine"))

    def interrupt():
        while not list(marker.glob("*.pid")):
            time.sleep(0.05)
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        rp.run_parallel(["test.jobs.blocks", "test.jobs.fine"], tmp_path, "auto", 2, interrupt)
    pid = int(next(marker.glob("*.pid")).stem)
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)  # ended and reaped


def test_a_scenario_that_cannot_reach_a_worker_is_refused_by_name(registered, tmp_path):
    registered(_scenario("test.jobs.lambda", build=lambda p: _PID.build(p)), _scenario("test.jobs.fine"))
    with pytest.raises(registry.ScenarioError, match=r"scenario 'test.jobs.lambda' cannot be sent to a worker "
                                                     r"process \(.*\); define its functions at a module's top "
                                                     r"level, or run it with jobs=1 \(--jobs 1\)"):
        reproduce(tmp_path, ["test.jobs.lambda", "test.jobs.fine"], progress=False, jobs=2)


@pytest.mark.parametrize("jobs", ["0", "-2"])
def test_jobs_below_one_is_a_bad_argument_and_writes_nothing(jobs, tmp_path, capsys):
    assert main(["reproduce", "--out", str(tmp_path / "X"), "--only", "examples.pid_msd", "--jobs", jobs]) == 2
    assert f"error: --jobs {jobs} must be a positive integer" in capsys.readouterr().err
    assert not (tmp_path / "X").exists()


def test_an_unknown_scenario_is_refused_before_any_runs(tmp_path, capsys):
    assert main(["reproduce", "--out", str(tmp_path / "X"), "--only", "examples.pid_msd", "--only", "nope"]) == 2
    assert "error: unknown scenario 'nope'; registered:" in capsys.readouterr().err
    assert not (tmp_path / "X").exists()


def test_longest_first_follows_the_measured_costs_and_jobs_are_capped():
    names = ["thesis.ch2.triangle", "zz.unlisted", "thesis.ch3.hexagon", "aa.unlisted", "thesis.ch2.comparison"]
    assert rp.longest_first(names) == ["thesis.ch3.hexagon", "thesis.ch2.comparison", "thesis.ch2.triangle",
                                       "aa.unlisted", "zz.unlisted"]
    assert rp.longest_first(names, "python")[:3] == ["thesis.ch3.hexagon", "thesis.ch2.comparison",
                                                     "thesis.ch2.triangle"]
    assert rp.default_jobs(1) == 1 and rp.default_jobs(100) == (os.cpu_count() or 1)
