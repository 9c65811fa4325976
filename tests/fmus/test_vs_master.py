"""An exported plant run by FMPy against the same plant as a block run by this project's master."""

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")

from blocks import FromArray  # noqa: E402
from blocks.symbolic import PlantBlock  # noqa: E402
from blocks.robots.models import differential_drive  # noqa: E402
from diagrams import Diagram, simulate  # noqa: E402

H, T = 1e-2, 2.0


@pytest.fixture(scope="module")
def fmu(exported_fmus):
    return exported_fmus.get({"dd": dict(plant=differential_drive(), name="dd", fmi_version="2.0", interfaces=("cs",),
                                         step_size=H, internal_step=H)})["dd"]


def test_co_simulation_fmu_matches_the_master(fmu):
    """Torques that change at communication points, held over each step (CS semantics), and the
    disturbance (2.40) sampled the same way: FMPy's CS run and the master's RK4 at the same step
    agree to 1e-9."""
    t = np.arange(0.0, T + H / 2, H)
    tau = np.column_stack([0.5 + 0.3 * np.sin(3 * t), 0.4 + 0.2 * np.cos(2 * t)])
    tau_d = np.column_stack([0.1 * np.cos(2 * t), 0.1 * np.sin(2 * t)])
    names = ["tau[1]", "tau[2]", "tau_d[1]", "tau_d[2]"]
    md = fmpy.read_model_description(str(fmu))
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    assert set(names) <= set(inputs), inputs
    table = np.array([tuple(row) for row in np.column_stack([t, tau, tau_d])],
                     dtype=[("time", float)] + [(n, float) for n in names])
    ref = fmpy.simulate_fmu(str(fmu), fmi_type="CoSimulation", stop_time=T, step_size=H,
                            output_interval=H, input=table,
                            output=["x", "y", "theta", "v", "w"] if any(v.name == "x" for v in md.modelVariables)
                            else None)

    d = Diagram()
    d.add("tau", FromArray(t, tau, interpolation="hold", sample_time=H))
    d.add("tau_d", FromArray(t, tau_d, interpolation="hold", sample_time=H))
    d.add("dH", FromArray([0.0], [[0.0, 0.0, 0.0, 0.0]]))
    d.add("robot", PlantBlock(differential_drive()))
    d.connect("tau.y", "robot.tau"); d.connect("tau_d.y", "robot.tau_d"); d.connect("dH.y", "robot.Delta_H")
    res = simulate(d, T, H)
    q, U = res["robot.q"], res["robot.U"]
    outs = [n for n in ref.dtype.names if n != "time"]
    ours = {"x": q[:, 0], "y": q[:, 1], "theta": q[:, 2], "v": U[:, 0], "w": U[:, 1]}
    compared = 0
    for name in outs:
        key = name.split(".")[-1].replace("q[1]", "x").replace("q[2]", "y").replace("q[3]", "theta")
        key = key.replace("U[1]", "v").replace("U[2]", "w")
        if key in ours:
            np.testing.assert_allclose(ref[name], ours[key][: len(ref[name])], atol=1e-9, err_msg=name)
            compared += 1
    assert compared == 5, outs
