"""Closed-form discretisation of chapter 4's linearised error model (4.11)-(4.13).

The linear model (4.11) at the operating point (v_d, w_d) is

    A_c = [[0, w, 0], [-w, 0, v], [0, 0, 0]],   B_c = [[-1, 0], [0, 0], [0, -1]]

(v = v_d, w = w_d).  Its sampled forms at Ts = T have closed forms, derived here once
and written as sympy expressions (:func:`discrete_error_matrices`); the numeric
(A, B) that DSM and DPSM rebuild at every sample are these expressions lambdified
(:func:`discrete_matrices`), not python-control's ``sample_system`` (1.9 ms a call,
the bottleneck of the chapter-4 scenarios).

Euler, the thesis' (4.13):  A = I + A_c T,  B = B_c T.

Zero-order hold:  A = exp(A_c T),  B = int_0^T exp(A_c s) ds B_c.  Write x = w T and

    phi1(x) = sin(x)/x,   phi2(x) = (1 - cos x)/x^2,   phi3(x) = (x - sin x)/x^3

(entire functions, phi1(0) = 1, phi2(0) = 1/2, phi3(0) = 1/6).  A_c is block
triangular: its upper-left 2x2 block Omega = [[0, w], [-w, 0]] generates a rotation,
exp(Omega s) = [[cos ws, sin ws], [-sin ws, cos ws]], and theta_e is constant in the
free motion and feeds y_e through b = [0, v]'.  Hence

    exp(A_c T) = [[exp(Omega T), int_0^T exp(Omega s) ds b], [0, 1]]

               = [[ cos x, sin x, v T x phi2(x)],
                  [-sin x, cos x, v T phi1(x)  ],                              (Z1)
                  [ 0,     0,     1            ]],

since int_0^T exp(Omega s) ds = T [[phi1, x phi2], [-x phi2, phi1]].  Integrating
(Z1) once more, int_0^T exp(A_c s) ds has the same upper-left block, the third column
[v T^2 x phi3, v T^2 phi2, T]', and B = (that) B_c picks minus its first and third
columns:

    B = [[-T phi1(x),   -v T^2 x phi3(x)],
         [ T x phi2(x), -v T^2 phi2(x)  ],                                    (Z2)
         [ 0,           -T              ]].

At w = 0 (a straight desired path) (Z1)-(Z2) give A = [[1, 0, 0], [0, 1, vT], [0, 0, 1]],
B = [[-T, 0], [0, -vT^2/2], [0, -T]], the Taylor series of exp terminating.

Numerics: phi1..phi3 are evaluated by their Taylor series for |x| < 1/2 (seven
terms: truncation below 1e-17 relative; (x - sin x) would lose digits to
cancellation there) and by the quotients above otherwise, with the divisor kept
at least 1/2 inside the quotients so that no branch, evaluated eagerly after
common-subexpression elimination, divides by zero.  The test holds them to
``scipy.linalg.expm`` and ``control.sample_system`` to 1e-12 at random (v, w, T).
"""

from __future__ import annotations

import functools

import numpy as np
import sympy as sp

from .parameters import check_discretisation, check_scalar

__all__ = ["SERIES_BELOW", "phi_functions", "discrete_error_matrices", "discrete_matrices"]

#: |x| = |w Ts| below which phi1..phi3 are taken from their Taylor series.
SERIES_BELOW = sp.Rational(1, 2)
_TERMS = 7


def _series(x, first_factorial):
    """sum_k (-1)^k x^(2k) / (2k + first_factorial)!, k = 0.._TERMS-1, in Horner form."""
    x2 = x * x
    acc = sp.S.Zero
    for k in reversed(range(_TERMS)):
        acc = sp.Integer(-1) ** k / sp.factorial(2 * k + first_factorial) + x2 * acc
    return acc


def phi_functions(x):
    """(phi1, phi2, phi3)(x) of (Z1)-(Z2) as sympy expressions: series for |x| < 1/2, quotients otherwise."""
    small = sp.Abs(x) < SERIES_BELOW
    xs = sp.Piecewise((SERIES_BELOW, small), (x, True))  # never 0 inside the quotients
    closed = (sp.sin(xs) / xs, 2 * sp.sin(xs / 2) ** 2 / xs**2, (xs - sp.sin(xs)) / xs**3)
    return tuple(sp.Piecewise((_series(x, n), small), (c, True)) for n, c in zip((1, 2, 3), closed))


def _matrices(v, w, x, Ts, method):
    if method == "euler":
        A = sp.Matrix([[1, x, 0], [-x, 1, v * Ts], [0, 0, 1]])
        B = sp.Matrix([[-Ts, 0], [0, 0], [0, -Ts]])
        return A, B
    p1, p2, p3 = phi_functions(x)
    c, s = sp.cos(x), sp.sin(x)
    A = sp.Matrix([[c, s, v * Ts * x * p2], [-s, c, v * Ts * p1], [0, 0, 1]])
    B = sp.Matrix([[-Ts * p1, -v * Ts**2 * x * p3], [Ts * x * p2, -v * Ts**2 * p2], [0, -Ts]])
    return A, B


def discrete_error_matrices(v, w, Ts, method="euler"):
    """(A, B) of (4.13) as sympy matrices of the operating point (v, w) = (v_d, w_d) and Ts:
    Euler ``A = I + A_c Ts, B = B_c Ts`` or the zero-order hold (Z1)-(Z2), x = w Ts."""
    return _matrices(v, w, w * Ts, Ts, check_discretisation(method))


@functools.cache
def _lambdified(method):
    """(v, x, Ts) -> flat (A, B); x = w Ts is passed in (shorter code than w Ts spelt out)."""
    v, w, x, Ts = sp.symbols("v w x Ts", real=True)
    A, B = _matrices(v, w, x, Ts, method)
    return sp.lambdify((v, x, Ts), list(A) + list(B), modules="math", cse=True, docstring_limit=0)


def discrete_matrices(v_d, w_d, Ts, method="euler"):
    """Numeric (A, B) of (4.13) at (v_d, w_d), sampled at Ts (closed forms (Z1)-(Z2) for "zoh")."""
    v = check_scalar(v_d, "v_d")
    w = check_scalar(w_d, "w_d")
    T = check_scalar(Ts, "Ts", positive=True)
    flat = _lambdified(check_discretisation(method))(v, w * T, T)
    return np.array(flat[:9], dtype=float).reshape(3, 3), np.array(flat[9:], dtype=float).reshape(3, 2)
