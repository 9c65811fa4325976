"""The first evaluation of every block in a run is checked against its declaration (diagrams.engine.firstcheck)."""

import pytest

from blocks import Block, BlockError, Constant, Integrator, Port, Sum
from diagrams import AlgebraicLoopWarning, BlockContractError, Diagram, compile_diagram, simulate


class TwoSlopes(Block):
    """Declares one continuous state, returns two derivatives."""

    n_states = 1
    inputs = (Port("u"),)
    outputs = (Port("y", depends_on=()),)

    def compute_outputs(self, t, x, u):
        return ([x[0]],)

    def derivatives(self, t, x, u):
        return [u[0][0], 2.0]


class Outputs(Block):
    """Returns ``ys`` from compute_outputs, whatever its one output port of size 2 declares."""

    outputs = (Port("y", 2),)

    def __init__(self, ys):
        self.ys = ys

    def compute_outputs(self, t, x, u):
        return self.ys


class Counter(Block):
    """A discrete counter whose update returns two values for its one discrete state."""

    n_dstates, sample_time = 1, 0.1
    outputs = (Port("y"),)

    def compute_outputs(self, t, x, u):
        return ([x[0]],)

    def update(self, t, xd, u):
        return [xd[0] + 1.0, 0.0]


class TwoIndicators(Block):
    """A hybrid block declaring one event indicator and returning two."""

    hybrid, n_states, n_events = True, 1, 1
    outputs = (Port("x", depends_on=()),)

    def compute_outputs(self, t, x, u):
        return ([x[0]],)

    def derivatives(self, t, x, u):
        return [1.0]

    def event_indicators(self, t, x, u):
        return [x[0] - 0.5, 1.0]


def _bad_derivatives_before_an_integrator():
    d = Diagram()
    d.add("c", Constant(1.0))
    d.add("bad", TwoSlopes())
    d.add("i", Integrator())
    d.connect("c.y", "bad.u")
    d.connect("bad.y", "i.u")
    return d


@pytest.mark.parametrize("solver", ["rk4", "RK45"])
def test_too_many_derivatives_are_refused_before_they_reach_the_next_blocks_state(solver):
    """Under RK4 the extra value used to land in the Integrator's state; under RK45 a bare broadcast error."""
    with pytest.raises(BlockContractError, match=r"TwoSlopes 'bad': derivatives\(\) returned 2 values "
                                                 r"for 1 continuous states"):
        simulate(_bad_derivatives_before_an_integrator(), 1.0, 0.1, solver=solver)


def _outputs(ys):
    d = Diagram()
    d.add("src", Outputs(ys))
    d.add("k", Sum("++", size=2))
    d.connect("src.y", "k.u1")
    d.connect("src.y", "k.u2")
    return d


def test_the_wrong_number_of_outputs_names_the_block_and_its_ports():
    with pytest.raises(BlockError, match=r"Outputs 'src': compute_outputs\(\) returned 2 values for 1 output "
                                         r"ports \['y'\]"):
        simulate(_outputs(([1.0, 2.0], [3.0])), 1.0, 0.1)


def test_the_wrong_size_of_one_output_names_the_port_and_both_sizes():
    with pytest.raises(BlockError, match=r"Outputs 'src': compute_outputs\(\) output port 'y': expected size 2, "
                                         r"got size 3"):
        simulate(_outputs(([1.0, 2.0, 3.0],)), 1.0, 0.1)


def test_the_wrong_size_of_a_discrete_update_is_refused_at_its_first_hit():
    d = Diagram()
    d.add("n", Counter())
    with pytest.raises(BlockError, match=r"Counter 'n': update\(\) returned 2 values for 1 discrete states"):
        simulate(d, 1.0, 0.1)


def test_the_wrong_number_of_event_indicators_of_a_hybrid_block_is_refused():
    d = Diagram()
    d.add("h", TwoIndicators())
    with pytest.raises(BlockError, match=r"TwoIndicators 'h': event_indicators\(\) returned 2 values for 1 "
                                         r"event indicators"):
        simulate(d, 1.0, 0.1)


class Doubling(Block):
    """A feedthrough block that returns two values on its one-element output."""

    inputs = (Port("u"),)
    outputs = (Port("y"),)

    def compute_outputs(self, t, x, u):
        return ([u[0][0], u[0][0]],)


def test_a_block_in_an_algebraic_loop_is_checked_too():
    d = Diagram()
    d.add("g", Doubling())
    d.connect("g.y", "g.u")  # a loop of one block
    with pytest.warns(AlgebraicLoopWarning), pytest.raises(
            BlockError, match=r"Doubling 'g': compute_outputs\(\) output port 'y': expected size 1, got size 2"):
        simulate(d, 1.0, 0.1)


def test_after_the_first_evaluation_the_generated_code_calls_the_bare_methods():
    c = compile_diagram(_outputs(([1.0, 2.0],)), 0.1, backend="python")  # the Python code path
    src = c.blocks["src"]
    c.reset(0.0)
    assert c.ns["out0"] != src.compute_outputs  # a checking wrapper, put there by the run's reset
    simulate(c, 1.0, 0.1)
    assert c.ns["out0"] == src.compute_outputs and c.ns["out1"] == c.blocks["k"].compute_outputs
