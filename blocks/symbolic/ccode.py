"""C code of sympy expressions: the one printer the fused diagrams and the exported FMUs share.

``c_statements(exprs, target)`` gives the C statements ``target[k] = exprs[k];`` with common
subexpressions hoisted into ``const double`` locals (``sympy.cse``), printed by sympy's C99
printer: ``Piecewise`` as conditional expressions, ``Min``/``Max`` as ``fmin``/``fmax``,
``Abs`` as ``fabs``, ``sign`` as its three-way comparison, powers as ``pow``, ``pcg64_uniform`` as the
C function of ``templates/pcg64.c``, which :func:`c_support` gives (:func:`needed_support` tells which).
"""

from __future__ import annotations

import re
from functools import cache
from importlib.resources import files
from typing import Iterable, Sequence

import sympy as sp
from sympy.printing.c import C99CodePrinter, get_math_macros

from ..untrusted.c_lines import lines_problem
from .random import pcg64_uniform
from .statement_cache import cached, fingerprint

__all__ = ["c_statements", "c_expression", "c_support", "needed_support", "render"]

_PLACEHOLDER = re.compile(r"@([A-Z][A-Z0-9_]*)@")
_NOTES_END = "end of template notes */\n"


class _Printer(C99CodePrinter):
    """C99 with ``sign`` as a comparison (sympy's default is not valid for every argument),
    rationals printed as double divisions and a square as a product (:func:`square`)."""

    def _print_Pow(self, expr):
        return square(self, expr) or super()._print_Pow(expr)

    def _print_sign(self, expr):
        a = self._print(expr.args[0])
        return f"((double)(({a}) > 0) - (double)(({a}) < 0))"

    def _print_pcg64_uniform(self, expr):
        return f"pcg64_uniform({self._print(expr.args[0])}, {self._print(expr.args[1])})"


def square(printer, expr) -> str | None:
    """``b**2`` as ``(b*b)``, for the C and the Python printers alike (else None): the product is
    correctly rounded, libm's ``pow(b, 2)`` is not always (glibc's is within 0.52 ulp), and gcc turns
    ``pow(b, 2)`` into the product at -O1 while Python's ``b**2`` calls ``pow``: the same equations were
    1 ulp apart on the two backends (``x0/(x0**2 + 1)`` at x0 = -0.4053628616387457)."""
    if expr.exp != 2:
        return None
    b = printer.parenthesize(expr.base, 50, strict=True)  # 50: sympy's precedence of Mul (a product in parentheses too)
    return f"({b}*{b})"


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
    and again). The lines are kept on disk (:mod:`.statement_cache`): a later process reads them, each
    line checked against the shape this printer writes (:mod:`blocks.untrusted.c_lines`)."""
    places = [f"{target}[{k}]" for k in range(len(exprs))] if isinstance(target, str) else list(target)
    renamed_names: set[str] = set()
    renamed = sorted(zip(fingerprint(list(rename)), fingerprint(list(rename.values()), renamed_names))) if rename else []

    renamed_away = {s.name for s in rename if isinstance(s, sp.Symbol)} if rename else set()

    def check(lines, names):
        known = (names - renamed_away) | renamed_names  # what the C reads: no symbol renamed into an array
        known |= {f"{name}_" for name in known & _PRINTER.reserved_words}  # as the printer writes them
        return lines_problem(lines, indent=indent, places=set(places), prefix=prefix, names=known,
                             functions=_FUNCTIONS, constants=_CONSTANTS)

    return cached(exprs, (places, skip_zeros, prefix, indent, renamed),
                  lambda: _statements(exprs, places, skip_zeros, prefix, indent, rename), check)


def _statements(exprs, places, skip_zeros, prefix, indent, rename) -> list[str]:
    indexed = [(k, e) for k, e in enumerate(exprs) if not (skip_zeros and e == 0)]
    replacements, reduced = sp.cse([e for _, e in indexed], symbols=sp.numbered_symbols(prefix))
    if rename:
        replacements = [(sym, expr.xreplace(rename)) for sym, expr in replacements]
        reduced = [expr.xreplace(rename) for expr in reduced]
    lines = [f"{indent}const double {sym} = {c_expression(expr)};" for sym, expr in replacements]
    lines += [f"{indent}{places[k]} = {c_expression(expr)};" for (k, _), expr in zip(indexed, reduced)]
    return lines


#: The C functions the printer may call that C has not: sympy function -> template defining it.
_SUPPORT = {pcg64_uniform: "pcg64.c"}


def _c_names(known) -> set[str]:
    """The C names of sympy's ``known_functions`` table (a name, or a list of (condition, name))."""
    out = set()
    for value in known.values():
        for item in [value] if isinstance(value, str) else value:
            out.add(item if isinstance(item, str) else item[1])
    return out


#: What a printed line may call and name beyond the expressions' symbols (checked on lines read back
#: from the cache, :mod:`blocks.untrusted.c_lines`): the math functions and constants this printer writes.
_FUNCTIONS = frozenset(_c_names(_PRINTER.known_functions) | {"pow", "fmod"} | {f.__name__ for f in _SUPPORT})
_CONSTANTS = frozenset(set(get_math_macros().values()) | {"INFINITY", "NAN", "HUGE_VAL", "true", "false"})


@cache
def _support_text(template: str) -> str:
    return render(template, (files(__package__) / "templates" / template).read_text(encoding="utf-8"))


def needed_support(exprs: Iterable[sp.Basic]) -> tuple[str, ...]:
    """The support templates (C functions beyond ``math.h``) the C of ``exprs`` calls, by name."""
    exprs = [sp.sympify(e) for e in exprs]
    return tuple(t for f, t in _SUPPORT.items() if any(e.has(f) for e in exprs))


def c_support(names: Iterable[str]) -> str:
    """The C definitions (static functions) of the support templates ``names`` (from
    :func:`needed_support`), each once, to be placed before the C that calls them; empty if none."""
    return "".join(_support_text(t) for t in dict.fromkeys(sorted(names)))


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
