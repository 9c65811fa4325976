"""Defects the Reference FMUs revealed, each a plain run against what others wrote (the model's CSV, FMPy).

* #3: the step of a co-simulation FMU that ends the run is part of the result: Stair (CS, step 0.2 s) ends
  the simulation at t = 9 s, where ``Stair_out.csv`` (and FMPy) have the counter at 10; the result ended at
  8.8 s. Model exchange likewise: the event at 9 s that ends the run is taken, its values recorded.
* Discrete inputs of a model-exchange FMU under SciPy's solvers were sampled at the sample hits only (one
  segment for a diagram of continuous sources), so Feedthrough's integer inputs from ``Feedthrough_in.csv``
  were never taken in after t = 0; RK4 took them at every communication point.
* A discrete input fed by another model-exchange FMU's discrete output took the value that output had
  *before* that FMU's own event at the same communication point (one pass of input events per point), so it
  lagged a step: Feedthrough fed by Feedthrough read 0 at t = 0 where the first one's output was -2**31.
"""

import numpy as np
import pytest

from blocks import FromArray
from diagrams import Diagram, simulate
from diagrams.bench.reference_cases import start_value
from fmus import FmuBlock


def _stair_out(reference_fmus):
    rows = np.loadtxt(reference_fmus.sources / "Stair" / "Stair_out.csv", delimiter=",", skiprows=1)
    return rows[:, 0], rows[:, 1]


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_co_simulation_step_that_ends_the_run_is_in_the_result(reference_fmus, version):
    t_ref, counter_ref = _stair_out(reference_fmus)
    d = Diagram()
    d.add("stair", FmuBlock(reference_fmus.path("Stair", version), interface="cs"))
    res = simulate(d, 10.0, 0.2)
    assert res.terminated is not None and "at t = 9 s" in res.terminated, res.terminated
    np.testing.assert_allclose(res.time, t_ref, rtol=0, atol=1e-12)  # 0, 0.2, ..., 9
    np.testing.assert_array_equal(res["stair.counter"][:, 0], counter_ref)
    assert (res.time[-1], res["stair.counter"][-1, 0]) == (pytest.approx(9.0), 10)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_a_step_that_ends_the_run_and_is_redone_from_a_saved_state_ends_it_once(reference_fmus, version):
    """With cosim_iterations = 2 every step is redone from the FMU's saved state: the end at 9 s is kept
    through the redo, and the result is Stair_out.csv's all the same."""
    t_ref, counter_ref = _stair_out(reference_fmus)
    d = Diagram()
    d.add("stair", FmuBlock(reference_fmus.path("Stair", version), interface="cs"))
    res = simulate(d, 10.0, 0.2, extrapolation="linear", cosim_iterations=2)
    assert res.terminated is not None and "at t = 9 s" in res.terminated, res.terminated
    np.testing.assert_allclose(res.time, t_ref, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(res["stair.counter"][:, 0], counter_ref)


@pytest.mark.parametrize("solver", ["rk4", "RK45"])
@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_model_exchange_event_that_ends_the_run_is_in_the_result(reference_fmus, version, solver):
    """Stair_out.csv holds the values after the event at 9 s (counter 10); FMPy breaks off before it and
    records the counter 9 there, so the CSV is the reference here."""
    t_ref, counter_ref = _stair_out(reference_fmus)
    d = Diagram()
    d.add("stair", FmuBlock(reference_fmus.path("Stair", version), interface="me"))
    res = simulate(d, 10.0, 0.2, solver=solver)
    assert res.terminated is not None and "at t = 9 s" in res.terminated, res.terminated
    np.testing.assert_allclose(res.time, t_ref, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(res["stair.counter"][:, 0], counter_ref)


@pytest.mark.parametrize("solver", ["DOP853", "LSODA"])
def test_discrete_inputs_are_taken_in_at_every_communication_point_under_scipy(reference_fmus, solver):
    """FMI 2.0 Feedthrough's Int32_input (discrete) from Feedthrough_in.csv: -2**31 before t = 1 s, 2**31 - 1
    from then on; its Int32_output copies it (Feedthrough/model.c)."""
    rows = np.loadtxt(reference_fmus.sources / "Feedthrough" / "Feedthrough_in.csv", delimiter=",", skiprows=1,
                      usecols=(0, 5), dtype=object)
    t_in, values = rows[:, 0].astype(float), [[int(v)] for v in rows[:, 1]]
    assert values == [[-2 ** 31], [2 ** 31 - 1]]
    blk = FmuBlock(reference_fmus.path("Feedthrough", "2.0"), interface="me")
    d = Diagram()
    d.add("fmu", blk)
    for p in blk.inputs:  # Int32_input from the table, the others at their start values
        if p.name == "Int32_input":
            d.add("table", FromArray(t_in, values, interpolation="hold", dtype="int32"))
        else:
            d.add(p.name, FromArray([0.0], [start_value(blk.by_name[p.name])], interpolation="hold", dtype=p.dtype))
        d.connect(f"{'table' if p.name == 'Int32_input' else p.name}.y", f"fmu.{p.name}")
    res = simulate(d, 2.0, 0.1, solver=solver)
    expected = np.where(res.time >= 1.0 - 1e-12, 2 ** 31 - 1, -2 ** 31)
    np.testing.assert_array_equal(res["fmu.Int32_output"][:, 0], expected)


@pytest.mark.parametrize("solver", ["rk4", "DOP853"])
def test_a_discrete_input_fed_by_another_fmus_discrete_output_takes_the_value_it_has_after_its_event(
        reference_fmus, solver):
    """a (FMI 2.0 Feedthrough, ME) takes Int32_input from Feedthrough_in.csv; b takes a's Int32_output: both
    outputs equal the table at every point, t = 0 and t = 1 s included."""
    path = reference_fmus.path("Feedthrough", "2.0")
    d = Diagram()
    a, b = d.add("a", FmuBlock(path, interface="me")), d.add("b", FmuBlock(path, interface="me"))
    d.add("table", FromArray([0.0, 1.0], [[-2 ** 31], [2 ** 31 - 1]], interpolation="hold", dtype="int32"))
    d.connect("table.y", "a.Int32_input")
    d.connect("a.Int32_output", "b.Int32_input")
    for blk, name in ((a, "a"), (b, "b")):
        for p in blk.inputs:
            if (name, p.name) not in d.connections:
                d.add(f"{name}_{p.name}", FromArray([0.0], [start_value(blk.by_name[p.name])], interpolation="hold",
                                                    dtype=p.dtype))
                d.connect(f"{name}_{p.name}.y", f"{name}.{p.name}")
    res = simulate(d, 2.0, 0.1, solver=solver)
    expected = np.where(res.time >= 1.0 - 1e-12, 2 ** 31 - 1, -2 ** 31)
    np.testing.assert_array_equal(res["a.Int32_output"][:, 0], expected)
    np.testing.assert_array_equal(res["b.Int32_output"][:, 0], expected)
