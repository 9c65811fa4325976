"""Reference trajectories: pose ``q = [x, y, theta]`` and feed-forward velocities ``U = [v, w]``.

Each trajectory is written once as sympy expressions of the time ``t``
(:class:`~blocks.symbolic.SymbolicBlock`s without states or inputs); the model of each
class is built once (``functools.cache``) and its lengths, speeds and phases are run-time
parameters.
"""

from __future__ import annotations

import math
from functools import cache

import sympy as sp

from ..core import Parameter, Port, check_parameter
from ..symbolic import Output, SymbolicBlock, SymbolicParameter, SymbolicPlant
from ..units import ACCELERATION, POSE, VELOCITY

__all__ = ["Circle", "ParametricPath", "Sinusoid", "FigureEight", "path_outputs"]

_INF = math.inf
t = sp.Symbol("t", real=True)


@cache
def circle_model() -> SymbolicPlant:
    """x = cx + r cos(w t + p), y = cy + r sin(w t + p), theta = w t + p + copysign(pi/2, w), U = [r |w|, w]."""
    r, w, p, cx, cy = sp.symbols("radius omega phase cx cy", real=True)
    a = w * t + p
    heading = a + sp.Piecewise((sp.pi / 2, w >= 0), (-sp.pi / 2, True))
    return SymbolicPlant(
        name="circle", description="Constant-speed circle reference (tangent heading)", time=t,
        outputs=[Output("q", [cx + r * sp.cos(a), cy + r * sp.sin(a), heading], unit=("m", "m", "rad")),
                 Output("U", [r * sp.Abs(w), w], unit=("m/s", "rad/s"))],
        parameters=[SymbolicParameter(r, 1.0, "m", 0.0, _INF, "radius"),
                    SymbolicParameter(w, 1.0, "rad/s", description="angular rate (> 0: counter-clockwise)"),
                    SymbolicParameter(p, 0.0, "rad", description="phase at t = 0"),
                    SymbolicParameter(cx, 0.0, "m", description="centre x"),
                    SymbolicParameter(cy, 0.0, "m", description="centre y")])


class Circle(SymbolicBlock):
    """Constant-speed circle: ``x = cx + r cos(w t + p)``, ``y = cy + r sin(w t + p)``.

    The heading is tangent, ``theta = w t + p + pi/2`` (counter-clockwise for
    ``w > 0``; ``- pi/2`` for ``w < 0``), and the feed-forward velocities are
    ``v = r |w|``, ``w``.  Outputs ``q`` (pose), ``U = [v, w]``; no states, no inputs.
    """

    radius = Parameter(1.0, "m", low=0.0, low_open=True)
    outputs = (Port("q", 3, POSE, "reference pose", depends_on=()),
               Port("U", 2, VELOCITY, "feed-forward velocities [v, w]", depends_on=()))

    def __init__(self, radius: float = 1.0, omega: float = 1.0, center=(0.0, 0.0), phase: float = 0.0):
        self.radius, self.omega, self.phase = (check_parameter(self, k, v) for k, v in (
            ("radius", radius), ("omega", omega), ("phase", phase)))
        self.cx, self.cy = (float(c) for c in check_parameter(self, "center", center, size=2))
        super().__init__(circle_model(), radius=self.radius, omega=self.omega, phase=self.phase,
                         cx=self.cx, cy=self.cy)


def path_outputs(px, py) -> list[Output]:
    """Outputs q, U, dU of a planar path ``(x(t), y(t))`` followed at its own speed (``t`` the module's symbol).

    ``theta = atan2(dy, dx)`` (in (-pi, pi]), ``v = sqrt(dx^2 + dy^2)``, ``w = (dx ddy - dy ddx) / v^2``,
    ``dv/dt = (dx ddx + dy ddy) / v``, ``dw/dt = ((dx d3y - dy d3x) v^2 - 2 (dx ddy - dy ddx)(dx ddx + dy ddy)) / v^4``
    (dots: time derivatives, taken by sympy).
    """
    dx, dy = sp.diff(px, t), sp.diff(py, t)
    ddx, ddy = sp.diff(dx, t), sp.diff(dy, t)
    d3x, d3y = sp.diff(ddx, t), sp.diff(ddy, t)
    v2 = dx * dx + dy * dy
    v = sp.sqrt(v2)
    cross, dot = dx * ddy - dy * ddx, dx * ddx + dy * ddy
    dw = ((dx * d3y - dy * d3x) * v2 - 2 * cross * dot) / (v2 * v2)
    return [Output("q", [px, py, sp.atan2(dy, dx)], unit=("m", "m", "rad")),
            Output("U", [v, cross / v2], unit=("m/s", "rad/s")),
            Output("dU", [dot / v, dw], unit=("m/s2", "rad/s2"))]


class ParametricPath(SymbolicBlock):
    """A planar path ``(x(t), y(t))`` followed at its own speed, as a leader reference.

    Subclasses build a model whose outputs are :func:`path_outputs` of their ``x(t), y(t)``.
    Outputs: ``q = [x, y, theta]`` with ``theta = atan2(dy, dx)`` (in (-pi, pi]),
    ``U = [v, w]`` with ``v = sqrt(dx^2 + dy^2)``, ``w = (dx ddy - dy ddx) / v^2``, and
    ``dU = [dv/dt, dw/dt]``, the derivatives a controller's feed-forward needs.  A path
    that stops (v = 0) has no heading: the Python path raises ValueError naming the time.
    """

    outputs = (Port("q", 3, POSE, "reference pose", depends_on=()),
               Port("U", 2, VELOCITY, "feed-forward velocities [v, w]", depends_on=()),
               Port("dU", 2, ACCELERATION, "derivatives of the feed-forward velocities", depends_on=()))

    def compute_outputs(self, t, x, u):
        try:
            return super().compute_outputs(t, x, u)
        except ZeroDivisionError:
            raise ValueError(f"{self.describe()}: the path stops at t = {t:g} s (no heading)") from None


@cache
def sinusoid_model() -> SymbolicPlant:
    """(2.42): x = x0 + vx t, y = amplitude sin(omega t)."""
    x0, vx, a, w = sp.symbols("x_start vx amplitude omega", real=True)  # x0 is SymbolicBlock's state start
    return SymbolicPlant(
        name="sinusoid", description="Sinusoidal leader path, thesis (2.42)", time=t,
        outputs=path_outputs(x0 + vx * t, a * sp.sin(w * t)),
        parameters=[SymbolicParameter(x0, -6.0, "m", description="x at t = 0"),
                    SymbolicParameter(vx, 2.0, "m/s", 0.0, _INF, "speed along x"),
                    SymbolicParameter(a, 2.0, "m", description="amplitude in y"),
                    SymbolicParameter(w, 1.0, "rad/s", description="angular frequency")])


class Sinusoid(ParametricPath):
    """The sinusoid of (2.42): ``x = x0 + vx t``, ``y = amplitude sin(omega t)`` (see :class:`ParametricPath`)."""

    vx = Parameter(2.0, "m/s", low=0.0, low_open=True)

    def __init__(self, x0: float = -6.0, vx: float = 2.0, amplitude: float = 2.0, omega: float = 1.0):
        self.x0_path, self.vx, self.a, self.w = (check_parameter(self, k, v) for k, v in (
            ("x0", x0), ("vx", vx), ("amplitude", amplitude), ("omega", omega)))
        super().__init__(sinusoid_model(), x_start=self.x0_path, vx=self.vx, amplitude=self.a, omega=self.w)


@cache
def figure_eight_model() -> SymbolicPlant:
    """(4.26): x = a sin(w t), y = b sin(2 w t), w = 2 pi / period."""
    a, b, period = sp.symbols("a b period", real=True)
    w = 2 * sp.pi / period
    return SymbolicPlant(
        name="figure_eight", description="Figure-eight leader path, thesis (4.26)", time=t,
        outputs=path_outputs(a * sp.sin(w * t), b * sp.sin(2 * w * t)),
        parameters=[SymbolicParameter(a, 1.5, "m", description="amplitude in x"),
                    SymbolicParameter(b, 0.5, "m", description="amplitude in y"),
                    SymbolicParameter(period, 50.0, "s", 0.0, _INF, "period of one figure eight")])


class FigureEight(ParametricPath):
    """The figure-eight of (4.26): ``x = a sin(w t)``, ``y = b sin(2 w t)``, ``w = 2 pi / period``."""

    period = Parameter(50.0, "s", low=0.0, low_open=True)

    def __init__(self, a: float = 1.5, b: float = 0.5, period: float = 50.0):
        self.a, self.b, self.period = (check_parameter(self, k, v) for k, v in (("a", a), ("b", b), ("period", period)))
        self.w = 2.0 * math.pi / self.period
        super().__init__(figure_eight_model(), a=self.a, b=self.b, period=self.period)
