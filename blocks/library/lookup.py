"""Lookup tables in one and two dimensions: linear, nearest or hold, clipped or extrapolated."""

from __future__ import annotations

import bisect

import numpy as np

from ..core import Block, BlockError, Port, check_parameter

__all__ = ["Lookup1D", "Lookup2D"]

METHODS = ("linear", "nearest", "hold")
EXTRAPOLATIONS = ("clip", "linear")


def _breakpoints(block, name, values) -> list[float]:
    v = np.asarray(check_parameter(block, name, values, shape=(None,)))
    if v.size < 2 or np.any(np.diff(v) <= 0):
        raise BlockError(f"{block.describe()}: {name} = {v.tolist()} must hold at least 2 strictly "
                         "increasing values")
    return v.tolist()


def _options(block, method, extrapolation):
    if method not in METHODS:
        raise BlockError(f"{block.describe()}: method = {method!r} must be one of {METHODS}")
    if extrapolation not in EXTRAPOLATIONS:
        raise BlockError(f"{block.describe()}: extrapolation = {extrapolation!r} must be one of {EXTRAPOLATIONS}")
    if extrapolation == "linear" and method != "linear":
        raise BlockError(f"{block.describe()}: extrapolation 'linear' needs method 'linear' "
                         f"(got method {method!r}); use extrapolation 'clip'")
    return method, extrapolation


def segment(bp: list[float], u: float, method: str, extrapolation: str) -> tuple[int, float]:
    """``(i, w)``: the value at ``u`` is ``(1 - w) table[i] + w table[i + 1]``."""
    n = len(bp)
    if extrapolation == "clip":
        u = min(max(u, bp[0]), bp[-1])
    i = min(max(bisect.bisect_right(bp, u) - 1, 0), n - 2)
    w = (u - bp[i]) / (bp[i + 1] - bp[i])
    if method == "hold":
        return (i, 1.0) if w >= 1.0 else (i, 0.0)
    if method == "nearest":
        return (i, 1.0) if w >= 0.5 else (i, 0.0)
    return i, w


class Lookup1D(Block):
    """``y = table(u)`` over ``breakpoints``: ``"linear"`` interpolation, ``"nearest"`` breakpoint (a tie
    goes to the upper one) or ``"hold"`` (the value of the last breakpoint <= u). Outside the
    breakpoints ``"clip"`` holds the end values, ``"linear"`` extends the end segments.

    Input ``u`` (``input_unit``), output ``y`` (``unit``); ``table`` of shape (n,) gives a scalar
    output, (n, k) an output of size k. No states."""

    def __init__(self, breakpoints=(0.0, 1.0), table=(0.0, 1.0), method: str = "linear",
                 extrapolation: str = "clip", input_unit: str | None = None, unit: str | None = None):
        self.breakpoints = _breakpoints(self, "breakpoints", breakpoints)
        tab = np.asarray(check_parameter(self, "table", table, shape=None), dtype=float)
        tab = tab[:, None] if tab.ndim == 1 else tab
        if tab.ndim != 2 or tab.shape[0] != len(self.breakpoints):
            raise BlockError(f"{self.describe()}: table of shape {np.shape(table)} does not match "
                             f"{len(self.breakpoints)} breakpoints (expected ({len(self.breakpoints)},) or "
                             f"({len(self.breakpoints)}, k))")
        self.table = tab.tolist()
        self.method, self.extrapolation = _options(self, method, extrapolation)
        self.set_ports(inputs=[Port("u", 1, input_unit, "table input")],
                       outputs=[Port("y", tab.shape[1], unit, "table output")])

    def law(self, u):
        i, w = segment(self.breakpoints, u, self.method, self.extrapolation)
        a, b = self.table[i], self.table[i + 1]
        return [p + w * (q - p) for p, q in zip(a, b)]

    def compute_outputs(self, t, x, u):
        return (self.law(u[0][0]),)

    def as_symbolic(self):
        """Its equations (:func:`blocks.symbolic.lookup.lookup1d`; None beyond 64 breakpoints)."""
        from ..symbolic.lookup import lookup1d

        return lookup1d(self.breakpoints, self.table, self.method, self.extrapolation, self.inputs[0].unit,
                        self.outputs[0].unit)


class Lookup2D(Block):
    """``y = table(u1, u2)``: ``table[i][j]`` at ``(row_breakpoints[i], col_breakpoints[j])``, bilinear
    (``"linear"``), ``"nearest"`` or ``"hold"`` in each direction, ``"clip"`` or ``"linear"``
    extrapolation as :class:`Lookup1D`.

    Inputs ``u1`` (the row coordinate), ``u2`` (the column coordinate); output ``y`` (``unit``). No states."""

    def __init__(self, row_breakpoints=(0.0, 1.0), col_breakpoints=(0.0, 1.0), table=((0.0, 1.0), (1.0, 2.0)),
                 method: str = "linear", extrapolation: str = "clip", unit: str | None = None):
        self.rows = _breakpoints(self, "row_breakpoints", row_breakpoints)
        self.cols = _breakpoints(self, "col_breakpoints", col_breakpoints)
        tab = np.asarray(check_parameter(self, "table", table, shape=(None, None)))
        if tab.shape != (len(self.rows), len(self.cols)):
            raise BlockError(f"{self.describe()}: table of shape {tab.shape} does not match the breakpoints "
                             f"(expected ({len(self.rows)}, {len(self.cols)}))")
        self.table = tab.tolist()
        self.method, self.extrapolation = _options(self, method, extrapolation)
        self.set_ports(inputs=[Port("u1", 1, None, "row coordinate"), Port("u2", 1, None, "column coordinate")],
                       outputs=[Port("y", 1, unit, "table output")])

    def law(self, u1, u2):
        i, a = segment(self.rows, u1, self.method, self.extrapolation)
        j, b = segment(self.cols, u2, self.method, self.extrapolation)
        t = self.table
        return ((1 - a) * ((1 - b) * t[i][j] + b * t[i][j + 1])
                + a * ((1 - b) * t[i + 1][j] + b * t[i + 1][j + 1]))

    def compute_outputs(self, t, x, u):
        return ([self.law(u[0][0], u[1][0])],)

    def as_symbolic(self):
        """Its equations (:func:`blocks.symbolic.lookup.lookup2d`; None beyond 256 entries)."""
        from ..symbolic.lookup import lookup2d

        return lookup2d(self.rows, self.cols, self.table, self.method, self.extrapolation, self.outputs[0].unit)
