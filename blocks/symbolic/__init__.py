"""Models written once as sympy equations: the model (:mod:`.plant`) and its block (:mod:`.block`).

The same expressions give the block's numeric functions and the C code of an exported FMU
(:mod:`fmus.export`), so the two cannot drift apart.
"""

from .block import PlantBlock
from .plant import (Constraint, Dependency, Input, NumericPlant, Output, PortLayout, PortSpec, Scalar, State,
                    SymbolicParameter, SymbolicPlant)

__all__ = ["PlantBlock", "Constraint", "Dependency", "Input", "NumericPlant", "Output", "PortLayout", "PortSpec",
           "Scalar", "State", "SymbolicParameter", "SymbolicPlant"]
