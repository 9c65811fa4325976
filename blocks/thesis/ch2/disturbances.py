"""Disturbance sources of the thesis' simulations (chapter 2, 2.5).

* :class:`SinusoidalTorque`  tau_d = [a cos(w t), a sin(w t)]            (2.40)
* :class:`ParametricUncertainty`  Delta_H of (2.41), flattened row-major
  [dH11, dH12, dH21, dH22] = [0.2 sin t, 0.1 cos t, 0.2 sin t, 0.3 cos t]
  (the layout of the ``Delta_H`` input of :func:`blocks.robots.models.differential_drive`)
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from ...core import Parameter, Port, as_vector, check_parameter
from ...symbolic import Output, SymbolicBlock, SymbolicParameter, SymbolicPlant

__all__ = ["SinusoidalTorque", "ParametricUncertainty"]

t = sp.Symbol("t", real=True)


@cache
def sinusoidal_torque_model() -> SymbolicPlant:
    """(2.40): tau_d = [a cos(w t), a sin(w t)]."""
    a, w = sp.symbols("amplitude omega", real=True)
    return SymbolicPlant(
        name="sinusoidal_torque", description="Disturbance torque, thesis (2.40)", time=t,
        outputs=[Output("tau_d", [a * sp.cos(w * t), a * sp.sin(w * t)], unit="N.m")],
        parameters=[SymbolicParameter(a, 0.1, None, description="amplitude (unit of the port)"),
                    SymbolicParameter(w, 2.0, "rad/s", description="angular frequency")])


class SinusoidalTorque(SymbolicBlock):
    """``tau_d = [amplitude cos(omega t), amplitude sin(omega t)]`` (2.40: 0.1, 2 rad/s).

    Output ``tau_d`` (2); no states, no inputs.  ``unit`` relabels the output (the
    acceleration reading of (2.30) feeds it to dU/dt).
    """

    omega = Parameter(2.0, "rad/s")
    outputs = (Port("tau_d", 2, "N.m", "disturbance torques [left, right] (2.40)", depends_on=()),)

    def __init__(self, amplitude: float = 0.1, omega: float = 2.0, unit: str = "N.m"):
        self.amplitude, self.omega = check_parameter(self, "amplitude", amplitude), check_parameter(self, "omega", omega)
        super().__init__(sinusoidal_torque_model(), amplitude=self.amplitude, omega=self.omega)
        if unit != "N.m":
            self.set_ports(outputs=[Port("tau_d", 2, unit, "disturbance (2.40)", depends_on=())])


@cache
def parametric_uncertainty_model() -> SymbolicPlant:
    """(2.41): Delta_H = [[a11 sin(w t), a12 cos(w t)], [a21 sin(w t), a22 cos(w t)]], flattened row-major."""
    a = sp.symbols("a11 a12 a21 a22", real=True)
    w = sp.Symbol("omega", real=True)
    s, c = sp.sin(w * t), sp.cos(w * t)
    units = ("1/(kg.m)", "1/(kg.m)", "rad/(kg.m2)", "rad/(kg.m2)")
    return SymbolicPlant(
        name="parametric_uncertainty", description="Parametric uncertainty Delta_H(t), thesis (2.41)", time=t,
        outputs=[Output("Delta_H", [a[0] * s, a[1] * c, a[2] * s, a[3] * c], unit=units)],
        parameters=[*(SymbolicParameter(ai, v, u, description=f"amplitude of Delta_H[{ai.name[1]},{ai.name[2]}] "
                                                               "(times scale)")
                      for ai, v, u in zip(a, (0.2, 0.1, 0.2, 0.3), units)),
                    SymbolicParameter(w, 1.0, "rad/s", description="angular frequency")])


class ParametricUncertainty(SymbolicBlock):
    """Delta_H(t) of (2.41), flattened row-major; ``scale`` multiplies it (0 = nominal).

    Delta_H = [[a11 sin(w t), a12 cos(w t)], [a21 sin(w t), a22 cos(w t)]] with
    (a11, a12, a21, a22) = (0.2, 0.1, 0.2, 0.3) and w = 1 rad/s as printed.  Output
    ``Delta_H`` (4); no states, no inputs.  The model's amplitudes are ``scale`` times
    the given ones.
    """

    outputs = (Port("Delta_H", 4, "[1/(kg.m), 1/(kg.m), rad/(kg.m2), rad/(kg.m2)]",
                    "Delta_H [11, 12, 21, 22] (2.41)", depends_on=()),)

    def __init__(self, amplitudes=(0.2, 0.1, 0.2, 0.3), omega: float = 1.0, scale: float = 1.0):
        a = as_vector(check_parameter(self, "amplitudes", amplitudes, shape=None), 4, "ParametricUncertainty: amplitudes")
        scale = check_parameter(self, "scale", scale)
        self.a = [float(v) * scale for v in a]
        self.omega = check_parameter(self, "omega", omega)
        super().__init__(parametric_uncertainty_model(), omega=self.omega,
                         **dict(zip(("a11", "a12", "a21", "a22"), self.a)))
