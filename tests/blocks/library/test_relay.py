"""The relay with hysteresis: a thermostat whose switching times are located to 1e-9 s."""

import math

import pytest

from blocks import Block, BlockError, ParameterError, Port, Relay
from diagrams import Diagram, simulate

TA, K, TAU, LO, HI = 15.0, 10.0, 2.0, 19.0, 21.0


class Room(Block):
    """T' = (TA - T + K q) / TAU: a room heated by q in {0, 1}."""

    n_states = 1
    inputs = (Port("q"),)
    outputs = (Port("T", 1, "degC", depends_on=()),)

    def initial_state(self):
        return [18.0]

    def compute_outputs(self, t, x, u):
        return ([x[0]],)

    def derivatives(self, t, x, u):
        return [(TA - x[0] + K * u[0][0]) / TAU]


def _closed_form_switches(t_end):
    """(t, relay on) of the thermostat from T = 18 with the heater on (relay off) until T reaches HI."""
    out, t, temp, heating = [], 0.0, 18.0, True
    while True:
        target, stop = (TA + K, HI) if heating else (TA, LO)
        t += TAU * math.log((temp - target) / (stop - target))
        if t > t_end:
            return out
        temp, heating = stop, not heating
        out.append((t, not heating))


def _thermostat(temp0=18.0):
    d = Diagram()
    d.add("room", Room())
    d.blocks["room"].initial_state = lambda: [temp0]
    # on above HI (heater off, 0), off below LO (heater on, 1)
    d.add("relay", Relay(on_point=HI, off_point=LO, on_value=0.0, off_value=1.0, input_unit="degC"))
    d.connect("room.T", "relay.u")
    d.connect("relay.y", "room.q")
    return d


@pytest.mark.parametrize("solver,dt", [("rk4", 1e-3), ("RK45", 0.05)])
def test_thermostat_switching_times_are_located_to_1e_9_s(solver, dt):
    d = _thermostat()
    kw = {"rtol": 1e-12, "atol": 1e-12} if solver != "rk4" else {}
    res = simulate(d, 10.0, dt, solver=solver, **kw)
    got, want = d.blocks["relay"].switches, _closed_form_switches(10.0)
    assert [on for _, on in got] == [on for _, on in want] and len(got) >= 6
    assert max(abs(a - b) for (a, _), (b, _) in zip(got, want)) < 1e-9
    assert LO - 1e-6 < res["room.T"][res.time > 1.0].min() and res["room.T"].max() < HI + 1e-6


def test_an_input_beyond_a_switching_point_at_the_start_switches_at_t0():
    d = _thermostat(temp0=25.0)
    simulate(d, 0.1, 0.01)
    assert d.blocks["relay"].switches == [(0.0, True)]


def test_relay_keeps_its_mode_inside_the_hysteresis():
    r = Relay(on_point=1.0, off_point=-1.0)
    assert r.evaluate()["y"][0] == 0.0
    assert r.event_indicators(0.0, None, ([0.5],)) == [-0.5]      # off: u - on_point
    assert r.handle_event(0.0, None, ([0.5],)) is None and not r.on  # inside the band: stays off
    r.handle_event(0.0, None, ([1.0],))
    assert r.on and r.evaluate()["y"][0] == 1.0 and r.event_indicators(0.0, None, ([0.5],)) == [1.5]
    assert r.input_event(([-1.0],)) and not r.input_event(([-0.9],))


@pytest.mark.parametrize("make,err,match", [
    (lambda: Relay(on_point=0.0, off_point=1.0), BlockError, r"Relay: off_point = 1.0 exceeds on_point = 0.0"),
    (lambda: Relay(initially_on=1), BlockError, r"Relay: initially_on = 1 must be True or False"),
    (lambda: Relay(on_value=float("inf")), ParameterError, r"Relay: parameter on_value = inf must be finite"),
])
def test_refusals(make, err, match):
    with pytest.raises(err, match=match):
        make()
