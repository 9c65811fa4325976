"""Error indices against hand-derived values."""

import numpy as np
import pytest
from hypothesis import given, strategies as st

from diagrams import metrics as m


def test_constant_error_by_hand():
    t = np.linspace(0.0, 4.0, 401)
    e = np.column_stack([np.full_like(t, 0.5), np.full_like(t, -2.0)])
    assert m.iae(t, e).tolist() == pytest.approx([2.0, 8.0])
    assert m.itae(t, e).tolist() == pytest.approx([0.5 * 8.0, 2.0 * 8.0])
    assert m.ise(t, e).tolist() == pytest.approx([1.0, 16.0])
    assert m.itse(t, e).tolist() == pytest.approx([0.25 * 8.0, 4.0 * 8.0])
    assert m.mse(t, e).tolist() == pytest.approx([0.25, 4.0])
    assert m.rmse(t, e).tolist() == pytest.approx([0.5, 2.0])


def test_linear_error_is_integrated_exactly_by_the_trapezoid():
    t = np.linspace(0.0, 2.0, 11)
    assert m.iae(t, t)[0] == pytest.approx(2.0)          # int_0^2 t dt
    assert m.itae(t, t)[0] == pytest.approx(8 / 3, rel=1e-2)  # int t^2 dt, trapezoid error O(h^2)


def test_sum_over_samples_form():
    t = np.array([0.0, 1.0, 2.0])
    e = np.array([1.0, -2.0, 3.0])
    assert m.iae(t, e, discrete=True)[0] == 6.0
    assert m.itae(t, e, discrete=True)[0] == 0 + 2 + 6
    assert m.ise(t, e, discrete=True)[0] == 14.0
    assert m.itse(t, e, discrete=True)[0] == 0 + 4 + 18
    assert m.mse(t, e, discrete=True)[0] == pytest.approx(14 / 3)


@given(st.lists(st.floats(-1e3, 1e3), min_size=2, max_size=50))
def test_rmse_squared_is_mse_and_iae_nonnegative(values):
    t = np.arange(len(values), dtype=float)
    e = np.array(values)
    assert m.rmse(t, e)[0] ** 2 == pytest.approx(m.mse(t, e)[0], rel=1e-9, abs=1e-9)
    assert m.iae(t, e)[0] >= 0 and m.ise(t, e, discrete=True)[0] >= 0


def test_total_variation():
    assert m.total_variation([0, 1, -1, 2]).tolist() == [6.0]


@pytest.mark.parametrize("call, message", [
    (lambda: m.iae([0, 1, 2], [1, 2]), "error signal has 2 samples but the time vector has 3"),
    (lambda: m.iae([0], [1]), "at least two samples"),
    (lambda: m.indices([0, 1], [1, 1], ("IAE", "XYZ")), "unknown error index 'XYZ'"),
])
def test_errors(call, message):
    with pytest.raises(ValueError, match=message):
        call()
