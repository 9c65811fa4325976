"""Chapter 4's kinematic input disturbance (4.28), written as equations.

Added to the commanded velocities with ``Sum("++", size=2)`` before the follower's
``Unicycle``: that is (4.3), ``dq/dt = J(q)(u + Delta)``.
"""

from __future__ import annotations

import functools
import math

import sympy as sp

from ...core import Parameter, Port, check_parameter
from ...symbolic import Output, SymbolicBlock, SymbolicParameter, SymbolicPlant
from ...units import VELOCITY

__all__ = ["KinematicDisturbance", "input_disturbance", "disturbance_model"]


def input_disturbance(t, amplitude=0.01, frequency=1.0):
    """(4.28): ``Delta = amplitude [sin(f t), cos(f t)]`` (amplitude 0.01, f = 1 rad/s in the thesis)."""
    return [amplitude * math.sin(frequency * t), amplitude * math.cos(frequency * t)]


@functools.cache
def disturbance_model() -> SymbolicPlant:
    """(4.28) as an algebraic model of the time t: Delta = a [sin(f t), cos(f t)]."""
    t, a, f = sp.symbols("t a f", real=True)
    return SymbolicPlant(
        name="kinematic_disturbance",
        description="Kinematic input disturbance of the follower, thesis (4.28)",
        outputs=[Output("Delta", [a * sp.sin(f * t), a * sp.cos(f * t)], ("m/s", "rad/s"),
                        ("delta_v (4.28)", "delta_w (4.28)"))],
        parameters=[SymbolicParameter(a, 0.01, None, description="disturbance amplitude [m/s and rad/s]"),
                    SymbolicParameter(f, 1.0, "rad/s", description="angular frequency")],
        time=t,
    )


class KinematicDisturbance(SymbolicBlock):
    """Input disturbance (4.28) as a source: output ``Delta`` [delta_v, delta_w] (m/s, rad/s),
    ``Delta = amplitude [sin(frequency t), cos(frequency t)]``.

    Continuous and stateless (no inputs, no states), evaluated at every solver stage; add it to the
    commanded U with a Sum.  The equations are :func:`disturbance_model` (parameters ``a``, ``f``);
    the Python path evaluates :func:`input_disturbance` (1.7 us a call against 10.6 us for the
    lambdified model, at every solver stage), tied to the equations by a test."""

    amplitude = Parameter(0.01, None, doc="disturbance amplitude [m/s and rad/s]")
    frequency = Parameter(1.0, "rad/s", doc="angular frequency")

    def __init__(self, amplitude: float = 0.01, frequency: float = 1.0):
        amplitude = check_parameter(self, "amplitude", amplitude)
        frequency = check_parameter(self, "frequency", frequency)
        super().__init__(disturbance_model(), a=amplitude, f=frequency)
        self.amplitude, self.frequency = amplitude, frequency
        self.set_ports(outputs=[Port("Delta", 2, VELOCITY, "input disturbance [delta_v, delta_w]", depends_on=())])

    def compute_outputs(self, t, x, u):
        return (input_disturbance(t, self.amplitude, self.frequency),)
