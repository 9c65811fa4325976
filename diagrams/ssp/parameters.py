"""Parameter values in SSP files: parameter sets (``.ssv``, or inline ``ssv:ParameterSet``) written and read,
and parameter mappings (``.ssm``, or inline ``ssm:ParameterMapping``) with their linear transformations.

Values read are Python numbers (Real -> float, Integer -> int, Boolean -> bool), String stays a str and
Enumeration its item name; Binary is refused by name. A mapping entry renames ``source`` to ``target``
and, with an ``ssc:LinearTransformation``, gives ``target = factor * source + offset``; parameters no
entry names keep their own names. Boolean/Integer/Enumeration mapping transformations are refused.
"""

from __future__ import annotations

from xml.etree import ElementTree as ET

from .common import NS, SspError, number, tag, whole

__all__ = ["SSV_TYPES", "parameter_set", "read_parameter_set", "read_mapping", "apply_mapping"]

#: FMI variable types -> ssv element
SSV_TYPES = {"Real": "Real", "Float64": "Real", "Float32": "Real", "Integer": "Integer", "Int8": "Integer",
             "UInt8": "Integer", "Int16": "Integer", "UInt16": "Integer", "Int32": "Integer", "UInt32": "Integer",
             "Int64": "Integer", "UInt64": "Integer", "Enumeration": "Integer", "Boolean": "Boolean",
             "String": "String"}


def _text(kind: str, value) -> str:
    if kind == "Real":
        return repr(float(value))
    if kind == "Integer":
        return str(int(round(float(value))))
    if kind == "Boolean":
        return "true" if (value > 0.5 if isinstance(value, (int, float)) else bool(value)) else "false"
    return str(value)


def parameter_set(name: str, values: list[tuple[str, str, object, str | None]]) -> ET.Element:
    """An ``ssv:ParameterSet`` (version 1.0) of ``(variable name, FMI type, value, unit)``."""
    root = ET.Element(tag("ssv:ParameterSet"), version="1.0", name=name)
    params = ET.SubElement(root, tag("ssv:Parameters"))
    for var, fmi_type, value, unit in values:
        kind = SSV_TYPES.get(fmi_type)
        if kind is None:
            raise SspError(f"parameter {var!r} of type {fmi_type} cannot go into a parameter set")
        p = ET.SubElement(params, tag("ssv:Parameter"), name=var)
        attrs = {"value": _text(kind, value)}
        if kind == "Real" and unit:
            attrs["unit"] = unit
        ET.SubElement(p, tag(f"ssv:{kind}"), attrs)
    return root


def _value(p, where: str):
    for child in p:
        kind = child.tag.rpartition("}")[2]
        raw = child.get("value")
        what = f"{where}: parameter {p.get('name')!r}: ssv:{kind} value"
        if kind in ("Real", "Integer", "Boolean", "String", "Enumeration") and raw is None:
            raise SspError(f"{where}: parameter {p.get('name')!r}: ssv:{kind} has no value attribute")
        if kind == "Real":
            return number(raw, what)
        if kind == "Integer":
            return whole(raw, what)
        if kind == "Boolean":
            return raw.strip().lower() in ("true", "1")
        if kind in ("String", "Enumeration"):
            return raw
        if kind == "Binary":
            raise SspError(f"{where}: parameter {p.get('name')!r}: ssv:Binary values are not supported")
    raise SspError(f"{where}: parameter {p.get('name')!r} has no value element")


def read_parameter_set(root, where: str) -> dict:
    """{name: value} of an ``ssv:ParameterSet`` element (later entries of one name win)."""
    if root.tag != tag("ssv:ParameterSet"):
        raise SspError(f"{where}: expected an ssv:ParameterSet, found {root.tag}")
    return {p.get("name"): _value(p, where) for p in root.findall("ssv:Parameters/ssv:Parameter", NS)}


def read_mapping(root, where: str) -> dict[str, list[tuple[str, float, float]]]:
    """{source: [(target, factor, offset)]} of an ``ssm:ParameterMapping`` element."""
    if root.tag != tag("ssm:ParameterMapping"):
        raise SspError(f"{where}: expected an ssm:ParameterMapping, found {root.tag}")
    out: dict[str, list] = {}
    for entry in root.findall("ssm:MappingEntry", NS):
        factor, offset = 1.0, 0.0
        for child in entry:
            kind = child.tag.rpartition("}")[2]
            if kind == "LinearTransformation":
                what = f"{where}: mapping entry {entry.get('source')!r} -> {entry.get('target')!r}: ssc:LinearTransformation"
                factor = number(child.get("factor", 1.0), f"{what} factor")
                offset = number(child.get("offset", 0.0), f"{what} offset")
            elif kind != "Annotations":
                raise SspError(f"{where}: mapping entry {entry.get('source')!r} -> {entry.get('target')!r}: "
                               f"ssc:{kind} is not supported (only ssc:LinearTransformation)")
        out.setdefault(entry.get("source"), []).append((entry.get("target"), factor, offset))
    return out


def apply_mapping(values: dict, mapping: dict) -> dict:
    """``values`` renamed and transformed by ``mapping`` (from :func:`read_mapping`)."""
    out = {}
    for name, value in values.items():
        if name not in mapping:
            out[name] = value
            continue
        for target, factor, offset in mapping[name]:
            if (factor, offset) == (1.0, 0.0):
                out[target] = value
            elif isinstance(value, (str, bool)):
                raise SspError(f"parameter {name!r} = {value!r}: a linear transformation needs a number")
            else:
                out[target] = factor * value + offset
    return out
