"""C statements of sympy expressions kept on disk, so that a later process does not derive them again.

``sympy.cse`` and the C printing of a large law cost seconds (chapter 3's hexagon, five models and
672 expressions: 2.2 s), paid again by every process that fuses or exports it. :func:`cached` keeps
their lines in ``cache_dir("statements")/<key>.json``, ``key`` a hash of

* the expressions' *fingerprint*: bottom up, each node's class name and its children's fingerprints,
  each leaf's ``srepr`` (a symbol's assumptions, a float's digits), hashed once per distinct subtree
  object (the expressions share most of theirs): 40 ms for the hexagon, where ``srepr`` of the
  same expressions takes 1.3 s;
* the call's options (destinations, prefix, indent, renaming);
* sympy's version and the source of this package (its printer and its functions' C).

Two different expressions never share a key (the fingerprint encodes the whole tree); an expression
printed under other options, another sympy or a changed printer is a new key.

The lines go verbatim into generated C, so what is read back is checked before use: the file must be the
user's alone (:mod:`.disk_cache`), and each line the shape the printer writes over the names of the
entry's expressions (the caller's ``check``: :mod:`blocks.untrusted.c_lines`). A file that cannot be
read or fails a check is refused (said once) and derived again.
"""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path
from typing import Callable, Sequence

import sympy as sp

from .disk_cache import cache_dir, digest as _digest, read_entry, refused, source_version, write_atomically

__all__ = ["fingerprint", "cached"]


def fingerprint(exprs: Sequence[sp.Basic], names: set | None = None) -> list[str]:
    """One hex digest per expression of ``exprs``: equal for equal expression trees, different otherwise.
    ``names``, if given, gains the name of every symbol (``x``) and indexed element (``p[3]``) found, not
    the arrays' own names (``p``: the C reads an array's elements, never its address)."""
    memo: dict[int, tuple[str, object]] = {}  # id -> (digest, the node: kept alive so that its id stays its own)
    arrays: set[str] = set()

    def walk(e) -> str:
        got = memo.get(id(e))
        if got is not None:
            return got[0]
        if names is not None:
            if isinstance(e, sp.Symbol):
                names.add(e.name)
            elif isinstance(e, sp.Indexed):
                names.add(str(e))
            elif isinstance(e, sp.IndexedBase):
                arrays.add(str(e.label))
        args = e.args if isinstance(e, sp.Basic) else ()
        text = f"{type(e).__name__}({','.join(walk(a) for a in args)})" if args else (
            sp.srepr(e) if isinstance(e, sp.Basic) else f"{type(e).__name__}:{e!r}")
        memo[id(e)] = digest = _digest(text), e
        return digest[0]

    digests = [walk(e) for e in exprs]
    if names is not None:
        names -= arrays
    return digests


@cache
def _code_version() -> str:
    """sympy's version and the text of this package's modules (the printer, the functions it prints)."""
    return source_version(Path(__file__).parent, "*.py", sp.__version__)


def cached(exprs: Sequence[sp.Basic], options: tuple, derive: Callable[[], list[str]],
           check: Callable[[list[str], set], str | None]) -> list[str]:
    """The C lines of ``exprs`` printed with ``options`` (anything with a stable ``repr``): read from the
    cache, or ``derive()`` d and stored. ``check(lines, names)`` (``names``: the expressions' symbols'
    names) says what is wrong with lines, or None: lines read back that fail are refused and derived
    again, derived lines that fail are not stored."""
    names: set[str] = set()
    key = _digest(repr((_code_version(), options, fingerprint(exprs, names))))
    folder = cache_dir("statements")
    if folder is None:  # not the user's alone: not used (said once)
        return derive()
    path = folder / f"{key}.json"
    data = read_entry(path)
    if data is not None:
        try:
            lines = json.loads(data)
            why = check(lines, names) if isinstance(lines, list) and all(isinstance(line, str) for line in lines) \
                else "it is not a list of lines"
        except ValueError as exc:  # JSONDecodeError, UnicodeDecodeError
            why = f"it is not JSON: {exc}"
        if why is None:
            return lines
        refused(path, why)
    lines = derive()
    if check(lines, names) is None:
        write_atomically(path, json.dumps(lines).encode())
    return lines
