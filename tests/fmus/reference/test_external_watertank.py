"""OpenModelica 1.11's WaterTank FMU (FMI 2.0, model exchange; test data in ``shared/external-fmus``) against
the tool's own result ``_ref.csv`` with the options of ``_ref.opt`` (0 to 1 s, step 0.0005 s, rtol 1e-6).

Its variables are locals (``tank.level``, ``control1.valve``, ...), recorded as observed variables. Defect #2:
the FMU computes its algebraic variables in ``fmi2GetDerivatives`` only, so a value read after
``fmi2SetContinuousStates`` belongs to the point of the last derivative evaluation: under SciPy's solvers
(LSODA at dt = 0.5 ms) ``tank.level`` read 0.0995 at t = 0.1 s where the tool, FMPy and RK4 have 0.1. Every
logged value belongs to the logged time, whatever the solver.

It breaks a rule of the standard (FMPy's validation): its ModelStructure's InitialUnknowns omit the state
derivatives, so it runs with ``validate=False``.
"""

import csv

import numpy as np
import pytest

from diagrams import Diagram, simulate
from fmus import FmuBlock, FmuError

NAME = "WaterTank_TestSingleWaterTank"


@pytest.fixture(scope="module")
def watertank(external_fmus):
    folder = external_fmus / "openmodelica-1.11-watertank"
    if not (folder / f"{NAME}.fmu").is_file():
        pytest.skip(f"no {NAME}.fmu in {folder}")
    with open(folder / f"{NAME}_ref.csv", newline="") as f:
        rows = list(csv.reader(f))
    data = np.array([[float(x) for x in r] for r in rows[1:]])
    keep = np.r_[data[1:, 0] != data[:-1, 0], True]  # a time listed twice: the row after the event
    opts = dict(line.strip().split(", ") for line in (folder / f"{NAME}_ref.opt").read_text().splitlines() if line)
    return folder / f"{NAME}.fmu", rows[0][1:], data[keep], {k: float(v) for k, v in opts.items() if k != "SolverType"}


def test_it_breaks_a_rule_named_in_one_line(watertank):
    path = watertank[0]
    with pytest.raises(FmuError) as err:
        FmuBlock(path, interface="me")
    text = str(err.value)
    assert "\n" not in text and "ModelStructure/InitialUnknowns does not contain the expected set of variables" in text
    assert "FmuBlock(..., validate=False) runs it anyway" in text


@pytest.mark.parametrize("solver", ["rk4", "RK45", "DOP853", "LSODA", "BDF"])
def test_every_logged_value_belongs_to_the_logged_time(watertank, solver):
    path, names, ref, opts = watertank
    d = Diagram()
    d.add("tank", FmuBlock(path, interface="me", observe=names, validate=False))
    res = simulate(d, opts["StopTime"], opts["StepSize"], t0=opts["StartTime"], solver=solver,
                   rtol=opts["RelTol"], atol=opts["RelTol"] * 1e-2)
    np.testing.assert_allclose(res.time, ref[:, 0], rtol=0, atol=1e-12)
    i = int(np.argmin(np.abs(res.time - 0.1)))
    assert res["tank.tank.level"][i, 0] == pytest.approx(0.1, abs=1e-12)  # the report's point
    for j, name in enumerate(names):
        np.testing.assert_allclose(res[f"tank.{name}"][:, 0], ref[:, j + 1], rtol=0, atol=1e-9, err_msg=name)
