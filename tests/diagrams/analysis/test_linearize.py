"""diagrams.linearize: the thesis plants against python-control's own linearize, a linear loop against
control.interconnect, closed forms, finite differences of plain blocks, and every refusal."""

import math

import control
import numpy as np
import pytest

from blocks import (PID, Block, Function, Gain, Integrator, Port, Relay, Saturation, Sum, TransferFunction,
                    TransportDelay, ZeroOrderHold)
from blocks.robots.models import PLANTS
from blocks.symbolic import PlantBlock
from diagrams import AlgebraicLoopError, Diagram, DiagramError, linearize
from tests.example_plants import pendulum


def _open(plant_block, name="plant"):
    """A diagram of one block with every input and output exposed under the port's name."""
    d = Diagram(name)
    d.add("p", plant_block)
    for port in plant_block.inputs:
        d.expose_input(port.name, f"p.{port.name}")
    for port in plant_block.outputs:
        d.expose_output(port.name, f"p.{port.name}")
    return d


@pytest.mark.parametrize("name", sorted(PLANTS))
def test_every_thesis_plant_against_python_controls_linearize(name):
    plant = PLANTS[name]()
    blk = PlantBlock(plant)
    num = plant.numeric()
    rng = np.random.default_rng(7)
    x = rng.uniform(-1, 1, plant.n_states)
    u = rng.uniform(-1, 1, plant.n_inputs)
    sys = linearize(_open(blk, name), x=x, u=u)
    ref = control.linearize(control.nlsys(lambda t, x, u, p: np.array(num.derivatives(list(x), list(u))),
                                          lambda t, x, u, p: np.array(num.outputs(list(x), list(u))),
                                          states=plant.n_states, inputs=plant.n_inputs, outputs=plant.n_outputs),
                            x, u)
    for ours, theirs in zip((sys.A, sys.B, sys.C, sys.D), (ref.A, ref.B, ref.C, ref.D)):
        np.testing.assert_allclose(ours, theirs, atol=2e-5 * max(1.0, np.abs(theirs).max()))
    assert sys.jacobians == {"p": "exact"} and sys.nstates == plant.n_states
    assert sys.state_labels[0] == "p.state[0]" and sys.input_labels[0].startswith(blk.inputs[0].name)


def test_the_unicycle_at_a_heading_is_the_hand_derived_jacobian():
    d_look, th, v, w = 0.1, 0.7, 0.5, -0.3
    sys = linearize(_open(PlantBlock(PLANTS["unicycle"](d=d_look))), x=[0.0, 0.0, th], u={"v": v, "w": w})
    A = np.zeros((3, 3))
    A[0, 2] = -v * math.sin(th) - d_look * w * math.cos(th)
    A[1, 2] = v * math.cos(th) - d_look * w * math.sin(th)
    B = [[math.cos(th), -d_look * math.sin(th)], [math.sin(th), d_look * math.cos(th)], [0.0, 1.0]]
    np.testing.assert_allclose(sys.A, A, atol=1e-15)
    np.testing.assert_allclose(sys.B, B, atol=1e-15)


def test_the_inverted_pendulum_closed_form():
    g, L, m, c = 9.81, 1.0, 1.0, 0.1
    sys = linearize(_open(PlantBlock(pendulum())), x=[math.pi, 0.3], u={"tau": 0.2})
    np.testing.assert_allclose(sys.A, [[0, 1], [g / L, -c / (m * L * L)]], atol=1e-12)
    np.testing.assert_allclose(sys.B, [[0], [1 / (m * L * L)]], atol=1e-15)
    np.testing.assert_allclose(sys.C, [[1, 0], [0, 0.2]], atol=1e-15)  # power = tau omega
    np.testing.assert_allclose(sys.D, [[0], [0.3]], atol=1e-15)


def _pid_loop():
    kp, ki, kd, tf = 2.0, 3.0, 0.4, 0.05
    P = control.tf([2.0], [0.5, 1.2, 1.0])
    d = Diagram("loop")
    d.add("pid", PID(kp, ki, kd, tf, b=0.5, c=0.0))
    d.add("sum", Sum("++"))
    d.add("plant", TransferFunction(P))
    d.connect("pid.u", "sum.u1")
    d.connect("sum.y", "plant.u")
    d.connect("plant.y", "pid.y")
    d.expose_input("r", "pid.r")
    d.expose_input("d", "sum.u2")
    d.expose_output("y", "plant.y")
    d.expose_output("u", "pid.u")
    s = control.tf("s")
    parts = [control.summing_junction(["r", "-y"], "e"),
             control.tf(ki, [1, 0], inputs="e", outputs="ui"),                        # the integral part
             control.tf(kp * 0.5, 1, inputs="r", outputs="upr"),                      # b kp r
             control.tf(kp, 1, inputs="y", outputs="upy"),
             control.tf(kd * s / (tf * s + 1), inputs="y", outputs="ud"),             # c = 0: y only
             control.summing_junction(["upr", "-upy", "ui", "-ud"], "u"),
             control.summing_junction(["u", "d"], "v"),
             control.tf(P, inputs="v", outputs="y")]
    ref = control.interconnect(parts, inputs=["r", "d"], outputs=["y", "u"])
    return d, ref


def test_a_linear_loop_against_control_interconnect():
    d, ref = _pid_loop()
    sys = linearize(d)
    assert sys.input_labels == ["r", "d"] and sys.output_labels == ["y", "u"]
    assert sys.nstates == ref.nstates == 4
    for w in (0.0, 0.1, 1.0, 7.0, 50.0):
        np.testing.assert_allclose(sys(1j * w), ref(1j * w), rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(np.sort_complex(sys.poles()), np.sort_complex(ref.poles()), rtol=1e-6)


def test_finite_differences_of_a_plain_block_inside_a_subsystem():
    inner = Diagram("sq")
    inner.add("f", Function(lambda u: [u[0] ** 3 + math.sin(u[0])]))
    inner.expose_input("u", "f.u")
    inner.expose_output("y", "f.y")
    d = Diagram()
    d.add("int", Integrator(0.0))
    d.add("sq", inner)
    d.add("sat", Saturation(-10, 10))
    d.connect("int.y", "sq.u")
    d.connect("sq.y", "sat.u")
    d.expose_input("u", "int.u")
    d.expose_output("y", "sat.y")
    sys = linearize(d, x=[0.7])
    assert sys.C[0, 0] == pytest.approx(3 * 0.7 ** 2 + math.cos(0.7), rel=1e-9)
    assert sys.jacobians["sq/f"] == "finite differences" and sys.state_labels == ["int.state[0]"]


def test_a_block_that_gives_its_own_jacobians_is_linearised_with_them():
    class Cube(Block):
        """y = u^3 (its Jacobian deliberately 7, to see that it is the one used)."""
        inputs, outputs = (Port("u"),), (Port("y"),)

        def compute_outputs(self, t, x, u):
            return ([u[0][0] ** 3],)

        def jacobians(self, t, x, u):
            return [], [], [], [[7.0]]

    d = Diagram()
    d.add("c", Cube())
    d.expose_input("u", "c.u")
    d.expose_output("y", "c.y")
    sys = linearize(d, u=[1.0])
    assert sys.D[0, 0] == 7.0 and sys.jacobians == {"c": "exact"}


def test_a_relay_is_taken_in_its_mode_and_a_static_diagram_has_no_states():
    d = Diagram()
    d.add("k", Gain(3.0))
    d.add("relay", Relay(initially_on=True, on_value=5.0))
    d.add("sum", Sum("++"))
    d.connect("k.y", "sum.u1")
    d.connect("relay.y", "sum.u2")
    d.connect("k.y", "relay.u")
    d.expose_input("u", "k.u")
    d.expose_output("y", "sum.y")
    sys = linearize(d, u=[0.7])
    assert sys.nstates == 0 and sys.D[0, 0] == pytest.approx(3.0, rel=1e-9)  # the relay adds no gain


def _refused(d, match, err=DiagramError, **kw):
    with pytest.raises(err, match=match):
        linearize(d, **kw)


def test_refusals():
    _refused(Gain(2.0), r"linearize needs a Diagram, got Gain")
    _refused(Diagram(), r"linearize: the diagram has no blocks")
    d = Diagram()
    d.add("zoh", ZeroOrderHold(0.1))
    d.expose_input("u", "zoh.u")
    _refused(d, r"linearize works on continuous diagrams: ZeroOrderHold 'zoh' is sampled \(Ts = 0.1 s\)")
    class Stepper(Block):
        cosim, sample_time = True, 0.1
        inputs, outputs = (Port("u"),), (Port("y"),)

    d = Diagram()
    d.add("cs", Stepper())
    d.expose_input("u", "cs.u")
    _refused(d, r"linearize works on continuous diagrams: Stepper 'cs' is a co-simulation block")
    d = Diagram()
    d.add("td", TransportDelay(0.5))
    d.expose_input("u", "td.u")
    _refused(d, r"linearize: TransportDelay 'td' has no finite-dimensional linearisation .*control.pade")
    d = Diagram()
    d.add("k", Gain(1.0))
    _refused(d, r"linearize: input k.u neither connected nor exposed \(Diagram.expose_input\)")
    d = Diagram()
    d.add("a", Sum("++"))
    d.add("k", Gain(0.5))
    d.connect("a.y", "k.u")
    d.connect("k.y", "a.u2")
    d.expose_input("u", "a.u1")
    _refused(d, r"linearize: algebraic loop through blocks \['a', 'k'\]", AlgebraicLoopError)
    d, _ = _pid_loop()
    _refused(d, r"linearize: x has 2 values for the diagram's 4 states \(pid.state\[0\], ", x=[1, 2])
    _refused(d, r"linearize: x names 'sum', which is no block with continuous states; blocks with states: "
                r"\['pid', 'plant'\]", x={"sum": [1.0]})
    _refused(d, r"linearize: x\['plant'\] has 1 values for 2 states", x={"plant": [1.0]})
    _refused(d, r"linearize: u has 1 values for the diagram's 2 exposed input values \(r, d\)", u=[1.0])
    _refused(d, r"linearize: u names 'w', which is no exposed input; exposed inputs: \['r', 'd'\]", u={"w": 1})
    _refused(d, r"linearize: u\['r'\] has 2 values for size 1", u={"r": [1, 2]})
