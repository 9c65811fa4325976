"""Robot plants."""

from __future__ import annotations

from functools import cache
from math import cos, sin

from ..core import Block, Parameter, Port, as_vector, check_parameter
from ..units import POSE, VELOCITY

__all__ = ["Unicycle"]


@cache
def _model():
    from .models import unicycle

    return unicycle(velocity_port=True)


class Unicycle(Block):
    """Unicycle kinematics with look-ahead distance ``d`` (2.2); ``d = 0`` gives (4.2).

    ``dx/dt = v cos(theta) - d w sin(theta)``, ``dy/dt = v sin(theta) + d w cos(theta)``,
    ``dtheta/dt = w``; the output is the pose ``q = [x, y, theta]``. A fast Python copy of
    :func:`blocks.robots.models.unicycle` (tied to it by ``tests/blocks/robots/test_fast_copies.py``),
    which is what the C backend fuses (:meth:`as_symbolic`).
    """

    d = Parameter(0.0, "m", low=0.0)
    inputs = (Port("U", 2, VELOCITY, "body velocities [v, w]"),)
    outputs = (Port("q", 3, POSE, "pose", depends_on=()),)
    n_states = 3
    outputs_are_states = True

    def __init__(self, q0=(0.0, 0.0, 0.0), d: float = 0.0):
        self.d = check_parameter(self, "d", d)
        self.q0 = as_vector(check_parameter(self, "q0", q0, shape=None), 3, "Unicycle: q0")

    def initial_state(self):
        return self.q0.copy()

    def as_symbolic(self):
        from ..symbolic import SymbolicBlock

        return SymbolicBlock(_model(), x0=self.q0, d=self.d)

    def derivatives(self, t, x, u):
        v, w = u[0]
        th = x[2]
        c, s = cos(th), sin(th)
        d = self.d
        return [v * c - d * w * s, v * s + d * w * c, w]
