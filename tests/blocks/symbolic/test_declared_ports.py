"""SymbolicBlock subclasses that declare their ports keep their units and descriptions, with the model's
feedthrough; Jacobians are computed one at a time, on first use."""

import pytest
import sympy as sp

from blocks import BlockError, Port
from blocks.symbolic import Input, Output, State, SymbolicBlock, SymbolicPlant

e, z = sp.symbols("e z")


def model():
    return SymbolicPlant("pi_law", "y = e + z, z' = e", states=[State(z)], inputs=[Input("e", [e], unit="m")],
                         outputs=[Output("y", [e + z], unit="m"), Output("i", [z], unit="m")], derivatives=[e])


class Declared(SymbolicBlock):
    inputs = (Port("e", 1, "m", "the error"),)
    outputs = (Port("y", 1, "m", "e plus its integral"), Port("i", 1, "m", "the integral"))


class Wrong(SymbolicBlock):
    outputs = (Port("y", 2, "m", "two"), Port("i", 1, "m"))


def test_declared_ports_keep_descriptions_and_take_the_model_feedthrough():
    b = Declared(model())
    assert [p.description for p in b.outputs] == ["e plus its integral", "the integral"]
    assert [p.depends_on for p in b.outputs] == [("e",), ()]
    assert b.input_port("e").description == "the error"


def test_declared_ports_must_be_the_model_ports():
    with pytest.raises(BlockError, match=r"Wrong: declared outputs \[\('y', 2\), \('i', 1\)\] differ from the "
                                         r"model's \[\('y', 1\), \('i', 1\)\]"):
        Wrong(model())


def test_jacobians_one_at_a_time():
    m = model()
    SymbolicBlock(m)
    assert not any(k[0] == "jac" for k in m._cache)  # the block needs no Jacobian: feedthrough is structural
    assert m.jacobian("dgdx") == sp.Matrix([[1], [1]]) and m.jacobian_expressions()["dfdu"] == sp.Matrix([[1]])
    with pytest.raises(KeyError, match="no Jacobian 'dydx'; choose one of"):
        m.jacobian("dydx")
