"""What every SSP file shares: the namespaces (with the prefixes real readers match literally), the
error, numbers read from attributes, and the scalar names of a block's ports.

libcosim and Ecos read the XML with parsers that match ``ssd:``, ``ssc:``, ``ssv:`` and ``ssm:``
as literal prefixes, so the files written here always declare exactly those prefixes.
"""

from __future__ import annotations

import math
from xml.etree import ElementTree as ET

from blocks.untrusted.shown import shown

from ..errors import DiagramError

__all__ = ["NS", "OSP", "SspError", "tag", "register_prefixes", "scalar_names", "number", "whole"]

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


def number(text, what: str, positive: bool = False) -> float:
    """An attribute's value ``text`` as a finite float (``positive``: above 0 too), or :class:`SspError`
    naming ``what`` (the element and attribute) and the value."""
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise SspError(f"{what}={shown(text)} is not a number") from None
    if not math.isfinite(value):
        raise SspError(f"{what}={shown(text)} is not a finite number")
    if positive and not value > 0:
        raise SspError(f"{what}={shown(text)} must be > 0")
    return value


def whole(text, what: str) -> int:
    """An attribute's value ``text`` as an int, or :class:`SspError` naming ``what`` and the value."""
    try:
        return int(str(text).strip())
    except (TypeError, ValueError):
        raise SspError(f"{what}={shown(text)} is not a whole number") from None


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
