"""PID controller, continuous or discrete, with derivative filter, output limits, anti-windup and
setpoint weighting."""

from __future__ import annotations

import math

from ..core import Block, BlockError, Parameter, Port, check_parameter

__all__ = ["PID"]

ANTI_WINDUP = ("none", "back-calculation", "clamping")
METHODS = ("forward", "backward", "tustin")


class PID(Block):
    """``u = sat(kp (b r - y) + I + D)``, ``I = ki ∫(r - y)``, ``D = kd s / (tf s + 1) (c r - y)``.

    Inputs ``r`` (setpoint) and ``y`` (measurement), in ``input_unit``; output ``u`` (the limited
    command, ``output_unit``), which depends directly on ``r`` and ``y`` unless ``kp = kd = 0``.

    States (continuous without ``sample_time``, discrete with it): ``[I]`` the integral part
    (in output units), then ``[w]`` the derivative filter's low-passed ``c r - y`` where ``kd > 0``
    (then ``D = kd (c r - y - w) / tf``). Discrete: the two integrators ``1/s`` are replaced by
    ``Ts/(z-1)`` (``method="forward"``), ``Ts z/(z-1)`` (``"backward"``) or
    ``Ts/2 (z+1)/(z-1)`` (``"tustin"``), as Simulink's discrete PID does.

    Limits ``u_min``/``u_max`` (``None`` for none). Anti-windup: ``"back-calculation"`` adds
    ``kb (sat(v) - v)`` to the integrator's input (``kb`` = 1/Tt); ``"clamping"`` stops the
    integrator while the output is saturated and the error pushes further into the limit
    (conditional integration). :meth:`reset` sets the initial states for a bumpless start from
    a given command.
    """

    kp = Parameter(1.0, None, doc="proportional gain")
    ki = Parameter(0.0, None, doc="integral gain (1/s times kp's unit)")
    kd = Parameter(0.0, None, doc="derivative gain (s times kp's unit)")
    tf = Parameter(0.01, "s", low=0.0, low_open=True, doc="derivative filter time constant")
    b = Parameter(1.0, None, doc="setpoint weight of the proportional part")
    c = Parameter(1.0, None, doc="setpoint weight of the derivative part")
    kb = Parameter(1.0, "1/s", low=0.0, doc="back-calculation gain 1/Tt")

    def __init__(self, kp=1.0, ki=0.0, kd=0.0, tf=0.01, *, b=1.0, c=1.0, u_min=None, u_max=None,
                 anti_windup="none", kb=1.0, sample_time=None, method="forward",
                 input_unit: str | None = None, output_unit: str | None = None):
        self.kp, self.ki, self.kd, self.tf, self.b, self.c, self.kb = kp, ki, kd, tf, b, c, kb
        self.u_min = -math.inf if u_min is None else check_parameter(self, "u_min", u_min)
        self.u_max = math.inf if u_max is None else check_parameter(self, "u_max", u_max)
        if self.u_min > self.u_max:
            raise BlockError(f"{self.describe()}: u_min = {u_min!r} exceeds u_max = {u_max!r}")
        if anti_windup not in ANTI_WINDUP:
            raise BlockError(f"{self.describe()}: anti_windup = {anti_windup!r} must be one of {ANTI_WINDUP}")
        if method not in METHODS:
            raise BlockError(f"{self.describe()}: method = {method!r} must be one of {METHODS}")
        self.anti_windup, self.method = anti_windup, method
        n = 2 if self.kd else 1
        if sample_time is None:
            self.n_states = n
        else:
            self.sample_time = check_parameter(self, "sample_time", sample_time, unit="s", low=0.0, low_open=True)
            self.n_dstates = n
        self.x0 = [0.0] * n
        feed = None if (self.kp or self.kd or (self._direct() and self.ki)) else ()
        self.set_ports(inputs=[Port("r", 1, input_unit, "setpoint"), Port("y", 1, input_unit, "measurement")],
                       outputs=[Port("u", 1, output_unit, "command (limited)", depends_on=feed)])

    # -- the law ----------------------------------------------------------------------------
    def law(self, r, y, i, w, di_int, dw_int):
        """``(u, v, e_i, w_out, wd)``: the limited and unlimited command, the integrator's input
        (``ki e`` plus the anti-windup term), the derivative filter's output and input ``c r - y``,
        given the integral ``i`` and filter state ``w``. ``di_int``/``dw_int`` are the discrete
        integrators' direct terms (0 for forward Euler and the continuous form): each integrator's
        output is its state plus ``d_int`` times its input (the back-calculation term enters the
        integral's update only, not its direct term)."""
        e = r - y
        ei = self.ki * e
        wd = self.c * r - y
        if self.kd:
            a = dw_int / self.tf
            w = (w + a * wd) / (1.0 + a)  # the filter's output with its direct term solved
            d = self.kd * (wd - w) / self.tf
        else:
            d = 0.0
        v = self.kp * (self.b * r - y) + i + di_int * ei + d
        u = min(max(v, self.u_min), self.u_max)
        if self.anti_windup == "clamping" and u != v and ei * (v - u) > 0:
            ei = 0.0
            v = self.kp * (self.b * r - y) + i + d
            u = min(max(v, self.u_min), self.u_max)
        elif self.anti_windup == "back-calculation":
            ei += self.kb * (u - v)
        return u, v, ei, w, wd

    def _direct(self):
        """The discrete integrators' direct terms (Ts times 0, 1 or 1/2)."""
        if self.sample_time is None:
            return 0.0
        return {"forward": 0.0, "backward": 1.0, "tustin": 0.5}[self.method] * self.sample_time

    # -- the contract ---------------------------------------------------------------------
    def initial_state(self):
        return list(self.x0)

    def reset(self, u=0.0, r=0.0, y=0.0):
        """Initial states for a bumpless start: the command is ``u`` at ``t0`` for setpoint ``r`` and
        measurement ``y`` (the derivative filter at rest, the integral part takes the rest)."""
        u = check_parameter(self, "u", u)
        r, y = check_parameter(self, "r", r), check_parameter(self, "y", y)
        if not self.u_min <= u <= self.u_max:
            raise BlockError(f"{self.describe()}: reset to u = {u!r} outside the limits "
                             f"[{self.u_min:g}, {self.u_max:g}]")
        i = u - self.kp * (self.b * r - y) - self._direct() * self.ki * (r - y)
        self.x0 = [i, self.c * r - y] if self.kd else [i]
        return self

    def compute_outputs(self, t, x, u):
        if u is None:  # kp = kd = 0 and no direct integral term: the integral state alone
            i = x[0]
            return ([min(max(i, self.u_min), self.u_max)],)
        h = self._direct()
        return ([self.law(u[0][0], u[1][0], x[0], x[1] if self.kd else 0.0, h, h)[0]],)

    def derivatives(self, t, x, u):
        _, _, ei, _, wd = self.law(u[0][0], u[1][0], x[0], x[1] if self.kd else 0.0, 0.0, 0.0)
        return [ei, (wd - x[1]) / self.tf] if self.kd else [ei]

    def update(self, t, xd, u):
        h, ts = self._direct(), self.sample_time
        _, _, ei, w, wd = self.law(u[0][0], u[1][0], xd[0], xd[1] if self.kd else 0.0, h, h)
        i_next = xd[0] + ts * ei
        if not self.kd:
            return [i_next]
        return [i_next, xd[1] + ts * (wd - w) / self.tf]

    def as_symbolic(self):
        """Its equations (:func:`blocks.symbolic.dynamic.pid`: the law in the same order of operations)."""
        from ..symbolic.dynamic import pid

        return pid(self)
