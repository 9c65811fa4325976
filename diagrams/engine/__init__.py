"""The simulation engine: a diagram compiled to straight-line Python, and the master that runs it.

``compile`` flattens and orders a diagram, ``codegen`` writes its step functions, ``loops``
solves its algebraic loops, ``run`` is one run's specification, ``master`` integrates it
(``simulate``), ``events`` does so for hybrid blocks, ``cosim`` steps co-simulation blocks.
"""

from .compile import Compiled, compile_diagram
from .master import simulate

__all__ = ["Compiled", "compile_diagram", "simulate"]
