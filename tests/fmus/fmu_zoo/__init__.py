"""A zoo of small, independent FMUs written by hand in C from the FMI 2.0 and 3.0 standards.

They exercise what tool FMUs do and our own exporter does not: state events, time events, every variable
type, arrays, arrays sized by structural parameters (set in Configuration Mode), direct feedthrough with and
without declared dependencies, input and output derivatives, directional and adjoint derivatives (from a model's
Jacobian), a start value calculated from an input, FMU states, a failing ``doStep``, a model that
ends the simulation itself (Stair's ``t_stop``: ``terminateSimulation``; FMI 2.0 Co-Simulation: ``fmi2DoStep``
returns ``fmi2Discard`` and ``fmi2Terminated`` is true), events that need several passes of the event iteration,
step events and an end of the simulation asked for by ``CompletedIntegratorStep`` (``Steps``), and a binary
without the optional functions.  Each
model is built for FMI 2.0 and 3.0 with Model Exchange and Co-Simulation in one binary (``Failing``: Co-Simulation
only; ``NoOptional``: FMI 2.0 only; ``StateSpace``: FMI 3.0 only).  Co-Simulation integrates with classical RK4 at
the fixed internal step ``CS_STEP`` (restarted after each event), stepping exactly onto time events and locating
state events inside ``doStep``.

The models for checks of an importer, and those wrong on purpose (their XML or C says something false):

* ``InitFromInput``: der(x) = -x, y = x, with the start of x calculated from the input in Initialization Mode (x := u).
* ``Oscillator``: der(x) = v, der(v) = -k x - c v + u, y = x + d u, w = v; directional (and adjoint) derivatives.
* ``OscillatorHiddenDependency``: Oscillator whose XML says y depends on x only (its Outputs entry omits u).
* ``OscillatorWrongDerivative``: Oscillator whose XML swaps the derivative= links (der(x) claims to be that of v).
* ``OscillatorNoRestore``: Oscillator whose SetFMUstate returns OK but leaves the continuous states x, v unrestored.
* ``OscillatorWrongDirectional``: Oscillator whose Jacobian (directional, adjoint) has d der(v)/d x = +k, not -k.

``src/``: ``zoo.h`` (the interface between a model and the API), ``zoo.c`` (variable access, events, FMU
states, the CS solver), ``fmi2.c`` / ``fmi3.c`` (the API and state machine of each standard) and one C
file per model.  ``xml/``: the model descriptions, ``<Name>-<version>.xml``.

``build`` compiles with gcc directly (no CMake) and zips ``modelDescription.xml`` and
``binaries/<platform>/<modelIdentifier>.so``; only ``out_dir`` is written to.  The helpers at the end make
broken FMUs for error tests.
"""

from __future__ import annotations

import os
import subprocess
import tempfile
import zipfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from xml.etree import ElementTree

import fmpy

__all__ = ["MODELS", "FMUS", "CS_STEP", "PLATFORMS", "model_description", "build", "build_all", "corrupt_fmu",
           "fmu_without_model_description", "fmu_without_binary", "fmu_with_malformed_xml", "fmu_without_step_size"]

HERE = Path(__file__).resolve().parent
SRC = HERE / "src"
XML = HERE / "xml"
C_HEADERS = Path(fmpy.__file__).parent / "c-code"

CS_STEP = 1e-3  # the fixed internal step of every zoo FMU's Co-Simulation solver (ModelInfo.cs_step in C)

# name: (model's C file, macros, FMI versions)
MODELS = {
    "BouncingBall": ("bouncingball.c", (), ("2.0", "3.0")),
    "Stair": ("stair.c", (), ("2.0", "3.0")),
    "Feedthrough": ("feedthrough.c", (), ("2.0", "3.0")),
    "Integrator": ("integrator.c", (), ("2.0", "3.0")),
    "Failing": ("integrator.c", ("FAILING",), ("2.0", "3.0")),
    "NoOptional": ("integrator.c", ("NO_OPTIONAL",), ("2.0",)),
    "StateSpace": ("statespace.c", (), ("3.0",)),
    "Steps": ("steps.c", (), ("2.0", "3.0")),
    "InitFromInput": ("initfrominput.c", (), ("2.0", "3.0")),
    "Oscillator": ("oscillator.c", (), ("2.0", "3.0")),
    "OscillatorHiddenDependency": ("oscillator.c", (), ("2.0", "3.0")),
    "OscillatorWrongDerivative": ("oscillator.c", (), ("2.0", "3.0")),
    "OscillatorNoRestore": ("oscillator.c", ("NO_RESTORE",), ("2.0", "3.0")),
    "OscillatorWrongDirectional": ("oscillator.c", ("WRONG_DIRECTIONAL",), ("2.0", "3.0")),
}
FMUS = tuple((name, version) for name, (_, _, versions) in MODELS.items() for version in versions)

PLATFORMS = {"2.0": fmpy.platform, "3.0": fmpy.platform_tuple}  # binaries/<platform>/ as FMPy looks for it
_ZIP_TIME = (1980, 1, 1, 0, 0, 0)


def _version(fmi_version: str) -> str:
    version = str(fmi_version).strip()
    return version + ".0" if version in ("2", "3") else version


def _out(out_dir) -> Path:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    return out_dir


def model_description(name: str, fmi_version: str) -> Path:
    """The modelDescription.xml of a zoo FMU."""
    return XML / f"{name}-{_version(fmi_version)}.xml"


def build(name: str, fmi_version: str, out_dir) -> Path:
    """Compile the zoo FMU ``name`` for ``fmi_version`` ("2.0" or "3.0") into ``out_dir/<name>-<version>.fmu``."""
    version = _version(fmi_version)
    if name not in MODELS:
        raise ValueError(f"unknown zoo FMU {name!r}; known: {', '.join(MODELS)}")
    c_file, macros, versions = MODELS[name]
    if version not in versions:
        raise ValueError(f"{name} exists for FMI {', '.join(versions)}, not {fmi_version!r}")
    xml = model_description(name, version)
    root = ElementTree.parse(xml).getroot()
    token = root.get("guid" if version == "2.0" else "instantiationToken")
    identifier = next(root.iter(tag="CoSimulation")).get("modelIdentifier")
    fmu = _out(out_dir) / f"{name}-{version}.fmu"
    with tempfile.TemporaryDirectory(prefix=f".{name}-{version}-", dir=fmu.parent) as staging:
        library = Path(staging) / f"{identifier}.so"
        command = ["gcc", "-shared", "-fPIC", "-O2", "-Wall", "-fvisibility=hidden", f"-I{C_HEADERS}", f"-I{SRC}",
                   f'-DMODEL_GUID="{token}"', *(f"-D{macro}" for macro in macros),
                   *(["-DFMI3"] if version == "3.0" else []),
                   str(SRC / c_file), str(SRC / "zoo.c"), str(SRC / ("fmi2.c" if version == "2.0" else "fmi3.c")),
                   "-o", str(library), "-lm"]
        try:
            result = subprocess.run(command, capture_output=True, text=True)
        except FileNotFoundError as error:
            raise RuntimeError("building the FMU zoo needs gcc on PATH") from error
        if result.returncode != 0:
            raise RuntimeError(f"gcc failed building {name} {version}:\n{result.stderr}")
        with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as archive:
            _write(archive, "modelDescription.xml", xml.read_bytes())
            _write(archive, f"binaries/{PLATFORMS[version]}/{identifier}.so", library.read_bytes())
    return fmu


def build_all(out_dir) -> dict[tuple[str, str], Path]:
    """Build every zoo FMU into ``out_dir``: {(name, version): path}."""
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        paths = pool.map(lambda key: build(*key, out_dir), FMUS)
        return dict(zip(FMUS, paths))


def _write(archive: zipfile.ZipFile, name: str, data: bytes) -> None:
    info = zipfile.ZipInfo(name, date_time=_ZIP_TIME)
    info.compress_type = zipfile.ZIP_DEFLATED
    info.external_attr = 0o644 << 16
    archive.writestr(info, data)


def _copy(src_fmu, dst_fmu: Path, keep, replace=None) -> Path:
    """Copy the archive entries for which keep(name) holds, with replace(name, data) -> data applied."""
    with zipfile.ZipFile(src_fmu) as src, zipfile.ZipFile(dst_fmu, "w", zipfile.ZIP_DEFLATED) as dst:
        for name in src.namelist():
            if keep(name):
                data = src.read(name)
                _write(dst, name, replace(name, data) if replace else data)
    return dst_fmu


# ------------------------------------------------------------------------------------------- broken FMUs
def corrupt_fmu(out_dir) -> Path:
    """A file named .fmu that is not a zip archive."""
    path = _out(out_dir) / "Corrupt.fmu"
    path.write_bytes(b"This is not a zip archive, though it is named like an FMU.\n")
    return path


def fmu_without_model_description(out_dir) -> Path:
    """A zip archive with a binary but no modelDescription.xml."""
    path = _out(out_dir) / "NoModelDescription.fmu"
    with zipfile.ZipFile(path, "w") as archive:
        _write(archive, f"binaries/{fmpy.platform}/NoModelDescription.so", b"")
        _write(archive, "documentation/index.html", b"<html><body>no modelDescription.xml</body></html>\n")
    return path


# FMI 3.0 names the platform folders by tuples
_FMI3_PLATFORMS = {"win64": "x86_64-windows", "win32": "x86-windows", "darwin64": "x86_64-darwin",
                   "linux64": "x86_64-linux", "linux32": "x86-linux"}


def fmu_without_binary(src_fmu, out_dir, platforms=("win64", "darwin64")) -> Path:
    """A copy of ``src_fmu`` without the binary for this platform, with placeholder binaries for ``platforms``
    (so that an error can list the platforms the FMU does support); FMI 2.0 platform names are given as the
    FMI 3.0 tuples in an FMI 3.0 FMU."""
    src_fmu = Path(src_fmu)
    ours = {f"binaries/{fmpy.platform}/", f"binaries/{fmpy.platform_tuple}/"}
    path = _copy(src_fmu, _out(out_dir) / f"{src_fmu.stem}-nobinary.fmu",
                 keep=lambda name: not any(name.startswith(prefix) for prefix in ours))
    with zipfile.ZipFile(src_fmu) as src:
        root = ElementTree.fromstring(src.read("modelDescription.xml"))
    identifier = next(e.get("modelIdentifier") for e in root if e.tag in ("CoSimulation", "ModelExchange"))
    if root.get("fmiVersion", "").startswith("3"):
        platforms = [_FMI3_PLATFORMS.get(platform, platform) for platform in platforms]
    with zipfile.ZipFile(path, "a") as archive:
        for platform in platforms:
            extension = ".dylib" if "darwin" in platform else ".dll" if "win" in platform else ".so"
            _write(archive, f"binaries/{platform}/{identifier}{extension}", b"placeholder, not a library\n")
    return path


def fmu_with_malformed_xml(src_fmu, out_dir) -> Path:
    """A copy of ``src_fmu`` whose modelDescription.xml is cut off in the middle (not well-formed XML)."""
    src_fmu = Path(src_fmu)
    return _copy(src_fmu, _out(out_dir) / f"{src_fmu.stem}-malformed.fmu", keep=lambda name: True,
                 replace=lambda name, data: data[: len(data) // 2] if name == "modelDescription.xml" else data)


def fmu_without_step_size(src_fmu, out_dir) -> Path:
    """A copy of ``src_fmu`` whose DefaultExperiment gives no stepSize."""
    src_fmu = Path(src_fmu)

    def drop(name, data):
        if name != "modelDescription.xml":
            return data
        text = data.decode()
        start = text.index("<DefaultExperiment")
        end = text.index("/>", start)
        head = text[start:end]
        cut = head.index(' stepSize="')
        head = head[:cut] + head[head.index('"', cut + 11) + 1:]
        return (text[:start] + head + text[end:]).encode()
    return _copy(src_fmu, _out(out_dir) / f"{src_fmu.stem}-nostep.fmu", keep=lambda name: True, replace=drop)
