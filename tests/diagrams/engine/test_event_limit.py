"""Events that do not settle (chattering) end the run with a message naming the block."""

import pytest

from blocks import Block, Port
from diagrams import Diagram, SimulationError, simulate
from diagrams.engine import events


class Chatter(Block):
    """x' = m, m = -1 above 0 and +1 below: once x reaches 0 at t = 1 s it switches forever (sliding mode)."""

    hybrid, n_states, n_events = True, 1, 1
    outputs = (Port("x", depends_on=()),)

    def start(self, t0):
        self.m = -1.0

    def initial_state(self):
        return [1.0]

    def compute_outputs(self, t, x, u):
        return ([x[0]],)

    def derivatives(self, t, x, u):
        return [self.m]

    def event_indicators(self, t, x, u):
        return [x[0]]

    def handle_event(self, t, x, u):
        self.m = 1.0 if x[0] <= 0 else -1.0
        return list(x)


@pytest.mark.parametrize("solver", ["rk4", "RK45"])
def test_a_hybrid_block_that_never_settles_is_stopped_naming_it(solver, monkeypatch):
    assert events.MAX_EVENTS_PER_STEP == 1000
    monkeypatch.setattr(events, "MAX_EVENTS_PER_STEP", 50)  # the same stop, sooner
    d = Diagram()
    d.add("sw", Chatter())
    with pytest.raises(SimulationError, match=(
            r"^events do not settle: more than 50 events in the master step from t = 1 s to "
            r"1.1 s, the last at t = 1(\.0+\d*)? s, of Chatter 'sw' \(chattering or Zeno behaviour: give its "
            r"switching a hysteresis, or a state that ends it\)$")) as err:
        simulate(d, 2.0, 0.1, solver=solver)
    assert err.value.time == pytest.approx(1.0, abs=1e-6)
    assert err.value.result.time[-1] == pytest.approx(1.0)  # kept up to the step where it chattered
