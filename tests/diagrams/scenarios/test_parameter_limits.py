"""``--set NAME=VALUE`` under attack: a value that would build an impossible diagram, need more
memory than the machine has or run for ever is a bad argument (exit 2, one line naming the
parameter), refused before anything is built."""

import re

import pytest

from diagrams.__main__ import main
from diagrams.scenarios import ScenarioError, get, parse_overrides
from diagrams.scenarios.parameters import Param
from diagrams.scenarios.registry import MAX_STEPS


@pytest.mark.parametrize("name, setting, message", [
    ("thesis.ch3.scale", "n=0", "parameter n = 0 must be a whole number >= 1 and <= 10000"),
    ("thesis.ch3.scale", "n=-1", "parameter n = -1 must be a whole number >= 1 and <= 10000"),
    ("thesis.ch3.scale", "n=1000000000", "parameter n = 1000000000 must be a whole number >= 1 and <= 10000"),
    ("thesis.ch2.comparison", "seed=-1", "parameter seed = -1 must be None or a whole number >= 0"),
    ("thesis.ch3.hexagon", "seed=-1", "parameter seed = -1 must be a whole number >= 0"),
    ("thesis.ch3.scale", "topology=star", "parameter topology = 'star' must be a word (one of ring, tree)"),
    ("thesis.ch3.hexagon", "variants=XYZ", "parameter variants = 'XYZ' must be some of SOCA, DSMC, ADFOFTSMC, "
                                           "separated by ','"),
    ("thesis.ch3.hexagon", "variants=SOCA,SOCA", "parameter variants = 'SOCA,SOCA' must be some of"),
    ("thesis.ch3.hexagon", "variants=''", "parameter variants = '' must be some of"),
    ("thesis.ch2.comparison", "variants=['XX']", "parameter variants = ['XX'] must be a non-empty list of words "
                                                 "(one of ISM, ISMC, FISM, FFOISM)"),
    ("thesis.ch2.comparison", "variants=[]", "parameter variants = [] must be a non-empty list"),
    ("thesis.ch4.comparison", "variants=['XX']", "parameter variants = ['XX'] must be a non-empty list of words "
                                                 "(one of DSM, DPSM)"),
    ("thesis.ch2.triangle", "variant=XX", "parameter variant = 'XX' must be a word (one of ISM, ISMC, FISM, FFOISM)"),
    ("thesis.ch4.comparison", "Np=100000", "parameter Np = 100000 must be a whole number >= 1 and <= 50"),
    ("thesis.ch4.comparison", "Nc=5", "Nc = 5 must not exceed Np = 4"),
    ("thesis.ch3.hexagon", "beta1=8", "beta1 = 8 and beta2 = 9 must be odd with beta1 < beta2 < 2 beta1 (3.16)"),
    ("thesis.ch3.hexagon", "beta1=1000000001", "must be odd with beta1 < beta2 < 2 beta1"),
    ("thesis.ch3.scale", "sample_time=1e-300", "sample_time = 1e-300 s must be at least the master step dt = 0.001 s"),
    ("thesis.ch4.comparison", "Ts=1e-300", "Ts = 1e-300 s must be at least the master step dt = 0.001 s"),
])
def test_values_that_cannot_make_a_run_are_refused_naming_the_parameter(name, setting, message):
    with pytest.raises(ScenarioError, match=re.escape(message)):
        get(name).params(parse_overrides([setting]))


@pytest.mark.parametrize("argv, message", [
    (["--set", "n=1000000000"], "parameter n = 1000000000 must be a whole number >= 1 and <= 10000"),
    (["--set", "n=0"], "parameter n = 0 must be"),
    (["--set", "seed=-1"], "parameter seed = -1 must be a whole number >= 0"),
    (["--set", "dt=1e-300"], f"variant 'ADFOFTSMC': 1e+301 master steps (t_end - t0 = 10 s at dt = 1e-300 s), "
                             f"more than the limit of {MAX_STEPS:.0e}"),
    (["--set", "t_end=1e300", "--set", "log_interval=1e290"], "1e+303 master steps"),
])
def test_cli_refuses_them_at_once_with_exit_2_and_one_line(argv, message, tmp_path, capsys):
    assert main(["run", "thesis.ch3.scale", "--out", str(tmp_path / "X"), *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and message in err[0]
    assert not (tmp_path / "X").exists()


def test_the_step_limit_holds_for_a_sweep_s_runs_too():
    from diagrams.scenarios.sweep import run_one

    rec = run_one("examples.pid_msd", {"dt": 1e-300, "t_end": 1.0})
    assert rec["error"].startswith("ScenarioError: scenario 'examples.pid_msd', variant 'PID': 1e+300 master steps")


def test_param_kinds_say_what_they_accept():
    assert Param(None).accepts() == "None or a whole number >= 0"
    assert Param(7, low=1, high=50).accepts() == "a whole number >= 1 and <= 50"
    assert Param("a,b", choices=("a", "b", "c"), separator=",").accepts() == "some of a, b, c, separated by ','"
    assert Param(["a"], choices=("a", "b")).accepts() == "a non-empty list of words (one of a, b)"
    spec = Param("a,b", choices=("a", "b", "c"), separator=",")
    assert spec.check("s", "v", " c , a ") == " c , a " and spec.check("s", "v", "b") == "b"
    for bad in ("", "a,,b", "a,a", "d", 3, ["a"]):
        with pytest.raises(ValueError):
            spec.check("s", "v", bad)
    for bad in ([], ["a", "a"], ["z"], "a"):
        with pytest.raises(ValueError):
            Param(["a"], choices=("a", "b")).check("s", "v", bad)
