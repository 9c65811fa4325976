"""A plain number checked as a scalar parameter takes a short path (no numpy); it must accept and
refuse exactly what the general path does, and return the same value."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from blocks import Block, ParameterError
from blocks.core import _check_value

BOUND = st.one_of(st.none(), st.floats(-10.0, 10.0), st.integers(-10, 10))
VALUE = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-20, 20),
                  st.integers(-(2 ** 70), 2 ** 70), st.sampled_from([0.5, -0.0, 3.0, 1e308, 5e-324]))


def outcome(value, *spec):
    try:
        return ("ok", _check_value(Block(), "p", value, (), *spec))
    except ParameterError as exc:
        return ("refused", str(exc))


@settings(max_examples=400, deadline=None)
@given(value=VALUE, integer=st.booleans(), low=BOUND, high=BOUND, low_open=st.booleans(), high_open=st.booleans())
def test_a_plain_number_is_judged_as_by_the_general_path(value, integer, low, high, low_open, high_open):
    spec = (integer, "m", low, high, low_open, high_open)
    fast = outcome(value, *spec)
    general = outcome(np.asarray(value) if abs(value) < 2 ** 62 else value, *spec)  # an array: the general path
    assert fast[0] == general[0]
    if fast[0] == "ok":
        assert fast[1].dtype == general[1].dtype == np.float64 and fast[1].shape == () and fast[1] == general[1]


def test_the_short_path_keeps_the_messages():
    with pytest.raises(ParameterError, match=r"Block: parameter p = 5.0 must be <= 2.0 m"):
        _check_value(Block(), "p", 5.0, (), False, "m", None, 2.0, False, False)
    with pytest.raises(ParameterError, match=r"Block: parameter p = 2.5 must be an integer"):
        _check_value(Block(), "p", 2.5, (), True, None, None, None, False, False)
    with pytest.raises(ParameterError, match=r"Block: parameter p = inf must be finite"):
        _check_value(Block(), "p", float("inf"), (), False, None, 0.0, None, True, False)
