"""The leader of chapter 3's formation (section 3.4), written as equations."""

from __future__ import annotations

import functools

import numpy as np
import sympy as sp

from ...core import Port, check_parameter
from ...symbolic import Output, SymbolicBlock, SymbolicParameter, SymbolicPlant
from .equations import declared_ports

__all__ = ["Leader", "leader_model"]


@functools.cache
def leader_model() -> SymbolicPlant:
    """Section 3.4's leader as an algebraic model of the time t (parameters z0x, z0y, vx, ay, w)::

        z = [z0x + vx t, z0y + ay sin(w t) / w],  v = [vx, ay cos(w t)],  u = [0, -ay w sin(w t)]
    """
    t = sp.Symbol("t", real=True)
    z0x, z0y, vx, ay, w = sp.symbols("z0x z0y vx ay w", real=True)
    s, c = sp.sin(w * t), sp.cos(w * t)
    return SymbolicPlant(
        name="leader", description="leader motion of chapter 3, section 3.4", time=t,
        outputs=[Output("z", [z0x + vx * t, z0y + ay * s / w], unit="m"),
                 Output("v", [vx + 0 * t, ay * c], unit="m/s"),
                 Output("u", [0 * t, -ay * w * s], unit="m/s2")],
        parameters=[SymbolicParameter(z0x, 0.25, "m", description="initial x"),
                    SymbolicParameter(z0y, 0.0, "m", description="initial y"),
                    SymbolicParameter(vx, 0.25, "m/s", description="forward speed"),
                    SymbolicParameter(ay, 0.05, "m/s", description="amplitude of v_y"),
                    SymbolicParameter(w, 0.25 * np.pi, "rad/s", description="angular frequency of v_y")])


class Leader(SymbolicBlock):
    """Leader motion of section 3.4: ``v_x = vx``, ``v_y = ay cos(w t)``, from ``z0``.

    ``z = z0 + [vx t, ay sin(w t) / w]``, ``u = [0, -ay w sin(w t)]``.
    Outputs ``z``, ``v``, ``u`` (2 each). Defaults: vx = 0.25 m/s, ay = 0.05 m/s,
    w = 0.25 pi rad/s, z0 = (0.25, 0). Equations: :func:`leader_model`.
    """

    def __init__(self, z0=(0.25, 0.0), vx: float = 0.25, ay: float = 0.05, w: float = 0.25 * np.pi):
        self.z0 = check_parameter(self, "z0", z0, size=2)
        self.vx, self.ay, self.w = (check_parameter(self, k, v) for k, v in (("vx", vx), ("ay", ay), ("w", w)))
        super().__init__(leader_model(), z0x=self.z0[0], z0y=self.z0[1], vx=self.vx, ay=self.ay, w=self.w)
        declared_ports(self, [], [Port("z", 2, "m", depends_on=()), Port("v", 2, "m/s", depends_on=()),
                                  Port("u", 2, "m/s2", depends_on=())])
