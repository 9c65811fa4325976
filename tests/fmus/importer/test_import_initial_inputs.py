"""An FMU whose initial state is calculated from its input (the zoo's InitFromInput: x := u in initialization mode,
der(x) = -x, y = x) starts from the input the diagram gives it at t0, not from the input's start value (0):
the inputs are set before ``exitInitializationMode``, from the diagram's first evaluation. Closed form:
x(t) = u e^{-t}."""

import numpy as np
import pytest

from blocks import Constant, Gain
from diagrams import Diagram, simulate
from fmus import FmuBlock

U = 2.0


def _run(blk, t_end=1.0, dt=0.01, **kw):
    d = Diagram()
    d.add("c", Constant(U / 4.0))
    d.add("g", Gain(4.0))  # the input is computed (c -> g -> fmu), not a start value
    d.add("f", blk)
    d.connect("c.y", "g.u")
    d.connect("g.y", "f.u")
    return simulate(d, t_end, dt, **kw)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("solver", ["rk4", "RK45"])
def test_the_initial_state_sees_the_wired_input(zoo, version, solver):
    r = _run(FmuBlock(zoo[("InitFromInput", version)], interface="me"), solver=solver)
    t, y = r.time, np.asarray(r["f.y"]).ravel()
    assert y[0] == pytest.approx(U, abs=1e-12)
    np.testing.assert_allclose(y, U * np.exp(-t), rtol=0, atol=1e-6)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_analyses_start_it_with_the_given_input(zoo, version):
    """linearize and trim set the operating point through the FMU's own initialisation: its state starts at
    the u given (the start value is 0), and it linearizes there."""
    from diagrams import linearize
    from diagrams.analysis.model import PointModel

    d = Diagram()
    d.add("f", FmuBlock(zoo[("InitFromInput", version)], interface="me"))
    d.expose_input("u", "f.u")
    d.expose_output("y", "f.y")
    model = PointModel(d)
    with model.running(0.0, model.input_vector({"u": [U]})):
        assert list(model.state_vector(None)) == [U]
    sys = linearize(d, u={"u": [U]})
    np.testing.assert_allclose(sys.A, [[-1.0]], atol=1e-6)
    np.testing.assert_allclose(sys.C, [[1.0]], atol=1e-6)
