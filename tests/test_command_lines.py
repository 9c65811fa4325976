"""Both command lines (``python -m diagrams``, ``python -m fmus``) under malformed, empty, huge and
non-ASCII arguments: every subcommand exits 0 done, 2 bad arguments (nothing written), 1 a failed
run, with ONE line on standard error naming the culprit and never a traceback. In-process through
``main(argv)`` (fast); in subprocesses where a signal or a closed pipe is the point."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from diagrams.__main__ import main as diagrams_main
from fmus.__main__ import main as fmus_main

ROOT = Path(__file__).resolve().parents[1]
HUGE = "9" * 5000

# (argv, exit status, a piece of the error line); d: python -m diagrams, f: python -m fmus
TABLE = [
    # run
    ("d", ["run", "", "--out", "x"], 2, "unknown scenario ''"),
    ("d", ["run", "examples.pid_msd", "--out", "x", "--set", ""], 2, "--set '' must be written name=value"),
    ("d", ["run", "examples.pid_msd", "--out", "x", "--set", "=1"], 2, "must be written name=value"),
    ("d", ["run", "examples.pid_msd", "--out", "x", "--set", "k=1e999"], 2, "has no parameter 'k'"),
    ("d", ["run", "examples.pid_msd", "--out", "x", "--set", "kp=1e999"], 2, "parameter kp = inf must be"),
    ("d", ["run", "examples.pid_msd", "--out", "x", "--set", "ä=1"], 2, "has no parameter 'ä'"),
    ("d", ["run", "examples.pid_msd", "--out", "x", "--set", "kp=ä"], 2, "parameter kp = 'ä' must be"),
    ("d", ["run", "examples.pid_msd", "--out", "x", "--set", f"kp={HUGE}"], 2, "parameter kp = '999"),
    ("d", ["run", "examples.pid_msd", "--out", "x", "--set", "kp=" + "9" * 20000], 2, "more than 10000"),
    ("d", ["run", "examples.pid_msd", "--out", "x", "--set", "kp=" + "-" * 5000 + "1"], 2, "nested too deep"),
    ("d", ["run", "examples.pid_msd", "--out", "x", "--set", "kp=[" * 500 + "]" * 500], 2, "parameter kp"),
    ("d", ["run", "examples.pid_msd", "--out", "x", "--set", "dt=1e-300"], 2, "master steps"),
    ("d", ["run", "examples.pid_msd", "--out", "x", "--set", "t_end=-1"], 2, "parameter t_end = -1"),
    ("d", ["run", "examples.pid_msd", "--out", ""], 2, "--out '' is empty"),
    ("d", ["run", "examples.pid_msd", "--out", " "], 2, "--out ' ' is empty"),
    ("d", ["run", "examples.pid_msd", "--out", "/proc/x"], 2, "--out '/proc/x': cannot create a folder in /proc"),
    ("d", ["run", "examples.pid_msd", "--out", "/dev/null"], 2, "--out '/dev/null' is a file, not a folder"),
    ("d", ["run", "examples.pid_msd", "--out", "/dev/null/x"], 2, "/dev/null is a file, not a folder"),
    ("d", ["run", "thesis.ch3.scale", "--out", "x", "--set", "n=1000000000"], 2, "parameter n = 1000000000"),
    ("d", ["run", "thesis.ch3.scale", "--out", "x", "--set", "n=0"], 2, "parameter n = 0"),
    ("d", ["run", "thesis.ch2.comparison", "--out", "x", "--set", "seed=-1"], 2, "parameter seed = -1"),
    ("d", ["run", "examples.pid_msd", "--out", "x", "--backend", "gpu"], 2, "invalid choice: 'gpu'"),
    ("d", ["run", "examples.pid_msd"], 2, "the following arguments are required: --out"),
    ("d", ["run"], 2, "the following arguments are required: name, --out"),
    ("d", [], 2, "the following arguments are required: cmd"),
    ("d", ["nope"], 2, "invalid choice: 'nope'"),
    ("d", ["ä"], 2, "invalid choice: 'ä'"),
    ("d", ["list", "extra"], 2, "unrecognized arguments: extra"),
    ("d", ["bench", "extra"], 2, "unrecognized arguments: extra"),
    # show, blocks
    ("d", ["show", ""], 2, "unknown scenario ''"),
    ("d", ["show", "ä" * 1000], 2, "unknown scenario"),
    ("d", ["blocks", "nonexistent"], 2, "no block named 'nonexistent'"),
    ("d", ["blocks", ""], 2, "no block named ''"),
    ("d", ["blocks", "ä"], 2, "no block named 'ä'"),
    # draw, export-ssp, run-ssp
    ("d", ["draw", "examples.pid_msd", "--out", "x.unknown"], 2, "cannot draw to 'x.unknown'"),
    ("d", ["draw", "examples.pid_msd", "--out", ""], 2, "--out '' is empty"),
    ("d", ["draw", "examples.pid_msd", "--out", "/nonexistent/dir/x.dot"], 2, "the folder /nonexistent/dir does not"),
    ("d", ["draw", "nope", "--out", "x.dot"], 2, "unknown scenario 'nope'"),
    ("d", ["draw", "examples.pid_msd", "--out", "x.dot", "--variant", ""], 2, "has no variant ''"),
    ("d", ["export-ssp", "examples.pid_msd", "--out", "/nonexistent/dir/x.ssp"], 2, "/nonexistent/dir does not exist"),
    ("d", ["export-ssp", "examples.pid_msd", "--out", ""], 2, "--out '' is empty"),
    ("d", ["export-ssp", "examples.pid_msd", "--out", "."], 2, "--out '.' is a folder, not a file"),
    ("d", ["run-ssp", "/nonexistent.ssp", "--out", "x"], 2, "F.ssp '/nonexistent.ssp': no such file"),
    ("d", ["run-ssp", "", "--out", "x"], 2, "F.ssp '' is empty"),
    ("d", ["run-ssp", "/", "--out", "x"], 2, "F.ssp '/': a folder, not a file"),
    ("d", ["run-ssp", "x.ssp", "--out", "x", "--dt", "0"], 2, "argument --dt: '0' is not a positive number"),
    ("d", ["run-ssp", "x.ssp", "--out", "x", "--dt", "nan"], 2, "argument --dt: 'nan' is not a positive number"),
    ("d", ["run-ssp", "x.ssp", "--out", "x", "--dt", "-1"], 2, "argument --dt: '-1' is not a positive number"),
    ("d", ["run-ssp", "x.ssp", "--out", "x", "--dt", "1e999"], 2, "argument --dt: '1e999' is not a positive"),
    # sweep, sweep-summary, readings
    ("d", ["sweep", "examples.pid_msd", "--out", "s", "--grid", "k="], 2, "--grid 'k=' has no values"),
    ("d", ["sweep", "examples.pid_msd", "--out", "s", "--grid", "kp=ä,ö"], 2, "parameter kp = 'ä' must be"),
    ("d", ["sweep", "examples.pid_msd", "--out", "s", "--grid", "kp=" + "[" * 500], 2, "parameter kp = '[[[["),
    ("d", ["sweep", "thesis.ch2.comparison", "--out", "s", "--seeds", "-1"], 2, "--seeds -1 must be"),
    ("d", ["sweep", "thesis.ch2.comparison", "--out", "s", "--seeds", str(10 ** 12)], 2, "1e+12 runs"),
    ("d", ["sweep", "thesis.ch2.comparison", "--out", "s", "--seeds", HUGE], 2, "argument --seeds: invalid int"),
    ("d", ["sweep", "thesis.ch2.comparison", "--out", "s", "--seeds", "abc"], 2, "argument --seeds: invalid int"),
    ("d", ["sweep", "examples.pid_msd", "--out", "s", "--workers", "0"], 2, "--workers 0 must be"),
    ("d", ["sweep", "examples.pid_msd", "--out", "s", "--scheduler", ""], 2, "--scheduler '' is not a Dask"),
    ("d", ["sweep", "examples.pid_msd", "--out", "s", "--scheduler", "tcp://ä:1"], 2, "is not a Dask"),
    ("d", ["sweep", "examples.pid_msd", "--out", "s", "--run-timeout", "-1"], 2, "--run-timeout -1.0 must be"),
    ("d", ["sweep", "examples.pid_msd", "--out", "s", "--max-runs", "-1"], 2, "--max-runs -1 must be"),
    ("d", ["sweep", "examples.pid_msd", "--out", ""], 2, "--out '' is empty"),
    ("d", ["sweep-summary", "/nonexistent"], 2, "/nonexistent is not a sweep folder"),
    ("d", ["sweep-summary", ""], 2, "DIR '' is empty"),
    ("d", ["reproduce", "--out", "r", "--jobs", "0"], 2, "--jobs 0 must be a positive integer"),
    ("d", ["reproduce", "--out", "r", "--only", "nope"], 2, "unknown scenario 'nope'"),
    ("d", ["reproduce", "--out", "", "--only", "examples.pid_msd"], 2, "--out '' is empty"),
    ("d", ["readings", "nope", "--out", "r"], 2, "no declared readings for 'nope'"),
    ("d", ["readings", "thesis.ch2.comparison", "--out", "r", "--grid-size", "xx"], 2, "grid size 'xx'"),
    ("d", ["readings", "thesis.ch2.comparison", "--out", "r", "--workers", "0"], 2, "--workers 0 must be"),
    ("d", ["readings", "thesis.ch2.comparison", "--out", ""], 2, "--out '' is empty"),
    # python -m fmus
    ("f", [], 2, "the following arguments are required: COMMAND"),
    ("f", ["bogus"], 2, "invalid choice: 'bogus'"),
    ("f", ["list", "extra"], 2, "unrecognized arguments: extra"),
    ("f", ["export", ""], 2, "unknown export target ''"),
    ("f", ["export", "a:b:c"], 2, "unknown export target 'a:b:c'"),
    ("f", ["export", "ä"], 2, "unknown export target 'ä'"),
    ("f", ["export", "nope.nope:f"], 2, "cannot import nope.nope"),
    ("f", ["export", "os:no_such"], 2, "os has no function 'no_such'"),
    ("f", ["export", "unicycle", "--fmi", "9"], 2, "unsupported FMI version '9'"),
    ("f", ["export", "unicycle", "--fmi", ""], 2, "unsupported FMI version ''"),
    ("f", ["export", "unicycle", "--interfaces", "xx"], 2, "unknown FMU interface 'xx'"),
    ("f", ["export", "unicycle", "--interfaces", ""], 2, "unknown FMU interface ''"),
    ("f", ["export", "unicycle", "--out", "/nonexistent/dir/x.fmu", "--source-only"], 2, "does not exist"),
    ("f", ["export", "unicycle", "--out", "", "--source-only"], 2, "--out '' is empty"),
    ("f", ["export", "unicycle", "--out", "/", "--source-only"], 2, "--out '/' is a folder, not a file"),
    ("f", ["export", "unicycle", "--name", "", "--source-only"], 2, "must be a C identifier (letters, digits, _), got ''"),
    ("f", ["export", "unicycle", "--name", "ä", "--source-only"], 2, "must be a C identifier"),
    ("f", ["export", "tests.test_command_lines:refuses_to_build", "--source-only"], 1,
     "export target 'tests.test_command_lines:refuses_to_build' failed: ValueError: no model today"),
    ("f", ["export", "os:getcwd", "--source-only"], 1, "export target 'os:getcwd' returned str"),
    ("f", ["export", "os:system", "--source-only"], 1, "export target 'os:system' failed: TypeError: "),
    ("f", ["export", "sys:exit", "--source-only"], 1, "export target 'sys:exit' exited (SystemExit: None)"),
    ("f", ["export", "os:cpu_count", "--source-only"], 1, "export target 'os:cpu_count' returned int"),
    ("f", ["export", "math:pi", "--source-only"], 2, "math has no function 'pi'"),
]


def refuses_to_build():
    """An export target whose function raises ValueError: a failed export (1), not a bad name (2)."""
    raise ValueError("no model today")


def _call(which, argv):
    try:
        return (diagrams_main if which == "d" else fmus_main)(argv)
    except SystemExit as exc:  # argparse's refusals
        return exc.code


@pytest.mark.parametrize("which, argv, status, text", TABLE,
                         ids=[f"{w}-{i}-{' '.join(a)[:40]}" for i, (w, a, _, _) in enumerate(TABLE)])
def test_every_subcommand_refuses_a_bad_argument_with_one_line(which, argv, status, text, tmp_path, monkeypatch,
                                                                capsys):
    monkeypatch.chdir(tmp_path)
    assert _call(which, argv) == status
    cap = capsys.readouterr()
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1, cap.err
    assert lines[0].startswith("error: ") and text in lines[0] and "Traceback" not in cap.err
    if status == 2:
        assert list(tmp_path.iterdir()) == []  # refused before anything was written


def test_a_run_that_fails_on_the_progress_line_ends_it_before_the_error(tmp_path, capsys):
    argv = ["run", "examples.pid_msd", "--out", str(tmp_path / "r"), "--no-figures", "--set", "t_end=1",
            "--set", "tau=1e-7"]  # a filter far faster than dt: RK4 diverges in the run
    assert diagrams_main(argv) == 1
    err = capsys.readouterr().err
    *before, last = err.rstrip("\n").split("\n")
    assert before and before[-1].lstrip("\r").startswith("  PID: t = ")
    assert last.startswith("error: ") and "non-finite value in signal 'plant.y'" in last and "\r" not in last


def test_a_file_that_is_not_an_ssp_is_a_failed_run_with_one_line(tmp_path, capsys):
    (tmp_path / "x.ssp").write_bytes(b"not a zip")
    assert diagrams_main(["run-ssp", str(tmp_path / "x.ssp"), "--out", str(tmp_path / "r")]) == 1
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and "x.ssp" in lines[0]


def test_run_ssp_names_its_dt_option_where_the_ssp_has_no_step(tmp_path, capsys, monkeypatch):
    """The message comes from diagrams.ssp.read (load_ssp's own, naming its argument); the command line
    names --dt instead, and a missing option is a bad argument."""
    import diagrams.ssp as ssp
    from diagrams.__main__ import _SSP_NO_STEP

    assert _SSP_NO_STEP in (ROOT / "diagrams" / "ssp" / "read.py").read_text()  # the text rewritten is still there
    (tmp_path / "x.ssp").write_bytes(b"PK")

    def no_step(path, validate=True, dt=None):
        raise ssp.SspError(f"x.ssp: no step size in the SSP or its FMUs; {_SSP_NO_STEP}")

    monkeypatch.setattr(ssp, "load_ssp", no_step)
    assert diagrams_main(["run-ssp", str(tmp_path / "x.ssp"), "--out", str(tmp_path / "r")]) == 2
    assert capsys.readouterr().err == ("error: x.ssp: no step size in the SSP or its FMUs; give the master step: "
                                       "--dt SECONDS\n")
    assert not (tmp_path / "r").exists()


def test_an_unexpected_error_is_one_line_naming_its_kind(monkeypatch, capsys):
    from diagrams import scenarios

    def broken():
        raise KeyError("index")

    monkeypatch.setattr(scenarios, "names", broken)
    assert diagrams_main(["list"]) == 1
    assert capsys.readouterr().err == "error: KeyError: 'index'\n"


# ------------------------------------------------------------------------ subprocesses
def _env():
    return {**os.environ, "PYTHONPATH": str(ROOT)}


@pytest.mark.slow
@pytest.mark.parametrize("argv", [["diagrams", "show", "thesis.ch2.comparison"], ["diagrams", "blocks"],
                                  ["fmus", "list"]])
def test_a_reader_that_goes_away_ends_the_output_quietly(argv, tmp_path):
    """``... | head``: standard output closed before the command writes; no message, status 0 or 141."""
    proc = subprocess.Popen([sys.executable, "-m", *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            cwd=tmp_path, env=_env())
    proc.stdout.close()
    err = proc.stderr.read()
    assert proc.wait(timeout=120) in (0, 141) and err == b""


@pytest.mark.slow
def test_show_into_head_in_a_shell_is_quiet(tmp_path):
    out = subprocess.run(["bash", "-o", "pipefail", "-c",
                          f"{sys.executable} -m diagrams show thesis.ch2.comparison | head -1"],
                         capture_output=True, text=True, cwd=tmp_path, env=_env(), timeout=120)
    assert out.stdout.startswith("thesis.ch2.comparison: ") and len(out.stdout.splitlines()) == 1
    assert out.stderr == "" and out.returncode in (0, 141)


@pytest.mark.slow
def test_ctrl_c_in_a_run_ends_with_one_line_and_130(tmp_path):
    proc = subprocess.Popen([sys.executable, "-m", "diagrams", "run", "examples.pid_msd", "--out", str(tmp_path),
                             "--no-figures", "--backend", "python", "--set", "t_end=2000"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=tmp_path, env=_env())
    seen, deadline = b"", time.monotonic() + 120
    while b"t = " not in seen and time.monotonic() < deadline:  # wait until it runs
        seen += os.read(proc.stderr.fileno(), 4096)
    proc.send_signal(signal.SIGINT)
    rest = proc.stderr.read()
    assert proc.wait(timeout=60) == 130
    err = (seen + rest).decode()
    assert "Traceback" not in err and err.endswith("\nerror: interrupted\n")
    assert err.split("\n")[-2] == "error: interrupted"
