"""A chapter 2 closed loop split into native blocks and a composed FMU, written as one SSP: the leader
(``Circle``, a native block exported by ``export_ssp``, its outputs functions of time), the leader's
zero acceleration (a native ``Constant``) and the whole follower (formation, FFOISM controller, robot
and disturbances composed into one FMU with ``export_fmu(diagram)``). libcosim, Ecos and this master
(``load_ssp``, Jacobi coupling as both) give the same follower pose at every communication point to
1e-9; the follower's pose is a state, so no output read has direct feedthrough (tests/real_masters.py
says how the masters differ there). Each skips with the reason where its package cannot be imported."""

import numpy as np
import pytest

from blocks import Constant
from blocks.units import ACCELERATION
from diagrams import Diagram, simulate
from diagrams.scenarios.registry import get
from diagrams.scenarios.thesis import ch2
from diagrams.ssp import export_ssp, load_ssp
from fmus import FmuBlock, export_fmu
from tests.real_masters import ecos, libcosim, real_samples

pytestmark = pytest.mark.slow

T_END, DT = 0.5, 1e-3
N = int(round(T_END / DT))
POSE = [f"q[{k}]" for k in (1, 2, 3)]


def _follower(p):
    """The follower of 2.5.2 as a diagram with the leader's signals as inputs and its pose as output."""
    d = Diagram("ch2 follower")
    ch2.follower_subsystem(d, "f1", p, "FFOISM", p["L_d"], p["psi_d"], p["follower_q0"], None, None)
    d.expose_output("q", "f1robot.q")
    return d


@pytest.fixture(scope="module")
def split(tmp_path_factory):
    folder = tmp_path_factory.mktemp("ssp_native")
    p = get("thesis.ch2.comparison").params()
    follower = export_fmu(_follower(p), folder / "follower.fmu", "2.0", ("cs",), name="follower",
                          step_size=DT, internal_step=DT, work_dir=folder)
    d = Diagram("ch2 split")
    d.add("leader", ch2.comparison_leader(p))
    d.add("dU", Constant([0.0, 0.0], unit=ACCELERATION))
    d.add("follower", FmuBlock(follower, interface="cs", vectors=True))
    d.connect("leader.q", "follower.q_l", check_units=False)
    d.connect("leader.U", "follower.U_l", check_units=False)
    d.connect("dU.y", "follower.dU_l", check_units=False)
    path = export_ssp(d, folder / "split.ssp", dt=DT, t_end=T_END, work_dir=folder)
    res = simulate(load_ssp(path), T_END, DT, coupling="jacobi")
    ours = np.column_stack([res[f"follower.{n}"][:, 0] for n in POSE])  # load_ssp keeps the scalar names
    assert ours.shape == (N + 1, 3) and np.all(np.isfinite(ours))
    return path, ours


def test_the_native_blocks_become_components_of_their_own(split):
    import zipfile

    with zipfile.ZipFile(split[0]) as z:
        names = set(z.namelist())
    assert {"resources/leader.fmu", "resources/dU.fmu", "resources/follower.fmu", "SystemStructure.ssd"} <= names


def test_libcosim_runs_it_as_this_master(split):
    lc = libcosim()
    path, ours = split
    ex = lc.CosimExecution.from_ssp_file(str(path))
    obs = lc.CosimObserver.create_time_series(buffer_size=N + 10)
    ex.add_observer(obs)
    index = {s.name.decode(): s.index for s in ex.slave_infos()}
    refs = [next(v.reference for v in ex.slave_variables(index["follower"]) if v.name.decode() == n) for n in POSE]
    for vr in refs:
        obs.start_time_series(index["follower"], vr, lc.CosimVariableType.REAL)
    assert ex.simulate_until(int(round(T_END * 1e9)))
    for k, vr in enumerate(refs):
        steps, _, values = real_samples(lc, obs, index["follower"], vr, N + 1)
        assert steps.tolist() == list(range(N + 1))
        assert np.max(np.abs(values - ours[:, k])) < 1e-9, POSE[k]


def test_ecos_runs_it_as_this_master(split):
    path, ours = split
    sim = ecos().EcosSimulation(ssp_path=str(path), step_size=DT)
    try:
        sim.init(parameter_set="parameters")
        got = [[sim.get_real(f"follower::{n}") for n in POSE]]
        for _ in range(N):
            sim.step()
            got.append([sim.get_real(f"follower::{n}") for n in POSE])
        sim.terminate()
    finally:
        sim.free()
    assert np.max(np.abs(np.asarray(got) - ours)) < 1e-9
