"""Diagrams: wiring blocks, the master scheduler, results, the thesis scenarios and their sweeps."""

from .errors import AlgebraicLoopError, AlgebraicLoopWarning, BlockContractError, DiagramError, SimulationError
from .graph import Diagram
from .engine import compile_diagram, simulate
from .results import Result
from . import metrics
from .testing import simulate_block
from .analysis import linearize, trim

__all__ = ["AlgebraicLoopError", "AlgebraicLoopWarning", "BlockContractError", "Diagram", "DiagramError", "Result",
           "SimulationError", "compile_diagram", "linearize", "metrics", "simulate", "simulate_block", "trim"]
