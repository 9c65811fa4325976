"""RateLimiter, DeadZone, Quantizer, Switch, MinMax, Abs, Sign against hand values, and their refusals."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blocks import Abs, BlockError, DeadZone, MinMax, ParameterError, Quantizer, Ramp, RateLimiter, Sign, Step, Switch
from diagrams import Diagram, simulate

finite = st.floats(-1e6, 1e6, allow_nan=False)


def test_discrete_rate_limiter_moves_at_most_its_rates_per_sample():
    rl = RateLimiter(rising=2.0, falling=-0.5, sample_time=0.1)
    x, out = rl.initial_state(), []
    for u in (1.0, 1.0, 0.05, -1.0, -1.0, 0.3):
        y = rl.compute_outputs(0.0, x, ([u],))[0]
        out.append(y[0])
        x = rl.update(0.0, x, ([u],))
    np.testing.assert_allclose(out, [0.2, 0.4, 0.35, 0.3, 0.25, 0.3])


def test_continuous_rate_limiter_on_a_step_is_a_ramp_at_the_rising_rate_then_settles():
    d = Diagram()
    d.add("u", Step(0.0, after=1.0))
    d.add("rl", RateLimiter(rising=0.5, falling=-1.0, tau=1e-3))
    d.connect("u.y", "rl.u")
    res = simulate(d, 3.0, 1e-4)
    y, t = res["rl.y"][:, 0], res.time
    np.testing.assert_allclose(y[t <= 1.9], 0.5 * t[t <= 1.9], atol=1e-12)
    assert abs(y[-1] - 1.0) < 1e-9


@settings(max_examples=50, deadline=None)
@given(finite)
def test_dead_zone_and_quantizer_by_hand(u):
    dz = DeadZone(-0.5, 1.0).evaluate(u=[u])["y"][0]
    assert dz == (u - 1.0 if u > 1.0 else u + 0.5 if u < -0.5 else 0.0)
    q = Quantizer(0.25).evaluate(u=[u])["y"][0]
    assert abs(q - u) <= 0.125 + 1e-9 and abs(q / 0.25 - round(q / 0.25)) < 1e-9


def test_quantizer_rounds_halves_away_from_zero():
    qz = Quantizer(0.5, size=4)
    np.testing.assert_array_equal(qz.evaluate(u=[0.25, -0.25, 0.74, 1.25])["y"], [0.5, -0.5, 0.5, 1.5])


def test_switch_by_its_criterion():
    u = dict(u1=[1.0, 1.0, 1.0], u2=[0.0, 0.5, -2.0], u3=[9.0, 9.0, 9.0])
    np.testing.assert_array_equal(Switch(0.0, ">=", size=3).evaluate(**u)["y"], [1.0, 1.0, 9.0])
    np.testing.assert_array_equal(Switch(0.0, ">", size=3).evaluate(**u)["y"], [9.0, 1.0, 9.0])
    np.testing.assert_array_equal(Switch(0.0, "!=0", size=3).evaluate(**u)["y"], [9.0, 1.0, 1.0])


def test_min_max_abs_sign():
    np.testing.assert_array_equal(MinMax("min", 3, size=2).evaluate(u1=[1, 5], u2=[2, -1], u3=[0, 3])["y"], [0, -1])
    np.testing.assert_array_equal(MinMax("max", 1, size=3).evaluate(u1=[1, 5, 2])["y"], [5])
    np.testing.assert_array_equal(Abs(3).evaluate(u=[-2, 0, 3])["y"], [2, 0, 3])
    np.testing.assert_array_equal(Sign(3).evaluate(u=[-2, 0, 3])["y"], [-1, 0, 1])


def test_a_ramp_through_a_dead_zone_in_a_diagram():
    d = Diagram()
    d.add("r", Ramp(2.0, t_start=0.5, initial=-1.0))
    d.add("dz", DeadZone(-0.5, 0.5))
    d.connect("r.y", "dz.u")
    res = simulate(d, 2.0, 0.01)
    r = -1.0 + 2.0 * np.maximum(0.0, res.time - 0.5)
    np.testing.assert_allclose(res["dz.y"][:, 0], np.where(r > 0.5, r - 0.5, np.where(r < -0.5, r + 0.5, 0.0)),
                               atol=1e-12)


@pytest.mark.parametrize("make,err,match", [
    (lambda: RateLimiter(rising=-1.0), ParameterError, r"RateLimiter: parameter rising = -1.0 must be >= 0.0"),
    (lambda: RateLimiter(falling=1.0), ParameterError, r"RateLimiter: parameter falling = 1.0 must be <= 0.0"),
    (lambda: RateLimiter(tau=0.0), ParameterError, r"RateLimiter: parameter tau = 0.0 must be > 0.0 s"),
    (lambda: RateLimiter(sample_time=-1.0), ParameterError, r"RateLimiter: parameter sample_time = -1.0 must be > 0.0 s"),
    (lambda: DeadZone(1.0, 0.0), BlockError, r"DeadZone: lower = 1.0 exceeds upper = 0.0"),
    (lambda: Quantizer(0.0), ParameterError, r"Quantizer: parameter interval = 0.0 must be > 0.0"),
    (lambda: Switch(criterion="<"), BlockError, r"Switch: criterion = '<' must be one of \('>=', '>', '!=0'\)"),
    (lambda: MinMax("mean"), BlockError, r"MinMax: function = 'mean' must be 'min' or 'max'"),
    (lambda: MinMax(n_inputs=0), ParameterError, r"MinMax: parameter n_inputs = 0 must be >= 1"),
    (lambda: Abs(size=0), ParameterError, r"Abs: parameter size = 0 must be >= 1"),
    (lambda: Sign(size=1.5), ParameterError, r"Sign: parameter size = 1.5 must be an integer"),
])
def test_refusals(make, err, match):
    with pytest.raises(err, match=match):
        make()
