"""Feedthrough: every variable type of FMI 2.0 and 3.0 as a port of its own type, carried exactly.

Its model copies each input to its output (``Feedthrough/model.c``: ``calculateValues``). Its two CSVs
disagree: ``Feedthrough_out.csv`` lists every output at its start value all along (the run without inputs),
``Feedthrough_in.csv`` drives the integer inputs from their least value (t < 1 s) to their greatest (from 1 s
on). So each run is checked both ways, exactly: without inputs against ``_out.csv``, with ``_in.csv``
(held between its rows, as FMPy and ``fmusim`` apply discrete inputs) against the inputs themselves.
FMPy cannot serve as the reference for the inputs: its ``read_csv`` reads them as floats, so its run has
Int64_output = -2**63 and UInt64_output = 0 where the input is 2**63 - 1 and 2**64 - 1, and it records no
String or Binary values.
"""

import numpy as np
import pytest

from blocks import FromArray
from diagrams import Diagram, DiagramError, Result, simulate
from diagrams.bench import reference_cases as rc
from fmus import FmuBlock

TYPES = {"2.0": {"Float64_continuous_input": "float64", "Float64_discrete_input": "float64", "Int32_input": "int32",
                 "Boolean_input": "bool", "String_input": "str", "Enumeration_input": "int32"},
         "3.0": {"Float32_continuous_input": "float32", "Float32_discrete_input": "float32",
                 "Float64_continuous_input": "float64", "Float64_discrete_input": "float64", "Int8_input": "int8",
                 "UInt8_input": "uint8", "Int16_input": "int16", "UInt16_input": "uint16", "Int32_input": "int32",
                 "UInt32_input": "uint32", "Int64_input": "int64", "UInt64_input": "uint64", "Boolean_input": "bool",
                 "String_input": "str", "Binary_input": "bytes", "Enumeration_input": "int64"}}
RESULT_KIND = {"float64": "f", "float32": "f", "bool": "b", "str": "O", "bytes": "O"}  # numpy dtype kinds
CASES = [(v, i) for v in ("2.0", "3.0") for i in ("cs", "me")]


def _case(built, version, interface):
    return rc.Case("Feedthrough", version, interface, built.path("Feedthrough", version), built.sources)


def _outputs(case):
    return [v.name for v in case.md.modelVariables if v.causality == "output"]


@pytest.mark.parametrize("version, interface", CASES)
def test_every_variable_type_is_a_port_of_its_own_type(reference_fmus, version, interface):
    blk = FmuBlock(reference_fmus.path("Feedthrough", version), interface=interface)
    assert {p.name: p.dtype for p in blk.inputs} == TYPES[version]
    assert {p.name: p.dtype for p in blk.outputs} == {k.replace("_input", "_output"): t
                                                      for k, t in TYPES[version].items()}


@pytest.mark.parametrize("version, interface", CASES)
def test_without_inputs_every_output_is_its_value_in_out_csv(reference_fmus, version, interface):
    case = _case(reference_fmus, version, interface)
    ref, what = rc.reference_csv(case)
    res = rc.run_master(case, inputs=False)
    found = rc.compare(rc.result_table(res, _outputs(case)), ref, 0.0, 0.0)
    assert found.passed and found.deviation == 0.0 and found.compared == len(ref.time) * len(ref.columns), found
    assert len(ref.columns) == len(TYPES[version]), what  # every output of the version has its column


@pytest.mark.parametrize("version, interface", CASES)
def test_with_its_inputs_every_output_equals_its_input_exactly(reference_fmus, version, interface):
    case = _case(reference_fmus, version, interface)
    res = rc.run_master(case)
    expected = rc.feedthrough_expected(case, res.time)
    found = rc.compare(rc.result_table(res, _outputs(case)), expected, 0.0, 0.0)
    assert found.passed and found.compared == len(res.time) * len(expected.columns), found
    after = res.time >= 1.0
    assert res["fmu.Int32_output"].dtype == np.int64
    assert set(res["fmu.Int32_output"][after, 0].tolist()) == {2 ** 31 - 1}
    if version == "3.0":
        assert res["fmu.Int64_output"][after, 0].tolist() == [2 ** 63 - 1] * int(after.sum())
        assert res["fmu.Int64_output"][~after, 0].tolist() == [-2 ** 63] * int((~after).sum())
        assert res["fmu.UInt64_output"].dtype == np.uint64
        assert res["fmu.UInt64_output"][after, 0].tolist() == [2 ** 64 - 1] * int(after.sum())
    for port in FmuBlock(case.path, interface=interface).outputs:
        want = RESULT_KIND.get(port.dtype, "u" if port.dtype.startswith("u") else "i")
        assert res[f"fmu.{port.name}"].dtype.kind == want, port


@pytest.mark.parametrize("interface", ["cs", "me"])
def test_every_type_travels_from_one_fmu_through_the_diagram_into_another_and_the_result(
        reference_fmus, tmp_path, interface):
    """a's outputs feed b's inputs, type by type: b's outputs are the values fed to a, exactly (an Int64 of
    2**63 - 1 never passes through a double), in the Result and in the CSV it writes."""
    path = reference_fmus.path("Feedthrough", "3.0")
    values = {"Float32_continuous_input": 0.1, "Float32_discrete_input": -3.25, "Float64_continuous_input": 0.1,
              "Float64_discrete_input": 1e300, "Int8_input": -128, "UInt8_input": 255, "Int16_input": -32768,
              "UInt16_input": 65535, "Int32_input": -2 ** 31, "UInt32_input": 2 ** 32 - 1, "Int64_input": 2 ** 63 - 1,
              "UInt64_input": 2 ** 64 - 1, "Boolean_input": True, "String_input": "FMI is awesome! ✓",
              "Binary_input": b"\x00\xffbin", "Enumeration_input": 2}
    d = Diagram()
    a, b = d.add("a", FmuBlock(path, interface=interface)), d.add("b", FmuBlock(path, interface=interface))
    for i, p in enumerate(a.inputs):
        d.add(f"s{i}", FromArray([0.0], [[values[p.name]]], interpolation="hold", dtype=p.dtype))
        d.connect(f"s{i}.y", f"a.{p.name}")
        d.connect(f"a.{p.name.replace('_input', '_output')}", f"b.{p.name}")
    res = simulate(d, 0.5, 0.1)
    assert [p.name for p in b.outputs] == [n.replace("_input", "_output") for n in values]
    for name, v in values.items():
        got = res[f"b.{name.replace('_input', '_output')}"][:, 0].tolist()
        want = float(np.float32(v)) if name.startswith("Float32") else v  # a Float32 holds the nearest float32
        assert got == [want] * len(res.time) and type(got[0]) is type(want), name
    csv = res.to_csv(tmp_path / "out.csv").read_text()
    assert ",9223372036854775807," in csv and ",18446744073709551615," in csv and ",FMI is awesome! ✓," in csv
    assert ",00ff62696e," in csv and ",true," in csv and ",1e+300," in csv
    back = Result.read_csv(tmp_path / "out.csv")
    assert back["b.Int64_output"].dtype == np.int64 and back["b.Int64_output"][0, 0] == 2 ** 63 - 1
    assert back["b.UInt64_output"].dtype == np.uint64 and back["b.UInt64_output"][0, 0] == 2 ** 64 - 1
    assert back["b.Boolean_output"].tolist() == res["b.Boolean_output"].tolist()
    assert back["b.String_output"][0, 0] == values["String_input"]


def test_a_string_output_is_refused_at_a_float_input_naming_both_ports(reference_fmus):
    path = reference_fmus.path("Feedthrough", "3.0")
    d = Diagram()
    d.add("a", FmuBlock(path, interface="cs"))
    d.add("b", FmuBlock(path, interface="cs"))
    with pytest.raises(DiagramError) as err:
        d.connect("a.String_output", "b.Float64_continuous_input")
    assert str(err.value) == ("type mismatch: 'a.String_output' carries str values but 'b.Float64_continuous_input' "
                              "takes float64 (blocks.dtypes: text to text, bytes to bytes)")
    with pytest.raises(DiagramError, match=r"^type mismatch: 'a.Binary_output' carries bytes values but "
                                           r"'b.String_input' takes str"):
        d.connect("a.Binary_output", "b.String_input")
    d.connect("a.Int64_output", "b.Float64_continuous_input")  # numbers to numbers: the input converts
    assert ("b", "Float64_continuous_input") in d.connections


@pytest.mark.parametrize("iterations", [1, 2])
def test_linear_extrapolation_holds_what_is_not_a_real(reference_fmus, iterations):
    """Co-simulation with extrapolation="linear" (and iterated steps, from saved FMU states): reals are
    extrapolated, integers, Booleans, text and bytes held; b's outputs are a's inputs all the same."""
    path = reference_fmus.path("Feedthrough", "3.0")
    d = Diagram()
    a = d.add("a", FmuBlock(path, interface="cs"))
    d.add("b", FmuBlock(path, interface="cs"))
    table = rc.input_table(rc.Case("Feedthrough", "3.0", "cs", path, reference_fmus.sources))
    for i, p in enumerate(a.inputs):
        if p.name in table.columns:
            d.add(f"s{i}", FromArray(table.time, table.columns[p.name], interpolation="hold", dtype=p.dtype))
        else:
            d.add(f"s{i}", FromArray([0.0], [rc.start_value(a.by_name[p.name])], interpolation="hold", dtype=p.dtype))
        d.connect(f"s{i}.y", f"a.{p.name}")
        d.connect(f"a.{p.name.replace('_input', '_output')}", f"b.{p.name}")
    res = simulate(d, 2.0, 0.1, extrapolation="linear", cosim_iterations=iterations)
    for p in a.inputs:
        out = p.name.replace("_input", "_output")
        assert res[f"b.{out}"].tolist() == res[f"a.{out}"].tolist(), out
    assert res["b.Int64_output"][-1, 0] == 2 ** 63 - 1 and res["b.UInt64_output"][-1, 0] == 2 ** 64 - 1
