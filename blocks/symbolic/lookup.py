"""The equations of the library's tables (Lookup1D, Lookup2D, FromArray), for the C backend.

A table is a ``Piecewise`` over its segments; its values are parameters, its breakpoints (or times)
parameters held at their values (exact values passed at run time, so another table of the same shape
reuses the C); each segment interpolates as the Python block does, ``p + w (q - p)`` with
``w = (u - b_i) / (b_(i+1) - b_i)``. The expressions grow with the table: tables of up to ``MAX_ROWS``
breakpoints (Lookup2D: ``MAX_CELLS`` entries) have equations, a larger one stays Python (as_symbolic None).
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from ..units import element_units
from .block import SymbolicBlock
from .exact import grouped, quotient
from .plant import Input, Output, SymbolicParameter, SymbolicPlant

__all__ = ["lookup1d", "lookup2d", "from_array", "MAX_ROWS", "MAX_CELLS"]

#: The most breakpoints (or times) of a Lookup1D's or FromArray's equations (64 build in 0.1 s).
MAX_ROWS = 64
#: The most entries of a Lookup2D's equations (16 x 16 build and print in a few seconds).
MAX_CELLS = 256


def _table(prefix: str, rows: int, cols: int) -> list[list[sp.Symbol]]:
    return [[sp.Symbol(f"{prefix}{i}_{k}") for k in range(cols)] for i in range(rows)]


def _between(p, q, w):
    """``p + w (q - p)`` in the Python blocks' order."""
    return p + grouped(w * grouped(q - p))


def _pinned(symbols, values, unit, what: str) -> list[SymbolicParameter]:
    """Breakpoints or times as parameters held at their values (range [v, v]): exact at run time, and
    increasing without a constraint over them all."""
    return [SymbolicParameter(s, v, unit, v, v, f"{what} {i + 1} (fixed)")
            for i, (s, v) in enumerate(zip(symbols, values))]


def _segments(u, bp, method: str, extrapolation: str) -> list[tuple]:
    """blocks.library.lookup.segment as ``[(w_i, condition_i)]``: segment i where bp_i <= u < bp_(i+1) (the
    first and last segments go on outwards), u clipped to [bp_0, bp_(n-1)] with ``extrapolation="clip"``."""
    uc = sp.Min(sp.Max(u, bp[0]), bp[-1]) if extrapolation == "clip" else u
    out = []
    for i in range(len(bp) - 1):
        w = quotient(uc - bp[i], bp[i + 1] - bp[i])
        if method != "linear":
            w = sp.Piecewise((sp.Float(1.0), w >= (1.0 if method == "hold" else 0.5)), (sp.Float(0.0), True))
        out.append((w, uc < bp[i + 1] if i < len(bp) - 2 else True))
    return out


@cache
def _lookup1d_model(breakpoints: tuple, k: int, method: str, extrapolation: str, input_unit, unit) -> SymbolicPlant:
    n = len(breakpoints)
    u, bp, tab = sp.Symbol("u"), sp.symbols(f"bp0:{n}"), _table("table", n, k)
    pieces = [[] for _ in range(k)]
    for i, (w, condition) in enumerate(_segments(u, bp, method, extrapolation)):
        for j in range(k):
            pieces[j].append((_between(tab[i][j], tab[i + 1][j], w), condition))
    params = _pinned(bp, breakpoints, input_unit, "breakpoint")
    params += [SymbolicParameter(s, 0.0, unit, description=f"table[{i + 1}, {j + 1}]")
               for i, row in enumerate(tab) for j, s in enumerate(row)]
    return SymbolicPlant("Lookup1D", f"y = table(u), {method}, {extrapolation} outside", parameters=params,
                         inputs=[Input("u", [u], unit=input_unit, description="table input")],
                         outputs=[Output("y", [sp.Piecewise(*p) for p in pieces], unit=element_units(unit, k),
                                         description="table output")])


def lookup1d(breakpoints, table, method: str, extrapolation: str, input_unit, unit) -> SymbolicBlock:
    if len(breakpoints) > MAX_ROWS:
        return None
    values = {f"table{i}_{j}": v for i, row in enumerate(table) for j, v in enumerate(row)}
    return SymbolicBlock(_lookup1d_model(tuple(breakpoints), len(table[0]), method, extrapolation, input_unit, unit),
                         **values)


@cache
def _lookup2d_model(row_breakpoints: tuple, col_breakpoints: tuple, method: str, extrapolation: str,
                    unit) -> SymbolicPlant:
    """Bilinear (or nearest, hold) over the segments of each coordinate, in the Python block's order."""
    nr, nc = len(row_breakpoints), len(col_breakpoints)
    u1, u2, rows, cols, t = sp.Symbol("u1"), sp.Symbol("u2"), sp.symbols(f"row0:{nr}"), sp.symbols(f"col0:{nc}"), \
        _table("table", nr, nc)
    by_col = _segments(u2, cols, method, extrapolation)

    def mix(p, q, w):  # (1 - w) p + w q
        return grouped(grouped(grouped(1 - w) * p) + grouped(w * q))

    y = sp.Piecewise(*((sp.Piecewise(*((mix(mix(t[i][j], t[i][j + 1], b), mix(t[i + 1][j], t[i + 1][j + 1], b), a), cj)
                                        for j, (b, cj) in enumerate(by_col))), ci)
                       for i, (a, ci) in enumerate(_segments(u1, rows, method, extrapolation))))
    params = _pinned(rows, row_breakpoints, None, "row breakpoint") + _pinned(cols, col_breakpoints, None,
                                                                              "column breakpoint")
    params += [SymbolicParameter(s, 0.0, unit, description=f"table[{i + 1}, {j + 1}]")
               for i, row in enumerate(t) for j, s in enumerate(row)]
    return SymbolicPlant("Lookup2D", f"y = table(u1, u2), {method}, {extrapolation} outside", parameters=params,
                         inputs=[Input("u1", [u1], description="row coordinate"),
                                 Input("u2", [u2], description="column coordinate")],
                         outputs=[Output("y", [y], unit=unit, description="table output")])


def lookup2d(rows, cols, table, method: str, extrapolation: str, unit) -> SymbolicBlock:
    if len(rows) * len(cols) > MAX_CELLS:
        return None
    values = {f"table{i}_{j}": v for i, row in enumerate(table) for j, v in enumerate(row)}
    return SymbolicBlock(_lookup2d_model(tuple(rows), tuple(cols), method, extrapolation, unit), **values)


@cache
def _from_array_model(time: tuple, k: int, linear: bool, unit, sample_time: float | None,
                      offset: float) -> SymbolicPlant:
    """The first row before the first time, the last from the last time on, in between the row of the last
    time <= t (``linear``: interpolated towards the next row)."""
    n = len(time)
    t, times, rows = sp.Symbol("t"), sp.symbols(f"time0:{n}"), _table("value", n, k)
    y = []
    for j in range(k):
        pieces = [(rows[0][j], t < times[0])]
        for i in range(n - 1):
            value = _between(rows[i][j], rows[i + 1][j], quotient(t - times[i], times[i + 1] - times[i])) \
                if linear else rows[i][j]
            pieces.append((value, t < times[i + 1]))
        y.append(sp.Piecewise(*pieces, (rows[-1][j], True)))
    params = _pinned(times, time, "s", "time")
    params += [SymbolicParameter(s, 0.0, unit, description=f"values[{i + 1}, {j + 1}]")
               for i, row in enumerate(rows) for j, s in enumerate(row)]
    return SymbolicPlant("FromArray", f"y = the table at t ({'linear' if linear else 'hold'})", parameters=params,
                         time=t, sample_time=sample_time, offset=offset,
                         outputs=[Output("y", y, unit=element_units(unit, k), description="tabulated signal")])


def from_array(time, rows, linear: bool, unit, sample_time: float | None, offset: float) -> SymbolicBlock | None:
    """None where two times are equal (the Python block's jump; the equations want increasing times) or
    the table is longer than ``MAX_ROWS``."""
    if len(time) > MAX_ROWS or any(a >= b for a, b in zip(time[:-1], time[1:])):
        return None
    values = {f"value{i}_{j}": v for i, row in enumerate(rows) for j, v in enumerate(row)}
    return SymbolicBlock(_from_array_model(tuple(time), len(rows[0]), linear, unit, sample_time, offset), **values)
