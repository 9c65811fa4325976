"""Network signals of chapter 3's vectorised blocks: one block holds all N robots of one kind.

A network signal of N planar vectors is a port of size ``2 N`` laid out robot-major,
``[x_1, y_1, x_2, y_2, ...]`` (``reshape(N, 2)`` gives row ``i`` = follower ``i``);
body states are ``[theta_1..theta_N, nu_1..nu_N, omega_1..omega_N]``. So a formation
of 1000 robots costs one Python call per block per solver stage.
"""

from __future__ import annotations

import numpy as np

from ...core import BlockError

__all__ = ["network_signal", "robot_count"]


def network_signal(name: str, value, n: int, width: int = 2) -> np.ndarray:
    """``value`` as an ``(n, width)`` array, one row per robot (a single row is repeated)."""
    a = np.asarray(value, dtype=float)
    if a.size == width and n != 1 and a.ndim == 1:
        a = np.tile(a, (n, 1))
    try:
        return a.reshape(n, width).copy()
    except ValueError:
        raise BlockError(f"{name} must have {n} x {width} values (one row per robot), got shape {a.shape}") from None


def robot_count(n) -> int:
    """``n`` as a number of robots (an integer >= 1)."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise BlockError(f"number of robots must be an integer >= 1, got {n!r}")
    return int(n)
