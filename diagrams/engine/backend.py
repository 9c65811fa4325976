"""Which backend evaluates a compiled diagram's symbolic blocks: Python or fused generated C.

``"python"``: every block's own Python (a symbolic block's lambdified equations).
``"c"``: the blocks that have equations are fused into generated C (:mod:`diagrams.engine.native`);
no compiler, or code the compiler refuses, is an error.
``"auto"``: C where a compiler is found, else Python, saying so once per process in one line
(:class:`NativeBackendWarning`).
"""

from __future__ import annotations

import warnings

from ..errors import DiagramError

__all__ = ["BACKENDS", "NativeBackendWarning", "choose_backend"]

BACKENDS = ("auto", "c", "python")


class NativeBackendWarning(UserWarning):
    """The ``auto`` backend fell back to Python."""


_warned = False


def choose_backend(compiled, backend: str):
    """``(backend used, FusedProgram or None)`` for ``compiled``."""
    if backend == "python":
        return "python", None
    from .native import BuildFailed, CompilerMissing, FusedProgram, fusable_forms

    forms = fusable_forms(compiled)
    if not forms:
        return "python", None
    try:
        program = FusedProgram(compiled, forms)  # reorders compiled.components (fewer runs)
        return "c", program
    except (CompilerMissing, BuildFailed) as exc:
        if backend == "c":
            raise DiagramError(f"backend 'c': {exc}") from None
        global _warned
        if not _warned:
            _warned = True
            first = str(exc).splitlines()[0]
            warnings.warn(f"C backend unavailable ({first}): running the diagram in Python", NativeBackendWarning,
                          stacklevel=5)
        return "python", None
