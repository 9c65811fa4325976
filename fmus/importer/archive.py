"""An FMU file: checked, unpacked once into a folder of its own, its model description read from there.

:func:`open_fmu` reads the file once: the zip archive checked from its central directory before anything
is written and unpacked within the limits (:mod:`blocks.untrusted.archive`: names confined to the folder,
duplicate entries, links, zip bombs and lying headers refused, bytes counted as written), into a private
:class:`~blocks.untrusted.scratch.Scratch` folder that lives as long as the :class:`Unpacked` FMU (an
:class:`~.block.FmuBlock` keeps it from construction to the end of its life, across its starts) and is
removed at interpreter exit and on SIGTERM; then its model description, from that folder
(:mod:`.description`, :mod:`.aliases`). What is checked is what is then loaded: nothing reads the
``.fmu`` file again but :func:`check_binary`, for its names.

Every check names the file and says what is wrong: not a file, not a zip archive, no
``modelDescription.xml``, a malformed or oversized model description, FMI 1.0, a missing interface, no
binary for this platform (with the platforms the FMU has).
"""

from __future__ import annotations

import zipfile
from pathlib import Path

from blocks.untrusted.archive import Archive, ArchiveError
from blocks.untrusted.limits import Budget, size
from blocks.untrusted.scratch import Scratch

from .description import read_description
from .errors import FmuError

__all__ = ["FmuError", "Unpacked", "open_fmu", "check_binary", "binary_entry", "check_library_entry",
           "check_unpacked_binary"]


class Unpacked:
    """An FMU read by :func:`open_fmu`: ``path`` (the ``.fmu`` file), ``folder`` (its files, unpacked into a
    private scratch folder removed by :meth:`close`, when the object is no longer used, at exit or on
    SIGTERM), ``md`` (FMPy's model description, checked). ``keep``: an object kept alive as long as this
    one (the SSP folder the ``.fmu`` file lies in, which an export of the diagram reads again)."""

    def __init__(self, path: Path, scratch: Scratch, md, keep=None):
        self.path, self.scratch, self.md, self._keep = path, scratch, md, keep

    @property
    def folder(self) -> Path:
        return self.scratch.path

    @property
    def closed(self) -> bool:
        return self.scratch.removed

    def close(self) -> None:
        """Remove the unpacked files now."""
        self.scratch.remove()
        self._keep = None


def open_fmu(path, validate: bool = True, limits=None, keep=None) -> Unpacked:
    """The FMI 2.0 or 3.0 FMU at ``path``, read as the module docstring says, or :class:`FmuError`.

    ``validate``: check the FMU as ``fmpy.simulate_fmu(validate=True)`` does (the XML schema, variable
    names, the ModelStructure, start values, causality/variability, units); an FMU breaking a rule is
    refused with the rule named. ``False`` only reads it (tools do export FMUs that break a rule and still
    run); the checks that keep this process safe are made either way. ``limits``: what the reading may
    cost (:mod:`blocks.untrusted.limits`: a dict of limits to change, a ``Limits``, or the ``Budget`` an
    SSP shares among its FMUs).
    """
    path = Path(path)
    if not path.is_file():
        raise FmuError(f"no FMU file at {str(path)!r}")
    if not zipfile.is_zipfile(path):
        raise FmuError(f"{path.name!r} is not an FMU: it is not a zip archive")
    budget = Budget.of(limits)
    try:
        archive = Archive(path, budget)
    except ArchiveError as exc:
        raise FmuError(f"{path.name!r}: {exc}") from None
    with archive:
        if "modelDescription.xml" not in archive.files:
            names = list(archive.files)
            raise FmuError(f"{path.name!r} is not an FMU: the archive has no modelDescription.xml "
                           f"(it holds {', '.join(names[:5]) or 'nothing'}{'...' if len(names) > 5 else ''})")
        declared = archive.size_of("modelDescription.xml")
        if declared > budget.limits.xml:
            raise FmuError(f"{path.name!r}: its modelDescription.xml is {size(declared)}, more than the "
                           f"{size(budget.limits.xml)} an XML document may have ({Budget.how_to_raise('xml')})")
        scratch = Scratch(f"fmu-{path.stem}")
        try:
            try:
                archive.unpack(scratch.path)
            except ArchiveError as exc:
                raise FmuError(f"{path.name!r}: {exc}") from None
            md = read_description(scratch.path, path.name, validate, budget.limits)
        except BaseException:
            scratch.remove()
            raise
    return Unpacked(path, scratch, md, keep)


def _platform_folders(names: list[str]) -> list[str]:
    return sorted({n.split("/")[1] for n in names
                   if n.startswith("binaries/") and n.count("/") >= 2 and n.split("/")[2]})


#: FMPy's function that builds the binary of an unzipped FMU from its C sources (fmpy.util has no such function)
BUILD_HINT = "fmpy.build.build_platform_binary"


def check_binary(path: Path, md, identifier: str) -> None:
    """Raise :class:`FmuError` unless the FMU has a binary for this platform."""
    from fmpy import platform, platform_tuple, sharedLibraryExtension

    folder = platform if md.fmiVersion.startswith("2") else platform_tuple
    want = f"binaries/{folder}/{identifier}{sharedLibraryExtension}"
    with zipfile.ZipFile(path) as z:
        names = z.namelist()
    if want in names:
        check_library_entry(path, want)  # damaged, or for another machine: refused before anything dlopens it
        return
    have = _platform_folders(names)
    sources = any(n.startswith("sources/") and n.endswith(".c") for n in names)
    raise FmuError(f"{path.name!r} has no binary for this platform ({folder}: no {want}); "
                   f"it has binaries for: {', '.join(have) or 'no platform'}"
                   + (f"; it has C sources: unzip it and build one with {BUILD_HINT}(<the unzipped folder>)"
                      if sources else ""))


# -- the binary checked before any dlopen (blocks.untrusted.elf: a cut or garbage library would kill the
# -- interpreter with SIGBUS, one for another machine fail as "No such file or directory") --------------
def binary_entry(md, identifier: str) -> str:
    """The archive's name of the binary FMPy loads for this platform."""
    from fmpy import platform, platform_tuple, sharedLibraryExtension

    return f"binaries/{platform if md.fmiVersion.startswith('2') else platform_tuple}/{identifier}{sharedLibraryExtension}"


def check_library_entry(path: Path, entry: str) -> None:
    """Raise :class:`FmuError` naming the FMU and ``entry`` unless the archive's ``entry`` is a library this
    interpreter can load (its ELF headers, read from the archive without unpacking it)."""
    from blocks.untrusted.elf import host, library_problem

    if host() is None:
        return
    try:
        with zipfile.ZipFile(path) as z, z.open(entry) as member:
            problem = library_problem(member, z.getinfo(entry).file_size)
    except Exception as exc:  # noqa: BLE001 - zipfile's, zlib's and struct's errors of a damaged member
        problem = f"it cannot be read from the archive ({type(exc).__name__}: {exc})"
    if problem:
        raise FmuError(f"{path.name!r}: its binary {entry} cannot be loaded: {problem}")


def check_unpacked_binary(folder, md, identifier: str, instance_name: str) -> None:
    """Raise :class:`FmuError` naming the instance and the file unless the unpacked binary is a library this
    interpreter can load (checked again where it is loaded from: the FMU file may have changed since)."""
    from blocks.untrusted.elf import ElfError, check_library

    entry = binary_entry(md, identifier)
    try:
        check_library(Path(folder) / entry)
    except ElfError as exc:
        raise FmuError(f"FMU {instance_name!r}: its binary {entry} cannot be loaded: {exc.why}") from None
