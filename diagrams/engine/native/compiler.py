"""The machine's C compiler: found once, used to build the fused code into a shared library,
cached on disk by a hash of the source and the compiler's command.

The compiler is ``$DIAGRAMS_CC`` if set, else ``$CC``, else the first of ``cc``, ``gcc``,
``clang`` on the PATH. Setting ``DIAGRAMS_CC`` to a name that is no program (for instance
``DIAGRAMS_CC=none``) simulates a machine without a compiler: the ``auto`` backend then runs
in Python and says so once. Libraries are cached in ``$DIAGRAMS_CACHE`` or
``~/.cache/formation-cosim/native`` as ``<sha256>.so``: the same equations and structure
(parameter values are run-time arguments) build once per machine.

Nothing is ``dlopen``-ed unchecked (the trust model: :mod:`blocks.symbolic.disk_cache`): a library is
built in a private temporary folder, checked to be an ELF this interpreter can load
(:mod:`blocks.untrusted.elf`), stored with its manifest (size, SHA-256) and loaded from where it was
checked. A cached library is loaded only if its bytes are those its manifest names and its headers
pass; else it is damaged (a cut or garbage file, one planted without a manifest), built again and
stored anew, said once. Where the cache folder is not the user's alone nothing is read from it or
written to it: every process builds its libraries in a private folder.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import shlex
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

from blocks.symbolic.disk_cache import cache_dir, library_damage, manifest_of, say_once, store_library
from blocks.untrusted.elf import ElfError, check_library

__all__ = ["CompilerMissing", "BuildFailed", "LoadFailed", "find_compiler", "build_library", "FLAGS"]

#: IEEE arithmetic as Python's: no fast-math, no contraction into FMA (bit-equal results). -O1, not -O2:
#: on the long straight-line functions of a fused diagram gcc -O2 takes about 1.6x as long (formation of
#: 10 robots, 141 kB of C: 11.8 s against 7.5 s) for code no faster (the same bits either way).
FLAGS = ("-O1", "-fPIC", "-shared", "-std=c99", "-fno-fast-math", "-ffp-contract=off", "-fno-strict-aliasing")

_LOADED: dict[str, ctypes.CDLL] = {}  # by hash
_KEYS: dict[tuple, str] = {}  # (compiler command, source) -> its hash


class CompilerMissing(RuntimeError):
    """No C compiler was found."""


class BuildFailed(RuntimeError):
    """The C compiler refused the generated code, or wrote no library this interpreter can load."""


class LoadFailed(RuntimeError):
    """``dlopen`` refused the built library (a symbol it needs is missing, a folder mounted noexec...)."""


def find_compiler() -> list[str]:
    """The compiler's command (a list), or CompilerMissing naming what was looked for (looked up
    once per value of ``$DIAGRAMS_CC``, ``$CC`` and ``$PATH``)."""
    env = (os.environ.get("DIAGRAMS_CC"), os.environ.get("CC"), os.environ.get("PATH"))
    found = _FOUND.get(env)
    if found is None:
        try:
            found = _FOUND[env] = _find_compiler()
        except CompilerMissing as exc:
            found = _FOUND[env] = exc
    if isinstance(found, CompilerMissing):
        raise CompilerMissing(str(found))
    return list(found)


_FOUND: dict = {}


def _find_compiler() -> list[str]:
    for var in ("DIAGRAMS_CC", "CC"):
        value = os.environ.get(var)
        if value:
            cmd = shlex.split(value)
            if not shutil.which(cmd[0]):
                raise CompilerMissing(f"${var} = {value!r} is not a program on the PATH")
            return cmd
    for name in ("cc", "gcc", "clang"):
        found = shutil.which(name)
        if found:
            return [found]
    raise CompilerMissing("no C compiler found ($DIAGRAMS_CC, $CC, cc, gcc, clang)")


def build_library(source: str) -> tuple[ctypes.CDLL, float, bool]:
    """``(library, seconds, built)``: the shared library of ``source``, built (``built`` True, the
    compile time in seconds) or taken from the cache (``built`` False, the load time). A cached library
    is checked before it is loaded (its manifest's size and hash, its ELF headers: once per process, as it
    is loaded once); a damaged one is rebuilt and stored anew, said once. BuildFailed if the compiler
    refuses the code or writes no loadable library, LoadFailed if ``dlopen`` refuses it."""
    start = time.perf_counter()
    cmd = find_compiler()
    key = _KEYS.get((tuple(cmd), source))  # a source seen before in this process is not hashed again
    if key is None:
        key = _KEYS[(tuple(cmd), source)] = hashlib.sha256("\0".join([*cmd, *FLAGS, source]).encode()).hexdigest()[:32]
    if key in _LOADED:
        return _LOADED[key], time.perf_counter() - start, False
    folder = cache_dir()  # None: not the user's alone (said once), built in a private place instead
    target = None if folder is None else folder / f"{key}.so"
    if target is not None and (target.exists() or manifest_of(target).exists()):
        damage = library_damage(target)  # its manifest's bytes, its ELF headers
        if damage is None:
            lib = _LOADED[key] = _load(target)
            return lib, time.perf_counter() - start, False
        say_once(f"the cached library {target} is damaged ({damage}): building it again")
    with tempfile.TemporaryDirectory(prefix="fused-", ignore_cleanup_errors=True) as tmp:
        so_file = _compile(cmd, source, Path(tmp))
        if target is not None:
            try:
                store_library(target, so_file.read_bytes())  # parallel sweeps may build the same library
            except OSError as exc:
                say_once(f"the cache folder {folder} cannot be written ({exc.strerror or exc}): "
                         "the library is built for this process only")
        lib = _LOADED[key] = _load(so_file)  # what was checked; the folder goes, the mapping stays
    return lib, time.perf_counter() - start, True


def _compile(cmd: list[str], source: str, tmp: Path) -> Path:
    """``source`` built in the private folder ``tmp``; the library's path, checked to be one this
    interpreter can load, or BuildFailed."""
    c_file, so_file = tmp / "fused.c", tmp / "fused.so"
    c_file.write_text(source, encoding="utf-8")
    run = subprocess.run([*cmd, *FLAGS, "-o", str(so_file), str(c_file), "-lm"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if run.returncode != 0:
        tail = "\n".join(run.stdout.strip().splitlines()[-30:])
        raise BuildFailed(f"the C compiler ({cmd[0]}) refused the fused code (exit {run.returncode}):\n{tail}")
    try:
        check_library(so_file)
    except ElfError as exc:
        raise BuildFailed(f"the C compiler ({cmd[0]}) wrote a file that is not a loadable library: {exc.why}") from None
    return so_file


def _load(path: Path) -> ctypes.CDLL:
    try:
        return ctypes.CDLL(str(path))
    except OSError as exc:
        raise LoadFailed(f"the fused library {path} could not be loaded: {exc}") from None
