"""FmuBlock on the hand-written zoo FMUs (tests/fmus/fmu_zoo): events, types, arrays, derivatives, failures.

These FMUs do what tool FMUs do and this project's exporter does not, so the importer is checked
against the standard and closed forms, not against its own exporter.
"""

import math

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")

from tests.fmus import fmu_zoo  # noqa: E402
from tests.fmus.integrator_loop import integrator_loop  # noqa: E402
from blocks import Constant, FromArray, Sine  # noqa: E402
from diagrams import Diagram, simulate  # noqa: E402
from diagrams import SimulationError  # noqa: E402
from fmus import FmuBlock, FmuError  # noqa: E402

G, E, H0, V_MIN = 9.81, 0.7, 1.0, 0.1


def ball_height(t, e=E):
    """Closed form of the bouncing ball: parabolas between impacts, v := -e v, rest below V_MIN."""
    t0, h0, v0 = 0.0, H0, 0.0
    while True:
        t_hit = t0 + (v0 + math.sqrt(v0 * v0 + 2 * G * h0)) / G
        if t <= t_hit:
            dt = t - t0
            return h0 + v0 * dt - 0.5 * G * dt * dt
        v_hit = v0 - G * (t_hit - t0)
        t0, h0, v0 = t_hit, 0.0, -e * v_hit
        if v0 < V_MIN:
            return 0.0


def _alone(block, t_end, dt, **kw):
    d = Diagram()
    d.add("fmu", block)
    return simulate(d, t_end, dt, **kw)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("solver", ["rk4", "RK45"])
def test_state_events_of_a_model_exchange_fmu_are_located(zoo, version, solver):
    """The ball's impacts (event indicator h) are located inside the master's steps and the event
    iteration applies v := -e v: heights at the communication points match the closed form to 1e-9
    through ~10 bounces, with RK4 at 10 ms (exact for parabolas) and with RK45."""
    res = _alone(FmuBlock(zoo[("BouncingBall", version)], interface="me"), 3.0, 1e-2, solver=solver)
    exact = np.array([ball_height(t) for t in res.time])
    np.testing.assert_allclose(res["fmu.h"][:, 0], exact, atol=1e-9)
    assert res["fmu.h"][:, 0].min() >= -1e-9 and exact[-1] == 0.0  # never below ground; resting at the end


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_a_co_simulation_fmu_handles_its_events_inside_do_step(zoo, version):
    res = _alone(FmuBlock(zoo[("BouncingBall", version)], interface="cs", step_size=1e-2), 3.0, 1e-2)
    exact = np.array([ball_height(t) for t in res.time])
    np.testing.assert_allclose(res["fmu.h"][:, 0], exact, atol=1e-9)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("interface, solver", [("me", "rk4"), ("me", "RK45"), ("cs", "rk4")])
def test_time_events_step_the_counter_at_whole_seconds(zoo, version, interface, solver):
    """Stair announces its next time event; the master cuts the step there (ME: 30 ms steps, so the
    events fall inside steps; some on log points) and the Integer output is floor(t) + 1 from t = k
    on, with the fixed-step and the adaptive solver alike."""
    dt = 0.03 if interface == "me" else 0.01
    blk = FmuBlock(zoo[("Stair", version)], interface=interface, step_size=dt)
    res = _alone(blk, 3.6, dt, solver=solver)
    np.testing.assert_array_equal(res["fmu.counter"][:, 0], np.floor(res.time + 1e-9) + 1)


def _feed(block, values):
    d = Diagram()
    d.add("fmu", block)
    for i, (name, v) in enumerate(values.items()):
        d.add(f"c{i}", Constant(v))
        d.connect(f"c{i}.y", f"fmu.{name}", check_units=False)
    return simulate(d, 0.2, 0.1)


@pytest.mark.parametrize("interface", ["me", "cs"])
def test_every_variable_type_is_a_port_fmi2(zoo, interface):
    """Real, Integer (rounded) and Boolean (true above 0.5) inputs fed through; an output declared
    with no dependencies depends on no input, one that declares none on all of them."""
    blk = FmuBlock(zoo[("Feedthrough", "2.0")], interface=interface, vectors=True)
    assert blk.output_dependencies("y.const") == () and blk.output_dependencies("y.real") == ("u.real",)
    assert set(blk.output_dependencies("y.sum")) == {p.name for p in blk.inputs}
    res = _feed(blk, {"u.real": [1.25], "u.int": [2.6], "u.bool": [0.7], "u.vec": [1.0, 2.0, 3.0]})
    assert res["fmu.y.real"][-1, 0] == 1.25 and res["fmu.y.int"][-1, 0] == 3.0 and res["fmu.y.bool"][-1, 0] == 1.0
    np.testing.assert_array_equal(res["fmu.y.vec"][-1], [1.0, 2.0, 3.0])


@pytest.mark.parametrize("interface", ["me", "cs"])
def test_every_variable_type_is_a_port_fmi3(zoo, interface):
    """Float64, Float32 (single precision), Int32, Boolean, and an FMI 3.0 array as a vector port."""
    blk = FmuBlock(zoo[("Feedthrough", "3.0")], interface=interface)
    assert blk.input_port("u.vec").size == 3 and blk.output_port("y.vec").size == 3
    res = _feed(blk, {"u.float64": [0.1], "u.float32": [0.1], "u.int32": [-2.4], "u.bool": [0.2],
                      "u.vec": [4.0, 5.0, 6.0]})
    assert res["fmu.y.float64"][-1, 0] == 0.1 and res["fmu.y.float32"][-1, 0] == float(np.float32(0.1))
    assert res["fmu.y.int32"][-1, 0] == -2.0 and res["fmu.y.bool"][-1, 0] == 0.0
    np.testing.assert_array_equal(res["fmu.y.vec"][-1], [4.0, 5.0, 6.0])


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_cs_fmu_fed_by_from_array_matches_fmpy_to_rounding(zoo, version):
    path = zoo[("Integrator", version)]
    h = 0.01
    t = np.arange(0.0, 1.0 + h / 2, h)
    u = np.sin(3 * t)
    table = np.array(list(zip(t, u)), dtype=[("time", float), ("u", float)])
    ref = fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=1.0, step_size=h, output_interval=h,
                            input=table, output=["x"])
    d = Diagram()
    d.add("src", FromArray(t, u[:, None], interpolation="hold", sample_time=h))
    d.add("fmu", FmuBlock(path, interface="cs", step_size=h))
    d.connect("src.y", "fmu.u", check_units=False)
    res = simulate(d, 1.0, h)
    np.testing.assert_allclose(res["fmu.x"][:, 0], ref["x"], rtol=0, atol=1e-14)


def test_input_derivatives_reach_an_fmu_that_interpolates_its_inputs(zoo):
    """Integrator (FMI 2.0, canInterpolateInputs) fed by sin t: with extrapolation="linear" it gets
    the input's slope (fmi2SetRealInputDerivatives) and integrates to O(h^2); held, to O(h)."""
    h = 0.05
    errors = {}
    for ex in ("hold", "linear"):
        d = Diagram()
        d.add("src", Sine(amplitude=1.0, omega=1.0))
        d.add("fmu", FmuBlock(zoo[("Integrator", "2.0")], interface="cs", step_size=h))
        d.connect("src.y", "fmu.u", check_units=False)
        res = simulate(d, 3.0, h, extrapolation=ex)
        errors[ex] = np.abs(res["fmu.x"][:, 0] - (1 - np.cos(res.time))).max()
    print(errors)
    assert errors["linear"] < 0.05 * errors["hold"]


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_output_derivatives_drive_the_extrapolation_of_coupled_fmus(zoo, version):
    """Two Integrators in feedback (x1' = -x2, x2' = x1: cos and sin), Jacobi coupling: the linear
    coupling extrapolates from the FMUs' output derivatives (maxOutputDerivativeOrder = 1) and its
    error is far below the zero-order hold's."""
    h = math.pi / 60
    errors = {}
    for ex in ("hold", "linear"):
        res = simulate(integrator_loop(zoo, version, h), 2 * math.pi, h, coupling="jacobi", extrapolation=ex)
        errors[ex] = max(np.abs(res["a.x"][:, 0] - np.cos(res.time)).max(),
                         np.abs(res["b.x"][:, 0] - np.sin(res.time)).max())
    print(errors)
    assert errors["linear"] < 0.1 * errors["hold"]


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_an_fmu_that_fails_in_do_step_is_named_with_its_log_and_the_result_kept(zoo, version):
    blk = FmuBlock(zoo[("Failing", version)], interface="cs", step_size=0.1)
    d = Diagram()
    d.add("src", Constant([1.0]))
    d.add("failing", blk)
    d.connect("src.y", "failing.u", check_units=False)
    with pytest.raises(SimulationError) as info:
        simulate(d, 1.0, 0.1)
    msg = str(info.value)
    assert f"fmi{version[0]}DoStep returned Error at t = 0.5 s" in msg, msg
    assert "'failing'" in msg and "simulated solver failure" in msg, msg
    assert info.value.time == pytest.approx(0.5)
    np.testing.assert_allclose(info.value.result["failing.x"][:, 0], info.value.result.time, atol=1e-12)
    assert info.value.result.time[-1] == pytest.approx(0.5)
    assert blk.fmu is None and not blk.unpacked.closed  # freed; the unpacked FMU kept


def test_a_binary_without_the_optional_functions_still_loads_and_runs(zoo):
    """NoOptional exports no state, directional-derivative or input/output-derivative functions:
    FMPy's own classes refuse to load it; FmuBlock binds those only when called."""
    from fmpy.fmi2 import FMU2Slave

    path = zoo[("NoOptional", "2.0")]
    folder = fmpy.extract(str(path))
    md = fmpy.read_model_description(str(path))
    with pytest.raises(AttributeError, match="fmi2GetFMUstate|undefined symbol"):
        FMU2Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier=md.coSimulation.modelIdentifier)
    for interface in ("me", "cs"):
        blk = FmuBlock(path, interface=interface, step_size=0.1)
        d = Diagram()
        d.add("src", Constant([2.0]))
        d.add("fmu", blk)
        d.connect("src.y", "fmu.u", check_units=False)
        res = simulate(d, 1.0, 0.1)
        np.testing.assert_allclose(res["fmu.x"][:, 0], 2.0 * res.time, atol=1e-12)
    d = Diagram()
    d.add("src", Constant([2.0]))
    d.add("fmu", FmuBlock(path, interface="cs", step_size=0.1))
    d.connect("src.y", "fmu.u", check_units=False)
    with pytest.raises(Exception, match=r"which co-simulation block\(s\) \['fmu'\] cannot save"):
        simulate(d, 1.0, 0.1, extrapolation="linear", cosim_iterations=2)
    blk = FmuBlock(path, interface="cs", step_size=0.1)
    blk.start(0.0)
    try:
        with pytest.raises(FmuError, match="cannot get and set its state"):
            blk.get_state()
        with pytest.raises(FmuError, match="does not export the FMI function fmi2GetFMUstate"):
            blk._fmi.get_fmu_state()  # past the can_roll_back check: the binding names the function
    finally:
        blk.stop()


def test_broken_fmus_are_refused_with_the_cause(zoo, tmp_path):
    with pytest.raises(FmuError, match="is not an FMU: it is not a zip archive"):
        FmuBlock(fmu_zoo.corrupt_fmu(tmp_path))
    with pytest.raises(FmuError, match="the archive has no modelDescription.xml"):
        FmuBlock(fmu_zoo.fmu_without_model_description(tmp_path))
    with pytest.raises(FmuError, match=r"no binary for this platform .*it has binaries for: darwin64, win64"):
        FmuBlock(fmu_zoo.fmu_without_binary(zoo[("Integrator", "2.0")], tmp_path))
    with pytest.raises(FmuError, match="malformed modelDescription.xml"):
        FmuBlock(fmu_zoo.fmu_with_malformed_xml(zoo[("Integrator", "3.0")], tmp_path))


def test_parameter_min_max_of_a_tool_fmu_is_enforced(zoo):
    with pytest.raises(Exception, match=r"e = 1.5 is outside \[0.5, 1\]"):
        FmuBlock(zoo[("BouncingBall", "3.0")], parameters={"e": 1.5})
    res = _alone(FmuBlock(zoo[("BouncingBall", "2.0")], interface="me", parameters={"e": 0.5}), 2.0, 1e-2)
    np.testing.assert_allclose(res["fmu.h"][:, 0], [ball_height(t, e=0.5) for t in res.time], atol=1e-9)


def test_fmi2_log_messages_reach_their_own_instance_after_fmpy_used_the_logger_proxy(zoo):
    """FMPy's FMI 2.0 logger proxy is one per process: simulate_fmu installs its own logger and frees it
    when it returns. FmuBlock reinstalls a process-wide logger at each instantiation and routes every
    message by its componentEnvironment, so a later FMU logs safely and into its own block's error."""
    path = zoo[("Failing", "2.0")]
    with pytest.raises(Exception):
        fmpy.simulate_fmu(str(path), stop_time=1.0, output_interval=0.1, logger=lambda *a: None)
    d = Diagram()
    d.add("src", Constant([1.0]))
    d.add("a", FmuBlock(path, step_size=0.1))
    d.add("b", FmuBlock(path, step_size=0.1, parameters={"t_fail": 0.3}))
    d.connect("src.y", "a.u", check_units=False)
    d.connect("src.y", "b.u", check_units=False)
    with pytest.raises(SimulationError) as info:
        simulate(d, 1.0, 0.1)
    msg = str(info.value)
    assert "FMU 'b': fmi2DoStep returned Error at t = 0.3 s" in msg and "failed at t = 0.3" in msg, msg
    assert "failed at t = 0.5" not in msg


@pytest.mark.parametrize("interface", ["me", "cs"])
def test_structural_parameters_size_the_ports_and_states_of_an_fmi3_fmu(zoo, interface):
    """StateSpace's arrays are sized by structural parameters m, n, r: set in the constructor, they
    shape the ports (u[2] -> y[2]) and the states (3), and reach the FMU in configuration mode; the
    output matches the matrix exponential of the resized system (ME RK4 at 10 ms: 1e-9; CS: 1e-12)."""
    from scipy.linalg import expm

    A = np.array([[0, 1, 0], [0, 0, 1], [-1, -2, -3.0]])
    B = np.array([[0, 0], [1, 0], [0, 1.0]])
    u = np.array([0.5, -0.5])
    blk = FmuBlock(zoo[("StateSpace", "3.0")], interface=interface, step_size=0.01,
                   parameters={"m": 2, "n": 3, "r": 2, "A": A.ravel().tolist(), "B": B.ravel().tolist(),
                               "C": [1, 0, 0, 0, 1, 0], "D": [0, 0, 0, 0], "x0": [1, 0, 0]})
    assert blk.input_port("u").size == 2 and blk.output_port("y").size == 2
    assert interface == "cs" or blk.n_states == 3
    d = Diagram()
    d.add("u", Constant(u.tolist()))
    d.add("ss", blk)
    d.connect("u.y", "ss.u", check_units=False)
    res = simulate(d, 2.0, 0.01)
    M = np.zeros((5, 5))
    M[:3, :3], M[:3, 3:] = A, B
    exact = np.array([(expm(M * t) @ np.r_[1.0, 0.0, 0.0, u])[:2] for t in res.time])
    np.testing.assert_allclose(res["ss.y"], exact, atol=1e-9 if interface == "me" else 1e-12)
    with pytest.raises(Exception, match="structural parameter 'n' shapes the ports"):
        blk.set_parameter("n", 2)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_discrete_inputs_of_a_model_exchange_fmu_are_set_at_events(zoo, version):
    """FMI lets an FMU take discrete inputs (Integer, Boolean) only in event mode: they are sampled at
    the communication points and taken in at an event there (the zoo refuses them in continuous-time
    mode, as tool FMUs do). A step 1 -> 2 at t = 0.5 shows at t = 0.5."""
    blk = FmuBlock(zoo[("Feedthrough", version)], interface="me", vectors=True)
    names = [p.name for p in blk.inputs]
    d = Diagram()
    d.add("fmu", blk)
    for i, p in enumerate(blk.inputs):
        values = [[1.0] * p.size, [2.0] * p.size]
        d.add(f"s{i}", FromArray([0.0, 0.5], values, interpolation="hold", sample_time=0.1))
        d.connect(f"s{i}.y", f"fmu.{p.name}", check_units=False)
    res = simulate(d, 1.0, 0.1)
    integer = "fmu.y.int" if version == "2.0" else "fmu.y.int32"
    np.testing.assert_array_equal(res[integer][:, 0], np.where(res.time >= 0.5 - 1e-12, 2.0, 1.0))
    assert res["fmu.y.bool"][:, 0].tolist() == [1.0] * len(res.time)  # 1.0 and 2.0 are both true
    assert "u.bool" in names


def test_integer_inputs_out_of_their_types_range_are_refused(zoo):
    d = Diagram()
    d.add("fmu", FmuBlock(zoo[("Feedthrough", "3.0")], interface="cs", step_size=0.1))
    for i, (name, v) in enumerate({"u.float64": [0.0], "u.float32": [0.0], "u.int32": [3e9], "u.bool": [0.0],
                                   "u.vec": [0.0, 0.0, 0.0]}.items()):
        d.add(f"c{i}", Constant(v))
        d.connect(f"c{i}.y", f"fmu.{name}", check_units=False)
    with pytest.raises(SimulationError, match=r"input 'u.int32' at t = 0 s: 3000000000.0 is outside the range "
                                              r"of Int32, \[-2147483648, 2147483647\]"):
        simulate(d, 0.2, 0.1)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("interface", ["me", "cs"])
def test_an_fmu_that_ends_the_simulation_ends_the_run_normally(zoo, version, interface):
    """Stair with t_stop = 2.5 reports terminateSimulation (ME: in the event iteration; CS: FMI 2.0
    doStep Discard with fmi2Terminated, FMI 3.0 doStep's flag): no error, the result up to there,
    the reason kept in result.terminated, the instance freed. The result ends where the FMU ended the
    simulation, 2.5 s (a communication point), with the values valid there (the counter's 3 after the event)."""
    blk = FmuBlock(zoo[("Stair", version)], interface=interface, step_size=0.1, parameters={"t_stop": 2.5})
    res = _alone(blk, 4.0, 0.1)
    assert res.terminated is not None and "ended the simulation" in res.terminated, res.terminated
    assert res.time[-1] == pytest.approx(2.5) and res["fmu.counter"][-1, 0] == 3
    np.testing.assert_array_equal(res["fmu.counter"][:, 0], np.floor(res.time + 1e-9) + 1)
    assert blk.fmu is None and not blk.unpacked.closed  # freed; the unpacked FMU kept
