"""The errors of blocks: every module of ``blocks`` (and the masters that run blocks) raises these."""

from __future__ import annotations

__all__ = ["BlockError", "ParameterError", "TerminateSimulation"]


class BlockError(ValueError):
    """A block was built or used wrongly (the message names the block)."""


class ParameterError(BlockError):
    """A parameter value is outside what the block accepts."""


class TerminateSimulation(Exception):
    """Raised by a block to end the run normally where it is (an FMU's terminateSimulation):
    the master returns the result up to that time, with the message in ``result.terminated``."""
