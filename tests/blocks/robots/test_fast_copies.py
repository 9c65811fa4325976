"""Each robot's physics is written once, as sympy (blocks.robots.models); the hand-written fast
copies are tied to it here at random states, inputs and parameters."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blocks import BlockError
from blocks.robots.parameters import RobotParameters
from blocks.robots.models import differential_drive, dynamic_robot, unicycle
from blocks.robots.unicycle import Unicycle
from blocks.thesis.ch2.sliding import nominal_H
from blocks.thesis.ch3 import DynamicRobots

finite = st.floats(-3.0, 3.0, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(st.lists(finite, min_size=5, max_size=5), st.floats(0.0, 0.5))
def test_unicycle_block_is_the_sympy_unicycle(values, d):
    x, y, th, v, w = values
    model = unicycle(d=d).numeric()
    fast = Unicycle(d=d).eval_derivatives(0.0, [x, y, th], U=[v, w])
    np.testing.assert_allclose(fast, model.derivatives([x, y, th], [v, w]), rtol=1e-13, atol=1e-13)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_dynamic_robots_block_is_the_sympy_robot_of_chapter_3(seed):
    rng = np.random.default_rng(seed)
    N = 3
    p = RobotParameters(m=rng.uniform(0.02, 0.05), I=rng.uniform(1.5e-4, 3e-4), R=rng.uniform(0.02, 0.03),
                        r=rng.uniform(0.015, 0.025), d=rng.uniform(0.02, 0.05))
    z, th, U = rng.normal(size=(N, 2)), rng.normal(size=N), rng.normal(size=(N, 2))
    tau, Delta = rng.normal(size=(N, 2)) * 1e-3, rng.normal(size=(N, 3)) * 0.025
    block = DynamicRobots(N, z, th, p, body0=U)
    dx = block.eval_derivatives(0.0, tau=tau.ravel(), Delta=Delta.ravel())
    model = dynamic_robot(m=p.m, I=p.I, R=p.R, r=p.r, d=p.d).numeric()
    for i in range(N):
        ref = np.asarray(model.derivatives([*z[i], th[i], *U[i]], [*tau[i], *Delta[i]]))
        got = [dx[2 * i], dx[2 * i + 1], dx[2 * N + i], dx[3 * N + i], dx[4 * N + i]]
        np.testing.assert_allclose(got, ref, rtol=1e-10, atol=1e-12)
        y = block.evaluate(0.0, block.initial_state(), tau=tau.ravel(), Delta=Delta.ravel())
        head = np.asarray(model.outputs([*z[i], th[i], *U[i]], [*tau[i], *Delta[i]]))[5:7]
        np.testing.assert_allclose(y["v"][2 * i:2 * i + 2], head, rtol=1e-12, atol=1e-14)


@settings(max_examples=60, deadline=None)
@given(st.floats(0.1, 10.0), st.floats(0.01, 10.0), st.floats(0.01, 1.0), st.floats(0.005, 0.1), st.floats(0.01, 0.5))
def test_robot_parameters_agree_with_the_model_on_validity_and_input_matrix(m, I, R, r, d):
    model, params = differential_drive(), dict(m=m, I=I, R=R, r=r, d=d)
    try:
        model.parameter_values(params)
        valid = True
    except ValueError:
        valid = False
    if not valid:
        with pytest.raises(ValueError, match=r"I - m d\^2 = .* must be > 0"):
            RobotParameters(m=m, I=I, R=R, r=r, d=d)
        return
    H = RobotParameters(m=m, I=I, R=R, r=r, d=d).input_matrix()
    dfdu = np.asarray(model.numeric(params).dfdu([0.0] * 5, [0.0] * 8))
    np.testing.assert_allclose(H, dfdu[3:5, 0:2], rtol=1e-12)  # dU/dt = H_bar tau (2.5)


def test_nominal_H_refuses_a_singular_robot_naming_the_check():
    with pytest.raises(BlockError, match=r"nominal_H: RobotParameters: I - m d\^2 = -0.12\d* must be > 0 \(I = 0.04, m = 4.0, d = 0.2\)"):
        nominal_H(m=4.0, I=0.04, d=0.2)
