"""The errors of diagrams and of their runs: every engine module raises these, from here."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .results import Result

__all__ = ["DiagramError", "AlgebraicLoopError", "SimulationError"]


class DiagramError(ValueError):
    """The diagram is wired wrongly; the message names the blocks and ports."""


class AlgebraicLoopError(DiagramError):
    """An algebraic loop that cannot be solved; ``blocks`` names its blocks."""

    def __init__(self, message, blocks=()):
        super().__init__(message)
        self.blocks = tuple(blocks)


class SimulationError(RuntimeError):
    """A run stopped; ``result`` holds what was computed up to the failure."""

    def __init__(self, message: str, result: Result | None = None, time: float | None = None):
        super().__init__(message)
        self.result, self.time = result, time
