"""A diagram of the library's blocks composed into one FMU (``Diagram.as_system``, their ``as_symbolic``
forms): a lag under a limited PID with clamping anti-windup, a step setpoint, a sinusoidal load and
a chirp through a lookup table; FMPy validates it and its co-simulation equals the master."""

import control
import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

import blocks as b
from diagrams import Diagram, simulate

DT, STEP, T_END = 1e-3, 0.01, 1.0


def library_loop():
    d = Diagram("library_loop")
    for name, blk in (("ref", b.Step(0.25037, 0.0, 1.0)), ("load", b.Sine(0.2, 5.0, 0.3)),
                      ("pid", b.PID(4.0, 3.0, 0.1, 0.02, u_min=-2.0, u_max=2.0, anti_windup="clamping")),
                      ("sum", b.Sum("++")), ("plant", b.TransferFunction(control.tf([1.0], [0.3, 1.0]))),
                      ("sweep", b.Chirp(0.5, 0.5, 3.0, 1.0)), ("gain", b.Product("**")),
                      ("map", b.Lookup1D([-1.0, 0.0, 0.5, 2.0], [0.3, -0.2, 0.8, 1.0]))):
        d.add(name, blk)
    for src, dst in (("ref.y", "pid.r"), ("plant.y", "pid.y"), ("pid.u", "sum.u1"), ("load.y", "sum.u2"),
                     ("sum.y", "plant.u"), ("plant.y", "gain.u1"), ("sweep.y", "gain.u2"), ("gain.y", "map.u")):
        d.connect(src, dst)
    for name, src in (("y", "plant.y"), ("u", "pid.u"), ("m", "map.y")):
        d.expose_output(name, src)
    return d


@pytest.fixture(scope="module")
def fmu(exported_fmus):
    job = dict(plant=library_loop().as_system(), name="library_loop", fmi_version="2.0", internal_step=DT,
               step_size=STEP, stop_time=T_END)
    return exported_fmus.get({"loop": job})["loop"]


def test_the_library_loop_fmu_validates_with_the_blocks_parameters(fmu):
    assert validate_fmu(str(fmu)) == []
    md = read_model_description(str(fmu))
    params = {v.name: float(v.start) for v in md.modelVariables if v.causality == "parameter"}
    assert (params["pid.kp"], params["pid.u_max"], params["ref.t_step"], params["map.bp3"]) == (4.0, 2.0, 0.25037, 2.0)
    assert md.numberOfContinuousStates == 3  # the PID's integral and derivative filter, the lag


def test_its_co_simulation_equals_the_master(fmu):
    res = simulate(library_loop(), T_END, DT)
    out = simulate_fmu(str(fmu), fmi_type="CoSimulation", stop_time=T_END, output_interval=STEP, output=["y", "u", "m"])
    every = int(round(STEP / DT))
    assert np.allclose(out["time"], res.time[::every], rtol=0, atol=1e-12)
    for name, signal in (("y", "plant.y"), ("u", "pid.u"), ("m", "map.y")):
        np.testing.assert_allclose(out[name], res[signal][::every, 0], rtol=0, atol=1e-12)
    assert np.ptp(res["pid.u"]) > 1.0 and np.ptp(res["map.y"]) > 0.3  # the command saturates, the map moves
