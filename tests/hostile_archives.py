"""Hostile zip archives for the tests, written byte by byte: what :mod:`zipfile` would refuse to write (a
header that lies about a size, a bad CRC, two entries of one name, an entry that is a symbolic link,
entries that overlap) and zip bombs that cost nothing to make (one deflate block of zeros repeated).

:func:`write_zip` writes :class:`Raw` entries as they are; :func:`stored`, :func:`deflated` and
:func:`zeros` make entries; :func:`integrator_fmu` builds the zoo's Integrator once per session (FMI 2.0 or
3.0) and :func:`entries_of` reads an FMU's entries back as :class:`Raw` ones to rewrite it.
"""

from __future__ import annotations

import stat
import tempfile
import struct
import zipfile
import zlib
from dataclasses import dataclass, replace
from pathlib import Path

import pytest

__all__ = ["Raw", "write_zip", "stored", "deflated", "zeros", "entries_of", "integrator_fmu", "replace", "symlink",
           "ssd", "ssv", "tree"]


@dataclass(frozen=True)
class Raw:
    """One entry as written: ``payload`` (the compressed bytes), and the header's claims about it."""

    name: str
    payload: bytes
    method: int = zipfile.ZIP_STORED
    crc: int = 0
    size: int = 0  # the uncompressed size the headers declare
    csize: int | None = None  # the compressed size the headers declare (default: len(payload))
    mode: int | None = 0o100644  # Unix mode in the external attributes (None: none)
    flags: int = 0x800  # UTF-8 names
    local_name: str | None = None  # the local header's name, if it differs
    at: int | None = None  # the directory points at this offset (another entry's data), no data of its own


def stored(name: str, content: bytes, **kw) -> Raw:
    return Raw(name, content, zipfile.ZIP_STORED, zlib.crc32(content), len(content), **kw)


def deflated(name: str, content: bytes, **kw) -> Raw:
    c = zlib.compressobj(9, zlib.DEFLATED, -15)
    return Raw(name, c.compress(content) + c.flush(), zipfile.ZIP_DEFLATED, zlib.crc32(content), len(content), **kw)


def zeros(name: str, n: int, exact: bool = True, **kw) -> Raw:
    """``n`` zero bytes (a multiple of 1 MiB) deflated: 1 MiB compressed once with a full flush, repeated,
    then an empty final block; about 1 KiB per MiB. ``exact``: with the right CRC (a second per GiB to
    compute; not needed where the entry is refused before it is read)."""
    block = 1 << 20
    assert n % block == 0
    c = zlib.compressobj(9, zlib.DEFLATED, -15)
    one = c.compress(bytes(block)) + c.flush(zlib.Z_FULL_FLUSH)
    end = zlib.compressobj(9, zlib.DEFLATED, -15).flush()
    crc = 0
    if exact:
        chunk = bytes(block)
        for _ in range(n // block):
            crc = zlib.crc32(chunk, crc)
    return Raw(name, one * (n // block) + end, zipfile.ZIP_DEFLATED, crc, n, **kw)


def write_zip(path, entries, comment: bytes = b"", count: int | None = None) -> Path:
    """A zip file of ``entries`` exactly as given (zip64 where a size needs it); ``count``: the number of
    entries the end record declares, if it should lie."""
    path = Path(path)
    out, directory = bytearray(), bytearray()
    for e in entries:
        name = e.name.encode("utf-8", "surrogatepass")
        local = (e.local_name if e.local_name is not None else e.name).encode("utf-8", "surrogatepass")
        csize = len(e.payload) if e.csize is None else e.csize
        big = e.size >= 0xFFFFFFFF or csize >= 0xFFFFFFFF or len(out) >= 0xFFFFFFFF
        extra = struct.pack("<HHQQ", 1, 16, e.size, csize) if big else b""
        sizes = (0xFFFFFFFF, 0xFFFFFFFF) if big else (csize, e.size)
        offset = len(out) if e.at is None else e.at
        if e.at is None:
            out += struct.pack("<4sHHHHHLLLHH", b"PK\x03\x04", 45 if big else 20, e.flags, e.method, 0, 0x21,
                               e.crc & 0xFFFFFFFF, *sizes, len(local), len(extra)) + local + extra + e.payload
        attrs = 0 if e.mode is None else (e.mode & 0xFFFF) << 16
        cd_extra = struct.pack("<HHQQQ", 1, 24, e.size, csize, offset) if big else b""
        directory += struct.pack("<4sHHHHHHLLLHHHHHLL", b"PK\x01\x02", (3 << 8) | 45, 45 if big else 20, e.flags,
                                 e.method, 0, 0x21, e.crc & 0xFFFFFFFF, *sizes, len(name), len(cd_extra), 0, 0, 0,
                                 attrs, 0xFFFFFFFF if big else offset) + name + cd_extra
    start = len(out)
    out += directory
    n = len(entries) if count is None else count
    if start >= 0xFFFFFFFF or len(entries) >= 0xFFFF:
        record_at = len(out)
        out += struct.pack("<4sQHHLLQQQQ", b"PK\x06\x06", 44, 45, 45, 0, 0, n, n,
                           len(directory), start)
        out += struct.pack("<4sLQL", b"PK\x06\x07", 0, record_at, 1)
        out += struct.pack("<4s4H2LH", b"PK\x05\x06", 0, 0, 0xFFFF, 0xFFFF, 0xFFFFFFFF, 0xFFFFFFFF, len(comment))
    else:
        out += struct.pack("<4s4H2LH", b"PK\x05\x06", 0, 0, n, n, len(directory), start, len(comment))
    path.write_bytes(bytes(out + comment))
    return path


def entries_of(fmu) -> list[Raw]:
    """The entries of an archive as stored entries (to be rewritten)."""
    with zipfile.ZipFile(fmu) as z:
        return [stored(i.filename, z.read(i)) for i in z.infolist() if not i.is_dir()]


def model_description(fmu) -> str:
    """The text of an FMU's modelDescription.xml."""
    with zipfile.ZipFile(fmu) as z:
        return z.read("modelDescription.xml").decode()


def rewritten(fmu, path, md=None, extra=()) -> Path:
    """``fmu`` written again at ``path``: its model description replaced by ``md`` (if given), ``extra``
    entries added."""
    entries = [stored("modelDescription.xml", md.encode()) if md is not None and e.name == "modelDescription.xml"
               else e for e in entries_of(fmu)]
    return write_zip(path, entries + list(extra))


_BUILT: dict = {}


def integrator_fmu(tmp_path_factory, version: str = "2.0") -> Path:
    """The zoo's Integrator FMU (x' = u, ME and CS), built once per session."""
    from tests.fmus import fmu_zoo

    if version not in _BUILT:
        _BUILT[version] = fmu_zoo.build("Integrator", version, tmp_path_factory.mktemp(f"integrator{version}"))
    return _BUILT[version]


def symlink(name: str, target: str) -> Raw:
    """An entry that unzip tools make a symbolic link to ``target``."""
    return replace(stored(name, target.encode()), mode=stat.S_IFLNK | 0o777)


SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
    xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping"
    xmlns:oms="https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd" name="tiny"
    version="1.0">
  <ssd:System name="root">
    <ssd:Elements>
      <ssd:Component name="a" type="application/x-fmu-sharedlibrary" source="{source}" implementation="CoSimulation">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="x" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>{bindings}
      </ssd:Component>
    </ssd:Elements>{annotation}
  </ssd:System>
  <ssd:DefaultExperiment startTime="{start}" stopTime="{stop}"/>
</ssd:SystemStructureDescription>
"""

SSV = """<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="p">
  <ssv:Parameters>
    <ssv:Parameter name="u"><ssv:Real value="{value}"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
"""


def ssd(source: str = "resources/integrator.fmu", binding: str | None = None, mapping: str | None = None,
        start: str = "0.0", stop: str = "1.0", step: str | None = None) -> bytes:
    """A SystemStructure.ssd of one component ``a`` (the Integrator, CS) from ``source``; ``binding``: the
    source of its ParameterBinding (and ``mapping``: of the binding's ParameterMapping); ``step``: the
    master step in OMSimulator's annotation."""
    bindings = ""
    if binding is not None:
        inner = f'<ssd:ParameterMapping source="{mapping}"/>' if mapping is not None else ""
        bindings = (f'\n        <ssd:ParameterBindings><ssd:ParameterBinding source="{binding}">{inner}'
                    "</ssd:ParameterBinding></ssd:ParameterBindings>")
    annotation = "" if step is None else (
        '\n    <ssd:Annotations><ssc:Annotation type="org.openmodelica"><oms:Annotations><oms:SimulationInformation>'
        f'<oms:FixedStepMaster description="oms-ma" stepSize="{step}"/></oms:SimulationInformation></oms:Annotations>'
        "</ssc:Annotation></ssd:Annotations>")
    return SSD.format(source=source, bindings=bindings, start=start, stop=stop, annotation=annotation).encode()


def ssv(value: float = 3.0) -> bytes:
    """A parameter set giving the Integrator's input u the start value ``value``."""
    return SSV.format(value=value).encode()


def tree(root) -> set[str]:
    """Every path under ``root`` (relative), folders and files, to compare before and after."""
    root = Path(root)
    return {str(p.relative_to(root)) for p in root.rglob("*")}


@pytest.fixture
def fmu(tmp_path_factory):
    """A small FMI 2.0 model-exchange FMU (:func:`integrator_fmu`), built once per session."""
    return integrator_fmu(tmp_path_factory)


@pytest.fixture
def tmp(tmp_path, monkeypatch):
    """A temporary folder of the test's own, where archives are unpacked: tmp_path/tmp."""
    folder = tmp_path / "tmp"
    folder.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(folder))
    return folder

