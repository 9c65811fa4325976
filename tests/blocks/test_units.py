"""blocks.units: a vector port's unit string and its elements' units, each the other's inverse."""

import pytest
from hypothesis import given, strategies as st

from blocks.units import element_units, port_unit

UNITS = st.sampled_from([None, "m", "rad", "m/s2", "N.m", "kg.m2"])


@given(st.lists(UNITS, min_size=1, max_size=6))
def test_element_units_invert_port_unit(units):
    assert element_units(port_unit(units), len(units)) == tuple(units)


def test_the_written_forms():
    assert element_units("[m, m, rad]", 3) == ("m", "m", "rad")
    assert element_units("[1, m]", 2) == (None, "m")
    assert element_units("m/s", 2) == ("m/s", "m/s") and element_units(None, 1) == (None,)
    with pytest.raises(ValueError, match=r"unit '\[m, rad\]' lists 2 units for a port of 3 elements"):
        element_units("[m, rad]", 3)
