"""A zip archive from outside (an FMU, an SSP), read as hostile: checked from its central directory before
anything is written, unpacked into a folder it cannot leave, within the limits of :mod:`.limits`, and the
files its documents name resolved inside it.

What :class:`Archive` refuses, with the entry named, before one byte is written:

* a directory larger than the entries left in the budget could need (checked in the end record, before
  the directory is read), more entries than the budget has, an entry count that lies;
* names that leave the folder or mean one thing here and another elsewhere: absolute (``/x``, ``C:x``),
  with a ``..`` part, a backslash (a folder separator to Windows tools; the zip format says ``/``), a NUL,
  a name longer than :data:`LONGEST_NAME` characters or a part longer than 255 bytes;
* an archive that says two things: an entry twice holding other bytes (the same name, or names equal but
  for case or ``./``: tools disagree on which one counts), an entry that is both a file and a folder,
  entries whose data overlap (the quoted-overlap zip bomb). An entry twice with the same bytes says one
  thing (the Reference FMUs' CMake writes ``extra/`` twice): it is written once, its copy compared byte for
  byte with it (a CRC is easy to forge); a folder named twice is made once;
* a symbolic link, an encrypted entry, a compression method other than stored or deflate (the two FMI
  and SSP allow);
* declared sizes beyond the budget's bytes, or an entry more than ``ratio`` times its compressed size.

Unpacking then writes each file new (never through a link, never over a file), counting the bytes it
actually writes: an entry whose data holds more than its header says, or a total beyond the budget, is
refused while it is written (and the caller removes the folder). A damaged entry (bad CRC, truncated
data) is refused naming it.

:func:`resolve` turns a reference an archive's document makes (``resources/a.fmu``, ``file:///x.ssv``)
into the file it names inside the folder, or refuses it naming the reference, without saying whether a
file outside exists.
"""

from __future__ import annotations

import os
import stat
import struct
import zipfile
import zlib
from pathlib import Path, PurePosixPath
from urllib.parse import unquote, urlsplit

from .limits import RATIO_FLOOR, Budget, size
from .shown import one_line, shown

__all__ = ["ArchiveError", "Archive", "resolve", "LONGEST_NAME"]

#: characters of an entry's name at most
LONGEST_NAME = 1024
_CHUNK = 1 << 20
_METHODS = {zipfile.ZIP_STORED: "stored", zipfile.ZIP_DEFLATED: "deflate"}  # what FMI and SSP allow
#: bytes of the central directory allowed per entry the budget has left (a real entry takes about 100)
_DIRECTORY_PER_ENTRY = 1024


class ArchiveError(ValueError):
    """An archive refused; the message names the entry or reference and says why, in one line (the caller
    names the archive)."""


def _end_record(f) -> tuple[int, int]:
    """``(entries, directory bytes)`` of the zip's end of central directory record (zip64's where it has
    one), or :class:`ArchiveError`."""
    f.seek(0, os.SEEK_END)
    length = f.tell()
    f.seek(max(0, length - (22 + 65535)))
    tail = f.read()
    at = tail.rfind(b"PK\x05\x06")
    if at < 0 or len(tail) - at < 22:
        raise ArchiveError("it is not a zip archive (no end of central directory record)")
    _, _, _, _, entries, directory, offset, _ = struct.unpack("<4s4H2LH", tail[at:at + 22])
    if entries == 0xFFFF or directory == 0xFFFFFFFF or offset == 0xFFFFFFFF:
        locator = tail[at - 20:at] if at >= 20 else b""
        if not locator.startswith(b"PK\x06\x07"):
            raise ArchiveError("its zip64 end of central directory locator is missing")
        _, _, record_at, _ = struct.unpack("<4sLQL", locator)
        if record_at > length - 56:
            raise ArchiveError("its zip64 end of central directory record lies outside the file")
        f.seek(record_at)
        record = f.read(56)
        if len(record) < 56 or not record.startswith(b"PK\x06\x06"):
            raise ArchiveError("its zip64 end of central directory record is damaged")
        _, _, _, _, _, _, _, entries, directory, _ = struct.unpack("<4sQ2H2L4Q", record)
    return entries, directory


def _canonical(name: str) -> str:
    """The entry's name checked (the module docstring), as a relative POSIX path without ``.`` or empty
    parts; a folder entry keeps its trailing ``/``."""
    what = f"entry {shown(name)}"
    if "\x00" in name:
        raise ArchiveError(f"{what} has a NUL character in its name")
    if len(name) > LONGEST_NAME:
        raise ArchiveError(f"{what} has a name of {len(name)} characters, more than {LONGEST_NAME}")
    if "\\" in name:
        raise ArchiveError(f"{what} has a backslash in its name, a folder separator to Windows tools (the zip "
                           "format says '/'): the archive names different files to different readers")
    if name.startswith("/") or (len(name) > 1 and name[1] == ":" and name[0].isalpha()):
        raise ArchiveError(f"{what} has an absolute path: it would be written outside the archive's folder")
    parts = [p for p in name.split("/") if p not in ("", ".")]
    if ".." in parts:
        raise ArchiveError(f"{what} has a '..' in its path: it would be written outside the archive's folder")
    for part in parts:
        if len(part.encode("utf-8", "surrogatepass")) > 255:
            raise ArchiveError(f"{what} has a part of more than 255 bytes in its name")
    if not parts:
        raise ArchiveError(f"{what} names no file")
    return "/".join(parts) + ("/" if name.endswith("/") else "")


class Archive:
    """A zip archive checked from its central directory (the module docstring) against ``budget`` (a
    :class:`~.limits.Budget`, or what :meth:`Budget.of` takes). ``files``: {canonical name: ZipInfo} of
    its files, in the archive's order; ``folders``: the folder names it implies."""

    def __init__(self, path, budget=None):
        self.path = Path(path)
        self.budget = Budget.of(budget)
        try:
            self._file = open(self.path, "rb")
        except OSError as exc:
            raise ArchiveError(f"it cannot be opened ({exc.strerror})") from None
        try:
            self._check_directory()
        except BaseException:
            self.close()
            raise

    def _check_directory(self) -> None:
        budget, limits = self.budget, self.budget.limits
        entries, directory = _end_record(self._file)
        left = budget.entries_left()
        if entries > left:
            raise ArchiveError(f"it declares {entries} entries, more than the {left} left of the limit of "
                               f"{limits.entries} ({Budget.how_to_raise('entries')})")
        if directory > max(left, 1) * _DIRECTORY_PER_ENTRY + 65536:
            raise ArchiveError(f"its central directory is {size(directory)} for {entries} entries: "
                               "it hides more entries than it declares")
        try:
            self.zip = zipfile.ZipFile(self._file)
        except (zipfile.BadZipFile, zipfile.LargeZipFile, ValueError, EOFError, OSError, struct.error,
                NotImplementedError) as exc:
            raise ArchiveError(f"its zip directory is damaged ({one_line(exc)})") from None
        infos = self.zip.infolist()
        if len(infos) > left:
            raise ArchiveError(f"it has {len(infos)} entries, more than the {left} left of the limit of "
                               f"{limits.entries} ({Budget.how_to_raise('entries')})")
        self.files: dict[str, zipfile.ZipInfo] = {}
        self.folders: set[str] = set()
        self._twins: list[tuple[str, zipfile.ZipInfo]] = []  # a file again, the same by its headers
        self._case_twins: list[tuple[str, str]] = []  # two names equal but for case, the same by their headers
        seen: dict[str, tuple[str, zipfile.ZipInfo]] = {}  # case-folded name -> (canonical name, its entry)
        declared = 0
        for info in infos:
            name = _canonical(info.orig_filename)  # zipfile cuts a name at a NUL; the check sees it whole
            what = f"entry {shown(info.filename)}"
            mode = info.external_attr >> 16
            if info.create_system == 3 and stat.S_ISLNK(mode):
                raise ArchiveError(f"{what} is a symbolic link: refused (it could point anywhere)")
            folder = name.endswith("/")
            if not folder:
                self._check_file(info, what, limits)
            key = name.rstrip("/").casefold()
            if key in seen:
                first, other = seen[key]
                if folder and first.endswith("/"):
                    continue  # a folder named twice says one thing
                if not folder and not first.endswith("/") and (info.file_size, info.CRC) == (other.file_size,
                                                                                             other.CRC):
                    declared += info.file_size  # the same bytes by their headers: compared when unpacked
                    if name == first:
                        self._twins.append((name, info))
                        continue
                    self._case_twins.append((first, name))
                else:
                    again = "again" if first == name else f"as {shown(other.filename)} too"
                    raise ArchiveError(f"{what} appears {again}, holding other bytes: an archive that says two "
                                       "things (readers disagree on which one counts)")
            else:
                seen[key] = (name, info)
            if folder:
                self.folders.add(name.rstrip("/"))
                continue
            declared += info.file_size
            self.files[name] = info
        for name in list(self.files) + list(self.folders):  # every folder above a file or a folder entry
            parents = PurePosixPath(name).parents
            self.folders.update(str(p) for p in parents if str(p) != ".")
        clash = next((n for n in self.files if n.casefold() in {f.casefold() for f in self.folders}), None)
        if clash is not None:
            raise ArchiveError(f"entry {shown(clash)} is a file and a folder of other entries: an archive that "
                               "says two things")
        if declared > budget.bytes_left():
            raise ArchiveError(f"it would unpack to {size(declared)}, more than the {size(budget.bytes_left())} "
                               f"left of the limit of {size(limits.unpacked)} ({Budget.how_to_raise('unpacked')})")
        self._check_overlaps(infos)
        self.declared = declared

    @staticmethod
    def _check_file(info, what: str, limits) -> None:
        if info.flag_bits & 0x1:
            raise ArchiveError(f"{what} is encrypted")
        if info.compress_type not in _METHODS:
            raise ArchiveError(f"{what} is compressed with method {info.compress_type}; FMI and SSP archives "
                               "use stored (0) or deflate (8) only")
        if info.file_size > RATIO_FLOOR and info.file_size > limits.ratio * max(info.compress_size, 1):
            raise ArchiveError(f"{what} would unpack to {size(info.file_size)} from {size(info.compress_size)}, "
                               f"more than {limits.ratio:g} times its compressed size: a zip bomb? "
                               f"({Budget.how_to_raise('ratio')})")

    def _check_overlaps(self, infos) -> None:
        """Refuse entries whose data overlap (each entry's local header, name and data must end before the
        next entry starts; the local header's extra field is not counted, so nothing real is refused)."""
        spans = sorted((i.header_offset, i.header_offset + 30 + len(i.orig_filename.encode("utf-8", "surrogatepass"))
                        + i.compress_size, i.filename) for i in infos)
        for (start, end, name), (next_start, _, next_name) in zip(spans, spans[1:]):
            if end > next_start:
                raise ArchiveError(f"entry {shown(name)} overlaps entry {shown(next_name)}: the data of one entry "
                                   "read as several (an overlapping zip bomb)")

    def size_of(self, name: str) -> int | None:
        """The declared unpacked size of the file ``name`` (canonical), None if the archive has none."""
        info = self.files.get(name)
        return None if info is None else info.file_size

    def unpack(self, folder) -> int:
        """Write every file under ``folder`` (an empty private folder); returns the bytes written, charged to
        the budget. :class:`ArchiveError` naming the entry if one cannot be written as checked."""
        folder = Path(folder)
        budget = self.budget
        written = 0
        for name in sorted(self.folders, key=len):
            try:
                os.mkdir(folder / name, 0o700)
            except FileExistsError:
                pass
            except OSError as exc:
                raise ArchiveError(f"folder {shown(name)} cannot be made ({exc.strerror})") from None
        for name, info in self.files.items():
            left = budget.bytes_left() - written
            written += self._write(folder / name, info, left)
        for name, info in self._twins:  # written once, if it is the same bytes indeed
            with open(folder / name, "rb") as f:
                same = self._same(info, f)
            if not same:
                raise ArchiveError(f"entry {shown(info.filename)} appears again, holding other bytes (its header "
                                   "says the same size and CRC): an archive that says two things")
        for first, second in self._case_twins:
            with open(folder / second, "rb") as f:
                same = self._same(self.files[first], f)
            if not same:
                raise ArchiveError(f"entry {shown(second)} appears as {shown(first)} too, holding other bytes: an "
                                   "archive that says two things")
        budget.bytes += written
        budget.entries += len(self.zip.infolist())
        return written

    def _same(self, info: zipfile.ZipInfo, f) -> bool:
        """Whether the entry ``info`` holds the bytes of the open file ``f``."""
        try:
            with self.zip.open(info) as src:
                while True:
                    chunk = src.read(_CHUNK)
                    if chunk != f.read(len(chunk)):
                        return False
                    if not chunk:
                        return f.read(1) == b""
        except (zipfile.BadZipFile, zlib.error, EOFError, OSError, ValueError, NotImplementedError, RuntimeError,
                struct.error, MemoryError) as exc:
            raise ArchiveError(f"entry {shown(info.filename)} cannot be unpacked ({one_line(exc)})") from None

    def _write(self, target: Path, info: zipfile.ZipInfo, left: int) -> int:
        what = f"entry {shown(info.filename)}"
        flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_BINARY", 0)
        try:
            fd = os.open(target, flags, 0o600)
        except OSError as exc:
            raise ArchiveError(f"{what} cannot be written ({exc.strerror})") from None
        n = 0
        try:
            with os.fdopen(fd, "wb") as out, self.zip.open(info) as src:
                while True:
                    chunk = src.read(_CHUNK)
                    if not chunk:
                        break
                    n += len(chunk)
                    if n > info.file_size:
                        raise ArchiveError(f"{what} holds more than the {info.file_size} bytes its header says")
                    if n > left:
                        raise ArchiveError(f"unpacking {what} passes the limit of {size(self.budget.limits.unpacked)} "
                                           f"({Budget.how_to_raise('unpacked')})")
                    out.write(chunk)
        except ArchiveError:
            raise
        except (zipfile.BadZipFile, zlib.error, EOFError, OSError, ValueError, NotImplementedError, RuntimeError,
                struct.error, LookupError, MemoryError) as exc:
            raise ArchiveError(f"{what} cannot be unpacked ({one_line(exc)})") from None
        if n != info.file_size:
            raise ArchiveError(f"{what} holds {n} bytes, not the {info.file_size} its header says")
        return n

    def close(self) -> None:
        zf = getattr(self, "zip", None)
        if zf is not None:
            zf.close()
        self._file.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def resolve(root, reference: str, base=None, outside: bool = False) -> Path:
    """The file that ``reference`` (a relative path, or a ``file:`` URI) names, relative to ``base`` (a
    folder inside ``root``; default ``root``), after normalisation; :class:`ArchiveError` naming the
    reference if it names nothing, a scheme other than ``file:``, or a place outside ``root`` (also through
    a symbolic link), unless ``outside`` (the caller's explicit choice) allows the last. Whether a file
    outside exists is never looked at unless ``outside`` is true."""
    root = Path(os.path.realpath(root))
    base = root if base is None else Path(base)
    what = f"reference {shown(reference)}"
    if not isinstance(reference, str) or not reference.strip():
        raise ArchiveError(f"{what} names no file")
    if "\x00" in reference:
        raise ArchiveError(f"{what} has a NUL character")
    ref = reference.strip()
    scheme = urlsplit(ref).scheme if ":" in ref.split("/", 1)[0] else ""
    if len(scheme) == 1:  # a drive letter (C:\x), not a scheme
        scheme = ""
    if scheme:
        if scheme.lower() != "file":
            raise ArchiveError(f"{what} is a {scheme}: URI; only files of the archive (or file: URIs) are read")
        parts = urlsplit(ref)
        if parts.netloc not in ("", "localhost"):
            raise ArchiveError(f"{what} names a file on another host ({shown(parts.netloc)})")
        ref = unquote(parts.path)
        if not ref:
            raise ArchiveError(f"{what} names no file")
    candidate = Path(os.path.normpath(os.path.join(base, ref)))  # an absolute ref replaces base
    inside = os.path.commonpath([root, candidate]) == str(root)
    if inside:
        real = Path(os.path.realpath(candidate))
        inside = os.path.commonpath([root, real]) == str(root)
    if not inside and not outside:
        raise ArchiveError(f"{what} points outside the archive")
    return candidate
