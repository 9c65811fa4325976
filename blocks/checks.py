"""Argument checks shared by the numpy laws (messages that name the argument and its value)."""

from __future__ import annotations

import numpy as np

__all__ = ["format_value", "last_axis_pair"]


def format_value(v) -> str:
    """repr of a value with numpy scalars shown as plain numbers."""
    if isinstance(v, np.generic) or (isinstance(v, np.ndarray) and v.ndim == 0):
        v = v.item()
    if isinstance(v, np.ndarray):
        return np.array2string(v, separator=", ")
    return repr(v)


def last_axis_pair(name: str, x) -> np.ndarray:
    """``x`` as a float array of shape ``(..., 2)`` (planar (x, y) vectors), or a ValueError naming ``name``."""
    a = np.asarray(x, dtype=float)
    if a.ndim < 1 or a.shape[-1] != 2:
        raise ValueError(f"{name} must have shape (..., 2) (x, y), got {a.shape}")
    return a
