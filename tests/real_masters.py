"""Run one Co-Simulation FMU in a master nobody here wrote, with a held input per communication step.

Every ``run_in_*`` function has the signature ``(fmu_path, inputs, outputs, step, t_end, start_values=None)``:

* ``inputs``: {input variable name: function of t}; each is sampled at the communication points
  t_k = k * step and held over [t_k, t_k+1);
* ``outputs``: the variable names to read at every communication point t_0 = 0, ..., t_N = t_end
  (``t_end`` a whole number of steps);
* ``start_values``: {variable name: value} set before initialization (a state's start, a parameter);

and returns ``(times, {name: array of N + 1 values})``. Real (Float64) variables only, for now.

The masters, and how each orders "set inputs / doStep / read outputs" (measured with the hand-written
``Feedthrough`` zoo FMU, whose ``y.real = u.real``; tests/fmus/test_real_masters.py checks it):

* :func:`run_in_fmpy`: a hand loop over FMPy's ``FMU2Slave`` / ``FMU3Slave``: start values and u(t_0) set
  before ``enterInitializationMode``; then at each t_k: set u(t_k), read the outputs, ``doStep(t_k, step)``
  (at t_N: set u(t_N), read). An output with direct feedthrough at t_k therefore sees u(t_k), as in this
  project's master (:func:`run_in_this_master`, an ``FmuBlock`` fed by held ``FromArray`` blocks).
* :func:`run_in_libcosim` (``libcosimpy``; FMI 1.0 / 2.0 only: an FMI 3.0 FMU is refused by
  ``cosim_local_slave_create`` with "Unsupported feature: Unsupported FMI version", and the test skips with
  that message): start values and u(t_0) as *initial values* (``real_initial_value``), applied in
  initialization; each u(t_k) through an override manipulator, which libcosim applies as the step
  commences, just before ``doStep(t_k, step)``; the outputs are read right after ``doStep`` (a last-value
  observer), before u(t_k+1) is set; the outputs at t_0 are the time-series observer's sample of step 0
  (taken after initialization). A feedthrough output at t_k (k >= 1) therefore sees u(t_k-1), not u(t_k).
* :func:`run_in_ecos` (``ecospy``, FMI 2.0 and 3.0; it takes a single FMU without an SSP through
  ``EcosSimulationStructure.add_model``): start values and u(t_0) as a parameter set, applied by
  ``init(parameter_set=...)`` before the FMU is initialized; each ``set_real`` is deferred to the next
  ``step()``, which applies it, calls ``doStep`` and reads the outputs (``get_real`` returns that cached read:
  right after ``set_real`` it still gives the old value). A feedthrough output at t_k (k >= 1) sees
  u(t_k-1), as in libcosim.

For outputs without direct feedthrough (the state outputs of the exported plants) all four agree to
round-off.

What the masters print, harmless: libcosim's FMI Library logs "[error] ... Start attribute is required for
this causality, variability and initial combination" (twice, at line 18 of an exported FMI 2.0 FMU's
modelDescription.xml) for the ``time`` variable, causality="independent" with no start, as FMI 2.0 requires;
Ecos's fmi4c prints "Function "fmi3GetVersion" is not provided by this FMU." and "Loading FMI version 3..."
for every FMI 3.0 FMU although the binary exports ``fmi3GetVersion`` (fmi4c's placeholder runs before the
binary's function is bound), and the run is correct. Each runner skips (``pytest.skip``) with the reason where its package cannot be imported.
"""

from __future__ import annotations

import ctypes
import glob
import math
import shutil
import sys
from pathlib import Path
from types import SimpleNamespace
from typing import Callable, Mapping, Sequence

import numpy as np
import pytest

__all__ = ["libcosim", "ecos", "real_samples", "run_in_fmpy", "run_in_libcosim", "run_in_ecos", "run_in_this_master", "RUNNERS"]

Inputs = Mapping[str, Callable[[float], float]]


def libcosim():
    """libcosimpy's classes used here (``.CosimExecution``, ``.CosimObserver``, ...), ``.last_error()`` and
    ``.get_real_samples`` (the C function), its log quieted to errors; skips if libcosimpy cannot be imported."""
    try:
        from libcosimpy import _internal
        from libcosimpy.CosimEnums import CosimVariableType
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
        from libcosimpy.CosimManipulator import CosimManipulator
        from libcosimpy.CosimObserver import CosimObserver
        from libcosimpy.CosimSlave import CosimLocalSlave
    except Exception as exc:  # noqa: BLE001 - any import failure is a reason to skip
        pytest.skip(f"libcosimpy cannot be imported: {exc}")
    log_output_level(CosimLogLevel.ERROR)
    return SimpleNamespace(CosimExecution=CosimExecution, CosimObserver=CosimObserver, CosimManipulator=CosimManipulator,
                CosimLocalSlave=CosimLocalSlave, CosimVariableType=CosimVariableType,
                last_error=_internal.get_last_error_message, get_real_samples=_real_samples_function(_internal))


def _real_samples_function(internal):
    """``cosim_observer_slave_get_real_samples`` with its C signature (observer, slave, reference, from step,
    count, values, step numbers, time points) -> number of samples read."""
    fn = internal.libcosimc().cosim_observer_slave_get_real_samples
    fn.restype = ctypes.c_int64
    fn.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_uint32, ctypes.c_int64, ctypes.c_size_t,
                   ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_int64), ctypes.POINTER(ctypes.c_int64)]
    return fn


def ecos():
    """The ecospy module (after loading the tbb package's ``libtbb.so.12`` with RTLD_GLOBAL, which Ecos links
    against and cannot find through LD_LIBRARY_PATH set after start-up); skips if it cannot be imported."""
    try:
        for lib in glob.glob(f"{sys.prefix}/lib/libtbb.so.12"):
            ctypes.CDLL(lib, mode=ctypes.RTLD_GLOBAL)
        import ecospy
    except Exception as exc:  # noqa: BLE001
        pytest.skip(f"ecospy cannot be imported: {exc}")
    return ecospy


def _grid(step: float, t_end: float) -> np.ndarray:
    n = round(t_end / step)
    if not (step > 0 and n >= 1 and math.isclose(n * step, t_end, rel_tol=1e-12)):
        raise ValueError(f"t_end = {t_end} must be a positive whole number of steps of {step}")
    return np.arange(n + 1) * step


def _check_names(what: str, fmu_path, known: Sequence[str], names) -> None:
    missing = [n for n in names if n not in known]
    if missing:
        raise ValueError(f"{Path(fmu_path).name}: no variable {', '.join(map(repr, missing))} "
                         f"(asked for as {what})")


def _initial(inputs: Inputs, start_values: Mapping[str, float] | None) -> dict[str, float]:
    """What each master sets before initialization: the start values and the inputs at t = 0."""
    return {**{n: float(v) for n, v in (start_values or {}).items()}, **{n: float(f(0.0)) for n, f in inputs.items()}}


def run_in_fmpy(fmu_path, inputs: Inputs, outputs: Sequence[str], step: float, t_end: float,
                start_values: Mapping[str, float] | None = None):
    """FMPy's FMU2Slave / FMU3Slave in a hand loop (see the module docstring for the order)."""
    fmpy = pytest.importorskip("fmpy")
    from fmpy.fmi2 import FMU2Slave
    from fmpy.fmi3 import FMU3Slave

    times = _grid(step, t_end)
    md = fmpy.read_model_description(str(fmu_path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    _check_names("inputs", fmu_path, vr, inputs)
    _check_names("outputs", fmu_path, vr, outputs)
    _check_names("start values", fmu_path, vr, start_values or {})
    v3 = md.fmiVersion.startswith("3")
    unzipped = fmpy.extract(str(fmu_path))
    cls = FMU3Slave if v3 else FMU2Slave
    fmu = cls(guid=md.instantiationToken if v3 else md.guid, unzipDirectory=unzipped,
              modelIdentifier=md.coSimulation.modelIdentifier, instanceName="fmu")
    set_ = fmu.setFloat64 if v3 else fmu.setReal
    get = fmu.getFloat64 if v3 else fmu.getReal
    in_names, in_refs, out_refs = list(inputs), [vr[n] for n in inputs], [vr[n] for n in outputs]
    got = np.empty((len(times), len(outputs)))
    try:
        fmu.instantiate()
        first = _initial(inputs, start_values)
        if first:
            set_([vr[n] for n in first], list(first.values()))
        if v3:
            fmu.enterInitializationMode(startTime=0.0, stopTime=float(times[-1]))
        else:
            fmu.setupExperiment(startTime=0.0, stopTime=float(times[-1]))
            fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        for k, t in enumerate(times):
            if in_refs:
                set_(in_refs, [float(inputs[n](t)) for n in in_names])
            got[k] = get(out_refs)
            if k < len(times) - 1:
                fmu.doStep(float(t), float(times[k + 1] - t))
        fmu.terminate()
    finally:
        fmu.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)
    return times, {n: got[:, i] for i, n in enumerate(outputs)}


def run_in_libcosim(fmu_path, inputs: Inputs, outputs: Sequence[str], step: float, t_end: float,
                    start_values: Mapping[str, float] | None = None):
    """libcosim's fixed-step execution of the FMU alone (see the module docstring for the order); skips with
    libcosim's own reason for an FMU it does not load (FMI 3.0)."""
    lc = libcosim()
    times = _grid(step, t_end)
    step_ns = round(step * 1e9)
    if not math.isclose(step_ns, step * 1e9, rel_tol=1e-12):
        raise ValueError(f"libcosim steps in whole nanoseconds; step = {step} s is not one")
    slave = lc.CosimLocalSlave(fmu_path=str(fmu_path), instance_name="fmu")
    if not slave.ptr():
        message = lc.last_error()
        if "Unsupported" in message:
            pytest.skip(f"libcosim does not load {Path(fmu_path).name}: {message}")
        raise RuntimeError(f"libcosim cannot load {Path(fmu_path).name}: {message}")
    ex = lc.CosimExecution.from_step_size(step_ns)
    index = ex.add_local_slave(slave)
    vr = {v.name.decode(): v.reference for v in ex.slave_variables(index)}
    _check_names("inputs", fmu_path, vr, inputs)
    _check_names("outputs", fmu_path, vr, outputs)
    _check_names("start values", fmu_path, vr, start_values or {})
    for name, value in _initial(inputs, start_values).items():
        assert ex.real_initial_value(index, vr[name], value), (name, lc.last_error())
    override = lc.CosimManipulator.create_override()
    ex.add_manipulator(override)
    series = lc.CosimObserver.create_time_series(buffer_size=len(times) + 1)
    ex.add_observer(series)
    in_names, in_refs, out_refs = list(inputs), [vr[n] for n in inputs], [vr[n] for n in outputs]
    for ref in out_refs:
        series.start_time_series(index, ref, lc.CosimVariableType.REAL)
    for t in times[:-1]:
        if in_refs:
            assert override.slave_real_values(index, in_refs, [float(inputs[n](t)) for n in in_names])
        if not ex.step():
            raise RuntimeError(f"libcosim: the step at t = {t} failed: {lc.last_error()}")
    got = {}
    for name, ref in zip(outputs, out_refs):
        steps, stamps, values = real_samples(lc, series, index, ref, len(times))
        assert steps.tolist() == list(range(len(times))), steps
        assert np.array_equal(stamps, np.arange(len(times)) * step_ns), stamps
        got[name] = values
    now = ex.status().current_time
    assert now == step_ns * (len(times) - 1), now
    return times, got


def real_samples(lc, series, index: int, ref: int, count: int):
    """(step numbers, time stamps in ns, values) of a libcosim time-series observer's first ``count`` samples of
    one Real variable (``lc``: what :func:`libcosim` returns).

    libcosimpy's own ``time_series_real_samples`` trims its arrays by counting the step numbers equal to 0, so it
    drops one sample (the last) whenever the series starts at step 0; this reads the C function directly and
    trusts the count it returns."""
    values, steps, stamps = (ctypes.c_double * count)(), (ctypes.c_int64 * count)(), (ctypes.c_int64 * count)()
    n = lc.get_real_samples(series.ptr(), index, ref, 0, count, values, steps, stamps)
    if n != count:
        raise RuntimeError(f"libcosim's time series gave {n} samples of {count}: {lc.last_error()}")
    return np.array(steps[:]), np.array(stamps[:]), np.array(values[:])


def run_in_ecos(fmu_path, inputs: Inputs, outputs: Sequence[str], step: float, t_end: float,
                start_values: Mapping[str, float] | None = None):
    """Ecos running the FMU alone (an ``EcosSimulationStructure`` with one model; see the module docstring)."""
    ep = ecos()
    times = _grid(step, t_end)
    md_names = _variable_names(fmu_path)
    _check_names("inputs", fmu_path, md_names, inputs)
    _check_names("outputs", fmu_path, md_names, outputs)
    _check_names("start values", fmu_path, md_names, start_values or {})
    structure = ep.EcosSimulationStructure()
    structure.add_model("fmu", str(fmu_path))
    first = _initial(inputs, start_values)
    if first:
        assert structure.add_parameter_set("initial", {f"fmu::{n}": v for n, v in first.items()})
    sim = ep.EcosSimulation(structure=structure, step_size=step)
    got = np.empty((len(times), len(outputs)))
    try:
        if not sim.init(parameter_set="initial" if first else None):
            raise RuntimeError(f"Ecos cannot initialize {Path(fmu_path).name}: {ep.EcosLib.get_last_error()}")
        got[0] = [sim.get_real(f"fmu::{n}") for n in outputs]
        for k, t in enumerate(times[:-1]):
            for name, f in inputs.items():
                sim.set_real(f"fmu::{name}", float(f(t)))
            now = sim.step()
            assert math.isclose(now, times[k + 1], rel_tol=1e-12, abs_tol=1e-12), (now, times[k + 1])
            got[k + 1] = [sim.get_real(f"fmu::{n}") for n in outputs]
        sim.terminate()
    finally:
        sim.free()
        structure.free()
    return times, {n: got[:, i] for i, n in enumerate(outputs)}


def run_in_this_master(fmu_path, inputs: Inputs, outputs: Sequence[str], step: float, t_end: float,
                       start_values: Mapping[str, float] | None = None):
    """This project's master: ``FmuBlock(fmu_path, interface="cs", step_size=step, start=start_values)`` (the
    communication step the others use, not the FMU's default step; its ports named as the
    FMU's variables) fed by one ``FromArray(..., interpolation="hold", sample_time=step)`` per input (the inputs
    not in ``inputs`` held at their start values by ``Constant`` blocks), run by ``diagrams.simulate`` with
    ``dt = step``."""
    from blocks import Constant, FromArray
    from diagrams import Diagram, simulate
    from fmus import FmuBlock

    times = _grid(step, t_end)
    block = FmuBlock(fmu_path, interface="cs", step_size=step, start=dict(start_values or {}))
    d = Diagram("real_masters")
    d.add("fmu", block)
    for i, (name, f) in enumerate(inputs.items()):
        d.add(f"u{i}", FromArray(times, [float(f(t)) for t in times], interpolation="hold", sample_time=step))
        d.connect(f"u{i}.y", f"fmu.{name}")
    for i, port in enumerate(p for p in block.inputs if p.name not in inputs):  # held at its start, as elsewhere
        d.add(f"start{i}", Constant(_start_vector(block.by_name[port.name].start, port.size)))
        d.connect(f"start{i}.y", f"fmu.{port.name}", check_units=False)
    res = simulate(d, float(times[-1]), step)
    assert np.allclose(res.time, times, rtol=0, atol=1e-12), res.time
    return times, {n: np.asarray(res[f"fmu.{n}"])[:, 0] for n in outputs}


def _start_vector(start, size: int) -> list[float]:
    """A start attribute ("0.5", "true", "0 0 0" or None) as ``size`` floats."""
    words = str(start if start is not None else 0).replace(",", " ").split()
    values = [float(w == "true") if w in ("true", "false") else float(w) for w in words]
    return values * size if len(values) == 1 else values


def _variable_names(fmu_path) -> list[str]:
    from fmpy import read_model_description

    return [v.name for v in read_model_description(str(fmu_path)).modelVariables]


#: {master name: runner}, for tests that parametrize over the masters
RUNNERS = {"fmpy": run_in_fmpy, "libcosim": run_in_libcosim, "ecos": run_in_ecos, "this": run_in_this_master}
