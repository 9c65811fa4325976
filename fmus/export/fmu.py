"""The exported FMU as a whole: what is exported (:func:`resolve_model`), the options checked, its files
(:func:`fmu_files`) and the archive with the platform binary (:func:`export_fmu`)."""

from __future__ import annotations

import datetime as _dt
import logging
import math
import os
import tempfile
from pathlib import Path
from typing import Any, Iterable

from blocks.symbolic import SymbolicPlant, SymbolicSystem
from blocks.symbolic.plant import is_identifier

from .build import build_binary, fmpy_c_code_dir, zip_archive
from .c_source import RUNTIME_FILES, model_sources, runtime_source
from .identity import TOKEN_PLACEHOLDER, content_token, timestamp as _timestamp
from .layout import variable_layout
from .model_description import build_description, model_description

_LOG = logging.getLogger("fmus.export")

__all__ = ["SUPPORTED_VERSIONS", "SUPPORTED_INTERFACES", "fmu_files", "export_fmu", "resolve_model", "resolve_version",
           "resolve_interfaces"]

SUPPORTED_VERSIONS = ("2.0", "3.0")
SUPPORTED_INTERFACES = ("cs", "me")
#: the standard FMI headers copied from FMPy into sources/
_HEADERS = {
    "2.0": ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h"),
    "3.0": ("fmi3Functions.h", "fmi3FunctionTypes.h", "fmi3PlatformTypes.h"),
}


def resolve_model(obj: Any, name: str | None = None) -> SymbolicSystem:
    """What an FMU is exported from, as a :class:`~blocks.symbolic.SymbolicSystem`:

    * a SymbolicSystem itself;
    * a SymbolicPlant (its parameter defaults and state starts: ``SymbolicSystem.of_plant``);
    * an object with an ``as_system(name=None)`` method (a Diagram): what it gives;
    * a block that gives its equations (``as_symbolic()``): ``SymbolicSystem.of_block``, the block's
      parameter values and initial state as the FMU's start values;
    * a registered name or ``module:function`` (:mod:`.registry`; ValueError listing the names if unknown).

    ``name`` overrides the model identifier; ValueError naming it if it is not a C identifier.
    """
    if name is not None and not is_identifier(name):
        raise ValueError(f"the FMU's model name must be a C identifier (letters, digits, _, not starting with a "
                         f"digit), got {name!r}")
    if isinstance(obj, SymbolicSystem):
        return obj if name is None or name == obj.name else obj.renamed(name)
    if isinstance(obj, SymbolicPlant):
        return SymbolicSystem.of_plant(obj, name=name)
    if isinstance(obj, str):
        from .registry import identifier, load

        return resolve_model(load(obj), name or identifier(obj))
    if callable(getattr(obj, "as_system", None)):
        system = obj.as_system(name=name)
        if not isinstance(system, SymbolicSystem):
            raise TypeError(f"{type(obj).__name__}.as_system() gave {type(system).__name__}, not a SymbolicSystem")
        return system
    if callable(getattr(obj, "as_symbolic", None)):
        return SymbolicSystem.of_block(obj, name=name)
    raise TypeError(f"cannot export {type(obj).__name__}: give a SymbolicSystem, a SymbolicPlant, a block that "
                    "gives its equations, a Diagram (as_system) or a registered name")


def resolve_version(fmi_version: str) -> str:
    """ "2.0" or "3.0" ("2" and "3" accepted); ValueError for any other."""
    version = str(fmi_version).strip()
    if version in ("2", "3"):
        version += ".0"
    if version not in SUPPORTED_VERSIONS:
        raise ValueError(f"unsupported FMI version {fmi_version!r}; supported: {', '.join(SUPPORTED_VERSIONS)}")
    return version


def resolve_interfaces(interfaces: str | Iterable[str]) -> tuple[str, ...]:
    """The interfaces of "cs,me" or ("cs", "me"), each once, in the order ("cs", "me"); ValueError if none or unknown."""
    items = interfaces.split(",") if isinstance(interfaces, str) else list(interfaces)
    chosen = []
    for item in items:
        key = str(item).strip().lower()
        if key not in SUPPORTED_INTERFACES:
            raise ValueError(f"unknown FMU interface {item!r}; use 'cs' (Co-Simulation) and/or 'me' (Model Exchange)")
        if key not in chosen:
            chosen.append(key)
    if not chosen:
        raise ValueError("no FMU interface given; use 'cs' (Co-Simulation) and/or 'me' (Model Exchange)")
    return tuple(k for k in SUPPORTED_INTERFACES if k in chosen)


#: The default experiment of a model that says none: (start, stop, step) in s.
DEFAULT_EXPERIMENT = (0.0, 10.0, 1e-2)


def _target(obj, name):
    """``(what is exported, its name)``: a registered name or ``module:function`` loaded (its identifier
    the default name), anything else as it is."""
    if isinstance(obj, str):
        from .registry import identifier, load

        return load(obj), name or identifier(obj)
    return obj, name


def _experiment(obj, start_time, stop_time, step_size, internal_step) -> tuple:
    """``(start, stop, step, internal step)``: each option given, else the target's own ``experiment``
    (``{"t0", "t_end", "dt"}``: a diagram's, what it was built and tested with; the internal step is
    its ``dt`` unless a step is given), else :data:`DEFAULT_EXPERIMENT` (the internal step the step)."""
    own = getattr(obj, "experiment", None) or {}
    t0, t_end, dt = (own.get(k, d) for k, d in zip(("t0", "t_end", "dt"), DEFAULT_EXPERIMENT))
    step = dt if step_size is None else step_size
    internal = internal_step if internal_step is not None else (own.get("dt") if step_size is None else None)
    return (t0 if start_time is None else start_time, t_end if stop_time is None else stop_time, step,
            step if internal is None else internal)


def fmu_files(obj: Any, fmi_version: str = "2.0", interfaces: str | Iterable[str] = ("cs", "me"),
              *, name: str | None = None, start_time: float | None = None, stop_time: float | None = None,
              step_size: float | None = None, tolerance: float = 1e-6, internal_step: float | None = None,
              timestamp: _dt.datetime | None = None) -> dict[str, bytes]:
    """The text files of the FMU (modelDescription.xml and sources/*) without the binary; ``obj`` and
    ``name`` as for :func:`resolve_model`; the experiment as for :func:`export_fmu`."""
    obj, name = _target(obj, name)
    start_time, stop_time, step_size, internal_step = _experiment(obj, start_time, stop_time, step_size, internal_step)
    system = resolve_model(obj, name)
    version = resolve_version(fmi_version)
    chosen = resolve_interfaces(interfaces)
    for label, value in (("start_time", start_time), ("stop_time", stop_time), ("step_size", step_size),
                         ("tolerance", tolerance)):
        if not math.isfinite(float(value)):
            raise ValueError(f"model '{system.name}': {label} must be finite, got {value!r}")
    if not stop_time > start_time or not step_size > 0 or not tolerance > 0:
        raise ValueError(f"model '{system.name}': need stop_time > start_time, step_size > 0 and tolerance > 0 "
                         f"(got {start_time}, {stop_time}, {step_size}, {tolerance})")
    internal = float(internal_step)
    if not (internal > 0 and math.isfinite(internal)):
        raise ValueError(f"model '{system.name}': internal_step must be positive and finite, got {internal_step!r}")
    has_cs, has_me = "cs" in chosen, "me" in chosen
    layout = variable_layout(system, has_cs, internal)
    experiment = (float(start_time), float(stop_time), float(step_size), float(tolerance))
    runtime_name = RUNTIME_FILES[version]
    sources = ["model.c", runtime_name]
    texts = model_sources(system, layout, has_cs, has_me)
    texts[runtime_name] = runtime_source(version)
    files = {f"sources/{name}": text.encode() for name, text in texts.items()}
    for header in _HEADERS[version]:
        files[f"sources/{header}"] = (fmpy_c_code_dir() / header).read_bytes()
    if version == "3.0":
        files["sources/buildDescription.xml"] = build_description(system, sources).encode()

    def description(token: str, stamp: str) -> bytes:
        return model_description(version, system, layout, chosen, token, stamp, experiment, sources).encode()

    files["modelDescription.xml"] = description(TOKEN_PLACEHOLDER, "1970-01-01T00:00:00Z")
    token = content_token(files)
    files = {name: data.replace(TOKEN_PLACEHOLDER.encode(), token.encode()) for name, data in files.items()}
    files["modelDescription.xml"] = description(token, _timestamp(timestamp))
    return files


def export_fmu(obj: Any, path: str | os.PathLike, fmi_version: str = "2.0",
               interfaces: str | Iterable[str] = ("cs", "me"), *, name: str | None = None, binary: bool = True,
               start_time: float | None = None, stop_time: float | None = None, step_size: float | None = None,
               tolerance: float = 1e-6, internal_step: float | None = None, timestamp: _dt.datetime | None = None,
               work_dir: str | os.PathLike | None = None) -> Path:
    """Write ``obj`` as an FMU to ``path`` and return the path.

    obj : a SymbolicSystem, a SymbolicPlant, a block that gives its equations, an object with
        ``as_system()`` (a Diagram), a registered name or ``module:function`` (:func:`resolve_model`).
    name : the model identifier (the system's name if None); a C identifier.
    fmi_version : "2.0" or "3.0".
    interfaces : "cs" (Co-Simulation) and/or "me" (Model Exchange), or "cs,me".
    binary : build the binary for this platform (needs cmake and a C compiler);
        False writes a source-only FMU.
    start_time, stop_time, step_size, tolerance : the DefaultExperiment (s); where not given, the
        target's own ``experiment`` (a diagram's ``{"t0", "t_end", "dt"}``: what it was built and
        tested with; a registered closed loop has its scenario's), else 0, 10 and 0.01 s.
    internal_step : default of the CS parameter ``rk4_step`` (s): the target's ``dt`` where it has an
        experiment and no step_size is given, else step_size.
    timestamp : generationDateAndTime (now, or $SOURCE_DATE_EPOCH, if None).
    work_dir : where to stage and build (a temporary directory if None).
    """
    obj, name = _target(obj, name)
    start_time, stop_time, step_size, internal_step = _experiment(obj, start_time, stop_time, step_size, internal_step)
    system = resolve_model(obj, name)
    path = Path(path)
    files = fmu_files(system, fmi_version, interfaces, start_time=start_time, stop_time=stop_time,
                      step_size=step_size, tolerance=tolerance, internal_step=internal_step, timestamp=timestamp)
    if not path.parent.is_dir():
        raise ValueError(f"cannot write the FMU of model '{system.name}' to {path}: "
                         f"directory {path.parent} does not exist")
    what = f"FMI {fmi_version} {'+'.join(i.upper() for i in resolve_interfaces(interfaces))} FMU of '{system.name}'"
    _LOG.info("generating the C sources and model description of the %s", what)
    if binary:
        _LOG.info("building the binary with cmake and the C compiler (a few seconds)")
        with tempfile.TemporaryDirectory(dir=work_dir, prefix=f"fmu-{system.name}-") as tmp:
            stage = Path(tmp) / "fmu"
            for name, data in files.items():
                target = stage / name
                target.parent.mkdir(parents=True, exist_ok=True)
                target.write_bytes(data)
            build_binary(stage, Path(tmp) / "build", system.name)
            for binary_path in sorted((stage / "binaries").rglob("*")):
                if binary_path.is_file():
                    files[binary_path.relative_to(stage).as_posix()] = binary_path.read_bytes()
    path.write_bytes(zip_archive(files))
    _LOG.info("wrote %s (%d files)", path, len(files))
    return path
