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
printed under other options, another sympy or a changed printer is a new key. A file that cannot be
read is derived again.
"""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path
from typing import Callable, Sequence

import sympy as sp

from .disk_cache import cache_dir, digest as _digest, source_version, write_atomically

__all__ = ["fingerprint", "cached"]


def fingerprint(exprs: Sequence[sp.Basic]) -> list[str]:
    """One hex digest per expression of ``exprs``: equal for equal expression trees, different otherwise."""
    memo: dict[int, tuple[str, object]] = {}  # id -> (digest, the node: kept alive so that its id stays its own)

    def walk(e) -> str:
        got = memo.get(id(e))
        if got is not None:
            return got[0]
        args = e.args if isinstance(e, sp.Basic) else ()
        text = f"{type(e).__name__}({','.join(walk(a) for a in args)})" if args else (
            sp.srepr(e) if isinstance(e, sp.Basic) else f"{type(e).__name__}:{e!r}")
        memo[id(e)] = digest = _digest(text), e
        return digest[0]

    return [walk(e) for e in exprs]


@cache
def _code_version() -> str:
    """sympy's version and the text of this package's modules (the printer, the functions it prints)."""
    return source_version(Path(__file__).parent, "*.py", sp.__version__)


def cached(exprs: Sequence[sp.Basic], options: tuple, derive: Callable[[], list[str]]) -> list[str]:
    """The C lines of ``exprs`` printed with ``options`` (anything with a stable ``repr``): read from the
    cache, or ``derive()`` d and stored."""
    key = _digest(repr((_code_version(), options, fingerprint(exprs))))
    path = cache_dir("statements") / f"{key}.json"
    try:
        lines = json.loads(path.read_bytes())
        if isinstance(lines, list) and all(isinstance(line, str) for line in lines):
            return lines
    except (OSError, ValueError):
        pass
    lines = derive()
    write_atomically(path, json.dumps(lines).encode())
    return lines
