"""Parameters refuse NaN, inf, wrong types and wrong shapes, naming the block, the parameter and the value."""

import control
import numpy as np
import pytest

from blocks import (Block, Constant, Delay, FromArray, Gain, Integrator, Parameter, ParameterError, Product,
                    Saturation, Sine, StateSpace, Step, Sum, TransferFunction, UniformNoise, ZeroOrderHold)
from blocks.core import check_parameter
from blocks.robots import Circle, FigureEight, Sinusoid, TrackingLaw, Unicycle
from blocks.thesis.ch2 import FormationError, IntegralSlidingTorque, ParametricUncertainty, SinusoidalTorque
from blocks.thesis.ch3 import DoubleIntegrators, DynamicRobots, FormationController, InputTransformation, Leader
from blocks.thesis.ch3.topology import figure_3_1
from blocks.thesis.ch4 import DPSMFormation, DSMFormation, KinematicDisturbance

nan, inf = float("nan"), float("inf")
GRAPH = figure_3_1()
OFF = np.zeros((GRAPH.n_followers, 2))


class Vec(Block):
    w = Parameter(np.zeros(2), size=2)
    M = Parameter(np.eye(2), shape=(None, 2))
    n = Parameter(1, integer=True, low=1)
    s = Parameter(1.0)


@pytest.mark.parametrize("name, value, message", [
    ("s", [1, 2], r"Vec: parameter s = \[1, 2\] must be a scalar, got shape \(2,\)"),
    ("s", "two", r"Vec: parameter s = 'two' must be a real number, got str"),
    ("s", True, r"Vec: parameter s = True must be a real number, got bool"),
    ("s", None, r"Vec: parameter s = None must be a real number, got NoneType"),
    ("s", 1j, r"Vec: parameter s = 1j must be a real number, got complex"),
    ("s", np.float64(nan), r"Vec: parameter s = nan must be finite"),
    ("s", -inf, r"Vec: parameter s = -inf must be finite"),
    ("w", 1.0, r"Vec: parameter w = 1.0 must be shape \(2,\), got shape \(\)"),
    ("w", [1, 2, 3], r"Vec: parameter w = \[1, 2, 3\] must be shape \(2,\), got shape \(3,\)"),
    ("w", [1, nan], r"Vec: parameter w = \[1, nan\] must be finite"),
    ("w", ["a", "b"], r"Vec: parameter w = \['a', 'b'\] must be a real number \(or an array of them\), got elements"),
    ("M", [[1, 2, 3]], r"Vec: parameter M = \[\[1, 2, 3\]\] must be shape \(n, 2\), got shape \(1, 3\)"),
    ("M", [[1], [1, 2]], r"Vec: parameter M = \[\[1\], \[1, 2\]\] must be a real number or an array of them"),
    ("n", 1.5, r"Vec: parameter n = 1.5 must be an integer"),
    ("n", 0, r"Vec: parameter n = 0 must be >= 1"),
])
def test_parameter_refuses_by_name(name, value, message):
    with pytest.raises(ParameterError, match=message):
        setattr(Vec(), name, value)


def test_parameter_accepts_its_shapes_and_reads_from_the_instance_dict():
    b = Vec()
    b.w, b.M, b.n, b.s = [1.0, 2.0], np.ones((3, 2)), 4, np.float64(2.5)
    assert b.__dict__["w"] == [1.0, 2.0] and b.n == 4 and b.s == 2.5
    assert Vec().s == 1.0 and type(Vec).__dict__ is not None and isinstance(Vec.s, Parameter)
    assert not hasattr(Parameter, "__set__")  # non-data: reads never go through the descriptor


def test_check_parameter_uses_the_declared_spec_and_returns_floats():
    b = Vec()
    assert check_parameter(b, "s", 2) == 2.0 and type(check_parameter(b, "s", 2)) is float
    assert check_parameter(b, "n", 3.0) == 3 and type(check_parameter(b, "n", 3.0)) is int
    assert check_parameter(b, "x", [1, 2], shape=None).tolist() == [1.0, 2.0]
    with pytest.raises(TypeError, match=r"Vec\.s is a declared Parameter"):
        check_parameter(b, "s", 1.0, shape=None)
    with pytest.raises(ParameterError, match=r"Vec: parameter x = nan must be finite"):
        check_parameter(b, "x", nan)


CONSTRUCTORS = [
    # library
    (lambda: Constant(nan), r"Constant: parameter value = nan must be finite"),
    (lambda: Constant("a"), r"Constant: parameter value = 'a' must be a real number"),
    (lambda: Step(after=nan), r"Step: parameter after = nan must be finite"),
    (lambda: Step(t_step=inf), r"Step: parameter t_step = inf must be finite"),
    (lambda: Step(size=1.5), r"Step: parameter size = 1.5 must be an integer"),
    (lambda: Sine(amplitude=inf), r"Sine: parameter amplitude = inf must be finite"),
    (lambda: Sine(omega="1"), r"Sine: parameter omega = '1' must be a real number, got str"),
    (lambda: Sine(phase=[1, 2]), r"Sine: parameter phase = \[1, 2\] must be a scalar"),
    (lambda: FromArray([0, 1], [1, nan]), r"FromArray: parameter values = \[1, nan\] must be finite"),
    (lambda: FromArray([0, nan], [1, 2]), r"FromArray: parameter time = \[0, nan\] must be finite"),
    (lambda: Gain(nan), r"Gain: parameter k = nan must be finite"),
    (lambda: Gain("two"), r"Gain: parameter k = 'two' must be a real number"),
    (lambda: Gain(True), r"Gain: parameter k = True must be a real number .*got bool"),
    (lambda: Gain([[1, nan]]), r"Gain: parameter k = \[\[1, nan\]\] must be finite"),
    (lambda: Gain(2, size="2"), r"Gain: parameter size = '2' must be an integer, got str"),
    (lambda: Sum("++", size=nan), r"Sum: parameter size = nan must be finite"),
    (lambda: Product("**", size=0), r"Product: parameter size = 0 must be >= 1"),
    (lambda: Saturation(nan, 1), r"Saturation: parameter lower = nan must be finite"),
    (lambda: Saturation(0, "1"), r"Saturation: parameter upper = '1' must be a real number"),
    (lambda: Integrator([1, inf]), r"Integrator: parameter x0 = \[1, inf\] must be finite"),
    (lambda: ZeroOrderHold(nan), r"ZeroOrderHold: parameter sample_time = nan must be finite"),
    (lambda: ZeroOrderHold(0.1, offset=nan), r"ZeroOrderHold: parameter offset = nan must be finite"),
    (lambda: Delay(nan), r"Delay: parameter sample_time = nan must be finite"),
    (lambda: Delay(0.1, x0=nan), r"Delay: parameter x0 = nan must be finite"),
    (lambda: Delay(0.1, size=True), r"Delay: parameter size = True must be an integer, got bool"),
    (lambda: StateSpace(control.ss([[nan]], [[1]], [[1]], [[0]])), r"StateSpace: parameter A = \[\[nan\]\] must be finite"),
    (lambda: StateSpace(control.ss([[1]], [[1]], [[1]], [[0]]), x0=[nan]), r"StateSpace: parameter x0 = \[nan\] must be finite"),
    (lambda: TransferFunction(control.tf([nan], [1, 1])), r"TransferFunction: parameter num = \[nan\] must be finite"),
    (lambda: TransferFunction(control.tf([1], [1, inf])), r"TransferFunction: parameter den = \[ ?1\., inf\] must be finite"),
    (lambda: UniformNoise(high=inf), r"UniformNoise: parameter high = inf must be finite"),
    (lambda: UniformNoise(seed=1.5), r"UniformNoise: parameter seed = 1.5 must be an integer"),
    (lambda: UniformNoise(offset=nan), r"UniformNoise: parameter offset = nan must be finite"),
    # robots
    (lambda: TrackingLaw(kx=nan), r"TrackingLaw: parameter kx = nan must be finite"),
    (lambda: TrackingLaw(ky="a"), r"TrackingLaw: parameter ky = 'a' must be a real number"),
    (lambda: Circle(omega=nan), r"Circle: parameter omega = nan must be finite"),
    (lambda: Circle(center=(nan, 0)), r"Circle: parameter center = \(nan, 0\) must be finite"),
    (lambda: Circle(center=(0, 0, 0)), r"Circle: parameter center = \(0, 0, 0\) must be shape \(2,\)"),
    (lambda: Sinusoid(amplitude=nan), r"Sinusoid: parameter amplitude = nan must be finite"),
    (lambda: FigureEight(a=inf), r"FigureEight: parameter a = inf must be finite"),
    (lambda: Unicycle(q0=(nan, 0, 0)), r"Unicycle: parameter q0 = \(nan, 0, 0\) must be finite"),
    (lambda: Unicycle(d=True), r"Unicycle: parameter d = True must be a real number, got bool"),
    # chapter 2
    (lambda: SinusoidalTorque(amplitude=nan), r"SinusoidalTorque: parameter amplitude = nan must be finite"),
    (lambda: ParametricUncertainty(scale=nan), r"ParametricUncertainty: parameter scale = nan must be finite"),
    (lambda: FormationError(theta_d0=nan), r"FormationError: parameter theta_d0 = nan must be finite"),
    (lambda: FormationError(k1=nan), r"FormationError: parameter k1 = nan must be finite"),
    (lambda: IntegralSlidingTorque(K=(nan, 1)), r"IntegralSlidingTorque: parameter K = \(nan, 1\) must be finite"),
    (lambda: IntegralSlidingTorque(m=nan), r"IntegralSlidingTorque: parameter m = nan must be finite"),
    (lambda: IntegralSlidingTorque(alpha=0.5, s_fast=nan), r"IntegralSlidingTorque: parameter s_fast = nan must be finite"),
    # chapter 3
    (lambda: Leader(w=nan), r"Leader: parameter w = nan must be finite"),
    (lambda: Leader(z0=(0, 0, 0)), r"Leader: parameter z0 = \(0, 0, 0\) must be shape \(2,\)"),
    (lambda: DynamicRobots(GRAPH.n_followers, OFF, theta0=nan), r"DynamicRobots: parameter theta0 = nan must be finite"),
    (lambda: InputTransformation(nan), r"InputTransformation: parameter n = nan must be finite"),
    (lambda: DoubleIntegrators(2, [[0, 0], [0, nan]]), r"DoubleIntegrators: parameter z0 = \[\[0, 0\], \[0, nan\]\] must be finite"),
    (lambda: FormationController(GRAPH, OFF, sample_time=nan), r"FormationController: parameter sample_time = nan must be finite"),
    (lambda: FormationController(GRAPH, OFF, "SOCA", kp=nan), r"FormationController: parameter kp = nan must be finite"),
    (lambda: FormationController(GRAPH, OFF, bound0=inf), r"FormationController: parameter bound0 = inf must be finite"),
    # chapter 4
    (lambda: DSMFormation(nan, 0.0), r"DSMFormation: parameter L_d = nan must be finite"),
    (lambda: DSMFormation(1.0, nan), r"DSMFormation: parameter psi_d = nan must be finite"),
    (lambda: DSMFormation(1.0, 0.0, u_max=(nan, 1)), r"DSMFormation: parameter u_max = \(nan, 1\) must be finite"),
    (lambda: DSMFormation(1.0, 0.0, C=np.full((2, 3), nan)), r"DSMFormation: C must be finite"),
    (lambda: DPSMFormation(1.0, 0.0, Q=nan), r"DPSMFormation: Q must be finite, got nan"),
    (lambda: DPSMFormation(1.0, 0.0, u_max=(nan, 1)), r"DPSMFormation: u_max must be 2 numbers"),
    (lambda: KinematicDisturbance(frequency=nan), r"KinematicDisturbance: parameter frequency = nan must be finite"),
]


@pytest.mark.parametrize("make, message", CONSTRUCTORS)
def test_constructors_refuse_bad_numbers_by_name(make, message):
    with pytest.raises(ParameterError, match=message):
        make()
