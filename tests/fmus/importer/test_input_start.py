"""FmuBlock's input ports carry the FMU's start value in their description, so that the master's error
for an unconnected input can say which value the FMU would have used."""

import pytest

pytest.importorskip("fmpy")

from fmus import FmuBlock  # noqa: E402


def test_an_input_port_describes_its_start_value(zoo):
    assert [p.description for p in FmuBlock(zoo[("Integrator", "2.0")]).inputs] == ["(start 0)"]


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_every_input_port_of_the_feedthrough_has_its_start_value(zoo, version):
    ports = FmuBlock(zoo[("Feedthrough", version)], interface="cs").inputs
    assert ports and all("(start " in p.description for p in ports), [p.description for p in ports]
    assert next(p for p in ports if p.name == "u.bool").description.endswith("(start false)")


def test_a_vector_port_lists_the_start_values_of_its_elements(zoo):
    ports = {p.name: p for p in FmuBlock(zoo[("Feedthrough", "2.0")], interface="cs", vectors=True).inputs}
    assert ports["u.vec"].description.endswith("(start [0, 0, 0])")
