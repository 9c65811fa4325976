"""TransportDelay against a shifted sine, in a loop (no algebraic loop), and its refusals."""


import numpy as np
import pytest

from blocks import BlockError, Gain, Integrator, ParameterError, Sine, TransportDelay
from diagrams import Diagram, simulate


@pytest.mark.parametrize("solver", ["rk4", "RK45"])
def test_a_delayed_sine_is_the_shifted_sine(solver):
    w, tau = 3.0, 0.3
    d = Diagram()
    d.add("s", Sine(1.0, w, phase=0.4))
    d.add("td", TransportDelay(tau, initial=-2.0, max_step=None if solver == "rk4" else 1e-3))
    d.connect("s.y", "td.u")
    res = simulate(d, 2.0 if solver == "rk4" else 0.8, 1e-3, solver=solver)
    y, t = res["td.y"][:, 0], res.time
    before = t < tau - 1e-9
    assert np.all(y[before] == -2.0)
    # linear interpolation between the records: error <= dt^2 w^2 / 8
    np.testing.assert_allclose(y[~before], np.sin(w * (t[~before] - tau) + 0.4), atol=1.2e-6)


def test_a_loop_through_the_delay_is_the_delay_differential_equation():
    # x' = -x(t - 1), x = 1 on [-1, 0]: on [0, 1] x = 1 - t, on [1, 2] x = 1 - t + (t - 1)^2 / 2
    d = Diagram()
    d.add("x", Integrator(1.0))
    d.add("td", TransportDelay(1.0, initial=1.0))
    d.add("k", Gain(-1.0))
    d.connect("x.y", "td.u")
    d.connect("td.y", "k.u")
    d.connect("k.y", "x.u")
    res = simulate(d, 2.0, 1e-3)
    t, x = res.time, res["x.y"][:, 0]
    np.testing.assert_allclose(x, np.where(t <= 1, 1 - t, 1 - t + (t - 1) ** 2 / 2), atol=1e-6)


def test_the_memory_stays_bounded():
    d = Diagram()
    d.add("s", Sine())
    d.add("td", TransportDelay(0.01))
    d.connect("s.y", "td.u")
    simulate(d, 5.0, 1e-3)
    assert len(d.blocks["td"].times) < 100


def test_refusals():
    with pytest.raises(BlockError, match=r"TransportDelay: initial: expected 1 values, got 2"):
        TransportDelay(1.0, initial=[1.0, 2.0])
    with pytest.raises(ParameterError, match=r"TransportDelay: parameter delay = 0.0 must be > 0.0 s"):
        TransportDelay(0.0)
    with pytest.raises(ParameterError, match=r"TransportDelay: parameter max_step = -1.0 must be > 0.0 s"):
        TransportDelay(1.0, max_step=-1.0)
    with pytest.raises(ParameterError, match=r"TransportDelay: parameter size = 0 must be >= 1"):
        TransportDelay(1.0, size=0)
