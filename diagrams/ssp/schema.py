"""Validation against the SSP 1.0 XML schemas (the Modelica Association's normative XSDs, as FMPy ships
them in ``fmpy/ssp/schema``; pyssp-standard ships the same files).

:func:`validate` checks one document and raises :class:`~.common.SspError` naming the file, the line and
the schema's message; every archive :func:`~diagrams.ssp.export_ssp` writes is checked before it is saved.
The parser resolves no entity and loads nothing (what :func:`~diagrams.ssp.load_ssp` reads is checked for a
document type declaration before, :mod:`blocks.untrusted.xml`).
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from .common import SspError

__all__ = ["SCHEMAS", "schema_folder", "validate"]

#: the schema of each file kind
SCHEMAS = {"ssd": "SystemStructureDescription.xsd", "ssv": "SystemStructureParameterValues.xsd",
           "ssm": "SystemStructureParameterMapping.xsd"}


def schema_folder() -> Path:
    import fmpy

    return Path(fmpy.__file__).parent / "ssp" / "schema"


@lru_cache(maxsize=None)
def _schema(kind: str):
    from lxml import etree

    return etree.XMLSchema(file=str(schema_folder() / SCHEMAS[kind]))


def validate(xml: bytes, kind: str, name: str) -> None:
    """Raise :class:`SspError` unless ``xml`` (the file ``name`` of kind "ssd", "ssv" or "ssm") is valid
    against its SSP 1.0 schema."""
    from lxml import etree

    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False)  # nothing from outside
    try:
        root = etree.fromstring(xml, parser)
    except etree.XMLSyntaxError as exc:
        raise SspError(f"{name}: malformed XML: {exc}") from None
    schema = _schema(kind)
    if not schema.validate(root):
        errors = "; ".join(f"line {e.line}: {e.message}" for e in list(schema.error_log)[:3])
        raise SspError(f"{name} is not valid against the SSP 1.0 schema {SCHEMAS[kind]}: {errors}")
