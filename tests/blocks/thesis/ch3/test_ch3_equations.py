"""Chapter 3's robot blocks written as equations, each one robot's model replicated: written out
(N <= SYMBOLIC_MAX_ROBOTS) and evaluated as a loop over the robots (above), both against the
hand-written physics of :mod:`tests.blocks.robots.dynamics_oracle` and against each other, at random states
and inputs; closed forms; exact Jacobians against central differences."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from tests.blocks.robots.dynamics_oracle import (RobotParameters, acceleration_from_torques, head_velocity,
                                    torques_from_acceleration)
from blocks.testing import check_block
from blocks.thesis.ch3 import equations
from blocks.thesis.ch3 import DoubleIntegrators, DynamicRobots, InputTransformation, Leader
from blocks.thesis.ch3.robots import dynamic_robots_model, input_transformation_model

N = 3
seeds = st.integers(0, 2**32 - 1)


def looped(cls, *args, **kw):
    """``cls(*args, **kw)`` with its robots evaluated as one loop (as for N > SYMBOLIC_MAX_ROBOTS)."""
    saved = equations.SYMBOLIC_MAX_ROBOTS
    equations.SYMBOLIC_MAX_ROBOTS = 0
    try:
        return cls(*args, **kw)
    finally:
        equations.SYMBOLIC_MAX_ROBOTS = saved


def _params(rng):
    return RobotParameters(m=rng.uniform(0.02, 0.05), I=rng.uniform(1.5e-4, 3e-4), R=rng.uniform(0.02, 0.03),
                           r=rng.uniform(0.015, 0.025), d=rng.uniform(0.02, 0.05))


def test_both_ways_are_the_same_model():
    written, loop = dynamic_robots_model(N, loop=False), dynamic_robots_model(N, loop=True)
    assert written.replicas.loop is False and loop.replicas.loop is True
    assert written.derivative_expressions == loop.derivative_expressions
    assert written.output_expressions == loop.output_expressions
    blk = looped(DynamicRobots, N, np.zeros((N, 2)))
    assert blk.model is loop and DynamicRobots(N, np.zeros((N, 2))).model is written


@settings(max_examples=30, deadline=None)
@given(seeds)
def test_dynamic_robots_are_3_4_and_3_5(seed):
    rng = np.random.default_rng(seed)
    p = _params(rng)
    z, th, U = rng.normal(size=(N, 2)), rng.normal(size=N), rng.normal(size=(N, 2))
    x = np.concatenate([z.ravel(), th, U[:, 0], U[:, 1]])
    tau, D = rng.normal(size=(N, 2)) * 1e-3, rng.normal(size=(N, 3)) * 0.025
    # the head accelerates as (3.6) with (3.10): d/dt (H U) = H dU/dt + sigma
    head = head_velocity(th, U[:, 0], U[:, 1], p.d)
    acc = acceleration_from_torques(tau, th, U[:, 0], U[:, 1], p, D)
    for blk in (DynamicRobots(N, z, th, p, body0=U), looped(DynamicRobots, N, z, th, p, body0=U)):
        assert np.array_equal(blk.initial_state(), x)
        dx = np.asarray(blk.derivatives(0, x, (tau.ravel(), D.ravel())), float)
        np.testing.assert_allclose(dx[:2 * N], head.ravel(), rtol=1e-13, atol=1e-15)
        np.testing.assert_allclose(dx[2 * N:3 * N], U[:, 1], rtol=0, atol=0)
        c, s = np.cos(th), np.sin(th)
        dnu, dw = dx[3 * N:4 * N], dx[4 * N:]
        # H dU/dt + sigma, sigma (3.7) = d/dt H at fixed U
        got = np.stack([c * dnu - p.d * s * dw, s * dnu + p.d * c * dw], -1)
        nu, w = U[:, 0], U[:, 1]
        sigma = np.stack([-nu * w * s - p.d * w ** 2 * c, nu * w * c - p.d * w ** 2 * s], -1)
        np.testing.assert_allclose(got + sigma, acc, rtol=1e-9, atol=1e-9 * np.abs(acc).max())
        z_out, v_out, body = blk.compute_outputs(0, x, None)
        assert np.array_equal(np.asarray(z_out, float), z.ravel())
        np.testing.assert_allclose(v_out, head.ravel(), rtol=1e-13, atol=1e-15)
        assert np.array_equal(np.asarray(body, float), x[2 * N:])


@settings(max_examples=30, deadline=None)
@given(seeds)
def test_looped_robots_are_the_written_out_ones(seed):
    rng = np.random.default_rng(seed)
    p = _params(rng)
    z = rng.normal(size=(N, 2))
    pairs = [(DynamicRobots(N, z, 0.0, p), looped(DynamicRobots, N, z, 0.0, p), 5 * N, (2 * N, 3 * N)),
             (InputTransformation(N, p), looped(InputTransformation, N, p), 0, (2 * N, 3 * N)),
             (DoubleIntegrators(N, z), looped(DoubleIntegrators, N, z), 4 * N, (2 * N, 2 * N))]
    for written, loop, nx, sizes in pairs:
        x = rng.normal(size=nx)
        u = tuple(rng.normal(size=k) for k in sizes)
        state = x if nx else None
        pairs = list(zip(loop.compute_outputs(0, state, u), written.compute_outputs(0, state, u)))
        if nx:
            pairs.append((loop.derivatives(0, x, u), written.derivatives(0, x, u)))
        for a, b in pairs:  # the same expressions; their common subexpressions may be grouped otherwise
            b = np.asarray(b, float)
            np.testing.assert_allclose(a, b, rtol=1e-13, atol=1e-13 * np.abs(b).max())


@settings(max_examples=30, deadline=None)
@given(seeds)
def test_input_transformation_is_3_8(seed):
    rng = np.random.default_rng(seed)
    p = _params(rng)
    a, th, nu, om = rng.normal(size=(N, 2)), rng.normal(size=N), rng.normal(size=N), rng.normal(size=N)
    want = torques_from_acceleration(a, th, nu, om, p).ravel()
    for blk in (InputTransformation(N, p), looped(InputTransformation, N, p)):
        got = blk.compute_outputs(0, None, (a.ravel(), np.concatenate([th, nu, om])))[0]
        np.testing.assert_allclose(got, want, rtol=1e-11, atol=1e-15)


@settings(max_examples=20, deadline=None)
@given(seeds)
def test_double_integrators_are_3_9(seed):
    rng = np.random.default_rng(seed)
    z0, v0 = rng.normal(size=(N, 2)), rng.normal(size=(N, 2))
    x, u = rng.normal(size=4 * N), (rng.normal(size=2 * N), rng.normal(size=2 * N))
    for blk in (DoubleIntegrators(N, z0, v0), looped(DoubleIntegrators, N, z0, v0)):
        assert np.array_equal(np.asarray(blk.derivatives(0, x, u), float), np.concatenate([x[2 * N:], u[0] + u[1]]))
        assert np.array_equal(np.concatenate(blk.compute_outputs(0, x, None)), x)
        assert np.array_equal(blk.initial_state(), np.concatenate([z0.ravel(), v0.ravel()]))


@settings(max_examples=40, deadline=None)
@given(st.floats(0.0, 30.0), st.floats(-1, 1), st.floats(0.01, 1), st.floats(0.01, 0.2), st.floats(0.1, 3))
def test_leader_is_the_closed_form_of_section_3_4(t, z0, vx, ay, w):
    z, v, u = Leader((z0, -z0), vx, ay, w).compute_outputs(t, None, None)
    np.testing.assert_allclose(z, [z0 + vx * t, -z0 + ay * np.sin(w * t) / w], rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(v, [vx, ay * np.cos(w * t)], rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(u, [0.0, -ay * w * np.sin(w * t)], rtol=1e-14, atol=1e-15)


@pytest.mark.parametrize("model", [dynamic_robots_model(2), input_transformation_model(2)], ids=["robots", "tf"])
def test_exact_jacobians_match_central_differences(model):
    rng = np.random.default_rng(7)
    num = model.numeric()
    for _ in range(5):
        x = rng.normal(size=model.n_states)
        u = rng.normal(size=model.n_inputs)
        pairs = [("dgdu", num.outputs, u, lambda uu: (x, uu))]
        if model.n_states:
            pairs += [("dfdx", num.derivatives, x, lambda xx: (xx, u)), ("dfdu", num.derivatives, u, lambda uu: (x, uu)),
                      ("dgdx", num.outputs, x, lambda xx: (xx, u))]
        for name, fn, at, args in pairs:
            exact = np.asarray(getattr(num, name)(x, u), float)
            fd = np.empty_like(exact)
            for j in range(len(at)):
                h = 1e-6 * max(1.0, abs(at[j]))
                hi, lo = at.copy(), at.copy()
                hi[j] += h
                lo[j] -= h
                fd[:, j] = (np.asarray(fn(*args(hi)), float) - np.asarray(fn(*args(lo)), float)) / (2 * h)
            np.testing.assert_allclose(exact, fd, rtol=1e-6, atol=1e-6 * max(1.0, np.abs(exact).max()), err_msg=name)


def test_looped_blocks_pass_check_block():
    z0 = np.zeros((N, 2))
    for blk in (looped(DynamicRobots, N, z0), looped(InputTransformation, N), looped(DoubleIntegrators, N, z0)):
        check_block(blk)


def test_port_declarations_are_the_old_ones():
    rob = DynamicRobots(N, np.zeros((N, 2)))
    assert [(p.name, p.size, p.unit, p.depends_on) for p in rob.outputs] == [
        ("z", 2 * N, "m", ()), ("v", 2 * N, "m/s", ()), ("body", 3 * N, None, ())]
    assert [(p.name, p.size, p.unit) for p in rob.inputs] == [("tau", 2 * N, "N.m"), ("Delta", 3 * N, None)]
    tf = InputTransformation(N)
    assert tf.outputs[0].depends_on == ("u", "body") and tf.outputs[0].description == "wheel torques [tau_l, tau_r]"
