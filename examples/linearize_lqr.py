"""An inverted pendulum linearised by ``diagrams.linearize``, an LQR designed on that model with
python-control, and the nonlinear pendulum caught from 0.4 rad within a +-3 N.m torque limit.

The pendulum is written once as sympy equations (``m l^2 theta'' = m g l sin(theta) - c theta' + tau``),
so the linearisation is exact (the sympy Jacobians). ``diagrams.trim`` finds the torque that holds
it at 0.2 rad. Writes ``linearize_lqr.png``.

    python examples/linearize_lqr.py
"""

import control
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import sympy as sp

from blocks import Gain, Saturation
from blocks.symbolic import Input, Output, PlantBlock, State, SymbolicParameter, SymbolicPlant
from diagrams import Diagram, linearize, simulate, trim

th, om, tau = sp.symbols("theta omega tau", real=True)
m, l, g, c = sp.symbols("m l g c", positive=True)
PENDULUM = SymbolicPlant(
    name="pendulum", description="inverted pendulum driven by a torque (angle from the upright)",
    states=[State(th, 0.0, "rad", "angle from the upright"), State(om, 0.0, "rad/s", "angular velocity")],
    inputs=[Input("tau", [tau], 0.0, "N.m", "applied torque")],
    outputs=[Output("x", [th, om], ("rad", "rad/s"), ("angle", "angular velocity"))],
    parameters=[SymbolicParameter(m, 0.5, "kg", 1e-3, 100.0, "bob mass"),
                SymbolicParameter(l, 0.6, "m", 1e-3, 100.0, "rod length"),
                SymbolicParameter(g, 9.81, "m/s2", 0.0, 100.0, "gravity"),
                SymbolicParameter(c, 0.02, "N.m.s", 0.0, 10.0, "viscous friction")],
    derivatives=[om, g / l * sp.sin(th) - c / (m * l**2) * om + tau / (m * l**2)],
)


def open_loop() -> Diagram:
    """The pendulum alone, torque in, state out: what linearize and trim work on."""
    d = Diagram("pendulum")
    d.add("pendulum", PlantBlock(PENDULUM))
    d.expose_input("tau", "pendulum.tau")
    d.expose_output("x", "pendulum.x")
    return d


def closed_loop(K, theta0=0.4, tau_max=3.0) -> Diagram:
    """tau = sat(-K x) on the nonlinear pendulum started at theta0."""
    d = Diagram("LQR on the pendulum")
    d.add("pendulum", PlantBlock(PENDULUM, x0=[theta0, 0.0]))
    d.add("lqr", Gain(-K))
    d.add("limit", Saturation(-tau_max, tau_max))
    d.connect("pendulum.x", "lqr.u", check_units=False)  # a state vector into a gain: no one unit
    d.connect("lqr.y", "limit.u")
    d.connect("limit.y", "pendulum.tau", check_units=False)
    return d


def main():
    sys = linearize(open_loop(), x=[0.0, 0.0], u=[0.0])
    print(sys)
    print("how each block's Jacobian was taken:", sys.jacobians)
    K, _, poles = control.lqr(sys, np.diag([10.0, 1.0]), [[1.0]])
    print("LQR gain K =", np.round(K, 2), " closed-loop poles", np.round(poles, 2))

    # the angle held at 0.2 rad (state [0]); the angular velocity and the torque free
    held = trim(open_loop(), x=[0.2, 0.0], fix_states=["pendulum.state[0]"], free_inputs=["tau"])
    print(f"torque that holds 0.2 rad: {held.u[0]:.4f} N.m (-m g l sin 0.2 = {-0.5 * 9.81 * 0.6 * np.sin(0.2):.4f})")

    res = simulate(closed_loop(np.asarray(K)), t_end=4.0, dt=1e-3)
    angle, torque = res["pendulum.x"][:, 0], res["limit.y"][:, 0]
    print(f"final angle {angle[-1]:.2e} rad, largest torque {np.abs(torque).max():.2f} N.m")
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    top.plot(res.time, angle)
    top.set_ylabel("angle [rad]")
    bottom.plot(res.time, torque)
    bottom.set_ylabel("torque [N.m]")
    bottom.set_xlabel("t [s]")
    fig.savefig("linearize_lqr.png", dpi=100)
    print("wrote linearize_lqr.png")


if __name__ == "__main__":
    main()
