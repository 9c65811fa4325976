"""A block written as sympy equations, exported as an FMU, run in FMPy and imported back.

A mass-spring-damper ``x'' = -k x - c x' + F`` is a ``SymbolicPlant``; ``SymbolicBlock`` makes it a
block (here with k = 9 N/m). ``fmus.export_fmu`` writes an FMI 2.0 FMU (co-simulation and model
exchange, C sources and the binary for this machine: needs cmake, from PyPI if the machine has
none, and a C compiler). FMPy validates and simulates it (its CVODE for model exchange, the FMU's
own RK4 for co-simulation), and ``fmus.FmuBlock`` brings it back into a diagram. All three are
compared with the native block's run.

    python examples/export_fmu.py
"""

import fmpy
import numpy as np
import sympy as sp
from fmpy.validation import validate_fmu

from blocks import Constant
from blocks.symbolic import Input, Output, State, SymbolicBlock, SymbolicParameter, SymbolicPlant
from diagrams import Diagram, simulate
from fmus import FmuBlock, export_fmu

x, v, F, k, c = sp.symbols("x v F k c")
MSD = SymbolicPlant(
    "msd", "mass-spring-damper",
    states=[State(x, 1.0, "m"), State(v, 0.0, "m/s")],
    inputs=[Input("F", [F], unit="N")],
    outputs=[Output("pos", [x], unit="m")],
    parameters=[SymbolicParameter(k, 4.0, "N/m", 0.0), SymbolicParameter(c, 0.1, "N.s/m", 0.0)],
    derivatives=[v, -k * x - c * v + F],
)
T_END, DT = 5.0, 1e-3


def main():
    block = SymbolicBlock(MSD, k=9.0)  # a normal block: runs alone, passes check_block
    path = export_fmu(block, "msd.fmu", fmi_version="2.0", interfaces=("cs", "me"))
    problems = validate_fmu(str(path))
    print(f"wrote {path}; fmpy.validation: {'passed' if not problems else problems}")
    fmpy.dump(str(path))  # what the FMU declares: variables, units, interfaces

    d = Diagram("native")  # free oscillation from x = 1 m: no force
    d.add("force", Constant(0.0, unit="N"))
    d.add("msd", SymbolicBlock(MSD, k=9.0))
    d.connect("force.y", "msd.F")
    native = simulate(d, T_END, DT)
    pos = native["msd.pos"][:, 0]

    cs = fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=T_END, output_interval=DT)
    me = fmpy.simulate_fmu(str(path), fmi_type="ModelExchange", stop_time=T_END, output_interval=DT,
                           relative_tolerance=1e-10)
    print(f"FMPy co-simulation   against the native run: {np.abs(cs['pos'] - pos).max():.1e} m")
    print(f"FMPy model exchange  against the native run: {np.abs(me['pos'] - pos).max():.1e} m (CVODE)")

    back = Diagram("imported")
    back.add("force", Constant(0.0, unit="N"))
    back.add("msd", FmuBlock(path, interface="me"))  # its states join the diagram's ODE
    back.connect("force.y", "msd.F")
    res = simulate(back, T_END, DT)
    print(f"FmuBlock (ME, RK4)   against the native run: {np.abs(res['msd.pos'][:, 0] - pos).max():.1e} m")


if __name__ == "__main__":
    main()
