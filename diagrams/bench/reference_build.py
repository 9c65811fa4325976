"""The Modelica Association's Reference FMUs, built from their sources once per machine.

The sources (github.com/modelica/Reference-FMUs, kept as test data) are found at ``$REFERENCE_FMUS``,
else at ``shared/reference-fmus`` beside the checkout or beside one of its ancestors (or of the
working directory's): a clean clone may sit deeper than the one it was made from. They are built with
CMake (the ``cmake`` pip package, a test dependency, else the one on ``PATH``) for FMI 2.0 and 3.0,
only the FMU targets (``cmake --build --target <models>``: the example programs are not built), the
two versions at once (one per core).

Built FMUs are kept in ``$REFERENCE_FMUS_CACHE``, else ``~/.cache/formation-cosim/reference-fmus``,
in a folder named by a digest of the sources (every file, with its path), CMake's version, the
platform and this builder's own version: a changed source is a new folder. A build is made in a
temporary folder beside it and renamed into place whole, so a half-finished build is never taken as
done, and of two processes building at once the first to finish wins and the other takes its folder.
The cache is trusted only if the user owns it and nobody else may write to it; each folder's
``manifest.json`` (parsed, never evaluated) holds every FMU's SHA-256, checked before use: a damaged
folder is built again.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import platform
import shutil
import stat
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

__all__ = ["Unavailable", "BuildError", "Built", "find_shared", "find_sources", "find_cmake", "models", "build"]

SOURCES_ENV, CACHE_ENV = "REFERENCE_FMUS", "REFERENCE_FMUS_CACHE"
VERSIONS = ("2.0", "3.0")
_BUILDER = "1"  # this builder's own version: bump it when the build's commands change
_REPO = Path(__file__).resolve().parents[2]


class Unavailable(Exception):
    """No sources, or no CMake: the Reference FMUs cannot be built here (a reason to skip)."""


class BuildError(RuntimeError):
    """The sources are there but do not build (the message ends with CMake's last lines)."""


@dataclass(frozen=True)
class Built:
    """The built FMUs: ``fmus[(model, version)]`` (version ``"2.0"`` or ``"3.0"``), the folder that holds
    them, whether this call built them (``fresh``) and how long the build took (``seconds``, also for a
    build taken from the cache: the time it took then)."""

    fmus: dict
    folder: Path
    sources: Path
    fresh: bool
    seconds: float
    cmake: str

    def path(self, model: str, version: str) -> Path:
        return self.fmus[(model, version)]


def _looks_like_sources(path: Path) -> bool:
    return (path / "CMakeLists.txt").is_file() and any((path / m / "model.c").is_file() for m in ("Dahlquist", "Stair"))


def _cloned_from() -> list[Path]:
    """The local repository this checkout was cloned from (``url`` of ``.git/config``: a CI clone of a clone
    elsewhere), if it is a folder here; else none."""
    try:
        with open(_REPO / ".git" / "config", encoding="utf-8", errors="replace") as f:
            text = f.read(1 << 16)
    except OSError:
        return []
    match = re.search(r"^\s*url\s*=\s*(.+?)\s*$", text, re.M)
    url = match.group(1) if match else ""
    url = url[len("file://"):] if url.startswith("file://") else url
    path = Path(url)
    return [path.resolve()] if "://" not in url and path.is_absolute() and path.is_dir() else []


def find_shared(name: str, env: str, marker: str) -> Path:
    """The test-data folder ``name``: ``$env`` if set, else ``shared/<name>`` beside the checkout or one of
    its ancestors (or of the working directory's, or of the local repository it was cloned from), the first
    that holds ``marker``; or :class:`Unavailable`."""
    given = os.environ.get(env)
    if given:
        path = Path(given).expanduser()
        if not (path / marker).exists():
            raise Unavailable(f"${env} = {given!r} has no {marker}")
        return path.resolve()
    tried = []
    for start in (_REPO, Path.cwd().resolve(), *_cloned_from()):
        for folder in (start, *start.parents):
            candidate = folder / "shared" / name
            if candidate not in tried:
                tried.append(candidate)
                if (candidate / marker).exists():
                    return candidate
    raise Unavailable(f"no {name}: set ${env}, or put them at shared/{name} beside the checkout or one of its "
                      f"ancestors (tried {tried[0]} and {len(tried) - 1} more)")


def find_sources() -> Path:
    """The Reference FMUs' source folder (see the module docstring), or :class:`Unavailable`."""
    path = find_shared("reference-fmus", SOURCES_ENV, "CMakeLists.txt")
    if not _looks_like_sources(path):
        raise Unavailable(f"{path} holds no Reference FMU sources (no model folders beside CMakeLists.txt)")
    return path


def find_cmake() -> tuple[str, str]:
    """``(cmake executable, its version)``: the ``cmake`` pip package's, else the one on ``PATH``; or
    :class:`Unavailable`."""
    candidates = []
    try:
        import cmake  # the pip package: its own binary, whatever PATH says

        candidates.append(str(Path(cmake.CMAKE_BIN_DIR) / "cmake"))
    except (ImportError, AttributeError):
        pass
    found = shutil.which("cmake")
    if found:
        candidates.append(found)
    for exe in candidates:
        try:
            out = subprocess.run([exe, "--version"], capture_output=True, text=True, timeout=60)
        except (OSError, subprocess.TimeoutExpired):
            continue
        if out.returncode == 0 and out.stdout.strip():
            return exe, out.stdout.splitlines()[0].strip()
    raise Unavailable("no CMake to build the Reference FMUs: pip install cmake (a test dependency), or put cmake "
                      "on PATH")


def models(sources: Path, version: str) -> list[str]:
    """The models of FMI ``version`` in ``sources``: the folders with a ``model.c`` and an
    ``FMI<major>.xml`` (the CMake project's own list, ``MODEL_NAMES``)."""
    major = version[0]
    return sorted(p.parent.name for p in sources.glob(f"*/FMI{major}.xml") if (p.parent / "model.c").is_file())


def _digest(sources: Path, cmake_version: str) -> str:
    h = hashlib.blake2b(digest_size=12)
    for part in (_BUILDER, cmake_version, sys.platform, platform.machine()):
        h.update(part.encode() + b"\0")
    for p in sorted(q for q in sources.rglob("*") if q.is_file()):
        h.update(str(p.relative_to(sources)).encode() + b"\0")
        h.update(p.read_bytes() + b"\0")
    return h.hexdigest()


def cache_root() -> Path:
    """The cache folder (created if missing), refused unless the user owns it and no one else may write to it."""
    env = os.environ.get(CACHE_ENV)
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    root = Path(env).expanduser() if env else base / "formation-cosim" / "reference-fmus"
    root.mkdir(parents=True, exist_ok=True, mode=0o755)
    info = root.stat()
    if hasattr(os, "getuid") and info.st_uid != os.getuid():
        raise BuildError(f"the Reference FMU cache {root} belongs to another user (uid {info.st_uid}); set "
                         f"${CACHE_ENV} to a folder of your own")
    if info.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        raise BuildError(f"the Reference FMU cache {root} may be written by others (mode {stat.filemode(info.st_mode)});"
                         f" chmod go-w it, or set ${CACHE_ENV} to a folder of your own")
    return root


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _read(folder: Path, sources: Path, cmake_version: str) -> Built | None:
    """The build in ``folder`` if its manifest reads and every FMU has its recorded hash; else None."""
    try:
        manifest = json.loads((folder / "manifest.json").read_text(encoding="utf-8"))
        fmus = {}
        for rel, digest in manifest["fmus"].items():
            version, name = rel.split("/")
            path = folder / version / name
            if version not in VERSIONS or not name.endswith(".fmu") or path.parent.parent != folder:
                return None
            if not path.is_file() or _sha256(path) != digest:
                return None
            fmus[(name[:-4], version)] = path
        return Built(fmus, folder, sources, False, float(manifest["seconds"]), cmake_version)
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None


def _run(cmd: list[str], log: list[str]) -> None:
    out = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    log.append(out.stdout)
    if out.returncode != 0:
        tail = " | ".join(line.strip() for line in out.stdout.strip().splitlines()[-8:])
        raise BuildError(f"{' '.join(cmd[:2])}... failed (exit {out.returncode}): {tail}")


def _build_version(cmake: str, sources: Path, work: Path, out: Path, version: str) -> list[str]:
    """Configure and build FMI ``version``'s FMU targets in ``work``; copy the FMUs into ``out``."""
    build_dir, log = work / f"build{version[0]}", []
    names = models(sources, version)
    _run([cmake, "-S", str(sources), "-B", str(build_dir), f"-DFMI_VERSION={version[0]}"], log)
    _run([cmake, "--build", str(build_dir), "--target", *names], log)
    (out / version).mkdir(parents=True)
    for name in names:
        shutil.copyfile(build_dir / "fmus" / f"{name}.fmu", out / version / f"{name}.fmu")
    return names


def build(sources: Path | None = None, cache: Path | None = None) -> Built:
    """The Reference FMUs of ``sources`` (default :func:`find_sources`) for FMI 2.0 and 3.0, from the cache
    (default :func:`cache_root`) or built into it. :class:`Unavailable` without sources or CMake,
    :class:`BuildError` if they do not build."""
    sources = Path(sources).resolve() if sources is not None else find_sources()
    cmake, cmake_version = find_cmake()
    root = Path(cache) if cache is not None else cache_root()
    root.mkdir(parents=True, exist_ok=True)
    key = _digest(sources, cmake_version)
    target = root / key
    if target.exists():
        done = _read(target, sources, cmake_version)
        if done is not None:
            return done
        damaged = root / f"{key}.damaged-{os.getpid()}"  # moved aside whole, then removed
        try:
            os.rename(target, damaged)
        except OSError:
            pass
        shutil.rmtree(damaged, ignore_errors=True)
    work = Path(tempfile.mkdtemp(prefix=f"{key}.partial-", dir=root))
    try:
        out = work / "fmus"
        start = time.perf_counter()
        with ThreadPoolExecutor(max_workers=len(VERSIONS)) as pool:
            built = dict(zip(VERSIONS, pool.map(lambda v: _build_version(cmake, sources, work, out, v), VERSIONS)))
        seconds = time.perf_counter() - start
        manifest = {"builder": _BUILDER, "cmake": cmake_version, "sources": str(sources), "seconds": seconds,
                    "fmus": {f"{v}/{m}.fmu": _sha256(out / v / f"{m}.fmu") for v, names in built.items()
                             for m in names}}
        (out / "manifest.json").write_text(json.dumps(manifest, indent=1), encoding="utf-8")
        try:
            os.rename(out, target)  # whole or not at all
        except OSError:  # another process finished first: take its build
            done = _read(target, sources, cmake_version)
            if done is None:
                raise BuildError(f"could not put the Reference FMU build in place at {target}") from None
            return done
    finally:
        shutil.rmtree(work, ignore_errors=True)
    done = _read(target, sources, cmake_version)
    if done is None:
        raise BuildError(f"the Reference FMU build at {target} does not read back")
    return Built(done.fmus, target, sources, True, seconds, cmake_version)


if __name__ == "__main__":  # python -m diagrams.bench.reference_build: build (or find) them, say where and how long
    b = build()
    print(f"{len(b.fmus)} Reference FMUs in {b.folder} ({'built' if b.fresh else 'cached; built'} in "
          f"{b.seconds:.1f} s with {b.cmake})")
