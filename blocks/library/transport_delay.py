"""A transport delay for continuous signals: a history buffer read with linear interpolation."""

from __future__ import annotations

import bisect

from ..core import Block, Parameter, Port, as_vector, check_parameter

__all__ = ["TransportDelay"]


class TransportDelay(Block):
    """``y(t) = u(t - delay)``, and ``initial`` while ``t - delay`` is before the run's start.

    Input ``u``, output ``y`` (``size``, ``unit``). The output depends on past inputs only (no
    direct feedthrough: a loop through the delay is no algebraic loop). No continuous states:
    the input's history is the block's memory, recorded at the start of the run and at the end of
    every accepted integrator step (the hybrid protocol's ``completed_step``, which sees the inputs
    of accepted steps only, never a solver stage's), and read with linear interpolation between
    records (error ~ h² |u''| / 8 for records h apart). SciPy's adaptive solvers take long steps on
    smooth problems: ``max_step`` h adds a record every h seconds from ``t0`` (time events, which
    also cut the solver's steps there). With a ``delay`` shorter than the master step, ``t - delay``
    can lie past the last record: the last value is held there. Records older than needed are
    dropped, so the memory holds about ``delay / dt`` records. (Simulink's Transport Delay;
    ``diagrams.linearize`` refuses it: its linearisation is not rational, use ``control.pade``.)
    """

    hybrid, needs_completed_step, discrete_inputs = True, True, True
    linearizable = False
    delay = Parameter(1.0, "s", low=0.0, low_open=True, doc="time delay")

    def __init__(self, delay=1.0, initial=0.0, size: int = 1, unit: str | None = None, max_step=None):
        self.delay = delay
        self.max_step = None if max_step is None else check_parameter(self, "max_step", max_step, unit="s",
                                                                      low=0.0, low_open=True)
        size = check_parameter(self, "size", size, integer=True, low=1)
        self.initial = list(as_vector(check_parameter(self, "initial", initial, shape=None), size,
                                      f"{self.describe()}: initial"))
        self.set_ports(inputs=[Port("u", size, unit, "delayed input")],
                       outputs=[Port("y", size, unit, "input delayed by `delay`", depends_on=())])
        self.start(0.0)

    def start(self, t0):
        self.t0, self.times, self.values = t0, [], []
        self._k = 1  # the next time event is t0 + k max_step

    def next_event_time(self):
        return None if self.max_step is None else self.t0 + self._k * self.max_step

    def handle_event(self, t, x, u):
        if self.max_step is not None and t >= self.next_event_time() - 1e-12 * max(1.0, abs(t)):
            self._record(t, u)
            self._k = int(round((t - self.t0) / self.max_step)) + 1
        return x

    def law(self, t):
        """The recorded input at time ``t - delay``."""
        times, values = self.times, self.values
        s = t - self.delay
        if not times or s < times[0]:
            return self.initial
        i = bisect.bisect_right(times, s) - 1
        if i >= len(times) - 1:
            return values[-1]
        w = (s - times[i]) / (times[i + 1] - times[i])
        return [a + w * (b - a) for a, b in zip(values[i], values[i + 1])]

    def compute_outputs(self, t, x, u):
        return (self.law(t),)

    def _record(self, t, u):
        times = self.times
        if times and t <= times[-1]:  # a step cut at an event ends where the next begins
            if t == times[-1]:
                self.values[-1] = list(u[0])
            return
        times.append(t)
        self.values.append(list(u[0]))
        old = bisect.bisect_left(times, t - self.delay) - 1  # keep one record before the oldest needed
        if old > 64:
            del times[:old], self.values[:old]

    def input_event(self, u):
        """The inputs at the run's first communication point: the first record."""
        if not self.times:
            self._record(self.t0, u)
        return False

    def completed_step(self, t, x, u):
        self._record(t, u)
        return False
