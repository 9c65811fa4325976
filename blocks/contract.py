"""Checks of what a block returns against what it declared: counts and sizes, with messages
that name the block, the method, the port and the expected and given sizes.

The master runs these on the first evaluation of every block (and :meth:`Block.evaluate` and
friends on every call of a block exercised alone); after that first check the hot loop pays
nothing. :func:`blocks.testing.check_block` runs them on random inputs and states.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .errors import BlockError

__all__ = ["checked_outputs", "checked_vector"]


def _size(value: Any) -> int | None:
    """The number of values in ``value`` (None if it is not a flat sequence of numbers, or of strings or
    bytes: a port of ``dtype`` "str" or "bytes", :mod:`blocks.dtypes`)."""
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        if isinstance(value, (list, tuple)) and all(isinstance(v, (str, bytes)) for v in value):
            return len(value)
        return None
    return int(a.size) if a.ndim <= 1 else None


def checked_outputs(block, ys: Any, method: str = "compute_outputs") -> tuple:
    """``ys`` if it is one value per declared output port, each of the port's size; else BlockError."""
    ports = block.outputs
    try:
        n = len(ys)
    except TypeError:
        raise BlockError(f"{block.describe()}: {method}() returned {type(ys).__name__}, not a tuple with "
                         f"one value per output port ({len(ports)}: {[p.name for p in ports]})") from None
    if n != len(ports):
        raise BlockError(f"{block.describe()}: {method}() returned {n} values for {len(ports)} output ports "
                         f"{[p.name for p in ports]}")
    for p, y in zip(ports, ys):
        size = _size(y)
        if size != p.size:
            got = f"size {size}" if size is not None else f"{type(y).__name__} of shape {np.shape(y)}"
            raise BlockError(f"{block.describe()}: {method}() output port {p.name!r}: expected size {p.size}, "
                             f"got {got}")
    return tuple(ys)


def checked_vector(block, method: str, values: Any, n: int, what: str) -> np.ndarray:
    """``values`` as a float vector of ``n`` (``what``: "derivatives", "discrete states", ...), else BlockError."""
    size = _size(values)
    if size != n:
        got = f"{size} values" if size is not None else f"{type(values).__name__} of shape {np.shape(values)}"
        raise BlockError(f"{block.describe()}: {method}() returned {got} for {n} {what}")
    return np.asarray(values, dtype=float).reshape(n)
