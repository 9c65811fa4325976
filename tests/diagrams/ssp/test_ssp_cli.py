"""``python -m diagrams export-ssp`` and ``run-ssp``: a scenario with a block that cannot be exported is
refused naming the block; an exported archive runs and writes its CSV."""

import csv

import numpy as np

from diagrams import Diagram, simulate
from diagrams.__main__ import main
from diagrams.ssp import export_ssp
from fmus import FmuBlock


def test_export_ssp_of_a_scenario_names_the_block_it_cannot_export(tmp_path, capsys):
    assert main(["export-ssp", "examples.thermostat", "--out", str(tmp_path / "room.ssp")]) == 1
    err = capsys.readouterr().err
    assert "error: block 'relay' (Relay 'relay'" in err and "cannot go into an SSP: only FmuBlocks and blocks with equations" in err
    assert not (tmp_path / "room.ssp").exists()


def test_run_ssp_writes_the_result(ssp_fmus, tmp_path, capsys):
    d = Diagram("two")
    d.add("pend", FmuBlock(ssp_fmus["pendulum"], interface="cs", parameters={"m": 2.0}))
    d.add("ctrl", FmuBlock(ssp_fmus["integrator"], interface="cs"))
    d.connect("pend.angle", "ctrl.u", check_units=False)
    d.connect("ctrl.x", "pend.tau", check_units=False)
    path = export_ssp(d, tmp_path / "two.ssp", dt=0.01, t_end=0.5)
    assert main(["run-ssp", str(path), "--out", str(tmp_path / "out")]) == 0
    assert "51 points, t = 0..0.5 s, dt = 0.01 s" in capsys.readouterr().out
    with open(tmp_path / "out" / "result.csv") as f:
        rows = list(csv.DictReader(f))
    ref = simulate(d, 0.5, 0.01)
    assert len(rows) == 51
    got = np.array([float(r["pend.angle"]) for r in rows])
    assert np.max(np.abs(got - ref["pend.angle"][:, 0])) < 1e-12
