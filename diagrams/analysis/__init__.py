"""Analysis over a continuous diagram: its linear model at a point (:mod:`.linearize`) and an equilibrium
(:mod:`.trim`), both on :mod:`.model` (the diagram as f(t, x, u), g(t, x, u) and their Jacobians)."""

from .linearize import linearize
from .trim import Trim, trim

__all__ = ["linearize", "trim", "Trim"]
