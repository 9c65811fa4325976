"""Typed signals in a diagram: wiring checked by type, values carried exactly, a Result's arrays of each
port's type, its CSV exact and read back, and the C backend reading an integer signal as a double."""

import numpy as np
import pytest

from blocks import Block, FromArray, Gain, Port
from diagrams import Diagram, DiagramError, Result, simulate


class Typed(Block):
    """y = u + 1 for an int64 u (exact); its text; a float copy; all without states."""

    inputs = (Port("u", 1, dtype="int64"),)
    outputs = (Port("y", 1, dtype="int64"), Port("text", 1, dtype=str), Port("real", 1))

    def compute_outputs(self, t, x, u):
        n = u[0][0]
        return [n + 1], [f"n={n}"], [float(n)]


class Words(Block):
    """A text input, echoed."""

    inputs = (Port("u", 1, dtype=str),)
    outputs = (Port("y", 1, dtype=str),)

    def compute_outputs(self, t, x, u):
        return (list(u[0]),)


def _diagram():
    d = Diagram()
    d.add("src", FromArray([0.0, 0.5], [[2 ** 63 - 3], [-2 ** 63]], interpolation="hold", dtype="int64"))
    d.add("a", Typed())
    d.add("b", Typed())
    d.connect("src.y", "a.u")
    d.connect("a.y", "b.u")
    return d


def test_a_text_output_is_refused_at_a_number_input_naming_both_ports():
    d = _diagram()
    d.add("g", Gain(2.0))
    with pytest.raises(DiagramError) as err:
        d.connect("a.text", "g.u")
    assert str(err.value) == ("type mismatch: 'a.text' carries str values but 'g.u' takes float64 "
                              "(blocks.dtypes: text to text, bytes to bytes)")
    d.connect("a.y", "g.u")  # an integer into a real input: numbers go to numbers
    assert d.connections[("g", "u")] == ("a", "y")


def test_an_exposed_port_keeps_its_type_and_a_replacement_must_keep_it():
    inner = _diagram()
    inner.expose_output("count", "b.y")
    inner.expose_output("label", "b.text")
    assert [(p.name, p.dtype) for p in inner.outputs] == [("count", "int64"), ("label", "str")]
    sub = Diagram()
    sub.add("t", Typed())
    sub.add("t2", Typed())
    sub.expose_input("n", "t.u", "t2.u")
    sub.expose_output("label", "t.text")
    assert sub.inputs[0].dtype == "int64" and sub.outputs[0].dtype == "str"
    outer = Diagram()
    outer.add("sub", sub)
    outer.add("g", Gain(1.0))
    with pytest.raises(DiagramError, match=r"^type mismatch: 'sub.label' carries str values but 'g.u' takes float64"):
        outer.connect("sub.label", "g.u")
    mixed = Diagram()
    mixed.add("t", Typed())
    mixed.add("w", Words())
    with pytest.raises(DiagramError, match=r"^exposed input 'n': 't.u' takes int64 values but 'w.u' \(str\) another "
                                           r"type$"):
        mixed.expose_input("n", "t.u", "w.u")
    d = _diagram()

    class Untyped(Block):
        inputs = (Port("u", 1, dtype=str),)
        outputs = (Port("y", 1, dtype="int64"), Port("text", 1, dtype=str), Port("real", 1))

    with pytest.raises(DiagramError, match=r"^cannot replace block 'a': input 'u' carries int64 on Typed 'a' but "
                                           r"str on Untyped"):
        d.replace("a", Untyped())
    assert "out y[1] int64" in str(d) and "out text[1] str" in str(d) and "out real[1]" in str(d)


def test_integers_and_text_are_carried_exactly_into_the_result_and_its_csv(tmp_path):
    res = simulate(_diagram(), 1.0, 0.25)
    assert res["b.y"].dtype == np.int64 and res["b.text"].dtype == object
    assert res["b.y"][:, 0].tolist() == [2 ** 63 - 1] * 2 + [-2 ** 63 + 2] * 3
    assert res["b.text"][:, 0].tolist() == [f"n={2 ** 63 - 2}"] * 2 + [f"n={-2 ** 63 + 1}"] * 3
    assert res.first_non_finite() is None
    path = res.to_csv(tmp_path / "typed.csv")
    lines = path.read_text().splitlines()
    assert lines[0] == "time,src.y,a.y,a.text,a.real,b.y,b.text,b.real"
    assert lines[1] == ("0.0,9223372036854775805,9223372036854775806,n=9223372036854775805,9.223372036854776e+18,"
                        "9223372036854775807,n=9223372036854775806,9.223372036854776e+18")
    back = Result.read_csv(path)
    for name in res.names:
        assert back[name].dtype == res[name].dtype and back[name].tolist() == res[name].tolist(), name


def test_a_result_of_booleans_and_unsigned_integers_round_trips_its_csv(tmp_path):
    res = Result([0.0, 0.5], {"x.flag": np.array([[True], [False]]),
                              "x.big": np.array([[2 ** 64 - 1], [0]], dtype=np.uint64),
                              "x.raw": np.array([[b"\x00\x01"], [b""]], dtype=object),
                              "x.v": np.array([[np.nan, 1.0], [0.5, -0.0]])})
    text = res.to_csv(tmp_path / "r.csv").read_text().splitlines()
    assert text == ["time,x.flag,x.big,x.raw,x.v[1],x.v[2]", "0.0,true,18446744073709551615,0001,nan,1.0",
                    "0.5,false,0,,0.5,-0.0"]
    back = Result.read_csv(tmp_path / "r.csv")
    assert back["x.flag"].dtype == bool and back["x.big"].dtype == np.uint64 and back["x.big"][0, 0] == 2 ** 64 - 1
    assert res.first_non_finite() == ("x.v", 0.0)


def test_the_c_backend_reads_an_integer_signal_as_a_double():
    from diagrams.engine.native import find_compiler

    try:
        find_compiler()
    except Exception as exc:  # noqa: BLE001
        pytest.skip(f"no C compiler: {exc}")
    d = Diagram()
    d.add("src", FromArray([0.0, 0.5], [[3], [2 ** 40 + 1]], interpolation="hold", dtype="int64"))
    d.add("g", Gain(2.0))
    d.connect("src.y", "g.u")
    py, c = simulate(d, 1.0, 0.25, backend="python"), simulate(d, 1.0, 0.25, backend="c")
    assert c["g.y"].dtype == np.float64 and c["g.y"][:, 0].tolist() == [6.0, 6.0, 2.0 ** 41 + 2, 2.0 ** 41 + 2,
                                                                        2.0 ** 41 + 2]
    assert py["g.y"].tolist() == c["g.y"].tolist() and c["src.y"].dtype == np.int64


def test_a_sampled_blocks_outputs_hold_their_types_zero_before_its_first_hit():
    """Held until its first hit (at its offset): 0 of an int64 port is the int 0, of a str port "", ..."""
    from blocks import Block, Port
    from diagrams import Diagram, simulate

    class Late(Block):
        sample_time, offset = 0.2, 0.2
        outputs = (Port("i", dtype="int64"), Port("b", dtype="bool"), Port("s", dtype="str"),
                   Port("x", dtype="bytes"), Port("f"))

        def compute_outputs(self, t, x, u):
            return ([7], [True], ["seven"], [b"7"], [7.0])

    d = Diagram()
    d.add("late", Late())
    res = simulate(d, 0.2, 0.1)
    assert [res[f"late.{p}"][0, 0] for p in "ibsxf"] == [0, False, "", b"", 0.0]
    assert [type(res[f"late.{p}"][0, 0]) for p in "sx"] == [str, bytes]
    assert [res[f"late.{p}"][-1, 0] for p in "ibsxf"] == [7, True, "seven", b"7", 7.0]
