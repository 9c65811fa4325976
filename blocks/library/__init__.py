"""Domain-free blocks, by kind: sources, arithmetic, routing, dynamic, lti, noise."""

from .arithmetic import Gain, Offset, Product, Saturation, Sum
from .dynamic import Delay, Integrator, ZeroOrderHold
from .lti import StateSpace, TransferFunction
from .noise import UniformNoise
from .routing import Demux, Mux
from .sources import Clock, Constant, FromArray, Sine, Step

__all__ = ["Gain", "Offset", "Product", "Saturation", "Sum", "Delay", "Integrator", "ZeroOrderHold",
           "StateSpace", "TransferFunction", "UniformNoise", "Demux", "Mux",
           "Clock", "Constant", "FromArray", "Sine", "Step"]
