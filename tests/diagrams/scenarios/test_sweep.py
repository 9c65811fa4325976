"""Sweeps on dask.distributed: same bits as serial runs, worker loss, interrupt and resume,
failed runs, argument errors, and the summary rebuilt from the run files."""

import json
import os
import signal
import time

import control
import numpy as np
import pytest

from blocks import TransferFunction
from blocks import UniformNoise
from diagrams import Diagram, metrics, simulate
from diagrams.__main__ import main
from diagrams.scenarios import get
from diagrams.scenarios.sweep import SweepError, parse_grid, plan, run_one, summarize, sweep
from diagrams.scenarios.thesis.ch2 import plant_mass_inertia


def noisy_lag(p):
    """Seeded uniform noise into k/(s+1) for 2 s (~20 ms); ``sleep`` makes a run slower."""
    time.sleep(p.get("sleep", 0.0))
    d = Diagram("noisy lag")
    d.add("noise", UniformNoise(-1.0, 1.0, seed=p["seed"], sample_time=0.05))
    d.add("lag", TransferFunction(control.tf([p["k"]], [1.0, 1.0])))
    d.connect("noise.y", "lag.u")
    res = simulate(d, t_end=2.0, dt=0.01)
    y = res["lag.y"]
    return {"variants": {"lag": {"IAE": metrics.iae(res.time, y).tolist(), "final": float(y[-1, 0])}}}


def _record(path):
    rec = json.loads(path.read_text())
    del rec["seconds"]
    return rec


def _files(folder):
    return {p.name: (p.read_bytes(), p.stat().st_mtime_ns) for p in (folder / "runs").iterdir()}


def test_grid_parsing_and_run_names():
    assert parse_grid(["k=1,2.5", "mode=fast,slow", "g=[1,2],[3,4]"]) == {
        "k": [1, 2.5], "mode": ["fast", "slow"], "g": [[1, 2], [3, 4]]}
    names = [n for n, _ in plan({"k": [1, 2.5], "mode": ["a b", "a_b"]}, 2)]
    assert names[0].startswith("k=1,mode=a_b,seed=0-") and names[2] == "k=1,mode=a_b,seed=0"
    assert len(set(names)) == 8  # the hash of the exact name tells "a b" from "a_b"
    assert [n for n, _ in plan({"k": [2]}, 2)] == ["k=2,seed=0", "k=2,seed=1"]
    assert plan({}, None) == [("default", {})]


def test_workers_give_the_serial_bits(client, tmp_path):
    out = sweep(noisy_lag, tmp_path, {"k": [1.0, 2.0]}, seeds=3, client=client)
    assert out["executed"] and sorted(out["executed"]) == sorted(out["runs"]) and len(out["runs"]) == 6
    for name, params in plan({"k": [1.0, 2.0]}, 3):
        rec = json.loads((tmp_path / "runs" / f"{name}.json").read_text())
        assert rec["params"] == params
        assert rec["metrics"] == run_one(noisy_lag, params)["metrics"]  # exact float equality
        assert set(rec["metrics"]) == {"lag.IAE[1]", "lag.final"}
    m0, m1 = (json.loads((tmp_path / "runs" / f"k=1.0,seed={s}.json").read_text())["metrics"] for s in (0, 1))
    assert m0 != m1
    by_address = sweep(noisy_lag, tmp_path / "tcp", {"k": [1.0, 2.0]}, seeds=3, scheduler=client.scheduler.address)
    assert sorted(by_address["executed"]) == sorted(out["runs"])
    for n in out["runs"]:
        assert _record(tmp_path / "tcp" / "runs" / f"{n}.json") == _record(tmp_path / "runs" / f"{n}.json")


def test_killed_worker_loses_no_run_and_touches_no_written_file(client, tmp_path):
    done, seen, pids = [], {}, set()

    def kill_after_three(name, rec):
        done.append(name)
        if len(done) == 3:
            seen.update(_files(tmp_path))
            pids.update(client.run(os.getpid).values())
            os.kill(next(iter(pids)), signal.SIGKILL)

    out = sweep(noisy_lag, tmp_path, {"k": [1.0]}, seeds=12, overrides={"sleep": 0.25}, client=client,
                callback=kill_after_three)
    assert len(seen) == 3 and out["lost"] == [] and out["failed"] == []
    after = _files(tmp_path)
    assert sorted(after) == sorted(f"{n}.json" for n in out["runs"])
    assert all(after[name] == seen[name] for name in seen)
    client.wait_for_workers(2, timeout=60)
    assert len(pids - set(client.run(os.getpid).values())) == 1  # one worker was killed (and restarted)


def test_interrupted_sweep_resumes_with_exactly_the_missing_runs(client, tmp_path):
    first = []

    def interrupt_after_three(name, rec):
        first.append(name)
        if len(first) == 3:
            raise KeyboardInterrupt

    args = (noisy_lag, tmp_path, {"k": [1.0, 3.0]}, 4)
    with pytest.raises(KeyboardInterrupt):
        sweep(*args, overrides={"sleep": 0.1}, client=client, callback=interrupt_after_three)
    assert sorted(p.name for p in (tmp_path / "runs").iterdir()) == sorted(f"{n}.json" for n in first)
    assert not (tmp_path / "summary.csv").exists()
    again = sweep(*args, overrides={"sleep": 0.1}, client=client)
    assert sorted(again["skipped"]) == sorted(first)
    assert sorted(again["executed"]) == sorted(set(again["runs"]) - set(first))
    assert len(list((tmp_path / "runs").iterdir())) == 8
    third = sweep(*args, overrides={"sleep": 0.1}, client=client)
    assert third["executed"] == [] and sorted(third["skipped"]) == sorted(third["runs"])
    with pytest.raises(SweepError, match=r"holds a different sweep \(overrides: .*there"):
        sweep(*args, overrides={"sleep": 0.2}, client=client)


def test_summary_is_rebuilt_byte_identical_from_the_run_files(client, tmp_path):
    out = sweep(noisy_lag, tmp_path, {"k": [1.0, 2.0, 4.0]}, seeds=3, client=client)
    before = {p.name: p.read_bytes() for p in out["files"]}
    for p in out["files"]:
        p.unlink()
    assert summarize(tmp_path) == out["files"]
    assert {p.name: p.read_bytes() for p in out["files"]} == before
    assert main(["sweep-summary", str(tmp_path)]) == 0
    assert {p.name: p.read_bytes() for p in out["files"]} == before
    lines = (tmp_path / "summary.csv").read_text().splitlines()
    assert lines[0] == "k,index,n,failed,mean,std,min,max" and len(lines) == 1 + 3 * 2
    vals = [json.loads((tmp_path / "runs" / f"k=2.0,seed={s}.json").read_text())["metrics"]["lag.final"]
            for s in range(3)]
    row = next(line.split(",") for line in lines if line.startswith("2.0,lag.final,"))
    assert row[2:] == ["3", "0", repr(float(np.mean(vals))), repr(float(np.std(vals, ddof=1))),
                       repr(min(vals)), repr(max(vals))]
    assert (tmp_path / "summary.png").stat().st_size > 5000


def test_ch2_seeds_draw_mass_and_inertia_and_nominal_without_seed():
    p = get("thesis.ch2.comparison").params()
    assert p["seed"] is None and plant_mass_inertia(p) == (4.0, 3.7)
    f = np.random.default_rng(7).uniform(0.9, 1.1, 2)
    m, inertia = plant_mass_inertia(dict(p, seed=7))
    assert (m, inertia) == (4.0 * f[0], 3.7 * f[1]) and 3.6 <= m <= 4.4 and 3.33 <= inertia <= 4.07
    assert plant_mass_inertia(dict(p, seed=8)) != (m, inertia)
    assert plant_mass_inertia(dict(p, seed=7, uncertainty=0.0)) == (4.0, 3.7)


def test_cli_sweep_of_ch2_records_failed_runs_and_resumes(tmp_path, capsys):
    argv = ["sweep", "thesis.ch2.comparison", "--out", str(tmp_path / "s"), "--grid", "I=0.01,3.7",
            "--seeds", "2", "--set", "t_end=0.5", "--set", "variants=['ISM']", "--workers", "2", "--save-results"]
    assert main(argv) == 0
    cap = capsys.readouterr()
    assert "4 runs executed, 0 already done, 2 failed" in cap.out and "4/4" in cap.err  # the progress bar
    folder = tmp_path / "s"
    bad = json.loads((folder / "runs" / "I=0.01,seed=1.json").read_text())
    assert bad["params"] == {"I": 0.01, "seed": 1} and bad["error"].startswith("BlockError: ")
    assert "nominal_H: RobotParameters: I - m d^2 = -0.03" in bad["error"]  # I - m d^2 <= 0: the run fails and "metrics" not in bad
    md = (folder / "summary.md").read_text()
    assert "4 runs: 2 done, 2 failed, 0 missing" in md and "| I=0.01,seed=0 | BlockError: " in md
    assert "| 0.01 |  | 0 | 2 |" in md
    good = json.loads((folder / "runs" / "I=3.7,seed=1.json").read_text())
    serial = run_one("thesis.ch2.comparison", {"t_end": 0.5, "variants": ["ISM"], "I": 3.7, "seed": 1})
    assert good["metrics"] == serial["metrics"]
    assert good["metrics"]["plant.m"] == plant_mass_inertia(dict(get("thesis.ch2.comparison").defaults, seed=1))[0]
    assert "ISM.IAE.x_e" in good["metrics"] and "ISM.TV_tau[2]" in good["metrics"]
    assert (folder / "results" / "I=3.7,seed=1" / "ISM.csv").read_text().startswith("time,")
    assert not (folder / "results" / "I=0.01,seed=1").exists()
    assert main(argv) == 0
    assert "0 runs executed, 4 already done, 2 failed" in capsys.readouterr().out


@pytest.mark.parametrize("args, message", [
    (["nope", "--seeds", "2"], "unknown scenario 'nope'"),
    (["examples.pid_msd", "--grid", "kq=1,2"], "scenario 'examples.pid_msd' has no parameter 'kq'"),
    (["examples.pid_msd", "--set", "kq=1"], "has no parameter 'kq'"),
    (["examples.pid_msd", "--grid", "kp="], "--grid 'kp=' has no values"),
    (["examples.pid_msd", "--grid", "kp"], "--grid 'kp' must be written name=value1,value2"),
    (["examples.pid_msd", "--grid", "=1,2"], "--grid '=1,2' must be written"),
    (["examples.pid_msd", "--grid", "kp=1,,2"], "--grid 'kp=1,,2' has an empty value"),
    (["examples.pid_msd", "--grid", "kp=1,1"], "--grid 'kp' repeats a value: [1, 1]"),
    (["examples.pid_msd", "--grid", "kp=1,2", "--set", "kp=3"], "parameter(s) kp set twice"),
    (["examples.pid_msd", "--grid", "mass=1.0,-1.0"], "parameter mass = -1.0 must be a finite number > 0 kg"),
    (["thesis.ch2.comparison", "--grid", "m=4.0,-2.0"], "parameter m = -2.0 must be a finite number > 0 kg"),
    (["thesis.ch2.comparison", "--seeds", "0"], "--seeds 0 must be a positive integer"),
    (["thesis.ch2.comparison", "--seeds", "-3"], "--seeds -3 must be a positive integer"),
    (["examples.pid_msd", "--workers", "0"], "--workers 0 must be a positive integer"),
    (["examples.pid_msd", "--seeds", "3"], "scenario 'examples.pid_msd' has no 'seed' parameter"),
    (["examples.pid_msd", "--scheduler", "tcp://127.0.0.1:1", "--workers", "2"], "--workers applies"),
    (["examples.pid_msd", "--scheduler", "tcp://127.0.0.1:1"],
     "cannot connect to the Dask scheduler at 'tcp://127.0.0.1:1'"),
])
def test_cli_sweep_errors_name_the_value_and_write_nothing(args, message, tmp_path, capsys):
    assert main(["sweep", *args, "--out", str(tmp_path / "X")]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "X").exists()


def test_cli_refuses_a_folder_that_is_not_this_sweep(tmp_path, capsys):
    (tmp_path / "other.txt").write_text("x")
    assert main(["sweep", "examples.pid_msd", "--grid", "kp=1,2", "--out", str(tmp_path)]) == 2
    assert "is not a sweep folder" in capsys.readouterr().err
    assert main(["sweep-summary", str(tmp_path)]) == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == ["other.txt"]
