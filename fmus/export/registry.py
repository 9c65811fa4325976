"""The names ``python -m fmus export`` knows: the tables that installed applications register under the
entry-point group ``fmus.exportables`` (each ``name -> (module:function, one line)``, declared in the
application's ``pyproject.toml``): the framework names no application. A function is imported only when
it is exported, so listing imports nothing but the tables.

A target that is not a registered name may be written ``module:function`` itself: the function is
called without arguments and must return something :func:`fmus.export_fmu` takes (a
``SymbolicSystem``, a ``SymbolicPlant``, a block with equations, or a diagram of them).
"""

from __future__ import annotations

import importlib
import re
import warnings
from functools import cache
from importlib.metadata import entry_points

from blocks.symbolic.plant import as_identifier

__all__ = ["GROUP", "TargetFailed", "exportables", "load", "identifier"]

#: the entry-point group whose objects are tables ``name -> (module:function, one line)``
GROUP = "fmus.exportables"


@cache
def exportables() -> dict[str, tuple[str, str]]:
    """Every registered name, from the tables of :data:`GROUP` (read once); a table that cannot be loaded
    or is not such a table is left out with one warning naming it."""
    names: dict[str, tuple[str, str]] = {}
    for point in entry_points(group=GROUP):
        try:
            table = point.load()
            entries = {str(k): (str(v[0]), str(v[1])) for k, v in dict(table).items()}
        except Exception as exc:  # noqa: BLE001 - another package's table: said, not fatal
            warnings.warn(f"export targets {point.value!r} ({GROUP}): {type(exc).__name__}: {exc}; left out",
                          stacklevel=2)
            continue
        names.update(entries)
    return names


class TargetFailed(RuntimeError):
    """The function of an export target raised (not a bad target name: that is a ValueError)."""


_TARGET = re.compile(r"[A-Za-z_][\w.]*:[A-Za-z_]\w*\Z")


def identifier(target: str) -> str:
    """The default model identifier of a target: ``thesis.ch2.closed_loop`` -> ``thesis_ch2_closed_loop``,
    ``module:function`` -> ``function``."""
    return as_identifier(target.rpartition(":")[2])


def load(target: str):
    """What ``target`` (a registered name or ``module:function``) builds; ValueError if it is neither
    or cannot be imported, :class:`TargetFailed` if its function raises."""
    known = exportables()
    spec = known[target][0] if target in known else target
    if not _TARGET.match(spec):
        raise ValueError(f"unknown export target {target!r}: give a registered name ({', '.join(known)}) "
                         "or module:function")
    module_name, _, function = spec.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as error:
        raise ValueError(f"export target {target!r}: cannot import {module_name}: {error}") from None
    maker = getattr(module, function, None)
    if not callable(maker):
        raise ValueError(f"export target {target!r}: {module_name} has no function {function!r}")
    try:
        return maker()
    except Exception as exc:  # noqa: BLE001 - the target's own failure, not a bad name: said as such
        raise TargetFailed(f"export target {target!r} failed: {type(exc).__name__}: {exc}") from exc
