"""Lookup1D / Lookup2D at and between breakpoints, against numpy and scipy, and their refusals."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.interpolate import RegularGridInterpolator

from blocks import BlockError, Lookup1D, Lookup2D, ParameterError

BP, TAB = [0.0, 1.0, 3.0, 4.0], [1.0, 3.0, -1.0, 0.0]


def y(block, **u):
    return block.evaluate(**u)["y"]


def test_at_the_breakpoints_every_method_gives_the_table():
    for method in ("linear", "nearest", "hold"):
        lk = Lookup1D(BP, TAB, method)
        assert [y(lk, u=[b])[0] for b in BP] == TAB


def test_between_breakpoints_by_hand():
    lin, near, hold = (Lookup1D(BP, TAB, m) for m in ("linear", "nearest", "hold"))
    assert y(lin, u=[0.25])[0] == 1.5 and y(lin, u=[2.0])[0] == 1.0
    assert y(near, u=[0.49])[0] == 1.0 and y(near, u=[0.5])[0] == 3.0 and y(near, u=[2.1])[0] == -1.0
    assert y(hold, u=[0.99])[0] == 1.0 and y(hold, u=[2.9])[0] == 3.0 and y(hold, u=[3.5])[0] == -1.0


def test_outside_clip_holds_the_ends_and_linear_extends_the_end_segments():
    clip, ext = Lookup1D(BP, TAB), Lookup1D(BP, TAB, extrapolation="linear")
    assert y(clip, u=[-2.0])[0] == 1.0 and y(clip, u=[9.0])[0] == 0.0
    assert y(ext, u=[-2.0])[0] == 1.0 - 2 * 2.0 and y(ext, u=[6.0])[0] == 2.0


@settings(max_examples=60, deadline=None)
@given(st.floats(-5.0, 10.0, allow_nan=False))
def test_linear_clipped_is_numpy_interp(u):
    assert y(Lookup1D(BP, TAB), u=[u])[0] == pytest.approx(np.interp(u, BP, TAB), abs=1e-12)


def test_a_table_of_columns_gives_a_vector_output():
    lk = Lookup1D([0, 1], [[0, 10], [1, 20]])
    np.testing.assert_allclose(y(lk, u=[0.5]), [0.5, 15.0])


R, C = [0.0, 1.0, 2.0], [-1.0, 0.0, 2.0, 5.0]
T2 = np.arange(12.0).reshape(3, 4) ** 1.5


@settings(max_examples=60, deadline=None)
@given(st.floats(-1.0, 3.0, allow_nan=False), st.floats(-2.0, 6.0, allow_nan=False))
def test_bilinear_is_scipys_regular_grid_interpolator(a, b):
    ref = RegularGridInterpolator((R, C), T2)((min(max(a, 0.0), 2.0), min(max(b, -1.0), 5.0)))
    assert y(Lookup2D(R, C, T2), u1=[a], u2=[b])[0] == pytest.approx(float(ref), abs=1e-9)
    ext = RegularGridInterpolator((R, C), T2, bounds_error=False, fill_value=None)((a, b))
    assert y(Lookup2D(R, C, T2, extrapolation="linear"), u1=[a], u2=[b])[0] == pytest.approx(float(ext), abs=1e-9)


def test_2d_at_grid_points_and_nearest_hold():
    lin, near, hold = (Lookup2D(R, C, T2, m) for m in ("linear", "nearest", "hold"))
    for i, a in enumerate(R):
        for j, b in enumerate(C):
            assert y(lin, u1=[a], u2=[b])[0] == pytest.approx(T2[i, j], abs=1e-12)
    assert y(near, u1=[0.6], u2=[1.2])[0] == T2[1, 2]
    assert y(hold, u1=[0.6], u2=[1.2])[0] == T2[0, 1]


@pytest.mark.parametrize("make,err,match", [
    (lambda: Lookup1D([0, 0, 1], [1, 2, 3]), BlockError,
     r"Lookup1D: breakpoints = \[0.0, 0.0, 1.0\] must hold at least 2 strictly increasing values"),
    (lambda: Lookup1D([0], [1]), BlockError, r"Lookup1D: breakpoints = \[0.0\] must hold at least 2"),
    (lambda: Lookup1D([0, 1], [1, 2, 3]), BlockError,
     r"Lookup1D: table of shape \(3,\) does not match 2 breakpoints \(expected \(2,\) or \(2, k\)\)"),
    (lambda: Lookup1D([0, 1], [1, float("nan")]), ParameterError, r"Lookup1D: parameter table = .* must be finite"),
    (lambda: Lookup1D(method="cubic"), BlockError,
     r"Lookup1D: method = 'cubic' must be one of \('linear', 'nearest', 'hold'\)"),
    (lambda: Lookup1D(extrapolation="wrap"), BlockError, r"Lookup1D: extrapolation = 'wrap' must be one of"),
    (lambda: Lookup1D(method="hold", extrapolation="linear"), BlockError,
     r"Lookup1D: extrapolation 'linear' needs method 'linear' \(got method 'hold'\); use extrapolation 'clip'"),
    (lambda: Lookup2D(R, C, np.zeros((4, 3))), BlockError,
     r"Lookup2D: table of shape \(4, 3\) does not match the breakpoints \(expected \(3, 4\)\)"),
    (lambda: Lookup2D([1, 0], C, T2), BlockError, r"Lookup2D: row_breakpoints = \[1.0, 0.0\] must hold"),
])
def test_refusals(make, err, match):
    with pytest.raises(err, match=match):
        make()
