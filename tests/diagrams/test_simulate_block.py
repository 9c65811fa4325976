"""simulate_block: a block alone driven by functions of t, constants and tables."""

import control
import numpy as np
import pytest

from blocks import Gain, Integrator, Sum, TransferFunction
from diagrams import DiagramError, simulate_block


def test_first_order_step_response_matches_the_closed_form():
    res = simulate_block(TransferFunction(control.tf([1], [1, 1])), {"u": 1.0}, t_end=5, dt=1e-3)
    assert np.max(np.abs(res["y"][:, 0] - (1 - np.exp(-res.time)))) < 1e-12
    assert res["input.u"][:, 0].tolist() == [1.0] * len(res.time)


def test_second_order_response_matches_python_control():
    sys = control.tf([4.0], [1.0, 1.2, 4.0])
    res = simulate_block(TransferFunction(sys), {"u": np.sin}, t_end=6, dt=1e-3)
    ref = control.forced_response(sys, res.time, np.sin(res.time)).outputs
    assert np.max(np.abs(res["y"][:, 0] - ref)) < 1e-5


def test_inputs_as_function_constant_table_and_time_values():
    t = np.arange(11) * 0.1
    res = simulate_block(Sum("++-"), {"u1": lambda s: 2 * s, "u2": 3.0, "u3": t ** 2}, t_end=1, dt=0.1)
    assert np.allclose(res["y"][:, 0], 2 * res.time + 3 - res.time ** 2)
    res = simulate_block(Gain(2.0, size=2), {"u": ([0.0, 1.0], [[0.0, 1.0], [1.0, 3.0]])}, t_end=1, dt=0.5)
    assert np.allclose(res["y"], [[0, 2], [1, 4], [2, 6]])
    res = simulate_block(Integrator(size=2), {"u": [1.0, -1.0]}, t_end=1, dt=0.5)
    assert np.allclose(res["y"][-1], [1.0, -1.0])


@pytest.mark.parametrize("inputs, message", [
    ({"u": 1.0, "v": 2.0}, r"simulate_block: Gain has no input 'v'; inputs: \['u'\]"),
    ({}, r"simulate_block: input\(s\) \['u'\] of Gain not given"),
    ({"u": lambda t: [1.0, 2.0, 3.0]}, r"simulate_block: input 'u' of Gain: expected 2 values, got 3"),
    ({"u": np.ones((3, 3))}, r"simulate_block: input 'u' of Gain has size 2, the table given has 3 columns"),
])
def test_unknown_missing_and_wrong_inputs_are_named(inputs, message):
    with pytest.raises(Exception, match=message) as info:
        simulate_block(Gain(1.0, size=2), inputs, t_end=1, dt=0.1)
    assert isinstance(info.value, (DiagramError, ValueError))
