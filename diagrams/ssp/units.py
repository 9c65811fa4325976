"""Units in SSP files: the ``ssc:Units`` definitions written from the FMUs' own unit definitions, and the
conversion a connection between two connectors of different units implies.

A unit is its SI base-unit exponents and ``SI value = factor * value + offset`` (FMI's and SSP's
``BaseUnit``). A connection from unit A to unit B carries ``v_B = (f_A / f_B) v_A + (o_A - o_B) / f_B``;
units of different exponents are not convertible and refused by name.
"""

from __future__ import annotations

from xml.etree import ElementTree as ET

from .common import NS, SspError, number, tag, whole

__all__ = ["EXPONENTS", "Unit", "units_of_fmu", "read_units", "write_units", "conversion"]

EXPONENTS = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")


class Unit(tuple):
    """``(exponents, factor, offset)`` of one unit."""

    @classmethod
    def make(cls, exponents, factor=1.0, offset=0.0):
        return cls((tuple(int(e) for e in exponents), float(factor), float(offset)))


def units_of_fmu(md) -> dict[str, Unit]:
    """{name: Unit} of an FMU's UnitDefinitions (FMPy's model description)."""
    out = {}
    for u in md.unitDefinitions or ():
        b = u.baseUnit
        if b is None:
            out[u.name] = Unit.make([0] * len(EXPONENTS))
        else:
            out[u.name] = Unit.make([getattr(b, e, 0) or 0 for e in EXPONENTS], b.factor or 1.0, b.offset or 0.0)
    return out


def write_units(parent: ET.Element, units: dict[str, Unit]) -> None:
    """An ``ssc:Units`` element under ``parent`` (an ``ssd:Units`` element is made by the caller)."""
    for name in sorted(units):
        exponents, factor, offset = units[name]
        u = ET.SubElement(parent, tag("ssc:Unit"), name=name)
        attrs = {e: str(x) for e, x in zip(EXPONENTS, exponents) if x}
        if factor != 1.0:
            attrs["factor"] = repr(factor)
        if offset != 0.0:
            attrs["offset"] = repr(offset)
        ET.SubElement(u, tag("ssc:BaseUnit"), attrs)


def read_units(units_element) -> dict[str, Unit]:
    """{name: Unit} of an ``ssd:Units`` (or ``ssv:Units``) element (None: no units)."""
    out = {}
    if units_element is None:
        return out
    for u in units_element.findall("ssc:Unit", NS):
        b = u.find("ssc:BaseUnit", NS)
        attrs = {} if b is None else b.attrib
        what = f"unit {u.get('name')!r}: ssc:BaseUnit"
        factor = number(attrs.get("factor", 1.0), f"{what} factor")
        if factor == 0.0:
            raise SspError(f"{what} factor=0: a unit's factor must not be zero")
        out[u.get("name")] = Unit.make([whole(attrs.get(e, 0), f"{what} {e}") for e in EXPONENTS], factor,
                                       number(attrs.get("offset", 0.0), f"{what} offset"))
    return out


def conversion(units: dict[str, Unit], start: str, end: str, where: str) -> tuple[float, float]:
    """``(k, b)`` with ``v_end = k v_start + b`` from unit ``start`` to unit ``end``; SspError naming the
    connection ``where`` if a unit is undefined or the two are of different dimensions."""
    for name in (start, end):
        if name not in units:
            raise SspError(f"{where}: unit {name!r} is not defined in the SSD's Units "
                           f"(defined: {', '.join(sorted(units)) or 'none'})")
    (ea, fa, oa), (eb, fb, ob) = units[start], units[end]
    if ea != eb:
        raise SspError(f"{where}: cannot convert {start!r} to {end!r}: different base units")
    return fa / fb, (oa - ob) / fb
