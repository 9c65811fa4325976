"""The reference trajectories written as equations of t: against the hand-written formulas they replace
(the closed forms below), dU against central differences of U in t, check_block, one model per class."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blocks.robots.trajectories import Circle, FigureEight, Sinusoid
from blocks.testing import check_block

times = st.floats(-60.0, 60.0, allow_nan=False)


def path_reference(dx, dy, ddx, ddy, d3x, d3y):
    """theta, U, dU of a path from its time derivatives: the formulas of the hand-written ParametricPath."""
    v2 = dx * dx + dy * dy
    v = math.sqrt(v2)
    cross, dot = dx * ddy - dy * ddx, dx * ddx + dy * ddy
    dw = ((dx * d3y - dy * d3x) * v2 - 2.0 * cross * dot) / (v2 * v2)
    return math.atan2(dy, dx), [v, cross / v2], [dot / v, dw]


def outputs(block, t):
    return [np.asarray(y, float) for y in block.compute_outputs(t, None, None)]


@settings(max_examples=60, deadline=None)
@given(times, st.floats(0.1, 5), st.floats(-3, 3), st.floats(-3, 3), st.floats(-5, 5), st.floats(-5, 5))
def test_circle_is_the_closed_form(t, r, w, p, cx, cy):
    q, U = outputs(Circle(r, w, (cx, cy), p), t)
    a = w * t + p
    np.testing.assert_allclose(q, [cx + r * math.cos(a), cy + r * math.sin(a), a + (math.pi / 2 if w >= 0 else -math.pi / 2)],  # w = -0.0 is w >= 0
                               rtol=1e-14, atol=1e-13)
    assert list(U) == [r * abs(w), w]


@settings(max_examples=60, deadline=None)
@given(times, st.floats(-8, 8), st.floats(0.1, 4), st.floats(-3, 3), st.floats(-2, 2))
def test_sinusoid_is_the_closed_form_of_2_42(t, x0, vx, a, w):
    q, U, dU = outputs(Sinusoid(x0, vx, a, w), t)
    s, c = math.sin(w * t), math.cos(w * t)
    th, U_ref, dU_ref = path_reference(vx, a * w * c, 0.0, -a * w * w * s, 0.0, -a * w ** 3 * c)
    np.testing.assert_allclose(q, [x0 + vx * t, a * s, th], rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(U, U_ref, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(dU, dU_ref, rtol=1e-11, atol=1e-11)


@settings(max_examples=60, deadline=None)
@given(times, st.floats(0.2, 3), st.floats(0.2, 3), st.floats(5, 100))
def test_figure_eight_is_the_closed_form_of_4_26(t, a, b, period):
    q, U, dU = outputs(FigureEight(a, b, period), t)
    w = 2.0 * math.pi / period
    s1, c1, s2, c2 = math.sin(w * t), math.cos(w * t), math.sin(2 * w * t), math.cos(2 * w * t)
    th, U_ref, dU_ref = path_reference(a * w * c1, 2 * b * w * c2, -a * w * w * s1, -4 * b * w * w * s2,
                                       -a * w ** 3 * c1, -8 * b * w ** 3 * c2)
    np.testing.assert_allclose(q, [a * s1, b * s2, th], rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(U, U_ref, rtol=1e-11, atol=1e-13)
    np.testing.assert_allclose(dU, dU_ref, rtol=1e-10, atol=1e-13)


@pytest.mark.parametrize("block", [Sinusoid(), FigureEight(), Sinusoid(1.0, 0.5, -1.5, 2.0)], ids=str)
def test_dU_is_the_time_derivative_of_U_and_w_of_theta(block):
    h = 1e-5
    for t in np.linspace(0.3, 40.0, 25):
        (_, U0, dU), (qm, Um, _), (qp, Up, _) = outputs(block, t), outputs(block, t - h), outputs(block, t + h)
        np.testing.assert_allclose(dU, (Up - Um) / (2 * h), rtol=1e-6, atol=1e-8)
        dth = math.remainder(qp[2] - qm[2], 2 * math.pi) / (2 * h)
        assert dth == pytest.approx(U0[1], rel=1e-6, abs=1e-8)
        assert math.hypot(qp[0] - qm[0], qp[1] - qm[1]) / (2 * h) == pytest.approx(U0[0], rel=1e-6)


def test_ports_models_and_check_block():
    for block in (Circle(2.0, -0.5), Sinusoid(), FigureEight()):
        assert all(p.depends_on == () for p in block.outputs) and not block.inputs and block.n_states == 0
        assert block.output_port("q").description == "reference pose"
        check_block(block)
    assert Circle(3.0, 0.1).model is Circle().model and FigureEight(1, 1, 10).model is FigureEight().model
    q = outputs(Circle(1.0, -1.0), 0.0)[0]
    assert q[2] == pytest.approx(-math.pi / 2)                    # clockwise: heading - pi/2


def test_a_path_that_stops_has_no_heading():
    eight = FigureEight(a=0.0, b=0.0, period=8.0)                 # a point: dx = dy = 0
    with pytest.raises(ValueError, match=r"FigureEight: the path stops at t = 1 s \(no heading\)"):
        eight.compute_outputs(1.0, None, None)
