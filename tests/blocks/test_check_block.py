"""check_block over every block of the library, robots and thesis packages; and a broken block per check."""

import control
import numpy as np
import pytest

from blocks import (Block, Clock, Constant, Delay, Demux, FromArray, Gain, Integrator, Mux, Parameter, Port, Product,
                    Saturation, Sine, StateSpace, Step, Sum, TransferFunction, UniformNoise, ZeroOrderHold)
from blocks.errors import BlockError
from blocks.robots import Circle, FigureEight, Sinusoid, TrackingLaw, Unicycle
from blocks.testing import BlockCheckError, check_block
from blocks.thesis.ch2 import FormationError, IntegralSlidingTorque, ParametricUncertainty, SinusoidalTorque
from blocks.thesis.ch3 import DoubleIntegrators, DynamicRobots, FormationController, InputTransformation, Leader
from blocks.thesis.ch3.topology import figure_3_1
from blocks.thesis.ch4 import DPSMFormation, DSMFormation, KinematicDisturbance
from diagrams.scenarios.thesis.ch3 import hexagon_offsets

GRAPH = figure_3_1()
N = GRAPH.n_followers

BLOCKS = {
    "Constant": lambda: Constant([1, 2]), "Step": lambda: Step(1.0), "Sine": Sine, "Clock": Clock,
    "FromArray": lambda: FromArray([0, 1, 2], [0, 1, 4]), "Gain": lambda: Gain(2.0, size=2),
    "Gain matrix": lambda: Gain([[1, 2], [3, 4]]), "Sum": lambda: Sum("+-+"), "Product": lambda: Product("*/"),
    "Saturation": Saturation, "Mux": lambda: Mux([1, 2]), "Demux": lambda: Demux([2, 1]),
    "Integrator": lambda: Integrator([0, 1]), "ZeroOrderHold": lambda: ZeroOrderHold(0.1),
    "Delay": lambda: Delay(0.1, n=2),
    "StateSpace": lambda: StateSpace(control.ss([[-1]], [[1]], [[1]], [[0]])),
    "StateSpace discrete D": lambda: StateSpace(control.ss([[-1]], [[1]], [[1]], [[2]], 0.1)),
    "TransferFunction": lambda: TransferFunction(control.tf([1], [1, 1])),
    "UniformNoise": lambda: UniformNoise(size=2),
    "TrackingLaw": TrackingLaw, "Circle": Circle, "Sinusoid": Sinusoid, "FigureEight": FigureEight,
    "Unicycle": lambda: Unicycle(d=0.1),
    "SinusoidalTorque": SinusoidalTorque, "ParametricUncertainty": ParametricUncertainty,
    "FormationError": FormationError, "ISM": IntegralSlidingTorque,
    "FFOISM": lambda: IntegralSlidingTorque(alpha=0.8, switching="fuzzy"),
    "Leader": Leader, "DynamicRobots": lambda: DynamicRobots(N, hexagon_offsets()),
    "InputTransformation": lambda: InputTransformation(N),
    "DoubleIntegrators": lambda: DoubleIntegrators(N, hexagon_offsets()),
    "SOCA": lambda: FormationController(GRAPH, hexagon_offsets(), "SOCA"),
    "DSMC": lambda: FormationController(GRAPH, hexagon_offsets(), "DSMC"),
    "ADFOFTSMC": lambda: FormationController(GRAPH, hexagon_offsets()),
    "DSMFormation": lambda: DSMFormation(1.0, 2.0), "DPSMFormation": lambda: DPSMFormation(1.0, 2.0),
    "DPSMFormation limits": lambda: DPSMFormation(1.0, 2.0, u_max=(0.4, 1.8)),
    "KinematicDisturbance": KinematicDisturbance,
}


@pytest.mark.parametrize("make", BLOCKS.values(), ids=BLOCKS.keys())
def test_every_block_passes_check_block(make):
    report = check_block(make(), unused_dependencies="report")
    assert "contract" in report.ran and "reset" in report.ran


def test_the_exact_library_blocks_declare_no_unused_dependency():
    for name in ("Gain", "Sum", "Saturation", "Mux", "Demux", "ZeroOrderHold", "TrackingLaw", "InputTransformation"):
        assert check_block(BLOCKS[name]()).unused_dependencies == []


def test_report_says_what_was_skipped_and_why():
    report = check_block(Clock())
    assert report.skipped == {"feedthrough": "no inputs", "parameters": "no declared Parameter"}
    assert str(report).startswith("Clock: contract, reset passed (20 probes)")

    class CoSim(Block):
        cosim, sample_time = True, 0.1
    assert set(check_block(CoSim()).skipped.values()) == {
        "a co-simulation block advances itself with do_step(); there is no compute_outputs() to probe"}


def test_input_ranges_can_be_overridden_and_are_checked():
    class Root(Block):
        inputs, outputs = (Port("u"),), (Port("y"),)

        def compute_outputs(self, t, x, u):
            with np.errstate(invalid="ignore"):
                return ([np.sqrt(u[0][0])],)
    with pytest.raises(BlockCheckError, match=r"non-finite values on output\(s\) \['y'\]"):
        check_block(Root())
    assert check_block(Root(), inputs={"u": (0.0, 4.0)}).ran
    assert check_block(Root(), inputs={"u": lambda rng: [rng.uniform(1, 2)]}).ran
    with pytest.raises(BlockError, match=r"check_block: Root has no input 'v'; inputs: \['u'\]"):
        check_block(Root(), inputs={"v": (0, 1)})
    with pytest.raises(BlockError, match=r"unused_dependencies = 'no' must be 'error' or 'report'"):
        check_block(Root(), unused_dependencies="no")


# -- one deliberately broken block per check ------------------------------------------------

class WrongSize(Block):
    outputs = (Port("y", 2),)

    def compute_outputs(self, t, x, u):
        return ([1.0],)


class WrongDerivatives(Block):
    n_states = 2
    outputs = (Port("y", 2, depends_on=()),)

    def compute_outputs(self, t, x, u):
        return (x,)

    def derivatives(self, t, x, u):
        return [0.0]


class WrongUpdate(Block):
    n_dstates, sample_time = 1, 0.1
    outputs = (Port("y", depends_on=()),)

    def compute_outputs(self, t, x, u):
        return (x,)

    def update(self, t, x, u):
        return [1.0, 2.0]


class WrongIndicators(Block):
    hybrid, n_events, n_states = True, 2, 1
    outputs = (Port("y", depends_on=()),)

    def compute_outputs(self, t, x, u):
        return (x,)

    def derivatives(self, t, x, u):
        return [1.0]

    def event_indicators(self, t, x, u):
        return [x[0]]


class HiddenFeedthrough(Block):
    inputs = (Port("a"), Port("b"))
    outputs = (Port("y", depends_on=("a",)),)

    def compute_outputs(self, t, x, u):
        return ([u[0][0] + u[1][0]],)


class UnusedDependency(Block):
    inputs = (Port("a"), Port("b"))
    outputs = (Port("y"),)

    def compute_outputs(self, t, x, u):
        return ([2 * u[0][0]],)


class NoReset(Block):
    outputs = (Port("y", depends_on=()),)

    def __init__(self):
        self.k = 0

    def compute_outputs(self, t, x, u):
        self.k += 1
        return ([float(self.k)],)


class Lenient(Parameter):
    def check(self, obj, value):
        return np.asarray(value)


class AcceptsNaN(Block):
    gain = Lenient(1.0)
    outputs = (Port("y", depends_on=()),)

    def compute_outputs(self, t, x, u):
        return ([self.gain],)


@pytest.mark.parametrize("block, message", [
    (WrongSize(), r"contract: compute_outputs\(\) raised BlockError: WrongSize: compute_outputs\(\) output port 'y': "
                  r"expected size 2, got size 1"),
    (WrongDerivatives(), r"contract: derivatives\(\) raised BlockError: WrongDerivatives: derivatives\(\) returned "
                         r"1 values for 2 continuous states"),
    (WrongUpdate(), r"contract: update\(\) raised BlockError: WrongUpdate: update\(\) returned 2 values for 1 discrete"),
    (WrongIndicators(), r"event_indicators\(\) returned 1 values for 2 event indicators"),
    (HiddenFeedthrough(), r"feedthrough: output 'y' is declared not to depend on input 'b' \(depends_on\) but changed "
                          r"when only 'b' changed"),
    (UnusedDependency(), r"feedthrough: output 'y' declares a direct dependency on input 'b' that never showed over "
                         r"20 random probes"),
    (NoReset(), r"reset: start\(0\) does not reset the block: a second run of the same 20 calls after start\(\) "
                r"gave other bits"),
    (AcceptsNaN(), r"parameters: parameter gain accepted nan \(a declared Parameter must refuse it\)"),
])
def test_check_block_catches_each_defect(block, message):
    with pytest.raises(BlockCheckError, match=message) as info:
        check_block(block)
    assert info.value.block == type(block).__name__ and len(info.value.problems) >= 1


def test_unused_dependency_can_be_reported_instead():
    report = check_block(UnusedDependency(), unused_dependencies="report")
    assert report.unused_dependencies == [
        "output 'y' declares a direct dependency on input 'b' that never showed over 20 random probes "
        "(declare depends_on without it)"]


def test_one_error_lists_every_problem():
    class TwoDefects(NoReset):
        gain = Lenient(1.0)
    with pytest.raises(BlockCheckError, match=r"TwoDefects: 2 problem\(s\) found by check_block:\n  - reset: .*\n  - "
                                              r"parameters: parameter gain accepted nan"):
        check_block(TwoDefects())
