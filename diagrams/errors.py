"""The errors of diagrams and of their runs: every engine module raises these, from here."""

from __future__ import annotations

from typing import TYPE_CHECKING

from blocks.errors import BlockError

if TYPE_CHECKING:
    from .results import Result

__all__ = ["DiagramError", "AlgebraicLoopError", "AlgebraicLoopWarning", "BlockContractError", "RunRequestError",
           "SimulationError"]


class DiagramError(ValueError):
    """The diagram is wired wrongly; the message names the blocks and ports."""


class RunRequestError(DiagramError):
    """A run asked for what cannot be done (times that are not finite, a master step longer than the
    run, a log larger than the memory), refused before anything runs; the message says how to go on."""


class AlgebraicLoopError(DiagramError):
    """An algebraic loop that cannot be solved; ``blocks`` names its blocks."""

    def __init__(self, message, blocks=()):
        super().__init__(message)
        self.blocks = tuple(blocks)


class AlgebraicLoopWarning(UserWarning):
    """A diagram has an algebraic loop, solved by iteration at every evaluation (slow); the message
    names the loop and the blocks whose declarations (``depends_on=()``) would cut it."""


class BlockContractError(BlockError):
    """A block returned what its declaration does not allow (found at its first evaluation in a run);
    the message names the block, the method, the port and the expected and given sizes."""


class SimulationError(RuntimeError):
    """A run stopped; ``result`` holds what was computed up to the failure."""

    def __init__(self, message: str, result: Result | None = None, time: float | None = None):
        super().__init__(message)
        self.result, self.time = result, time
