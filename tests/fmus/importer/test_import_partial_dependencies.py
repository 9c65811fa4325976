"""An FMU whose outputs declare partial dependencies, driven by native blocks in a loop that one
evaluation of the whole FMU would make algebraic (the per-output order of diagrams.engine.nodes)."""

import numpy as np
import pytest

from blocks import Constant, Gain
from diagrams import Diagram, simulate
from fmus import FmuBlock


@pytest.mark.parametrize("interface", ["me", "cs"])
def test_an_fmu_with_partial_dependencies_in_a_false_loop(zoo, interface):
    """The zoo's Feedthrough (y.vec[i] depends on u.vec[i] only): y.vec[1] -> 0.5 -> u.vec[2]. One
    evaluation of the FMU would need u.vec[2] before y.vec[1] is given; in groups it runs (an input
    not computed yet is not set: the FMU keeps its value), y.vec[2] = 0.5 u.vec[1] at every point."""
    blk = FmuBlock(zoo[("Feedthrough", "2.0")], interface=interface, step_size=0.1)
    d = Diagram()
    d.add("fmu", blk)
    d.add("half", Gain(0.5))
    d.connect("fmu.y.vec[1]", "half.u"); d.connect("half.y", "fmu.u.vec[2]")
    for i, p in enumerate(p for p in blk.inputs if p.name != "u.vec[2]"):
        d.add(f"c{i}", Constant([2.0] * p.size))
        d.connect(f"c{i}.y", f"fmu.{p.name}", check_units=False)
    res = simulate(d, 0.3, 0.1)
    np.testing.assert_array_equal(res["fmu.y.vec[1]"][:, 0], 2.0)
    if interface == "me":
        np.testing.assert_array_equal(res["fmu.y.vec[2]"][:, 0], 1.0)
    else:  # a co-simulation FMU's outputs are those of its last step: u.vec[2] = 1 from the second point on
        np.testing.assert_array_equal(res["fmu.y.vec[2]"][1:, 0], 1.0)
