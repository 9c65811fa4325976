"""A sweep's files under fault: each written atomically, a damaged one found on resume (named, moved
aside, run again), every error naming its file, and non-finite metrics written as strict JSON."""

import json
import os
import shutil
import subprocess

import pytest

from diagrams.__main__ import main
from diagrams.scenarios import jsonfiles
from diagrams.scenarios.sweep import SweepError, SweepWarning, summarize, sweep
from sweep_targets import quick


def _strict(path):
    """``path`` parsed as strict JSON (NaN and Infinity refused, as jq and JavaScript do)."""
    def refuse(name):
        raise ValueError(f"{path.name}: {name} is not JSON")
    return json.loads(path.read_text(), parse_constant=refuse)


def _record(source):
    rec = json.loads(source if isinstance(source, bytes) else source.read_bytes())
    del rec["seconds"]
    return rec


def test_a_truncated_run_file_is_named_moved_aside_and_run_again(client, tmp_path):
    args = (quick, tmp_path, {"k": [1, 2]}, 2)
    first = sweep(*args, client=client)
    assert len(first["executed"]) == 4
    run = tmp_path / "runs" / "k=1,seed=0.json"
    whole = run.read_bytes()
    run.write_bytes(whole[: len(whole) // 2])  # what a crash mid-write left before writes were atomic
    with pytest.warns(SweepWarning) as seen:
        again = sweep(*args, client=client)
    [warning] = [str(w.message) for w in seen]
    assert str(run) in warning and "damaged" in warning and "k=1,seed=0.json.damaged-1" in warning
    assert "\n" not in warning
    assert again["executed"] == ["k=1,seed=0"] and len(again["skipped"]) == 3
    assert _record(run) == _record(whole)  # run again: the same record but for its time
    assert (tmp_path / "runs" / "k=1,seed=0.json.damaged-1").read_bytes() == whole[: len(whole) // 2]
    run.write_text('{"name": "k=1,seed=0"}\n')  # JSON, but not a run record
    with pytest.warns(SweepWarning, match=r"damaged-2"):
        sweep(*args, client=client)
    assert "4 runs: 4 done, 0 failed, 0 missing" in (tmp_path / "summary.md").read_text()


def test_a_damaged_run_file_is_named_by_sweep_summary(client, tmp_path, capsys):
    sweep(quick, tmp_path, {"k": [1]}, 2, client=client)
    run = tmp_path / "runs" / "k=1,seed=1.json"
    run.write_text(run.read_text()[:-5])
    assert main(["sweep-summary", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(run) in err[0] and "not a complete JSON document" in err[0]
    with pytest.raises(SweepError, match="run the same sweep again"):
        summarize(tmp_path)


@pytest.mark.parametrize("text, why", [
    ("{", "not a complete JSON document"),
    ("", "empty"),
    ('{"target": 1}', "not a sweep manifest"),
    ('{"target": "x", "grid": {"k": [1]}, "seeds": 10000000000000, "overrides": {}}', "1e+13 runs"),
    ("\xff", "not UTF-8"),
])
def test_a_damaged_sweep_json_is_named_on_resume_and_by_sweep_summary(text, why, tmp_path, capsys):
    (tmp_path / "sweep.json").write_bytes(text.encode("latin-1"))
    with pytest.raises(SweepError) as info:
        sweep(quick, tmp_path, {"k": [1]}, 2)
    assert str(tmp_path / "sweep.json") in str(info.value) and why in str(info.value)
    assert main(["sweep-summary", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(tmp_path / "sweep.json") in err[0] and why in err[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sweep.json"]


def test_non_finite_metrics_are_strict_json_that_the_summary_reads(client, tmp_path):
    out = sweep(quick, tmp_path, {"k": [1, 2]}, 2, client=client)
    for name in out["runs"]:
        rec = _strict(tmp_path / "runs" / f"{name}.json")
        assert rec["metrics"]["ratio"] is None and rec["metrics"]["top"] is None and rec["metrics"]["low"] is None
        assert rec["non_finite"] == {"/metrics/ratio": "nan", "/metrics/top": "inf", "/metrics/low": "-inf"}
    _strict(tmp_path / "sweep.json")
    rows = {line.split(",")[1]: line.split(",")[2:] for line in (tmp_path / "summary.csv").read_text().splitlines()[1:]
            if line.startswith("1,")}
    assert rows["value"] == ["2", "0", "1.5", repr(0.7071067811865476), "1.0", "2.0"]
    assert rows["ratio"][2] == "nan" and rows["top"][2] == "inf" and rows["low"][2] == "-inf"
    if shutil.which("jq"):
        jq = subprocess.run(["jq", "-c", ".non_finite", str(tmp_path / "runs" / "k=1,seed=0.json")],
                            capture_output=True, text=True, check=True)
        assert json.loads(jq.stdout)["/metrics/ratio"] == "nan"


def test_dumps_and_loads_round_trip_every_non_finite_number_by_its_pointer():
    doc = {"a/b": [1.0, float("nan"), {"~x": float("-inf")}], "c": float("inf"), "d": None}
    text = jsonfiles.dumps(doc)
    plain = json.loads(text)
    assert plain["non_finite"] == {"/a~1b/1": "nan", "/a~1b/2/~0x": "-inf", "/c": "inf"}
    assert plain["a/b"][1] is None and plain["d"] is None
    back = jsonfiles.loads(text)
    assert back["a/b"][1] != back["a/b"][1] and back["a/b"][2]["~x"] == float("-inf") and back["c"] == float("inf")
    assert back["d"] is None and "non_finite" not in back
    for bad in ('{"a": NaN}', '{"a": 1, "non_finite": {"/b": "nan"}}', '{"a": 1, "non_finite": {"/a": "nan"}}',
                '{"a": null, "non_finite": {"/a": "big"}}', "[1]"):
        with pytest.raises(ValueError):
            jsonfiles.loads(bad)


def test_an_atomic_write_syncs_the_file_and_its_folder_and_leaves_the_old_file_on_failure(tmp_path, monkeypatch):
    path = tmp_path / "x.json"
    path.write_text("old\n")
    synced = []
    real = os.fsync
    monkeypatch.setattr(os, "fsync", lambda fd: (synced.append(os.path.realpath(f"/proc/self/fd/{fd}")), real(fd)))
    jsonfiles.write_atomic(path, "new\n")
    assert path.read_text() == "new\n"
    assert len(synced) == 2 and synced[1] == str(tmp_path) and synced[0].startswith(str(tmp_path / ".x.json."))
    with pytest.raises(RuntimeError), jsonfiles.atomic_path(path) as tmp:
        tmp.write_text("half")
        raise RuntimeError("the machine stops")
    assert path.read_text() == "new\n" and sorted(p.name for p in tmp_path.iterdir()) == ["x.json"]


def test_read_json_is_bounded_and_names_the_file(tmp_path):
    path = tmp_path / "big.json"
    path.write_text(json.dumps({"a": "x" * 100}))
    with pytest.raises(jsonfiles.JsonFileError, match=rf"{path}: larger than 50 bytes"):
        jsonfiles.read_json(path, limit=50)
    with pytest.raises(jsonfiles.JsonFileError, match=rf"{tmp_path / 'none.json'}: no such file"):
        jsonfiles.read_json(tmp_path / "none.json", limit=50)


def test_a_readings_summary_with_an_infinite_distance_is_strict_json_and_feeds_the_report(tmp_path):
    """A combination whose figure is 0 has an infinite distance to the thesis' (score's ln): readings.json
    writes it as null, named in "non_finite", and the report reads it back."""
    from diagrams.scenarios import get
    from diagrams.scenarios import readings as rd
    from diagrams.scenarios.report import readings_section
    from diagrams.scenarios.sweep import plan

    name = "thesis.ch4.comparison"
    folder = tmp_path / name
    (folder / "runs").mkdir(parents=True)
    labels = [rd._label(c) for c in rd.combinations(name, "small")]
    man = {"target": "diagrams.scenarios.readings:evaluate", "grid": {"reading": labels}, "seeds": None,
           "overrides": {"table": name}}
    jsonfiles.write_atomic(folder / "sweep.json", jsonfiles.dumps(man))
    figures = {f"{v}.{i}.E_f": 0.0 for v, idx in get(name).thesis.items() for i in idx}
    for run, params in plan(man["grid"], None):
        metrics = {"score.claims_held": 3, "score.claims": 5, "score.best_held": 1, "score.columns": 5,
                   "score.log_distance": float("inf"), "sound": 1, **figures}
        jsonfiles.write_atomic(folder / "runs" / f"{run}.json",
                               jsonfiles.dumps({"name": run, "params": params, "metrics": metrics, "seconds": 1.0}))
    rd.summarize_readings(folder)
    info = _strict(folder / "readings.json")
    assert info["rows"][0]["log_distance"] is None and info["non_finite"]["/rows/0/log_distance"] == "inf"
    section = "\n".join(readings_section(name, tmp_path))
    assert "#### Readings of Table 4.1" in section and "| inf |" in section
