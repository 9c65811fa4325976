"""A diagram out as an SSP archive and back in, run in this master.

A pendulum (written as sympy equations) driven by a sinusoidal torque: ``diagrams.ssp.export_ssp``
writes ``SystemStructure.ssd`` (validated against the SSP 1.0 schemas) with one FMU per block under
``resources/`` (each block's equations exported by ``fmus.export_fmu``, FMI 2.0) and one ``.ssv`` of
parameter values per component. ``load_ssp`` reads it back as a diagram of FmuBlocks, with the
experiment the archive names. With ``plants="me"`` the FMUs are model exchange, so their states join
this master's one ODE as the native blocks' do, and the archive's run follows the native diagram's
to round-off; ``plants="cs"`` (what libcosim and Ecos run) would give co-simulation FMUs whose
inputs are held over each communication step.

    python examples/ssp_round_trip.py
"""

import zipfile

import numpy as np
import sympy as sp

from blocks import Sine
from blocks.symbolic import Input, Output, PlantBlock, State, SymbolicParameter, SymbolicPlant
from diagrams import Diagram, simulate
from diagrams.ssp import export_ssp, load_ssp

th, om, tau = sp.symbols("theta omega tau", real=True)
m, l, g, c = sp.symbols("m l g c", positive=True)
PENDULUM = SymbolicPlant(
    name="pendulum", description="pendulum hanging down, driven by a torque",
    states=[State(th, 0.0, "rad"), State(om, 0.0, "rad/s")],
    inputs=[Input("tau", [tau], 0.0, "N.m")],
    outputs=[Output("angle", [th], "rad")],
    parameters=[SymbolicParameter(m, 0.5, "kg", 1e-3), SymbolicParameter(l, 0.6, "m", 1e-3),
                SymbolicParameter(g, 9.81, "m/s2", 0.0), SymbolicParameter(c, 0.2, "N.m.s", 0.0)],
    derivatives=[om, -g / l * sp.sin(th) - c / (m * l**2) * om + tau / (m * l**2)],
)
DT, T_END = 1e-3, 3.0


def driven_pendulum() -> Diagram:
    d = Diagram("driven_pendulum")
    d.add("torque", Sine(amplitude=0.5, omega=3.0, unit="N.m"))
    d.add("pendulum", PlantBlock(PENDULUM, c=0.3))  # a parameter value other than the default: into its .ssv
    d.connect("torque.y", "pendulum.tau")
    return d


def main():
    path = export_ssp(driven_pendulum(), "pendulum.ssp", dt=DT, t_end=T_END, plants="me")
    with zipfile.ZipFile(path) as z:
        print(f"wrote {path}:", ", ".join(sorted(z.namelist())))

    d2 = load_ssp(path)  # a Diagram of FmuBlocks; d2.experiment = {t0, t_end, dt}
    print(d2)
    print("experiment:", d2.experiment)
    res = simulate(d2, d2.experiment["t_end"], d2.experiment["dt"])
    native = simulate(driven_pendulum(), T_END, DT)
    angle, angle_native = res["pendulum.angle"][:, 0], native["pendulum.angle"][:, 0]
    print(f"angle at {res.time[-1]:g} s: {angle[-1]:.6f} rad from the SSP, {angle_native[-1]:.6f} rad native; "
          f"largest difference {np.abs(angle - angle_native).max():.1e} rad")


if __name__ == "__main__":
    main()
