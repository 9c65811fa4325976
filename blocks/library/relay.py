"""A relay with hysteresis: a hybrid block whose switchings are state events the master locates."""

from __future__ import annotations

from ..core import Block, BlockError, Parameter, Port

__all__ = ["Relay"]


class Relay(Block):
    """``y = on_value`` once ``u`` rises above ``on_point``, ``off_value`` once it falls below ``off_point``
    (``off_point <= on_point``; between them the relay keeps its mode: the hysteresis).

    Input ``u``; output ``y`` (``unit``), which depends on the mode only (no direct feedthrough: a
    loop closed through the relay is no algebraic loop). No continuous states; the mode is the
    block's discrete state, ``initially_on`` at the start. One event indicator, ``u - on_point``
    while off and ``u - off_point`` while on: the master locates its sign change (to 1e-12 s) and
    :meth:`handle_event` switches the mode there. At every communication point the block checks that
    its mode agrees with its input (``input_event``: an input that starts beyond a switching point
    switches it at once, at ``t0``). ``switches`` lists the run's ``(t, on)`` switchings.
    """

    hybrid, n_events, discrete_inputs = True, 1, True
    on_point = Parameter(0.5, None, doc="input above which the relay switches on")
    off_point = Parameter(-0.5, None, doc="input below which the relay switches off")
    on_value = Parameter(1.0, None, doc="output while on")
    off_value = Parameter(0.0, None, doc="output while off")

    def __init__(self, on_point=0.5, off_point=-0.5, on_value=1.0, off_value=0.0, initially_on: bool = False,
                 input_unit: str | None = None, unit: str | None = None):
        self.on_point, self.off_point, self.on_value, self.off_value = on_point, off_point, on_value, off_value
        if self.off_point > self.on_point:
            raise BlockError(f"{self.describe()}: off_point = {off_point!r} exceeds on_point = {on_point!r}")
        if not isinstance(initially_on, bool):
            raise BlockError(f"{self.describe()}: initially_on = {initially_on!r} must be True or False")
        self.initially_on = initially_on
        self.set_ports(inputs=[Port("u", 1, input_unit, "switching input")],
                       outputs=[Port("y", 1, unit, "relay output", depends_on=())])
        self.start(0.0)

    def start(self, t0):
        self.on, self.switches = self.initially_on, []

    def law(self, u, on):
        """The mode after input ``u`` in mode ``on``."""
        return u > self.off_point if on else u >= self.on_point

    def compute_outputs(self, t, x, u):
        return ([self.on_value if self.on else self.off_value],)

    def event_indicators(self, t, x, u):
        return [u[0][0] - (self.off_point if self.on else self.on_point)]

    def input_event(self, u):
        return self.law(u[0][0], self.on) != self.on

    def handle_event(self, t, x, u):
        on = self.law(u[0][0], self.on)
        if on != self.on:
            self.on = on
            self.switches.append((t, on))
        return x
