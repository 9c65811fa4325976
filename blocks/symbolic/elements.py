"""The per-element parameters of a port-sized block's equations (``low0 .. low<n-1>``), and their values."""

from __future__ import annotations

import sympy as sp

from .plant import SymbolicParameter

__all__ = ["element_parameters", "element_values"]


def element_parameters(name: str, n: int, default: float, units=None) -> tuple[tuple, list]:
    """``(symbols, parameters)``: ``name0 .. name<n-1>`` with ``default``, ``units[i]`` (none if not
    given) and the description ``name[i + 1]``."""
    symbols = sp.symbols(f"{name}0:{n}")
    units = (None,) * n if units is None else units
    return symbols, [SymbolicParameter(s, default, u, description=f"{name}[{i + 1}]")
                     for i, (s, u) in enumerate(zip(symbols, units))]


def element_values(**named) -> dict:
    """``{name<i>: value}`` for each ``name=values`` (the keyword arguments of a block of those parameters)."""
    return {f"{name}{i}": v for name, values in named.items() for i, v in enumerate(values)}
