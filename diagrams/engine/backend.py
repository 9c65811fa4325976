"""Which backend evaluates a compiled diagram's symbolic blocks: Python or fused generated C.

``"python"``: every block's own Python (a symbolic block's lambdified equations).
``"c"``: the blocks that have equations are fused into generated C (:mod:`diagrams.engine.native`);
no compiler, code the compiler refuses, or a library that cannot be loaded is an error naming the cause.
``"auto"``: C where a compiler is found and fusing pays (:func:`worth_fusing`), else Python; a
missing compiler, or a library that cannot be built or loaded, is said once per process in one line
(:class:`NativeBackendWarning`) and the diagram runs in Python.
"""

from __future__ import annotations

import warnings

from ..errors import DiagramError

__all__ = ["BACKENDS", "NativeBackendWarning", "choose_backend"]

BACKENDS = ("auto", "c", "python")


class NativeBackendWarning(UserWarning):
    """The ``auto`` backend fell back to Python."""


_warned = False


def worth_fusing(source) -> bool:
    """Does C pay here? Where the whole diagram is fused, or some run fuses two blocks or more; a
    mixed diagram whose runs are single blocks pays a C call for each Python call it saves."""
    return source.whole or any(len(run.blocks) > 1 for run in source.runs)


def choose_backend(compiled, backend: str):
    """``(backend used, FusedProgram or None)`` for ``compiled``."""
    if backend == "python":
        return "python", None
    from .native import BuildFailed, CompilerMissing, FusedProgram, LoadFailed, fusable_forms
    from .native.source import FusedSource, cluster

    forms = fusable_forms(compiled)
    if not forms:
        return "python", None
    source = FusedSource(compiled, forms, cluster(compiled, forms))
    if backend == "auto" and not worth_fusing(source):
        return "python", None
    try:
        program = FusedProgram(compiled, forms, source)  # reorders compiled.components (fewer runs)
        return "c", program
    except (CompilerMissing, BuildFailed, LoadFailed) as exc:
        if backend == "c":
            raise DiagramError(f"backend 'c': {exc}") from None
        global _warned
        if not _warned:
            _warned = True
            first = str(exc).splitlines()[0]
            warnings.warn(f"C backend unavailable ({first}): running the diagram in Python", NativeBackendWarning,
                          stacklevel=5)
        return "python", None
