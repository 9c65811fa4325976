"""C code of sympy expressions: the one printer the fused diagrams and the exported FMUs share.

``c_statements(exprs, target)`` gives the C statements ``target[k] = exprs[k];`` with common
subexpressions hoisted into ``const double`` locals (``sympy.cse``), printed by sympy's C99
printer: ``Piecewise`` as conditional expressions, ``Min``/``Max`` as ``fmin``/``fmax``,
``Abs`` as ``fabs``, ``sign`` as its three-way comparison, powers as ``pow``.
"""

from __future__ import annotations

from typing import Sequence

import sympy as sp
from sympy.printing.c import C99CodePrinter

__all__ = ["c_statements", "c_expression"]


class _Printer(C99CodePrinter):
    """C99 with ``sign`` as a comparison (sympy's default is not valid for every argument) and
    rationals printed as double divisions."""

    def _print_sign(self, expr):
        a = self._print(expr.args[0])
        return f"(double)(({a}) > 0) - (double)(({a}) < 0)"


_PRINTER = _Printer()


def c_expression(expr) -> str:
    """One expression in C."""
    return _PRINTER.doprint(sp.sympify(expr))


def c_statements(exprs: Sequence[sp.Expr], target: str, skip_zeros: bool = False, prefix: str = "t",
                 indent: str = "    ") -> list[str]:
    """C statements computing ``target[k] = exprs[k]`` (``target`` may be a format string with
    ``{k}``), common sub-expressions hoisted into locals named ``<prefix>0, <prefix>1, ...``."""
    indexed = [(k, e) for k, e in enumerate(exprs) if not (skip_zeros and e == 0)]
    replacements, reduced = sp.cse([e for _, e in indexed], symbols=sp.numbered_symbols(prefix))
    lines = [f"{indent}const double {sym} = {c_expression(expr)};" for sym, expr in replacements]
    place = target if "{k}" in target else target + "[{k}]"
    lines += [f"{indent}{place.format(k=k)} = {c_expression(expr)};" for (k, _), expr in zip(indexed, reduced)]
    return lines
