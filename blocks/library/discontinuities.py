"""Discontinuous and non-smooth static maps: rate limiter, dead zone, quantizer, switch, min/max, abs, sign.

Every block here works element-wise on ports of ``size`` elements, carries whatever unit it is
given (ports without a unit), and keeps its law in one small method (``law``).
"""

from __future__ import annotations

import math

from ..core import Block, BlockError, Parameter, Port, check_parameter

__all__ = ["RateLimiter", "DeadZone", "Quantizer", "Switch", "MinMax", "Abs", "Sign"]


def _size(block, size) -> int:
    return check_parameter(block, "size", size, integer=True, low=1)


class _Elementwise(Block):
    """A static element-wise map ``y_i = law(u_i)``: input ``u``, output ``y`` (both ``size``)."""

    def _ports(self, size, what):
        size = _size(self, size)
        self.set_ports(inputs=[Port("u", size, None, "input")], outputs=[Port("y", size, None, what)])

    def compute_outputs(self, t, x, u):
        law = self.law
        return ([law(v) for v in u[0]],)

    def as_symbolic(self):
        from ..symbolic.library import elementwise

        owner = next(c for c in type(self).__mro__ if "law" in vars(c))  # the class whose law this block runs
        kind = owner.__name__ if owner.__module__ == __name__ else None  # a subclass's own law has no equations
        values = ({"lower": self.lower, "upper": self.upper} if kind == "DeadZone" else
                  {"interval": self.interval} if kind == "Quantizer" else {})
        return elementwise(kind, self.output_port("y").size, **values)


class RateLimiter(Block):
    """The output follows ``u`` with its rate bounded to ``[falling, rising]`` (units of u per s).

    Input ``u``, output ``y`` (``size``). Discrete with ``sample_time`` Ts (Simulink's rate
    limiter at a fixed step): ``y_k = y_{k-1} + clip(u_k - y_{k-1}, falling Ts, rising Ts)``, discrete
    state ``y_{k-1}`` (starts at ``y0``), ``y`` depends on ``u``. Continuous without it: the state
    ``y`` follows ``dy/dt = clip((u - y) / tau, falling, rising)`` (a tracking lag of time constant
    ``tau`` whose slope is limited), ``y`` depends on the state only.
    """

    rising = Parameter(1.0, None, low=0.0, doc="largest rate of rise (units of u per second)")
    falling = Parameter(-1.0, None, high=0.0, doc="largest rate of fall (units of u per second, <= 0)")
    tau = Parameter(1e-3, "s", low=0.0, low_open=True, doc="tracking time constant (continuous form)")

    def __init__(self, rising=1.0, falling=-1.0, sample_time=None, tau=1e-3, y0=0.0, size: int = 1):
        self.rising, self.falling, self.tau = rising, falling, tau
        size = _size(self, size)
        self.y0 = [check_parameter(self, "y0", y0)] * size
        if sample_time is None:
            self.n_states = size
            out = Port("y", size, None, "rate-limited signal", depends_on=())
        else:
            self.sample_time = check_parameter(self, "sample_time", sample_time, unit="s", low=0.0, low_open=True)
            self.n_dstates = size
            out = Port("y", size, None, "rate-limited signal")
        self.set_ports(inputs=[Port("u", size, None, "input")], outputs=[out])

    def law(self, u, y_prev, h):
        """The output after ``h`` seconds from ``y_prev`` towards ``u``."""
        return y_prev + min(max(u - y_prev, self.falling * h), self.rising * h)

    def initial_state(self):
        return list(self.y0)

    def compute_outputs(self, t, x, u):
        if self.sample_time is None:
            return (list(x),)
        return ([self.law(v, p, self.sample_time) for v, p in zip(u[0], x)],)

    def derivatives(self, t, x, u):
        return [min(max((v - p) / self.tau, self.falling), self.rising) for v, p in zip(u[0], x)]

    def update(self, t, xd, u):
        return self.compute_outputs(t, xd, u)[0]

    def as_symbolic(self):
        from ..symbolic.library import rate_limiter

        return rate_limiter(len(self.y0), self.sample_time, self.y0, self.rising, self.falling, self.tau)


class DeadZone(_Elementwise):
    """``y = 0`` on ``[lower, upper]``, ``u - upper`` above it, ``u - lower`` below (Simulink's Dead Zone,
    whose start and end are ``lower`` and ``upper``). Input ``u``, output ``y`` (``size``); no states."""

    lower = Parameter(-0.5, None, doc="start of the dead zone")
    upper = Parameter(0.5, None, doc="end of the dead zone")

    def __init__(self, lower=-0.5, upper=0.5, size: int = 1):
        self.lower, self.upper = lower, upper
        if self.lower > self.upper:
            raise BlockError(f"{self.describe()}: lower = {lower!r} exceeds upper = {upper!r}")
        self._ports(size, "input outside the dead zone")

    def law(self, u):
        return u - self.upper if u > self.upper else u - self.lower if u < self.lower else 0.0


class Quantizer(_Elementwise):
    """``y = q round(u / q)``, halves rounded away from zero (Simulink's Quantizer).

    Input ``u``, output ``y`` (``size``); no states."""

    interval = Parameter(0.5, None, low=0.0, low_open=True, doc="quantization interval q")

    def __init__(self, interval=0.5, size: int = 1):
        self.interval = interval
        self._ports(size, "quantized input")

    def law(self, u):
        v = u / self.interval
        return self.interval * math.copysign(math.floor(abs(v) + 0.5), v)


class Abs(_Elementwise):
    """``y = |u|``. Input ``u``, output ``y`` (``size``); no states."""

    def __init__(self, size: int = 1):
        self._ports(size, "absolute value")

    law = staticmethod(abs)


class Sign(_Elementwise):
    """``y = sign(u)``: -1, 0 or 1. Input ``u``, output ``y`` (``size``); no states."""

    def __init__(self, size: int = 1):
        self._ports(size, "sign of the input")

    @staticmethod
    def law(u):
        return 1.0 if u > 0 else -1.0 if u < 0 else 0.0


CRITERIA = (">=", ">", "!=0")


class Switch(Block):
    """``y = u1`` where the control ``u2`` passes ``criterion`` (``u2 >= threshold``, ``u2 > threshold``
    or ``u2 != 0``), else ``u3`` (Simulink's Switch), element-wise.

    Inputs ``u1``, ``u2`` (the control), ``u3``; output ``y``; all of ``size``; no states."""

    threshold = Parameter(0.0, None, doc="threshold the control input is compared with")

    def __init__(self, threshold=0.0, criterion: str = ">=", size: int = 1):
        if criterion not in CRITERIA:
            raise BlockError(f"{self.describe()}: criterion = {criterion!r} must be one of {CRITERIA}")
        self.threshold, self.criterion = threshold, criterion
        size = _size(self, size)
        self.set_ports(inputs=[Port("u1", size, None, "passed where the control passes"),
                               Port("u2", size, None, "control"),
                               Port("u3", size, None, "passed otherwise")],
                       outputs=[Port("y", size, None, "u1 or u3")])

    def law(self, c):
        """Does control value ``c`` pass the criterion?"""
        if self.criterion == ">=":
            return c >= self.threshold
        return c > self.threshold if self.criterion == ">" else c != 0.0

    def compute_outputs(self, t, x, u):
        return ([a if self.law(c) else b for a, c, b in zip(u[0], u[1], u[2])],)

    def as_symbolic(self):
        from ..symbolic.library import switch

        return switch(self.criterion, self.output_port("y").size, self.threshold)


class MinMax(Block):
    """The element-wise ``"min"`` or ``"max"`` of inputs ``u1 .. un`` (each of ``size``); with one input
    (``n_inputs=1``), of its elements (output of size 1). Output ``y``; no states."""

    def __init__(self, function: str = "min", n_inputs: int = 2, size: int = 1):
        if function not in ("min", "max"):
            raise BlockError(f"{self.describe()}: function = {function!r} must be 'min' or 'max'")
        n = check_parameter(self, "n_inputs", n_inputs, integer=True, low=1)
        size = _size(self, size)
        self.function, self.law = function, (min if function == "min" else max)
        self.set_ports(inputs=[Port(f"u{i + 1}", size, None, f"input {i + 1}") for i in range(n)],
                       outputs=[Port("y", size if n > 1 else 1, None, f"element-wise {function}")])

    def compute_outputs(self, t, x, u):
        if len(u) == 1:
            return ([self.law(u[0])],)
        return ([self.law(vs) for vs in zip(*u)],)

    def as_symbolic(self):
        from ..symbolic.library import minmax

        return minmax(self.function, len(self.inputs), self.inputs[0].size)
