"""Exported variable names follow FMI's structured naming convention, which every exported
modelDescription.xml declares (issue #27, finding 6.4): a name that would break it is refused, naming
the block (a diagram's) or the variable (a system's) and the rule; what is accepted passes
``fmpy.validation``. Source-only FMUs: the names are in the model description."""

import pytest
import sympy as sp
from fmpy.validation import validate_fmu

from blocks import Gain, Integrator
from blocks.symbolic import Input, Output, State, SymbolicParameter, SymbolicSystem
from diagrams import Diagram, DiagramError
from fmus.export import export_fmu


def _diagram(name: str) -> Diagram:
    d = Diagram("names")
    d.add(name, Gain(2.0))
    d.add("i", Integrator())
    d.connect(f"{name}.y", "i.u")
    d.expose_input("u", f"{name}.u")
    d.expose_output("y", "i.y")
    return d


@pytest.mark.parametrize("name", ["gain", "_g2", "G_3x"])
def test_block_names_that_are_identifiers_export_valid_fmus(tmp_path, name):
    path = export_fmu(_diagram(name), tmp_path / "names.fmu", "2.0", binary=False)
    assert validate_fmu(str(path)) == []


@pytest.mark.parametrize("name", ["my block", "gain\nnext", "gain\u00e9", "2gain", "g'ain", "g[1]"])
def test_a_block_name_that_cannot_start_an_fmi_name_is_refused_naming_it(tmp_path, name):
    with pytest.raises(DiagramError) as error:
        export_fmu(_diagram(name), tmp_path / "names.fmu", "2.0", binary=False)
    message = str(error.value)
    assert "\n" not in message and repr(name) in message and "identifier" in message
    assert not (tmp_path / "names.fmu").exists()


def _system(name: str) -> SymbolicSystem:
    x, u, k = sp.Symbol(name), sp.Symbol("u"), sp.Symbol("k")
    return SymbolicSystem("names", "names", states=[State(x, 1.0)], derivatives=[-k * x + u],
                          inputs=[Input("u", [u])], outputs=[Output("y", [x])],
                          parameters=[SymbolicParameter(k, 1.0)])


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("name", ["x", "robot.q[2]", "a.b[1,2].c", "'a b'", "sub.'any %?*/ :;'.x", "_x9"])
def test_legal_structured_names_export_valid_fmus(tmp_path, name, version):
    path = export_fmu(_system(name), tmp_path / "names.fmu", version, binary=False)
    assert validate_fmu(str(path)) == []


@pytest.mark.parametrize("name", ["a b", "x\n", "\u00e9t\u00e9", "q[0]x", "x.", ".x", "a..b", "x[]", "''", "'a\nb'",
                                  "'a\u00e9'", "'a\"b'", "x[1.5]"])
def test_a_name_outside_the_structured_convention_is_refused_naming_the_variable(tmp_path, name):
    with pytest.raises(ValueError) as error:
        export_fmu(_system(name), tmp_path / "names.fmu", "2.0", binary=False)
    message = str(error.value)
    assert "\n" not in message and repr(name) in message and "structured" in message


def test_a_diagram_named_beyond_ascii_exports_under_an_identifier(tmp_path):
    d = _diagram("gain")
    d.name = "R\u00e9seau d'\u00e9t\u00e9 */"
    path = export_fmu(d, tmp_path / "names.fmu", "2.0", binary=False)
    assert validate_fmu(str(path)) == []
    from fmpy import read_model_description

    md = read_model_description(str(path))
    assert md.coSimulation.modelIdentifier == "R_seau_d_t"
    assert md.description.startswith(d.name)
