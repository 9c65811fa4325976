"""An exported SSP run by two masters from other teams, libcosim (``libcosimpy``: ``CosimExecution.from_ssp_file``)
and Ecos (``ecospy``: ``EcosSimulation(ssp_path=...)``), and loaded back into this project's master: the same
trajectories at every communication point to 1e-9. Both step every FMU at once and exchange afterwards
(Jacobi), so this master runs with ``coupling="jacobi"``. The outputs wired here have no direct
feedthrough: libcosim reads an output right after ``doStep``, before the inputs at ``t + h`` are set, while this
master re-reads a feedthrough output (the pendulum's power = tau omega) once its new inputs are set, so a
power-driven cart differs by 2.5e-4 over 1 s (measured). Each test skips, with the reason, where its
package cannot be imported."""

import numpy as np
import pytest

from blocks.symbolic import PlantBlock
from diagrams import Diagram, simulate
from diagrams.ssp import export_ssp, load_ssp
from fmus import FmuBlock
from tests.example_plants import mass
from tests.real_masters import ecos, libcosim, real_samples

T_END, DT, N = 1.0, 0.01, 100
SIGNALS = (("pend", "angle"), ("ctrl", "x"), ("cart", "x"))  # (component, variable)


@pytest.fixture(scope="module")
def system(ssp_fmus, tmp_path_factory):
    """A pendulum FMU (its parameters only in the parameter set), an integrator 'controller' of its angle
    driving its torque, and a native plant (exported) driven by the pendulum's angle; CS throughout."""
    folder = tmp_path_factory.mktemp("real")
    d = Diagram("loop")
    d.add("pend", FmuBlock(ssp_fmus["pendulum"], interface="cs", parameters={"m": 2.0, "c": 0.3}))
    d.add("ctrl", FmuBlock(ssp_fmus["integrator"], interface="cs"))
    d.add("cart", PlantBlock(mass(), x0=[0.5, -0.2], m=3.0))
    d.connect("pend.angle", "ctrl.u", check_units=False)
    d.connect("ctrl.x", "pend.tau", check_units=False)
    d.connect("pend.angle", "cart.F", check_units=False)  # not the power: see the module docstring
    path = export_ssp(d, folder / "loop.ssp", dt=DT, t_end=T_END, work_dir=folder)
    res = simulate(load_ssp(path), T_END, DT, coupling="jacobi")
    ours = {key: res[".".join(key)][:, 0] for key in SIGNALS}
    assert len(res.time) == N + 1 and abs(ours[("pend", "angle")][0] - 0.5) < 1e-15
    return path, ours


def test_libcosim_runs_the_exported_ssp_as_this_master_does(system):
    lc = libcosim()
    path, ours = system
    ex = lc.CosimExecution.from_ssp_file(str(path))  # the step from the osp:FixedStepAlgorithm annotation
    obs = lc.CosimObserver.create_time_series(buffer_size=N + 10)
    ex.add_observer(obs)
    index = {s.name.decode(): s.index for s in ex.slave_infos()}
    refs = {(comp, var): next(v.reference for v in ex.slave_variables(index[comp]) if v.name.decode() == var)
            for comp, var in SIGNALS}
    for (comp, var), vr in refs.items():
        obs.start_time_series(index[comp], vr, lc.CosimVariableType.REAL)
    assert ex.simulate_until(int(round(T_END * 1e9)))
    for (comp, var), vr in refs.items():
        # the observer samples after initialization (step 0) and after each step: t = 0, dt, ..., t_end
        steps, times, values = real_samples(lc, obs, index[comp], vr, N + 1)
        assert steps.tolist() == list(range(N + 1)), (comp, var)
        assert np.array_equal(np.rint(times / (DT * 1e9)).astype(int), steps), (comp, var)
        assert np.max(np.abs(values - ours[(comp, var)])) < 1e-9, (comp, var)


def test_ecos_runs_the_exported_ssp_as_this_master_does(system):
    path, ours = system
    sim = ecos().EcosSimulation(ssp_path=str(path), step_size=DT)
    try:
        sim.init(parameter_set="parameters")  # Ecos applies a parameter set only when asked by name
        got = {key: [sim.get_real(f"{key[0]}::{key[1]}")] for key in SIGNALS}
        for _ in range(N):
            sim.step()
            for key in SIGNALS:
                got[key].append(sim.get_real(f"{key[0]}::{key[1]}"))
        sim.terminate()
    finally:
        sim.free()
    for key in SIGNALS:
        assert np.max(np.abs(np.asarray(got[key]) - ours[key])) < 1e-9, key
