"""Every Python block with equations (``as_symbolic()``) against those equations: same ports, same
outputs and derivatives at random states and inputs."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blocks import Constant, Gain, Sum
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
    check_block(form)


@pytest.mark.parametrize("name", CASES)
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_same_values_at_random_points(name, data):
    blk = CASES[name]()
    form = blk.as_symbolic()
    floats = st.floats(-10, 10, allow_nan=False)
    u = {p.name: data.draw(st.lists(floats, min_size=p.size, max_size=p.size)) for p in blk.inputs}
    x = data.draw(st.lists(floats, min_size=blk.n_states, max_size=blk.n_states)) if blk.n_states else None
    t = data.draw(st.floats(0, 100))
    got = form.evaluate(t, x, **u)
    want = {blk.outputs[0].name: x} if blk.outputs_are_states else blk.evaluate(t, x, **u)
    for port in want:
        assert np.allclose(got[port], want[port], rtol=1e-13, atol=1e-13), port
    if blk.n_states:
        assert np.allclose(form.eval_derivatives(t, x, **u), blk.eval_derivatives(t, x, **u), rtol=1e-13, atol=1e-13)
