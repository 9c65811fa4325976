"""The exact Jacobian of a diagram of equations, for SciPy's implicit solvers."""

import numpy as np
import sympy as sp
from hypothesis import given, settings, strategies as st

from blocks import Block, Constant, Gain, Port, Sum
from blocks.symbolic import Input, Output, State, SymbolicBlock, SymbolicPlant
from diagrams import Diagram, compile_diagram, simulate
from diagrams.engine.jacobian import exact_jacobian
from tests.example_diagrams import tracking_diagram


def circle():
    """The unit circle as equations of t (a reference with time in it)."""
    t = sp.Symbol("t")
    return SymbolicBlock(SymbolicPlant("circle", "unit circle", time=t, outputs=[
        Output("q", [sp.cos(t), sp.sin(t), t + sp.pi / 2]), Output("U", [sp.S.One, sp.S.One])]))


def stiff_diagram():
    x1, x2, u = sp.symbols("x1 x2 u")
    stiff = SymbolicPlant("stiff", "a stiff pair", states=[State(x1, 1.0), State(x2, 0.0)], inputs=[Input("u", [u])],
                          outputs=[Output("y", [x1])], derivatives=[-1000.0 * (x1 - x2), -x2 + u])
    d = Diagram("stiff")
    d.add("p", SymbolicBlock(stiff))
    d.add("k", Gain(-0.5))
    d.add("one", Constant(1.0))
    d.add("s", Sum("++"))
    d.connect("p.y", "k.u")
    d.connect("k.y", "s.u1")
    d.connect("one.y", "s.u2")
    d.connect("s.y", "p.u")
    return d


def finite_differences(c, t, x, h=1e-6):
    x = np.asarray(x, float)
    cols = []
    for i in range(len(x)):
        e = np.zeros_like(x)
        e[i] = h
        cols.append((np.asarray(c.stage(t, x + e)) - np.asarray(c.stage(t, x - e))) / (2 * h))
    return np.array(cols).T


@settings(max_examples=20, deadline=None)
@given(st.floats(0, 10), st.lists(st.floats(-2, 2), min_size=3, max_size=3))
def test_chain_rule_through_the_diagram_against_finite_differences(t, x):
    c = compile_diagram(tracking_diagram(circle()), 1e-3, backend="python")
    jac = exact_jacobian(c)
    assert np.allclose(jac(t, x), finite_differences(c, t, x), rtol=1e-6, atol=1e-7)


def test_stiff_loop_jacobian_is_exact_and_bdf_agrees_with_the_closed_form():
    c = compile_diagram(stiff_diagram(), 1e-2, backend="python")
    # dx/dt = A x + b with u = 1 - 0.5 x1
    A = np.array([[-1000.0, 1000.0], [-0.5, -1.0]])
    assert np.allclose(exact_jacobian(c)(0.3, [0.2, 0.7]), A, rtol=1e-14)
    r = simulate(stiff_diagram(), 2.0, 1e-2, solver="BDF", rtol=1e-10, atol=1e-12)
    from scipy.linalg import expm
    b = np.array([0.0, 1.0])
    x0 = np.array([1.0, 0.0])
    xinf = -np.linalg.solve(A, b)
    want = np.array([(expm(A * t) @ (x0 - xinf) + xinf)[0] for t in r.time])
    assert np.allclose(r["p.y"][:, 0], want, atol=1e-7)


class PythonSource(Block):
    outputs = (Port("q", 3), Port("U", 2))

    def compute_outputs(self, t, x, u):
        return [np.cos(t), np.sin(t), t], [1.0, 1.0]


def test_no_exact_jacobian_when_a_stage_block_has_no_equations():
    c = compile_diagram(tracking_diagram(PythonSource()), 1e-3, backend="python")
    assert exact_jacobian(c) is None
