"""A shared library checked before ``dlopen``: an ELF file this interpreter can load, whose headers and
loaded segments lie inside the file.

Why: ``dlopen`` maps the file's segments as its program headers say; a segment past the end of a cut
file is mapped all the same, and the first touch of it kills the process with SIGBUS (a fused library
cut to 4096 bytes: exit 135, every run after). A file that is not an ELF, or one for another machine,
fails with a message that names neither the cause nor, for an FMU, the FMU ("No such file or
directory" for an AArch64 library on x86-64). What is checked, reading only the headers:

* the ELF magic, the version, and the class (32/64-bit), byte order and machine (``e_machine``) of this
  interpreter (read from ``sys.executable``'s own ELF header; ``platform.machine()`` where that is no ELF);
* the type: a shared object (``ET_DYN``), which is what ``dlopen`` loads;
* the header sizes, and the program header table and the section header table inside the file (the
  extended numbering of more than 0xffff entries included);
* at least one ``PT_LOAD`` segment, and every segment's bytes in the file (``p_offset + p_filesz``).

It does not judge the code: a library that passes runs as native code, which an FMU's binary and a
fused diagram's library are by design. On a machine whose libraries are no ELF (macOS, Windows)
:func:`check_library` checks only that the file is a non-empty regular file.

Only ``struct``, ``os`` and ``sys``: the fused C backend and the FMU importer both use it.
"""

from __future__ import annotations

import os
import stat
import struct
import sys

__all__ = ["ElfError", "MACHINES", "host", "library_problem", "check_library"]

#: e_machine -> the name a message gives it
MACHINES = {2: "SPARC", 3: "x86 (i386)", 8: "MIPS", 20: "PowerPC", 21: "PowerPC64", 22: "S/390", 40: "ARM (32-bit)",
            43: "SPARC V9", 50: "IA-64", 62: "x86-64", 183: "AArch64", 243: "RISC-V", 258: "LoongArch"}
_BY_UNAME = {"x86_64": 62, "amd64": 62, "i386": 3, "i486": 3, "i586": 3, "i686": 3, "aarch64": 183, "arm64": 183,
             "armv7l": 40, "armv6l": 40, "riscv64": 243, "ppc64le": 21, "ppc64": 21, "s390x": 22, "loongarch64": 258}
_TYPES = {0: "NONE", 1: "REL (an object file)", 2: "EXEC (an executable)", 3: "DYN", 4: "CORE (a core dump)"}
_PT_LOAD = 1
_PN_XNUM = 0xFFFF


class ElfError(ValueError):
    """A file that is not a shared library this interpreter can load: ``"<path>: <why>"``; ``path`` and
    ``why`` kept apart too."""

    def __init__(self, path, why: str):
        super().__init__(f"{path}: {why}")
        self.path, self.why = path, why


def _machine_name(machine: int) -> str:
    return f"{MACHINES.get(machine, 'an unknown machine')} (e_machine {machine})"


_HOST: list = []


def host() -> tuple[int, str, int | None] | None:
    """``(bits, byte order, e_machine)`` of this interpreter (e_machine None if unknown), or None where its
    libraries are no ELF."""
    if not _HOST:
        _HOST.append(_host())
    return _HOST[0]


def _host():
    if sys.platform in ("win32", "cygwin", "darwin"):
        return None
    bits, order = struct.calcsize("P") * 8, sys.byteorder
    try:
        with open(os.path.realpath(sys.executable), "rb") as f:
            ident = f.read(20)
        if ident[:4] == b"\x7fELF" and ident[4] == (2 if bits == 64 else 1):
            return bits, order, struct.unpack_from("<H" if order == "little" else ">H", ident, 18)[0]
    except OSError:
        pass
    return bits, order, _BY_UNAME.get(os.uname().machine.lower())


def library_problem(f, size: int) -> str | None:
    """What keeps the ELF in the binary file ``f`` (seekable; ``size`` bytes long) from loading here, in
    a few words, or None if nothing does. Reads the ELF header and the program headers only."""
    if size == 0:
        return "it is empty (0 bytes)"
    f.seek(0)
    ident = f.read(64)
    if ident[:4] != b"\x7fELF":
        return f"it is not an ELF file (it starts with {bytes(ident[:4])!r})"
    want = host()
    bits = {1: 32, 2: 64}.get(ident[4])
    if bits is None:
        return f"its ELF class {ident[4]} is neither 32- nor 64-bit"
    if want is not None and bits != want[0]:
        return f"it is a {bits}-bit ELF; this interpreter is {want[0]}-bit"
    order = {1: "little", 2: "big"}.get(ident[5])
    if order is None:
        return f"its ELF byte order {ident[5]} is neither little- nor big-endian"
    if want is not None and order != want[1]:
        return f"it is a {order}-endian ELF; this machine is {want[1]}-endian"
    if ident[6] != 1:
        return f"its ELF version is {ident[6]}, not 1"
    head = 64 if bits == 64 else 52
    if size < head or len(ident) < head:
        return f"it is cut short: the ELF header needs {head} bytes, the file has {size}"
    e = "<" if order == "little" else ">"
    w = "Q" if bits == 64 else "I"
    (e_type, machine, version, _entry, phoff, shoff, _flags, ehsize, phentsize, phnum, shentsize,
     shnum, _shstrndx) = struct.unpack_from(f"{e}HHI{w}{w}{w}IHHHHHH", ident, 16)
    if want is not None and want[2] is not None and machine != want[2]:
        return f"it is built for {_machine_name(machine)}; this interpreter runs on {_machine_name(want[2])}"
    if e_type != 3:
        return f"it is not a shared library (ELF type {_TYPES.get(e_type, e_type)})"
    if version != 1:
        return f"its ELF version is {version}, not 1"
    if ehsize != head:
        return f"its ELF header size is {ehsize}, not {head}"
    ph_size, sh_size = (56, 64) if bits == 64 else (32, 40)
    if phnum == 0 or phoff == 0:
        return "it has no program headers (nothing to load)"
    if phentsize != ph_size:
        return f"its program header size is {phentsize}, not {ph_size}"
    if shoff:
        if shentsize != sh_size:
            return f"its section header size is {shentsize}, not {sh_size}"
        if shoff + sh_size > size:
            return _past("section header table", shoff + sh_size, size)
        if shnum == 0 or phnum == _PN_XNUM:  # extended numbering: the counts are in section 0
            f.seek(shoff)
            zero = f.read(sh_size)
            count, info = (struct.unpack_from(f"{e}Q", zero, 32)[0], struct.unpack_from(f"{e}I", zero, 44)[0]) \
                if bits == 64 else (struct.unpack_from(f"{e}I", zero, 20)[0], struct.unpack_from(f"{e}I", zero, 28)[0])
            shnum = count if shnum == 0 else shnum
            phnum = info if phnum == _PN_XNUM else phnum
        if shoff + shnum * sh_size > size:
            return _past(f"section header table ({shnum} entries)", shoff + shnum * sh_size, size)
    elif phnum == _PN_XNUM:
        return "it counts its program headers in a section header table it does not have"
    end = phoff + phnum * ph_size
    if end > size:
        return _past(f"program header table ({phnum} entries)", end, size)
    f.seek(phoff)
    table = f.read(phnum * ph_size)
    if len(table) != phnum * ph_size:
        return _past("program header table", end, size)
    loads = 0
    for i in range(phnum):
        if bits == 64:
            p_type, _, p_offset, _, _, p_filesz = struct.unpack_from(f"{e}IIQQQQ", table, i * ph_size)
        else:
            p_type, p_offset, _, _, p_filesz = struct.unpack_from(f"{e}IIIII", table, i * ph_size)
        loads += p_type == _PT_LOAD
        if p_filesz and p_offset + p_filesz > size:
            what = "loaded segment" if p_type == _PT_LOAD else f"segment of type {p_type:#x}"
            return _past(f"{what} {i}", p_offset + p_filesz, size)
    if not loads:
        return "it has no loadable (PT_LOAD) segment"
    return None


def _past(what: str, end: int, size: int) -> str:
    return f"it is cut short or damaged: its {what} ends at byte {end}, past the end of the file ({size} bytes)"


def check_library(path) -> None:
    """Raise :class:`ElfError` (``"<path>: <why>"``, one line) unless ``path`` is a regular file this
    interpreter can ``dlopen`` (see the module docstring); reads its headers only, never blocks on a
    FIFO or a device."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0))
    except OSError as exc:
        raise ElfError(path, f"it cannot be opened ({exc.strerror})") from None
    st = os.fstat(fd)
    if not stat.S_ISREG(st.st_mode):
        os.close(fd)
        raise ElfError(path, "it is not a regular file")
    with os.fdopen(fd, "rb", buffering=0) as f:  # unbuffered: the headers' bytes only
        if host() is None:
            problem = "it is empty (0 bytes)" if st.st_size == 0 else None
        else:
            try:
                problem = library_problem(f, st.st_size)
            except (OSError, struct.error) as exc:
                problem = f"its headers cannot be read ({exc})"
    if problem:
        raise ElfError(path, problem)
