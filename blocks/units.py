"""Unit strings: SI, as FMI writes them ("m", "rad/s", "N.m", "kg.m2", "m/s2").

One spelling of "no unit": ``None``. A port, a block parameter or a symbolic
variable with ``unit=None`` carries whatever it is given (a gain, a sum, a ratio)
and is written with no unit attribute in an exported model description.
"""

from __future__ import annotations

from typing import Iterable

__all__ = ["POSE", "VELOCITY", "ACCELERATION", "TORQUE", "port_unit", "element_units"]

POSE = "[m, m, rad]"          #: q = [x, y, theta]
VELOCITY = "[m/s, rad/s]"     #: U = [v, w]
ACCELERATION = "[m/s2, rad/s2]"  #: dU/dt
TORQUE = "N.m"


def port_unit(units: Iterable[str | None]) -> str | None:
    """One unit string for a vector port from its elements' units.

    ``("m", "m", "rad")`` -> ``"[m, m, rad]"``; all equal -> that unit; all ``None`` -> ``None``;
    an element without a unit among others with one is written ``1`` in the list.
    """
    units = tuple(units)
    if len(set(units)) == 1:
        return units[0]
    return "[" + ", ".join("1" if u is None else u for u in units) + "]"


def element_units(unit: str | None, n: int) -> tuple[str | None, ...]:
    """The units of a port's ``n`` elements from its unit string, :func:`port_unit`'s inverse:
    ``"[m, m, rad]"`` -> ``("m", "m", "rad")`` (``1`` in the list -> ``None``); one unit -> it ``n``
    times; ValueError if a list has another length."""
    if unit is None or not (unit.startswith("[") and unit.endswith("]")):
        return (unit,) * n
    parts = tuple(None if p.strip() == "1" else p.strip() for p in unit[1:-1].split(","))
    if len(parts) != n:
        raise ValueError(f"unit {unit!r} lists {len(parts)} units for a port of {n} elements")
    return parts
