"""Blocks: the FMI-style block contract (:mod:`.core`) and the block library.

Where things live (``blocks/README.md`` says more): :mod:`.library` domain-free blocks by kind;
:mod:`.symbolic` models written once as sympy equations; :mod:`.operators` fractional and fuzzy
numerics; :mod:`.robots` the robot domain; :mod:`.thesis` each chapter's laws and blocks.
"""

from .core import Block, BlockError, Parameter, ParameterError, Port, TerminateSimulation
from .library import (PID, Abs, Chirp, Clock, Constant, DeadZone, Delay, Demux, FromArray, Function, Gain, Integrator,
                      Lookup1D, Lookup2D, MinMax, Mux, Offset, Product, Pulse, Quantizer, Ramp, RateLimiter, Relay, Saturation,
                      Sign, Sine, StateSpace, Step, Sum, Switch, TransferFunction, TransportDelay, UniformNoise,
                      WhiteNoise, ZeroOrderHold)

__all__ = [
    "Block", "BlockError", "Parameter", "ParameterError", "Port", "TerminateSimulation",
    "Clock", "Constant", "FromArray", "Sine", "Step",
    "Gain", "Offset", "Product", "Saturation", "Sum", "Demux", "Mux",
    "Delay", "Integrator", "ZeroOrderHold", "StateSpace", "TransferFunction", "UniformNoise",
    "Ramp", "Pulse", "Chirp", "WhiteNoise", "PID", "RateLimiter", "DeadZone", "Quantizer", "Switch", "MinMax",
    "Abs", "Sign", "Relay", "Lookup1D", "Lookup2D", "TransportDelay", "Function",
]
