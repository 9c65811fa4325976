"""Reading an exported model's runs against the diagram's: what the export and SSP properties share.

An FMU (or FmuBlock) names a vector port's elements ``port[1]``, ``port[2]``...; :func:`column` finds the
element of a diagram's signal a scalar name stands for. FMPy's model-exchange runs log a row before and after
each event (the clock's hits): :func:`on_grid` keeps the last row at each of the diagram's log times.
"""

from __future__ import annotations

import re

import numpy as np

__all__ = ["column", "on_grid", "assert_close"]

_ELEMENT = re.compile(r"^(?P<base>.*)\[(?P<k>\d+)\]$")


def column(result, signal: str, name: str) -> np.ndarray:
    """The values of ``signal`` (``"block.port"`` of ``result``) that the scalar or vector ``name`` carries:
    element k of ``port[k]``, else the whole signal."""
    m = _ELEMENT.match(name)
    values = result[signal]
    return values[:, int(m["k"]) - 1] if m else values.reshape(len(values), -1)[:, 0] if values.shape[1] == 1 \
        else values


def base(name: str) -> str:
    """``port`` of ``port[k]``."""
    m = _ELEMENT.match(name)
    return m["base"] if m else name


def on_grid(rows, times: np.ndarray):
    """FMPy's result rows at ``times``: at each, the last row logged at that time (after its events)."""
    idx = []
    for t in times:
        hits = np.flatnonzero(np.abs(rows["time"] - t) <= 1e-12 * max(1.0, abs(t)))
        assert hits.size, f"FMPy logged no row at t = {t!r}"
        idx.append(hits[-1])
    return rows[idx]


def assert_close(got, want, what: str, tol: float) -> None:
    """``|got - want| <= tol (1 + |want|)`` everywhere."""
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    assert got.shape == want.shape, f"{what}: shapes {got.shape} != {want.shape}"
    err = np.abs(got - want)
    bound = tol * (1.0 + np.abs(want))
    if np.any(~(err <= bound)):
        i = np.unravel_index(np.argmax(np.where(np.isnan(err), np.inf, err - bound)), err.shape)
        raise AssertionError(f"{what}: {got[i]!r} against {want[i]!r} at row {i[0]} (off by {err[i]:.3g})")
