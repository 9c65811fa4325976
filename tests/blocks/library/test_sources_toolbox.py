"""Ramp, Pulse, Chirp, WhiteNoise and Function against hand values and closed forms; their refusals."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blocks import BlockError, Chirp, Function, ParameterError, Port, Pulse, Ramp, WhiteNoise
from blocks.testing import check_block
from diagrams import Diagram, simulate


def out(block, t, **u):
    return block.evaluate(t, **u)["y"]


def test_ramp_pulse_chirp_by_hand():
    r = Ramp(2.0, t_start=1.0, initial=0.5)
    assert [out(r, t)[0] for t in (0.0, 1.0, 1.5)] == [0.5, 0.5, 1.5]
    p = Pulse(amplitude=2.0, period=1.0, duty=0.25, delay=0.5, bias=-1.0)
    assert [out(p, t)[0] for t in (0.2, 0.5, 0.7, 0.76, 1.5, 1.74, 1.75)] == [-1.0, 1.0, 1.0, -1.0, 1.0, 1.0, -1.0]
    c = Chirp(2.0, f0=0.5, f1=2.5, t1=4.0)
    for t in (0.0, 0.3, 3.7):
        assert out(c, t)[0] == pytest.approx(2.0 * math.sin(2 * math.pi * (0.5 * t + 0.25 * t * t)), abs=1e-12)


def test_chirp_instantaneous_frequency_is_f1_at_t1():
    c = Chirp(f0=1.0, f1=3.0, t1=2.0)
    h = 1e-6
    phase = lambda t: 2 * math.pi * (1.0 * t + 0.5 * t * t)  # noqa: E731
    assert (phase(2.0 + h) - phase(2.0 - h)) / (2 * h) / (2 * math.pi) == pytest.approx(3.0)
    assert out(c, 2.0)[0] == pytest.approx(math.sin(phase(2.0)), abs=1e-12)


def test_pulse_edges_on_the_master_grid():
    d = Diagram()
    d.add("p", Pulse(period=0.3, duty=0.5))
    res = simulate(d, 3.0, 0.01)
    y = res["p.y"][:, 0]
    k = np.arange(len(y))
    np.testing.assert_array_equal(y, np.where((k % 30) < 15, 1.0, 0.0))


def test_white_noise_variance_is_power_over_the_correlation_time_and_hits_are_reproducible():
    wn = WhiteNoise(power=0.02, sample_time=0.01, seed=3, size=2)
    v = np.array([wn.value(k) for k in range(10000)])
    assert v.var(axis=0) == pytest.approx([2.0, 2.0], rel=0.05) and abs(v.mean()) < 0.03
    assert abs(np.corrcoef(v[:-1, 0], v[1:, 0])[0, 1]) < 0.03  # white from hit to hit
    # the same hit has the same bits whatever was asked before, and the held value in between
    other = WhiteNoise(power=0.02, sample_time=0.01, seed=3, size=2)
    for k in (17, 3, 9999, 0, 18):
        np.testing.assert_array_equal(other.value(k), v[k])
    np.testing.assert_array_equal(out(other, 0.1749), v[17])


@settings(max_examples=20, deadline=None)
@given(st.lists(st.integers(0, 300), min_size=1, max_size=8), st.integers(0, 2**31))
def test_white_noise_hit_depends_on_seed_and_index_only(order, seed):
    ref = WhiteNoise(seed=seed, size=3)
    for k in order:
        np.testing.assert_array_equal(ref.value(k), WhiteNoise(seed=seed, size=3).value(k))


def test_band_limited_noise_through_a_lag_has_the_white_noise_variance():
    # x' = -a x + w, w of PSD P held over Ts: x_{k+1} = f x_k + (1 - f) / a w_k, f = exp(-a Ts), whose
    # stationary variance P (1 - f) / (a^2 Ts (1 + f)) tends to white noise's P / (2 a) as Ts -> 0
    a, P, ts = 2.0, 0.5, 0.02
    wn = WhiteNoise(power=P, sample_time=ts, seed=1)
    w = np.array([wn.value(k)[0] for k in range(40000)])
    f = math.exp(-a * ts)
    x, xs = 0.0, []
    for wk in w:
        xs.append(x)
        x = f * x + (1 - f) / a * wk
    x = np.array(xs[1000:])
    exact = P * (1 - f) / (a * a * ts * (1 + f))
    assert x.var() == pytest.approx(exact, rel=0.1) and exact == pytest.approx(P / (2 * a), rel=1e-3)


def test_function_block():
    sq = Function(lambda u: [u[0] ** 2])
    assert out(sq, 0.0, u=[3.0])[0] == 9.0
    two = Function(lambda a, b: ([a[0] * b[0]], [a[0] + b[1]]), inputs=[Port("a"), Port("b", 2)],
                   outputs=[Port("p", unit="W"), "s"])
    res = two.evaluate(a=[2.0], b=[3.0, 4.0])
    assert res["p"][0] == 6.0 and res["s"][0] == 6.0 and two.outputs[0].unit == "W"
    assert check_block(two).ran[:2] == ["contract", "feedthrough"]


@pytest.mark.parametrize("make,err,match", [
    (lambda: Pulse(duty=1.5), ParameterError, r"Pulse: parameter duty = 1.5 must be <= 1.0"),
    (lambda: Pulse(period=0.0), ParameterError, r"Pulse: parameter period = 0.0 must be > 0.0 s"),
    (lambda: Chirp(t1=0.0), ParameterError, r"Chirp: parameter t1 = 0.0 must be > 0.0 s"),
    (lambda: Chirp(f0=-1.0), ParameterError, r"Chirp: parameter f0 = -1.0 must be >= 0.0 Hz"),
    (lambda: Ramp(slope=float("inf")), ParameterError, r"Ramp: parameter slope = inf must be finite"),
    (lambda: WhiteNoise(power=-1.0), ParameterError, r"WhiteNoise: parameter power = -1.0 must be >= 0.0"),
    (lambda: WhiteNoise(sample_time=0.0), ParameterError, r"WhiteNoise: parameter sample_time = 0.0 must be > 0.0 s"),
    (lambda: WhiteNoise(seed=-1), ParameterError, r"WhiteNoise: parameter seed = -1 must be >= 0"),
    (lambda: Function(3.0), BlockError, r"Function: fn = 3.0 is not callable"),
    (lambda: Function(abs, outputs=()), BlockError, r"Function: needs at least one output port"),
])
def test_refusals(make, err, match):
    with pytest.raises(err, match=match):
        make()
