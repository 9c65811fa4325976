"""Kinematic tracking laws: reference pose and velocities in, body velocities out."""

from __future__ import annotations

from functools import cache
from math import cos, sin

import sympy as sp

from ..core import Block, Parameter, Port, check_parameter
from ..units import POSE, VELOCITY

__all__ = ["TrackingLaw", "tracking_model"]


@cache
def tracking_model():
    """Kanayama's law as equations (what the C backend fuses; ``TrackingLaw`` is its fast copy)."""
    from ..symbolic import Input, Output, SymbolicParameter, SymbolicPlant

    xr, yr, thr, vr, wr, x, y, th = sp.symbols("x_r y_r theta_r v_r w_r x y theta", real=True)
    kx, ky, kth = sp.symbols("kx ky kth", real=True)
    c, s = sp.cos(th), sp.sin(th)
    ex, ey, eth = c * (xr - x) + s * (yr - y), -s * (xr - x) + c * (yr - y), thr - th
    return SymbolicPlant(
        "tracking", "Kanayama's tracking law",
        inputs=[Input("q_r", [xr, yr, thr], unit=("m", "m", "rad"), description="reference pose"),
                Input("U_r", [vr, wr], unit=("m/s", "rad/s"), description="reference velocities [v_r, w_r]"),
                Input("q", [x, y, th], unit=("m", "m", "rad"), description="robot pose")],
        outputs=[Output("U", [vr * sp.cos(eth) + kx * ex, wr + vr * (ky * ey + kth * sp.sin(eth))],
                        unit=("m/s", "rad/s"), description="commanded velocities [v, w]")],
        parameters=[SymbolicParameter(kx, 2.0, "1/s", 0.0), SymbolicParameter(ky, 5.0, "1/m2", 0.0),
                    SymbolicParameter(kth, 2.0, "1/m", 0.0)])


class TrackingLaw(Block):
    """Kanayama's tracking law on the error in the robot frame.

    ``e = R(theta)(q_r - q)``; ``v = v_r cos(e_th) + kx e_x``;
    ``w = w_r + v_r (ky e_y + kth sin(e_th))``.
    """

    kx = Parameter(2.0, "1/s", low=0.0)
    ky = Parameter(5.0, "1/m2", low=0.0)
    kth = Parameter(2.0, "1/m", low=0.0)
    inputs = (Port("q_r", 3, POSE, "reference pose"),
              Port("U_r", 2, VELOCITY, "reference velocities [v_r, w_r]"),
              Port("q", 3, POSE, "robot pose"))
    outputs = (Port("U", 2, VELOCITY, "commanded velocities [v, w]"),)

    def __init__(self, kx: float = 2.0, ky: float = 5.0, kth: float = 2.0):
        self.kx, self.ky, self.kth = (check_parameter(self, k, v) for k, v in (("kx", kx), ("ky", ky), ("kth", kth)))

    def as_symbolic(self):
        from ..symbolic import SymbolicBlock

        return SymbolicBlock(tracking_model(), kx=self.kx, ky=self.ky, kth=self.kth)

    def compute_outputs(self, t, x, u):
        (xr, yr, thr), (vr, wr), (xq, yq, th) = u
        c, s = cos(th), sin(th)
        dx, dy = xr - xq, yr - yq
        ex, ey, eth = c * dx + s * dy, -s * dx + c * dy, thr - th
        return ([vr * cos(eth) + self.kx * ex, wr + vr * (self.ky * ey + self.kth * sin(eth))],)
