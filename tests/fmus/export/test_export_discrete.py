"""Exported FMUs with discrete states and held values (FMI 2.0 / 3.0, CS and ME) against the project's
master: a lag under a discrete PI controller on a 10 ms clock composed by hand as one SymbolicSystem,
and the discrete PI alone; start parameters; FMU state round trips across a hit.

The master's semantics at a sample hit (diagrams/engine/codegen.py): the discrete block's outputs are
recomputed from the current inputs and held, the point is logged, then its states are updated."""

import numpy as np
import pytest
import sympy as sp
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from blocks import Constant, FromArray
from blocks.symbolic import Input, Output, State, SymbolicBlock, SymbolicParameter, SymbolicPlant, SymbolicSystem
from diagrams import Diagram, simulate

VERSIONS = ("2.0", "3.0")
TS = 0.01  # the controller's clock
DT = 1e-3  # the master's RK4 step = the FMU's rk4_step
T_END = 0.5
A, B, KP, KI, R0 = 2.0, 3.0, 0.8, 4.0, 0.5

t, x, u, a, b = sp.symbols("t x u a b")
# the time enters f (a disturbance), H (a feedforward) and F (a drift), so the FMU's t is checked at each
LAG = SymbolicPlant("lag", "first-order lag dx/dt = -a x + b u + 0.2 sin(5 t), y = x", states=[State(x, 1.0)],
                    inputs=[Input("u", [u])], outputs=[Output("y", [x])],
                    parameters=[SymbolicParameter(a, A), SymbolicParameter(b, B)],
                    derivatives=[-a * x + b * u + 0.2 * sp.sin(5 * t)], time=t)
y_in, r, z, kp, ki = sp.symbols("y r z kp ki")
PI = SymbolicPlant("pi", "discrete PI u = kp (r - y) + ki z + 0.05 cos(3 t), z[k+1] = z[k] + Ts (r - y) + 0.01 t",
                   discrete_states=[State(z, 0.0)], inputs=[Input("y", [y_in]), Input("r", [r])],
                   outputs=[Output("u", [kp * (r - y_in) + ki * z + 0.05 * sp.cos(3 * t)])],
                   parameters=[SymbolicParameter(kp, KP), SymbolicParameter(ki, KI)],
                   updates=[z + TS * (r - y_in) + 0.01 * t], sample_time=TS, time=t)


def _loop_system():
    """LAG under PI composed by hand: the controller's output is the held value ``ctrl.u``."""
    S = sp.Symbol
    X, Z, U, R = S("plant.x"), S("ctrl.z"), S("ctrl.u"), S("r")
    a_, b_, kp_, ki_ = S("plant.a"), S("plant.b"), S("ctrl.kp"), S("ctrl.ki")
    return SymbolicSystem(
        "loop", "a lag under a discrete PI controller", states=[State(X, 1.0)],
        derivatives=[-a_ * X + b_ * U + 0.2 * sp.sin(5 * t)], time=t,
        inputs=[Input("r", [R], start=R0)], outputs=[Output("y", [X]), Output("u", [U])],
        parameters=[SymbolicParameter(a_, A), SymbolicParameter(b_, B), SymbolicParameter(kp_, KP),
                    SymbolicParameter(ki_, KI)],
        discrete_states=[State(Z, 0.0)], updates=[Z + TS * (R - X) + 0.01 * t], held=[State(U, 0.0)],
        held_values=[kp_ * (R - X) + ki_ * Z + 0.05 * sp.cos(3 * t)], sample_time=TS)


LOOP = _loop_system()
ALONE = SymbolicSystem.of_plant(PI)
OFFSET = 0.004  # the first hit of SHIFTED: strictly inside the first 5 ms communication step
PI_SHIFTED = SymbolicPlant("pi_shifted", PI.description, discrete_states=PI.discrete_states, inputs=PI.inputs,
                           outputs=PI.outputs, parameters=PI.parameters, updates=PI.update_expressions,
                           sample_time=TS, offset=OFFSET, time=t)
SHIFTED = SymbolicSystem.of_plant(PI_SHIFTED)


@pytest.fixture(scope="module")
def fmus(exported_fmus):
    jobs = {("loop", v): dict(plant=LOOP, name=f"loop-{v}", fmi_version=v, internal_step=DT, step_size=TS)
            for v in VERSIONS}
    jobs.update({("pi", v): dict(plant=ALONE, name=f"pi-{v}", fmi_version=v, step_size=TS) for v in VERSIONS})
    jobs.update({("shifted", v): dict(plant=SHIFTED, name=f"shifted-{v}", fmi_version=v, step_size=TS)
                 for v in VERSIONS})
    return exported_fmus.get(jobs)


@pytest.fixture(scope="module")
def master():
    """The same two blocks wired in a Diagram, RK4 with dt = 1 ms."""
    d = Diagram()
    d.add("plant", SymbolicBlock(LAG))
    d.add("ctrl", SymbolicBlock(PI))
    d.add("ref", Constant(R0))
    d.connect("plant.y", "ctrl.y")
    d.connect("ctrl.u", "plant.u")
    d.connect("ref.y", "ctrl.r")
    res = simulate(d, T_END, DT)
    return res.time, res["plant.y"][:, 0], res["ctrl.u"][:, 0]


def _last_per_time(out):
    """FMPy's ME result records a time event twice (before and after it): keep the value after."""
    keep = np.r_[out["time"][1:] != out["time"][:-1], True]
    return out[keep]


@pytest.mark.parametrize("key", [(n, v) for n in ("loop", "pi", "shifted") for v in VERSIONS],
                         ids=lambda k: f"{k[0]}-{k[1]}")
def test_discrete_fmus_validate(fmus, key):
    assert validate_fmu(str(fmus[key])) == []


def test_variables_and_model_structure_of_the_hybrid_system(fmus):
    for version in VERSIONS:
        md = read_model_description(str(fmus[("loop", version)]))
        v = {var.name: var for var in md.modelVariables}
        assert md.numberOfContinuousStates == 1
        assert (v["y"].variability, v["u"].variability) == ("continuous", "discrete")  # u reads held values only
        for name in ("ctrl.z", "ctrl.u"):
            assert (v[name].causality, v[name].variability, v[name].initial) == ("local", "discrete", "exact")
        for name, start in (("plant.x_start", 1.0), ("ctrl.z_start", 0.0)):
            assert (v[name].causality, v[name].variability, v[name].initial) == ("parameter", "fixed", "exact")
            assert float(v[name].start) == start
        outputs = {o.variable.name: dict(zip((d.name for d in o.dependencies), o.dependenciesKind))
                   for o in md.outputs}
        assert outputs["y"] == {"plant.x": "constant"}
        assert outputs["u"] == {"plant.x": "dependent", "r": "dependent"}  # through the hold: H at a hit
        der = {d.variable.name: dict(zip((k.name for k in d.dependencies), d.dependenciesKind))
               for d in md.derivatives}
        assert der["der(plant.x)"] == {"plant.x": "dependent", "r": "dependent"}
        names = [var.name for var in md.modelVariables]
        assert names.index("ctrl.kp") < names.index("plant.x_start") < names.index("ctrl.z_start") < \
            names.index("ctrl.z") < names.index("ctrl.u") < names.index("rk4_step")


@pytest.mark.parametrize("version", VERSIONS)
def test_co_simulation_equals_the_master_for_communication_steps_of_10_5_and_25_ms(fmus, master, version):
    t_m, y_m, u_m = master
    common = np.arange(0.0, T_END + 1e-12, 0.05)  # the points the three step sizes share
    at = np.rint(common / DT).astype(int)
    assert np.allclose(t_m[at], common, rtol=0, atol=1e-12)
    for step in (0.01, 0.005, 0.025):
        out = simulate_fmu(str(fmus[("loop", version)]), fmi_type="CoSimulation", stop_time=T_END,
                           output_interval=step, output=["y", "u"])
        k = np.rint(common / step).astype(int)
        assert np.allclose(out["time"][k], common, rtol=0, atol=1e-12)
        np.testing.assert_allclose(out["y"][k], y_m[at], rtol=0, atol=1e-9)
        np.testing.assert_allclose(out["u"][k], u_m[at], rtol=0, atol=1e-9)
    # every 10 ms point, not only the common ones, and u moves at the hits only
    out = simulate_fmu(str(fmus[("loop", version)]), fmi_type="CoSimulation", stop_time=T_END,
                       output_interval=0.005, output=["y", "u"])
    np.testing.assert_allclose(out["y"], y_m[::5], rtol=0, atol=1e-9)
    np.testing.assert_allclose(out["u"], u_m[::5], rtol=0, atol=1e-9)
    assert np.all(out["u"][1::2] == out["u"][0:-1:2])  # 5 ms after a hit: the value held since the hit
    assert u_m[0] == pytest.approx(KP * (R0 - 1.0) + 0.05)  # the t0 hit: u from the inputs at t0


@pytest.mark.parametrize("version", VERSIONS)
def test_model_exchange_with_cvode_equals_the_master(fmus, master, version):
    t_m, y_m, u_m = master
    out = _last_per_time(simulate_fmu(str(fmus[("loop", version)]), fmi_type="ModelExchange", stop_time=T_END,
                                      output_interval=DT, output=["y", "u"], relative_tolerance=1e-9))
    k = np.rint(out["time"] / DT).astype(int)
    assert len(out) == len(t_m) and np.array_equal(k, np.arange(len(t_m)))
    for got, want in ((out["y"], y_m[k]), (out["u"], u_m[k])):  # to CVODE's tolerance, on the signal's scale
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-6 * np.abs(want).max())


def _piecewise_run(unzipdir, version, ys, step):
    """The FMU's output ``u`` at each communication point k * step, the input y = ys[k] held over each step."""
    md = read_model_description(unzipdir)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = (FMU2Slave if version == "2.0" else FMU3Slave)(
        guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="pi")
    get, put = (fmu.getReal, fmu.setReal) if version == "2.0" else (fmu.getFloat64, fmu.setFloat64)
    fmu.instantiate()
    if version == "2.0":
        fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    put([vr["r"], vr["y"]], [R0, ys[0]])
    fmu.exitInitializationMode()
    got = []
    for k in range(len(ys)):
        put([vr["y"]], [ys[k]])
        got.append(get([vr["u"]])[0])
        if k < len(ys) - 1:
            fmu.doStep(k * step, step)
    fmu.terminate()
    fmu.freeInstance()
    return np.array(got)


def _piecewise_master(model, ys, step, dt):
    """The master's ``ctrl.u`` at the points k * step, fed by ys held over each step (a sampled table)."""
    d = Diagram()
    d.add("ctrl", SymbolicBlock(model))
    d.add("src", FromArray(step * np.arange(len(ys)), ys, interpolation="hold", sample_time=step))
    d.add("ref", Constant(R0))
    d.connect("src.y", "ctrl.y")
    d.connect("ref.y", "ctrl.r")
    res = simulate(d, (len(ys) - 1) * step, dt)
    every = int(round(step / dt))
    return res["ctrl.u"][::every, 0]


@pytest.mark.parametrize("version", VERSIONS)
def test_discrete_block_alone_with_a_held_input_per_step_equals_the_master(fmus, version):
    """The PI alone (of_plant), a 5 ms communication step, the input y held over each step: its output at
    each point equals the master fed by the same piecewise-constant table, to 1e-12."""
    step = 0.005
    ys = np.random.default_rng(7).uniform(-1, 1, 41)
    want = _piecewise_master(PI, ys, step, step)
    assert len(set(np.round(want, 12))) > 10  # it moves
    got = _piecewise_run(extract(str(fmus[("pi", version)])), version, ys, step)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


@pytest.mark.parametrize("version", VERSIONS)
def test_hits_strictly_inside_a_communication_step_use_the_held_input(fmus, version):
    """The clock shifted by 4 ms: every hit falls inside a 5 ms communication step and is committed there
    with the input held over the step, as in the master (dt = 1 ms) fed by the same sampled table."""
    step = 0.005
    ys = np.random.default_rng(11).uniform(-1, 1, 41)
    want = _piecewise_master(PI_SHIFTED, ys, step, 1e-3)
    got = _piecewise_run(extract(str(fmus[("shifted", version)])), version, ys, step)
    assert got[0] == 0.0 and got[1] != 0.0  # held at 0 until the first hit at 4 ms
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


@pytest.mark.parametrize("version", VERSIONS)
def test_start_parameters_set_the_continuous_and_the_discrete_state(fmus, version):
    x0, z0 = 2.0, 0.3
    for kind in ("CoSimulation", "ModelExchange"):
        out = simulate_fmu(str(fmus[("loop", version)]), fmi_type=kind, stop_time=0.02, output_interval=TS,
                           output=["y", "u", "ctrl.z"], start_values={"plant.x_start": x0, "ctrl.z_start": z0})
        out = _last_per_time(out) if kind == "ModelExchange" else out
        assert out["y"][0] == x0
        assert out["u"][0] == pytest.approx(KP * (R0 - x0) + KI * z0 + 0.05, rel=1e-15)  # the t0 hit
        if kind == "ModelExchange":  # after the t0 event: z updated from its start
            assert out["ctrl.z"][0] == pytest.approx(z0 + TS * (R0 - x0), rel=1e-15)


def _slave(unzipdir, version):
    md = read_model_description(unzipdir)
    fmu = (FMU2Slave if version == "2.0" else FMU3Slave)(
        guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="s")
    fmu.instantiate()
    if version == "2.0":
        fmu.setupExperiment(startTime=0.0)
    return {v.name: v.valueReference for v in md.modelVariables}, fmu


@pytest.mark.parametrize("version", VERSIONS)
def test_the_state_or_its_start_parameter_set_last_wins(fmus, version):
    unzipdir = extract(str(fmus[("loop", version)]))
    for order, want in (((("plant.x_start", 2.0), ("plant.x", 3.0)), 3.0),
                        ((("plant.x", 3.0), ("plant.x_start", 2.0)), 2.0)):
        vr, fmu = _slave(unzipdir, version)
        get, put = (fmu.getReal, fmu.setReal) if version == "2.0" else (fmu.getFloat64, fmu.setFloat64)
        put([vr[order[0][0]]], [order[0][1]])
        fmu.enterInitializationMode()
        put([vr[order[1][0]]], [order[1][1]])
        fmu.exitInitializationMode()
        assert get([vr["y"]])[0] == want
        fmu.terminate()
        fmu.freeInstance()


@pytest.mark.parametrize("version", VERSIONS)
def test_fmu_state_round_trip_across_a_hit_reproduces_the_run(fmus, version):
    """The state taken with a hit pending (t = 20 ms) and restored (or serialized) gives the same run: the
    discrete state, the held value, the hit counter and the pending flag are in it."""
    unzipdir = extract(str(fmus[("loop", version)]))
    vr, fmu = _slave(unzipdir, version)
    get, put = (fmu.getReal, fmu.setReal) if version == "2.0" else (fmu.getFloat64, fmu.setFloat64)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    step = 0.004
    for k in range(5):
        fmu.doStep(k * step, step)
    watch = [vr[n] for n in ("y", "u", "ctrl.z", "ctrl.u", "plant.x")]
    state = fmu.getFMUstate() if version == "2.0" else fmu.getFMUState()
    at_hit = get(watch)

    def run():
        rows = []
        for k in range(12):
            put([vr["r"]], [R0 + 0.1 * k])
            fmu.doStep(0.02 + k * step, step)
            rows.append(get(watch))
        return np.array(rows)

    first = run()
    setter = fmu.setFMUstate if version == "2.0" else fmu.setFMUState
    setter(state)
    assert get(watch) == at_hit
    second = run()
    blob = (fmu.serializeFMUstate if version == "2.0" else fmu.serializeFMUState)(state)
    setter((fmu.deSerializeFMUstate if version == "2.0" else fmu.deserializeFMUState)(blob))
    third = run()
    assert np.array_equal(first, second) and np.array_equal(first, third)
    assert len(set(first[:, 2])) >= 4  # the discrete state moved over several hits
    fmu.terminate()
    fmu.freeInstance()


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_uniform_noise_leaves_as_an_fmu_with_numpys_draws(tmp_path, version):
    """A sampled source without states (UniformNoise's equations, PCG64 in the FMU's C): valid, and in
    FMPy (co-simulation and model exchange) its held values are the block's draws, to the bit, with a
    changed seed too."""
    from blocks import UniformNoise
    from fmus import export_fmu
    path = export_fmu(UniformNoise([-0.5, 0.0], [2.0, 0.1], size=2, seed=7, sample_time=0.01, offset=0.02),
                      tmp_path / f"noise{version[0]}.fmu", fmi_version=version)
    assert validate_fmu(str(path)) == []
    for seed in (7, 2**35 + 1):
        block = UniformNoise([-0.5, 0.0], [2.0, 0.1], size=2, seed=seed, sample_time=0.01, offset=0.02)
        for kind in ("CoSimulation", "ModelExchange"):
            r = simulate_fmu(str(path), stop_time=0.3, output_interval=0.01, fmi_type=kind,
                             start_values={"seed": float(seed)}, output=["y[1]", "y[2]"])
            last = np.append(r["time"][1:] != r["time"][:-1], True)  # ME: FMPy logs an event's time twice
            r = r[last]
            hits = r["time"] >= 0.02 - 1e-12
            assert np.all(r["y[1]"][~hits] == 0.0) and np.all(r["y[2]"][~hits] == 0.0)  # held start before the first hit
            want = np.array([block.compute_outputs(t, None, None)[0] for t in r["time"][hits]])
            assert np.array_equal(np.stack([r["y[1]"][hits], r["y[2]"][hits]], 1), want), (seed, kind)
