"""FmuBlock on this project's own exported FMUs: round trips, FMPy as the reference, coupling, errors."""

import shutil
import zipfile

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")

from blocks import Block, FromArray, Gain, Port, Sum  # noqa: E402
from blocks.symbolic import PlantBlock  # noqa: E402
from blocks.robots.models import PLANTS  # noqa: E402
from diagrams import Diagram, simulate  # noqa: E402
from diagrams import SimulationError  # noqa: E402
from fmus import FmuBlock, FmuError, export_fmu  # noqa: E402

from tests.example_plants import mass, pendulum  # noqa: E402

H = 1e-2
PLANT_FACTORIES = {**PLANTS, "pendulum": pendulum}


@pytest.fixture(scope="module")
def fmus(exported_fmus):
    """Every plant as an FMI 2.0 and 3.0 FMU with both interfaces (CS internal RK4 step = H), built once per session."""
    return exported_fmus.get({(name, v): dict(plant=f(), name=f"{name}-{v}", fmi_version=v, interfaces=("cs", "me"),
                                              step_size=H, internal_step=H)
                              for name, f in PLANT_FACTORIES.items() for v in ("2.0", "3.0")})


def _inputs(block, t):
    """A smooth, distinct test signal per input scalar."""
    return {p.name: np.column_stack([0.2 + 0.1 * np.sin((i + 1) * 1.3 * t + j) for j in range(p.size)])
            for i, p in enumerate(block.inputs)}


def _run(plant_block, t, signals, sampled, t_end):
    d = Diagram()
    d.add("plant", plant_block)
    for name, values in signals.items():
        src = d.add(f"src_{len(d.blocks)}", FromArray(t, values, interpolation="hold" if sampled else "linear",
                                                      sample_time=H if sampled else None))
        d.connect(f"{src.name}.y", f"plant.{name}", check_units=False)
    return simulate(d, t_end, H)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("name", sorted(PLANT_FACTORIES))
@pytest.mark.parametrize("interface", ["me", "cs"])
def test_round_trip_reproduces_the_native_block(fmus, name, version, interface):
    """Exported and imported back (scalarised arrays grouped into the native vector ports): ME with
    the master's RK4 matches the native block to 1e-9; CS (inputs held, internal RK4 at the same
    step) to 1e-6 (relative where values exceed 1: the dynamic robot reaches hundreds of m/s)."""
    native = PlantBlock(PLANT_FACTORIES[name]())
    fmu = FmuBlock(fmus[(name, version)], interface=interface, vectors=True)
    assert [(p.name, p.size) for p in fmu.inputs] == [(p.name, p.size) for p in native.inputs]
    assert [(p.name, p.size) for p in fmu.outputs] == [(p.name, p.size) for p in native.outputs]
    t_end = 2.0
    t = np.arange(0.0, t_end + H / 2, H)
    signals = _inputs(native, t)
    ref = _run(native, t, signals, interface == "cs", t_end)
    got = _run(fmu, t, signals, interface == "cs", t_end)
    for p in native.outputs:
        tol = 1e-9 if interface == "me" else 1e-6  # absolute, relative where the values exceed 1
        np.testing.assert_allclose(got[f"plant.{p.name}"], ref[f"plant.{p.name}"], rtol=tol, atol=tol,
                                   err_msg=p.name)
    assert fmu.fmu is None and fmu.folder.is_dir()  # freed after the run; unpacked once, kept for the next start


def _fmpy_table(t, columns):
    return np.array([tuple(r) for r in np.column_stack([t] + [columns[n] for n in columns])],
                    dtype=[("time", float)] + [(n, float) for n in columns])


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_from_array_fed_cs_fmu_matches_fmpy_simulate_fmu(fmus, version):
    """The same input table and step: FMPy's CS run and ours agree to rounding."""
    path = fmus[("differential_drive", version)]
    blk = FmuBlock(path, interface="cs")
    t = np.arange(0.0, 1.0 + H / 2, H)
    cols = {p.name: 0.3 + 0.2 * np.sin((i + 1) * 2.0 * t) for i, p in enumerate(blk.inputs)}
    ref = fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=1.0, step_size=H, output_interval=H,
                            input=_fmpy_table(t, cols), output=[p.name for p in blk.outputs])
    d = Diagram()
    d.add("fmu", blk)
    for name, col in cols.items():
        src = d.add(f"in{len(d.blocks)}", FromArray(t, col[:, None], interpolation="hold", sample_time=H))
        d.connect(f"{src.name}.y", f"fmu.{name}", check_units=False)
    res = simulate(d, 1.0, H)
    for p in blk.outputs:
        np.testing.assert_allclose(res[f"fmu.{p.name}"][:, 0], ref[p.name], rtol=0, atol=1e-12, err_msg=p.name)


def test_from_array_fed_me_fmu_matches_fmpy_within_the_solvers_tolerance(fmus):
    """ME with a piecewise-constant input (steps at 0.5 s): FMPy's CVode at rtol 1e-10 against our
    RK4 at 1 ms (error ~1e-12 for this smooth plant between the steps)."""
    path = fmus[("pendulum", "2.0")]
    t = np.array([0.0, 0.5, 0.5, 1.0])
    tau = np.array([0.3, 0.3, -0.2, -0.2])
    ref = fmpy.simulate_fmu(str(path), fmi_type="ModelExchange", stop_time=1.0, output_interval=0.01,
                            relative_tolerance=1e-10, input=_fmpy_table(t, {"tau": tau}), output=["angle"])
    d = Diagram()
    d.add("fmu", FmuBlock(path, interface="me"))
    d.add("tau", FromArray([0.0, 0.5], [[0.3], [-0.2]], interpolation="hold", sample_time=0.5))
    d.connect("tau.y", "fmu.tau", check_units=False)
    res = simulate(d, 1.0, 1e-3, log_interval=0.01)
    last = [int(np.flatnonzero(np.isclose(ref["time"], tk))[-1]) for tk in res.time]  # FMPy logs t = 0.5 twice
    np.testing.assert_allclose(res["fmu.angle"][:, 0], ref["angle"][last], atol=1e-8)


def test_ports_keep_the_fmu_names_units_and_dependencies(fmus):
    """Verbatim names (brackets included), units from the model description, per-output
    dependencies (the pendulum's power depends on tau, its angle on no input)."""
    blk = FmuBlock(fmus[("differential_drive", "2.0")], interface="me")
    assert [p.name for p in blk.inputs][:2] == ["tau[1]", "tau[2]"]
    assert blk.output_port("q[1]").unit == "m" and blk.input_port("tau[1]").unit == "N.m"
    pend = FmuBlock(fmus[("pendulum", "3.0")], interface="me")
    assert pend.output_dependencies("angle") == () and pend.output_dependencies("power") == ("tau",)
    d = Diagram()
    d.add("r", blk)
    for p in blk.inputs:
        d.add(f"c{p.name}", FromArray([0.0], [[0.1]]))
        d.connect(f"c{p.name}.y", f"r.{p.name}", check_units=False)
    res = simulate(d, 0.1, H)
    assert "r.q[1]" in res.signals  # "block.port" splits at the first dot only


def test_parameters_are_set_by_name_and_checked_against_the_fmus_range(fmus, tmp_path):
    path = fmus[("pendulum", "2.0")]
    long = FmuBlock(path, interface="me", parameters={"L": 4.0})
    short = FmuBlock(path, interface="me")
    out = []
    for blk in (long, short):
        d = Diagram()
        d.add("p", blk)
        d.add("tau", FromArray([0.0], [[0.0]]))
        d.connect("tau.y", "p.tau", check_units=False)
        out.append(simulate(d, 1.0, H)["p.angle"][-1, 0])
    period = lambda L: 2 * np.pi * np.sqrt(L / 9.81)  # noqa: E731 - the longer one swings slower
    assert period(4.0) > period(1.0) and abs(out[0] - 0.5) < abs(out[1] - 0.5)
    with pytest.raises(Exception, match=r"L = 1000.0 is outside \[0.01, 100.0\]"):
        FmuBlock(path, parameters={"L": 1000.0})
    with pytest.raises(Exception, match="has no parameter 'length'; parameters: L, c, g, m"):
        FmuBlock(path, parameters={"length": 1.0})
    with pytest.raises(Exception, match=r"'power' \(output, initial calculated\) has no start value"):
        FmuBlock(path, start={"power": 1.0})


def test_start_values_set_the_initial_state(fmus):
    blk = FmuBlock(fmus[("pendulum", "3.0")], interface="me", start={"theta": 0.2})
    blk.start(0.0)
    try:
        assert blk.initial_state() == [0.2, 0.0]
    finally:
        blk.stop()


class _RaiseAt(Block):
    inputs = (Port("u"),)
    outputs = (Port("y"),)

    def compute_outputs(self, t, x, u):
        if t >= 0.5:
            raise RuntimeError("stop here")
        return (u[0],)


def test_instances_are_freed_when_a_run_fails_and_the_folder_goes_with_close(fmus):
    blk = FmuBlock(fmus[("pendulum", "2.0")], interface="cs")
    d = Diagram()
    d.add("p", blk)
    d.add("tau", FromArray([0.0], [[0.0]]))
    d.add("bad", _RaiseAt())
    d.connect("tau.y", "p.tau", check_units=False)
    d.connect("p.angle", "bad.u")
    seen = []
    start = blk.start
    blk.start = lambda t0: (start(t0), seen.append(blk.folder))
    with pytest.raises(SimulationError, match="stop here") as info:
        simulate(d, 1.0, H)
    assert info.value.result.time[-1] < 0.5
    assert blk.fmu is None and seen and seen[0].is_dir()  # freed; the unpacked FMU kept for the next start
    blk.close()
    assert not seen[0].exists()


def test_a_co_simulation_fmu_rolls_back_a_step(fmus):
    """get_state/set_state (fmi2GetFMUstate/SetFMUstate): a step redone from the snapshot gives the
    same outputs to the bit."""
    for version in ("2.0", "3.0"):
        blk = FmuBlock(fmus[("pendulum", version)], interface="cs")
        blk.start(0.0)
        try:
            assert blk.can_roll_back
            blk.do_step(0.0, H, ([0.3],))
            snap = blk.get_state()
            blk.do_step(H, H, ([0.3],))
            first = blk.compute_outputs(2 * H, None, ([0.3],))
            blk.do_step(2 * H, H, ([-5.0],))
            blk.set_state(snap)
            blk.do_step(H, H, ([0.3],))
            assert blk.compute_outputs(2 * H, None, ([0.3],)) == first
            blk.free_state(snap)
        finally:
            blk.stop()


def _two_masses(path, k, c, m1, m2, x10, x20):
    """Two co-simulation masses joined by a spring-damper made of native blocks."""
    d = Diagram()
    d.add("m1", FmuBlock(path, parameters={"m": m1}, start={"s": x10}))
    d.add("m2", FmuBlock(path, parameters={"m": m2}, start={"s": x20}))
    d.add("dx", Sum("+-"))
    d.add("dv", Sum("+-"))
    d.add("k", Gain(k))
    d.add("c", Gain(c))
    d.add("F", Sum("++"))
    d.add("neg", Gain(-1.0))
    for a, b in [("m2.x", "dx.u1"), ("m1.x", "dx.u2"), ("m2.v", "dv.u1"), ("m1.v", "dv.u2"), ("dx.y", "k.u"),
                 ("dv.y", "c.u"), ("k.y", "F.u1"), ("c.y", "F.u2"), ("F.y", "m1.F"), ("F.y", "neg.u"),
                 ("neg.y", "m2.F")]:
        d.connect(a, b, check_units=False)
    return d


@pytest.mark.slow
def test_coupled_fmus_extrapolation_beats_the_zero_order_hold(tmp_path):
    """Two exported masses and a spring in feedback against the monolithic closed form
    (matrix exponential): at each communication step the linear coupling's error is smaller than
    the hold's, and it falls as H^2 (the hold's as H)."""
    from scipy.linalg import expm

    k, c, m1, m2 = 20.0, 0.5, 1.0, 2.0
    A = np.array([[0, 1, 0, 0], [-k / m1, -c / m1, k / m1, c / m1], [0, 0, 0, 1], [k / m2, c / m2, -k / m2, -c / m2]])
    errors = {}
    for step in (0.05, 0.025):
        path = export_fmu(mass(), tmp_path / f"mass{step}.fmu", fmi_version="2.0", interfaces=("cs",),
                          step_size=step, internal_step=step / 20)
        for coupling in ("gauss-seidel", "jacobi"):
            for ex in ("hold", "linear"):
                res = simulate(_two_masses(path, k, c, m1, m2, 0.0, 1.0), 5.0, step, coupling=coupling,
                               extrapolation=ex)
                exact = np.array([expm(A * t) @ [0.0, 0.0, 1.0, 0.0] for t in res.time])
                errors[(step, coupling, ex)] = max(np.abs(res["m1.x"][:, 0] - exact[:, 0]).max(),
                                                   np.abs(res["m2.x"][:, 0] - exact[:, 2]).max())
    for key, e in sorted(errors.items(), key=str):
        print(f"H = {key[0]:<6} {key[1]:>12} {key[2]:>6}: max |x - x_exact| = {e:.3e}")
    for step in (0.05, 0.025):
        for coupling in ("gauss-seidel", "jacobi"):
            assert errors[(step, coupling, "linear")] < 0.2 * errors[(step, coupling, "hold")]
    for coupling in ("gauss-seidel", "jacobi"):
        assert errors[(0.05, coupling, "linear")] / errors[(0.025, coupling, "linear")] > 3.5  # ~4: second order
        assert errors[(0.05, coupling, "hold")] / errors[(0.025, coupling, "hold")] > 1.8  # first order or better


@pytest.mark.slow
def test_iterated_coupling_rolls_the_fmus_back_to_an_implicit_step(tmp_path):
    """cosim_iterations: every step redone from the FMUs' saved states (fmi2GetFMUstate/SetFMUstate)
    until the outputs at t + h settle. Gauss-Seidel and Jacobi then reach the same fixed point, and
    its error is below the single linear pass's."""
    step = 0.05
    path = export_fmu(mass(), tmp_path / "mass.fmu", fmi_version="2.0", interfaces=("cs",), step_size=step,
                      internal_step=step / 20)
    runs = {(cp, it): simulate(_two_masses(path, 20.0, 0.5, 1.0, 2.0, 0.0, 1.0), 5.0, step, coupling=cp,
                               extrapolation="linear", cosim_iterations=it)["m1.x"][:, 0]
            for cp in ("gauss-seidel", "jacobi") for it in (1, 10)}
    np.testing.assert_allclose(runs[("gauss-seidel", 10)], runs[("jacobi", 10)], atol=1e-6)
    first = np.abs(runs[("gauss-seidel", 1)] - runs[("gauss-seidel", 10)]).max()
    assert first > 1e-3  # the iteration changes the result: the steps were really redone
    with pytest.raises(Exception, match="cosim_iterations > 1 refines the inputs' values at t \\+ h: use it "
                                        "with extrapolation='linear'"):
        simulate(_two_masses(path, 20.0, 0.5, 1.0, 2.0, 0.0, 1.0), 1.0, step, cosim_iterations=3)
    with pytest.raises(Exception, match="cosim_iterations = 0 must be an integer >= 1"):
        simulate(_two_masses(path, 20.0, 0.5, 1.0, 2.0, 0.0, 1.0), 1.0, step, cosim_iterations=0)


def _rezip(src, dst, drop=(), replace=None, extra=None):
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w") as zout:
        for item in zin.infolist():
            if any(item.filename.startswith(p) for p in drop):
                continue
            data = zin.read(item.filename)
            if replace and item.filename in replace:
                data = replace[item.filename](data)
            zout.writestr(item, data)
        for name, data in (extra or {}).items():
            zout.writestr(name, data)
    return dst


@pytest.mark.slow
def test_errors_name_the_file_and_the_cause(fmus, tmp_path):
    src = fmus[("pendulum", "2.0")]
    with pytest.raises(FmuError, match="no FMU file at"):
        FmuBlock(tmp_path / "absent.fmu")
    (tmp_path / "text.fmu").write_text("not a zip")
    with pytest.raises(FmuError, match="'text.fmu' is not an FMU: it is not a zip archive"):
        FmuBlock(tmp_path / "text.fmu")
    nomd = _rezip(src, tmp_path / "nomd.fmu", drop=("modelDescription.xml",))
    with pytest.raises(FmuError, match="'nomd.fmu' is not an FMU: the archive has no modelDescription.xml"):
        FmuBlock(nomd)
    bad = _rezip(src, tmp_path / "bad.fmu", replace={"modelDescription.xml": lambda b: b[: len(b) // 2]})
    with pytest.raises(FmuError, match="'bad.fmu': malformed modelDescription.xml"):
        FmuBlock(bad)
    v1 = _rezip(src, tmp_path / "v1.fmu",
                replace={"modelDescription.xml": lambda b: b.replace(b'fmiVersion="2.0"', b'fmiVersion="1.0"')})
    with pytest.raises(FmuError, match="'v1.fmu' is an FMI 1.0 FMU; only FMI 2.0 and 3.0 are supported"):
        FmuBlock(v1)
    nobin = _rezip(src, tmp_path / "nobin.fmu", drop=("binaries/",),
                   extra={"binaries/win64/pendulum.dll": b"", "binaries/darwin64/pendulum.dylib": b""})
    with pytest.raises(FmuError, match=r"no binary for this platform \(linux64.*it has binaries for: darwin64, "
                                       r"win64; it has C sources"):
        FmuBlock(nobin)
    cs_only = export_fmu(pendulum(), tmp_path / "cs.fmu", interfaces=("cs",))
    with pytest.raises(FmuError, match="has no model exchange interface; it has: co-simulation"):
        FmuBlock(cs_only, interface="me")
    with pytest.raises(Exception, match="interface 'both' must be 'auto', 'cs' or 'me'"):
        FmuBlock(src, interface="both")
    with pytest.raises(Exception, match=r"step_size = -1 must be > 0"):
        FmuBlock(src, interface="cs", step_size=-1)
    shutil.rmtree(tmp_path, ignore_errors=True)


@pytest.mark.parametrize("interface", ["cs", "me"])
def test_a_loop_closed_through_an_input_free_output_is_no_algebraic_loop(fmus, interface):
    """The pendulum's angle depends on no input, its power on tau: a controller tau = -2 angle closes a
    loop through the angle only. The FMU's input-free outputs are evaluated ahead, so the CS FMU (a
    sampled block, which may not sit in an algebraic loop) runs, and both interfaces match the
    native plant with the same law (held over the step for CS) to 1e-9."""
    from blocks import ZeroOrderHold

    def closed(plant, hold):
        d = Diagram()
        d.add("p", plant)
        d.add("k", Gain(-2.0))
        d.connect("p.angle", "k.u")
        if hold:
            d.add("zoh", ZeroOrderHold(H))
            d.connect("k.y", "zoh.u")
            d.connect("zoh.y", "p.tau", check_units=False)
        else:
            d.connect("k.y", "p.tau", check_units=False)
        return simulate(d, 2.0, H)

    got = closed(FmuBlock(fmus[("pendulum", "2.0")], interface=interface), False)
    ref = closed(PlantBlock(pendulum()), interface == "cs")
    for name in ("p.angle", "p.power"):
        np.testing.assert_allclose(got[name], ref[name], rtol=0, atol=1e-9, err_msg=name)
