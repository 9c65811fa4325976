"""Reference trajectories: pose ``q = [x, y, theta]`` and feed-forward velocities ``U = [v, w]``."""

from __future__ import annotations

import math
from math import cos, sin

from ..core import Block, Parameter, Port, check_parameter
from ..units import ACCELERATION, POSE, VELOCITY

__all__ = ["Circle", "ParametricPath", "Sinusoid", "FigureEight"]


class Circle(Block):
    """Constant-speed circle: ``x = cx + r cos(w t + p)``, ``y = cy + r sin(w t + p)``.

    The heading is tangent, ``theta = w t + p + pi/2`` (counter-clockwise for
    ``w > 0``), and the feed-forward velocities are ``v = r w``, ``w``.
    """

    radius = Parameter(1.0, "m", low=0.0, low_open=True)
    outputs = (Port("q", 3, POSE, "reference pose", depends_on=()),
               Port("U", 2, VELOCITY, "feed-forward velocities [v, w]", depends_on=()))

    def __init__(self, radius: float = 1.0, omega: float = 1.0, center=(0.0, 0.0), phase: float = 0.0):
        self.radius, self.omega, self.phase = (check_parameter(self, k, v) for k, v in (
            ("radius", radius), ("omega", omega), ("phase", phase)))
        self.cx, self.cy = (float(c) for c in check_parameter(self, "center", center, size=2))
        self._U = [self.radius * abs(self.omega), self.omega]

    def compute_outputs(self, t, x, u):
        a = self.omega * t + self.phase
        r = self.radius
        th = a + math.copysign(math.pi / 2, self.omega)
        return [self.cx + r * cos(a), self.cy + r * sin(a), th], self._U


class ParametricPath(Block):
    """A planar path ``(x(t), y(t))`` followed at its own speed, as a leader reference.

    Subclasses give ``path(t)`` = (x, y, dx, dy, ddx, ddy, dddx, dddy) (time
    derivatives). Outputs: ``q = [x, y, theta]`` with ``theta = atan2(dy, dx)``
    (wrapped to (-pi, pi]), ``U = [v, w]`` with ``v = sqrt(dx^2 + dy^2)``,
    ``w = (dx ddy - dy ddx) / v^2``, and ``dU = [dv/dt, dw/dt]``, the derivatives
    a controller's feed-forward needs.
    """

    outputs = (Port("q", 3, POSE, "reference pose", depends_on=()),
               Port("U", 2, VELOCITY, "feed-forward velocities [v, w]", depends_on=()),
               Port("dU", 2, ACCELERATION, "derivatives of the feed-forward velocities", depends_on=()))

    def path(self, t):
        raise NotImplementedError

    def compute_outputs(self, t, x, u):
        px, py, dx, dy, ddx, ddy, d3x, d3y = self.path(t)
        v2 = dx * dx + dy * dy
        if v2 == 0.0:
            raise ValueError(f"{self.describe()}: the path stops at t = {t:g} s (no heading)")
        v = math.sqrt(v2)
        cross, dot = dx * ddy - dy * ddx, dx * ddx + dy * ddy
        dw = ((dx * d3y - dy * d3x) * v2 - 2.0 * cross * dot) / (v2 * v2)
        return [px, py, math.atan2(dy, dx)], [v, cross / v2], [dot / v, dw]


class Sinusoid(ParametricPath):
    """The sinusoid of (2.42): ``x = x0 + vx t``, ``y = amplitude sin(omega t)``."""

    vx = Parameter(2.0, "m/s", low=0.0, low_open=True)

    def __init__(self, x0: float = -6.0, vx: float = 2.0, amplitude: float = 2.0, omega: float = 1.0):
        self.x0, self.vx, self.a, self.w = (check_parameter(self, k, v) for k, v in (
            ("x0", x0), ("vx", vx), ("amplitude", amplitude), ("omega", omega)))

    def path(self, t):
        a, w = self.a, self.w
        s, c = sin(w * t), cos(w * t)
        return (self.x0 + self.vx * t, a * s, self.vx, a * w * c, 0.0, -a * w * w * s, 0.0, -a * w ** 3 * c)


class FigureEight(ParametricPath):
    """The figure-eight of (4.26): ``x = a sin(w t)``, ``y = b sin(2 w t)``, ``w = 2 pi / period``."""

    period = Parameter(50.0, "s", low=0.0, low_open=True)

    def __init__(self, a: float = 1.5, b: float = 0.5, period: float = 50.0):
        self.a, self.b, self.period = (check_parameter(self, k, v) for k, v in (("a", a), ("b", b), ("period", period)))
        self.w = 2.0 * math.pi / self.period

    def path(self, t):
        a, b, w = self.a, self.b, self.w
        s1, c1, s2, c2 = sin(w * t), cos(w * t), sin(2 * w * t), cos(2 * w * t)
        return (a * s1, b * s2, a * w * c1, 2 * b * w * c2, -a * w * w * s1, -4 * b * w * w * s2,
                -a * w ** 3 * c1, -8 * b * w ** 3 * c2)
