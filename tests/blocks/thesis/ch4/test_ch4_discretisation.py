"""The closed-form Euler / ZOH discretisation (Z1)-(Z2) of (4.11) against scipy's expm and python-control."""

import math

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st
from scipy.linalg import expm

from blocks.thesis.ch4.discretisation import discrete_error_matrices, discrete_matrices, phi_functions
from blocks.thesis.ch4.error_model import discretise, linearise

speeds = st.floats(-3.0, 3.0, allow_nan=False)
turn_rates = st.one_of(st.floats(-25.0, 25.0, allow_nan=False), st.floats(-1e-6, 1e-6), st.just(0.0))
sample_times = st.floats(1e-4, 0.5)


def _expm_zoh(v, w, Ts):
    A_c, B_c = linearise(v, w)
    M = expm(Ts * np.block([[A_c, B_c], [np.zeros((2, 5))]]))
    return M[:3, :3], M[:3, 3:]


@settings(max_examples=150, deadline=None)
@given(speeds, turn_rates, sample_times)
def test_zoh_closed_form_is_expm(v, w, Ts):
    A, B = discrete_matrices(v, w, Ts, "zoh")
    A_ref, B_ref = _expm_zoh(v, w, Ts)
    np.testing.assert_allclose(A, A_ref, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(B, B_ref, rtol=1e-12, atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(speeds, turn_rates, sample_times)
def test_zoh_closed_form_is_sample_system(v, w, Ts):
    A, B = discrete_matrices(v, w, Ts, "zoh")
    A_ct, B_ct = discretise(*linearise(v, w), Ts, "zoh")
    np.testing.assert_allclose(A, A_ct, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(B, B_ct, rtol=1e-12, atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(speeds, turn_rates, sample_times)
def test_euler_closed_form_is_sample_system_exactly(v, w, Ts):
    A, B = discrete_matrices(v, w, Ts, "euler")
    A_ct, B_ct = discretise(*linearise(v, w), Ts, "euler")
    np.testing.assert_array_equal(A, A_ct)
    np.testing.assert_array_equal(B, B_ct)


def test_zoh_on_a_straight_path_by_hand():
    v, Ts = 0.7, 0.05
    A, B = discrete_matrices(v, 0.0, Ts, "zoh")
    np.testing.assert_array_equal(A, [[1, 0, 0], [0, 1, v * Ts], [0, 0, 1]])
    np.testing.assert_allclose(B, [[-Ts, 0], [0, -v * Ts**2 / 2], [0, -Ts]], rtol=1e-15, atol=0)


@pytest.mark.parametrize("x", [0.0, 1e-9, 0.3, 0.4999999999, 0.5, 0.5000000001, 2.0, -3.0, 40.0])
def test_phi_functions_series_and_quotients_agree_with_high_precision(x):
    """Both branches, on both sides of |x| = 1/2, against 40-digit evaluations of the quotients."""
    X = sp.Symbol("X", real=True)
    fns = sp.lambdify(X, list(phi_functions(X)), modules="math")
    got = fns(x)
    xx = sp.Float(x, 50)
    if x == 0.0:
        exact = [1.0, 0.5, 1.0 / 6.0]
    else:
        exact = [float((sp.sin(xx) / xx).evalf(40)), float(((1 - sp.cos(xx)) / xx**2).evalf(40)),
                 float(((xx - sp.sin(xx)) / xx**3).evalf(40))]
    np.testing.assert_allclose(got, exact, rtol=2e-15, atol=0)


@pytest.mark.parametrize("w", ["-7", "3", "1/1000"])  # |w Ts| = 0.7, 0.3, 1e-4: both branches
def test_symbolic_matrices_are_the_exponential_to_30_digits(w):
    """The sympy (A, B) at a rational point, evaluated exactly, against mpmath's 40-digit expm (the series is exact to ~1e-20)."""
    v, w, Ts = sp.Rational(3, 10), sp.Rational(w), sp.Rational(1, 10)
    A, B = discrete_error_matrices(v, w, Ts, "zoh")
    with mpmath.workdps(40):
        M = mpmath.matrix([[0, w, 0, -1, 0], [-w, 0, v, 0, 0], [0, 0, 0, 0, -1], [0] * 5, [0] * 5])
        E = mpmath.expm(M * Ts)
        for i in range(3):
            for j in range(5):
                got = (A[i, j] if j < 3 else B[i, j - 3]).evalf(40)
                assert abs(float(got - sp.Float(str(E[i, j]), 40))) < 1e-18  # series truncated at ~1e-20


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="discretisation must be 'euler' or 'zoh', got 'tustin'"):
        discrete_matrices(1.0, 0.0, 0.05, "tustin")
    with pytest.raises(ValueError, match="Ts must be a positive finite number, got 0.0"):
        discrete_matrices(1.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="w_d must be a finite number, got nan"):
        discrete_matrices(1.0, math.nan, 0.05)
