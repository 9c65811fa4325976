"""SymbolicSystem (blocks/symbolic/system.py): made from a model or a block, checked when built; the
chain-rule Jacobian of large expressions equals the direct one."""


import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st

from blocks import Gain
from blocks.library.function import Function
from blocks.robots.models import unicycle
from blocks.symbolic import Input, Output, State, SymbolicPlant, SymbolicSystem
from blocks.symbolic.plant import chain_jacobian, exact_jacobian
from blocks.thesis.ch2.formation import formation_model
from blocks.thesis.ch2.sliding import sliding_model


def test_a_continuous_model_keeps_its_names_and_takes_the_values_given():
    s = SymbolicSystem.of_plant(unicycle(), {"d": 0.2}, x0=[1.0, 2.0, 0.5])
    assert [v.name for v in s.states] == ["x", "y", "theta"] and [v.start for v in s.states] == [1.0, 2.0, 0.5]
    assert {p.name: p.default for p in s.parameters}["d"] == 0.2
    assert not s.has_clock and s.n_inputs == 2


def test_a_discrete_models_outputs_become_held_values():
    xk, u = sp.symbols("xk u")
    plant = SymbolicPlant("acc", "x[k+1] = x[k] + u", inputs=[Input("u", [u])], outputs=[Output("y", [2 * xk])],
                          discrete_states=[State(xk, 1.0)], updates=[xk + u], sample_time=0.5, offset=0.25)
    s = SymbolicSystem.of_plant(plant)
    assert [h.name for h in s.held] == ["held.y"] and s.held_expressions == (2 * xk,)
    assert s.output_expressions == (s.held_symbols[0],) and s.is_discrete_output(0)
    assert (s.sample_time, s.offset, s.update_expressions) == (0.5, 0.25, (xk + u,))


def test_a_block_gives_its_equations_with_its_values():
    s = SymbolicSystem.of_block(Gain(2.5))
    assert [p.default for p in s.parameters] == [2.5] and s.n_states == 0
    with pytest.raises(ValueError, match=r"has no equations .* cannot be exported"):
        SymbolicSystem.of_block(Function(lambda t, u: u))


@pytest.mark.parametrize("kwargs, message", [
    (dict(name="1a"), r"model name must be a C identifier \(letters, digits, _\), got '1a'"),
    (dict(outputs=[Output("y", [sp.Symbol("q")])]), r"output 'y' uses symbols it cannot read: \['q'\]"),
    (dict(discrete_states=[State(sp.Symbol("z"))], updates=[sp.Symbol("z")]), r"need a sample time > 0 s"),
    (dict(sample_time=0.1), r"a sample time needs discrete states or held values"),
    (dict(outputs=[Output("time", [1])]), r"the name 'time' is reserved"),
    (dict(states=[State(sp.Symbol("x"))], derivatives=[0], outputs=[Output("x", [1])]), r"name 'x' is used twice"),
    (dict(states=[State(sp.Symbol("x"))]), r"0 derivative expressions for 1 of them"),
])
def test_a_system_is_checked_when_built(kwargs, message):
    args = dict(name="m", description="", outputs=[Output("y", [1])]) | kwargs
    with pytest.raises(ValueError, match=message):
        SymbolicSystem(args.pop("name"), args.pop("description"), **args)


_MODELS = {"FFOISM": sliding_model("FFOISM", 6), "formation": formation_model()}


@pytest.mark.parametrize("name", sorted(_MODELS))
@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_the_chain_rule_jacobian_is_the_direct_one(name, seed):
    model = _MODELS[name]
    rng = np.random.default_rng(seed)
    for exprs, wrt in ((model.derivative_expressions, model.state_symbols),
                       (model.output_expressions, model.state_symbols + model.input_symbols)):
        f = sp.Matrix(exprs)
        direct, chained = exact_jacobian(f, list(wrt)), chain_jacobian(f, list(wrt))
        symbols = sorted(f.free_symbols | set(wrt), key=str)
        point = {s: float(v) for s, v in zip(symbols, rng.uniform(0.1, 2.0, len(symbols)))}
        a = np.array(direct.xreplace(point).evalf(), float)
        b = np.array(chained.xreplace(point).evalf(), float)
        assert np.all(np.isfinite(a)) and np.allclose(a, b, rtol=1e-12, atol=1e-12 * max(1.0, np.abs(a).max()))
