"""An input left unconnected: the error names the block, port, size, unit and description, and how to feed it."""

import pytest

from blocks import Block, Constant, Port
from diagrams import Diagram, DiagramError, simulate


class Arm(Block):
    inputs = (Port("tau", 2, "N.m", "joint torques"), Port("gain"))
    outputs = (Port("q", 2, "rad", depends_on=()),)

    def compute_outputs(self, t, x, u):
        return ([0.0, 0.0],)


def test_an_unconnected_input_says_what_it_is_and_how_to_feed_it():
    d = Diagram()
    d.add("arm", Arm())
    d.add("k", Constant(1.0))
    d.connect("k.y", "arm.gain")
    with pytest.raises(DiagramError, match=(
            r"input not connected: arm.tau. Input 'arm.tau' of Arm 'arm' \(size 2, unit 'N.m', \"joint torques\"\): "
            r"feed it, e.g. d.add\(\"arm_tau\", Constant\(\[0.0, 0.0\], unit=\"N.m\"\)\); "
            r"d.connect\(\"arm_tau.y\", \"arm.tau\"\).$")):
        simulate(d, 1.0, 0.1)


def test_an_unconnected_input_inside_a_subsystem_is_fed_in_the_subsystem():
    sub = Diagram()
    sub.add("arm", Arm())
    sub.add("k", Constant(1.0))
    sub.connect("k.y", "arm.gain")
    d = Diagram()
    d.add("robot", sub)
    with pytest.raises(DiagramError, match=r"Input 'robot/arm.tau' .* feed it, in subsystem 'robot', e.g. "
                                           r"d.add\(\"arm_tau\", .*d.connect\(\"arm_tau.y\", \"arm.tau\"\)"):
        simulate(d, 1.0, 0.1)
