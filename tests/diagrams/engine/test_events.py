"""Hybrid blocks (events) in the master, with native blocks written to the contract of blocks.core."""

import math

import numpy as np
import pytest

from blocks import Block, Integrator, Port
from diagrams import Diagram, simulate

G, E = 9.81, 0.7


class Ball(Block):
    """A ball dropped from 1 m: x = [h, v], one event indicator h; at an impact v := -e v."""

    hybrid, n_states, n_events = True, 2, 1
    outputs = (Port("h", 1, "m"),)

    def initial_state(self):
        return [1.0, 0.0]

    def compute_outputs(self, t, x, u):
        return ([x[0]],)

    def derivatives(self, t, x, u):
        return [x[1], -G]

    def event_indicators(self, t, x, u):
        return [x[0]]

    def handle_event(self, t, x, u):
        return [0.0, -E * x[1]] if x[1] < 0 else list(x)


class Clocked(Block):
    """A counter stepped by time events at 0.25 s + k 0.5 s, and by step events every 7th step."""

    hybrid, needs_completed_step = True, True
    outputs = (Port("count"), Port("steps"))

    def start(self, t0):
        self.count, self.steps, self.next = 0, 0, 0.25

    def next_event_time(self):
        return self.next

    def compute_outputs(self, t, x, u):
        return ([float(self.count)], [float(self.steps)])

    def completed_step(self, t, x, u):
        self.steps += 1
        return self.steps % 7 == 0

    def handle_event(self, t, x, u):
        if abs(t - self.next) < 1e-9:
            self.count += 1
            self.next += 0.5
        return x


def _ball_height(t):
    t0, h0, v0 = 0.0, 1.0, 0.0
    for _ in range(100):
        t_hit = t0 + (v0 + math.sqrt(v0 * v0 + 2 * G * h0)) / G
        if t <= t_hit:
            return h0 + v0 * (t - t0) - 0.5 * G * (t - t0) ** 2
        t0, h0, v0 = t_hit, 0.0, E * G * (t_hit - t0) - E * v0
    raise AssertionError


@pytest.mark.parametrize("solver", ["rk4", "RK45", "DOP853"])
def test_state_events_of_a_native_block_are_located_beside_other_continuous_states(solver):
    """The ball's impacts located inside 10 ms steps: heights on the grid match the closed form to
    1e-9 over 2 s (6 impacts), while an Integrator of h shares the one ODE."""
    d = Diagram()
    d.add("ball", Ball())
    d.add("area", Integrator())
    d.connect("ball.h", "area.u", check_units=False)
    res = simulate(d, 2.0, 1e-2, solver=solver)
    np.testing.assert_allclose(res["ball.h"][:, 0], [_ball_height(t) for t in res.time], atol=1e-9)
    assert res["area.y"][-1, 0] > 0


def test_time_and_step_events_of_a_native_block():
    """Time events at 0.25 + 0.5 k are handled at those times (steps of 0.1 s are cut there), and
    completed_step is called once per accepted (sub)step."""
    d = Diagram()
    d.add("c", Clocked())
    res = simulate(d, 2.0, 0.1)
    expected = [sum(1 for te in np.arange(0.25, 2.0, 0.5) if te <= t + 1e-12) for t in res.time]
    np.testing.assert_array_equal(res["c.count"][:, 0], expected)
    # 20 steps, 4 of them cut in two by a time event (0.25, 0.75, 1.25, 1.75)
    assert res["c.steps"][-1, 0] == 24


class Stopper(Clocked):
    """Clocked, ending the run at its second time event (0.75 s)."""

    def handle_event(self, t, x, u):
        super().handle_event(t, x, u)
        if self.count == 2:
            from blocks import TerminateSimulation

            raise TerminateSimulation(f"done at t = {t:g} s")
        return x


@pytest.mark.parametrize("solver", ["rk4", "RK45"])
def test_a_block_ends_the_run_normally(solver):
    """TerminateSimulation is a normal end: the result up to there, the message kept."""
    d = Diagram()
    d.add("c", Stopper())
    res = simulate(d, 2.0, 0.1, solver=solver)
    assert res.terminated == "done at t = 0.75 s"
    assert res.time[-1] == pytest.approx(0.7) and res["c.count"][-1, 0] == 1.0
