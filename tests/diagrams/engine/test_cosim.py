"""The co-simulation protocol declared on the block contract (blocks.core) is what the coupling uses."""

import pytest

from blocks import Block, Clock, Port
from diagrams import Diagram, DiagramError, simulate

H = 0.1


class Stepper(Block):
    """A co-simulation integrator of its input that records what the coupling gives it."""

    inputs = (Port("u"),)
    outputs = (Port("y", depends_on=()),)
    cosim, sample_time = True, H

    def start(self, t0):
        self.y, self.calls, self.snapshots = 0.0, [], []

    def compute_outputs(self, t, x, u):
        return ([self.y],)

    def do_step(self, t, h, u, slopes=None):
        self.calls.append((round(t, 12), slopes))
        self.y += h * u[0][0] + (0.0 if slopes is None else 0.5 * h * h * slopes[0][0])


class SlopeStepper(Stepper):
    accepts_input_slopes = True


class RollingStepper(SlopeStepper):
    can_roll_back = True

    def get_state(self):
        self.snapshots.append("get")
        return self.y

    def set_state(self, snapshot):
        self.snapshots.append("set")
        self.y = snapshot

    def free_state(self, snapshot):
        self.snapshots.append("free")


class Derivative(Stepper):
    """Declares output derivatives: its output's slope is its input (y' = u)."""

    output_derivative_order = 1

    def start(self, t0):
        super().start(t0)
        self.asked, self.u = [], 0.0

    def do_step(self, t, h, u, slopes=None):
        self.u = u[0][0]
        super().do_step(t, h, u, slopes)

    def output_derivatives(self, port):
        self.asked.append(port)
        return [self.u]


def _run(blk, **kw):
    d = Diagram()
    d.add("c", Clock())
    d.add("b", blk)
    d.connect("c.y", "b.u")
    return simulate(d, 0.5, H, **kw)


def test_the_protocol_defaults_to_nothing_and_a_cosimulation_fmu_declares_input_slopes():
    assert (Block.accepts_input_slopes, Block.can_roll_back, Block.output_derivative_order) == (False, False, 0)
    importer = pytest.importorskip("fmus.importer")
    assert importer.CoSimulationFmu.accepts_input_slopes is True  # the co-simulation part takes them
    assert importer.ModelExchangeFmu.accepts_input_slopes is False


def test_a_block_declaring_input_slopes_gets_them_with_linear_extrapolation():
    blk = SlopeStepper()
    res = _run(blk, extrapolation="linear")
    assert [t for t, _ in blk.calls] == [0.0, 0.1, 0.2, 0.3, 0.4]
    assert all(s is not None and s[0][0] == pytest.approx(1.0, abs=1e-12) for _, s in blk.calls)  # d(clock)/dt
    assert res["b.y"][-1, 0] == pytest.approx(0.5 ** 2 / 2, abs=1e-12)  # the linear input integrated exactly
    blk = SlopeStepper()
    _run(blk, extrapolation="hold")
    assert all(s is None for _, s in blk.calls)  # held inputs: no slopes


def test_a_block_not_declaring_input_slopes_gets_none_even_if_its_do_step_takes_them():
    blk = Stepper()  # do_step(t, h, u, slopes=None), but accepts_input_slopes is not declared
    _run(blk, extrapolation="linear")
    assert len(blk.calls) == 5 and all(s is None for _, s in blk.calls)


def test_a_block_that_cannot_roll_back_is_refused_with_cosim_iterations():
    with pytest.raises(DiagramError, match=r"cosim_iterations = 3 repeats each step from the blocks' saved "
                                           r"states, which co-simulation block\(s\) \['b'\] cannot save"):
        _run(SlopeStepper(), extrapolation="linear", cosim_iterations=3)


def test_a_block_declaring_roll_back_is_saved_restored_and_freed_at_each_iterated_step():
    blk = RollingStepper()
    res = _run(blk, extrapolation="linear", cosim_iterations=2)
    assert blk.snapshots == ["get", "set", "free"] * 5  # two passes per step: one roll back
    assert len(blk.calls) == 10
    assert res["b.y"][-1, 0] == pytest.approx(0.5 ** 2 / 2, abs=1e-12)


def test_output_derivatives_are_asked_of_a_block_declaring_them_only():
    blk = Derivative()
    _run(blk, extrapolation="linear")
    assert blk.asked == ["y"] * 5
    plain = SlopeStepper()
    plain.output_derivatives = lambda port: pytest.fail("asked a block of order 0 for output derivatives")
    _run(plain, extrapolation="linear")


class Square(Block):
    """A co-simulation source whose output is t^2 at the end of each of its steps (exact)."""

    outputs = (Port("y", depends_on=()),)
    cosim, sample_time = True, H

    def start(self, t0):
        self.t = t0

    def compute_outputs(self, t, x, u):
        return ([self.t ** 2],)

    def do_step(self, t, h, u, slopes=None):
        self.t = t + h


def _square_into_stepper(coupling):
    d = Diagram()
    d.add("sq", Square())
    d.add("st", SlopeStepper())
    d.connect("sq.y", "st.u")
    return simulate(d, 1.0, H, coupling=coupling, extrapolation="linear")["st.y"][:, 0]


def _by_hand(gauss_seidel, n=10):
    """The stepper integrates its input linear over each step from u(t) to an end value: Gauss-Seidel's
    is what the source reached at t + h (it stepped first), (t + h)^2: the trapezoidal rule; Jacobi's is
    the source's output extrapolated from its last two points, 2 t^2 - (t - h)^2 (held at the first)."""
    y, out = 0.0, [0.0]
    for k in range(n):
        t = k * H
        end = (t + H) ** 2 if gauss_seidel else (t * t if k == 0 else 2 * t * t - (t - H) ** 2)
        y += H * (t * t + end) / 2
        out.append(y)
    return out


@pytest.mark.parametrize("coupling", ["gauss-seidel", "jacobi"])
def test_linear_extrapolation_ends_each_input_at_its_schemes_value(coupling):
    """Gauss-Seidel's end values are the outputs the blocks before reached at t + h, Jacobi's the
    extrapolated ones: each run equals its scheme written by hand, and the two differ."""
    got = _square_into_stepper(coupling)
    assert got == pytest.approx(_by_hand(coupling == "gauss-seidel"), abs=1e-12)
    other = _by_hand(coupling != "gauss-seidel")
    assert max(abs(a - b) for a, b in zip(got, other)) > 1e-3
