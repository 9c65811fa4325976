"""The worked examples' plants, written once as sympy equations (a PlantBlock evaluates them; the FMU
exporter turns the same expressions into C)."""

from __future__ import annotations

import sympy as sp

from blocks.symbolic import Input, Output, State, SymbolicParameter, SymbolicPlant

__all__ = ["dc_motor", "inverted_pendulum"]


def dc_motor() -> SymbolicPlant:
    """Armature-controlled DC motor: ``J w' = K i - b w``, ``L i' = V - R i - K w``; input the voltage V,
    output the speed (state omega). Defaults are the classic speed-control example's (J = 0.01 kg m², b = 0.1
    N m s, K = 0.01 V s/rad = N m/A, R = 1 ohm, L = 0.5 H): w/V = K / ((J s + b)(L s + R) + K²)."""
    w, i, V = sp.symbols("omega i V", real=True)
    J, b, K, R, L = sp.symbols("J b K R L", positive=True)
    return SymbolicPlant(
        name="dc_motor", description="Armature-controlled DC motor (speed output)",
        states=[State(w, 0.0, "rad/s", "shaft speed"), State(i, 0.0, "A", "armature current")],
        inputs=[Input("V", [V], 0.0, "V", "armature voltage")],
        outputs=[Output("speed", [w], "rad/s", "shaft speed")],
        parameters=[SymbolicParameter(J, 0.01, "kg.m2", 1e-6, 10.0, "rotor inertia"),
                    SymbolicParameter(b, 0.1, "N.m.s", 0.0, 10.0, "viscous friction"),
                    SymbolicParameter(K, 0.01, "V.s", 1e-6, 10.0, "motor constant (back-emf = torque constant)"),
                    SymbolicParameter(R, 1.0, "V/A", 1e-6, 100.0, "armature resistance (ohm)"),
                    SymbolicParameter(L, 0.5, "V.s/A", 1e-6, 10.0, "armature inductance (henry)")],
        derivatives=[(K * i - b * w) / J, (V - R * i - K * w) / L],
    )


def inverted_pendulum() -> SymbolicPlant:
    """A pendulum on a motor shaft, angle ``theta`` from the upright: ``m l² theta'' = m g l sin(theta)
    - c theta' + tau``; input the torque tau, output the state ``[theta, omega]`` (for state feedback)."""
    th, om, tau = sp.symbols("theta omega tau", real=True)
    m, l, g, c = sp.symbols("m l g c", positive=True)
    return SymbolicPlant(
        name="inverted_pendulum", description="Inverted pendulum driven by a torque (angle from the upright)",
        states=[State(th, 0.0, "rad", "angle from the upright"), State(om, 0.0, "rad/s", "angular velocity")],
        inputs=[Input("tau", [tau], 0.0, "N.m", "applied torque")],
        outputs=[Output("x", [th, om], ("rad", "rad/s"), ("angle", "angular velocity"))],
        parameters=[SymbolicParameter(m, 0.5, "kg", 1e-3, 100.0, "bob mass"),
                    SymbolicParameter(l, 0.6, "m", 1e-3, 100.0, "rod length"),
                    SymbolicParameter(g, 9.81, "m/s2", 0.0, 100.0, "gravity"),
                    SymbolicParameter(c, 0.02, "N.m.s", 0.0, 10.0, "viscous friction")],
        derivatives=[om, g / l * sp.sin(th) - c / (m * l**2) * om + tau / (m * l**2)],
    )
