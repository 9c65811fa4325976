"""Plants the tests define themselves with no other code (not part of the library)."""

import sympy as sp

from blocks.symbolic import Input, Output, SymbolicParameter, State, SymbolicPlant


def pendulum() -> SymbolicPlant:
    """Damped pendulum theta'' = -g/L sin(theta) - c/(m L^2) theta' + tau/(m L^2); power has feedthrough."""
    th, om, tau = sp.symbols("theta omega tau")
    g, L, m, c = sp.symbols("g L m c")
    return SymbolicPlant(
        name="pendulum", description="Damped pendulum (test plant)",
        states=[State(th, 0.5, "rad", "angle"), State(om, 0.0, "rad/s", "angular velocity")],
        inputs=[Input("tau", [tau], 0.0, "N.m", "applied torque")],
        outputs=[Output("angle", [th], "rad"), Output("power", [tau * om], "W", "power of the applied torque")],
        parameters=[SymbolicParameter(g, 9.81, "m/s2", 0.0, 100.0, "gravity"), SymbolicParameter(L, 1.0, "m", 0.01, 100.0),
                    SymbolicParameter(m, 1.0, "kg", 0.01, 100.0), SymbolicParameter(c, 0.1, "N.m.s/rad", 0.0, 10.0)],
        derivatives=[om, -g / L * sp.sin(th) - c / (m * L**2) * om + tau / (m * L**2)],
    )


def mass() -> SymbolicPlant:
    """A sliding mass x'' = F / m (positions and velocities out, no feedthrough): two of them and a
    spring between make the coupled co-simulation test."""
    x, v, F = sp.symbols("s w F")
    m = sp.Symbol("m")
    return SymbolicPlant(
        name="mass", description="Point mass on a line (test plant)",
        states=[State(x, 0.0, "m", "position s"), State(v, 0.0, "m/s", "velocity w")],
        inputs=[Input("F", [F], 0.0, "N", "applied force")],
        outputs=[Output("x", [x], "m"), Output("v", [v], "m/s")],
        parameters=[SymbolicParameter(m, 1.0, "kg", 0.01, 100.0, "mass")],
        derivatives=[v, F / m],
    )


def oscillator(name: str = "osc") -> SymbolicPlant:
    """A mass-spring-damper x'' = -k x - c x' + F, position and velocity out (no feedthrough)."""
    x, v, u, k, c = sp.symbols("x v u k c")
    return SymbolicPlant(name, "mass-spring-damper", states=[State(x, 1.0), State(v, 0.0)],
                         inputs=[Input("F", [u])], outputs=[Output("pos", [x]), Output("vel", [v])],
                         parameters=[SymbolicParameter(k, 4.0, min=0.0), SymbolicParameter(c, 0.1, min=0.0)],
                         derivatives=[v, -k * x - c * v + u])


def saturated_law() -> SymbolicPlant:
    """A saturated PD law with time in it: Piecewise, Max/Min, sign and a power (feedthrough e -> F)."""
    e, a, t = sp.symbols("e a t")
    law = sp.Max(-2, sp.Min(2, -a * e - sp.sign(e) * sp.Abs(e) ** sp.Rational(7, 9))) + 0.1 * sp.sin(3 * t)
    return SymbolicPlant("pd", "saturated law", inputs=[Input("e", [e])], outputs=[Output("F", [law])],
                         parameters=[SymbolicParameter(a, 1.5)], time=t)
