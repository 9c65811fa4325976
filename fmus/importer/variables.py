"""The FMU's variables as the diagram sees them: each variable type's port type (:mod:`blocks.dtypes`) and its
conversion to and from C, sizes (FMI 3.0 arrays), vector ports, and the batched get/set calls of one type."""

from __future__ import annotations

import math
import re
from ctypes import POINTER, c_bool, c_double, c_float, c_int8, c_int16, c_int32, c_int64, c_size_t, c_uint, \
    c_uint8, c_uint16, c_uint32, c_uint64, cast, string_at

from .archive import FmuError

__all__ = ["FLOATS", "to_c", "port_type", "size", "number", "Group", "vector_ports", "declared_unit"]

FLOATS = {"Real", "Float64", "Float32"}
_INDEXED = re.compile(r"^(.*)\[(\d+)\]$")

#: Range of each integer type
_INT_RANGE = {"Integer": (-2**31, 2**31 - 1), "Enumeration": (-2**63, 2**63 - 1), "Int8": (-2**7, 2**7 - 1),
              "UInt8": (0, 2**8 - 1), "Int16": (-2**15, 2**15 - 1), "UInt16": (0, 2**16 - 1),
              "Int32": (-2**31, 2**31 - 1), "UInt32": (0, 2**32 - 1), "Int64": (-2**63, 2**63 - 1),
              "UInt64": (0, 2**64 - 1)}
#: The port type of each C type of the FMI functions' values (Booleans, strings and bytes by their FMI type)
_PORT_TYPES = {c_double: "float64", c_float: "float32", c_int8: "int8", c_uint8: "uint8", c_int16: "int16",
               c_uint16: "uint16", c_int32: "int32", c_uint32: "uint32", c_int64: "int64", c_uint64: "uint64"}


def port_type(vtype: str, ctype) -> str:
    """The port type (:mod:`blocks.dtypes`) of a variable of FMI type ``vtype`` whose values are ``ctype`` s."""
    if vtype == "Boolean":
        return "bool"
    return {"String": "str", "Binary": "bytes"}.get(vtype) or _PORT_TYPES[ctype]


def to_c(vtype: str):
    """How a value from the diagram becomes the variable's C value: a real as a float; an integer exactly (a
    real given to an integer is rounded; both checked against the type's range); a Boolean true where the
    value is above 0.5 (``True``, 1); text as UTF-8 (without NUL); bytes as they are."""
    if vtype in FLOATS:
        return float
    if vtype == "Boolean":
        return lambda v: 1 if v > 0.5 else 0
    if vtype == "String":
        return _text
    if vtype == "Binary":
        return _bytes
    lo, hi = _INT_RANGE[vtype]

    def integer(v):
        i = v if type(v) is int else int(v) if hasattr(v, "__index__") else _rounded(v, vtype)
        if not lo <= i <= hi:
            raise ValueError(f"{v!r} is outside the range of {vtype}, [{lo}, {hi}]")
        return i
    return integer


def _rounded(v, vtype: str) -> int:
    f = float(v)
    if not math.isfinite(f):
        raise ValueError(f"{v!r} is not a value an {vtype} can hold")
    return round(f)


def _text(v) -> bytes:
    if not isinstance(v, str):
        raise ValueError(f"{v!r} is not a string")
    if "\0" in v:
        raise ValueError(f"{v!r} holds a NUL character, which an FMI string cannot")
    return v.encode("utf-8")


def _bytes(v) -> bytes:
    if not isinstance(v, (bytes, bytearray, memoryview)):
        raise ValueError(f"{v!r} is not bytes")
    return bytes(v)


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
    """A start/min/max attribute (or a value given for one) as a number: an int for the integer types
    (exactly), a float for reals, 1.0/0.0 for Booleans; None if absent."""
    if text is None:
        return None
    if vtype == "Boolean":
        return 1.0 if str(text).strip().lower() in ("true", "1") else 0.0
    if vtype in _INT_RANGE:
        if isinstance(text, int) and not isinstance(text, bool):
            return text
        try:
            return int(str(text).strip())
        except ValueError:
            pass
    return float(text)


class _Binary:
    """The values of FMI 3.0 Binary variables: pointers and sizes (``fmi3Get/SetBinary``), indexed as bytes;
    the buffers set are kept until replaced."""

    def __init__(self, n: int):
        self.ptrs = (POINTER(c_uint8) * n)()
        self.sizes = (c_size_t * n)()
        self.keep = [None] * n

    def __setitem__(self, i, data: bytes):
        buf = (c_uint8 * max(len(data), 1)).from_buffer_copy(data.ljust(1, b"\0"))
        self.keep[i] = buf
        self.ptrs[i] = cast(buf, POINTER(c_uint8))
        self.sizes[i] = len(data)

    def __getitem__(self, index):
        if isinstance(index, slice):
            return [self[i] for i in range(*index.indices(len(self.keep)))]
        p, n = self.ptrs[index], self.sizes[index]
        return string_at(p, n) if n and p else b""


class Group:
    """Variables of one type read or written in one FMI call (ctypes buffers made once).

    ``instance``: the running :class:`~.instance.Instance`. ``entries`` map the buffer onto the
    ports: ``(port index, offset in the port, size)`` per variable. ``convert`` makes a value of the diagram
    the buffer's (:func:`to_c`); ``from_c``, where not None, makes a value read from the buffer the diagram's
    (a FMI 2.0 Boolean's int a bool, a string's bytes text; the others are read as they are).
    """

    def __init__(self, instance, vtype: str, variables, write: bool, sizes, entries=None):
        ctype, suffix = instance.types[vtype]
        self.vars = list(variables)
        self.n = sum(sizes)
        self.vr = (c_uint * len(self.vars))(*[v.valueReference for v in self.vars])
        self.name = f"fmi{instance.version}{'Set' if write else 'Get'}{suffix}"
        self.fn = instance.functions[self.name]
        if vtype == "Binary":
            self.values = _Binary(self.n)
            self.args = (self.vr, len(self.vars), self.values.sizes, self.values.ptrs, self.n)
        else:
            self.values = (ctype * self.n)()
            self.args = instance.array_arguments(self.vr, len(self.vars), self.values, self.n)
        self.convert = to_c(vtype)
        self.from_c = _decode if vtype == "String" else bool if vtype == "Boolean" and ctype is not c_bool else None
        self.entries = entries or []
        self.continuous = all(v.variability == "continuous" for v in self.vars)

    def call(self, component):
        return self.fn(component, *self.args)


def _decode(b) -> str:
    return b.decode("utf-8", "replace") if b else ""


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
