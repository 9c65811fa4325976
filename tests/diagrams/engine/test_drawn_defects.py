"""Defects the random diagrams (tests/diagrams/random) found, each as the smallest diagram that shows it."""

import numpy as np
import pytest
import sympy as sp

from blocks import Block, Constant, Gain, Integrator, Port, RateLimiter, Sum, TransportDelay
from blocks.symbolic import Input, Output, State, SymbolicBlock, SymbolicParameter, SymbolicPlant
from diagrams import Diagram, simulate
from diagrams.engine.native import find_compiler

try:
    find_compiler()
    HAVE_CC = True
except Exception:  # noqa: BLE001
    HAVE_CC = False
needs_cc = pytest.mark.skipif(not HAVE_CC, reason="no C compiler")


@pytest.fixture(autouse=True)
def own_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("DIAGRAMS_CACHE", str(tmp_path))


def _same_bits(r1, r2):
    assert np.array_equal(r1.time, r2.time) and r1.names == r2.names
    for name in r1.names:
        assert np.array_equal(r1[name], r2[name]), name


class TwoGroups(Block):
    """One state driven by ``b``; ``y1`` depends on no input, ``y2`` on ``a`` only."""

    n_states = 1
    inputs = (Port("b"), Port("a"))
    outputs = (Port("y1", depends_on=()), Port("y2", depends_on=("a",)))

    def compute_outputs(self, t, x, u):
        return ([x[0]], [u[1][0] + x[0]])

    def derivatives(self, t, x, u):
        return [-x[0] + u[0][0]]


def _two_groups():
    d = Diagram()
    d.add("cb", Constant(2.0))
    d.add("blk", TwoGroups())
    d.add("ca", Constant(1.0))
    d.add("ga", Gain(2.0))
    d.add("gb", Gain(3.0))
    for src, dst in (("ca.y", "ga.u"), ("cb.y", "gb.u"), ("ga.y", "blk.a"), ("gb.y", "blk.b")):
        d.connect(src, dst)
    return d


# An input only the state reads (b), from blocks added after it: the block was called before it was computed (a5ab81c).
@pytest.mark.parametrize("backend", ["python", pytest.param("c", marks=needs_cc)])
def test_an_input_only_the_state_reads_is_computed_before_the_block_is_called(backend):
    res = simulate(_two_groups(), 1.0, 0.1, backend=backend)
    x = res["blk.y1"][:, 0]  # x' = -x + 6 from 0, RK4 at 0.1 s: within 1e-6 of the closed form
    assert np.allclose(x, 6.0 * (1.0 - np.exp(-res.time)), atol=1e-6)
    assert np.array_equal(res["blk.y2"][:, 0], x + 2.0)


def _shared_quotient():
    """An input-free output and an input-fed one that share x / (x^2 + 1)."""
    x, u, a, b = sp.symbols("x u a b")
    return SymbolicPlant("split", "a quotient both output groups use", states=[State(x, 0.3)],
                         inputs=[Input("u", [u])], derivatives=[-x + u],
                         outputs=[Output("free", [a * x / (x ** 2 + 1)]), Output("fed", [b * x / (x ** 2 + 1) + u])],
                         parameters=[SymbolicParameter(a, 0.7), SymbolicParameter(b, 0.3)])


# Output groups sharing x / (x^2 + 1): each group's C had its own common subexpressions, 1 ulp off Python (d55d37d).
@needs_cc
def test_a_symbolic_blocks_split_outputs_have_the_bits_of_python_on_the_c_backend():
    def diagram():
        d = Diagram()
        d.add("p", SymbolicBlock(_shared_quotient(), a=0.1))
        d.add("c", Constant(0.5))
        d.connect("c.y", "p.u")
        return d

    _same_bits(simulate(diagram(), 0.1, 0.01, backend="python"), simulate(diagram(), 0.1, 0.01, backend="c"))


# A vector RateLimiter: its equations divided by tau through sympy's common 1/tau, 1 ulp off the block (fixed here).
@needs_cc
def test_a_continuous_rate_limiter_of_several_elements_has_the_bits_of_python_on_the_c_backend():
    def diagram():
        d = Diagram()
        d.add("r", RateLimiter(4.745, -4.616, tau=0.419, y0=0.5, size=2))
        d.add("c", Constant([0.0, -0.459]))
        d.connect("c.y", "r.u")
        return d

    _same_bits(simulate(diagram(), 0.3, 0.01, backend="python"), simulate(diagram(), 0.3, 0.01, backend="c"))


# A dense StateSpace: numpy's A @ x went through OpenBLAS's fused multiply-adds, the fused C has none (fixed here).
@needs_cc
@pytest.mark.parametrize("d", [[[0.0]], [[0.25]]])
def test_a_dense_state_space_has_the_bits_of_python_on_the_c_backend(d):
    import control

    from blocks import Sine, StateSpace

    def diagram():
        a = [[-2.0, 0.9, -0.7], [0.9, -2.4, -0.2], [0.7, -0.2, -1.9]]
        sys = control.ss(a, [[-0.9], [0.5], [0.1]], [[1.0, 0.5, -0.3]], d)
        dg = Diagram()
        dg.add("s", Sine(0.5, 3.0))
        dg.add("ss", StateSpace(sys, x0=[0.3, -0.2, 0.1]))
        dg.connect("s.y", "ss.u")
        return dg

    _same_bits(simulate(diagram(), 0.5, 0.01, backend="python"), simulate(diagram(), 0.5, 0.01, backend="c"))


# A loop behind a TransportDelay: the C stages solved it, Python's did not, the warm-started solver ended elsewhere (558d768).
@needs_cc
def test_a_loop_behind_a_delay_has_the_bits_of_python_on_the_c_backend():
    import warnings

    from diagrams import AlgebraicLoopWarning

    def diagram():
        d = Diagram()
        d.add("s", Sum("++"))
        d.add("k", Gain(0.005))
        d.add("td", TransportDelay(0.005, 0.07))
        d.add("g", Gain(1.0))
        d.add("i", Integrator(-0.085))
        for src, dst in (("td.y", "s.u1"), ("k.y", "s.u2"), ("s.y", "k.u"), ("k.y", "td.u"), ("td.y", "g.u"),
                         ("i.y", "i.u")):
            d.connect(src, dst)
        return d

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AlgebraicLoopWarning)
        _same_bits(simulate(diagram(), 0.1, 0.005, backend="python"), simulate(diagram(), 0.1, 0.005, backend="c"))


def _decay():
    x, a = sp.symbols("x a")
    return SymbolicPlant("decay", "x' = -a x", states=[State(x, 1.0)], outputs=[Output("y", [x])],
                         parameters=[SymbolicParameter(a, 2.0)], derivatives=[-a * x])


def _twice():
    u, k = sp.symbols("u k")
    return SymbolicPlant("twice", "y = k u", inputs=[Input("u", [u])], outputs=[Output("y", [k * u])],
                         parameters=[SymbolicParameter(k, 2.0)])


# linearize of a block with equations and no inputs (or no states): its empty Jacobians reshaped to (-1, 0) (558d768).
@pytest.mark.parametrize("without", ["inputs", "states"])
def test_linearize_takes_a_block_with_equations_and_no_inputs_or_no_states(without):
    from diagrams import linearize

    d = Diagram()
    d.add("g", Gain(3.0))
    d.expose_input("r", "g.u")
    d.expose_output("z", "g.y")
    if without == "inputs":
        d.add("p", SymbolicBlock(_decay()))
        want = ([[-2.0]], [[0.0]], [[0.0], [1.0]], [[3.0], [0.0]])
    else:
        d.add("p", SymbolicBlock(_twice()))
        d.connect("g.y", "p.u")
        want = (np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((2, 0)), [[3.0], [6.0]])
    d.expose_output("y", "p.y")
    sys = linearize(d)
    for got, expected in zip((sys.A, sys.B, sys.C, sys.D), want):
        assert np.array_equal(np.asarray(got).reshape(np.shape(expected)), expected)


# linearize of a diagram without exposed inputs: python-control's ss() squashed B and D of no columns (558d768).
def test_linearize_takes_a_diagram_without_exposed_inputs():
    from diagrams import linearize

    d = Diagram()
    d.add("c", Constant(1.0))
    d.add("i", Integrator())
    d.connect("c.y", "i.u")
    d.expose_output("y", "i.y")
    sys = linearize(d)
    assert (sys.nstates, sys.ninputs, sys.noutputs) == (1, 0, 1)
    assert np.array_equal(sys.A, [[0.0]]) and np.array_equal(sys.C, [[1.0]])


# A sampled block as a model-exchange FmuBlock takes its hit at t0 with its input's start value 0, not the wired 2.0.
@pytest.mark.slow
def test_a_sampled_block_as_a_model_exchange_fmu_takes_its_inputs_at_its_first_hit(tmp_path):
    from blocks import ZeroOrderHold
    from blocks.symbolic import SymbolicSystem
    from fmus import FmuBlock, export_fmu

    path = export_fmu(SymbolicSystem.of_block(ZeroOrderHold(0.01)), tmp_path / "zoh.fmu", interfaces=("me",),
                      step_size=0.01, stop_time=0.05, work_dir=tmp_path)
    d = Diagram()
    d.add("c", Constant(2.0))
    d.add("z", FmuBlock(path, interface="me"))
    d.connect("c.y", "z.u")
    assert np.array_equal(simulate(d, 0.05, 0.01)["z.y"][:, 0], [2.0] * 6)


# A two-column Lookup1D: its columns share the segments' conditions, which the Jacobians' common subexpressions took in.
def test_the_jacobian_of_a_table_of_two_columns_is_its_slopes():
    from blocks import Lookup1D
    from blocks.symbolic import SymbolicSystem

    table = Lookup1D([-1.7, -1.53, -0.14], [[-0.229, -0.897], [0.0, 0.713], [0.0, 0.403]])
    system = SymbolicSystem.of_block(table)
    dgdu = system.jacobian("dgdu")
    values = {p.symbol: p.default for p in system.parameters}
    (u,) = system.input_symbols
    for at, slopes in ((-1.6, [0.229 / 0.17, 1.61 / 0.17]), (-0.5, [0.0, -0.31 / 1.39])):
        got = [float(e.xreplace(values).subs(u, at)) for e in dgdu]
        assert np.allclose(got, slopes, rtol=1e-12), (at, got)


# A relay between fused blocks and a sampled one: the C backend's probe read the relay's output unset (558d768).
@needs_cc
def test_a_relay_before_a_fused_integrator_and_a_hold_runs_on_the_c_backend():
    from blocks import Relay, Sine, ZeroOrderHold

    def diagram():
        d = Diagram()
        d.add("sine", Sine(1.0, 5.0))
        d.add("relay", Relay())
        d.add("i1", Integrator())
        d.add("hold", ZeroOrderHold(0.01))
        d.add("i2", Integrator())
        for src, dst in (("sine.y", "relay.u"), ("relay.y", "i1.u"), ("i1.y", "hold.u"), ("hold.y", "i2.u")):
            d.connect(src, dst)
        return d

    _same_bits(simulate(diagram(), 0.1, 0.01, backend="python"), simulate(diagram(), 0.1, 0.01, backend="c"))


# A square in an equation: Python's x**2 is libm's pow (within 0.52 ulp), gcc's pow(x, 2) the product; 1 ulp apart here.
@needs_cc
def test_a_square_gives_the_same_bits_on_both_backends():
    x, a = sp.symbols("x a")
    model = SymbolicPlant("sq", "y = a x / (x^2 + 1), x' = 0", states=[State(x)], derivatives=[sp.S.Zero],
                          inputs=[], outputs=[Output("y", [a * x / (x**2 + 1)])],
                          parameters=[SymbolicParameter(a, -0.484375)])
    x0 = -0.4053628616387457
    assert (-0.484375 * x0 / (x0 * x0 + 1)) != (-0.484375 * x0 / (x0**2 + 1))  # the point shows it on this libm
    runs = []
    for backend in ("python", "c"):
        d = Diagram()
        d.add("b", SymbolicBlock(model, x0=[x0]))
        runs.append(simulate(d, 0.01, 0.01, backend=backend))
    _same_bits(*runs)
    assert runs[0]["b.y"][0, 0] == -0.484375 * x0 / (x0 * x0 + 1)


# Not a defect of the master: a relay fed by its own output, switched on by its off value and off by its on value,
# has no consistent value; every solver and backend ends at t0 naming it (the properties now reject such a draw).
@pytest.mark.parametrize("solver, backend", [("rk4", "python"), ("LSODA", "python"),
                                             pytest.param("euler", "c", marks=needs_cc)])
def test_a_relay_without_a_consistent_value_ends_the_run_naming_it(solver, backend):
    from blocks import Relay
    from diagrams import SimulationError

    d = Diagram()
    d.add("r", Relay(-0.019, -0.355, -0.897, 0.472))
    d.connect("r.y", "r.u")
    with pytest.raises(SimulationError, match=r"^events do not settle: more than 1000 events in the master step from "
                                              r"t = 0 s .* of Relay 'r' \(chattering"):
        simulate(d, 0.1, 0.01, solver=solver, backend=backend)
