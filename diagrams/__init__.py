"""Diagrams: wiring blocks, the master scheduler, results, the thesis scenarios and their sweeps."""

from .graph import AlgebraicLoopError, Diagram, DiagramError
from .compile import compile_diagram
from .master import SimulationError, simulate
from .results import Result
from . import metrics

__all__ = ["AlgebraicLoopError", "Diagram", "DiagramError", "Result", "SimulationError",
           "compile_diagram", "metrics", "simulate"]
