"""Disturbance sources of the thesis' simulations (chapter 2, 2.5).

* :class:`SinusoidalTorque`  tau_d = [a cos(w t), a sin(w t)]            (2.40)
* :class:`ParametricUncertainty`  Delta_H of (2.41), flattened row-major
  [dH11, dH12, dH21, dH22] = [0.2 sin t, 0.1 cos t, 0.2 sin t, 0.3 cos t]
  (the layout of the ``Delta_H`` input of :func:`blocks.robots.models.differential_drive`)
"""

from __future__ import annotations

from math import cos, sin

from ...core import Block, Parameter, Port, as_vector, check_parameter

__all__ = ["SinusoidalTorque", "ParametricUncertainty"]


class SinusoidalTorque(Block):
    """``tau_d = [amplitude cos(omega t), amplitude sin(omega t)]`` (2.40: 0.1, 2 rad/s)."""

    omega = Parameter(2.0, "rad/s")
    outputs = (Port("tau_d", 2, "N.m", "disturbance torques [left, right] (2.40)", depends_on=()),)

    def __init__(self, amplitude: float = 0.1, omega: float = 2.0, unit: str = "N.m"):
        self.amplitude, self.omega = check_parameter(self, "amplitude", amplitude), check_parameter(self, "omega", omega)
        if unit != "N.m":
            self.set_ports(outputs=[Port("tau_d", 2, unit, "disturbance (2.40)", depends_on=())])

    def compute_outputs(self, t, x, u):
        a, w = self.amplitude, self.omega
        return ([a * cos(w * t), a * sin(w * t)],)


class ParametricUncertainty(Block):
    """Delta_H(t) of (2.41), flattened row-major; ``scale`` multiplies it (0 = nominal).

    Delta_H = [[a11 sin(w t), a12 cos(w t)], [a21 sin(w t), a22 cos(w t)]] with
    (a11, a12, a21, a22) = (0.2, 0.1, 0.2, 0.3) and w = 1 rad/s as printed.
    """

    outputs = (Port("Delta_H", 4, "[1/(kg.m), 1/(kg.m), rad/(kg.m2), rad/(kg.m2)]",
                    "Delta_H [11, 12, 21, 22] (2.41)", depends_on=()),)

    def __init__(self, amplitudes=(0.2, 0.1, 0.2, 0.3), omega: float = 1.0, scale: float = 1.0):
        a = as_vector(check_parameter(self, "amplitudes", amplitudes, shape=None), 4, "ParametricUncertainty: amplitudes")
        scale = check_parameter(self, "scale", scale)
        self.a = [float(v) * scale for v in a]
        self.omega = check_parameter(self, "omega", omega)

    def compute_outputs(self, t, x, u):
        s, c = sin(self.omega * t), cos(self.omega * t)
        a = self.a
        return ([a[0] * s, a[1] * c, a[2] * s, a[3] * c],)
