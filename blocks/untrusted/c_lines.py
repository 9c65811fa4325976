"""C statements read back from the cache checked against the shape the printer writes, before they go
into generated C (the fused diagrams' library, an exported FMU's ``model.c``).

The printer (:mod:`blocks.symbolic.ccode`) writes one statement a line (a ``Piecewise`` spreads its
conditional expression over several), each

    <indent>const double <prefix><n> = <expression>;     a common subexpression
    <indent><destination> = <expression>;                one of the entry's destinations

where an expression is numbers, the names of the expressions' symbols (``x``, ``p[3]``), the locals
``<prefix><n>``, the math constants and functions the printer writes (``M_PI``, ``sin(``...), the
operators ``+ - * / < > <= >= == != && || ! ? :``, parentheses, commas and ``(double)`` casts. A line
that is anything else is refused, naming the line and what is wrong: a ``;`` inside (a second
statement), braces, ``#``, a comment, a string or character literal, a backslash, a trigraph or a digraph
(``??=`` is ``#``, ``<:`` is ``[``), an assignment inside, a call of anything but the printer's
functions, a name that is none of the entry's, an index that is not one of its symbols' (``u[1000000]``).

This keeps a damaged or edited line from becoming code of its own; a well-formed line with another
value (``y[0] = 12345;``) cannot be told from the printer's: that no one but the user writes the cache is
the cache's ownership check (:mod:`blocks.symbolic.disk_cache`).

Linear in the length of the text: the expressions of an entry scanned together by a few regular expressions
without backtracking, and each distinct name or number looked up once.
"""

from __future__ import annotations

import re
from typing import Collection, Sequence

__all__ = ["line_problem", "lines_problem"]

_CHARS = re.compile(r"[\w \t\n.+\-*/<>=!?:(),\[\]&|]*", re.ASCII)
#: Each branch starts with a character, so that the scan skips to the next candidate (no backtracking):
#: a comment, a trigraph, a digraph, a lone '=', '&' or '|', a '.' not between digits.
_SEQUENCES = re.compile(r"/[/*]|\*/|\?\?|<:|:>|=(?<![<>=!]=)(?!=)|&(?<!&&)(?!&)|\|(?<!\|\|)(?!\|)"
                        r"|\.(?:(?<!\d\.)|(?!\d))", re.ASCII)
#: Every character that separates the names and numbers of an expression made a space (``(`` is kept after
#: what it follows, whitespace before it dropped: ``sin(`` and ``sin (`` are calls; brackets are kept in
#: their name, ``p[3]``).
_SEPARATORS = "+-*/<>=!?:,)&|\t\n"
_SPLIT = bytes.maketrans(_SEPARATORS.encode(), b" " * len(_SEPARATORS))
_IDENTIFIER = re.compile(r"[A-Za-z_]\w*", re.ASCII)
_INDEXED = re.compile(r"[A-Za-z_]\w*\[\d+\]", re.ASCII)
_NUMBER = re.compile(r"\d+(?:\.\d*)?[eE]?", re.ASCII)  # an exponent's sign splits a number: 1.0e-5 is 1.0e, 5
_CAST = re.compile(r"\(\s*double\s*\)", re.ASCII)
_DOUBLE = re.compile(r"(?<!\w)double(?!\w)", re.ASCII)


def line_problem(line: str, indent: str, places: Collection[str], prefix: str, names: Collection[str],
                 functions: Collection[str], constants: Collection[str]) -> str | None:
    """What makes ``line`` other than a statement the printer writes (see the module docstring), in a few
    words, or None. ``places``: the entry's destinations; ``names``: its symbols' names as the C reads them
    (``x``, ``p[3]``); ``functions``, ``constants``: what the printer may call and name."""
    why, expr = _expression(line, indent, places, prefix)
    return why or _expression_problem(expr, prefix, names, functions, constants, ordered=True)


def _expression(line: str, indent: str, places, prefix: str) -> tuple[str | None, str]:
    """``(None, the line's expression)``, or ``(what is wrong with its frame, "")``."""
    if not line.startswith(indent):
        return f"it does not start with the indent {indent!r}", ""
    lhs, sep, rest = line.partition(" = ")
    lhs = lhs[len(indent):]
    if not sep:
        return "it is no assignment", ""
    if lhs.startswith("const double "):
        if not _local(lhs[13:], prefix):
            return f"it defines {lhs[13:]!r}, not a local {prefix}<n>", ""
    elif lhs not in places:
        return f"it assigns {lhs!r}, not one of the entry's destinations", ""
    if not rest.endswith(";"):
        return "it does not end with ';'", ""
    expr = rest[:-1]
    if not expr or expr.isspace():
        return "it assigns nothing", ""
    if expr.count("(") != expr.count(")"):
        return "its parentheses do not pair", ""
    return None, expr


def _expression_problem(expr: str, prefix, names, functions, constants, ordered: bool) -> str | None:
    """What is wrong with the expression ``expr`` (or several joined by commas); ``ordered``: name the first
    culprit in the order of the text (else any: the quick look of :func:`lines_problem`)."""
    if not _CHARS.fullmatch(expr):
        bad = next(c for c in expr if not _CHARS.fullmatch(c))
        return f"it holds {bad!r}, which the printer never writes"
    seq = _SEQUENCES.search(expr)
    if seq:
        return f"it holds {seq.group()!r} (a comment, trigraph, digraph, assignment, bit operator or member)"
    text, before = expr, None
    while text != before:  # whitespace before '(' dropped, however much of it
        before, text = text, text.replace(" (", "(").replace("\n(", "(").replace("\t(", "(")
    tokens = text.encode("ascii").replace(b"(", b"( ").translate(_SPLIT).decode("ascii").split()
    for token in dict.fromkeys(tokens) if ordered else set(tokens):  # each distinct name or number once
        if token == "(" or token in names or token in constants or _local(token, prefix) or _NUMBER.fullmatch(token):
            continue
        if token.endswith("("):
            if token[:-1] not in functions:
                return f"it calls {token[:-1]!r}, not a function the printer writes"
        elif token == "double":
            if len(_DOUBLE.findall(expr)) != len(_CAST.findall(expr)):
                return "'double' where it is no cast"
        elif _INDEXED.fullmatch(token):
            return f"it reads {token!r}, not one of the entry's symbols"
        elif _IDENTIFIER.fullmatch(token):
            return f"it reads {token!r}, not one of the entry's symbols, locals or constants"
        else:
            return f"it holds {token!r}, neither a name of the entry's nor a number"
    return None


def _local(name: str, prefix: str) -> bool:
    """Is ``name`` a local ``<prefix><n>``?"""
    return name.startswith(prefix) and name[len(prefix):].isdigit() and name[len(prefix):].isascii()


def lines_problem(lines: Sequence[str], **shape) -> str | None:
    """The first of ``lines`` that :func:`line_problem` refuses, named with its number (``"line 3: it
    holds ';'..."``), or None; ``shape`` as :func:`line_problem` takes it. The expressions are looked at
    together first (one scan of the text), line by line only to name the culprit."""
    exprs = []
    indent, places, prefix = shape["indent"], shape["places"], shape["prefix"]
    for k, line in enumerate(lines, 1):
        why, expr = _expression(line, indent, places, prefix)
        if why:
            return f"line {k}: {why}"
        exprs.append(expr)
    if _expression_problem(" , ".join(exprs), shape["prefix"], shape["names"], shape["functions"], shape["constants"],
                           ordered=False) is None:
        return None
    for k, line in enumerate(lines, 1):
        why = line_problem(line, **shape)
        if why:
            return f"line {k}: {why}"
    return None
