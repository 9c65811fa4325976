"""C code of sympy expressions: the one printer the fused diagrams and the exported FMUs share.

``c_statements(exprs, target)`` gives the C statements ``target[k] = exprs[k];`` with common
subexpressions hoisted into ``const double`` locals (``sympy.cse``), printed by sympy's C99
printer: ``Piecewise`` as conditional expressions, ``Min``/``Max`` as ``fmin``/``fmax``,
``Abs`` as ``fabs``, ``sign`` as its three-way comparison, powers as ``pow``.
"""

from __future__ import annotations

import re
from typing import Sequence

import sympy as sp
from sympy.printing.c import C99CodePrinter

__all__ = ["c_statements", "c_expression", "render"]

_PLACEHOLDER = re.compile(r"@([A-Z][A-Z0-9_]*)@")
_NOTES_END = "end of template notes */\n"


class _Printer(C99CodePrinter):
    """C99 with ``sign`` as a comparison (sympy's default is not valid for every argument) and
    rationals printed as double divisions."""

    def _print_sign(self, expr):
        a = self._print(expr.args[0])
        return f"((double)(({a}) > 0) - (double)(({a}) < 0))"


_PRINTER = _Printer()


def c_expression(expr) -> str:
    """One expression in C."""
    return _PRINTER.doprint(sp.sympify(expr))


def c_statements(exprs: Sequence[sp.Expr], target: str | Sequence[str], skip_zeros: bool = False, prefix: str = "t",
                 indent: str = "    ", rename: dict | None = None) -> list[str]:
    """C statements computing ``target[k] = exprs[k]`` (or ``target[k] = ...`` for a sequence of
    destinations), common sub-expressions hoisted into locals ``<prefix>0, <prefix>1, ...``; ``rename``
    maps symbols to what the C reads (``x[0]``...), applied after the hoisting, to the small pieces (a
    composed model's expressions share subtrees that a substitution over the whole would walk again
    and again)."""
    places = [f"{target}[{k}]" for k in range(len(exprs))] if isinstance(target, str) else list(target)
    indexed = [(k, e) for k, e in enumerate(exprs) if not (skip_zeros and e == 0)]
    replacements, reduced = sp.cse([e for _, e in indexed], symbols=sp.numbered_symbols(prefix))
    if rename:
        replacements = [(sym, expr.xreplace(rename)) for sym, expr in replacements]
        reduced = [expr.xreplace(rename) for expr in reduced]
    lines = [f"{indent}const double {sym} = {c_expression(expr)};" for sym, expr in replacements]
    lines += [f"{indent}{places[k]} = {c_expression(expr)};" for (k, _), expr in zip(indexed, reduced)]
    return lines


def render(name: str, text: str, **values: str) -> str:
    """A C template's ``text`` without its head comment (which ends with ``end of template notes */``),
    each ``@NAME@`` replaced by ``values[NAME]``; ValueError if the placeholders and the values differ."""
    _, found, body = text.partition(_NOTES_END)
    if not found:
        raise ValueError(f"template {name}: no head comment ending with {_NOTES_END.strip()!r}")
    wanted = set(_PLACEHOLDER.findall(body))
    if wanted != set(values):
        raise ValueError(f"template {name}: placeholders {sorted(wanted)}, values given for {sorted(values)}")
    return _PLACEHOLDER.sub(lambda match: values[match.group(1)], body)
