"""Blocks: the FMI-style block contract (:mod:`.core`) and the block library.

Where things live (``blocks/README.md`` says more): :mod:`.library` domain-free blocks by kind;
:mod:`.symbolic` models written once as sympy equations; :mod:`.operators` fractional and fuzzy
numerics; :mod:`.robots` the robot domain; :mod:`.thesis` each chapter's laws and blocks.
"""

from .core import Block, BlockError, Parameter, ParameterError, Port, TerminateSimulation
from .library import (Clock, Constant, Delay, Demux, FromArray, Gain, Integrator, Mux, Offset, Product, Saturation, Sine,
                      StateSpace, Step, Sum, TransferFunction, UniformNoise, ZeroOrderHold)

__all__ = [
    "Block", "BlockError", "Parameter", "ParameterError", "Port", "TerminateSimulation",
    "Clock", "Constant", "FromArray", "Sine", "Step",
    "Gain", "Offset", "Product", "Saturation", "Sum", "Demux", "Mux",
    "Delay", "Integrator", "ZeroOrderHold", "StateSpace", "TransferFunction", "UniformNoise",
]
