"""Domain-free blocks, by kind: sources, arithmetic, routing, dynamic, lti, noise; the control toolbox:
pid, discontinuities, relay, lookup, transport_delay, function."""

from .arithmetic import Gain, Offset, Product, Saturation, Sum
from .discontinuities import Abs, DeadZone, MinMax, Quantizer, RateLimiter, Sign, Switch
from .dynamic import Delay, Integrator, ZeroOrderHold
from .function import Function
from .lookup import Lookup1D, Lookup2D
from .lti import StateSpace, TransferFunction
from .noise import UniformNoise, WhiteNoise
from .pid import PID
from .relay import Relay
from .routing import Demux, Mux
from .sources import Chirp, Clock, Constant, FromArray, Pulse, Ramp, Sine, Step
from .transport_delay import TransportDelay

__all__ = ["Gain", "Offset", "Product", "Saturation", "Sum", "Delay", "Integrator", "ZeroOrderHold",
           "StateSpace", "TransferFunction", "UniformNoise", "WhiteNoise", "Demux", "Mux",
           "Clock", "Constant", "FromArray", "Sine", "Step", "Ramp", "Pulse", "Chirp",
           "PID", "RateLimiter", "DeadZone", "Quantizer", "Switch", "MinMax", "Abs", "Sign", "Relay",
           "Lookup1D", "Lookup2D", "TransportDelay", "Function"]
