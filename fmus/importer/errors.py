"""The error of the FMU importer: every module of :mod:`fmus.importer` raises it, from here."""

from __future__ import annotations

__all__ = ["FmuError"]


class FmuError(RuntimeError):
    """An FMU could not be read, loaded or run; the message names the FMU and the cause."""
