"""Two zoo Integrator FMUs in a feedback loop, ``a' = -b``, ``b' = a`` (``a(0) = 1``: cos and sin), as the
coupling tests build it: blocks ``a``, ``b`` (co-simulation, step ``h``) and the Gain ``minus``."""

from blocks import Gain
from diagrams import Diagram
from fmus import FmuBlock

__all__ = ["integrator_loop"]


def integrator_loop(zoo, version: str, h: float) -> Diagram:
    """The loop of two Integrators of FMI ``version`` from the session's ``zoo``; ``a`` is added first."""
    d = Diagram()
    d.add("a", FmuBlock(zoo[("Integrator", version)], interface="cs", step_size=h, start={"x": 1.0}))
    d.add("b", FmuBlock(zoo[("Integrator", version)], interface="cs", step_size=h))
    d.add("minus", Gain(-1.0))
    d.connect("b.x", "minus.u", check_units=False)
    d.connect("minus.y", "a.u", check_units=False)
    d.connect("a.x", "b.u", check_units=False)
    return d
