"""Every Python block with equations (``as_symbolic()``) against those equations: same ports, same
outputs and derivatives at random states and inputs."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blocks import Abs, Constant, DeadZone, Gain, MinMax, RateLimiter, Sign, Sum, Switch, UniformNoise
from blocks.robots.tracking import TrackingLaw
from blocks.robots.unicycle import Unicycle
from blocks.testing import check_block

CASES = {
    "Constant": lambda: Constant([1.5, -2.0], unit="m"),
    "Gain": lambda: Gain(-0.7, size=3),
    "Sum +-": lambda: Sum("+-", size=2),
    "Sum ++-": lambda: Sum("++-", size=1),
    "Unicycle": lambda: Unicycle(q0=(0.1, -0.2, 0.3), d=0.1),
    "TrackingLaw": lambda: TrackingLaw(kx=1.5, ky=4.0, kth=2.5),
    "DeadZone": lambda: DeadZone(-0.5, 1.0, size=2),
    "Abs": lambda: Abs(size=2),
    "Sign": lambda: Sign(size=3),
    "Switch >=": lambda: Switch(0.5, ">=", size=2),
    "Switch >": lambda: Switch(0.0, ">", size=1),
    "Switch !=0": lambda: Switch(0.0, "!=0", size=2),
    "MinMax min 3": lambda: MinMax("min", 3, size=2),
    "MinMax max 1": lambda: MinMax("max", 1, size=3),
    "RateLimiter continuous": lambda: RateLimiter(2.0, -0.5, tau=0.01, y0=0.3, size=2),
    "RateLimiter discrete": lambda: RateLimiter(2.0, -0.5, sample_time=0.01, y0=0.3, size=2),
    "UniformNoise": lambda: UniformNoise([-0.5, 0.0, 1.0], [1.0, 2.0, 1.0], size=3, seed=2**40 + 3,
                                         sample_time=0.01, offset=0.005, unit="m"),
}


def ports(blk):
    return ([(p.name, p.size, p.unit) for p in blk.inputs],
            [(p.name, p.size, p.unit, blk.output_dependencies(p.name)) for p in blk.outputs])


@pytest.mark.parametrize("name", CASES)
def test_same_ports_and_a_clean_check(name):
    blk = CASES[name]()
    form = blk.as_symbolic()
    assert ports(form) == ports(blk)
    assert (form.n_states, form.n_dstates) == (blk.n_states, blk.n_dstates)
    assert np.array_equal(form.initial_state(), blk.initial_state())
    # a "!= 0" switch passes u3 only where the control is exactly 0, which random probes never hit
    check_block(form, inputs={"u2": lambda rng: rng.choice([0.0, 1.0], size=form.inputs[1].size)}
                if name == "Switch !=0" else None)


@pytest.mark.parametrize("name", CASES)
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_same_values_at_random_points(name, data):
    blk = CASES[name]()
    form = blk.as_symbolic()
    floats = st.floats(-10, 10, allow_nan=False)
    u = {p.name: data.draw(st.lists(floats, min_size=p.size, max_size=p.size)) for p in blk.inputs}
    n = blk.n_states or blk.n_dstates
    x = data.draw(st.lists(floats, min_size=n, max_size=n)) if n else None
    t = data.draw(st.floats(0, 100))
    if isinstance(blk, UniformNoise):  # near a hit k: the two round (t - offset) / Ts in their own arithmetic
        t = blk.offset + (data.draw(st.integers(0, 10**6)) + data.draw(st.floats(-0.4, 0.4))) * blk.sample_time
    if isinstance(blk, Switch) and data.draw(st.booleans()):  # the control exactly at the threshold
        u["u2"][0] = blk.threshold
    got = form.evaluate(t, x, **u)
    want = {blk.outputs[0].name: x} if blk.outputs_are_states else blk.evaluate(t, x, **u)
    for port in want:
        assert np.allclose(got[port], want[port], rtol=1e-13, atol=1e-13), port
    if isinstance(blk, UniformNoise):
        assert np.array_equal(got["y"], want["y"])  # the same draws, to the bit
        assert (form.sample_time, form.offset, form.n_dstates) == (blk.sample_time, blk.offset, 0)
    if blk.n_states:
        assert np.allclose(form.eval_derivatives(t, x, **u), blk.eval_derivatives(t, x, **u), rtol=1e-13, atol=1e-13)
    if blk.n_dstates:
        assert np.allclose(form.eval_update(t, x, **u), blk.eval_update(t, x, **u), rtol=1e-13, atol=1e-13)
        assert (form.sample_time, form.offset) == (blk.sample_time, blk.offset)
