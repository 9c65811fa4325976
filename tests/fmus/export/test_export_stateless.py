"""Exported FMUs without continuous states (FMI 2.0 / 3.0, CS and ME in FMPy) against closed forms: an
algebraic source of time y = A sin(w t) and a Gain block (``SymbolicSystem.of_block``); what the exporter
takes and refuses (``resolve_model``)."""

import shutil
import subprocess

import numpy as np
import pytest
import sympy as sp
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from blocks import Gain, TransportDelay
from blocks.symbolic import Output, State, SymbolicBlock, SymbolicParameter, SymbolicPlant, SymbolicSystem
from fmus.export import export_fmu, fmu_files
from fmus.export.fmu import resolve_model
from fmus.export.layout import start_name

VERSIONS = ("2.0", "3.0")
AMP, OMEGA = 1.5, 7.0
t, amp, omega = sp.symbols("t A w")
SINE = SymbolicPlant("sine", "y = A sin(w t)", outputs=[Output("y", [amp * sp.sin(omega * t)], unit="m")],
                     parameters=[SymbolicParameter(amp, AMP, "m"), SymbolicParameter(omega, OMEGA, "rad/s")], time=t)
KINDS = ("CoSimulation", "ModelExchange")


@pytest.fixture(scope="module")
def fmus(exported_fmus):
    jobs = {("sine", v): dict(plant=SINE, name=f"sine-{v}", fmi_version=v, step_size=0.01) for v in VERSIONS}
    jobs.update({("gain", v): dict(plant=Gain(2.0), name=f"gain-{v}", fmi_version=v, step_size=0.01)
                 for v in VERSIONS})
    return exported_fmus.get(jobs)


@pytest.mark.parametrize("key", [(n, v) for n in ("sine", "gain") for v in VERSIONS], ids=lambda k: f"{k[0]}-{k[1]}")
def test_stateless_fmus_validate_and_have_no_states(fmus, key):
    assert validate_fmu(str(fmus[key])) == []
    md = read_model_description(str(fmus[key]))
    assert md.numberOfContinuousStates == 0 and md.derivatives == []
    assert [o.variable.name for o in md.outputs] == ["y"]


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("version", VERSIONS)
def test_a_source_of_time_gives_its_closed_form(fmus, version, kind):
    out = simulate_fmu(str(fmus[("sine", version)]), fmi_type=kind, stop_time=1.0, output_interval=0.01,
                       output=["y"])
    assert len(out) == 101
    np.testing.assert_allclose(out["y"], AMP * np.sin(OMEGA * out["time"]), rtol=0, atol=1e-14)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("version", VERSIONS)
def test_a_gain_block_gives_k_times_its_input(fmus, version, kind):
    time = np.linspace(0.0, 1.0, 11)
    signal = np.zeros(len(time), dtype=[("time", float), ("u", float)])
    signal["time"], signal["u"] = time, np.cos(3.0 * time)
    out = simulate_fmu(str(fmus[("gain", version)]), fmi_type=kind, stop_time=1.0, output_interval=0.05,
                       input=signal, output=["u", "y"])
    assert np.abs(out["u"]).max() > 0.5
    np.testing.assert_allclose(out["y"], 2.0 * out["u"], rtol=0, atol=1e-15)
    md = read_model_description(str(fmus[("gain", version)]))
    assert {v.name: float(v.start) for v in md.modelVariables if v.causality == "parameter"}["k"] == 2.0
    (y,) = md.outputs
    assert [d.name for d in y.dependencies] == ["u"] and y.dependenciesKind == ["tunable"]


@pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")
@pytest.mark.parametrize("version", VERSIONS)
def test_the_c_of_models_without_states_or_inputs_is_strict_c99(tmp_path, version):
    """No zero-length arrays and no warnings: gcc -std=c99 -pedantic -Wall -Wextra -Werror on the sources of
    a source of time (no states, no inputs) and a gain (no states), each with CS, ME or both."""
    for obj in (SINE, Gain(2.0)):
        for interfaces in (("cs",), ("me",), ("cs", "me")):
            files = fmu_files(obj, version, interfaces)
            folder = tmp_path / f"{version}-{'-'.join(interfaces)}"
            for name, data in files.items():
                (folder / name).parent.mkdir(parents=True, exist_ok=True)
                (folder / name).write_bytes(data)
            for source in ("model.c", "fmi2.c" if version == "2.0" else "fmi3.c"):
                run = subprocess.run(["gcc", "-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-fsyntax-only",
                                      str(folder / "sources" / source)], capture_output=True, text=True)
                assert run.returncode == 0, run.stderr


def test_what_the_exporter_takes():
    assert resolve_model(SINE).name == "sine"
    assert resolve_model("unicycle").name == "unicycle"
    gain = resolve_model(Gain(3.0), name="twice")
    assert gain.name == "twice" and gain.parameters[0].default == 3.0
    system = SymbolicSystem.of_plant(SINE)
    assert resolve_model(system) is system
    renamed = resolve_model(system, name="wave")
    assert (renamed.name, system.name) == ("wave", "sine")

    class Composite:  # what a Diagram gives: as_system(name=None)
        def as_system(self, name=None):
            return SymbolicSystem.of_plant(SINE, name=name)

    assert resolve_model(Composite(), name="from_diagram").name == "from_diagram"
    md = fmu_files(Gain(2.0), "3.0", name="gain2")["modelDescription.xml"].decode()
    assert 'modelIdentifier="gain2"' in md and 'modelName="gain2"' in md
    assert start_name("x") == "x_start" and start_name("robot.q[2]") == "robot.q_start[2]"
    # a block's parameter values and initial state are the FMU's start values
    x, a = sp.symbols("x a")
    decay = SymbolicPlant("decay", "dx/dt = -a x", states=[State(x, 1.0)], outputs=[Output("y", [x])],
                          parameters=[SymbolicParameter(a, 1.0)], derivatives=[-a * x])
    md = read_model_description(_zip(fmu_files(SymbolicBlock(decay, x0=[2.5], a=3.0), "2.0")))
    starts = {v.name: float(v.start) for v in md.modelVariables if v.start is not None}
    assert (starts["x"], starts["x_start"], starts["a"]) == (2.5, 2.5, 3.0)


def _zip(files):
    import io
    import zipfile

    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        for name, data in files.items():
            archive.writestr(name, data)
    buffer.seek(0)
    return buffer


def test_what_the_exporter_refuses(tmp_path):
    with pytest.raises(ValueError, match=r"model name must be a C identifier .*got 'my model'"):
        export_fmu(SINE, tmp_path / "s.fmu", name="my model", binary=False)
    with pytest.raises(ValueError, match=r"model name must be a C identifier .*got '2fast'"):
        export_fmu(Gain(2.0), tmp_path / "g.fmu", name="2fast", binary=False)
    with pytest.raises(ValueError, match=r"TransportDelay has no equations .*runs in Python only and cannot be exported"):
        export_fmu(TransportDelay(0.1), tmp_path / "l.fmu", binary=False)
    with pytest.raises(TypeError, match=r"cannot export float: give a SymbolicSystem, a SymbolicPlant"):
        export_fmu(1.5, tmp_path / "f.fmu", binary=False)
    x = sp.Symbol("x")
    clash = SymbolicPlant("clash", "a parameter named like a start parameter", outputs=[Output("y", [x])],
                          parameters=[SymbolicParameter(sp.Symbol("x_start"), 1.0)],
                          discrete_states=[State(x, 0.0)],
                          updates=[x], sample_time=0.1)
    with pytest.raises(ValueError, match=r"model 'clash': the name 'x_start' is used twice \(a state's start "
                                         r"parameter has that name\)"):
        export_fmu(clash, tmp_path / "c.fmu", binary=False)
    assert list(tmp_path.iterdir()) == []
