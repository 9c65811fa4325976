"""Building an exported FMU: the platform binary (FMPy's CMake project, a C compiler) and the zip archive."""

from __future__ import annotations

import io
import os
import shutil
import subprocess
import zipfile
from pathlib import Path

__all__ = ["FMUBuildError", "fmpy_c_code_dir", "build_binary", "zip_archive"]

_ZIP_TIME = (1980, 1, 1, 0, 0, 0)


class FMUBuildError(RuntimeError):
    """The platform binary could not be built (missing tool or compiler error)."""


def fmpy_c_code_dir() -> Path:
    """FMPy's ``c-code`` folder: the standard FMI headers and the CMake project."""
    import fmpy

    return Path(fmpy.__file__).parent / "c-code"


def _find_cmake() -> str:
    found = shutil.which("cmake")
    if found:
        return found
    try:
        import cmake  # PyPI package "cmake"

        candidate = Path(cmake.CMAKE_BIN_DIR) / ("cmake.exe" if os.name == "nt" else "cmake")
        if candidate.is_file():
            return str(candidate)
    except ImportError:
        pass
    raise FMUBuildError("cannot build the FMU binary: no 'cmake' program on PATH and the PyPI package 'cmake' "
                        "is not installed; install it with `python -m pip install cmake` (or your system's "
                        "package manager), or export with binary=False for a source-only FMU")


def _check_compiler() -> None:
    compiler = os.environ.get("CC")
    if compiler and shutil.which(compiler.split()[0]):
        return
    if os.name == "nt" or any(shutil.which(name) for name in ("cc", "gcc", "clang")):
        return
    raise FMUBuildError("cannot build the FMU binary: no C compiler found (looked for $CC, cc, gcc, clang); "
                        "install one, e.g. `sudo apt-get install gcc` on Debian/Ubuntu or Xcode's command line "
                        "tools on macOS, or export with binary=False for a source-only FMU")


def _run(command: list[str], what: str, plant: str) -> None:
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if result.returncode != 0:
        tail = "\n".join(result.stdout.strip().splitlines()[-40:])
        raise FMUBuildError(f"building the FMU binary of model '{plant}' failed during {what} "
                            f"(exit code {result.returncode}): {' '.join(command)}\n{tail}")


def build_binary(stage: Path, build_dir: Path, plant_name: str) -> None:
    """Compile the sources in ``stage`` into ``stage/binaries/<platform>`` with FMPy's CMake project."""
    from fmpy.build import create_cmake_settings

    cmake = _find_cmake()
    _check_compiler()
    build_dir.mkdir(parents=True, exist_ok=True)
    options = {} if os.name == "nt" else {"CMAKE_C_STANDARD_LIBRARIES:STRING": "-lm"}
    create_cmake_settings(stage, build_dir, configuration="Release", cmake_options=options)
    source_dir = fmpy_c_code_dir().as_posix()
    _run([cmake, "-S", source_dir, "-B", build_dir.as_posix()], "CMake configuration", plant_name)
    _run([cmake, "--build", build_dir.as_posix(), "--target", "install", "--config", "Release"],
         "compilation", plant_name)
    _check_built(stage, plant_name)


def _check_built(stage: Path, plant_name: str) -> None:
    """Every file the build put in ``stage/binaries`` a library this interpreter can load (blocks.untrusted.elf:
    what the importer checks before dlopen), so that no FMU leaves with a binary a broken tool chain cut short."""
    from blocks.untrusted.elf import ElfError, check_library

    built = [p for p in sorted((stage / "binaries").rglob("*")) if p.is_file()] if (stage / "binaries").is_dir() else []
    if not built:
        raise FMUBuildError(f"building the FMU binary of model '{plant_name}' gave no file in binaries/")
    for library in built:
        try:
            check_library(library)
        except ElfError as exc:
            raise FMUBuildError(f"building the FMU binary of model '{plant_name}' gave "
                                f"{library.relative_to(stage).as_posix()}, which is not a loadable library: {exc.why}") \
                from None


def zip_archive(files: dict[str, bytes]) -> bytes:
    """The FMU archive: entries in name order, fixed dates, binaries executable (deterministic bytes)."""
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        for name in sorted(files):
            info = zipfile.ZipInfo(name, date_time=_ZIP_TIME)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = (0o755 if name.startswith("binaries/") else 0o644) << 16
            archive.writestr(info, files[name])
    return buffer.getvalue()
