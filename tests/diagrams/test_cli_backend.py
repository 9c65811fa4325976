"""The command line's --backend: the same metrics from C and Python, and the refusals."""

import json

import pytest

from diagrams.__main__ import main
from diagrams.engine.native import find_compiler


def _metrics(folder):
    return json.loads((folder / "metrics.json").read_text())


def test_run_with_either_backend_gives_the_same_metrics(tmp_path):
    try:
        find_compiler()
    except Exception as exc:  # noqa: BLE001
        pytest.skip(f"no C compiler: {exc}")
    args = ["run", "thesis.ch2.comparison", "--no-figures", "--set", "t_end=1.0", "--set", "variants=['FFOISM']"]
    assert main(args + ["--out", str(tmp_path / "c"), "--backend", "c"]) == 0
    assert main(args + ["--out", str(tmp_path / "py"), "--backend", "python"]) == 0
    c, py = _metrics(tmp_path / "c")["variants"], _metrics(tmp_path / "py")["variants"]
    for index, values in py["FFOISM"].items():
        got = c["FFOISM"][index]
        for key in values if isinstance(values, dict) else [None]:
            want = values[key] if key else values
            have = got[key] if key else got
            assert have == pytest.approx(want, rel=1e-9, abs=1e-15), (index, key)


def test_backend_c_without_a_compiler_exits_1_naming_why(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("DIAGRAMS_CC", "none")
    code = main(["run", "examples.pid_msd", "--out", str(tmp_path), "--no-figures", "--backend", "c"])
    assert code == 1
    assert "backend 'c': $DIAGRAMS_CC = 'none' is not a program on the PATH" in capsys.readouterr().err


def test_an_unknown_backend_is_a_bad_argument(tmp_path, capsys):
    with pytest.raises(SystemExit) as info:
        main(["run", "examples.pid_msd", "--out", str(tmp_path), "--backend", "gpu"])
    assert info.value.code == 2 and "invalid choice: 'gpu'" in capsys.readouterr().err
