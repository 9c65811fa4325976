"""Typed ports (blocks.dtypes, Port.dtype): the vocabulary, the Port field, a block exercised alone, and the
typed FromArray table."""

import numpy as np
import pytest

from blocks import Block, BlockError, FromArray, Port
from blocks.contract import checked_outputs
from blocks.dtypes import PORT_TYPES, compatible, port_type, result_dtype


def test_a_port_is_float_by_default_and_its_signature_is_unchanged():
    p = Port("y", 2, "m", "position", ("u",))
    assert (p.name, p.size, p.unit, p.description, p.depends_on, p.dtype) == ("y", 2, "m", "position", ("u",),
                                                                                "float64")
    assert Port("y") == Port("y", dtype=float) and hash(Port("y")) == hash(Port("y", dtype="float64"))


@pytest.mark.parametrize("given, name", [(int, "int64"), (bool, "bool"), (str, "str"), (bytes, "bytes"),
                                         (np.uint8, "uint8"), ("float32", "float32"), (np.dtype("int16"), "int16")])
def test_a_ports_type_is_named_as_numpy_names_it(given, name):
    assert Port("y", dtype=given).dtype == name and name in PORT_TYPES


@pytest.mark.parametrize("bad", ["complex128", object, "int128", [1]])
def test_a_type_a_port_cannot_carry_is_refused_naming_the_port(bad):
    with pytest.raises(BlockError, match=r"^port 'y': dtype .* is not a port type; port types: float64, float32"):
        Port("y", dtype=bad)


def test_numbers_go_to_numbers_text_to_text_bytes_to_bytes():
    numbers = [t for t in PORT_TYPES if t not in ("str", "bytes")]
    assert all(compatible(a, b) for a in numbers for b in numbers)
    assert compatible("str", "str") and compatible("bytes", "bytes")
    assert not any(compatible(a, b) or compatible(b, a) for a in ("str", "bytes") for b in numbers)
    assert not compatible("str", "bytes") and not compatible("bytes", "str")
    assert [result_dtype(t) for t in ("float32", "int8", "uint16", "bool", "str")] == [
        np.float64, np.int64, np.uint64, np.bool_, object]


class Counter(Block):
    """A block with an int64 input and typed outputs: y = u + 1 (exact), its text and its bytes."""

    inputs = (Port("u", 1, dtype="int64"),)
    outputs = (Port("y", 1, dtype="int64"), Port("text", 1, dtype=str), Port("raw", 1, dtype=bytes))

    def compute_outputs(self, t, x, u):
        n = u[0][0]
        return [n + 1], [str(n)], [n.to_bytes(8, "big", signed=True)]


def test_a_typed_block_alone_keeps_its_values_exact():
    out = Counter().evaluate(u=[2 ** 63 - 2])
    assert out["y"].dtype == np.int64 and out["y"].tolist() == [2 ** 63 - 1]
    assert out["text"].tolist() == ["9223372036854775806"] and out["raw"].tolist() == [b"\x7f" + b"\xff" * 6 + b"\xfe"]
    assert checked_outputs(Counter(), ([1], ["a"], [b"b"])) == ([1], ["a"], [b"b"])
    with pytest.raises(BlockError, match=r"output port 'text': expected size 1, got"):
        checked_outputs(Counter(), ([1], "ab", [b"b"]))


def test_a_typed_table_holds_its_values_exactly():
    table = FromArray([0.0, 1.0], [[2 ** 63 - 1, -5], [-2 ** 63, 7]], interpolation="hold", dtype="int64")
    assert table.outputs[0].dtype == "int64" and table.as_symbolic() is None
    assert table.compute_outputs(0.5, None, None) == ([2 ** 63 - 1, -5],)
    assert table.compute_outputs(1.0, None, None) == ([-2 ** 63, 7],)
    assert FromArray([0.0], ["FMI"], interpolation="hold", dtype=str).evaluate(0.0)["y"].tolist() == ["FMI"]
    flags = FromArray([0.0, 1.0], [True, False], interpolation="hold", dtype=bool)
    assert flags.compute_outputs(2.0, None, None) == ([False],) and type(flags.rows[0][0]) is bool


@pytest.mark.parametrize("dtype, values, message", [
    ("int8", [[1.0]], r"FromArray: int8 value 1.0 at \(0, 0\) is not an integer"),
    ("int8", [[True]], r"FromArray: int8 value True at \(0, 0\) is not an integer"),
    ("uint8", [[256]], r"FromArray: uint8 value 256 at \(0, 0\) is outside \[0, 255\]"),
    ("uint64", [[-1]], r"FromArray: uint64 value -1 at \(0, 0\) is outside \[0, 18446744073709551615\]"),
    ("str", [[b"x"]], r"FromArray: str value b'x' at \(0, 0\) is not a str"),
    ("bool", [[1]], r"FromArray: bool value 1 at \(0, 0\) is not a bool"),
    ("complex", [[1]], r"FromArray: dtype 'complex' is not a port type"),
])
def test_a_bad_value_of_a_typed_table_is_refused_naming_it(dtype, values, message):
    with pytest.raises(BlockError, match=message):
        FromArray([0.0], values, interpolation="hold", dtype=dtype)


def test_a_typed_table_is_not_interpolated():
    with pytest.raises(BlockError, match=r"a table of int32 values is held \(interpolation='hold'\), not interpolated"):
        FromArray([0.0, 1.0], [1, 2], dtype="int32")
    assert port_type("float") == "float64"
