"""The C backend: a diagram's symbolic blocks fused into generated C (:mod:`.source`), built with
the machine's compiler and cached (:mod:`.compiler`), loaded with ctypes (:mod:`.program`), and,
for a wholly fused diagram on a fixed-step solver, the stepping loop itself in C (:mod:`.loop`)."""

from .compiler import BuildFailed, CompilerMissing, LoadFailed, find_compiler
from .loop import native_fixed_step
from .program import FusedProgram
from .source import fusable_forms

__all__ = ["BuildFailed", "CompilerMissing", "LoadFailed", "FusedProgram", "find_compiler", "fusable_forms", "native_fixed_step"]
