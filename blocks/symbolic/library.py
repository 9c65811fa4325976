"""The equations of the library's simplest blocks (Constant, Gain, Sum), for the C backend.

``Constant(...).as_symbolic()`` and its kin return these: a :class:`SymbolicBlock` with the same
ports and values, so the master fuses them with the symbolic blocks around them. The Python
blocks stay the fast path in Python; ``tests/blocks/symbolic/test_library_forms.py`` ties each
to its equations.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from .block import SymbolicBlock
from .plant import Input, Output, SymbolicParameter, SymbolicPlant

__all__ = ["constant", "gain", "signed_sum"]


@cache
def _constant_model(n: int, unit) -> SymbolicPlant:
    c = sp.symbols(f"c0:{n}")
    return SymbolicPlant("Constant", "y = value",
                         parameters=[SymbolicParameter(ci, 0.0, unit, description=f"value[{i + 1}]")
                                     for i, ci in enumerate(c)],
                         outputs=[Output("y", list(c), unit=unit, description="constant value")])


def constant(n: int, unit, value) -> SymbolicBlock:
    return SymbolicBlock(_constant_model(n, unit), **{f"c{i}": v for i, v in enumerate(value)})


@cache
def _gain_model(n: int) -> SymbolicPlant:
    k, u = sp.Symbol("k"), sp.symbols(f"u0:{n}")
    return SymbolicPlant("Gain", "y = k u", parameters=[SymbolicParameter(k, 1.0)],
                         inputs=[Input("u", list(u))], outputs=[Output("y", [k * ui for ui in u])])


def gain(n: int, k: float) -> SymbolicBlock:
    return SymbolicBlock(_gain_model(n), k=k)


@cache
def _sum_model(signs: tuple, n: int) -> SymbolicPlant:
    us = [sp.symbols(f"u{j + 1}_0:{n}") for j in range(len(signs))]
    y = [sum((int(s) * u[i] for s, u in zip(signs, us)), sp.S.Zero) for i in range(n)]
    return SymbolicPlant("Sum", "y = sum of signed inputs",
                         inputs=[Input(f"u{j + 1}", list(u)) for j, u in enumerate(us)], outputs=[Output("y", y)])


def signed_sum(signs, n: int) -> SymbolicBlock:
    return SymbolicBlock(_sum_model(tuple(signs), n))
