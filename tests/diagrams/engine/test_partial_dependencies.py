"""Per-output dependencies (FMI's ``dependencies``) kept in every ordering, on both backends and in
``linearize``: a block whose outputs depend on different inputs is evaluated when the inputs of
what it gives are known, split into groups of outputs where one evaluation would make a false loop;
an input not computed yet is its placeholder (NaN), which a block that reads it against its
declaration shows."""

import itertools
import math
import warnings

import numpy as np
import pytest

from blocks import Block, Constant, Gain, Port, Sum
from diagrams import AlgebraicLoopWarning, Diagram, SimulationError, linearize, simulate
from diagrams.engine.compile import compile_diagram

BACKENDS = ("python", "c")


class Partial(Block):
    """One state; ``y1`` depends on no input (the state), ``y2`` on ``a`` only; ``b`` drives the state."""

    n_states = 1
    inputs = (Port("b"), Port("a"))
    outputs = (Port("y1", depends_on=()), Port("y2", depends_on=("a",)))

    def compute_outputs(self, t, x, u):
        b, a = u
        return ([x[0]], [x[0] + a[0]])

    def derivatives(self, t, x, u):
        b, a = u
        return [-x[0] + b[0]]


class Liar(Partial):
    """Declares ``y2`` independent of ``b`` but reads it."""

    def compute_outputs(self, t, x, u):
        b, a = u
        return ([x[0]], [x[0] + a[0] + 0.0 * b[0]])


BLOCKS = {"p": Partial, "cb": lambda: Constant(1.0), "ca": lambda: Constant(2.0), "gb": lambda: Gain(2.0),
          "ga": lambda: Gain(3.0)}


def _issue_diagram(order, p=Partial):
    d = Diagram()
    for name in order:
        d.add(name, p() if name == "p" else BLOCKS[name]())
    d.connect("cb.y", "gb.u"); d.connect("gb.y", "p.b")
    d.connect("ca.y", "ga.u"); d.connect("ga.y", "p.a")
    return d


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_issues_diagram_runs_in_every_order_of_its_blocks(backend):
    """x' = -x + 2, x(0) = 0, y2 = x + 6: the 120 orders in which its blocks can be added (before the
    fix, 54 of them read b before it was computed: UnboundLocalError)."""
    x = 2 * (1 - math.exp(-0.1))
    for order in itertools.permutations(BLOCKS):
        res = simulate(_issue_diagram(order), 0.1, 1e-2, backend=backend)
        assert res["p.y1"][-1, 0] == pytest.approx(x, abs=1e-9), order
        assert res["p.y2"][-1, 0] == pytest.approx(x + 6, abs=1e-9), order


def test_the_generated_code_assigns_every_signal_before_it_reads_it():
    """The step functions of the issue's worst order: each name is bound before its first use."""
    source = compile_diagram(_issue_diagram(("gb", "ga", "ca", "cb", "p")), 1e-3, backend="python").source
    for function in source.split("\ndef ")[1:]:
        bound = {"t", "k", "x", "advance", "t0", "dt", "k1"}
        for line in function.splitlines()[1:]:
            target, _, value = line.strip().partition(" = ")
            if not value:
                continue
            for name in (w for w in value.replace("(", " ").replace(",", " ").replace(")", " ").split()
                         if w.startswith("s") and w[1:].isdigit()):
                assert name in bound, f"{name} read before it is assigned in: {line.strip()}"
            bound.update(n.strip() for n in target.split(",") if n.strip())


def test_an_input_read_against_the_declaration_shows_as_nan():
    """A block that reads an input its output does not declare gets NaN there where that input is
    not computed yet, and the run says which signal went non-finite (the placeholder is not a
    plausible value that would hide the lie)."""
    found = 0
    for order in itertools.permutations(BLOCKS):
        try:
            simulate(_issue_diagram(order, Liar), 0.1, 1e-2, backend="python")
        except SimulationError as exc:
            assert "p.y2" in str(exc)
            found += 1
    assert found > 0


def _feedback_through_the_free_output():
    """y1 (the state) -> gain -> a, and y2 = x + a: no algebraic loop (y1 depends on no input), but one
    evaluation of the whole block would need a before y1 is given; b from a constant."""
    d = Diagram()
    d.add("p", Partial())
    d.add("k", Gain(-0.5))
    d.add("c", Constant(1.0))
    d.connect("p.y1", "k.u"); d.connect("k.y", "p.a"); d.connect("c.y", "p.b")
    return d


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_false_loop_is_no_algebraic_loop(backend):
    with warnings.catch_warnings():
        warnings.simplefilter("error", AlgebraicLoopWarning)
        res = simulate(_feedback_through_the_free_output(), 1.0, 1e-3, backend=backend)
    x = 1 - math.exp(-1.0)
    assert res["p.y1"][-1, 0] == pytest.approx(x, abs=1e-12)
    assert res["p.y2"][-1, 0] == pytest.approx(0.5 * x, abs=1e-12)


def test_linearize_keeps_the_dependencies_too():
    """dx/dt = -x + b, y2 = x + a, with a = -0.5 x and b exposed: A = -1, B = 1, C = 0.5, D = 0."""
    d = Diagram()
    d.add("p", Partial())
    d.add("k", Gain(-0.5))
    d.connect("p.y1", "k.u"); d.connect("k.y", "p.a")
    d.expose_input("b", "p.b")
    d.expose_output("y", "p.y2")
    sys = linearize(d, x={"p": [0.3]})
    np.testing.assert_allclose([sys.A[0, 0], sys.B[0, 0], sys.C[0, 0], sys.D[0, 0]], [-1, 1, 0.5, 0], atol=1e-9)


class DiscretePartial(Block):
    """Sampled every 0.1 s: y1 = xd (no input), y2 = 10 a; xd <- xd + b."""

    n_dstates, sample_time = 1, 0.1
    inputs = (Port("b"), Port("a"))
    outputs = (Port("y1", depends_on=()), Port("y2", depends_on=("a",)))

    def compute_outputs(self, t, xd, u):
        return ([xd[0]], [10 * u[1][0]])

    def update(self, t, xd, u):
        return [xd[0] + u[0][0]]


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_sampled_block_in_a_false_loop_runs(backend):
    """y1 -> +1 -> a -> y2 -> b: a loop through the block's two groups of outputs, not an algebraic one
    (refused before as a loop through a sampled block). By hand: a = xd + 1, b = 10 a, xd <- 11 xd + 10."""
    d = Diagram()
    d.add("p", DiscretePartial())
    d.add("one", Constant(1.0))
    d.add("s", Sum("++"))
    d.connect("p.y1", "s.u1"); d.connect("one.y", "s.u2"); d.connect("s.y", "p.a"); d.connect("p.y2", "p.b")
    res = simulate(d, 0.3, 0.1, backend=backend)
    xd = [0.0]
    for _ in range(3):
        xd.append(11 * xd[-1] + 10)
    np.testing.assert_array_equal(res["p.y1"][:, 0], xd)
    np.testing.assert_array_equal(res["p.y2"][:, 0], [10 * (v + 1) for v in xd])


class Halver(Block):
    """y1 = 0.5 a + 1 (depends on a), y2 = 3 (depends on nothing)."""

    inputs = (Port("a"),)
    outputs = (Port("y1"), Port("y2", depends_on=()))

    def compute_outputs(self, t, x, u):
        return ([0.5 * u[0][0] + 1.0], [3.0])


@pytest.mark.parametrize("backend", BACKENDS)
def test_an_algebraic_loop_through_one_group_of_outputs(backend):
    """a = y1 (a true loop, solved: y1 = 2) beside y2, which the loop does not hold up."""
    d = Diagram()
    d.add("h", Halver())
    d.add("g", Gain(1.0))
    d.connect("h.y1", "g.u"); d.connect("g.y", "h.a")
    with pytest.warns(AlgebraicLoopWarning):
        res = simulate(d, 0.2, 0.1, backend=backend)
    np.testing.assert_allclose(res["h.y1"][:, 0], 2.0, rtol=1e-12)
    np.testing.assert_array_equal(res["h.y2"][:, 0], 3.0)


def _shared_quotient():
    """An input-free output and an input-fed one that share x / (x^2 + 1) (found by the random diagrams)."""
    import sympy as sp

    from blocks.symbolic import Input, Output, State, SymbolicParameter, SymbolicPlant

    x, u, a, b = sp.symbols("x u a b")
    return SymbolicPlant("split", "a quotient both output groups use", states=[State(x, 0.3)],
                         inputs=[Input("u", [u])], derivatives=[-x + u],
                         outputs=[Output("free", [a * x / (x ** 2 + 1)]), Output("fed", [b * x / (x ** 2 + 1) + u])],
                         parameters=[SymbolicParameter(a, 0.7), SymbolicParameter(b, 0.3)])


def test_a_symbolic_blocks_parts_have_the_bits_of_python_on_the_c_backend():
    """free -> gain -> u splits the block; each part's C is the statements of all its outputs pruned (the
    common subexpressions Python's g has), not those of the part alone (another rounding)."""
    from blocks.symbolic import SymbolicBlock

    def diagram():
        d = Diagram()
        d.add("p", SymbolicBlock(_shared_quotient(), a=0.1))
        d.add("k", Gain(0.5))
        d.connect("p.free", "k.u"); d.connect("k.y", "p.u")
        return d

    c = compile_diagram(diagram(), 0.01, backend="c")
    assert "p" in c.parts and c.native is not None and "p" in c.native.forms
    python, native = simulate(diagram(), 0.5, 0.01, backend="python"), simulate(diagram(), 0.5, 0.01, backend="c")
    for name in python.names:
        assert np.array_equal(python[name], native[name]), name
