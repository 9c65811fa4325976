"""Units of the exported variables: SI base-unit exponents (for UnitDefinitions) and the unit of a derivative."""

from __future__ import annotations

import re

__all__ = ["base_units", "derivative_unit"]

_BASE_ORDER = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")
_UNIT_SYMBOLS = {
    "kg": {"kg": 1}, "m": {"m": 1}, "s": {"s": 1}, "A": {"A": 1}, "K": {"K": 1}, "mol": {"mol": 1},
    "cd": {"cd": 1}, "rad": {"rad": 1}, "N": {"kg": 1, "m": 1, "s": -2}, "J": {"kg": 1, "m": 2, "s": -2},
    "W": {"kg": 1, "m": 2, "s": -3}, "Hz": {"s": -1}, "Pa": {"kg": 1, "m": -1, "s": -2},
    "V": {"kg": 1, "m": 2, "s": -3, "A": -1},
}
_UNIT_TERM = re.compile(r"([A-Za-z]+)(-?\d+)?\Z")


def base_units(unit: str) -> dict[str, int]:
    """SI base-unit exponents of a unit string such as "N.m", "m/s2", "1/(kg.m)"."""
    text = unit.strip()
    numerator, slash, denominator = text.partition("/")
    denominator = denominator.strip()
    if denominator.startswith("(") and denominator.endswith(")"):
        denominator = denominator[1:-1]
    if "/" in denominator or (slash and not denominator) or not numerator.strip():
        raise ValueError(f"unit {unit!r} is not of the form 'a.b2/(c.d)'")
    exponents: dict[str, int] = {}
    for part, sign in ((numerator.strip(), 1), (denominator, -1)):
        if not part or part == "1":
            continue
        for term in part.split("."):
            match = _UNIT_TERM.match(term.strip())
            if not match or match.group(1) not in _UNIT_SYMBOLS:
                raise ValueError(f"unit {unit!r}: unknown unit symbol {term!r} "
                                 f"(known: {', '.join(sorted(_UNIT_SYMBOLS))})")
            power = int(match.group(2) or 1)
            for base, exponent in _UNIT_SYMBOLS[match.group(1)].items():
                exponents[base] = exponents.get(base, 0) + sign * power * exponent
    return {k: exponents[k] for k in _BASE_ORDER if exponents.get(k)}


def derivative_unit(unit: str | None) -> str:
    """Unit of d/dt of a quantity in ``unit`` (None: no unit): "m" -> "m/s", "m/s" -> "m/s2", None -> "1/s"."""
    if unit is None or unit == "1":
        return "1/s"
    numerator, slash, denominator = unit.partition("/")
    if not slash:
        return f"{unit}/s"
    match = re.fullmatch(r"s(\d*)", denominator)
    if match:
        return f"{numerator}/s{int(match.group(1) or 1) + 1}"
    inner = denominator[1:-1] if denominator.startswith("(") else denominator
    return f"{numerator}/({inner}.s)"
