"""Text from outside in an exported FMU's C and XML (issue #27, finding 6): constraint messages, names,
descriptions and units reach C string literals and comments, and modelDescription.xml; none of them may
change what the C does (a ``%`` is no printf format, a ``"`` or ``??/`` does not end a string, a ``*/``
does not end a comment), and what XML 1.0 cannot hold is refused naming the variable.

Each FMU here is built and run: its messages are read back from its log (FMPy's logger, or an
``FmuBlock``'s ``log``)."""

import ctypes
import re
import zipfile

import pytest
import sympy as sp
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                       fmi2CallbackLoggerTYPE)
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from blocks.symbolic import Constraint, Input, Output, State, SymbolicParameter, SymbolicSystem
from fmus import FmuBlock, FmuError
from fmus.export import export_fmu

VERSIONS = ("2.0", "3.0")

#: what a user may write: printf conversions, a lone %, quotes, a backslash, a comment end, trigraphs
#: (??/ is a backslash, ??= a #), a tab, a newline, letters beyond ASCII
HOSTILE = 'limit %.17g, %d, 100 %, %% "quoted" \\back */ ??/ ??= tab\tline\nnext \u00e9\u4e2d'
#: a parameter's name: a quoted FMI name (legal in the structured convention) holding %, ?, * and /
QNAME = "'k %.17g ??/ */'"


def _hostile_system() -> SymbolicSystem:
    x, u, k = sp.Symbol("x"), sp.Symbol("u"), sp.Symbol(QNAME)
    return SymbolicSystem(
        "hostile", f"a model whose texts are hostile: {HOSTILE}",
        states=[State(x, 1.0, "m", f"position: {HOSTILE}")], derivatives=[-k * x + u],
        inputs=[Input("u", [u], 0.0, "m/s", f"input: {HOSTILE}")],
        outputs=[Output("y", [x], "m", f"output: {HOSTILE}")],
        parameters=[SymbolicParameter(k, 1.0, "1/s", -10.0, 10.0, f"rate: {HOSTILE}")],
        constraints=[Constraint(k > 0, HOSTILE)])


@pytest.fixture(scope="module")
def hostile(tmp_path_factory):
    folder = tmp_path_factory.mktemp("hostile")
    return {v: export_fmu(_hostile_system(), folder / f"hostile{v[0]}.fmu", v, ("cs", "me"), work_dir=folder)
            for v in VERSIONS}


def _slave(path, version, messages):
    """An FMPy co-simulation instance of ``path`` whose log messages go to ``messages``."""
    md = read_model_description(str(path))
    unzipped = extract(str(path))
    cls = FMU2Slave if version == "2.0" else FMU3Slave
    fmu = cls(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier,
              instanceName="hostile")
    if version == "2.0":
        from fmpy import calloc, free
        from fmpy.logging import addLoggerProxy

        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(lambda env, name, status, cat, msg: messages.append(msg.decode()))
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(ctypes.byref(callbacks))
        fmu._test_callbacks = callbacks  # kept alive with the instance
        fmu.instantiate(callbacks=callbacks)
    else:
        fmu.instantiate(logMessage=lambda env, status, cat, msg: messages.append(msg.decode()))
    return md, fmu


@pytest.mark.parametrize("version", VERSIONS)
def test_a_constraint_message_is_logged_as_written_not_as_a_format(hostile, version):
    block = FmuBlock(hostile[version], interface="cs", parameters={QNAME: -1.0})
    with pytest.raises(FmuError):  # at the end of the initialization: with inputs, once its outputs are read
        block.start(0.0)
        block.compute_outputs(0.0, None, None)
    assert block.fmu is None  # freed at once, not terminated after its error (a crash once, at garbage collection)
    text = f"{QNAME} > 0"  # sympy's text of the condition
    wanted = f"model 'hostile': parameters violate {text} ({QNAME}=-1): {HOSTILE}"
    assert any(wanted in line for line in block.log), list(block.log)


@pytest.mark.parametrize("version", VERSIONS)
def test_a_name_and_a_unit_reach_the_fmus_messages_as_written(hostile, version):
    messages = []
    md, fmu = _slave(hostile[version], version, messages)
    vr = next(v.valueReference for v in md.modelVariables if v.name == QNAME)
    try:
        with pytest.raises(FMICallException):
            (fmu.setReal if version == "2.0" else fmu.setFloat64)([vr], [99.0])
    finally:
        fmu.freeInstance()
    wanted = f"parameter '{QNAME}' = 99 1/s"
    assert any(wanted in m for m in messages), messages


@pytest.mark.parametrize("version", VERSIONS)
def test_hostile_texts_leave_a_valid_fmu_that_says_them_back(hostile, version):
    path = hostile[version]
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    assert md.description == f"a model whose texts are hostile: {HOSTILE}"
    by_name = {v.name: v for v in md.modelVariables}
    assert by_name["x"].description == f"position: {HOSTILE}"
    assert by_name[QNAME].description == f"rate: {HOSTILE}"
    with zipfile.ZipFile(path) as z:
        sources = {n: z.read(n).decode() for n in z.namelist() if n.startswith("sources/") and n.endswith((".c", ".h"))}
    for name, text in sources.items():
        code = re.sub(r"/\*.*?\*/", " ", text, flags=re.DOTALL)  # what is left once the comments are gone
        assert "quoted" not in code.replace('\\"quoted\\"', ""), name  # only inside string literals


INJECTION = "*/ int injected = 42; /*"


def _sources(path) -> dict:
    with zipfile.ZipFile(path) as z:
        return {n: z.read(n).decode() for n in z.namelist() if n.startswith("sources/") and n.endswith((".c", ".h"))}


def test_a_class_named_like_c_leaves_an_fmu_that_compiles_and_runs_as_the_diagram(tmp_path):
    import control
    import numpy as np

    from blocks import Gain, Sine, StateSpace
    from diagrams import Diagram, simulate

    def diagram(hostile):
        gain, lti = (type(INJECTION, (cls,), {}) if hostile else cls for cls in (Gain, StateSpace))
        d = Diagram("a diagram */ ??/ named like C")
        d.add("src", Sine(amplitude=2.0, omega=3.0))
        d.add("k", gain(3.0))
        d.add("lag", lti(control.tf2ss([1.0], [0.2, 1.0])))
        d.connect("src.y", "k.u")
        d.connect("k.y", "lag.u")
        d.expose_output("y", "lag.y")
        return d

    path = export_fmu(diagram(True), tmp_path / "injected.fmu", "2.0", ("cs",), step_size=1e-3, stop_time=1.0,
                      work_dir=tmp_path)
    assert validate_fmu(str(path)) == []
    for name, text in _sources(path).items():
        assert "injected" not in re.sub(r"/\*.*?\*/", " ", text, flags=re.DOTALL), name
    d = Diagram()
    d.add("fmu", FmuBlock(path, interface="cs"))
    got = simulate(d, 1.0, 1e-3)["fmu.y"][:, 0]
    want = simulate(diagram(False), 1.0, 1e-3)["lag.y"][:, 0]
    assert np.max(np.abs(got - want)) < 1e-9


BAD_XML = {"a control character": "bad \x01 here", "an escape character": "colour \x1b[31m",
           "a non-character": "end \ufffe", "a lone surrogate": "half \ud800 of a pair", "a NUL": "nul \x00"}


def _described(where: str, text: str) -> SymbolicSystem:
    x, u, k = sp.Symbol("x"), sp.Symbol("u"), sp.Symbol("k")
    said = lambda key: text if key == where else key  # noqa: E731
    return SymbolicSystem(
        "described", said("model"), states=[State(x, 1.0, None, said("state"))], derivatives=[-k * x + u],
        inputs=[Input("u", [u], description=said("input"))], outputs=[Output("y", [x], description=said("output"))],
        parameters=[SymbolicParameter(k, 1.0, description=said("parameter"))])


@pytest.mark.parametrize("kind", sorted(BAD_XML))
@pytest.mark.parametrize("where, culprit", [("model", "its description"), ("state", "variable 'x'"),
                                            ("input", "variable 'u'"), ("output", "variable 'y'"),
                                            ("parameter", "variable 'k'")])
def test_a_description_xml_cannot_hold_is_refused_naming_the_variable(tmp_path, where, culprit, kind):
    with pytest.raises(ValueError) as error:
        export_fmu(_described(where, BAD_XML[kind]), tmp_path / "described.fmu", "2.0", binary=False)
    message = str(error.value)
    assert "\n" not in message and message.startswith("model 'described': ") and culprit in message
    assert "XML 1.0" in message and "U+" in message
    assert not (tmp_path / "described.fmu").exists()
