"""Chapter 3's blocks written as equations: each against its hand-written numpy path (kept for
N > SYMBOLIC_MAX_ROBOTS) and against closed forms, at random states and inputs; exact
Jacobians against central differences."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blocks.robots.dynamics import RobotParameters
from blocks.testing import check_block
from blocks.thesis.ch3 import equations
from blocks.thesis.ch3 import DoubleIntegrators, DynamicRobots, InputTransformation, Leader
from blocks.thesis.ch3.robots import dynamic_robots_model, input_transformation_model

N = 3
seeds = st.integers(0, 2**32 - 1)


def numpy_path(cls, *args, **kw):
    """``cls(*args, **kw)`` built on its hand-written numpy path (as for N > SYMBOLIC_MAX_ROBOTS)."""
    saved = equations.SYMBOLIC_MAX_ROBOTS
    equations.SYMBOLIC_MAX_ROBOTS = 0
    try:
        return cls(*args, **kw)
    finally:
        equations.SYMBOLIC_MAX_ROBOTS = saved


def _params(rng):
    return RobotParameters(m=rng.uniform(0.02, 0.05), I=rng.uniform(1.5e-4, 3e-4), R=rng.uniform(0.02, 0.03),
                           r=rng.uniform(0.015, 0.025), d=rng.uniform(0.02, 0.05))


@settings(max_examples=30, deadline=None)
@given(seeds)
def test_dynamic_robots_equations_are_the_numpy_robots(seed):
    rng = np.random.default_rng(seed)
    p = _params(rng)
    z, th, U = rng.normal(size=(N, 2)), rng.normal(size=N), rng.normal(size=(N, 2))
    sym = DynamicRobots(N, z, th, p, body0=U)
    fast = numpy_path(DynamicRobots, N, z, th, p, body0=U)
    assert sym.model is not None and fast.model is None
    x = sym.initial_state() + rng.normal(size=5 * N)
    u = (rng.normal(size=2 * N) * 1e-3, rng.normal(size=3 * N) * 0.025)
    np.testing.assert_allclose(sym.derivatives(0, x, u), fast.derivatives(0, x, u), rtol=1e-12, atol=1e-12)
    for a, b in zip(sym.compute_outputs(0, x, None), fast.compute_outputs(0, x, None)):
        np.testing.assert_allclose(a, b, rtol=1e-13, atol=1e-15)
    assert np.array_equal(sym.initial_state(), fast.initial_state())


@settings(max_examples=30, deadline=None)
@given(seeds)
def test_input_transformation_equations_are_3_8(seed):
    rng = np.random.default_rng(seed)
    p = _params(rng)
    sym, fast = InputTransformation(N, p), numpy_path(InputTransformation, N, p)
    u = (rng.normal(size=2 * N), rng.normal(size=3 * N))
    np.testing.assert_allclose(sym.compute_outputs(0, None, u)[0], fast.compute_outputs(0, None, u)[0],
                               rtol=1e-11, atol=1e-15)


@settings(max_examples=20, deadline=None)
@given(seeds)
def test_double_integrators_equations_are_3_9(seed):
    rng = np.random.default_rng(seed)
    z0, v0 = rng.normal(size=(N, 2)), rng.normal(size=(N, 2))
    sym, fast = DoubleIntegrators(N, z0, v0), numpy_path(DoubleIntegrators, N, z0, v0)
    x, u = rng.normal(size=4 * N), (rng.normal(size=2 * N), rng.normal(size=2 * N))
    assert np.array_equal(sym.derivatives(0, x, u), fast.derivatives(0, x, u))
    assert np.array_equal(np.concatenate(sym.compute_outputs(0, x, None)), x)
    assert np.array_equal(sym.initial_state(), fast.initial_state())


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


def test_numpy_path_blocks_pass_check_block():
    z0 = np.zeros((N, 2))
    for blk in (numpy_path(DynamicRobots, N, z0), numpy_path(InputTransformation, N),
                numpy_path(DoubleIntegrators, N, z0)):
        check_block(blk)


def test_port_declarations_are_the_old_ones():
    rob = DynamicRobots(N, np.zeros((N, 2)))
    assert [(p.name, p.size, p.unit, p.depends_on) for p in rob.outputs] == [
        ("z", 2 * N, "m", ()), ("v", 2 * N, "m/s", ()), ("body", 3 * N, None, ())]
    assert [(p.name, p.size, p.unit) for p in rob.inputs] == [("tau", 2 * N, "N.m"), ("Delta", 3 * N, None)]
    tf = InputTransformation(N)
    assert tf.outputs[0].depends_on == ("u", "body") and tf.outputs[0].description == "wheel torques [tau_l, tau_r]"
