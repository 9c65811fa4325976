"""A thesis plant exported as a model-exchange FMU, under a native controller, linearizes as the same loop with
the native plant (its sympy Jacobians): the FMU's directional derivatives (FMI 2.0 and 3.0) are the exact ones."""

import numpy as np
import pytest

from blocks import Gain, Sum
from blocks.symbolic import PlantBlock
from diagrams import Diagram, linearize
from fmus import FmuBlock, export_fmu
from fmus.export.registry import load

K = np.array([[2.0, 0.5], [-0.5, 2.0]])
X = [0.3, -0.2, 0.4, 0.6, -0.1]  # pose (x, y, theta), velocities (v, w)
DELTA = [0.05, -0.02, 0.01]


def _loop(plant) -> Diagram:
    """tau = -K U + r on the dynamic robot; r and Delta exposed, the pose and the head velocity out."""
    d = Diagram("robot under a velocity feedback")
    d.add("robot", plant)
    d.add("K", Gain(-K))
    d.add("sum", Sum("++", size=2))
    d.connect("robot.U", "K.u", check_units=False)
    d.connect("K.y", "sum.u1", check_units=False)
    d.connect("sum.y", "robot.tau", check_units=False)
    d.expose_input("r", "sum.u2")
    d.expose_input("Delta", "robot.Delta")
    d.expose_output("q", "robot.q")
    d.expose_output("v_xy", "robot.v_xy")
    return d


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_exported_plant_linearizes_as_the_native_one(tmp_path, version):
    plant = load("dynamic_robot")
    native = linearize(_loop(PlantBlock(plant)), x={"robot": X}, u={"r": [0.1, -0.3], "Delta": DELTA})
    path = export_fmu(plant, tmp_path / f"robot{version[0]}.fmu", version, "me", work_dir=tmp_path)
    fmu = FmuBlock(path, interface="me", vectors=True)
    sys = linearize(_loop(fmu), x={"robot": X}, u={"r": [0.1, -0.3], "Delta": DELTA})
    assert sys.jacobians["robot"].startswith("directional derivatives")
    assert native.jacobians["robot"] == "exact"
    for got, want in zip((sys.A, sys.B, sys.C, sys.D), (native.A, native.B, native.C, native.D)):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-8)
    assert np.abs(native.A).max() > 0.1  # not a trivial point


def test_adjoint_and_directional_derivatives_agree(zoo):
    """FMI 3.0's adjoint derivatives (one call per row) give the Jacobian the directional ones give (one call
    per column): the zoo's Oscillator offers both, d der/d (x, v, u) and d (y, w)/d (x, v, u) exact."""
    from fmus.importer.jacobians import fmu_jacobians

    blk = FmuBlock(zoo[("Oscillator", "3.0")], interface="me")
    blk.start(0.0)
    try:
        point = (0.3, [0.4, -0.7], ([0.25],))
        by_rows, by_columns = fmu_jacobians(blk, *point, adjoint=True), fmu_jacobians(blk, *point, adjoint=False)
    finally:
        blk.stop()
    assert by_rows[4].endswith("(fmi3GetAdjointDerivative)") and by_columns[4].endswith("Directional" "Derivative)")
    k, c, d = 4.0, 0.5, 1.0  # its start values
    np.testing.assert_array_equal(by_columns[0], [[0.0, 1.0], [-k, -c]])
    np.testing.assert_array_equal(by_columns[3], [[d], [0.0]])
    for a, b in zip(by_rows[:4], by_columns[:4]):
        np.testing.assert_array_equal(a, b)
