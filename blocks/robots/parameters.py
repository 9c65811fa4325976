"""The numeric parameters of a differential-drive robot: :class:`RobotParameters`, the one numeric parameter
set of (2.3)/(3.2) (chapter 2's as well, with its own values) and the one place its physical check
``I - m d^2 > 0`` is made in numpy. The physics itself is written once, as sympy equations
(:mod:`blocks.robots.models`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..checks import format_value as _fmt

__all__ = ["RobotParameters"]


@dataclass(frozen=True)
class RobotParameters:
    """Parameters of a differential-drive robot (2.3)/(3.2); defaults are section 3.4's values.

    ``d`` head offset [m], ``R`` half width [m], ``r`` wheel radius [m],
    ``m`` mass [kg], ``I`` inertia [kg m^2] (printed ``1.7^{-4}``: 1.7e-4).
    """

    d: float = 0.04
    R: float = 0.0265
    r: float = 0.02
    m: float = 0.032
    I: float = 1.7e-4

    def __post_init__(self) -> None:
        for name in ("d", "R", "r", "m", "I"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"RobotParameters.{name} must be finite and > 0, got {_fmt(v)}")
        if self.I - self.m * self.d**2 <= 0:
            raise ValueError(
                f"RobotParameters: I - m d^2 = {_fmt(self.I - self.m * self.d**2)} must be > 0 "
                f"(I = {_fmt(self.I)}, m = {_fmt(self.m)}, d = {_fmt(self.d)}); M(q) is singular otherwise"
            )

    @property
    def reduced_inertia(self) -> float:
        """``I - m d^2``, the (2,2) entry of ``Mbar = diag(m, I - m d^2)`` (3.3)."""
        return self.I - self.m * self.d**2

    def input_matrix(self) -> list[list[float]]:
        """``Hbar = Mbar^{-1} Bbar`` (2.5)/(3.3) as nested lists: ``dU/dt = Hbar tau`` for the nominal robot."""
        m, r, R, mb2 = self.m, self.r, self.R, self.reduced_inertia
        return [[1.0 / (m * r), 1.0 / (m * r)], [R / (mb2 * r), -R / (mb2 * r)]]
