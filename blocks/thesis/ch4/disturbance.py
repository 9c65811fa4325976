"""Chapter 4's kinematic input disturbance (4.28).

Added to the commanded velocities with ``Sum("++", size=2)`` before the follower's
``Unicycle``: that is (4.3), ``dq/dt = J(q)(u + Delta)``.
"""

from __future__ import annotations

import math

from ...core import Block, Parameter, Port
from ...units import VELOCITY

__all__ = ["KinematicDisturbance", "input_disturbance"]


def input_disturbance(t, amplitude=0.01, frequency=1.0):
    """(4.28): ``Delta = amplitude [sin(f t), cos(f t)]`` (amplitude 0.01, f = 1 rad/s in the thesis)."""
    return [amplitude * math.sin(frequency * t), amplitude * math.cos(frequency * t)]


class KinematicDisturbance(Block):
    """Input disturbance (4.28) as a source: output ``Delta`` [delta_v, delta_w] (m/s, rad/s).

    Continuous and stateless, evaluated at every solver stage; add it to the commanded U with a Sum."""

    amplitude = Parameter(0.01, None, doc="disturbance amplitude [m/s and rad/s]")
    frequency = Parameter(1.0, "rad/s", doc="angular frequency")
    outputs = (Port("Delta", 2, VELOCITY, "input disturbance [delta_v, delta_w]", depends_on=()),)

    def __init__(self, amplitude: float = 0.01, frequency: float = 1.0):
        self.amplitude, self.frequency = float(amplitude), float(frequency)

    def compute_outputs(self, t, x, u):
        return (input_disturbance(t, self.amplitude, self.frequency),)
