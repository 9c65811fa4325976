"""A model replicated from one (``blocks.symbolic.replicate``, evaluated as a loop in the master)
leaves as an ordinary FMU: valid, and FMPy runs it to the master's result."""

import numpy as np
import sympy as sp
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from blocks import Constant
from blocks.symbolic import Input, Output, State, SymbolicBlock, SymbolicParameter, SymbolicPlant, replicate
from blocks.symbolic.replicate import STATES
from diagrams import Diagram, simulate
from fmus import export_fmu


def test_a_replicated_model_is_an_fmu_fmpy_runs_as_the_master_does(tmp_path):
    x, v, F, k, c = sp.symbols("x v F k c", real=True)
    one = SymbolicPlant("msd", "mass-spring-damper", states=[State(x, 1.0, "m"), State(v, 0.0, "m/s")],
                        inputs=[Input("F", [F], unit="N")], outputs=[Output("pos", [x], unit="m")],
                        parameters=[SymbolicParameter(k, 4.0, "N/m", 0.0), SymbolicParameter(c, 0.1, "N.s/m", 0.0)],
                        derivatives=[v, -k * sp.sin(x) - c * v + F])
    fleet = replicate(one, 3, groups={STATES: (1, 1)})
    assert fleet.replicas.loop
    x0 = [0.5, 1.0, 1.5, 0.0, 0.1, 0.0]
    path = export_fmu(SymbolicBlock(fleet, x0), tmp_path / "fleet.fmu", "2.0", ("cs",), step_size=1e-3)
    assert validate_fmu(str(path)) == []
    force = [0.2, 0.0, -0.1]
    fmu = simulate_fmu(str(path), stop_time=2.0, output_interval=0.01, start_values={
        **{f"F[{i + 1}]": f for i, f in enumerate(force)}})
    d = Diagram("fleet")
    d.add("m", SymbolicBlock(fleet, x0))
    d.add("f", Constant(force))
    d.connect("f.y", "m.F")
    res = simulate(d, 2.0, 1e-3, backend="c")
    got = np.column_stack([fmu[f"pos[{i + 1}]"] for i in range(3)])
    want = res["m.pos"][::10]
    assert got.shape == want.shape and np.ptp(want[:, 2]) > 0.5
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9)
