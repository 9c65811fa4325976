"""SciPy's adaptive solvers stop at the times a source jumps (Block.time_breaks): without it LSODA and BDF
stepped over whole pulses of a Pulse (the integral off by 0.42 of its 1.0 at rtol 1e-6) and RK45 was off by
100 tolerances. Checked against the closed form, on the loop without events and on the one with them."""

import pytest

from blocks import Integrator, Pulse, Relay, Sine, Step
from diagrams import Diagram, simulate

DELAY, PERIOD, DUTY = 0.062, 0.25, 0.422


def _pulse_area(t):
    """The integral of Pulse(1, PERIOD, DUTY, DELAY) from 0 to t."""
    if t < DELAY:
        return 0.0
    k, r = divmod(t - DELAY, PERIOD)
    return k * DUTY * PERIOD + min(r, DUTY * PERIOD)


def _diagram(with_events: bool):
    d = Diagram()
    d.add("p", Pulse(1.0, PERIOD, DUTY, DELAY))
    d.add("i", Integrator())
    d.connect("p.y", "i.u")
    d.add("s", Step(0.4321, 0.0, 2.0))
    d.add("j", Integrator())
    d.connect("s.y", "j.u")
    if with_events:  # a relay makes it a run with events (the other SciPy loop)
        d.add("w", Sine(1.0, 7.0))
        d.add("r", Relay(0.5, -0.5))
        d.connect("w.y", "r.u")
    return d


@pytest.mark.parametrize("with_events", [False, True], ids=["plain", "events"])
@pytest.mark.parametrize("solver", ["RK45", "LSODA", "BDF", "RK23"])
def test_an_adaptive_solver_integrates_a_pulse_train_and_a_step_to_its_tolerance(solver, with_events):
    rtol = 1e-9
    r = simulate(_diagram(with_events), 1.0, 0.05, solver=solver, rtol=rtol, atol=rtol / 100, backend="python")
    for t, area, ramp in zip(r.time, r["i.y"][:, 0], r["j.y"][:, 0]):
        assert area == pytest.approx(_pulse_area(t), abs=1e-7), t
        assert ramp == pytest.approx(2.0 * max(0.0, t - 0.4321), abs=1e-7), t


def test_the_breaks_are_the_jumps_inside_the_interval():
    p = Pulse(1.0, PERIOD, DUTY, DELAY)
    assert p.time_breaks(0.0, 0.6) == pytest.approx([0.062, 0.1675, 0.312, 0.4175, 0.562])
    assert p.time_breaks(0.07, 0.16) == []
    assert Pulse(1.0, 0.3, 1.0, 0.1).time_breaks(0.0, 1.0) == [0.1]
    assert Pulse(0.0, 0.3, 0.5).time_breaks(0.0, 1.0) == [] and Pulse(1.0, 0.3, 0.0).time_breaks(0.0, 1.0) == []
    assert Step(0.5).time_breaks(0.0, 1.0) == [0.5] and Step(0.5, 1.0, 1.0).time_breaks(0.0, 1.0) == []
