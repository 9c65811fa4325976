"""The machine's C compiler: found once, used to build the fused code into a shared library,
cached on disk by a hash of the source and the compiler's command.

The compiler is ``$DIAGRAMS_CC`` if set, else ``$CC``, else the first of ``cc``, ``gcc``,
``clang`` on the PATH. Setting ``DIAGRAMS_CC`` to a name that is no program (for instance
``DIAGRAMS_CC=none``) simulates a machine without a compiler: the ``auto`` backend then runs
in Python and says so once. Libraries are cached in ``$DIAGRAMS_CACHE`` or
``~/.cache/formation-cosim/native`` as ``<sha256>.so``: the same equations and structure
(parameter values are run-time arguments) build once per machine.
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

from blocks.symbolic.disk_cache import cache_dir, write_atomically

__all__ = ["CompilerMissing", "BuildFailed", "find_compiler", "build_library", "FLAGS"]

#: IEEE arithmetic as Python's: no fast-math, no contraction into FMA (bit-equal results). -O1, not -O2:
#: on the long straight-line functions of a fused diagram gcc -O2 takes about 1.6x as long (formation of
#: 10 robots, 141 kB of C: 11.8 s against 7.5 s) for code no faster (the same bits either way).
FLAGS = ("-O1", "-fPIC", "-shared", "-std=c99", "-fno-fast-math", "-ffp-contract=off", "-fno-strict-aliasing")

_LOADED: dict[str, ctypes.CDLL] = {}  # by hash
_KEYS: dict[tuple, str] = {}  # (compiler command, source) -> its hash


class CompilerMissing(RuntimeError):
    """No C compiler was found."""


class BuildFailed(RuntimeError):
    """The C compiler refused the generated code."""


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
    compile time in seconds) or taken from the cache (``built`` False, the load time)."""
    start = time.perf_counter()
    cmd = find_compiler()
    key = _KEYS.get((tuple(cmd), source))  # a source seen before in this process is not hashed again
    if key is None:
        key = _KEYS[(tuple(cmd), source)] = hashlib.sha256("\0".join([*cmd, *FLAGS, source]).encode()).hexdigest()[:32]
    if key in _LOADED:
        return _LOADED[key], time.perf_counter() - start, False
    target = cache_dir() / f"{key}.so"
    built = not target.is_file()
    if built:
        with tempfile.TemporaryDirectory(prefix="fused-") as tmp:
            c_file, so_file = Path(tmp) / "fused.c", Path(tmp) / "fused.so"
            c_file.write_text(source, encoding="utf-8")
            run = subprocess.run([*cmd, *FLAGS, "-o", str(so_file), str(c_file), "-lm"],
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            if run.returncode != 0:
                tail = "\n".join(run.stdout.strip().splitlines()[-30:])
                raise BuildFailed(f"the C compiler ({cmd[0]}) refused the fused code (exit {run.returncode}):\n{tail}")
            write_atomically(target, so_file.read_bytes())  # parallel sweeps may build the same library
    lib = ctypes.CDLL(str(target))
    _LOADED[key] = lib
    return lib, time.perf_counter() - start, built
