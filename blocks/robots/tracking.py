"""Kinematic tracking laws: reference pose and velocities in, body velocities out."""

from __future__ import annotations

from math import cos, sin

from ..core import Block, Parameter, Port, check_parameter
from ..units import POSE, VELOCITY

__all__ = ["TrackingLaw"]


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

    def compute_outputs(self, t, x, u):
        (xr, yr, thr), (vr, wr), (xq, yq, th) = u
        c, s = cos(th), sin(th)
        dx, dy = xr - xq, yr - yq
        ex, ey, eth = c * dx + s * dy, -s * dx + c * dy, thr - th
        return ([vr * cos(eth) + self.kx * ex, wr + vr * (self.ky * ey + self.kth * sin(eth))],)
