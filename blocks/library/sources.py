"""Signal sources: blocks with no inputs whose output is a function of time."""

from __future__ import annotations

import bisect
import math

import numpy as np

from ..core import Block, BlockError, Parameter, Port, as_vector, check_parameter
from ..dtypes import is_float, port_type, typed_table

__all__ = ["Constant", "Step", "Sine", "Clock", "FromArray", "Ramp", "Pulse", "Chirp"]


class Constant(Block):
    """``y = value`` (a scalar or a vector)."""

    def __init__(self, value=1.0, unit: str | None = None):
        v = np.atleast_1d(check_parameter(self, "value", value, shape=None)).ravel()
        self.value = [float(a) for a in v]
        self.set_ports(outputs=[Port("y", len(self.value), unit, "constant value")])

    def compute_outputs(self, t, x, u):
        return (self.value,)

    def as_symbolic(self):
        from ..symbolic.library import constant

        return constant(len(self.value), self.output_port("y").unit, self.value)


class Step(Block):
    """``y = before`` for ``t < t_step``, ``after`` from ``t_step`` on."""

    def __init__(self, t_step: float = 0.0, before=0.0, after=1.0, size: int = 1, unit: str | None = None):
        self.t_step = check_parameter(self, "t_step", t_step)
        size = check_parameter(self, "size", size, integer=True, low=1)
        self.before = list(as_vector(check_parameter(self, "before", before, shape=None), size, "Step: before"))
        self.after = list(as_vector(check_parameter(self, "after", after, shape=None), size, "Step: after"))
        self.set_ports(outputs=[Port("y", size, unit, "step")])

    def compute_outputs(self, t, x, u):
        return (self.after if t >= self.t_step else self.before,)

    def time_breaks(self, t0, t1):
        """``t_step``, where it lies in ``(t0, t1)`` and the step jumps."""
        return [self.t_step] if t0 < self.t_step < t1 and self.before != self.after else []

    def as_symbolic(self):
        from ..symbolic.sources import step

        return step(len(self.after), self.outputs[0].unit, self.t_step, self.before, self.after)


class Sine(Block):
    """``y = bias + amplitude * sin(omega * t + phase)``, omega in rad/s."""

    def __init__(self, amplitude=1.0, omega=1.0, phase=0.0, bias=0.0, unit: str | None = None):
        self.a, self.w, self.p, self.b = (check_parameter(self, k, v) for k, v in (
            ("amplitude", amplitude), ("omega", omega), ("phase", phase), ("bias", bias)))
        self.set_ports(outputs=[Port("y", 1, unit, "sinusoid")])

    def compute_outputs(self, t, x, u):
        return ([self.b + self.a * math.sin(self.w * t + self.p)],)

    def as_symbolic(self):
        from ..symbolic.sources import sine

        return sine(self.outputs[0].unit, self.a, self.w, self.p, self.b)


class Clock(Block):
    """``y = t`` in seconds."""

    outputs = (Port("y", 1, "s", "simulation time"),)

    def compute_outputs(self, t, x, u):
        return ([t],)

    def as_symbolic(self):
        from ..symbolic.sources import clock

        return clock()


class FromArray(Block):
    """A time table as a signal: ``values`` has shape (len(time), k).

    ``interpolation="linear"`` interpolates between rows, ``"hold"`` keeps the
    last row whose time is <= t. Outside the table the end rows are held.

    With ``sample_time`` the block is sampled (discrete): its output is read at
    its hits and held between them, so a solver stage at the end of a step still
    sees the value of the step's start, as a co-simulation master's held inputs
    (without it, RK4's last stage at ``t_k+1`` reads the next row of a ``"hold"`` table).

    ``dtype`` (:mod:`blocks.dtypes`) is the output's type: reals by default; a sized integer type
    (each value an integer in its range, given exactly: an int64 of 2**63 - 1 stays that int), ``"bool"``,
    ``"str"`` or ``"bytes"``, whose tables are held (``interpolation="hold"``).
    """

    def __init__(self, time, values, interpolation: str = "linear", unit: str | None = None,
                 sample_time: float | None = None, dtype="float64"):
        tt = np.asarray(check_parameter(self, "time", time, shape=None)).ravel()
        try:
            dtype = port_type(dtype)
        except ValueError as exc:
            raise BlockError(f"FromArray: dtype {exc}") from None
        if is_float(dtype):
            vv = np.asarray(check_parameter(self, "values", values, shape=None))
        else:
            vv = typed_table(values, dtype, "FromArray")
        if vv.ndim == 1:
            vv = vv[:, None]
        if vv.ndim != 2 or vv.shape[0] != tt.size:
            raise BlockError(f"FromArray: values of shape {np.shape(values)} do not match "
                             f"{tt.size} time points (expected ({tt.size}, k))")
        if tt.size < 1 or np.any(np.diff(tt) < 0):
            raise BlockError("FromArray: time must be non-empty and non-decreasing")
        if interpolation not in ("linear", "hold"):
            raise BlockError(f"FromArray: interpolation {interpolation!r} is not 'linear' or 'hold'")
        if interpolation == "linear" and not is_float(dtype):
            raise BlockError(f"FromArray: a table of {dtype} values is held (interpolation='hold'), not interpolated")
        self.time = tt.tolist()
        self.rows = [list(r) for r in vv] if is_float(dtype) else vv.tolist()
        self.linear = interpolation == "linear"
        self.dtype = dtype
        self.set_ports(outputs=[Port("y", vv.shape[1], unit, "tabulated signal", dtype=dtype)])
        if sample_time is not None:
            sample_time = check_parameter(self, "sample_time", sample_time, unit="s", low=0.0, low_open=True)
            self.sample_time, self.offset = sample_time, float(tt[0])

    def compute_outputs(self, t, x, u):
        tt = self.time
        i = bisect.bisect_right(tt, t) - 1
        if i < 0:
            return (self.rows[0],)
        if i >= len(tt) - 1 or not self.linear:
            return (self.rows[i],)
        a, b = self.rows[i], self.rows[i + 1]
        w = (t - tt[i]) / (tt[i + 1] - tt[i])
        return ([p + w * (q - p) for p, q in zip(a, b)],)

    def as_symbolic(self):
        """Its equations (:func:`blocks.symbolic.lookup.from_array`; None where two times are equal, beyond
        64 rows, or for a table of other values than reals: the C backend fuses float blocks only)."""
        if not is_float(self.dtype):
            return None
        from ..symbolic.lookup import from_array

        return from_array(self.time, self.rows, self.linear, self.outputs[0].unit, self.sample_time, self.offset)


class Ramp(Block):
    """``y = initial`` before ``t_start``, ``initial + slope (t - t_start)`` from then on.

    Output ``y`` (``unit``); no inputs, no states."""

    slope = Parameter(1.0, None, doc="rate of rise (output units per second)")
    t_start = Parameter(0.0, "s", doc="start time")
    initial = Parameter(0.0, None, doc="output before the start")

    def __init__(self, slope=1.0, t_start=0.0, initial=0.0, unit: str | None = None):
        self.slope, self.t_start, self.initial = slope, t_start, initial
        self.set_ports(outputs=[Port("y", 1, unit, "ramp")])

    def law(self, t):
        return self.initial + self.slope * max(0.0, t - self.t_start)

    def compute_outputs(self, t, x, u):
        return ([self.law(t)],)

    def as_symbolic(self):
        from ..symbolic.sources import ramp

        return ramp(self.outputs[0].unit, self.slope, self.t_start, self.initial)


class Pulse(Block):
    """A pulse train: ``y = bias + amplitude`` for the first ``duty`` fraction of every ``period`` from
    ``delay`` on, ``bias`` otherwise (Simulink's time-based Pulse Generator, duty as a fraction).

    Output ``y`` (``unit``); no inputs, no states."""

    amplitude = Parameter(1.0, None, doc="pulse height")
    period = Parameter(1.0, "s", low=0.0, low_open=True, doc="period")
    duty = Parameter(0.5, None, low=0.0, high=1.0, doc="fraction of the period the pulse is high")
    delay = Parameter(0.0, "s", low=0.0, doc="time of the first rising edge")
    bias = Parameter(0.0, None, doc="output between pulses")

    def __init__(self, amplitude=1.0, period=1.0, duty=0.5, delay=0.0, bias=0.0, unit: str | None = None):
        self.amplitude, self.period, self.duty, self.delay, self.bias = amplitude, period, duty, delay, bias
        self.set_ports(outputs=[Port("y", 1, unit, "pulse train")])

    def law(self, t):
        if t < self.delay:
            return self.bias
        phase = (t - self.delay) / self.period
        # a hair of tolerance so that t = delay + k period (computed as t0 + k dt) is an edge
        high = phase - math.floor(phase + 1e-12) < self.duty - 1e-12
        return self.bias + self.amplitude if high else self.bias

    def compute_outputs(self, t, x, u):
        return ([self.law(t)],)

    def time_breaks(self, t0, t1):
        """The rising edges ``delay + k period`` and the falling ones a ``duty`` of a period later, in
        ``(t0, t1)`` (none where the pulse never jumps: no amplitude, a duty of 0, or of 1 after the first)."""
        if self.amplitude == 0 or self.duty == 0:
            return []
        if self.duty == 1:
            return [self.delay] if t0 < self.delay < t1 else []
        k = max(0, math.floor((t0 - self.delay) / self.period))
        out = []
        while True:
            rise = self.delay + k * self.period
            if rise >= t1:
                return out
            out += [e for e in (rise, rise + self.duty * self.period) if t0 < e < t1]
            k += 1

    def as_symbolic(self):
        from ..symbolic.sources import pulse

        return pulse(self.outputs[0].unit, self.amplitude, self.period, self.duty, self.delay, self.bias)


class Chirp(Block):
    """A linear frequency sweep (Simulink's Chirp Signal): ``y = amplitude sin(2 pi (f0 t + k t^2 / 2))``,
    ``k = (f1 - f0) / t1``: the frequency is ``f0`` at ``t = 0`` and ``f1`` (Hz) at ``t = t1`` (and goes
    on changing after). Output ``y`` (``unit``); no inputs, no states."""

    amplitude = Parameter(1.0, None, doc="amplitude")
    f0 = Parameter(0.1, "Hz", low=0.0, doc="frequency at t = 0")
    f1 = Parameter(1.0, "Hz", low=0.0, doc="frequency at t = t1")
    t1 = Parameter(100.0, "s", low=0.0, low_open=True, doc="time the frequency reaches f1")

    def __init__(self, amplitude=1.0, f0=0.1, f1=1.0, t1=100.0, unit: str | None = None):
        self.amplitude, self.f0, self.f1, self.t1 = amplitude, f0, f1, t1
        self.set_ports(outputs=[Port("y", 1, unit, "frequency sweep")])

    def law(self, t):
        k = (self.f1 - self.f0) / self.t1
        return self.amplitude * math.sin(2.0 * math.pi * (self.f0 * t + 0.5 * k * t * t))

    def compute_outputs(self, t, x, u):
        return ([self.law(t)],)

    def as_symbolic(self):
        from ..symbolic.sources import chirp

        return chirp(self.outputs[0].unit, self.amplitude, self.f0, self.f1, self.t1)
