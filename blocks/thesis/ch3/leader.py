"""The leader of chapter 3's formation (section 3.4)."""

from __future__ import annotations

import numpy as np

from ...core import Block, Port, check_parameter

__all__ = ["Leader"]


class Leader(Block):
    """Leader motion of section 3.4: ``v_x = vx``, ``v_y = ay cos(w t)``, from ``z0``.

    ``z = z0 + [vx t, ay sin(w t) / w]``, ``u = [0, -ay w sin(w t)]``.
    Outputs ``z``, ``v``, ``u`` (2 each). Defaults: vx = 0.25 m/s, ay = 0.05 m/s,
    w = 0.25 pi rad/s, z0 = (0.25, 0).
    """

    outputs = (Port("z", 2, "m", depends_on=()), Port("v", 2, "m/s", depends_on=()),
               Port("u", 2, "m/s2", depends_on=()))

    def __init__(self, z0=(0.25, 0.0), vx: float = 0.25, ay: float = 0.05, w: float = 0.25 * np.pi):
        self.z0 = check_parameter(self, "z0", z0, size=2)
        self.vx, self.ay, self.w = (check_parameter(self, k, v) for k, v in (("vx", vx), ("ay", ay), ("w", w)))

    def compute_outputs(self, t, x, u):
        s, c = np.sin(self.w * t), np.cos(self.w * t)
        return ([self.z0[0] + self.vx * t, self.z0[1] + self.ay * s / self.w],
                [self.vx, self.ay * c], [0.0, -self.ay * self.w * s])
