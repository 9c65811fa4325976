"""The FMU's variables as the diagram sees them: values carried as floats (converted to and from each
variable type), sizes (FMI 3.0 arrays), vector ports, and the batched get/set calls of one type."""

from __future__ import annotations

import re
from ctypes import c_uint

from .archive import FmuError

__all__ = ["FLOATS", "to_c", "size", "number", "Group", "vector_ports", "declared_unit"]

FLOATS = {"Real", "Float64", "Float32"}
_INDEXED = re.compile(r"^(.*)\[(\d+)\]$")

#: Range of each integer type (values beyond 2**53 are not exact as the diagram's floats anyway)
_INT_RANGE = {"Integer": (-2**31, 2**31 - 1), "Enumeration": (-2**63, 2**63 - 1), "Int8": (-2**7, 2**7 - 1),
              "UInt8": (0, 2**8 - 1), "Int16": (-2**15, 2**15 - 1), "UInt16": (0, 2**16 - 1),
              "Int32": (-2**31, 2**31 - 1), "UInt32": (0, 2**32 - 1), "Int64": (-2**63, 2**63 - 1),
              "UInt64": (0, 2**64 - 1)}


def to_c(vtype: str):
    """How a diagram float becomes the variable's C value (integers checked against their type's range)."""
    if vtype in FLOATS:
        return float
    if vtype == "Boolean":
        return lambda v: 1 if v > 0.5 else 0
    lo, hi = _INT_RANGE[vtype]

    def integer(v):
        i = int(round(float(v)))
        if not lo <= i <= hi:
            raise ValueError(f"{v!r} is outside the range of {vtype}, [{lo}, {hi}]")
        return i
    return integer


def size(var, structural=None) -> int:
    """Number of values of a variable: 1, or the product of its dimensions, each a fixed ``start``
    or the value of a structural parameter (``structural``: value reference -> value)."""
    n = 1
    for d in var.dimensions:
        if d.start is not None:
            n *= int(d.start)
        elif structural is not None and d.valueReference in structural:
            n *= int(structural[d.valueReference])
        else:
            raise FmuError(f"variable {var.name!r}: its dimension's structural parameter "
                           f"(value reference {d.valueReference}) has no value")
    return n


def number(text, vtype):
    """A start/min/max attribute as a float (Booleans 0.0/1.0), None if absent."""
    if text is None:
        return None
    if vtype == "Boolean":
        return 1.0 if str(text).strip().lower() in ("true", "1") else 0.0
    return float(text)


class Group:
    """Variables of one type read or written in one FMI call (ctypes buffers made once).

    ``instance``: the running :class:`~.instance.Instance`. ``entries`` map the buffer onto the
    ports: ``(port index, offset in the port, size)`` per variable.
    """

    def __init__(self, instance, vtype: str, variables, write: bool, sizes, entries=None):
        ctype, suffix = instance.types[vtype]
        self.vars = list(variables)
        self.n = sum(sizes)
        self.vr = (c_uint * len(self.vars))(*[v.valueReference for v in self.vars])
        self.values = (ctype * self.n)()
        self.name = f"fmi{instance.version}{'Set' if write else 'Get'}{suffix}"
        self.fn = instance.functions[self.name]
        self.args = instance.array_arguments(self.vr, len(self.vars), self.values, self.n)
        self.convert = to_c(vtype)
        self.entries = entries or []
        self.continuous = all(v.variability == "continuous" for v in self.vars)

    def call(self, component):
        return self.fn(component, *self.args)


def vector_ports(variables):
    """Group scalarised arrays ``a[1]``..``a[n]`` (same type, all present) into one port ``a``.

    Returns ``[(port name, [variables])]`` in the order of first appearance.
    """
    groups: dict[str, list] = {}
    for var in variables:
        m = _INDEXED.match(var.name)
        key = m.group(1) if m and not var.dimensions else var.name
        groups.setdefault(key, []).append(var)
    out = []
    for key, vs in groups.items():
        indices = [int(_INDEXED.match(v.name).group(2)) if _INDEXED.match(v.name) else None for v in vs]
        if len(vs) > 1 and indices == list(range(1, len(vs) + 1)) and len({v.type for v in vs}) == 1:
            out.append((key, vs))
        else:
            out.extend((v.name, [v]) for v in vs)
    return out


def declared_unit(var):
    """The unit of the variable's declared type, if any."""
    return var.declaredType.unit if var.declaredType is not None else None
