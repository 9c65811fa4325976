"""UniformNoise: values that depend on the seed and the hit index only."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blocks import BlockError, UniformNoise
from diagrams import Diagram, simulate


def test_hits_in_order_are_numpys_plain_stream():
    n = UniformNoise([-1.0, 0.0], [1.0, 2.0], size=2, seed=11, sample_time=0.1)
    rng = np.random.default_rng(11)
    for k in range(20):
        np.testing.assert_array_equal(n.value(k), rng.uniform([-1.0, 0.0], [1.0, 2.0], 2))


@settings(max_examples=30, deadline=None)
@given(st.lists(st.integers(0, 500), min_size=1, max_size=12), st.integers(0, 2**31))
def test_a_hit_has_the_same_bits_whatever_came_before(order, seed):
    ref = UniformNoise(-0.5, 0.5, size=3, seed=seed)
    other = UniformNoise(-0.5, 0.5, size=3, seed=seed)
    for k in order:
        np.testing.assert_array_equal(other.value(k), ref.value(k))
        np.testing.assert_array_equal(other.value(k), UniformNoise(-0.5, 0.5, size=3, seed=seed).value(k))


def test_same_seed_same_run_whatever_the_step_size():
    def run(dt):
        d = Diagram()
        d.add("n", UniformNoise(-1, 1, seed=3, sample_time=0.05))
        return simulate(d, t_end=1.0, dt=dt)
    a, b = run(1e-2), run(5e-3)
    np.testing.assert_array_equal(a["n.y"][::5], b["n.y"][::10])


@pytest.mark.parametrize("kw, message", [
    (dict(low=1.0, high=0.0), r"UniformNoise: high \[0.0\] must be >= low \[1.0\]"),
    (dict(size=0), r"UniformNoise: size 0 must be an integer >= 1"),
    (dict(sample_time=0.0), r"UniformNoise: parameter sample_time = 0.0 must be > 0.0 s"),
    (dict(low=float("nan")), r"UniformNoise: parameter low = nan must be finite"),
    (dict(low=[0.0, 0.0], size=3), r"UniformNoise: low: expected 3 values, got 2"),
])
def test_bad_parameters_are_refused_by_name(kw, message):
    with pytest.raises(BlockError, match=message):
        UniformNoise(**kw)
