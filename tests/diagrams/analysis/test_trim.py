"""diagrams.trim: equilibria against closed forms, and every refusal."""

import math

import control
import numpy as np
import pytest

from blocks import Constant, Integrator, TransferFunction
from blocks.symbolic import PlantBlock
from diagrams import Diagram, DiagramError, linearize, trim
from tests.example_plants import pendulum


def _pendulum():
    d = Diagram()
    d.add("p", PlantBlock(pendulum()))
    d.expose_input("tau", "p.tau")
    d.expose_output("angle", "p.angle")
    d.expose_output("power", "p.power")
    return d


def test_the_torque_that_holds_the_pendulum_at_an_angle():
    th = 0.6
    op = trim(_pendulum(), x=[0.5, 0.1], y={"angle": th}, free_inputs=["tau"])
    assert op.u[0] == pytest.approx(9.81 * math.sin(th), abs=1e-10)     # m g L sin(theta), m = L = 1
    np.testing.assert_allclose(op.x, [th, 0.0], atol=1e-10)
    assert op.residual < 1e-9 and op.states == ["p.state[0]", "p.state[1]"] and op.inputs == ["tau"]
    # the operating point linearises to the pendulum about theta: A[1, 0] = -g cos(theta)
    assert linearize(_pendulum(), x=op.x, u=op.u).A[1, 0] == pytest.approx(-9.81 * math.cos(th), abs=1e-9)


def test_the_states_of_a_linear_plant_at_a_held_input():
    d = Diagram()
    d.add("u", Constant(2.0))
    d.add("plant", TransferFunction(control.tf([3.0], [1.0, 2.0, 4.0])))
    d.connect("u.y", "plant.u")
    d.expose_output("y", "plant.y")
    op = trim(d, x=[5.0, -5.0])
    assert op.y[0] == pytest.approx(3.0 * 2.0 / 4.0, abs=1e-12) and np.abs(op.dx).max() < 1e-12


def test_a_fixed_state_is_held():
    op = trim(_pendulum(), x=[1.0, 0.0], fix_states=["p.state[0]"], free_inputs=["tau"])
    assert op.x[0] == 1.0 and op.u[0] == pytest.approx(9.81 * math.sin(1.0), abs=1e-10)


def _refused(match, d=None, **kw):
    with pytest.raises(DiagramError, match=match):
        trim(_pendulum() if d is None else d, **kw)


def test_refusals():
    d = Diagram()
    d.add("u", Constant(1.0))
    d.add("i", Integrator())
    d.connect("u.y", "i.u")
    _refused(r"trim found no equilibrium: the largest residual is 1 \(at d/dt i.state\[0\]\) > tol = 1e-09; ", d)
    _refused(r"trim: fixed state 'q' is not a state; states: \['p.state\[0\]', 'p.state\[1\]'\]", fix_states=["q"])
    _refused(r"trim: free input 'F' is not an exposed input; exposed inputs: \['tau'\]", free_inputs=["F"])
    _refused(r"trim: output target 'speed' is not an exposed output; exposed outputs: \['angle', 'power'\]",
             y={"speed": 1.0})
    _refused(r"trim: output target 'angle' has 2 values for size 1", y={"angle": [1.0, 2.0]}, free_inputs=["tau"])
    _refused(r"trim: nothing to solve for \(every state fixed and no free input\)", fix_states=["p"])
    _refused(r"trim needs a Diagram, got int", 3)


def test_the_dc_motor_voltage_for_a_speed_against_python_controls_find_operating_point():
    from diagrams.scenarios.examples.plants import dc_motor

    plant = dc_motor()
    d = Diagram()
    d.add("motor", PlantBlock(plant))
    d.expose_input("V", "motor.V")
    d.expose_output("speed", "motor.speed")
    op = trim(d, y={"speed": 1.0}, free_inputs=["V"])
    assert op.u[0] == pytest.approx((0.1 * 1.0 + 0.01 ** 2) / 0.01, rel=1e-12)  # (b R + K^2) / K
    num = plant.numeric()
    sys = control.nlsys(lambda t, x, u, p: np.array(num.derivatives(list(x), list(u))),
                        lambda t, x, u, p: np.array(num.outputs(list(x), list(u))), states=2, inputs=1, outputs=1)
    xe, ue = control.find_eqpt(sys, [0.0, 0.0], [0.0], y0=[1.0], iu=[], iy=[0])
    np.testing.assert_allclose(op.x, xe, rtol=1e-8)
    np.testing.assert_allclose(op.u, ue, rtol=1e-8)
