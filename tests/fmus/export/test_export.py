"""Exported FMUs (FMI 2.0 / 3.0, CS and ME) of the thesis plants and of a damped
pendulum defined here: validation, simulation against independent references,
directional derivatives, FMU state round trips, range errors, a C host, the CLI.

Every FMU is built once per session (tests/fmus/conftest.py) and given to the tests by the `fmus` fixture."""

import ctypes
import datetime as dt
import math
import os
import subprocess
import sys
import zipfile
from xml.etree import ElementTree
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Model, FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.fmi2 import fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE
from fmpy.fmi3 import FMU3Model, FMU3Slave
from fmpy.validation import validate_fmu
from scipy.integrate import solve_ivp

from blocks.robots.models import differential_drive, dynamic_robot, unicycle
from blocks.symbolic import State, SymbolicPlant
from fmus.export import FMUBuildError, build, export_fmu, fmu_files, identity

REPO = Path(__file__).resolve().parents[3]
VERSIONS = ("2.0", "3.0")
H = 0.01  # communication step = internal RK4 step


from tests.example_plants import pendulum  # noqa: E402

PLANTS = {"unicycle": unicycle(d=0.1), "differential_drive": differential_drive(),
          "dynamic_robot": dynamic_robot(), "pendulum": pendulum()}
KEYS = [(name, v) for name in PLANTS for v in VERSIONS]


def _signals(name, t):
    """Input signals of each plant's scenario (sampled; the FMU interpolates linearly)."""
    if name == "unicycle":
        return {"v": 1.0 + 0.3 * np.sin(t), "w": 0.5 * np.cos(0.7 * t)}
    if name == "differential_drive":  # torques plus the disturbance (2.40) and uncertainty (2.41)
        return {"tau[1]": 0.05 + 0.02 * np.sin(t), "tau[2]": 0.03 * np.cos(t),
                "tau_d[1]": 0.1 * np.cos(2 * t), "tau_d[2]": 0.1 * np.sin(2 * t),
                "Delta_H[1]": 0.2 * np.sin(t), "Delta_H[2]": 0.1 * np.cos(t),
                "Delta_H[3]": 0.2 * np.sin(t), "Delta_H[4]": 0.3 * np.cos(t)}
    if name == "dynamic_robot":  # torques at the scale of the 32 g robot of 3.4
        return {"tau[1]": 2e-4 * np.cos(t), "tau[2]": 1.5e-4 + 1e-4 * np.sin(2 * t),
                "Delta[1]": 2e-3 * np.sin(3 * t), "Delta[2]": -1e-3 * np.cos(t), "Delta[3]": 2e-6 * np.sin(t)}
    return {"tau": 0.5 * np.sin(1.5 * t)}


STOP = {"unicycle": 3.0, "differential_drive": 2.0, "dynamic_robot": 1.0, "pendulum": 3.0}
X0 = {"unicycle": {"x": 1.0, "y": -0.5, "theta": 0.3},
      "differential_drive": {"x": -6.0, "y": 0.0, "theta": math.pi / 4, "v": 0.2, "w": 0.1},
      "dynamic_robot": {"x": 0.1, "y": 0.4, "theta": 0.2, "v": 0.05, "w": 0.0},
      "pendulum": {"theta": 0.5, "omega": 0.0}}


def _input_table(name):
    t = np.linspace(0.0, STOP[name], int(round(STOP[name] / 0.1)) + 1)
    signals = _signals(name, t)
    table = np.zeros(len(t), dtype=[("time", float)] + [(k, float) for k in signals])
    table["time"] = t
    for k, v in signals.items():
        table[k] = v
    return table


def _u_of(plant, table):
    names = plant.input_names
    return lambda t: [float(np.interp(t, table["time"], table[n])) for n in names]


@pytest.fixture(scope="module")
def fmus(exported_fmus):
    """All FMUs of the module (built once per session): {(plant, version): path} plus a CS-only one."""
    jobs = {key: dict(plant=PLANTS[key[0]], name=f"{key[0]}-{key[1]}", fmi_version=key[1], step_size=H)
            for key in KEYS}
    jobs[("pendulum-cs-only", "2.0")] = dict(plant=PLANTS["pendulum"], name="pendulum-cs", fmi_version="2.0",
                                             interfaces=("cs",), step_size=H)
    return exported_fmus.get(jobs)


@pytest.fixture(scope="module")
def unzipped(fmus, tmp_path_factory):
    root = tmp_path_factory.mktemp("unzipped")
    return {key: Path(extract(str(path), unzipdir=str(root / f"{key[0]}-{key[1]}"))) for key, path in fmus.items()}


def _vrs(md):
    return {v.name: v.valueReference for v in md.modelVariables}


# ------------------------------------------------------------------ validation
@pytest.mark.parametrize("key", KEYS + [("pendulum-cs-only", "2.0")], ids=lambda k: f"{k[0]}-{k[1]}")
def test_exported_fmu_validates_without_problems(fmus, key):
    assert validate_fmu(str(fmus[key])) == []
    md = read_model_description(str(fmus[key]))
    assert md.fmiVersion == key[1]
    plant = PLANTS[key[0].replace("-cs-only", "")]
    assert md.numberOfContinuousStates == plant.n_states
    names = {v.name: v for v in md.modelVariables}
    for p in plant.parameters:
        assert names[p.name].causality == "parameter" and names[p.name].variability == "tunable"
        assert float(names[p.name].start) == p.default
    with zipfile.ZipFile(fmus[key]) as archive:
        listing = archive.namelist()
    assert "sources/model.c" in listing and any(n.startswith("binaries/") for n in listing)
    assert ("sources/buildDescription.xml" in listing) == (key[1] == "3.0")


def test_model_structure_lists_the_dependencies_of_the_expressions(fmus):
    md = read_model_description(str(fmus[("pendulum", "2.0")]))
    by_name = {u.variable.name: u for u in md.outputs}
    assert [d.name for d in by_name["angle"].dependencies] == ["theta"]
    assert by_name["angle"].dependenciesKind == ["constant"]
    assert sorted(d.name for d in by_name["power"].dependencies) == ["omega", "tau"]  # direct feedthrough
    der_omega = {u.variable.name: u for u in md.derivatives}["der(omega)"]
    assert dict(zip((d.name for d in der_omega.dependencies), der_omega.dependenciesKind)) == {
        "theta": "dependent", "omega": "tunable", "tau": "tunable"}
    initial = {u.variable.name: sorted(d.name for d in u.dependencies) for u in md.initialUnknowns}
    assert initial["der(omega)"] == sorted(["theta", "omega", "tau", "g", "L", "m", "c"])
    md3 = read_model_description(str(fmus[("differential_drive", "3.0")]))
    units = {u.name: u.baseUnit for u in md3.unitDefinitions}
    assert (units["N.m"].kg, units["N.m"].m, units["N.m"].s) == (1, 2, -2)
    assert (units["rad/(kg.m2)"].kg, units["rad/(kg.m2)"].m, units["rad/(kg.m2)"].rad) == (-1, -2, 1)
    with zipfile.ZipFile(fmus[("differential_drive", "3.0")]) as archive:
        root = ElementTree.fromstring(archive.read("modelDescription.xml"))
    for element in (root.find("CoSimulation"), root.find("ModelExchange")):
        for flag in ("canGetAndSetFMUState", "canSerializeFMUState", "providesDirectionalDerivatives",
                     "providesAdjointDerivatives"):
            assert element.get(flag) == "true"
    assert root.find("CoSimulation").get("canHandleVariableCommunicationStepSize") == "true"
    assert root.find("CoSimulation").get("hasEventMode") == "false"
    assert float(md3.defaultExperiment.stepSize) == H


# ------------------------------------------------------------------ simulation
def _rk4(num, x0, u_of, t):
    xs, x = [list(x0)], list(x0)
    for k in range(len(t) - 1):
        h, u = t[k + 1] - t[k], u_of(t[k])
        k1 = num.derivatives(x, u)
        k2 = num.derivatives([a + 0.5 * h * b for a, b in zip(x, k1)], u)
        k3 = num.derivatives([a + 0.5 * h * b for a, b in zip(x, k2)], u)
        k4 = num.derivatives([a + h * b for a, b in zip(x, k3)], u)
        x = [a + h / 6.0 * (b1 + 2 * b2 + 2 * b3 + b4) for a, b1, b2, b3, b4 in zip(x, k1, k2, k3, k4)]
        xs.append(x)
    return xs


@pytest.mark.parametrize("key", KEYS, ids=lambda k: f"{k[0]}-{k[1]}")
def test_co_simulation_matches_plain_rk4_of_the_numeric_functions(fmus, key):
    name = key[0]
    plant, table = PLANTS[name], _input_table(name)
    result = simulate_fmu(str(fmus[key]), fmi_type="CoSimulation", stop_time=STOP[name], output_interval=H,
                          start_values={**X0[name], "rk4_step": H}, input=table,
                          output=list(plant.output_names) + list(plant.state_names))
    t = result["time"]
    assert len(t) == int(round(STOP[name] / H)) + 1 and t[-1] == pytest.approx(STOP[name], abs=1e-12)
    num, u_of = plant.numeric(), _u_of(plant, table)
    x0 = [X0[name][s] for s in plant.state_names]
    xs = _rk4(num, x0, u_of, t)
    # outputs are read after each doStep, with the inputs of the step just taken
    ys = [num.outputs(xs[0], u_of(t[0]))] + [num.outputs(xs[k + 1], u_of(t[k])) for k in range(len(t) - 1)]
    np.testing.assert_allclose(np.column_stack([result[s] for s in plant.state_names]), xs, rtol=0, atol=1e-9)
    np.testing.assert_allclose(np.column_stack([result[s] for s in plant.output_names]), ys, rtol=0, atol=1e-9)
    assert np.ptp(np.asarray(xs), axis=0).max() > 0.05  # the scenario actually moves the plant


@pytest.mark.parametrize("key", KEYS, ids=lambda k: f"{k[0]}-{k[1]}")
def test_model_exchange_with_cvode_matches_solve_ivp(fmus, key):
    """Constant inputs (start values): fmpy's CVODE right-hand side does not re-apply a table input
    between output points, so a time-varying input would not be a continuous u(t) for the solver."""
    name = key[0]
    plant = PLANTS[name]
    inputs = {k: float(v) for k, v in _signals(name, np.array(0.7)).items()}
    result = simulate_fmu(str(fmus[key]), fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10,
                          stop_time=STOP[name], output_interval=0.05, start_values={**X0[name], **inputs},
                          output=list(plant.output_names) + list(plant.state_names))
    num = plant.numeric()
    u = [inputs[n] for n in plant.input_names]
    x0 = [X0[name][s] for s in plant.state_names]
    t = result["time"]
    ref = solve_ivp(lambda tt, x: num.derivatives(list(x), u), (0.0, STOP[name]), x0, method="DOP853",
                    t_eval=t, rtol=1e-10, atol=1e-12)
    assert ref.success
    np.testing.assert_allclose(np.column_stack([result[s] for s in plant.state_names]), ref.y.T, rtol=0, atol=1e-6)
    ys = [num.outputs(list(ref.y[:, k]), u) for k in range(len(t))]
    np.testing.assert_allclose(np.column_stack([result[s] for s in plant.output_names]), ys, rtol=0, atol=1e-6)
    assert np.ptp(ref.y, axis=1).max() > 0.05


def test_internal_step_lands_exactly_on_communication_points(fmus):
    """rk4_step = H/4 with communication step H: four RK4 substeps, time exactly t + H."""
    plant, name = PLANTS["pendulum"], "pendulum"
    fine = simulate_fmu(str(fmus[(name, "3.0")]), fmi_type="CoSimulation", stop_time=1.0, output_interval=0.1,
                        start_values={"rk4_step": 0.025, "tau": 0.2}, output=["theta", "omega"])
    t = np.linspace(0.0, 1.0, 41)
    xs = _rk4(plant.numeric(), plant.x0, lambda _: [0.2], t)
    np.testing.assert_allclose(np.column_stack([fine["theta"], fine["omega"]]), xs[::4], rtol=0, atol=1e-12)


# ------------------------------------------------------------- binary and host
@pytest.mark.parametrize("key", KEYS, ids=lambda k: f"{k[0]}-{k[1]}")
def test_binary_does_not_link_python(unzipped, key):
    binaries = list((unzipped[key] / "binaries").rglob("*.so"))
    assert len(binaries) == 1
    out = subprocess.run(["ldd", str(binaries[0])], capture_output=True, text=True, check=True).stdout
    assert "libpython" not in out and "not found" not in out


HOST_FMI2 = r"""
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    va_list args;
    (void)env; (void)name; (void)status;
    va_start(args, message);
    fprintf(stderr, "[%s] ", category);
    vfprintf(stderr, message, args);
    fprintf(stderr, "\n");
    va_end(args);
}

#define LOAD(type, name) type *name = (type *)dlsym(lib, #name); if (!name) return 3

/* usage: host LIB TOKEN STEPS H VR=VALUE... -- VR... */
int main(int argc, char **argv) {
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    int i, k, steps = atoi(argv[3]);
    double h = atof(argv[4]);
    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c;
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    {
        LOAD(fmi2InstantiateTYPE, fmi2Instantiate);
        LOAD(fmi2SetupExperimentTYPE, fmi2SetupExperiment);
        LOAD(fmi2EnterInitializationModeTYPE, fmi2EnterInitializationMode);
        LOAD(fmi2ExitInitializationModeTYPE, fmi2ExitInitializationMode);
        LOAD(fmi2SetRealTYPE, fmi2SetReal);
        LOAD(fmi2GetRealTYPE, fmi2GetReal);
        LOAD(fmi2DoStepTYPE, fmi2DoStep);
        LOAD(fmi2TerminateTYPE, fmi2Terminate);
        LOAD(fmi2FreeInstanceTYPE, fmi2FreeInstance);
        c = fmi2Instantiate("host", fmi2CoSimulation, argv[2], "file:///tmp", &callbacks, fmi2False, fmi2False);
        if (!c) return 4;
        if (fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK) return 5;
        if (fmi2EnterInitializationMode(c) != fmi2OK) return 6;
        for (i = 5; i < argc && argv[i][0] != '-'; i++) {
            fmi2ValueReference vr = (fmi2ValueReference)strtoul(argv[i], NULL, 10);
            double value = atof(strchr(argv[i], '=') + 1);
            if (fmi2SetReal(c, &vr, 1, &value) != fmi2OK) return 7;
        }
        if (fmi2ExitInitializationMode(c) != fmi2OK) return 8;
        for (k = 0; k < steps; k++)
            if (fmi2DoStep(c, k * h, h, fmi2True) != fmi2OK) return 9;
        for (i = i + 1; i < argc; i++) {
            fmi2ValueReference vr = (fmi2ValueReference)strtoul(argv[i], NULL, 10);
            double value;
            if (fmi2GetReal(c, &vr, 1, &value) != fmi2OK) return 10;
            printf("%.17g\n", value);
        }
        fmi2Terminate(c);
        fmi2FreeInstance(c);
    }
    dlclose(lib);
    return 0;
}
"""

HOST_FMI3 = r"""
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi3Functions.h"

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env; (void)status;
    fprintf(stderr, "[%s] %s\n", category, message);
}

#define LOAD(type, name) type *name = (type *)dlsym(lib, #name); if (!name) return 3

int main(int argc, char **argv) {
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    int i, k, steps = atoi(argv[3]);
    double h = atof(argv[4]);
    fmi3Instance c;
    fmi3Boolean event, terminate, early;
    fmi3Float64 last;
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    {
        LOAD(fmi3InstantiateCoSimulationTYPE, fmi3InstantiateCoSimulation);
        LOAD(fmi3EnterInitializationModeTYPE, fmi3EnterInitializationMode);
        LOAD(fmi3ExitInitializationModeTYPE, fmi3ExitInitializationMode);
        LOAD(fmi3SetFloat64TYPE, fmi3SetFloat64);
        LOAD(fmi3GetFloat64TYPE, fmi3GetFloat64);
        LOAD(fmi3DoStepTYPE, fmi3DoStep);
        LOAD(fmi3TerminateTYPE, fmi3Terminate);
        LOAD(fmi3FreeInstanceTYPE, fmi3FreeInstance);
        c = fmi3InstantiateCoSimulation("host", argv[2], "/tmp/", fmi3False, fmi3False, fmi3False, fmi3False,
                                        NULL, 0, NULL, logger, NULL);
        if (!c) return 4;
        if (fmi3EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0) != fmi3OK) return 6;
        for (i = 5; i < argc && argv[i][0] != '-'; i++) {
            fmi3ValueReference vr = (fmi3ValueReference)strtoul(argv[i], NULL, 10);
            double value = atof(strchr(argv[i], '=') + 1);
            if (fmi3SetFloat64(c, &vr, 1, &value, 1) != fmi3OK) return 7;
        }
        if (fmi3ExitInitializationMode(c) != fmi3OK) return 8;
        for (k = 0; k < steps; k++)
            if (fmi3DoStep(c, k * h, h, fmi3True, &event, &terminate, &early, &last) != fmi3OK) return 9;
        if (last != steps * h) return 11;
        for (i = i + 1; i < argc; i++) {
            fmi3ValueReference vr = (fmi3ValueReference)strtoul(argv[i], NULL, 10);
            double value;
            if (fmi3GetFloat64(c, &vr, 1, &value, 1) != fmi3OK) return 10;
            printf("%.17g\n", value);
        }
        fmi3Terminate(c);
        fmi3FreeInstance(c);
    }
    dlclose(lib);
    return 0;
}
"""


@pytest.mark.parametrize("version", VERSIONS)
def test_c_host_program_runs_the_binary(unzipped, tmp_path, version):
    """A plain C program (dlopen, no Python) drives the unicycle; the pose matches the closed form."""
    key = ("unicycle", version)
    md = read_model_description(str(unzipped[key]))
    vr = _vrs(md)
    source = tmp_path / "host.c"
    source.write_text(HOST_FMI2 if version == "2.0" else HOST_FMI3)
    program = tmp_path / "host"
    subprocess.run(["gcc", "-std=c99", "-Wall", "-I", str(unzipped[key] / "sources"), str(source), "-o",
                    str(program), "-ldl"], check=True, capture_output=True)
    library = next((unzipped[key] / "binaries").rglob("*.so"))
    v, w, d, steps = 1.0, 0.5, 0.1, 200
    args = [str(program), str(library), md.guid, str(steps), str(H), f"{vr['v']}={v}", f"{vr['w']}={w}",
            f"{vr['d']}={d}", "--", str(vr["q[1]"]), str(vr["q[2]"]), str(vr["q[3]"])]
    run = subprocess.run(args, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    T = steps * H
    th = w * T  # closed form of (2.2) with constant v, w from the origin
    exact = [v / w * math.sin(th) + d * (math.cos(th) - 1), v / w * (1 - math.cos(th)) + d * math.sin(th), th]
    np.testing.assert_allclose([float(s) for s in run.stdout.split()], exact, rtol=0, atol=1e-9)
    bad = subprocess.run(args[:2] + ["{not-the-token}"] + args[3:], capture_output=True, text=True)
    assert bad.returncode == 4 and "does not match" in bad.stderr


# ------------------------------------------------------- FMI calls through fmpy
def _open(unzipdir, kind, version, logger=None):
    md = read_model_description(str(unzipdir))
    ident = (md.modelExchange if kind == "me" else md.coSimulation).modelIdentifier
    cls = {("me", "2.0"): FMU2Model, ("cs", "2.0"): FMU2Slave,
           ("me", "3.0"): FMU3Model, ("cs", "3.0"): FMU3Slave}[(kind, version)]
    fmu = cls(guid=md.guid, unzipDirectory=str(unzipdir), modelIdentifier=ident, instanceName="test")
    if version == "2.0":
        if logger is None:
            fmu.instantiate()
        else:
            from fmpy import calloc, free
            from fmpy.logging import addLoggerProxy

            callbacks = fmi2CallbackFunctions()
            callbacks.logger = fmi2CallbackLoggerTYPE(logger)
            callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
            callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
            addLoggerProxy(ctypes.byref(callbacks))
            fmu._test_callbacks = callbacks  # keep alive
            fmu.instantiate(callbacks=callbacks)
        fmu.setupExperiment(startTime=0.0)
    else:
        fmu.instantiate(logMessage=logger)  # None: fmpy's printing logger
    return md, fmu


def _start(fmu, kind, version):
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    if kind == "me":
        (fmu.newDiscreteStates if version == "2.0" else fmu.updateDiscreteStates)()
        fmu.enterContinuousTimeMode()


@pytest.mark.parametrize("key", KEYS, ids=lambda k: f"{k[0]}-{k[1]}")
def test_directional_derivatives_match_central_differences(unzipped, key):
    name, version = key
    plant = PLANTS[name]
    md, fmu = _open(unzipped[key], "me", version)
    vr = _vrs(md)
    _start(fmu, "me", version)
    rng = np.random.default_rng(3)
    x = rng.uniform(-1, 1, plant.n_states)
    u = rng.uniform(-1, 1, plant.n_inputs) * (1e-4 if name == "dynamic_robot" else 1.0)
    x_vr = [vr[s] for s in plant.state_names]
    u_vr = [vr[s] for s in plant.input_names]
    dx_vr = [vr[f"der({s})"] for s in plant.state_names]
    y_vr = [vr[s] for s in plant.output_names]
    nx = plant.n_states

    def evaluate(xx, uu):
        fmu.setContinuousStates((ctypes.c_double * nx)(*xx), nx)
        if u_vr:
            fmu.setReal(u_vr, list(uu)) if version == "2.0" else fmu.setFloat64(u_vr, list(uu))
        dx = (ctypes.c_double * nx)()
        (fmu.getDerivatives if version == "2.0" else fmu.getContinuousStateDerivatives)(dx, nx)
        y = fmu.getReal(y_vr) if version == "2.0" else fmu.getFloat64(y_vr)
        return np.array(list(dx) + list(y))

    knowns = x_vr + u_vr
    base = np.concatenate([x, u])
    evaluate(x, u)
    seed_fn = fmu.getDirectionalDerivative
    J = np.column_stack([seed_fn(dx_vr + y_vr, knowns, list(np.eye(len(knowns))[j])) for j in range(len(knowns))])
    FD = np.zeros_like(J)
    for j in range(len(knowns)):
        h = 1e-6 * max(1.0, abs(base[j]))
        plus, minus = base.copy(), base.copy()
        plus[j] += h
        minus[j] -= h
        FD[:, j] = (evaluate(plus[:nx], plus[nx:]) - evaluate(minus[:nx], minus[nx:])) / (2 * h)
    evaluate(x, u)
    scale = max(1.0, np.abs(J).max())
    np.testing.assert_allclose(J, FD, rtol=0, atol=1e-6 * scale)
    A, B, C, D = plant.numeric().linearize(list(x), list(u))  # same expressions, Python side
    np.testing.assert_allclose(J, np.block([[A, B], [C, D]]), rtol=1e-13, atol=1e-13 * scale)
    if version == "3.0":  # adjoint: J^T seed
        seed = list(rng.uniform(-1, 1, len(dx_vr + y_vr)))
        adj = fmu.getAdjointDerivative(dx_vr + y_vr, knowns, seed, nSensitivity=len(knowns))
        np.testing.assert_allclose(adj, J.T @ seed, rtol=1e-13, atol=1e-13 * scale)
    fmu.terminate()
    fmu.freeInstance()


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("name", ["differential_drive", "pendulum"])
def test_get_step_set_step_is_bitwise_identical(unzipped, name, version):
    key = (name, version)
    plant = PLANTS[name]
    md, fmu = _open(unzipped[key], "cs", version)
    vr = _vrs(md)
    get = fmu.getReal if version == "2.0" else fmu.getFloat64
    put = fmu.setReal if version == "2.0" else fmu.setFloat64
    watch = [vr[s] for s in plant.state_names + plant.output_names]
    u_vr = [vr[s] for s in plant.input_names]
    _start(fmu, "cs", version)
    put(u_vr, list(np.linspace(0.01, 0.05, len(u_vr))))
    t = 0.0
    for _ in range(3):
        fmu.doStep(t, H)
        t += H
    state = fmu.getFMUstate() if version == "2.0" else fmu.getFMUState()

    def run(t0):
        rows = []
        for k in range(5):
            put(u_vr, [0.02 * (k + 1)] * len(u_vr))
            fmu.doStep(t0 + k * H, H)
            rows.append(get(watch))
        return np.array(rows)

    first = run(t)
    (fmu.setFMUstate if version == "2.0" else fmu.setFMUState)(state)
    second = run(t)
    assert np.array_equal(first, second)
    serialize = fmu.serializeFMUstate if version == "2.0" else fmu.serializeFMUState
    deserialize = fmu.deSerializeFMUstate if version == "2.0" else fmu.deserializeFMUState
    blob = serialize(state)
    (fmu.setFMUstate if version == "2.0" else fmu.setFMUState)(deserialize(blob))
    third = run(t)
    assert np.array_equal(first, third)
    assert not np.array_equal(first[0], first[-1])
    fmu.terminate()
    fmu.freeInstance()


@pytest.mark.parametrize("version", VERSIONS)
def test_parameter_out_of_range_returns_error_and_logs_why(unzipped, version):
    messages = []
    if version == "2.0":
        def logger(env, instance, status, category, message):
            messages.append((status, category.decode(), message.decode()))
    else:
        def logger(env, status, category, message):
            messages.append((status, category.decode(), message.decode()))
    key = ("differential_drive", version)
    md, fmu = _open(unzipped[key], "cs", version, logger=logger)
    vr = _vrs(md)
    put = fmu.setReal if version == "2.0" else fmu.setFloat64
    with pytest.raises(FMICallException) as error:
        put([vr["m"]], [-4.0])
    assert error.value.status == 3  # fmi2Error / fmi3Error
    status, category, text = messages[-1]
    assert status == 3 and category == "logStatusError"
    assert "differential_drive" in text and "'m'" in text and "-4" in text and "[0, inf] kg" in text
    with pytest.raises(FMICallException):
        put([vr["rk4_step"]], [0.0])
    assert "'rk4_step'" in messages[-1][2]
    # each value in range, but I - m d^2 <= 0: refused when initialization ends
    fmu.enterInitializationMode()
    put([vr["I"], vr["d"]], [0.01, 0.1])
    with pytest.raises(FMICallException) as error:
        fmu.exitInitializationMode()
    assert error.value.status == 3
    assert "I - d**2*m > 0" in messages[-1][2] and "I=0.01" in messages[-1][2]
    put([vr["I"]], [3.7])
    fmu.exitInitializationMode()
    fmu.doStep(0.0, H)
    with pytest.raises(FMICallException):
        put([vr["x"]], [1.0])  # a state start value after initialization
    assert "state 'x'" in messages[-1][2]
    fmu.terminate()
    fmu.freeInstance()


def test_co_simulation_only_fmu_refuses_model_exchange(unzipped):
    unzipdir = unzipped[("pendulum-cs-only", "2.0")]
    md = read_model_description(str(unzipdir))
    assert md.modelExchange is None and md.coSimulation is not None
    lib = ctypes.CDLL(str(next((unzipdir / "binaries").rglob("*.so"))))
    lib.fmi2Instantiate.restype = ctypes.c_void_p
    callbacks = fmi2CallbackFunctions()
    assert lib.fmi2Instantiate(b"x", 0, md.guid.encode(), b"", ctypes.byref(callbacks), 0, 0) is None
    component = lib.fmi2Instantiate(b"x", 1, md.guid.encode(), b"", ctypes.byref(callbacks), 0, 0)
    assert component is not None
    lib.fmi2FreeInstance.argtypes = [ctypes.c_void_p]
    lib.fmi2FreeInstance(component)


# ---------------------------------------------------------------- determinism
def _entries(path):
    with zipfile.ZipFile(path) as archive:
        return {info.filename: (archive.read(info), info.date_time) for info in archive.infolist()}


@pytest.mark.slow
def test_export_is_deterministic_except_the_time_stamp(fmus, tmp_path):
    again = export_fmu(PLANTS["pendulum"], tmp_path / "again.fmu", fmi_version="3.0", step_size=H,
                       work_dir=tmp_path, timestamp=dt.datetime(2001, 2, 3, 4, 5, 6, tzinfo=dt.timezone.utc))
    first, second = _entries(fmus[("pendulum", "3.0")]), _entries(again)
    assert first.keys() == second.keys()
    for name in first:
        a, b = first[name][0], second[name][0]
        if name == "modelDescription.xml":
            assert b'generationDateAndTime="2001-02-03T04:05:06Z"' in b
            strip = lambda s: s.split(b'generationDateAndTime="')[0] + s.split(b'generationDateAndTime="')[1][21:]
            assert strip(a) == strip(b)
        else:
            assert a == b, name
        assert first[name][1] == second[name][1] == (1980, 1, 1, 0, 0, 0)
    assert read_model_description(str(again)).guid == read_model_description(str(fmus[("pendulum", "3.0")])).guid


@pytest.mark.slow
def test_token_is_a_content_hash_independent_of_hash_seed():
    script = ("import hashlib, datetime as dt; from fmus.export import fmu_files; "
              "f = fmu_files('differential_drive', '2.0', timestamp=dt.datetime(2020, 1, 1)); "
              "print(hashlib.sha256(b''.join(k.encode() + f[k] for k in sorted(f))).hexdigest())")
    digests = set()
    for seed in ("0", "12345"):
        env = {**os.environ, "PYTHONHASHSEED": seed, "PYTHONPATH": str(REPO)}
        digests.add(subprocess.run([sys.executable, "-c", script], env=env, cwd=REPO, capture_output=True,
                                   text=True, check=True).stdout.strip())
    assert len(digests) == 1
    files = fmu_files("differential_drive", "2.0", timestamp=dt.datetime(2020, 1, 1))
    other = fmu_files(differential_drive(m=5.0), "2.0", timestamp=dt.datetime(2020, 1, 1))
    guid = read_model_description(_zip_bytes(files)).guid
    assert guid != read_model_description(_zip_bytes(other)).guid  # another default value, another token
    # the token is the hash of the files with the token (and the time stamp) taken out
    stamp = b'generationDateAndTime="2020-01-01T00:00:00Z"'
    hollow = {k: v.replace(guid.encode(), identity.TOKEN_PLACEHOLDER.encode()) for k, v in files.items()}
    hollow["modelDescription.xml"] = hollow["modelDescription.xml"].replace(
        stamp, b'generationDateAndTime="1970-01-01T00:00:00Z"')
    assert identity.content_token(hollow) == guid
    assert guid.encode() in files["sources/model.h"]  # the binary checks the GUID it was built with


def _zip_bytes(files):
    import io

    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        for name, data in files.items():
            archive.writestr(name, data)
    buffer.seek(0)
    return buffer


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("interfaces", [("cs",), ("me",), "cs,me"])
def test_source_only_fmus_for_each_interface_validate(tmp_path, version, interfaces):
    path = export_fmu("unicycle", tmp_path / "u.fmu", fmi_version=version, interfaces=interfaces, binary=False)
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    assert (md.coSimulation is not None) == ("cs" in interfaces)
    assert (md.modelExchange is not None) == ("me" in interfaces)
    assert ("rk4_step" in _vrs(md)) == ("cs" in interfaces)


# ----------------------------------------------------------------- bad input
def test_bad_input_gives_clear_value_errors(tmp_path):
    with pytest.raises(ValueError, match=r"unknown export target 'rover': give a registered name \(unicycle, "
                                         r"differential_drive, dynamic_robot, thesis\.ch2\.ffoism_follower, .*\) or "
                                         r"module:function"):
        export_fmu("rover", tmp_path / "r.fmu", binary=False)
    with pytest.raises(ValueError, match=r"unsupported FMI version '1\.0'; supported: 2\.0, 3\.0"):
        export_fmu("unicycle", tmp_path / "u.fmu", fmi_version="1.0", binary=False)
    with pytest.raises(ValueError, match=r"unknown FMU interface 'se'"):
        export_fmu("unicycle", tmp_path / "u.fmu", interfaces=("cs", "se"), binary=False)
    with pytest.raises(ValueError, match="no FMU interface given"):
        export_fmu("unicycle", tmp_path / "u.fmu", interfaces=(), binary=False)
    with pytest.raises(ValueError, match=r"directory .*missing does not exist"):
        export_fmu("unicycle", tmp_path / "missing" / "u.fmu", binary=False)
    with pytest.raises(ValueError, match=r"model 'toy': variable 'x': unit 'furlong': unknown unit symbol 'furlong'"):
        x = sp.Symbol("x")
        plant = SymbolicPlant("toy", "toy", [State(x, 0.0, "furlong")], [], [], [], [x])
        export_fmu(plant, tmp_path / "t.fmu", binary=False)


def test_missing_build_tools_give_install_hints(monkeypatch, tmp_path):
    monkeypatch.setattr(build.shutil, "which", lambda name: None)
    monkeypatch.setitem(sys.modules, "cmake", None)
    with pytest.raises(FMUBuildError, match=r"no 'cmake' program on PATH.*pip install cmake"):
        export_fmu("unicycle", tmp_path / "u.fmu")
    monkeypatch.delitem(sys.modules, "cmake")
    monkeypatch.delenv("CC", raising=False)
    monkeypatch.setattr(build, "_find_cmake", lambda: "cmake")
    with pytest.raises(FMUBuildError, match=r"no C compiler found.*apt-get install gcc"):
        export_fmu("unicycle", tmp_path / "u.fmu")
    assert not (tmp_path / "u.fmu").exists()


# ------------------------------------------------------------------------ CLI
def _cli(*args, cwd=REPO):
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    return subprocess.run([sys.executable, "-m", "fmus", *args], cwd=cwd, env=env, capture_output=True, text=True)


@pytest.mark.slow
def test_cli_lists_and_exports(tmp_path):
    listing = _cli("list")
    assert listing.returncode == 0
    assert [line.split()[0] for line in listing.stdout.splitlines()] == [
        "unicycle", "differential_drive", "dynamic_robot", "thesis.ch2.ffoism_follower", "thesis.ch2.closed_loop",
        "thesis.ch3.closed_loop", "thesis.ch4.dsm_controller", "thesis.ch4.closed_loop"]
    assert "(2.31)" in listing.stdout and "DSM (4.17)" in listing.stdout
    out = tmp_path / "robot.fmu"
    run = _cli("export", "dynamic_robot", "--fmi", "3.0", "--interfaces", "cs", "--out", str(out))
    assert run.returncode == 0, run.stderr
    assert run.stderr.splitlines() == [  # what it builds, as it builds it
        "generating the C sources and model description of the FMI 3.0 CS FMU of 'dynamic_robot'",
        "building the binary with cmake and the C compiler (a few seconds)", f"wrote {out} (9 files)"]
    assert validate_fmu(str(out)) == []
    md = read_model_description(str(out))
    assert md.fmiVersion == "3.0" and md.modelExchange is None and md.coSimulation is not None
    target = _cli("export", "diagrams.scenarios.thesis.exportables:ch4_dsm_controller", "--source-only",
                  cwd=tmp_path)  # module:function, named after the function
    assert target.returncode == 0, target.stderr
    assert target.stdout.strip() == "ch4_dsm_controller.fmu" and (tmp_path / "ch4_dsm_controller.fmu").exists()


@pytest.mark.slow
@pytest.mark.parametrize("args, status, text", [
    # bad arguments: status 2, nothing done
    (("export", "rover"), 2, "unknown export target 'rover'"),
    (("export", "blocks.nothing:here"), 2, "cannot import blocks.nothing"),
    (("export", "blocks.library:no_such"), 2, "blocks.library has no function 'no_such'"),
    (("export", "unicycle", "--fmi", "4.0", "--source-only"), 2, "unsupported FMI version '4.0'"),
    (("export", "unicycle", "--interfaces", "cs,xx", "--source-only"), 2, "unknown FMU interface 'xx'"),
    (("export",), 2, "the following arguments are required: TARGET"),
    (("export", "unicycle", "--name", "2bad", "--source-only"), 2, "model name must be a C identifier"),
    (("frobnicate",), 2, "invalid choice: 'frobnicate'"),
    (("export", "unicycle", "--out", "/nonexistent-dir/u.fmu", "--source-only"), 2, "does not exist"),
    # the export failed: status 1
    (("export", "diagrams.scenarios.thesis.ch3:hexagon_offsets", "--source-only"), 1,
     "cannot export ndarray"),
])
def test_cli_errors_are_one_line_without_traceback(tmp_path, args, status, text):
    run = _cli(*args, cwd=tmp_path)
    assert run.returncode == status
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and text in lines[0]
    assert "Traceback" not in run.stderr and run.stdout == ""
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_cli_build_failure_is_status_1(tmp_path):
    """No compiler (nor cmake) on PATH: the binary cannot be built; one error line after the progress lines,
    status 1, no file."""
    env = {**os.environ, "PYTHONPATH": str(REPO), "PATH": str(tmp_path / "empty")}
    env.pop("CC", None)
    run = subprocess.run([sys.executable, "-m", "fmus", "export", "unicycle"], cwd=tmp_path, env=env,
                         capture_output=True, text=True)
    assert run.returncode == 1, run.stderr
    lines = run.stderr.strip().splitlines()
    assert lines[:2] == ["generating the C sources and model description of the FMI 2.0 CS+ME FMU of 'unicycle'",
                         "building the binary with cmake and the C compiler (a few seconds)"]
    assert len(lines) == 3 and lines[2].startswith("error: cannot build the FMU binary: ") and run.stdout == ""
    assert list(tmp_path.iterdir()) == []
