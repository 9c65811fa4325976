"""FmuBlock on the zoo's Steps FMU: events that need several passes of the event iteration, step events
asked for by ``CompletedIntegratorStep`` and an end of the simulation asked for there.

Steps counts its events and the passes of its event iteration (3 at each event); an importer that stops
the iteration after one pass gets 1 pass per event (and the FMU refuses to leave Event Mode early), one
that ignores ``enterEventMode`` gets no step events.
"""

import numpy as np
import pytest

pytest.importorskip("fmpy")

from diagrams import Diagram, simulate  # noqa: E402
from fmus import FmuBlock  # noqa: E402

DT = 0.01  # the master's step (RK4: one integrator step, one CompletedIntegratorStep per step)


def _run(block, t_end, solver="rk4"):
    d = Diagram()
    d.add("fmu", block)
    return simulate(d, t_end, DT, solver=solver)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_every_event_gets_all_the_passes_its_fmu_asks_for(zoo, version):
    """The initial event and the time events at t = 1, 2 take 3 passes each (newDiscreteStatesNeeded
    / discreteStatesNeedUpdate twice): passes = 3 events at every communication point."""
    blk = FmuBlock(zoo[("Steps", version)], interface="me", observe=["pass"])
    res = _run(blk, 2.5)
    events = res["fmu.events"][:, 0]
    np.testing.assert_array_equal(events, 1 + np.floor(res.time + 1e-9))
    np.testing.assert_array_equal(res["fmu.passes"][:, 0], 3 * events)
    assert set(res["fmu.pass"][:, 0]) == {3.0}


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("n_passes", [1, 5])
def test_the_number_of_passes_is_the_fmus(zoo, version, n_passes):
    blk = FmuBlock(zoo[("Steps", version)], interface="me", parameters={"n_passes": n_passes})
    res = _run(blk, 1.5)
    np.testing.assert_array_equal(res["fmu.passes"][:, 0], n_passes * res["fmu.events"][:, 0])


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_completed_integrator_step_asks_for_step_events(zoo, version):
    """every = 10: the FMU asks for an event at every 10th accepted step (RK4 at 10 ms: at the
    communication points k = 10, 20, ...; the time events at whole seconds fall on them and are
    handled in the same event): events = 1 + k // 10 at t_k, each with its 3 passes."""
    blk = FmuBlock(zoo[("Steps", version)], interface="me", parameters={"every": 10}, observe=["steps"])
    res = _run(blk, 2.5)
    k = np.arange(len(res.time))
    np.testing.assert_array_equal(res["fmu.steps"][:, 0], k)
    np.testing.assert_array_equal(res["fmu.events"][:, 0], 1 + k // 10)
    np.testing.assert_array_equal(res["fmu.passes"][:, 0], 3 * (1 + k // 10))


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_step_events_with_an_adaptive_solver_get_their_passes(zoo, version):
    blk = FmuBlock(zoo[("Steps", version)], interface="me", parameters={"every": 2}, observe=["steps"])
    res = _run(blk, 2.5, solver="RK45")
    events, steps = res["fmu.events"][:, 0], res["fmu.steps"][:, 0]
    np.testing.assert_array_equal(res["fmu.passes"][:, 0], 3 * events)
    assert np.all(events >= 1 + steps // 2) and events[-1] > 3  # the step events, besides 1 + 2 time events


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_completed_integrator_step_ends_the_simulation(zoo, version):
    """t_end = 1.234: the step ending at 1.24 reports terminateSimulation; the run ends normally with the
    result up to the end of that step (1.24 s, whose values it completed), the reason kept, the instance freed."""
    blk = FmuBlock(zoo[("Steps", version)], interface="me", parameters={"t_end": 1.234})
    res = _run(blk, 2.5)
    assert res.terminated is not None and "ended the simulation at t = 1.24 s" in res.terminated, res.terminated
    assert f"fmi{version[0]}CompletedIntegratorStep" in res.terminated
    assert res.time[-1] == pytest.approx(1.24)
    np.testing.assert_allclose(res["fmu.x"][:, 0], res.time, atol=1e-12)
    assert blk.fmu is None and not blk.unpacked.closed  # freed; the unpacked FMU kept


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_a_co_simulation_fmu_ends_the_simulation_from_its_internal_steps(zoo, version):
    blk = FmuBlock(zoo[("Steps", version)], interface="cs", parameters={"t_end": 1.234})
    res = _run(blk, 2.5)
    assert res.terminated is not None and "in the step from t = 1.23 s" in res.terminated, res.terminated
    assert res.time[-1] == pytest.approx(1.23)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_an_event_iteration_that_does_not_settle_is_refused_naming_the_fmu(zoo, version):
    """1001 passes asked: past the importer's limit of 1000 the run stops with the FMU and time named."""
    from diagrams import SimulationError
    blk = FmuBlock(zoo[("Steps", version)], interface="me", parameters={"n_passes": 1001})
    with pytest.raises(SimulationError, match=r"block 'fmu' \(ModelExchangeFmu\) raised FmuError: FMU 'fmu': the event "
                                              r"iteration at t = 0 s did not converge in 1000 iterations"):
        _run(blk, 0.5)
    ok = FmuBlock(zoo[("Steps", version)], interface="me", parameters={"n_passes": 1000})
    assert _run(ok, 0.05)["fmu.passes"][-1, 0] == 1000
