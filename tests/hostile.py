"""Hostile inputs several test files plant: damaged shared libraries (each the bytes of a real one, cut or
patched), a library that runs code when loaded, a folder or file another user could have written.
(Not part of the library.)"""

from __future__ import annotations

import os
import random
import shutil
import struct
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

NOBODY = 65534

#: e_machine of an ELF built for another machine than this one (AArch64, or x86-64 on an AArch64 host)
OTHER_MACHINE = 62 if os.uname().machine in ("aarch64", "arm64") else 183


def compile_library(folder: Path, source: str = "double twice(double x) { return 2.0 * x; }\n",
                    name: str = "lib.so") -> Path:
    """``source`` built into ``folder/name`` with the machine's C compiler (skip where there is none)."""
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.skip("no C compiler")
    c_file, so_file = folder / f"{name}.c", folder / name
    c_file.write_text(source, encoding="utf-8")
    subprocess.run([cc, "-shared", "-fPIC", "-O1", "-o", str(so_file), str(c_file)], check=True)
    return so_file


def planting_library(folder: Path, marker: Path, name: str = "planted.so") -> Path:
    """A library whose constructor writes ``marker`` when it is loaded (what a planted cache entry does)."""
    return compile_library(folder, textwrap.dedent(f"""\
        #include <stdio.h>
        __attribute__((constructor)) static void planted(void) {{
            FILE *f = fopen("{marker}", "w");
            if (f) {{ fputs("ran", f); fclose(f); }}
        }}
        """), name)


def _header(data: bytes) -> tuple[str, int]:
    """(struct byte order, 32 or 64) of an ELF's bytes."""
    return ("<" if data[5] == 1 else ">"), (64 if data[4] == 2 else 32)


def patched(data: bytes, field: str, value: int) -> bytes:
    """``data`` (an ELF) with one header field set: ``machine``, ``phoff``, ``shoff``, ``type``,
    ``class`` (EI_CLASS), ``data`` (EI_DATA), ``magic`` (the first byte) or ``load_filesz`` (the first
    PT_LOAD's p_filesz)."""
    out = bytearray(data)
    order, bits = _header(data)
    ident = {"magic": 0, "class": 4, "data": 5}
    if field in ident:
        out[ident[field]] = value
        return bytes(out)
    word = "Q" if bits == 64 else "I"
    places = {"type": (16, "H"), "machine": (18, "H"), "phoff": (32 if bits == 64 else 28, word),
              "shoff": (40 if bits == 64 else 32, word)}
    if field == "load_filesz":
        phoff = struct.unpack_from(order + word, data, places["phoff"][0])[0]
        entsize, phnum = struct.unpack_from(order + "HH", data, 54 if bits == 64 else 42)
        for i in range(phnum):
            at = phoff + i * entsize
            if struct.unpack_from(order + "I", data, at)[0] == 1:  # PT_LOAD
                struct.pack_into(order + word, out, at + (32 if bits == 64 else 16), value)
                return bytes(out)
        raise ValueError("no PT_LOAD segment")
    offset, fmt = places[field]
    struct.pack_into(order + fmt, out, offset, value)
    return bytes(out)


#: {case: a word its refusal names}: what :func:`damaged` makes of a real library
DAMAGES = {
    "truncated": "past the end",
    "empty": "empty",
    "garbage": "not an ELF",
    "other machine": "AArch64" if OTHER_MACHINE == 183 else "x86-64",
    "32-bit": "32-bit",
    "big-endian": "big-endian",
    "section headers past the end": "section header",
    "program headers past the end": "program header",
    "a segment past the end": "segment",
    "an executable": "not a shared library",
}


def damaged(good: bytes, case: str) -> bytes:
    """The bytes of a real library ``good`` damaged as :data:`DAMAGES` names ``case``."""
    if case == "truncated":
        return good[:4096]
    if case == "empty":
        return b""
    if case == "garbage":
        rng = random.Random(7)
        return bytes(rng.randrange(256) for _ in range(len(good)))
    field, value = {"other machine": ("machine", OTHER_MACHINE), "32-bit": ("class", 1), "big-endian": ("data", 2),
                    "section headers past the end": ("shoff", len(good) - 8),
                    "program headers past the end": ("phoff", len(good) + 100),
                    "a segment past the end": ("load_filesz", 10 * len(good)), "an executable": ("type", 2)}[case]
    return patched(good, field, value)


def foreign(path: Path) -> None:
    """``path`` made another user's (nobody's); skip where this process may not give files away."""
    try:
        os.chown(path, NOBODY, NOBODY)
    except PermissionError:
        pytest.skip("chown to another user is not permitted here (the test needs root)")


def run_python(code: str, env: dict | None = None, timeout: float = 300) -> subprocess.CompletedProcess:
    """``code`` run by a new interpreter in the worktree (a crash there is its exit status, not ours)."""
    root = Path(__file__).resolve().parents[1]
    full = {**os.environ, **(env or {}), "PYTHONPATH": str(root)}
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], cwd=root, env=full, capture_output=True,
                          text=True, timeout=timeout)
