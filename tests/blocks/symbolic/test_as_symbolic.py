"""Every Python block with equations (``as_symbolic()``) against those equations: same ports, same
outputs and derivatives at random states and inputs (to the bit where the arithmetic is the same:
every block of the library but StateSpace, whose matrix products numpy sums in its own order)."""

import control
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blocks import (PID, Abs, Chirp, Clock, Constant, DeadZone, Delay, Demux, FromArray, Gain, Integrator, Lookup1D,
                    Lookup2D, MinMax, Mux, Offset, Product, Pulse, Quantizer, Ramp, RateLimiter, Saturation, Sign, Sine,
                    StateSpace, Step, Sum, Switch, TransferFunction, UniformNoise, WhiteNoise, ZeroOrderHold)
from blocks.robots.tracking import TrackingLaw
from blocks.robots.unicycle import Unicycle
from blocks.errors import BlockError
from blocks.symbolic.lookup import MAX_ROWS
from blocks.testing import check_block

CASES = {
    "Constant": lambda: Constant([1.5, -2.0], unit="m"),
    "Gain": lambda: Gain(-0.7, size=3),
    "Sum +-": lambda: Sum("+-", size=2),
    "Sum ++-": lambda: Sum("++-", size=1),
    "Unicycle": lambda: Unicycle(q0=(0.1, -0.2, 0.3), d=0.1),
    "TrackingLaw": lambda: TrackingLaw(kx=1.5, ky=4.0, kth=2.5),
    "DeadZone": lambda: DeadZone(-0.5, 1.0, size=2),
    "Abs": lambda: Abs(size=2),
    "Sign": lambda: Sign(size=3),
    "Switch >=": lambda: Switch(0.5, ">=", size=2),
    "Switch >": lambda: Switch(0.0, ">", size=1),
    "Switch !=0": lambda: Switch(0.0, "!=0", size=2),
    "MinMax min 3": lambda: MinMax("min", 3, size=2),
    "MinMax max 1": lambda: MinMax("max", 1, size=3),
    "RateLimiter continuous": lambda: RateLimiter(2.0, -0.5, tau=0.01, y0=0.3, size=2),
    "RateLimiter discrete": lambda: RateLimiter(2.0, -0.5, sample_time=0.01, y0=0.3, size=2),
    "UniformNoise": lambda: UniformNoise([-0.5, 0.0, 1.0], [1.0, 2.0, 1.0], size=3, seed=2**40 + 3,
                                         sample_time=0.01, offset=0.005, unit="m"),
    "Clock": Clock,
    "Sine": lambda: Sine(1.5, 3.0, 0.4, -0.2, unit="m"),
    "Step": lambda: Step(2.5, [0.0, -1.0], [1.0, 3.0], size=2, unit="V"),
    "Ramp": lambda: Ramp(0.7, 1.5, -0.3, unit="m"),
    "Pulse": lambda: Pulse(2.0, 0.3, 0.25, 0.1, -0.5, unit="V"),
    "Chirp": lambda: Chirp(1.2, 0.1, 2.0, 30.0, unit="m"),
    "WhiteNoise": lambda: WhiteNoise(0.3, 0.01, seed=2**40 + 1, size=3, offset=0.002, unit="m"),
    "Offset": lambda: Offset([0.3, -1.7], size=2),
    "Product **/": lambda: Product("**/", size=2),
    "Product /*/*": lambda: Product("/*/*", size=1),
    "Saturation": lambda: Saturation([-1.0, 0.0], [2.0, 0.5], size=2),
    "Quantizer": lambda: Quantizer(0.3, size=3),
    "Mux": lambda: Mux([1, 2, 1]),
    "Demux": lambda: Demux([2, 1]),
    "Integrator": lambda: Integrator([0.1, -0.4]),
    "ZeroOrderHold": lambda: ZeroOrderHold(0.02, size=2, offset=0.005),
    "Delay": lambda: Delay(0.01, n=3, x0=[1.0, 2.0], size=2),
    "StateSpace": lambda: StateSpace(control.ss([[-1, 2], [0.5, -3]], [[1, 0], [0.3, 2]], [[1, 0.5]], [[0, 0.1]]),
                                     x0=[0.2, -0.1], input_unit="N", output_unit="m"),
    "StateSpace discrete": lambda: StateSpace(control.ss([[0.9, 0.1], [0, 0.8]], [[1], [0.3]], [[1, 0.5], [2, 1]],
                                                         [[0], [0]], 0.1)),
    "TransferFunction": lambda: TransferFunction(control.tf([2.0], [0.5, 1.0])),
    "PID": lambda: PID(2.0, 1.5, 0.3, 0.05, b=0.8, c=0.5, input_unit="m", output_unit="N"),
    "PID clamping": lambda: PID(2.0, 1.5, 0.3, u_min=-8.0, u_max=9.0, anti_windup="clamping").reset(0.5, 1.0, 0.2),
    "PID back-calculation": lambda: PID(2.0, 1.5, 0.3, u_min=-8.0, u_max=9.0, anti_windup="back-calculation", kb=2.0),
    "PID integral": lambda: PID(0.0, 1.5, u_max=5.0, anti_windup="clamping"),
    "PID discrete backward": lambda: PID(0.0, 1.5, sample_time=0.1, method="backward", u_min=-3.0),
    "PID discrete tustin": lambda: PID(1.2, 1.5, 0.4, sample_time=0.1, method="tustin", u_min=-9.0, u_max=9.0,
                                       anti_windup="clamping"),
    "PID discrete forward": lambda: PID(1.2, 1.5, 0.4, sample_time=0.03, u_min=-9.0, u_max=9.0,
                                        anti_windup="back-calculation"),
    "Lookup1D": lambda: Lookup1D([-2.0, 0.5, 1.0, 4.0], [[0, 1], [2, -1], [3, 0.5], [-1, 0.7]], input_unit="m", unit="V"),
    "Lookup1D linear": lambda: Lookup1D([-2.0, 0.5, 1.0, 4.0], [0, 2, 3, -1], extrapolation="linear"),
    "Lookup1D nearest": lambda: Lookup1D([-2.0, 0.5, 1.0, 4.0], [0, 2, 3, -1], "nearest"),
    "Lookup1D hold": lambda: Lookup1D([-2.0, 0.5, 1.0, 4.0], [0, 2, 3, -1], "hold"),
    "Lookup2D": lambda: Lookup2D([-2.0, 0.5, 1.0, 4.0], [0.0, 1.0, 3.0],
                                 [[0, 1, 2], [2, -1, 3], [3, 0.5, 1], [-1, 0.7, 0.2]], unit="V"),
    "Lookup2D hold": lambda: Lookup2D([-0.5, 0.5], [-0.5, 0.0, 0.5], [[0, 1, 2], [2, -1, 3]], "hold"),
    "Lookup2D extrapolated": lambda: Lookup2D([-1.0, 1.0], [0.0, 1.0, 3.0], [[0, 1, 2], [2, -1, 3]],
                                              extrapolation="linear"),
    "FromArray": lambda: FromArray([1.0, 2.5, 3.0, 7.0], [[0, 1], [2, -1], [3, 0.5], [-1, 0.7]], unit="m"),
    "FromArray hold sampled": lambda: FromArray([1.0, 2.5, 3.0, 7.0], [0, 2, 3, -1], "hold", sample_time=0.1),
}
#: The forms whose numbers may differ from the block's by rounding (sympy sums in another order).
REORDERED = {"Unicycle", "TrackingLaw", "RateLimiter continuous", "RateLimiter discrete", "StateSpace",
             "StateSpace discrete"}
#: Where a form's law switches, in its block's terms: instants or input values drawn as often as not.
SWITCHES = {Step: lambda b: [b.t_step], Pulse: lambda b: [b.delay + k * b.period + f * b.duty * b.period
                                                          for k in (0, 3, 7) for f in (0, 1)],
            FromArray: lambda b: b.time, Lookup1D: lambda b: b.breakpoints}


def ports(blk):
    return ([(p.name, p.size, p.unit) for p in blk.inputs],
            [(p.name, p.size, p.unit, blk.output_dependencies(p.name)) for p in blk.outputs])


@pytest.mark.parametrize("name", CASES)
def test_same_ports_and_a_clean_check(name):
    blk = CASES[name]()
    form = blk.as_symbolic()
    assert ports(form) == ports(blk)
    assert (form.n_states, form.n_dstates) == (blk.n_states, blk.n_dstates)
    assert np.array_equal(form.initial_state(), blk.initial_state())
    # a "!= 0" switch passes u3 only where the control is exactly 0, which random probes never hit
    check_block(form, inputs={"u2": lambda rng: rng.choice([0.0, 1.0], size=form.inputs[1].size)}
                if name == "Switch !=0" else None)
    if blk.sample_time is not None:
        assert (form.sample_time, form.offset) == (blk.sample_time, blk.offset)


def _draw_point(blk, data):
    """(t, x, u) for ``blk``: floats in [-10, 10] (no zero divisors), times in [0, 100]; where the law
    switches (SWITCHES, a quantizer's half steps, a lookup's breakpoints) often at the switch itself."""
    floats = st.floats(-10, 10, allow_nan=False)
    u = {p.name: data.draw(st.lists(floats, min_size=p.size, max_size=p.size)) for p in blk.inputs}
    n = blk.n_states or blk.n_dstates
    x = data.draw(st.lists(floats, min_size=n, max_size=n)) if n else None
    t = data.draw(st.floats(0, 100))
    if isinstance(blk, (UniformNoise, WhiteNoise)):  # near a hit k: the two round (t - offset) / Ts in their own arithmetic
        t = blk.offset + (data.draw(st.integers(0, 10**6)) + data.draw(st.floats(-0.4, 0.4))) * blk.sample_time
    if isinstance(blk, Switch) and data.draw(st.booleans()):  # the control exactly at the threshold
        u["u2"][0] = blk.threshold
    if isinstance(blk, Product):
        u = {k: [v if abs(v) > 1e-3 else 1.0 for v in vs] for k, vs in u.items()}
    switches = next((f(blk) for cls, f in SWITCHES.items() if isinstance(blk, cls)), None)
    if switches is not None and data.draw(st.booleans()):
        at = data.draw(st.sampled_from(switches))
        if blk.inputs:
            u["u"][0] = at
        else:
            t = at
    if isinstance(blk, Quantizer) and data.draw(st.booleans()):  # a half step: rounded away from zero
        u["u"] = [blk.interval * (data.draw(st.integers(-30, 30)) + 0.5) for _ in u["u"]]
    if isinstance(blk, Lookup2D) and data.draw(st.booleans()):
        u["u1"][0], u["u2"][0] = data.draw(st.sampled_from(blk.rows)), data.draw(st.sampled_from(blk.cols))
    return t, x, u


@pytest.mark.parametrize("name", CASES)
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_same_values_at_random_points(name, data):
    blk = CASES[name]()
    form = blk.as_symbolic()
    t, x, u = _draw_point(blk, data)
    pairs = [(form.evaluate(t, x, **u)[port], want) for port, want in
             ({blk.outputs[0].name: x} if blk.outputs_are_states else blk.evaluate(t, x, **u)).items()]
    if blk.n_states:
        pairs.append((form.eval_derivatives(t, x, **u), blk.eval_derivatives(t, x, **u)))
    if blk.n_dstates:
        pairs.append((form.eval_update(t, x, **u), blk.eval_update(t, x, **u)))
    for got, want in pairs:
        if name in REORDERED:
            assert np.allclose(got, want, rtol=1e-13, atol=1e-13)
        else:  # the same operations in the same order (UniformNoise, WhiteNoise: the same draws)
            assert np.array_equal(got, want)


@pytest.mark.parametrize("name, values, message", [
    ("Pulse", dict(period=0.0), r"plant 'Pulse': parameters violate period > 0 \(period=0.0\): the period must be > 0 s"),
    ("Chirp", dict(t1=0.0), r"plant 'Chirp': parameters violate t1 > 0 \(t1=0.0\): t1 must be > 0 s"),
    ("Quantizer", dict(interval=0.0), r"plant 'Quantizer': parameters violate interval > 0 \(interval=0.0\): "
                                          r"interval must be > 0"),
    ("Saturation", dict(lower1=0.6), r"plant 'Saturation': parameters violate lower1 <= upper1 \(lower1=0.6, "
                                     r"upper1=0.5\): lower1 must not exceed upper1"),
    ("Lookup1D", dict(bp2=0.4), r"plant 'Lookup1D': parameter 'bp2' = 0.4 m is outside its range \[1, 1\] m$"),
    ("PID", dict(tf=0.0), r"plant 'PID': parameters violate tf > 0 \(tf=0.0\): tf must be > 0 s"),
    ("WhiteNoise", dict(Ts=0.02), r"plant 'WhiteNoise': parameter 'Ts' = 0.02 s is outside its range \[0.01, 0.01\] s"),
])
def test_a_form_refuses_the_values_its_block_refuses(name, values, message):
    """The Python block checks its arguments; its form (its values tuned, as in a sweep or an FMU) checks them too."""
    form = CASES[name]().as_symbolic()
    current = dict(zip(form.model.parameter_names, form.params_values))
    with pytest.raises(BlockError, match=message):
        type(form)(form.model, **(current | values))


def test_a_table_whose_times_repeat_or_a_large_table_has_no_equations():
    blk = FromArray([0.0, 1.0, 1.0, 2.0], [0.0, 1.0, 3.0, 2.0])  # a jump at t = 1: the Python block's alone
    assert blk.as_symbolic() is None
    assert blk.evaluate(1.0)["y"][0] == 3.0
    n = MAX_ROWS + 1
    assert FromArray(np.arange(n), np.arange(n)).as_symbolic() is None
    assert Lookup1D(np.arange(n), np.arange(n)).as_symbolic() is None
    assert Lookup1D(np.arange(n - 1), np.arange(n - 1)).as_symbolic() is not None
    assert Lookup2D(np.arange(16), np.arange(17), np.ones((16, 17))).as_symbolic() is None
