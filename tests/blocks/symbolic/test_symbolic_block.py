"""SymbolicBlock: continuous, discrete and algebraic models written as sympy equations."""

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st

from blocks import BlockError
from blocks.symbolic import Input, Output, State, SymbolicBlock, SymbolicParameter, SymbolicPlant
from blocks.testing import check_block

t, e, x, v, k, w = sp.symbols("t e x v k w")


def stsm_power():
    """y = sign(e)|e|^(7/9) + sin(w t) + max(e, 0): non-smooth functions and time."""
    return SymbolicPlant("stsm", "sign power", inputs=[Input("e", [e])], time=t,
                         parameters=[SymbolicParameter(w, 2.0, "rad/s", 0.0)],
                         outputs=[Output("y", [sp.sign(e) * sp.Abs(e) ** sp.Rational(7, 9) + sp.sin(w * t)
                                               + sp.Max(e, 0)])])


def accumulator(ts=0.01, offset=0.0):
    return SymbolicPlant("acc", "x[k+1] = x[k] + k e", inputs=[Input("u", [e])], outputs=[Output("y", [x])],
                         parameters=[SymbolicParameter(k, 0.5)], discrete_states=[State(x, 1.0)],
                         updates=[x + k * e], sample_time=ts, offset=offset)


def test_algebraic_block_with_time_and_nonsmooth_functions():
    b = SymbolicBlock(stsm_power())
    for tt, ee in ((1.0, -2.0), (0.3, 0.7), (0.0, 0.0)):
        want = math.copysign(abs(ee) ** (7 / 9), ee) * (ee != 0) + math.sin(2.0 * tt) + max(ee, 0.0)
        assert b.evaluate(t=tt, e=[ee])["y"][0] == pytest.approx(want, rel=1e-14, abs=1e-15)
    assert b.n_states == 0 and b.sample_time is None and b.output_dependencies("y") == ("e",)
    check_block(b)


@settings(max_examples=40, deadline=None)
@given(st.floats(-5, 5).filter(lambda a: abs(a) > 1e-3))
def test_jacobian_of_sign_power_is_the_almost_everywhere_derivative(ee):
    num = SymbolicBlock(stsm_power()).num
    h = 1e-6 * max(1.0, abs(ee))
    fd = (num.outputs([], [ee + h], 0.2)[0] - num.outputs([], [ee - h], 0.2)[0]) / (2 * h)
    assert num.dgdu([], [ee], 0.2)[0][0] == pytest.approx(fd, rel=1e-6)


def test_discrete_block_updates_and_holds():
    b = SymbolicBlock(accumulator(0.01, 0.02))
    assert (b.sample_time, b.offset, b.n_dstates, b.n_states) == (0.01, 0.02, 1, 0)
    assert list(b.eval_update(xd=[1.0], u=[2.0])) == [2.0]
    assert not b.feedthrough
    check_block(b)
    from diagrams import Diagram, simulate
    from blocks import Constant
    d = Diagram("acc")
    d.add("c", Constant(2.0))
    d.add("a", b)
    d.connect("c.y", "a.u")
    r = simulate(d, 0.1, 0.005)
    y = r["a.y"][:, 0]
    tt = r.time
    hits = np.floor(np.round((tt - 0.02) / 0.01, 9)) + 1  # hits at 0.02, 0.03, ... up to and including t
    want = np.where(tt < 0.02 - 1e-12, 0.0, 1.0 + (hits - 1) * 1.0)  # held 0 until the first hit
    assert np.allclose(y, want)


def test_parameters_are_checked_and_named():
    with pytest.raises(BlockError, match=r"plant 'stsm': parameter 'w' = -1.0 rad/s is outside its range"):
        SymbolicBlock(stsm_power(), w=-1.0)


@pytest.mark.parametrize("kwargs, message", [
    (dict(states=[State(v)], derivatives=[v], discrete_states=[State(x)], updates=[x], sample_time=0.1),
     "continuous states or discrete states, not both"),
    (dict(discrete_states=[State(x)], updates=[x]), "discrete states need a sample time > 0 s, got None"),
    (dict(discrete_states=[State(x)], updates=[x], sample_time=0.1, offset=-1.0), "offset = -1.0 s must be >= 0"),
    (dict(states=[State(v)], derivatives=[v], sample_time=0.1), "a model with continuous states has no sample time"),
    (dict(), "a model needs states, discrete states or outputs"),
    (dict(outputs=[Output("y", [t])]), r"uses unknown symbols \['t'\]"),
    (dict(discrete_states=[State(x)], updates=[x, x], sample_time=0.1), "2 update expressions for 1 states"),
])
def test_model_refusals(kwargs, message):
    with pytest.raises(ValueError, match=message):
        SymbolicPlant("m", "bad", **kwargs)


def test_the_exporter_takes_a_discrete_model(tmp_path):
    """A discrete model's FMU: its state a discrete local with a start parameter, its output the held value."""
    from fmpy import read_model_description
    from fmus import export_fmu
    path = export_fmu(accumulator(), tmp_path / "acc.fmu", binary=False)
    names = {v.name: v for v in read_model_description(str(path)).modelVariables}
    assert (names["x"].causality, names["x"].variability, float(names["x"].start)) == ("local", "discrete", 1.0)
    assert (names["x_start"].causality, names["x_start"].variability) == ("parameter", "fixed")
    assert names["held.y"].variability == names["y"].variability == "discrete"
