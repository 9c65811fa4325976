"""The thesis' registered exportables (diagrams/scenarios/fmu_targets.py) as FMUs, FMI 2.0 and 3.0, CS and ME.

* every FMU passes ``fmpy.validation``;
* each closed loop's CS FMU (no inputs, ``rk4_step`` = the scenario's dt) gives, in FMPy, libcosim
  (FMI 2.0) and Ecos, the diagram's own run in this master at every communication point, to 1e-9;
* chapter 4's loop, its DSM sampled every 0.1 s, gives the same values at communication steps of
  0.1, 0.05 and 0.25 s (the hits inside a step subdivide it);
* the controllers, fed by an input held over each communication step, give the master's block fed by
  the same held inputs (in FMPy, and as an FmuBlock in this master);
* the ME FMUs through FMPy's CVODE follow the master's run to CVODE's tolerance;
* a composed model's directional derivatives are its Jacobian (central differences);
* chapter 2's comparison with its controller replaced by the controller's own exported ME FMU
  (``Diagram.replace``) gives the same Table 2.2 indices to 1e-9.
"""

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from blocks import FromArray
from diagrams import Diagram, simulate
from diagrams.scenarios.registry import get
from diagrams.scenarios.thesis import ch2
from fmus import FmuBlock, export_fmu
from fmus.export.registry import exportables, identifier, load
from tests.real_masters import RUNNERS

pytestmark = pytest.mark.slow

DT = 1e-3
CLOSED_LOOPS = {  # target: (horizon in s, [(exposed output, flat signal in the diagram)])
    "thesis.ch2.closed_loop": (1.0, [("q", "f1robot.q"), ("e", "f1form.e"), ("tau", "f1ctrl.tau")]),
    "thesis.ch3.closed_loop": (0.2, [("z", "robots.z"), ("u", "ctrl.u")]),
    "thesis.ch4.closed_loop": (1.0, [("q", "follower.q"), ("U", "ctrl.U")]),
}
EXPORTABLES = exportables()
THESIS = [name for name in EXPORTABLES if name.startswith("thesis.")]


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """{(target, version): path} for every thesis target, CS+ME, with nothing but its own defaults (a
    closed loop's experiment and rk4_step are its scenario's: DT); each target loaded once."""
    folder = tmp_path_factory.mktemp("thesis_fmus")
    targets = {t: load(t) for t in THESIS}

    def build(job):
        target, version = job
        path = folder / f"{identifier(target)}_{version[0]}.fmu"
        return job, export_fmu(targets[target], path, version, ("cs", "me"), name=identifier(target),
                               work_dir=folder)

    with ThreadPoolExecutor(max_workers=2) as pool:
        return dict(pool.map(build, [(t, v) for t in THESIS for v in ("2.0", "3.0")]))


@pytest.mark.parametrize("target", sorted(CLOSED_LOOPS) + ["thesis.ch2.ffoism_follower"])
def test_an_exported_diagrams_defaults_are_its_scenarios_run(built, target):
    """The default experiment and the CS internal step (rk4_step) are what the model was built and
    tested with: its scenario's end time and master step (before, 0.01 s for both, with which chapter 2's
    loop is not finite from t = 0.07 s in FMPy)."""
    md = read_model_description(str(built[(target, "2.0")]))
    run = load(target).experiment
    assert (md.defaultExperiment.stopTime, md.defaultExperiment.stepSize) == (str(run["t_end"]), str(run["dt"]))
    assert float(next(v.start for v in md.modelVariables if v.name == "rk4_step")) == run["dt"] == DT


# chapter 3's loop in model exchange: 20-25 s a version in FMPy's CVODE (its CS runs in the suite): a long check
@pytest.mark.parametrize("target, version, fmi_type", [
    pytest.param(target, version, fmi_type, marks=[pytest.mark.long] if (target, fmi_type) == (
        "thesis.ch3.closed_loop", "ModelExchange") else [])
    for target in THESIS for version in ("2.0", "3.0") for fmi_type in ("CoSimulation", "ModelExchange")])
def test_every_exportable_runs_in_fmpy_with_nothing_but_its_defaults(built, target, version, fmi_type):
    res = simulate_fmu(str(built[(target, version)]), fmi_type=fmi_type)
    stop = float(read_model_description(str(built[(target, version)])).defaultExperiment.stopTime)
    assert res["time"][-1] == pytest.approx(stop)
    assert all(np.isfinite(res[name]).all() for name in res.dtype.names)


@pytest.mark.parametrize("target", [name for name in EXPORTABLES if name not in THESIS])
def test_the_plants_run_in_fmpy_with_nothing_but_their_defaults(target, tmp_path):
    path = export_fmu(target, tmp_path / f"{identifier(target)}.fmu", "2.0", ("cs", "me"), work_dir=tmp_path)
    for fmi_type in ("CoSimulation", "ModelExchange"):
        res = simulate_fmu(str(path), fmi_type=fmi_type)
        assert res["time"][-1] == pytest.approx(10.0)
        assert all(np.isfinite(res[name]).all() for name in res.dtype.names)


def _names(path, port_names):
    md = read_model_description(str(path))
    outs = [v.name for v in md.modelVariables if v.causality == "output"]
    return [[n for n in outs if n == p or n.startswith(p + "[")] for p in port_names]


@pytest.mark.parametrize("target", THESIS)
@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_every_thesis_fmu_passes_fmpy_validation(built, target, version):
    assert validate_fmu(str(built[(target, version)])) == []


@pytest.fixture(scope="module")
def native_runs():
    """The master's own run of each closed loop, by target."""
    out = {}
    for target, (horizon, signals) in CLOSED_LOOPS.items():
        res = simulate(load(target), horizon, DT)
        out[target] = np.hstack([np.asarray(res[s]) for _, s in signals])
    return out


@pytest.mark.parametrize("target", sorted(CLOSED_LOOPS))
@pytest.mark.parametrize("master, version", [("fmpy", "2.0"), ("fmpy", "3.0"), ("libcosim", "2.0"),
                                             ("ecos", "2.0"), ("ecos", "3.0")])
def test_a_closed_loop_runs_in_each_master_as_in_this_one(built, native_runs, target, master, version):
    horizon, signals = CLOSED_LOOPS[target]
    path = built[(target, version)]
    names = [n for group in _names(path, [o for o, _ in signals]) for n in group]
    _, got = RUNNERS[master](path, {}, names, DT, horizon)
    ours = np.column_stack([got[n] for n in names])
    np.testing.assert_allclose(ours, native_runs[target], rtol=0, atol=1e-9 * (1 + np.abs(ours).max()))


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_hits_inside_a_communication_step_subdivide_it(built, native_runs, version):
    """Chapter 4's DSM at 0.1 s: communication steps of 0.1, 0.05 and 0.25 s agree with the master at the
    common points 0, 0.5 and 1 s."""
    path = built[("thesis.ch4.closed_loop", version)]
    names = [n for group in _names(path, ["q", "U"]) for n in group]
    reference = native_runs["thesis.ch4.closed_loop"][::500]  # t = 0, 0.5, 1
    for step in (0.1, 0.05, 0.25):
        res = simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=1.0, output_interval=step,
                           output=names)
        at = [int(round(t / step)) for t in (0.0, 0.5, 1.0)]
        got = np.column_stack([res[n][at] for n in names])
        np.testing.assert_allclose(got, reference, rtol=0, atol=1e-9, err_msg=f"step {step}")


def _held(times, f):
    return FromArray(times, [f(t) for t in times], interpolation="hold", sample_time=times[1] - times[0])


CONTROLLERS = {  # target: (step, horizon, {input port: function of t})
    "thesis.ch2.ffoism_follower": (1e-3, 0.5, {
        "q_l": lambda t: [np.cos(t), np.sin(t), t + np.pi / 2], "U_l": lambda t: [1.0, 1.0],
        "dU_l": lambda t: [0.0, 0.0], "q": lambda t: [2.5 - 0.2 * t, -0.75 + 0.1 * t, np.pi / 2 + 0.05 * t],
        "U": lambda t: [0.3 * t, 0.1 * np.sin(t)]}),
    "thesis.ch4.dsm_controller": (0.05, 1.0, {
        "q_l": lambda t: [np.cos(0.1 * t), np.sin(0.1 * t), 0.1 * t + np.pi / 2], "U_l": lambda t: [0.5, 0.1],
        "q_f": lambda t: [1.2 - 0.1 * t, -0.3, np.pi / 2 + 0.02 * t]}),
}


@pytest.mark.parametrize("target", sorted(CONTROLLERS))
@pytest.mark.parametrize("master, version", [("fmpy", "2.0"), ("fmpy", "3.0"), ("this", "2.0"), ("this", "3.0")])
def test_a_controller_fed_by_held_inputs_gives_the_masters_block(built, target, master, version):
    """FMPy's loop and this master (the FMU as an FmuBlock) set u(t_k) before reading y(t_k); libcosim and Ecos
    read an output right after doStep, before u(t_k) is set (tests/real_masters.py), so a controller's
    feedthrough output there lags one step by design: they run the controllers inside the closed loops."""
    step, horizon, signals = CONTROLLERS[target]
    times = np.arange(int(round(horizon / step)) + 1) * step
    d = Diagram("fed")
    controller = d.add("ctl", load(target))
    for port, f in signals.items():
        d.add(f"in_{port}", _held(times, f))
        d.connect(f"in_{port}.y", f"ctl.{port}", check_units=False)
    res = simulate(d, horizon, step)  # t_k = k step here and in the runners, so the held inputs are the same
    path = built[(target, version)]
    md = read_model_description(str(path))
    inputs = {}
    for port, f in signals.items():
        for k in range(len(f(0.0))):
            inputs[f"{port}[{k + 1}]"] = (lambda g, i: (lambda t: g(t)[i]))(f, k)
    outs = [v.name for v in md.modelVariables if v.causality == "output"]
    _, got = RUNNERS[master](path, inputs, outs, step, horizon)
    first_port = outs[0].split("[")[0]
    ours = np.column_stack([got[n] for n in outs if n.split("[")[0] == first_port])
    inner = controller.exposed_outputs.get(first_port) if isinstance(controller, Diagram) else None
    signal = f"ctl/{inner[0]}.{inner[1]}" if inner else f"ctl.{first_port}"
    np.testing.assert_allclose(ours, np.asarray(res[signal]), rtol=0,
                               atol=1e-9 * (1 + np.abs(ours).max()))


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_model_exchange_follows_the_master_to_cvodes_tolerance(built, native_runs, version):
    path = built[("thesis.ch4.closed_loop", version)]
    names = [n for group in _names(path, ["q"]) for n in group]
    res = simulate_fmu(str(path), fmi_type="ModelExchange", stop_time=1.0, output_interval=0.1,
                       relative_tolerance=1e-8, output=names)
    keep = [i for i, t in enumerate(res["time"]) if abs(t * 10 - round(t * 10)) < 1e-9]
    got = np.column_stack([res[n][keep] for n in names])[-1]
    np.testing.assert_allclose(got, native_runs["thesis.ch4.closed_loop"][-1, :3], rtol=1e-5, atol=1e-6)


def test_chapter_2_with_its_controller_as_its_own_fmu_gives_table_2_2(tmp_path):
    p = get("thesis.ch2.comparison").params({"t_end": 5.0})
    native = ch2.build_comparison(p, "FFOISM")
    path = export_fmu(native.blocks["f1ctrl"], tmp_path / "ffoism.fmu", "2.0", ("me",), name="ffoism",
                      work_dir=tmp_path)
    swapped = ch2.build_comparison(p, "FFOISM")
    swapped.replace("f1ctrl", FmuBlock(path, interface="me", vectors=True))
    a = ch2.follower_metrics(simulate(native, p["t_end"], p["dt"], log_interval=p["log_interval"]))
    b = ch2.follower_metrics(simulate(swapped, p["t_end"], p["dt"], log_interval=p["log_interval"]))
    for index in ("IAE", "ITAE"):
        for axis, value in a[index].items():
            assert b[index][axis] == pytest.approx(value, rel=1e-9), (index, axis)
    assert b["TV_tau"] == pytest.approx(a["TV_tau"], rel=1e-9)


@pytest.mark.parametrize("target", sorted(CLOSED_LOOPS))
def test_closed_loops_in_model_exchange_follow_the_master(built, native_runs, target):
    """FMPy's CVODE (rtol 1e-8) on each closed loop's ME FMU, at the end of the horizon: to 1e-4 of the
    signals' scale (the switching laws make CVODE take small steps; the sampled laws give time events)."""
    horizon, signals = CLOSED_LOOPS[target]
    path = built[(target, "2.0")]
    names = [n for group in _names(path, [o for o, _ in signals]) for n in group]
    res = simulate_fmu(str(path), fmi_type="ModelExchange", stop_time=horizon, output_interval=horizon / 10,
                       relative_tolerance=1e-8, output=names)
    got = np.array([res[n][-1] for n in names])
    reference = native_runs[target][-1]
    np.testing.assert_allclose(got, reference, rtol=0, atol=1e-4 * (1 + np.abs(reference).max()))


def test_the_directional_derivatives_of_a_composed_model_are_its_jacobian(built):
    """The FFOISM follower (51 states, 12 inputs, its parts composed): getDirectionalDerivative against
    central differences of the FMU's own derivatives and outputs, at its start with inputs set."""
    import ctypes

    from fmpy import extract
    from fmpy.fmi2 import FMU2Model

    path = built[("thesis.ch2.ffoism_follower", "2.0")]
    md = read_model_description(str(path))
    x_vr = [d.variable.derivative.valueReference for d in md.derivatives]
    dx_vr = [d.variable.valueReference for d in md.derivatives]
    u_vr = [v.valueReference for v in md.modelVariables if v.causality == "input"]
    y_vr = [v.valueReference for v in md.modelVariables if v.causality == "output"]
    fmu = FMU2Model(guid=md.guid, unzipDirectory=extract(str(path)), modelIdentifier=md.modelExchange.modelIdentifier,
                    instanceName="jac")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.newDiscreteStates()
    fmu.enterContinuousTimeMode()
    nx = len(x_vr)
    rng = np.random.default_rng(5)
    x0 = np.array(fmu.getReal(x_vr)) + rng.uniform(-0.05, 0.05, nx)
    u0 = rng.uniform(-1.0, 1.0, len(u_vr)) + np.array([1.0, 0.0, 1.5, 1.0, 1.0, 0.0, 0.0, 2.5, -0.75, 1.5, 0.2, 0.1])

    def evaluate(xx, uu):
        fmu.setContinuousStates((ctypes.c_double * nx)(*xx), nx)
        fmu.setReal(u_vr, list(uu))
        dx = (ctypes.c_double * nx)()
        fmu.getDerivatives(dx, nx)
        return np.array(list(dx) + list(fmu.getReal(y_vr)))

    base = np.concatenate([x0, u0])
    evaluate(x0, u0)
    knowns = x_vr + u_vr
    J = np.column_stack([fmu.getDirectionalDerivative(dx_vr + y_vr, knowns, list(np.eye(len(knowns))[j]))
                         for j in range(len(knowns))])
    FD = np.zeros_like(J)
    for j in range(len(knowns)):
        h = 1e-6 * max(1.0, abs(base[j]))
        plus, minus = base.copy(), base.copy()
        plus[j] += h
        minus[j] -= h
        FD[:, j] = (evaluate(plus[:nx], plus[nx:]) - evaluate(minus[:nx], minus[nx:])) / (2 * h)
    fmu.terminate()
    fmu.freeInstance()
    assert np.abs(J).max() > 1.0  # not trivially zero
    np.testing.assert_allclose(J, FD, rtol=0, atol=1e-5 * max(1.0, np.abs(J).max()))
