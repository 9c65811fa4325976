"""What every SSP file shares: the namespaces (with the prefixes real readers match literally), the
error, and the scalar names of a block's ports.

libcosim and Ecos read the XML with parsers that match ``ssd:``, ``ssc:``, ``ssv:`` and ``ssm:``
as literal prefixes, so the files written here always declare exactly those prefixes.
"""

from __future__ import annotations

from xml.etree import ElementTree as ET

from ..errors import DiagramError

__all__ = ["NS", "OSP", "SspError", "tag", "register_prefixes", "scalar_names"]

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "ssm": "http://ssp-standard.org/SSP1/SystemStructureParameterMapping",
    "ssb": "http://ssp-standard.org/SSP1/SystemStructureSignalDictionary",
}
#: the Open Simulation Platform's annotations (libcosim reads the master's step size from them)
OSP = ("com.opensimulationplatform", "http://opensimulationplatform.com/SSP/OSPAnnotations")


class SspError(DiagramError):
    """An SSP archive that cannot be written or read; the message names the block, element or file."""


def tag(prefixed: str) -> str:
    """``"ssd:System"`` -> ``"{http://...}System"``."""
    prefix, _, local = prefixed.partition(":")
    return f"{{{NS[prefix]}}}{local}"


def register_prefixes() -> None:
    """Make ElementTree write the standard prefixes (readers match them literally)."""
    for prefix, uri in NS.items():
        ET.register_namespace(prefix, uri)
    ET.register_namespace("osp", OSP[1])


def scalar_names(port_name: str, variables: list[str] | None, size: int) -> list[str]:
    """The scalar variable names behind a port: the FMU's own (``variables``), else ``p`` for a scalar
    port and ``p[1]..p[n]`` for a vector port (as the exporter and FMI 2.0 name array elements)."""
    if variables is not None:
        return list(variables)
    return [port_name] if size == 1 else [f"{port_name}[{k + 1}]" for k in range(size)]
