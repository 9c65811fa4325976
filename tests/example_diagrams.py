"""Small closed loops several test files run (not part of the library)."""

from blocks import Constant, Sum
from blocks.robots.tracking import TrackingLaw
from blocks.robots.unicycle import Unicycle
from blocks.symbolic import SymbolicBlock
from diagrams import Diagram
from tests.example_plants import oscillator, saturated_law


def loop_diagram(k_value=4.0, law=None):
    """The oscillator under a law (default: the saturated PD) of the error to a constant reference."""
    d = Diagram("loop")
    d.add("m", SymbolicBlock(oscillator(), k=k_value))
    d.add("ctrl", law or SymbolicBlock(saturated_law()))
    d.add("ref", Constant(0.25))
    d.add("err", Sum("+-"))
    d.connect("m.pos", "err.u1")
    d.connect("ref.y", "err.u2")
    d.connect("err.y", "ctrl.e")
    d.connect("ctrl.F", "m.F")
    return d


def tracking_diagram(reference):
    """A unicycle from (0.5, -0.5, 0) under the tracking law of ``reference`` (outputs q and U)."""
    d = Diagram("tracking")
    d.add("ref", reference)
    d.add("law", TrackingLaw())
    d.add("robot", Unicycle(q0=(0.5, -0.5, 0.0)))
    d.connect("ref.q", "law.q_r")
    d.connect("ref.U", "law.U_r")
    d.connect("robot.q", "law.q")
    d.connect("law.U", "robot.U")
    return d
