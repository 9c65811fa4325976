"""``FmuBlock(..., observe=[...])``: further variables of an FMU (locals, parameters) as output ports,
equal to what FMPy's ``simulate_fmu(..., output=[name])`` records at the same times."""

import numpy as np
import pytest

pytest.importorskip("fmpy")

from fmpy import simulate_fmu  # noqa: E402

from blocks import BlockError  # noqa: E402
from diagrams import Diagram, simulate  # noqa: E402
from fmus import FmuBlock  # noqa: E402

KIND = {"me": "ModelExchange", "cs": "CoSimulation"}


def _run(block, t_end, dt):
    d = Diagram()
    d.add("fmu", block)
    return simulate(d, t_end, dt)


def _fmpy(path, interface, names, t_end, dt, **kw):
    """FMPy's record at the communication points, the values after the events where it logs twice."""
    solver = {"solver": "Euler"} if interface == "me" else {}  # Steps' counters are exact with any solver
    rec = simulate_fmu(str(path), fmi_type=KIND[interface], stop_time=t_end, step_size=dt, output_interval=dt,
                       output=names, **solver, **kw)
    t = rec["time"]
    return rec[np.r_[t[1:] != t[:-1], True]]


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("interface", ["me", "cs"])
def test_observed_locals_equal_fmpys_record(zoo, version, interface):
    """Steps' Integer locals ``steps`` (accepted integrator steps) and ``pass``, and its Real local
    ``der(x)``, with step events every 10 steps: equal to FMPy's record at every point."""
    path = zoo[("Steps", version)]
    names = ["steps", "pass", "der(x)"]
    res = _run(FmuBlock(path, interface=interface, parameters={"every": 10}, observe=names), 2.5, 0.01)
    ref = _fmpy(path, interface, names, 2.5, 0.01, start_values={"every": 10})
    np.testing.assert_array_equal(ref["time"], res.time)
    for name in names:
        np.testing.assert_array_equal(res[f"fmu.{name}"][:, 0], ref[name], err_msg=name)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_observed_real_locals_of_a_co_simulation_fmu_equal_fmpys_record(zoo, version):
    path = zoo[("BouncingBall", version)]
    res = _run(FmuBlock(path, interface="cs", observe=["der(h)", "der(v)"]), 2.0, 0.01)
    ref = _fmpy(path, "cs", ["der(h)", "der(v)"], 2.0, 0.01)
    np.testing.assert_array_equal(ref["time"], res.time)
    np.testing.assert_allclose(res["fmu.der(h)"][:, 0], ref["der(h)"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(res["fmu.der(v)"][:, 0], ref["der(v)"], rtol=0, atol=1e-12)


@pytest.mark.parametrize("interface", ["me", "cs"])
def test_observed_ports_have_the_variables_name_unit_and_no_feedthrough(zoo, interface):
    blk = FmuBlock(zoo[("BouncingBall", "3.0")], interface=interface, observe=["der(v)", "g", "e"])
    ports = {p.name: p for p in blk.outputs}
    assert list(ports) == ["h", "v", "der(v)", "g", "e"]
    assert (ports["der(v)"].unit, ports["g"].unit, ports["g"].description) == ("m/s2", "m/s2", "Gravity")
    assert all(ports[n].depends_on == () for n in ("der(v)", "g", "e"))


def test_an_observed_parameter_has_the_value_it_was_given(zoo):
    blk = FmuBlock(zoo[("BouncingBall", "2.0")], interface="me", parameters={"g": 5.0}, observe=["g", "der(v)"])
    res = _run(blk, 0.1, 0.05)
    np.testing.assert_array_equal(res["fmu.g"][:, 0], 5.0)
    np.testing.assert_array_equal(res["fmu.der(v)"][:, 0], -5.0)


def test_an_unknown_observed_name_is_refused_with_the_near_names(zoo):
    with pytest.raises(BlockError, match=r"FMU 'BouncingBall-2.0.fmu' has no variable 'der\(hh\)' to observe; "
                                         r"near names: der\(h\), der\(v\)"):
        FmuBlock(zoo[("BouncingBall", "2.0")], observe=["der(hh)"])
    with pytest.raises(BlockError, match=r"no variable 'zzzzzz' to observe; near names: none"):
        FmuBlock(zoo[("BouncingBall", "2.0")], observe=["zzzzzz"])


def test_observing_a_port_is_refused(zoo):
    with pytest.raises(BlockError, match=r"FMU 'Integrator-3.0.fmu': 'x' is a port already"):
        FmuBlock(zoo[("Integrator", "3.0")], observe=["x"])
