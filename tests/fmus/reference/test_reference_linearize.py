"""``linearize`` and ``trim`` through model-exchange FMUs others wrote (the Reference FMUs), against closed forms.

VanDerPol (``der(x0) = x1``, ``der(x1) = mu (1 - x0^2) x1 - x0``, outputs x0 and x1) provides directional
derivatives (FMI 2.0 ``providesDirectionalDerivative``, FMI 3.0 ``providesDirectionalDerivatives`` and adjoints):
its linearisation is exact (1e-8). Dahlquist (``der(x) = -k x``) and StateSpace (``der(x) = A x + B u``,
``y = C x + D u``, FMI 3.0, with inputs) do not: central differences of the FMU's own functions (1e-5).
"""

import numpy as np
import pytest

from blocks import Gain
from diagrams import Diagram, linearize, trim
from fmus import FmuBlock

MU = 1.0  # VanDerPol's default


def _vdp_jacobian(x0, x1, mu=MU):
    return np.array([[0.0, 1.0], [-2.0 * mu * x0 * x1 - 1.0, mu * (1.0 - x0 * x0)]])


def _alone(blk, name="f"):
    d = Diagram()
    d.add(name, blk)
    for p in blk.inputs:
        d.expose_input(p.name, f"{name}.{p.name}")
    for p in blk.outputs:
        d.expose_output(p.name, f"{name}.{p.name}")
    return d


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_vanderpol_linearized_exactly_by_its_directional_derivatives(reference_fmus, version):
    blk = FmuBlock(reference_fmus.path("VanDerPol", version), interface="me")
    d = _alone(blk)
    rng = np.random.default_rng(3)
    for x in rng.uniform(-2.0, 2.0, (5, 2)):
        sys = linearize(d, x={"f": x})
        np.testing.assert_allclose(sys.A, _vdp_jacobian(*x), rtol=0, atol=1e-8)
        np.testing.assert_allclose(sys.C, np.eye(2), rtol=0, atol=1e-8)
        assert sys.jacobians["f"].startswith("directional derivatives")
    assert blk.fmu is None  # started for the analysis, stopped after it


def test_dahlquist_by_central_differences(reference_fmus):
    blk = FmuBlock(reference_fmus.path("Dahlquist", "2.0"), interface="me", parameters={"k": 3.0})
    sys = linearize(_alone(blk), x={"f": [0.7]})
    np.testing.assert_allclose(sys.A, [[-3.0]], rtol=1e-5)
    assert sys.jacobians["f"] == "finite differences"


def test_statespace_with_inputs_by_central_differences(reference_fmus):
    """The FMU's default matrices (its modelDescription's start values), read back through linearize."""
    blk = FmuBlock(reference_fmus.path("StateSpace", "3.0"), interface="me")
    md = {v.name: v for v in blk.md.modelVariables}
    A, B, C, D = (np.array([float(s) for s in md[k].start.split()]).reshape(3, 3) for k in "ABCD")
    sys = linearize(_alone(blk), x={"f": [0.3, -0.2, 0.1]}, u={"u": [1.0, 0.5, -1.0]})
    for got, want in zip((sys.A, sys.B, sys.C, sys.D), (A, B, C, D)):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-5)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_an_fmu_in_a_loop_with_native_blocks(reference_fmus, version):
    """A native gain closes VanDerPol's x0 onto ... nothing it reads (it has no inputs): the exposed output is
    the gain's, so C = g dx0/dx: the chain rule joins the FMU's exact Jacobian with a native block's."""
    d = Diagram()
    d.add("vdp", FmuBlock(reference_fmus.path("VanDerPol", version), interface="me"))
    d.add("g", Gain(2.5))
    d.connect("vdp.x0", "g.u")
    d.expose_output("y", "g.y")
    sys = linearize(d, x={"vdp": [0.5, -1.0]})
    np.testing.assert_allclose(sys.C, [[2.5, 0.0]], atol=1e-12)
    np.testing.assert_allclose(sys.A, _vdp_jacobian(0.5, -1.0), atol=1e-8)


def test_trim_through_an_fmu(reference_fmus):
    """VanDerPol's one equilibrium is the origin; trim finds it from a guess, by the FMU's Jacobian."""
    d = _alone(FmuBlock(reference_fmus.path("VanDerPol", "2.0"), interface="me"))
    op = trim(d, x={"f": [0.3, -0.2]})
    np.testing.assert_allclose(op.x, [0.0, 0.0], atol=1e-9)
    assert op.residual < 1e-9


def test_trim_of_statespace_is_its_closed_form_equilibrium(reference_fmus):
    """With the input held, der(x) = A x + B u = 0 at x = -A^-1 B u (trim by central differences)."""
    blk = FmuBlock(reference_fmus.path("StateSpace", "3.0"), interface="me")
    md = {v.name: v for v in blk.md.modelVariables}
    A, B = (np.array([float(s) for s in md[k].start.split()]).reshape(3, 3) for k in "AB")
    u = np.array([1.0, 0.5, -1.0])
    op = trim(_alone(blk), x={"f": [0.1, 0.2, 0.3]}, u={"u": u})
    np.testing.assert_allclose(op.x, -np.linalg.solve(A, B @ u), atol=1e-9)
