"""What a port carries (``Port.dtype``): the value types of the FMI standard, by numpy's names.

=========================  ======================  ==============================  =====================
``dtype``                  a value in the diagram  FMI variable types              in a Result (numpy)
=========================  ======================  ==============================  =====================
``"float64"`` (default)    ``float``               Real, Float64                   float64
``"float32"``              ``float`` (exact)       Float32                         float64 (exact)
``"int8"`` .. ``"int64"``  ``int``                 Int8..Int64, Integer, Enum.     int64
``"uint8"`` .. ``"uint64"``  ``int``               UInt8..UInt64                   uint64
``"bool"``                 ``bool``                Boolean                         bool
``"str"``                  ``str``                 String                          object
``"bytes"``                ``bytes``               Binary                          object
=========================  ======================  ==============================  =====================

A value keeps its type from the block that writes it to the block that reads it: an Int64 of
2**63 - 1 arrives as that ``int``, never through a float. Numbers of any of these types may be wired to
one another (the reading block converts: an FMU rounds a real given to an integer input and refuses one
outside the integer type's range); text goes only to text, bytes only to bytes (:func:`compatible`,
checked by ``Diagram.connect``). The C backend fuses float blocks only; an integer or Boolean signal
that a fused block reads becomes a C ``double`` there (exact to 2**53).
"""

from __future__ import annotations

import numpy as np

__all__ = ["PORT_TYPES", "port_type", "kind", "compatible", "result_dtype", "is_float", "zero", "typed_table"]

_INTS = ("int8", "int16", "int32", "int64", "uint8", "uint16", "uint32", "uint64")
PORT_TYPES = ("float64", "float32", *_INTS, "bool", "str", "bytes")
_ALIASES = {float: "float64", int: "int64", bool: "bool", str: "str", bytes: "bytes", "float": "float64",
            "int": "int64", "double": "float64", "string": "str", "binary": "bytes", "boolean": "bool"}


def port_type(dtype) -> str:
    """``dtype`` as one of :data:`PORT_TYPES` (``float``, ``int``, ``bool``, ``str``, ``bytes`` and numpy's
    numeric dtypes are accepted too); ValueError for anything else."""
    if isinstance(dtype, str) and dtype in PORT_TYPES:
        return dtype
    try:
        if dtype in _ALIASES:
            return _ALIASES[dtype]
    except TypeError:  # unhashable
        pass
    try:
        name = np.dtype(dtype).name
    except TypeError:
        name = None
    if name in PORT_TYPES and not isinstance(dtype, (list, tuple, dict)):
        return name
    raise ValueError(f"{dtype!r} is not a port type; port types: {', '.join(PORT_TYPES)}")


def kind(dtype: str) -> str:
    """``"number"``, ``"str"`` or ``"bytes"``: what may be wired to what."""
    return dtype if dtype in ("str", "bytes") else "number"


def compatible(source: str, destination: str) -> bool:
    """May an output of type ``source`` feed an input of type ``destination``?"""
    return kind(source) == kind(destination)


def is_float(dtype: str) -> bool:
    return dtype in ("float64", "float32")


def zero(dtype: str):
    """The zero of a port type: what a sampled block's output holds before its first hit."""
    return {"bool": False, "str": "", "bytes": b""}.get(dtype, 0.0 if is_float(dtype) else 0)


def result_dtype(dtype: str):
    """The numpy dtype of a Result's array of a signal of this port type."""
    if is_float(dtype):
        return np.float64
    if dtype in _INTS:
        return np.uint64 if dtype.startswith("u") else np.int64
    return np.bool_ if dtype == "bool" else object


_RANGES = {t: (int(np.iinfo(t).min), int(np.iinfo(t).max)) for t in _INTS}


def typed_table(values, dtype: str, what: str = "table") -> np.ndarray:
    """``values`` (a sequence, or a sequence of rows) as an object array of Python values of port type
    ``dtype`` (not a real type), each checked: an integer in the type's range (a bool is no integer, a real
    no integer either, even 1.0), a bool, a str or bytes. BlockError names ``what`` and the first bad value."""
    from .errors import BlockError

    try:
        arr = np.asarray(values, dtype=object)
    except ValueError:
        raise BlockError(f"{what}: {dtype} its rows are not all of one length") from None
    want = {"bool": (bool, np.bool_), "str": (str,), "bytes": (bytes,)}.get(dtype)
    out = np.empty(arr.shape, dtype=object)
    for idx, v in np.ndenumerate(arr):
        if want is not None:
            if not isinstance(v, want):
                raise BlockError(f"{what}: {dtype} value {v!r} at {idx} is not a {dtype}")
            out[idx] = bool(v) if dtype == "bool" else v
            continue
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
            raise BlockError(f"{what}: {dtype} value {v!r} at {idx} is not an integer")
        lo, hi = _RANGES[dtype]
        if not lo <= int(v) <= hi:
            raise BlockError(f"{what}: {dtype} value {v!r} at {idx} is outside [{lo}, {hi}]")
        out[idx] = int(v)
    return out
