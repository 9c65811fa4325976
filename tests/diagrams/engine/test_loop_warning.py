"""An algebraic loop is said once per compile, with the declarations that would cut it."""

import warnings

import pytest

from blocks import Block, Gain, Port
from diagrams import AlgebraicLoopWarning, Diagram, compile_diagram, simulate


class Lag(Block):
    """x' = u - x, y = x; its output is left declared as depending on its input (the default)."""

    n_states = 1
    inputs = (Port("u"),)
    outputs = (Port("y"),)

    def initial_state(self):
        return [1.0]

    def compute_outputs(self, t, x, u):
        return ([x[0]],)

    def derivatives(self, t, x, u):
        return [u[0][0] - x[0]]


class CutLag(Lag):
    outputs = (Port("y", depends_on=()),)  # y is the state: no direct feedthrough


def _feedback(plant, d=None, prefix=""):
    d = d or Diagram()
    d.add(prefix + "p", plant)
    d.add(prefix + "k", Gain(-1.0))
    d.connect(prefix + "p.y", prefix + "k.u")
    d.connect(prefix + "k.y", prefix + "p.u")
    return d


def test_a_loop_through_a_block_with_states_names_the_declaration_that_would_cut_it():
    with pytest.warns(AlgebraicLoopWarning, match=(
            r"^algebraic loop through blocks \['p', 'k'\]: it is solved by iteration at every evaluation \(slow\); "
            r"Lag 'p' has continuous states but declares its output\(s\) \['y'\] as depending on its inputs: if "
            r"such an output depends on the states only, declare it Port\(..., depends_on=\(\)\) to cut the loop$")):
        slow = simulate(_feedback(Lag()), 1.0, 0.01)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fast = simulate(_feedback(CutLag()), 1.0, 0.01)
    assert slow["p.y"] == pytest.approx(fast["p.y"], abs=1e-9)


def test_two_loops_are_said_in_one_warning_per_compile():
    d = _feedback(Lag(), prefix="a")
    _feedback(Lag(), d, prefix="b")
    with pytest.warns(AlgebraicLoopWarning) as said:
        compile_diagram(d, 0.01)
    assert len(said) == 1
    assert "blocks ['ap', 'ak']" in str(said[0].message) and "blocks ['bp', 'bk']" in str(said[0].message)


def test_a_loop_without_states_says_there_is_no_declaration_to_change():
    d = Diagram()
    d.add("k", Gain(0.5))
    d.connect("k.y", "k.u")
    with pytest.warns(AlgebraicLoopWarning, match=r"blocks \['k'\]: .*none of its blocks has continuous states"):
        compile_diagram(d, 0.01)
