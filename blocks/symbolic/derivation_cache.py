"""Slow sympy derivations (``trigsimp``, ``factor``, solving) kept on disk, so that a later process
reads their result instead of deriving it again.

:func:`kept` stores the expressions' ``srepr`` in ``cache_dir("derivations")/<key>.txt``, ``key`` a
hash of the derivation's name, sympy's version and the source of every module of ``blocks`` (the
derivation and whatever it builds on: a changed model is a new key). A result is stored only if its
text reads back as the same expressions; a file that cannot be read is derived again.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Callable, Sequence

import sympy as sp

from .disk_cache import cache_dir, digest, source_version, write_atomically

__all__ = ["kept"]


@cache
def _code_version() -> str:
    """sympy's version and the text of every module of ``blocks``."""
    return source_version(Path(__file__).parents[1], "**/*.py", sp.__version__)


@cache
def _names() -> dict:
    """What an ``srepr`` text names: sympy's classes (``ExprCondPair`` is not exported) and names."""
    classes, todo = {}, [sp.Basic]
    while todo:
        cls = todo.pop()
        for sub in cls.__subclasses__():
            if sub.__name__ not in classes:
                classes[sub.__name__] = sub
                todo.append(sub)
    return {**classes, **vars(sp)}


def _read(text: str) -> tuple:
    """The expressions an ``srepr`` text writes (sympy's names only)."""
    return tuple(eval(text, {"__builtins__": {}}, _names()))  # noqa: S307 - our own cache's text


def kept(name: str, derive: Callable[[], Sequence[sp.Basic]]) -> tuple:
    """The expressions ``derive()`` gives, read from the cache where a process derived them before."""
    key = digest(f"{name}\0{_code_version()}")
    path = cache_dir("derivations") / f"{key}.txt"
    try:
        return _read(path.read_text(encoding="utf-8"))
    except Exception:  # noqa: BLE001 - missing, partial or foreign: derive it again
        pass
    exprs = tuple(derive())
    text = sp.srepr(exprs)
    if _read(text) == exprs:
        write_atomically(path, text.encode("utf-8"))
    return exprs
