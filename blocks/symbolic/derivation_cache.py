"""Slow sympy derivations (``trigsimp``, ``factor``, solving) kept on disk, so that a later process
reads their result instead of deriving it again.

:func:`kept` stores the expressions' ``srepr`` in ``cache_dir("derivations")/<key>.txt``, ``key`` a
hash of the derivation's name, sympy's version and the source of every module of ``blocks`` (the
derivation and whatever it builds on: a changed model is a new key). A result is stored only if its
text reads back as the same expressions.

A text is read back by :func:`blocks.untrusted.srepr.read_srepr`, which builds sympy constructors from an
allow-list with literal arguments and evaluates nothing: a planted text that would run code is refused
(said once) and the entry derived again, as is a file that cannot be read or is not the user's alone
(:mod:`.disk_cache`). An expression of a class the reader does not know is derived in every process
(never stored).
"""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Callable, Sequence

import sympy as sp

from ..untrusted.srepr import SreprError, read_srepr
from .disk_cache import cache_dir, digest, read_entry, refused, source_version, write_atomically

__all__ = ["kept"]


@cache
def _code_version() -> str:
    """sympy's version and the text of every module of ``blocks``."""
    return source_version(Path(__file__).parents[1], "**/*.py", sp.__version__)


def kept(name: str, derive: Callable[[], Sequence[sp.Basic]]) -> tuple:
    """The expressions ``derive()`` gives, read from the cache where a process derived them before."""
    key = digest(f"{name}\0{_code_version()}")
    folder = cache_dir("derivations")
    if folder is None:  # not the user's alone: not used (said once)
        return tuple(derive())
    path = folder / f"{key}.txt"
    data = read_entry(path)
    if data is not None:
        try:
            got = read_srepr(data.decode("utf-8"))
            if isinstance(got, tuple):
                return got
            refused(path, f"it holds a {type(got).__name__}, not a tuple of expressions")
        except (SreprError, UnicodeDecodeError) as exc:
            refused(path, str(exc))
    exprs = tuple(derive())
    text = sp.srepr(exprs)
    try:
        same = read_srepr(text) == exprs
    except SreprError:  # a class not on the reader's allow-list: not stored
        same = False
    if same:
        write_atomically(path, text.encode("utf-8"))
    return exprs
