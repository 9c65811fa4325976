"""Blocks exercised alone, with no diagram: outputs, derivatives, updates, parameter checks."""

import math

import control
import numpy as np
import pytest

from blocks import (Block, BlockError, Clock, Constant, Delay, Demux, FromArray, Gain, Integrator,
                    Mux, Port, Product, Saturation, Sine, StateSpace, Step, Sum,
                    TransferFunction, ZeroOrderHold)
from blocks.robots.tracking import TrackingLaw
from blocks.robots.unicycle import Unicycle
from blocks.robots.trajectories import Circle


def test_sources_by_hand():
    assert Constant([1, 2]).evaluate(0.0)["y"].tolist() == [1.0, 2.0]
    s = Step(t_step=0.5, before=-1, after=3)
    assert s.evaluate(0.49)["y"][0] == -1 and s.evaluate(0.5)["y"][0] == 3
    assert Sine(2.0, 3.0, 0.1, 1.0).evaluate(0.7)["y"][0] == pytest.approx(1 + 2 * math.sin(2.1 + 0.1))
    assert Clock().evaluate(1.25)["y"][0] == 1.25


def test_from_array_linear_and_hold():
    t = [0.0, 1.0, 3.0]
    v = [[0.0, 10.0], [2.0, 20.0], [6.0, 0.0]]
    lin, hold = FromArray(t, v), FromArray(t, v, interpolation="hold")
    assert lin.evaluate(2.0)["y"].tolist() == [4.0, 10.0]
    assert hold.evaluate(2.0)["y"].tolist() == [2.0, 20.0]
    assert lin.evaluate(-1.0)["y"].tolist() == [0.0, 10.0] and lin.evaluate(9.0)["y"].tolist() == [6.0, 0.0]


@pytest.mark.parametrize("args, message", [
    (([0, 1], [[1], [2], [3]]), "do not match 2 time points"),
    (([1, 0], [1, 2]), "non-decreasing"),
    (([0, 1], [1, 2], "cubic"), "interpolation 'cubic'"),
    (([0, 1], [1, 2], "hold", None, -0.1), "FromArray: parameter sample_time = -0.1 must be > 0.0 s"),
])
def test_from_array_errors(args, message):
    with pytest.raises(BlockError, match=message):
        FromArray(*args)


def test_arithmetic_by_hand():
    assert Gain(3.0, size=2).evaluate(u=[1, -2])["y"].tolist() == [3.0, -6.0]
    assert Gain([[1, 2], [3, 4], [5, 6]]).evaluate(u=[1, 1])["y"].tolist() == [3.0, 7.0, 11.0]
    assert Sum("+-+").evaluate(u1=1, u2=2, u3=4)["y"][0] == 3.0
    assert Sum("+-").evaluate(u1=1, u2=2)["y"][0] == -1.0
    assert Sum("-").evaluate(u1=5)["y"][0] == -5.0
    assert Product("*/").evaluate(u1=6, u2=3)["y"][0] == 2.0
    assert Saturation(-1, 2, size=3).evaluate(u=[-5, 1, 5])["y"].tolist() == [-1.0, 1.0, 2.0]
    assert Mux([1, 2]).evaluate(u1=1, u2=[2, 3])["y"].tolist() == [1.0, 2.0, 3.0]
    out = Demux([2, 1]).evaluate(u=[1, 2, 3])
    assert out["y1"].tolist() == [1.0, 2.0] and out["y2"].tolist() == [3.0]


@pytest.mark.parametrize("make, message", [
    (lambda: Sum("+*"), "signs '\\+\\*'"),
    (lambda: Product(""), "ops ''"),
    (lambda: Saturation(2, 1), "lower \\[2.0\\] exceeds upper \\[1.0\\]"),
    (lambda: Gain(np.ones((2, 2, 2))), "scalar or a matrix"),
    (lambda: Mux([1, 0]), "positive integers"),
    (lambda: Delay(0.1, n=0), "n = 0"),
    (lambda: ZeroOrderHold(0.0), "sample_time = 0.0 must be > 0.0 s"),
    (lambda: Unicycle(d=-0.1), "Unicycle: parameter d = -0.1 must be >= 0.0 m"),
    (lambda: Circle(radius=-1), "Circle: parameter radius = -1 must be > 0.0 m"),
])
def test_construction_errors(make, message):
    with pytest.raises(BlockError, match=message):
        make()


def test_evaluate_errors_name_block_and_port():
    g = Gain(2.0, size=2)
    with pytest.raises(BlockError, match="input 'u' not given"):
        g.evaluate()
    with pytest.raises(BlockError, match="input 'u' has size 2, got shape \\(3,\\)"):
        g.evaluate(u=[1, 2, 3])
    with pytest.raises(BlockError, match="has no input 'v'"):
        g.evaluate(u=[1, 2], v=1)


def test_ports_checked_when_class_is_defined():
    with pytest.raises(BlockError, match="ports named more than once: \\['u'\\]"):
        class Twice(Block):
            inputs = (Port("u"), Port("u"))
    with pytest.raises(BlockError, match="depends on unknown input 'w'"):
        class Bad(Block):
            inputs = (Port("u"),)
            outputs = (Port("y", depends_on=("w",)),)
    with pytest.raises(BlockError, match="size 0 must be a positive integer"):
        Port("u", 0)


def test_integrator_and_delay_alone():
    i = Integrator([1.0, 2.0])
    assert i.eval_derivatives(0.0, u=[3, 4]).tolist() == [3.0, 4.0]
    assert i.evaluate(0.0, x=[5, 6])["y"].tolist() == [5.0, 6.0]
    assert not i.feedthrough
    d = Delay(0.1, n=2, x0=7.0)
    xd = d.initial_state()
    assert d.evaluate(0.0, xd)["y"][0] == 7.0
    xd = d.eval_update(0.0, xd, u=1.0)
    xd = d.eval_update(0.1, xd, u=2.0)
    assert d.evaluate(0.2, xd)["y"][0] == 1.0


def test_state_space_alone_matches_matrices():
    rng = np.random.default_rng(1)
    A, B, C, D = rng.normal(size=(3, 3)), rng.normal(size=(3, 2)), rng.normal(size=(2, 3)), rng.normal(size=(2, 2))
    blk = StateSpace(control.ss(A, B, C, D))
    x, u = rng.normal(size=3), rng.normal(size=2)
    np.testing.assert_allclose(blk.eval_derivatives(0, x, u=u), A @ x + B @ u)
    np.testing.assert_allclose(blk.evaluate(0, x, u=u)["y"], C @ x + D @ u)
    assert blk.feedthrough and blk.n_states == 3
    assert not StateSpace(control.ss(A, B, C, 0 * D)).feedthrough
    disc = StateSpace(control.ss(A, B, C, D, 0.1))
    assert disc.sample_time == 0.1 and disc.n_dstates == 3 and disc.n_states == 0
    np.testing.assert_allclose(disc.eval_update(0, x, u=u), A @ x + B @ u)


def test_lti_errors():
    with pytest.raises(BlockError, match="expected a control.StateSpace or TransferFunction, got list"):
        StateSpace([1, 2])
    with pytest.raises(BlockError, match="numeric sample time"):
        StateSpace(control.ss(0.5, 1, 1, 0, True))
    with pytest.raises(BlockError, match="expected a control.TransferFunction"):
        TransferFunction(control.ss(-1, 1, 1, 0))


def test_transfer_function_dc_gain():
    blk = TransferFunction(control.tf([2.0], [1.0, 3.0]))
    # at equilibrium dx/dt = 0 for u = 1 the output is the DC gain 2/3
    A, B = blk.A, blk.B
    x = np.linalg.solve(A, -B @ [1.0])
    assert blk.evaluate(0, x, u=1.0)["y"][0] == pytest.approx(2 / 3)


def test_unicycle_kinematics_by_hand():
    u = Unicycle(d=0.2)
    th = 0.3
    dx = u.eval_derivatives(0, [0, 0, th], U=[1.5, 0.5])
    assert dx.tolist() == pytest.approx([1.5 * math.cos(th) - 0.2 * 0.5 * math.sin(th),
                                         1.5 * math.sin(th) + 0.2 * 0.5 * math.cos(th), 0.5])


def test_tracking_law_zero_error_gives_feed_forward():
    law = TrackingLaw()
    out = law.evaluate(0, q_r=[1, 2, 0.4], U_r=[0.7, -0.2], q=[1, 2, 0.4])["U"]
    assert out.tolist() == pytest.approx([0.7, -0.2])
    # pure along-track error e_x = 1 in the robot frame: v grows by kx
    out = law.evaluate(0, q_r=[1, 0, 0], U_r=[0.7, 0.0], q=[0, 0, 0])["U"]
    assert out.tolist() == pytest.approx([0.7 + 2.0, 0.0])


def test_circle_reference():
    c = Circle(radius=2.0, omega=0.5)
    out = c.evaluate(math.pi)
    assert out["q"].tolist() == pytest.approx([2 * math.cos(math.pi / 2), 2.0, math.pi / 2 + math.pi / 2])
    assert out["U"].tolist() == [1.0, 0.5]
