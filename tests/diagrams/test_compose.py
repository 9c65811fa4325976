"""A diagram composed into one SymbolicSystem (diagrams.compose): the system, run by the tests' own RK4
loop (tests/system_loop.py), gives the master's result; what cannot be composed is refused by name."""

import numpy as np
import pytest
import sympy as sp

from blocks import Constant, Gain, Sum
from blocks.library.function import Function
from blocks.robots import TrackingLaw, Unicycle
from blocks.robots.trajectories import Circle
from blocks.symbolic import Input, Output, State, SymbolicBlock, SymbolicPlant
from diagrams import Diagram, DiagramError, simulate
from diagrams.scenarios.registry import get
from diagrams.scenarios.thesis import exportables
from tests.system_loop import run_system


def _tracking_loop():
    d = Diagram("tracking loop")
    d.add("ref", Circle(radius=1.0, omega=0.5))
    d.add("law", TrackingLaw(kx=2.0, ky=5.0, kth=2.0))
    d.add("robot", Unicycle([0.5, -0.3, 0.2], d=0.1))
    d.connect("ref.q", "law.q_r")
    d.connect("ref.U", "law.U_r")
    d.connect("robot.q", "law.q")
    d.connect("law.U", "robot.U")
    d.expose_output("q", "robot.q")
    d.expose_output("U", "law.U")
    return d


def test_a_continuous_loop_composed_runs_as_the_master_runs_it():
    d = _tracking_loop()
    system = d.as_system("tracking")
    assert (system.n_states, system.n_inputs, system.n_outputs) == (3, 0, 5)
    assert {"law.kx", "robot.d", "ref.radius"} <= {p.name for p in system.parameters}
    assert [s.name for s in system.states] == ["robot.x", "robot.y", "robot.theta"]
    t, y, _ = run_system(system, 3.0, 1e-2)
    res = simulate(d, 3.0, 1e-2, backend="python")
    np.testing.assert_allclose(y[:, :3], res["robot.q"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(y[:, 3:], res["law.U"], rtol=0, atol=1e-12)


def test_a_discrete_controller_on_a_continuous_plant_keeps_the_masters_hits():
    """Chapter 4's DSM closed loop: the controller sampled every 0.1 s, its output held."""
    d = exportables.ch4_closed_loop()
    system = d.as_system()
    assert system.sample_time == 0.1 and len(system.discrete_states) == 2
    assert all(system.is_discrete_output(i) for i in range(3, 5))  # U: the controller's held output
    assert not system.is_discrete_output(0)  # q: the follower's state
    t, y, _ = run_system(system, 2.0, 1e-3)
    res = simulate(d, 2.0, 1e-3, backend="python")
    np.testing.assert_allclose(y[:, :3], res["follower.q"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(y[:, 3:], res["ctrl.U"], rtol=0, atol=1e-9)


def test_exposed_inputs_and_subsystems_are_resolved():
    inner = Diagram("inner")
    inner.add("k", Gain(3.0))
    inner.expose_input("e", "k.u")
    inner.expose_output("y", "k.y")
    d = Diagram("outer")
    d.add("sub", inner)
    d.add("s", Sum("+-"))
    d.add("c", Constant(0.5))
    d.connect("sub.y", "s.u1")
    d.connect("c.y", "s.u2")
    d.expose_input("r", "sub.e")
    d.expose_output("out", "s.y")
    system = d.as_system("outer")
    assert [p.name for p in system.parameters] == ["sub.k.k", "c.c0"]  # a subsystem's block: sub.k
    r = system.input_symbols[0]
    values = {p.symbol: p.default for p in system.parameters}
    assert sp.simplify(system.output_expressions[0].xreplace(values) - (3 * r - 0.5)) == 0


def _discrete(name, ts, offset=0.0):
    xk, u = sp.symbols("xk u")
    return SymbolicPlant(name, "x[k+1] = x[k] + u", inputs=[Input("u", [u])], outputs=[Output("y", [xk])],
                         discrete_states=[State(xk)], updates=[xk + u], sample_time=ts, offset=offset)


@pytest.mark.parametrize("case, message", [
    ("python_block", r"block 'f' \(Function\) has no equations"),
    ("unexposed", r"input 'k.u' is neither connected nor exposed.*expose_input"),
    ("loop", r"algebraic loop through blocks"),
    ("clocks", r"samples every 0.2 s .* an exported model has one clock"),
    ("no_output", r"exposes no output"),
    ("bad_name", r"model name '2x' is not a C identifier"),
])
def test_what_cannot_be_composed_is_refused_by_name(case, message):
    d = Diagram("bad")
    if case == "python_block":
        d.add("f", Function(lambda t, u: u))
        d.expose_input("e", "f.u")
        d.expose_output("y", "f.y")
    elif case == "unexposed":
        d.add("k", Gain(2.0))
        d.expose_output("y", "k.y")
    elif case == "loop":
        d.add("a", Gain(2.0))
        d.add("b", Gain(0.1))
        d.connect("a.y", "b.u")
        d.connect("b.y", "a.u")
        d.expose_output("y", "a.y")
    elif case == "clocks":
        d.add("p", SymbolicBlock(_discrete("p", 0.1)))
        d.add("q", SymbolicBlock(_discrete("q", 0.2)))
        d.connect("p.y", "q.u")
        d.connect("q.y", "p.u")
        d.expose_output("y", "p.y")
    elif case in ("no_output", "bad_name"):
        d.add("c", Constant(1.0))
        if case == "bad_name":
            d.expose_output("y", "c.y")
    with pytest.raises(DiagramError, match=message):
        d.as_system("2x" if case == "bad_name" else None)


def test_chapter_4s_predictive_controller_stays_in_python():
    """DPSM solves a QP at each hit (4.25)-(4.27): the closed loop is refused, naming the block."""
    from diagrams.scenarios.thesis import ch4

    d = ch4.build_variant(get("thesis.ch4.comparison").params(), "DPSM")
    d.expose_output("q", "follower.q")
    with pytest.raises(DiagramError, match=r"block 'ctrl' \(DPSMFormation\) has no equations"):
        d.as_system("dpsm")


def test_an_exposed_name_must_be_an_identifier():
    d = Diagram("names")
    d.add("k", Gain(2.0))
    d.expose_input("e", "k.u")
    d.expose_output("y out", "k.y")
    with pytest.raises(DiagramError, match="exposed output 'y out' is not an identifier"):
        d.as_system()
