"""The FMU zoo (tests/fmus/fmu_zoo): small FMUs written by hand in C from the FMI 2.0 and 3.0 standards.

Each one passes FMPy's validation, runs in FMPy's simulate_fmu (Model Exchange with CVode, and
Co-Simulation) and matches its closed form with tolerances of our own:

* Co-Simulation (RK4 at the fixed internal step 1e-3 s, events located inside doStep): the models' solutions
  are polynomials that RK4 integrates exactly, so the ball's h, v and energy and the integrator's x match to
  1e-12 (the ball's bounces are located to ~1e-13 s);
* Model Exchange with CVode at relative tolerance 1e-8: the ball's height to 1e-6 m, its velocity to 5e-5 m/s,
  its energy h + v^2/2g to 1e-6 m, its impact times to 1e-5 s (the first to 1e-7 s); the integrator (of a
  piecewise-constant input) to 1e-10;
* outputs of the Feedthrough: equal to the inputs to 1e-12 (Float32 to 1e-6);
* the StateSpace oscillator (FMI 3.0, sizes set by structural parameters in Configuration Mode): its first
  states to 1e-6 in Model Exchange, and in Co-Simulation to 1e-12 of the closed form and 1e-13 of RK4 in numpy;
  y = C x + D u and der(x) = A x + B u of other sizes to 1e-12.

Stair with t_stop > 0 ends the simulation at the time event t_stop: the event iteration's terminateSimulation
(Model Exchange), fmi2Discard with fmi2Terminated and fmi2LastSuccessfulTime (FMI 2.0 Co-Simulation), fmi3DoStep's
terminateSimulation and lastSuccessfulTime (FMI 3.0), exactly at t_stop; then only Terminate is allowed.

NoOptional cannot be loaded by FMPy (which binds every function at load time): it is driven with ctypes.
"""

import ctypes
import math
import subprocess
import zipfile
from xml.etree import ElementTree

import numpy as np
import pytest
from fmpy import calloc, free, read_model_description, simulate_fmu, supported_platforms
from fmpy.fmi1 import FMICallException, printLogMessage
from fmpy.fmi2 import FMU2Model, FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE
from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2EventInfo, fmi2LastSuccessfulTime
from fmpy.fmi2 import fmi2Terminated
from fmpy.fmi3 import FMU3Model, FMU3Slave
from fmpy.logging import addLoggerProxy
from fmpy.validation import validate_fmu
from lxml.etree import XMLSyntaxError

from tests.fmus import fmu_zoo

KINDS = ("ModelExchange", "CoSimulation")
VERSIONS = ("2.0", "3.0")
ME_RTOL = 1e-8  # CVode's relative tolerance in Model Exchange
OPTIONAL_FMI2 = ("fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize",
                 "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate", "fmi2GetDirectionalDerivative",
                 "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives")


# FMPy's logger proxy (fmpy.logging.addLoggerProxy, which formats the variadic FMI 2.0 log calls) keeps one
# process-wide Python logger: the last one added.  simulate_fmu(logger=...) adds one that dies with its FMU; an
# FMI 2.0 FMU logging through FMPy's default callbacks after that calls freed memory.  Before and after each
# test, and after each simulate_logged, the proxy is given a logger that lives as long as the process (and
# prints, as FMPy's default does).
_LIVE_LOGGER = fmi2CallbackLoggerTYPE(printLogMessage)


def restore_fmpy_logger():
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _LIVE_LOGGER
    addLoggerProxy(ctypes.byref(callbacks))  # the proxy keeps the function, not the struct


@pytest.fixture(autouse=True)
def live_fmpy_logger():
    restore_fmpy_logger()
    yield
    restore_fmpy_logger()


def simulate_logged(fmu, version, messages, **kwargs):
    """simulate_fmu with the FMU's log messages appended to messages as (status, message)."""
    if version == "2.0":
        logger = lambda env, name, status, category, message: messages.append((status, message.decode()))
    else:
        logger = lambda env, status, category, message: messages.append((status, message.decode()))
    try:
        return simulate_fmu(str(fmu), logger=logger, **kwargs)
    finally:
        restore_fmpy_logger()


def simulate(fmu, kind, **kwargs):
    if kind == "ModelExchange":
        kwargs.setdefault("relative_tolerance", ME_RTOL)
    return simulate_fmu(str(fmu), fmi_type=kind, **kwargs)


def events(result):
    """(the times that occur twice in a Model Exchange result: events, mask of the rows at those times)"""
    t = result["time"]
    twice = np.zeros(len(t), bool)
    twice[1:] |= np.diff(t) == 0
    twice[:-1] |= np.diff(t) == 0
    return np.unique(t[twice]), twice


def fmi2_callbacks(messages):
    """FMI 2.0 callbacks whose logger appends (status, message) to messages (no proxy: the zoo FMUs log
    formatted messages without variadic arguments)."""
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(lambda env, name, status, category, message:
                                              messages.append((status, message.decode())))
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    return callbacks


def slave(zoo, name, version, tmp_path, messages, kind="CoSimulation", **options):
    """An instantiated FMPy instance of a zoo FMU (Co-Simulation, or kind="ModelExchange"), logging into
    messages; options go to instantiate (FMI 3.0 Co-Simulation: earlyReturnAllowed, ...)."""
    path = zoo[name, version]
    md = read_model_description(str(path))
    unzipdir = tmp_path / f"{name}-{version}"
    if not unzipdir.exists():  # not over a binary that an instance may have loaded
        with zipfile.ZipFile(path) as archive:
            archive.extractall(unzipdir)
    interface = md.coSimulation if kind == "CoSimulation" else md.modelExchange
    kwargs = dict(guid=md.guid, unzipDirectory=str(unzipdir), modelIdentifier=interface.modelIdentifier)
    if version == "2.0":
        fmu = (FMU2Slave if kind == "CoSimulation" else FMU2Model)(**kwargs)
        fmu.zoo_callbacks = fmi2_callbacks(messages)  # kept alive with the instance
        fmu.instantiate(callbacks=fmu.zoo_callbacks, **options)
    else:
        fmu = (FMU3Slave if kind == "CoSimulation" else FMU3Model)(**kwargs)
        fmu.instantiate(logMessage=lambda env, status, category, message: messages.append((status, message.decode())),
                        **options)
    return fmu, {v.name: v.valueReference for v in md.modelVariables}


def initialize(fmu, version, start_time=0.0):
    if version == "2.0":
        fmu.setupExperiment(startTime=start_time)
        fmu.enterInitializationMode()
    else:
        fmu.enterInitializationMode(startTime=start_time)
    fmu.exitInitializationMode()


def do_step(fmu, t, h):
    fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)


# ------------------------------------------------------------------------------------------------ the builder
def test_build_writes_only_the_fmus(zoo):
    assert set(zoo) == set(fmu_zoo.FMUS) and len(zoo) == len(fmu_zoo.FMUS) == 26
    out_dir = next(iter(zoo.values())).parent
    assert sorted(p.name for p in out_dir.iterdir()) == sorted(f"{n}-{v}.fmu" for n, v in fmu_zoo.FMUS)
    for (name, version), path in zoo.items():
        with zipfile.ZipFile(path) as archive:
            assert sorted(archive.namelist()) == sorted(
                ["modelDescription.xml", f"binaries/{fmu_zoo.PLATFORMS[version]}/{name}.so"])


def test_build_rejects_unknown_models_and_versions(tmp_path):
    with pytest.raises(ValueError, match="unknown zoo FMU"):
        fmu_zoo.build("Pendulum", "2.0", tmp_path)
    with pytest.raises(ValueError, match="NoOptional exists for FMI 2.0"):
        fmu_zoo.build("NoOptional", "3.0", tmp_path)
    with pytest.raises(ValueError, match="StateSpace exists for FMI 3.0"):
        fmu_zoo.build("StateSpace", "2.0", tmp_path)
    assert fmu_zoo.build("Stair", "3", tmp_path).name == "Stair-3.0.fmu"


@pytest.mark.parametrize("name, version", fmu_zoo.FMUS)
def test_validate_fmu_finds_no_problem(zoo, name, version):
    assert validate_fmu(str(zoo[name, version])) == []


GETTERS = {"Real": "getReal", "Integer": "getInteger", "Boolean": "getBoolean",
           "Float64": "getFloat64", "Float32": "getFloat32", "Int32": "getInt32", "UInt64": "getUInt64"}


@pytest.mark.parametrize("name, version", [key for key in fmu_zoo.FMUS if key[0] != "NoOptional"])
def test_the_binary_has_the_variables_of_its_model_description(zoo, name, version, tmp_path):
    """Value references, types, array sizes (at the start values of the structural parameters) and start
    values of modelDescription.xml and of the C agree (NoOptional has the Integrator's C)."""
    md = read_model_description(str(zoo[name, version]))
    messages = []
    fmu, _ = slave(zoo, name, version, tmp_path, messages)
    initialize(fmu, version)
    for v in md.modelVariables:
        n = math.prod(v.shape)
        get = getattr(fmu, GETTERS[v.type])
        values = get([v.valueReference]) if version == "2.0" else get([v.valueReference], nValues=n)
        assert len(values) == n
        if v.start is not None:
            start = [float({"true": 1, "false": 0}.get(s, s)) for s in v.start.split()]
            assert [float(x) for x in values] == start, v.name
    assert messages == []
    fmu.freeInstance()


def test_platform_folders_are_the_ones_fmpy_expects(zoo):
    assert fmu_zoo.PLATFORMS == {"2.0": "linux64", "3.0": "x86_64-linux"}  # FMI 2.0 names, FMI 3.0 tuples
    for path in zoo.values():
        assert supported_platforms(str(path)) == ["linux64"]  # FMPy reports both as linux64


# ------------------------------------------------------------------------------------------------ BouncingBall
G, E, H0, V_MIN = 9.81, 0.7, 1.0, 0.1


def bouncing_ball(t, e=E):
    """Closed form: (h(t), v(t), impact times, apex heights of the flights after each impact)."""
    t_impact, speed = math.sqrt(2 * H0 / G), math.sqrt(2 * G * H0)
    h, v = H0 - G / 2 * t**2, -G * t
    impacts, apexes = [], []
    while True:
        impacts.append(t_impact)
        speed *= e
        after = t >= t_impact
        if speed < V_MIN:  # stays on the ground
            h[after], v[after] = 0.0, 0.0
            return h, v, np.array(impacts), np.array(apexes)
        s = t[after] - t_impact
        h[after], v[after] = speed * s - G / 2 * s**2, speed - G * s
        apexes.append(speed**2 / (2 * G))
        t_impact += 2 * speed / G


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("kind", KINDS)
def test_bouncing_ball_matches_its_closed_form(zoo, version, kind):
    result = simulate(zoo["BouncingBall", version], kind, output_interval=0.01, stop_time=3.0)
    t, h, v = result["time"], result["h"], result["v"]
    h_exact, v_exact, impacts, apexes = bouncing_ball(t)
    assert len(impacts) == 11 and np.allclose(apexes, H0 * E ** (2 * np.arange(1, 11)))  # e^2 h0, e^4 h0, ...
    tol_h, tol_v, tol_energy = (1e-6, 5e-5, 1e-6) if kind == "ModelExchange" else (1e-12, 1e-12, 1e-12)
    at_event = np.zeros(len(t), bool)
    if kind == "ModelExchange":  # the events are recorded twice: at the impact times
        event_times, at_event = events(result)
        assert event_times[0] == pytest.approx(math.sqrt(2 * H0 / G), abs=1e-7)
        assert np.abs(event_times - impacts).max() < 1e-5
    assert np.abs(h - h_exact)[~at_event].max() < tol_h
    assert np.abs(v - v_exact)[~at_event].max() < tol_v
    # energy in each flight k: h + v^2/(2 g) is the apex e^(2k) h0
    for k, apex in enumerate(apexes):
        flight = (t > impacts[k] + 1e-4) & (t < impacts[k + 1] - 1e-4) & ~at_event
        assert flight.sum() >= 1
        assert np.abs(h + v**2 / (2 * G) - apex)[flight].max() < tol_energy
    resting = t > impacts[-1] + 1e-4
    assert resting.sum() > 40 and np.all(h[resting] == 0) and np.all(v[resting] == 0)
    assert h.min() > -1e-9


@pytest.mark.parametrize("version", VERSIONS)
def test_bouncing_ball_parameters(zoo, version):
    fmu = zoo["BouncingBall", version]
    result = simulate(fmu, "CoSimulation", output_interval=0.01, start_values={"e": 0.8, "h": 2.0})
    first = math.sqrt(2 * 2.0 / G)
    after = result["time"] > first
    s = result["time"][after] - first
    assert np.abs(result["v"][after][s < 0.1] - (0.8 * G * first - G * s[s < 0.1])).max() < 1e-9
    messages = []
    with pytest.raises(FMICallException):
        simulate_logged(fmu, version, messages, fmi_type="CoSimulation", start_values={"e": 0.3})
    setter = "fmi2SetReal" if version == "2.0" else "fmi3SetFloat64"
    assert messages == [(3, f"{setter}: e = 0.3 is outside its range [0.5, 1]")]


# ------------------------------------------------------------------------------------------------------ Stair
@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("kind", KINDS)
def test_stair_counts_time_events(zoo, version, kind):
    result = simulate(zoo["Stair", version], kind, output_interval=0.1, stop_time=10.0)
    t, counter = result["time"], result["counter"]
    assert counter.dtype == np.int32 and counter[0] == 1
    last_at_time = np.append(np.diff(t) != 0, True)  # the value after the events at that time
    assert np.array_equal(counter[last_at_time], np.floor(t[last_at_time] + 1e-9).astype(int) + 1)
    assert counter[-1] == 11
    if kind == "ModelExchange":  # the time events, each recorded before and after
        event_times, _ = events(result)
        assert np.array_equal(event_times, np.arange(1.0, 11.0))
        before = np.flatnonzero(~last_at_time)
        assert np.array_equal(counter[before], t[before].astype(int))


# Stair with t_stop > 0 ends the simulation at the time event t >= t_stop (after the counter's increment there):
# t_stop = 3 coincides with a step of the counter (4 at t_stop), t_stop = 2.5 does not (3 at t_stop) but is
# announced as a time event too, so that the simulation ends exactly there
T_STOP = {3.0: 4, 2.5: 3}  # t_stop: the counter at t_stop, after the event
ENDED = "illegal call in the state after terminateSimulation (call Terminate)"


def test_stair_t_stop_is_a_fixed_parameter(zoo, tmp_path):
    for version in VERSIONS:
        v = {v.name: v for v in read_model_description(str(zoo["Stair", version])).modelVariables}["t_stop"]
        assert (v.causality, v.variability, v.start, v.unit, v.min) == ("parameter", "fixed", "0", "s", "0")
    messages = []
    fmu, vr = slave(zoo, "Stair", "2.0", tmp_path, messages)
    with pytest.raises(FMICallException):
        fmu.setReal([vr["t_stop"]], [-1.0])
    assert messages[-1] == (3, "fmi2SetReal: t_stop = -1 is outside its range [0, inf]")
    fmu.reset()
    initialize(fmu, "2.0")
    with pytest.raises(FMICallException):
        fmu.setReal([vr["t_stop"]], [3.0])
    assert messages[-1] == (3, ("fmi2SetReal: t_stop cannot be set in Step Mode: it is a fixed parameter or has "
                                "an exact start value"))
    fmu.freeInstance()


def restore(fmu, version, state):
    (fmu.setFMUstate if version == "2.0" else fmu.setFMUState)(state)


def refuses_all_but_terminate(fmu, version, calls, messages):
    """Each of calls (name: call) fails with 'illegal call' in the state after terminateSimulation (restored from
    an FMU state after each); then Terminate succeeds, once, and the instance is freed."""
    state = fmu.getFMUstate() if version == "2.0" else fmu.getFMUState()
    for name, call in calls.items():
        with pytest.raises(FMICallException) as error:
            call()
        assert error.value.status == 3 and messages[-1] == (3, f"fmi{version[0]}{name}: {ENDED}")
        restore(fmu, version, state)
    fmu.terminate()
    with pytest.raises(FMICallException):  # terminated now
        fmu.terminate()
    fmu.freeInstance()


@pytest.mark.parametrize("t_stop", T_STOP)
@pytest.mark.parametrize("version", VERSIONS)
def test_stair_model_exchange_ends_the_simulation_at_t_stop(zoo, version, t_stop, tmp_path):
    """The event iteration reports terminateSimulation at the time event t_stop, the first one where t >= t_stop,
    announced by the event before it; afterwards only Terminate (and getters, FMU states) are allowed."""
    messages = []
    fmu, vr = slave(zoo, "Stair", version, tmp_path, messages, kind="ModelExchange")
    get = fmu.getInteger if version == "2.0" else fmu.getInt32
    update = fmu.newDiscreteStates if version == "2.0" else fmu.updateDiscreteStates
    (fmu.setReal if version == "2.0" else fmu.setFloat64)([vr["t_stop"]], [t_stop])
    initialize(fmu, version)
    events = []  # (t, counter, terminateSimulation, nextEventTime or None) after each event
    t = 0.0
    while True:
        need_update, terminate, _, _, next_defined, next_time = update()
        assert not need_update
        events.append((t, get([vr["counter"]])[0], terminate, next_time if next_defined else None))
        if terminate or len(events) > 10:
            break
        fmu.enterContinuousTimeMode()
        t = next_time
        fmu.setTime(t)
        fmu.enterEventMode()
    assert events == [(0.0, 1, False, 1.0), (1.0, 2, False, 2.0), (2.0, 3, False, t_stop),
                      (t_stop, T_STOP[t_stop], True, None)]
    update_name = "NewDiscreteStates" if version == "2.0" else "UpdateDiscreteStates"
    ended = f"fmi{version[0]}{update_name}: the model ends the simulation at t = {t_stop:g} (terminateSimulation)"
    assert messages == [(0, ended)]
    assert (fmu.getReal if version == "2.0" else fmu.getFloat64)([0]) == [t_stop]
    refuses_all_but_terminate(fmu, version, {
        "EnterContinuousTimeMode": fmu.enterContinuousTimeMode, "SetTime": lambda: fmu.setTime(t_stop + 0.5),
        update_name: update,
        "EnterEventMode": fmu.enterEventMode}, messages)


def stair_slave(zoo, version, tmp_path, t_stop, messages, **options):
    fmu, vr = slave(zoo, "Stair", version, tmp_path, messages, **options)
    (fmu.setReal if version == "2.0" else fmu.setFloat64)([vr["t_stop"]], [t_stop])
    initialize(fmu, version)
    return fmu, vr


@pytest.mark.parametrize("t_stop", T_STOP)
def test_stair_fmi2_do_step_ends_at_t_stop_with_discard(zoo, t_stop, tmp_path):
    """fmi2DoStep over t_stop (inside the step or at its end) stops at t_stop and returns fmi2Discard; then
    fmi2Terminated is true and fmi2LastSuccessfulTime is t_stop, and the outputs are those at t_stop after the
    event.  A shorter step from a saved FMU state goes on; after fmi2Discard only Terminate is allowed."""
    messages = []
    fmu, vr = stair_slave(zoo, "2.0", tmp_path, t_stop, messages)
    do_step(fmu, 0.0, 2.0)  # over the events at 1 and 2
    assert fmu.getBooleanStatus(fmi2Terminated) is False and fmu.getRealStatus(fmi2LastSuccessfulTime) == 2.0
    assert fmu.getInteger([vr["counter"]]) == [3]
    before = fmu.getFMUstate()
    with pytest.raises(FMICallException) as error:
        do_step(fmu, 2.0, 1.0)
    assert (error.value.function, error.value.status) == ("fmi2DoStep", 2)  # fmi2Discard
    assert fmu.getBooleanStatus(fmi2Terminated) is True and fmu.getRealStatus(fmi2LastSuccessfulTime) == t_stop
    assert fmu.getInteger([vr["counter"]]) == [T_STOP[t_stop]] and fmu.getReal([0]) == [t_stop]
    assert messages == [(2, (f"fmi2DoStep: the model ends the simulation at t = {t_stop:g}, in the step from t = 2 "
                             f"to 3 (fmi2Discard; fmi2Terminated is true, fmi2LastSuccessfulTime {t_stop:g})"))]
    after = fmu.getFMUstate()
    fmu.setFMUstate(before)  # the master may retry shorter
    do_step(fmu, 2.0, 0.25)
    assert fmu.getBooleanStatus(fmi2Terminated) is False and fmu.getInteger([vr["counter"]]) == [3]
    fmu.setFMUstate(after)
    refuses_all_but_terminate(fmu, "2.0", {"DoStep": lambda: do_step(fmu, t_stop, 0.5),
                                           "SetReal": lambda: fmu.setReal([vr["t_stop"]], [5.0])}, messages)


@pytest.mark.parametrize("early_return_allowed", [False, True])
@pytest.mark.parametrize("t_stop", T_STOP)
def test_stair_fmi3_do_step_ends_at_t_stop(zoo, t_stop, early_return_allowed, tmp_path):
    """fmi3DoStep over t_stop stops there and returns fmi3OK with terminateSimulation and lastSuccessfulTime =
    t_stop; earlyReturn only if t_stop is inside the step and the importer allowed early return (the end of the
    simulation is among the standard's reasons for an early return); the outputs are those at t_stop."""
    messages = []
    fmu, vr = stair_slave(zoo, "3.0", tmp_path, t_stop, messages, earlyReturnAllowed=early_return_allowed)
    assert fmu.doStep(0.0, 2.0) == (False, False, False, 2.0)
    early = t_stop < 3.0 and early_return_allowed
    assert fmu.doStep(2.0, 1.0) == (False, True, early, t_stop)  # eventHandlingNeeded, terminate, early, time
    assert fmu.getInt32([vr["counter"]]) == [T_STOP[t_stop]] and fmu.getFloat64([0]) == [t_stop]
    where = "inside" if t_stop < 3.0 else "at the end of"
    assert messages == [(0, (f"fmi3DoStep: the model ends the simulation at t = {t_stop:g}, {where} the step from "
                             f"t = 2 to 3 (terminateSimulation, lastSuccessfulTime {t_stop:g}"
                             f"{', earlyReturn' if early else ''})"))]
    refuses_all_but_terminate(fmu, "3.0", {"DoStep": lambda: fmu.doStep(t_stop, 0.5),
                                           "SetFloat64": lambda: fmu.setFloat64([vr["t_stop"]], [5.0])}, messages)


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("kind", KINDS)
def test_stair_simulate_fmu_ends_at_t_stop(zoo, version, kind):
    """What FMPy's simulate_fmu makes of it: the result ends at t_stop = 3 (before stop_time = 10), and at
    t_stop = 2.55 between output points, except in FMI 3.0 Co-Simulation without early return (FMPy records the
    communication point 2.6, where the FMU did not go).  Model Exchange records only the counter before the final
    event (FMPy stops without sampling after it), Co-Simulation the one after it."""
    fmu = zoo["Stair", version]
    for t_stop, end in ((3.0, 3.0), (2.55, 2.6 if (version, kind) == ("3.0", "CoSimulation") else 2.55)):
        result = simulate(fmu, kind, output_interval=0.1, start_values={"t_stop": t_stop})
        t, counter = result["time"], result["counter"]
        assert t[-1] == pytest.approx(end, abs=1e-12) and np.all(np.diff(t) >= 0)
        assert counter[-1] == (T_STOP.get(t_stop, 3) if kind == "CoSimulation" else 3)
        last_at_time = np.append(np.diff(t) != 0, True)[:-1]  # before the end, the value after the events
        assert np.array_equal(counter[:-1][last_at_time], np.floor(t[:-1][last_at_time] + 1e-9) + 1)
    if (version, kind) == ("3.0", "CoSimulation"):
        result = simulate(fmu, kind, output_interval=0.1, start_values={"t_stop": 2.55}, early_return_allowed=True)
        assert result["time"][-1] == 2.55 and result["counter"][-1] == 3


# ------------------------------------------------------------------------------------------------ Feedthrough
# the input table: ramps with a jump of the continuous inputs and a step of the discrete ones at t = 0.5
T = [0.0, 0.5, 0.5, 1.0]
U_REAL = [0.0, 1.0, 3.0, 4.0]
U_INT = [1, 1, 5, 5]
U_BOOL = [False, False, True, True]
U_VEC = [(0.0, 0.0, 7.0), (0.5, -1.0, 7.0), (0.5, -1.0, 7.0), (1.0, -2.0, 7.0)]


def table_value(t, values, after):
    """The input at times t (interpolated, held after the end), before or after the event at 0.5."""
    values = np.asarray(values, float)
    early, late = t < 0.5 or (t == 0.5 and not after), min(t, 1.0)
    if early:
        return values[0] + (values[1] - values[0]) * t / 0.5
    return values[2] + (values[3] - values[2]) * (late - 0.5) / 0.5


def expected_inputs(t, after):
    real = table_value(t, U_REAL, after)
    return {"real": real, "float32": real, "int": table_value(t, U_INT, after),
            "bool": table_value(t, U_BOOL, after), "vec": table_value(t, U_VEC, after)}


def check_feedthrough(result, kind, outputs):
    """outputs(row) -> {key: value} of the FMU's outputs; Model Exchange: y(t) = u(t); Co-Simulation: the
    inputs are set at t_k and held, so y(t_k+1) = u(t_k+) (the value after an event at t_k)."""
    t = result["time"]
    last_at_time = np.append(np.diff(t) != 0, True)
    for i, row in enumerate(result):
        if kind == "ModelExchange":
            u = expected_inputs(t[i], after=last_at_time[i])
        else:
            u = expected_inputs(t[max(i - 1, 0)], after=True)
        for key, value in outputs(row).items():
            assert np.allclose(value, u[key], rtol=0, atol=1e-12 if key != "float32" else 1e-6), (kind, t[i], key)


@pytest.mark.parametrize("kind", KINDS)
def test_feedthrough_fmi2(zoo, kind):
    dtype = [("time", float), ("u.real", float), ("u.int", np.int32), ("u.bool", bool),
             ("u.vec[1]", float), ("u.vec[2]", float), ("u.vec[3]", float)]
    signals = np.array([(t, r, i, b, *v) for t, r, i, b, v in zip(T, U_REAL, U_INT, U_BOOL, U_VEC)], dtype=dtype)
    result = simulate(zoo["Feedthrough", "2.0"], kind, input=signals, output_interval=0.1, stop_time=1.5,
                      start_values={"k": 3.5})
    assert result["y.int"].dtype == np.int32 and result["y.bool"].dtype == bool
    check_feedthrough(result, kind, lambda row: {
        "real": row["y.real"], "int": row["y.int"], "bool": row["y.bool"],
        "vec": [row["y.vec[1]"], row["y.vec[2]"], row["y.vec[3]"]]})
    assert np.all(result["y.const"] == 3.5)
    inputs = result["y.real"] + result["y.int"] + result["y.bool"] + sum(result[f"y.vec[{i}]"] for i in (1, 2, 3))
    assert np.allclose(result["y.sum"], inputs, rtol=0, atol=1e-12)


@pytest.mark.parametrize("kind", KINDS)
def test_feedthrough_fmi3(zoo, kind):
    fmu = zoo["Feedthrough", "3.0"]
    # FMPy's Input cannot stack a scalar and an array of one type (np.stack of shapes (n,) and (n, 3)): the
    # array goes in a second run
    dtype = [("time", float), ("u.float64", float), ("u.float32", np.float32), ("u.int32", np.int32),
             ("u.bool", bool)]
    scalars = np.array([(t, r, r, i, b) for t, r, i, b in zip(T, U_REAL, U_INT, U_BOOL)], dtype=dtype)
    result = simulate(fmu, kind, input=scalars, output_interval=0.1, stop_time=1.5, start_values={"k": 3.5})
    assert result["y.float32"].dtype == np.float32 and result["y.int32"].dtype == np.int32
    check_feedthrough(result, kind, lambda row: {"real": row["y.float64"], "float32": row["y.float32"],
                                                 "int": row["y.int32"], "bool": row["y.bool"]})
    assert np.all(result["y.const"] == 3.5)
    inputs = result["y.float64"] + result["y.float32"].astype(float) + result["y.int32"] + result["y.bool"]
    assert np.allclose(result["y.sum"], inputs, rtol=0, atol=1e-12)

    array = np.array(list(zip(T, U_VEC)), dtype=[("time", float), ("u.vec", float, (3,))])
    result = simulate(fmu, kind, input=array, output_interval=0.1, stop_time=1.5)
    assert result["y.vec"].shape == (len(result), 3)
    check_feedthrough(result, kind, lambda row: {"vec": row["y.vec"]})
    assert np.allclose(result["y.sum"], result["y.vec"].sum(axis=1), rtol=0, atol=1e-12)


@pytest.mark.parametrize("version", VERSIONS)
def test_feedthrough_declares_its_dependencies(zoo, version):
    md = read_model_description(str(zoo["Feedthrough", version]))
    dependencies = {u.variable.name: u.dependencies for u in md.outputs}
    assert dependencies.pop("y.const") == [] and dependencies.pop("y.sum") is None  # none / all inputs
    for output, inputs in dependencies.items():
        assert [v.name for v in inputs] == [output.replace("y.", "u.")]
        assert inputs[0].causality == "input"


# ------------------------------------------------------------------------------------------------- Integrator
# piecewise-constant input: u = 1 on [0, 1), -2 on [1, 1.5), 0.5 after
STEPS = np.array([(0.0, 1.0), (1.0, 1.0), (1.0, -2.0), (1.5, -2.0), (1.5, 0.5), (2.0, 0.5)],
                 dtype=[("time", float), ("u", float)])


def integral_of_steps(t):
    return np.where(t < 1, t, np.where(t < 1.5, 1 - 2 * (t - 1), 0.5 * (t - 1.5)))


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("kind", KINDS)
def test_integrator_integrates_its_input_table(zoo, version, kind):
    result = simulate(zoo["Integrator", version], kind, input=STEPS, output_interval=0.1, stop_time=2.0,
                      output=["x", "u", "der(x)"])
    tol = 1e-10 if kind == "ModelExchange" else 1e-12
    assert np.abs(result["x"] - integral_of_steps(result["time"])).max() < tol
    assert result["x"][-1] == pytest.approx(0.25, abs=tol)


def test_integrator_holds_the_input_over_a_step_without_input_derivatives(zoo):
    ramp = np.array([(0.0, 0.0), (2.0, 6.0)], dtype=[("time", float), ("u", float)])  # u = 3 t
    for version in VERSIONS:
        result = simulate(zoo["Integrator", version], "CoSimulation", input=ramp, output_interval=0.1)
        t = result["time"]  # the left Riemann sum of 3 t, not 1.5 t^2
        assert np.abs(result["x"] - (1.5 * t**2 - 0.15 * t)).max() < 1e-12


def test_integrator_fmi2_input_and_output_derivatives(zoo, tmp_path):
    messages = []
    fmu, vr = slave(zoo, "Integrator", "2.0", tmp_path, messages)
    initialize(fmu, "2.0")
    h, t = 0.1, 0.0
    for _ in range(20):  # u(t) = 3 t given at each t_k with du/dt = 3: the FMU integrates the ramp exactly
        fmu.setReal([vr["u"]], [3 * t])
        fmu.setRealInputDerivatives([vr["u"]], [1], [3.0])
        do_step(fmu, t, h)
        t += h
        assert fmu.getReal([vr["x"]])[0] == pytest.approx(1.5 * t**2, abs=1e-12)
        assert fmu.getRealOutputDerivatives([vr["x"]], [1])[0] == pytest.approx(3 * t, abs=1e-12)
    with pytest.raises(FMICallException):
        fmu.setRealInputDerivatives([vr["u"]], [2], [0.0])
    assert "only order 1 is supported" in messages[-1][1]
    fmu.freeInstance()


def test_integrator_fmi3_output_derivatives(zoo, tmp_path):
    fmu, vr = slave(zoo, "Integrator", "3.0", tmp_path, [])
    initialize(fmu, "3.0")
    fmu.setFloat64([vr["u"]], [2.5])
    do_step(fmu, 0.0, 0.4)
    assert fmu.getFloat64([vr["x"]])[0] == pytest.approx(1.0, abs=1e-12)
    assert fmu.getOutputDerivatives([vr["x"]], [1]) == [2.5]
    fmu.terminate()
    fmu.freeInstance()


@pytest.mark.parametrize("version", VERSIONS)
def test_integrator_fmu_state_rolls_a_step_back(zoo, version, tmp_path):
    fmu, vr = slave(zoo, "Integrator", version, tmp_path, [])
    get, set_ = (fmu.getReal, fmu.setReal) if version == "2.0" else (fmu.getFloat64, fmu.setFloat64)
    initialize(fmu, version)
    set_([vr["u"]], [1.0])
    do_step(fmu, 0.0, 0.5)
    state = fmu.getFMUState() if version == "3.0" else fmu.getFMUstate()
    serialized = fmu.serializeFMUState(state) if version == "3.0" else fmu.serializeFMUstate(state)
    set_([vr["u"]], [4.0])
    do_step(fmu, 0.5, 0.5)
    assert get([vr["x"]])[0] == pytest.approx(2.5, abs=1e-12)
    def restore(snapshot):
        if version == "2.0":
            fmu.setFMUstate(snapshot)
            fmu.freeFMUstate(snapshot)
        else:
            fmu.setFMUState(snapshot)
            fmu.freeFMUState(snapshot)

    restore(state)
    assert get([vr["x"], vr["u"]]) == [pytest.approx(0.5, abs=1e-12), 1.0]
    do_step(fmu, 0.5, 0.5)  # the same step again, with the restored input
    assert get([vr["x"]])[0] == pytest.approx(1.0, abs=1e-12)
    restored = fmu.deserializeFMUState(serialized) if version == "3.0" else fmu.deSerializeFMUstate(serialized)
    restore(restored)
    assert get([vr["x"]])[0] == pytest.approx(0.5, abs=1e-12)
    fmu.freeInstance()


# ---------------------------------------------------------------------------------------------------- Failing
@pytest.mark.parametrize("version", VERSIONS)
def test_failing_do_step_fails_past_t_fail(zoo, version):
    messages, steps = [], []
    with pytest.raises(FMICallException, match=f"fmi{version[0]}DoStep failed with status 3"):
        simulate_logged(zoo["Failing", version], version, messages, output_interval=0.1,
                        step_finished=lambda t, recorder: steps.append(t) or True)
    assert steps[-1] == pytest.approx(0.5)  # the steps up to t_fail succeed
    assert messages == [(3, f"fmi{version[0]}DoStep failed at t = 0.5: simulated solver failure "
                            "(step from t = 0.5 to 0.6)")]
    with pytest.raises(FMICallException):
        simulate_fmu(str(zoo["Failing", version]), output_interval=0.25, start_values={"t_fail": 0.7})
    with pytest.raises(Exception, match="ModelExchange.* is not supported"):
        simulate_fmu(str(zoo["Failing", version]), fmi_type="ModelExchange")


@pytest.mark.parametrize("version", VERSIONS)
def test_failing_step_can_be_rolled_back_and_retried_shorter(zoo, version, tmp_path):
    messages = []
    fmu, vr = slave(zoo, "Failing", version, tmp_path, messages)
    set_, get = (fmu.setReal, fmu.getReal) if version == "2.0" else (fmu.setFloat64, fmu.getFloat64)
    initialize(fmu, version)
    set_([vr["u"]], [2.0])
    do_step(fmu, 0.0, 0.4)
    state = fmu.getFMUstate() if version == "2.0" else fmu.getFMUState()
    with pytest.raises(FMICallException):
        do_step(fmu, 0.4, 0.2)
    assert "failed at t = 0.5" in messages[-1][1]
    with pytest.raises(FMICallException):  # the instance is in the error state
        do_step(fmu, 0.4, 0.1)
    (fmu.setFMUstate if version == "2.0" else fmu.setFMUState)(state)
    do_step(fmu, 0.4, 0.1)  # up to t_fail exactly
    assert get([vr["x"]])[0] == pytest.approx(1.0, abs=1e-12)
    fmu.freeInstance()


# ------------------------------------------------------------------------------------------------- NoOptional
def exported_functions(fmu, tmp_path):
    with zipfile.ZipFile(fmu) as archive:
        archive.extractall(tmp_path)
    library = next(tmp_path.rglob("*.so"))
    symbols = subprocess.run(["nm", "-D", "--defined-only", str(library)], capture_output=True, text=True,
                             check=True).stdout
    return library, {line.split()[-1] for line in symbols.splitlines()}


def test_no_optional_exports_none_of_the_optional_functions(zoo, tmp_path):
    _, exported = exported_functions(zoo["NoOptional", "2.0"], tmp_path / "no")
    assert not exported & set(OPTIONAL_FMI2)
    _, full = exported_functions(zoo["Integrator", "2.0"], tmp_path / "integrator")
    assert set(OPTIONAL_FMI2) <= full and exported == full - set(OPTIONAL_FMI2)
    assert all(name.startswith("fmi2") for name in full)  # the model's own symbols are hidden
    md = read_model_description(str(zoo["NoOptional", "2.0"]))
    for interface in (md.modelExchange, md.coSimulation):
        assert interface.canGetAndSetFMUstate is False and interface.canSerializeFMUstate is False
        assert interface.providesDirectionalDerivative is False
    assert md.coSimulation.canInterpolateInputs is False and md.coSimulation.maxOutputDerivativeOrder == 0
    # which is why an importer must bind the optional functions lazily: FMPy binds all of them at load time
    with pytest.raises(AttributeError, match="undefined symbol: fmi2"):
        FMU2Model(guid=md.guid, unzipDirectory=str(tmp_path / "no"), modelIdentifier="NoOptional")


def test_no_optional_binary_runs_both_interfaces(zoo, tmp_path):
    library, _ = exported_functions(zoo["NoOptional", "2.0"], tmp_path)
    guid = read_model_description(str(zoo["NoOptional", "2.0"])).guid.encode()
    lib = ctypes.CDLL(str(library))
    lib.fmi2Instantiate.restype = ctypes.c_void_p
    lib.fmi2SetupExperiment.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_double, ctypes.c_double,
                                        ctypes.c_int, ctypes.c_double]
    lib.fmi2DoStep.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
    lib.fmi2SetTime.argtypes = [ctypes.c_void_p, ctypes.c_double]
    messages = []
    callbacks = fmi2_callbacks(messages)
    vr_u, vr_x = (ctypes.c_uint * 1)(1), (ctypes.c_uint * 1)(2)
    value = (ctypes.c_double * 1)()

    def ok(status):
        assert status == 0, messages

    for fmu_type in (0, 1):  # fmi2ModelExchange, fmi2CoSimulation
        c = ctypes.c_void_p(lib.fmi2Instantiate(b"no", fmu_type, guid, b"", ctypes.byref(callbacks), 0, 0))
        assert c.value
        ok(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0))
        ok(lib.fmi2EnterInitializationMode(c))
        ok(lib.fmi2SetReal(c, vr_u, 1, (ctypes.c_double * 1)(2.0)))
        ok(lib.fmi2ExitInitializationMode(c))
        if fmu_type == 0:
            ok(lib.fmi2NewDiscreteStates(c, ctypes.byref(fmi2EventInfo())))
            ok(lib.fmi2EnterContinuousTimeMode(c))
            ok(lib.fmi2GetDerivatives(c, value, 1))
            assert value[0] == 2.0
            ok(lib.fmi2SetTime(c, 0.5))
            ok(lib.fmi2SetContinuousStates(c, (ctypes.c_double * 1)(1.0), 1))
        else:
            for k in range(5):
                ok(lib.fmi2DoStep(c, 0.1 * k, 0.1, 1))
        ok(lib.fmi2GetReal(c, vr_x, 1, value))
        assert value[0] == pytest.approx(1.0, abs=1e-12)
        ok(lib.fmi2Terminate(c))
        lib.fmi2FreeInstance(c)


# ------------------------------------------------------------------------------------------------- StateSpace
A_OSC = np.array([[0.0, 1.0], [-1.0, -0.1]])  # the defaults: x1'' + 0.1 x1' + x1 = 0 from x = (1, 0), y = x1
ZETA, OMEGA = 0.05, math.sqrt(1 - 0.05**2)  # damping ratio, damped angular frequency
SIZES = {"m": 2, "n": 3, "r": 2}  # m inputs, n states, r outputs: the structural parameters, defaults 1, 2, 1
MATRICES = {"A": np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-2.0, -3.0, -0.5]]),
            "B": np.array([[0.0, 1.0], [0.5, 0.0], [1.0, -2.0]]),
            "C": np.array([[1.0, 0.0, 2.0], [0.0, -1.0, 0.5]]),
            "D": np.array([[0.25, 0.0], [0.0, -3.0]]),
            "x0": np.array([1.0, -0.5, 2.0]), "u": np.array([0.7, -1.3])}


def damped_oscillator(t):
    """The closed form of the default StateSpace from x = (1, 0): (x1, x2 = x1')."""
    decay = np.exp(-ZETA * t)
    return decay * (np.cos(OMEGA * t) + ZETA / OMEGA * np.sin(OMEGA * t)), -decay * np.sin(OMEGA * t) / OMEGA


def rk4(A, B, u, x, h, steps):
    """Classical RK4 of der(x) = A x + B u with u held, as the FMUs integrate."""
    f = lambda x: A @ x + B @ u
    for _ in range(steps):
        k1 = f(x)
        k2 = f(x + h / 2 * k1)
        k3 = f(x + h / 2 * k2)
        k4 = f(x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x


def state_space(zoo, kind, tmp_path, messages):
    """An instantiated FMPy instance of StateSpace (FMU3Model or FMU3Slave), logging into messages."""
    path = zoo["StateSpace", "3.0"]
    md = read_model_description(str(path))
    with zipfile.ZipFile(path) as archive:
        archive.extractall(tmp_path / "StateSpace")
    cls = FMU3Model if kind == "ModelExchange" else FMU3Slave
    fmu = cls(guid=md.guid, unzipDirectory=str(tmp_path / "StateSpace"), modelIdentifier="StateSpace")
    fmu.instantiate(logMessage=lambda env, status, category, message: messages.append((status, message.decode())))
    return fmu, {v.name: v.valueReference for v in md.modelVariables}


def configure(fmu, vr, sizes):
    fmu.enterConfigurationMode()
    fmu.setUInt64([vr[name] for name in sizes], list(sizes.values()))
    fmu.exitConfigurationMode()


def test_state_space_arrays_are_sized_by_structural_parameters(zoo):
    md = read_model_description(str(zoo["StateSpace", "3.0"]))
    by_name = {v.name: v for v in md.modelVariables}
    xml = ElementTree.parse(fmu_zoo.model_description("StateSpace", "3.0")).getroot()
    for name, start in (("m", "1"), ("n", "2"), ("r", "1")):
        v = by_name[name]
        assert (v.type, v.causality, v.variability, v.start) == ("UInt64", "structuralParameter", "fixed", start)
        e = xml.find(f"ModelVariables/UInt64[@name='{name}']")  # FMPy does not read min and max of a UInt64
        assert (e.get("min"), e.get("max")) == ("1", "5")
    dims = {"A": "nn", "B": "nm", "C": "rn", "D": "rm", "x0": "n", "u": "m", "y": "r", "x": "n", "der(x)": "n"}
    for name, sizes in dims.items():
        v = by_name[name]
        assert [d.start for d in v.dimensions] == [None] * len(sizes)
        assert [d.variable.name for d in v.dimensions] == list(sizes), name
    assert [by_name[name].shape for name in ("A", "B", "C", "D", "y")] == [(2, 2), (2, 1), (1, 2), (1, 1), (1,)]
    assert md.numberOfContinuousStates == 2 and md.numberOfEventIndicators == 0
    assert [v.name for v in md.outputs[0].dependencies] == ["u", "x"]  # direct feedthrough through D
    assert md.derivatives[0].variable.derivative is by_name["x"]


@pytest.mark.parametrize("kind", KINDS)
def test_state_space_defaults_match_the_damped_oscillator(zoo, kind):
    result = simulate(zoo["StateSpace", "3.0"], kind, output_interval=0.01, output=["y", "x"])
    t, x, y = result["time"], result["x"], result["y"]
    assert t[-1] == pytest.approx(10.0) and x.shape == (len(t), 2) and y.shape == (len(t), 1)
    x1, x2 = damped_oscillator(t)
    assert np.array_equal(y[:, 0], x[:, 0])  # C = [1 0], D = 0
    tol = 1e-6 if kind == "ModelExchange" else 1e-12
    assert np.abs(x[:, 0] - x1).max() < tol and np.abs(x[:, 1] - x2).max() < tol
    if kind == "CoSimulation":  # 10 RK4 steps of 1e-3 per communication step
        reference = rk4(A_OSC, np.zeros((2, 1)), np.zeros(1), np.array([1.0, 0.0]), fmu_zoo.CS_STEP, 10_000)
        assert np.abs(x[-1] - reference).max() < 1e-13


@pytest.mark.parametrize("kind", KINDS)
def test_state_space_structural_parameters_resize_it_in_configuration_mode(zoo, kind, tmp_path):
    messages = []
    fmu, vr = state_space(zoo, kind, tmp_path, messages)
    configure(fmu, vr, SIZES)
    fmu.setFloat64([vr[name] for name in MATRICES], list(np.concatenate([a.ravel() for a in MATRICES.values()])))
    fmu.enterInitializationMode()
    A, B, C, D, x0, u = MATRICES.values()
    assert fmu.getUInt64([vr["m"], vr["n"], vr["r"]]) == [2, 3, 2]
    assert fmu.getFloat64([vr["A"]], nValues=9) == list(A.ravel())  # row-major
    for name, value in (("y", C @ x0 + D @ u), ("x", x0), ("der(x)", A @ x0 + B @ u)):
        assert np.abs(np.array(fmu.getFloat64([vr[name]], nValues=len(value))) - value).max() < 1e-12, name
    fmu.exitInitializationMode()
    if kind == "ModelExchange":
        assert (fmu.getNumberOfContinuousStates(), fmu.getNumberOfEventIndicators()) == (3, 0)
        x, dx = (ctypes.c_double * 3)(), (ctypes.c_double * 3)()
        fmu.getContinuousStates(x, 3)
        fmu.getContinuousStateDerivatives(dx, 3)
        assert list(x) == list(x0) and np.abs(np.array(dx) - (A @ x0 + B @ u)).max() < 1e-12
    else:
        do_step(fmu, 0.0, 0.5)
        x = rk4(A, B, u, x0, fmu_zoo.CS_STEP, 500)
        assert np.abs(np.array(fmu.getFloat64([vr["x"]], nValues=3)) - x).max() < 1e-12
        assert np.abs(np.array(fmu.getFloat64([vr["y"]], nValues=2)) - (C @ x + D @ u)).max() < 1e-12
    assert messages == []
    fmu.terminate()
    fmu.freeInstance()


def test_state_space_resizing_keeps_the_common_elements(zoo, tmp_path):
    """Leaving Configuration Mode keeps the matrices' elements (i, j) that the old and new sizes have and makes
    the others 0."""
    fmu, vr = state_space(zoo, "CoSimulation", tmp_path, [])
    get = lambda name, shape: np.array(fmu.getFloat64([vr[name]], nValues=math.prod(shape))).reshape(shape)
    configure(fmu, vr, SIZES)
    fmu.enterInitializationMode()
    assert np.array_equal(get("A", (3, 3)), [[0, 1, 0], [-1, -0.1, 0], [0, 0, 0]])
    assert np.array_equal(get("B", (3, 2)), [[0, 0], [1, 0], [0, 0]])
    assert np.array_equal(get("C", (2, 3)), [[1, 0, 0], [0, 0, 0]])
    assert np.array_equal(get("x0", (3,)), [1, 0, 0]) and np.array_equal(get("u", (2,)), [0, 0])
    fmu.reset()
    configure(fmu, vr, {"n": 1})
    fmu.enterInitializationMode()
    assert get("A", (1, 1)) == 0 and get("B", (1, 1)) == 0 and get("C", (1, 1)) == 1 and get("x0", (1,)) == 1
    fmu.freeInstance()


def test_state_space_structural_parameters_are_set_only_in_configuration_mode(zoo, tmp_path):
    messages = []
    fmu, vr = state_space(zoo, "ModelExchange", tmp_path, messages)
    refused = "fmi3SetUInt64: n cannot be set in {}: it is a structural parameter, set in Configuration Mode"

    def refuses(call, message):
        with pytest.raises(FMICallException) as error:
            call()
        assert error.value.status == 3 and messages[-1] == (3, message)
        assert fmu.getNumberOfContinuousStates() == 2  # unchanged
        fmu.reset()

    refuses(lambda: fmu.setUInt64([vr["n"]], [3]), refused.format("Instantiated"))
    fmu.enterInitializationMode()
    refuses(lambda: fmu.setUInt64([vr["n"]], [3]), refused.format("Initialization Mode"))
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    refuses(lambda: fmu.setUInt64([vr["n"]], [3]), refused.format("Event Mode"))
    fmu.enterInitializationMode()
    refuses(fmu.enterConfigurationMode, "fmi3EnterConfigurationMode: illegal call in Initialization Mode")
    fmu.enterConfigurationMode()
    refuses(lambda: fmu.setUInt64([vr["n"]], [6]), "fmi3SetUInt64: n = 6 is outside its range [1, 5]")
    fmu.enterConfigurationMode()
    refuses(lambda: fmu.setFloat64([vr["x0"]], [0.0, 1.0]), "fmi3SetFloat64: x0 cannot be set in Configuration "
            "Mode: it is a fixed parameter or has an exact start value")
    fmu.freeInstance()
    integrator, _ = slave(zoo, "Integrator", "3.0", tmp_path, messages)
    with pytest.raises(FMICallException):
        integrator.enterConfigurationMode()
    assert messages[-1] == (3, "fmi3EnterConfigurationMode: there are no structural parameters")
    integrator.freeInstance()


# -------------------------------------------------------------------------- what the FMUs refuse, as the standard says
def test_fmi2_state_machine_and_variable_access_are_enforced(zoo, tmp_path):
    messages = []
    fmu, vr = slave(zoo, "BouncingBall", "2.0", tmp_path, messages)
    with pytest.raises(FMICallException):  # no values before initialization mode
        fmu.getReal([vr["h"]])
    assert messages[-1] == (3, "fmi2GetReal: illegal call in Instantiated")
    fmu.reset()
    fmu.setupExperiment(startTime=0.0)
    fmu.setReal([vr["h"], vr["g"]], [2.0, 1.62])  # an exact start value and a fixed parameter
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    assert fmu.getReal([vr["h"], vr["der(v)"], 0]) == [2.0, -1.62, 0.0]
    fmu.setReal([vr["e"]], [0.9])  # tunable
    for name in ("g", "der(h)"):
        with pytest.raises(FMICallException):
            fmu.setReal([vr[name]], [1.0])
        fmu.reset()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
    assert "g cannot be set in Step Mode: it is a fixed parameter" in messages[-2][1]
    assert "der(h) cannot be set in Step Mode: it is calculated" in messages[-1][1]
    with pytest.raises(FMICallException):
        fmu.getInteger([vr["h"]])
    assert "no variable of this type has value reference 1" in messages[-1][1]
    fmu.freeInstance()
    md = read_model_description(str(zoo["BouncingBall", "2.0"]))
    with pytest.raises(Exception, match="Failed to instantiate"):
        FMU2Model(guid="{not-the-guid}", unzipDirectory=str(tmp_path / "BouncingBall-2.0"),
                  modelIdentifier=md.modelExchange.modelIdentifier).instantiate(callbacks=fmi2_callbacks(messages))
    assert "GUID {not-the-guid} does not match" in messages[-1][1]


def test_fmi3_arrays_and_counts_are_checked(zoo, tmp_path):
    messages = []
    fmu, vr = slave(zoo, "Feedthrough", "3.0", tmp_path, messages)
    initialize(fmu, "3.0")
    fmu.setFloat64([vr["u.vec"], vr["u.float64"]], [1.0, 2.0, 3.0, 4.0])
    assert fmu.getFloat64([vr["y.float64"], vr["y.vec"]], nValues=4) == [4.0, 1.0, 2.0, 3.0]
    with pytest.raises(FMICallException):
        fmu.setFloat64([vr["u.vec"]], [1.0])
    assert "1 values passed, but the value references have more elements" in messages[-1][1]
    fmu.freeInstance()


# ------------------------------------------------------------------------------------------------ broken FMUs
def test_broken_fmus(zoo, tmp_path):
    corrupt = fmu_zoo.corrupt_fmu(tmp_path)
    assert corrupt.suffix == ".fmu" and not zipfile.is_zipfile(corrupt)
    missing = fmu_zoo.fmu_without_model_description(tmp_path)
    with zipfile.ZipFile(missing) as archive:
        assert "modelDescription.xml" not in archive.namelist()
    malformed = fmu_zoo.fmu_with_malformed_xml(zoo["Integrator", "2.0"], tmp_path)
    for path, error in ((corrupt, zipfile.BadZipFile), (missing, KeyError), (malformed, XMLSyntaxError)):
        with pytest.raises(error):  # what FMPy raises
            read_model_description(str(path))
    for version in VERSIONS:
        no_binary = fmu_zoo.fmu_without_binary(zoo["BouncingBall", version], tmp_path / version)
        assert sorted(supported_platforms(str(no_binary))) == ["darwin64", "win64"]
        windows, mac = ("win64", "darwin64") if version == "2.0" else ("x86_64-windows", "x86_64-darwin")
        with zipfile.ZipFile(no_binary) as archive:
            assert sorted(archive.namelist()) == [f"binaries/{mac}/BouncingBall.dylib",
                                                  f"binaries/{windows}/BouncingBall.dll", "modelDescription.xml"]
        with pytest.raises(Exception, match="cannot be simulated on the current platform"):
            simulate_fmu(str(no_binary))
        assert validate_fmu(str(no_binary)) == []  # the model description is intact
