"""Models written once as sympy equations: the model (:mod:`.plant`), its block (:mod:`.block`) and
their C code (:mod:`.ccode`; text such as names and messages enters C through :mod:`.c_text` only), and
a whole model for export (:mod:`.system`).

The same expressions give the block's numeric functions, the fused C of a compiled diagram
(``diagrams.engine.native``) and the C code of an exported FMU (:mod:`fmus.export`), so none can
drift apart.
"""

from .block import PlantBlock, SymbolicBlock
from .replicate import Replicas, replicate
from .system import SymbolicSystem
from .plant import (Constraint, Dependency, Input, NumericPlant, Output, PortLayout, PortSpec, Scalar, State,
                    SymbolicParameter, SymbolicPlant)

__all__ = ["PlantBlock", "SymbolicBlock", "Replicas", "replicate", "Constraint", "Dependency", "Input", "NumericPlant", "Output", "PortLayout", "PortSpec",
           "Scalar", "State", "SymbolicParameter", "SymbolicPlant", "SymbolicSystem"]
