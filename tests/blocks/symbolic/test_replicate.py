"""``replicate``: n copies of one model written out as one, the layout of their elements, and the
copies evaluated on numpy arrays against the written-out model's own functions."""

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st

from blocks.symbolic import Input, Output, State, SymbolicParameter, SymbolicPlant, replicate
from blocks.symbolic.replicate import STATES, _places


def one():
    a, b, f, g = sp.symbols("a b f g", real=True)
    k = sp.Symbol("k", positive=True)
    return SymbolicPlant("one", "two states, two inputs", states=[State(a, 1.0, "m", "first"), State(b, 2.0)],
                         inputs=[Input("uv", (f, g), (0.5, 0.25), ("N", None))],
                         outputs=[Output("y", (a + f, sp.Piecewise((b, b > 0), (-b, True))), "m"),
                                  Output("z", sp.exp(-k * a) * sp.tanh(g))],
                         parameters=[SymbolicParameter(k, 1.5, None, 0.0)], derivatives=[b * k, -sp.sin(a) + f * g])


def test_copies_are_written_out_with_indexed_symbols_in_the_groups_layout():
    m = replicate(one(), 3, groups={STATES: (1, 1), "y": (1, 1)}, label="robot")
    assert [s.name for s in m.state_symbols] == ["a_1", "a_2", "a_3", "b_1", "b_2", "b_3"]
    assert [s.name for s in m.input_symbols] == ["f_1", "g_1", "f_2", "g_2", "f_3", "g_3"]  # copy-major
    assert m.x0 == (1.0, 1.0, 1.0, 2.0, 2.0, 2.0)
    assert m.u0 == (0.5, 0.25) * 3
    assert m.parameter_symbols == one().parameter_symbols  # shared
    a2, b2, f2 = sp.symbols("a_2 b_2 f_2", real=True)
    assert m.derivative_expressions[1] == b2 * sp.Symbol("k", positive=True)
    assert m.outputs[0].expressions[1] == a2 + f2  # y's first element of copy 2
    assert m.states[4].description == "robot 2" and m.states[1].description == "first, robot 2"
    assert m.states[0].unit == "m" and m.inputs[0].unit[:2] == ("N", None)
    assert m.replicas.n == 3 and m.replicas.loop
    assert m.replicas.states == ((0, 1), (3, 1)) and m.replicas.outputs[:2] == (("y", 0, 1), ("y", 3, 1))


@settings(max_examples=50, deadline=None)
@given(st.lists(st.integers(1, 4), min_size=1, max_size=4), st.integers(1, 6))
def test_the_places_of_the_copies_fill_the_port_once(widths, n):
    places = _places(sum(widths), widths, n, "a port")
    cells = sorted(o + s * i for o, s in places for i in range(n))
    assert cells == list(range(n * sum(widths)))


@pytest.mark.parametrize("groups", [{}, {STATES: (1, 1), "uv": (1, 1), "y": (1, 1)}])
def test_the_copies_on_arrays_are_the_written_out_model(groups):
    m = replicate(one(), 5, groups=groups)
    rng = np.random.default_rng(3)
    p = m.parameter_values({"k": 0.7})
    for _ in range(5):
        x, u = rng.normal(size=10), rng.normal(size=10)
        for which in ("f", "g"):
            want = np.asarray(m.function(which, "math")(0.0, list(x), list(u), p), float)
            got = m.replicas.function(which)(0.0, x, u, p)
            np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-300)


def test_a_discrete_model_is_replicated_with_its_timing():
    s, e = sp.symbols("s e", real=True)
    law = SymbolicPlant("acc", "a sum", inputs=[Input("e", e)], outputs=[Output("y", 2 * s)],
                        discrete_states=[State(s, 0.0)], updates=[s + e], sample_time=0.1, offset=0.05)
    m = replicate(law, 4)
    assert m.is_discrete and (m.sample_time, m.offset) == (0.1, 0.05) and m.n_dstates == 4
    x, u = np.arange(4.0), np.array([1.0, -1.0, 2.0, 0.5])
    assert np.array_equal(m.replicas.function("f")(0.0, x, u, ()), x + u)
    assert np.array_equal(m.replicas.function("g")(0.0, x, u, ()), 2 * x)


def test_bad_replication_is_refused_with_its_reason():
    with pytest.raises(ValueError, match=r"n must be an integer >= 1, got 0"):
        replicate(one(), 0)
    with pytest.raises(ValueError, match=r"n must be an integer >= 1, got True"):
        replicate(one(), True)
    with pytest.raises(TypeError, match="one must be a SymbolicPlant, got str"):
        replicate("one", 2)
    with pytest.raises(ValueError, match=r"groups name no port or state vector of 'one': \['q'\]"):
        replicate(one(), 2, groups={"q": (1,)})
    with pytest.raises(ValueError, match=r"groups of input 'uv' must be positive widths adding up to its 2 "
                                         r"elements, got \(1, 2\)"):
        replicate(one(), 2, groups={"uv": (1, 2)})
    with pytest.raises(ValueError, match=r"groups of the states must be positive widths .* got \(0, 2\)"):
        replicate(one(), 2, groups={STATES: (0, 2)})
