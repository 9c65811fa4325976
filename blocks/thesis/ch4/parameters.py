"""Chapter 4's controller parameters (section 4.4) and their checks."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["THESIS_GAINS", "DEFAULT_TS", "N_STATES", "N_INPUTS", "check_vector", "vector_floats", "check_scalar",
           "check_matrix", "check_psd", "check_C", "check_reaching", "check_discretisation"]

#: Controller parameters of section 4.4 (q_s, Q read as 2x2; limits (4.27)).
THESIS_GAINS = {
    "C": ((1.0, 1.4, 0.0), (0.0, 2.4, 1.0)),
    "q_s": ((3.0, 0.0), (0.0, 6.0)),
    "eps": ((1e-3, 0.0), (0.0, 1e-3)),
    "Np": 4,
    "Nc": 3,
    "Q": ((5.0, 0.0), (0.0, 5.0)),
    "R": ((1e-3, 0.0), (0.0, 1e-3)),
    "u_max": (0.4, 1.8),
    "u_min": (-0.4, -1.8),
}

#: Sample time [s]; the thesis gives none.  0.05 keeps 1 - q_s Ts = 0.7 > 0 and
#: makes H'QH (about 5 Ts^2 = 1.3e-2) dominate R = 1e-3 in (4.25).
DEFAULT_TS = 0.05

N_STATES, N_INPUTS = 3, 2  # error states (x_e, y_e, theta_e), inputs (v, w)
_N, _M = N_STATES, N_INPUTS


def check_vector(value, n, name):
    """Finite float vector of length n, or ValueError naming ``name``."""
    v = np.asarray(value, dtype=float)
    if v.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},), got shape {v.shape}: {value!r}")
    if not all(map(math.isfinite, v.tolist())):  # (np.all(np.isfinite(v)) costs 5 us a call)
        raise ValueError(f"{name} must be finite, got {value!r}")
    return v


_REALS = frozenset((float, int, np.float64))  # the element types vector_floats takes as they are


def vector_floats(value, n, name):
    """check_vector's vector as a list of n Python floats; a list or tuple of ints and floats,
    or a float array of shape (n,), without building an array (the per-sample path)."""
    kind = type(value)
    if kind is np.ndarray and value.dtype == np.float64 and value.shape == (n,):
        out = value.tolist()
    elif (kind is list or kind is tuple) and len(value) == n and _REALS.issuperset(map(type, value)):
        out = list(map(float, value))
    else:
        return check_vector(value, n, name).tolist()
    if not all(map(math.isfinite, out)):
        check_vector(value, n, name)  # raises, naming ``name``
    return out


def check_scalar(value, name, *, positive=False):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(x) or (positive and x <= 0.0):
        kind = "a positive finite" if positive else "a finite"
        raise ValueError(f"{name} must be {kind} number, got {value!r}")
    return x


def check_matrix(value, n, name, *, full=None):
    """n x n matrix from a scalar (s I), a length-n diagonal, a flat length-n^2
    row-major array (the thesis' ``diag[3,0,0,6]``) or an n x n array; a
    ``full`` x ``full`` array is also accepted when ``full`` is given."""
    a = np.asarray(value, dtype=float)
    if a.ndim == 0:
        m = float(a) * np.eye(n)
    elif a.shape == (n,):
        m = np.diag(a)
    elif a.shape == (n * n,):
        m = a.reshape(n, n).copy()
    elif a.shape == (n, n) or (full is not None and a.shape == (full, full)):
        m = a.copy()
    else:
        allowed = f"a scalar, ({n},), ({n * n},) or ({n}, {n})"
        if full is not None:
            allowed += f" or ({full}, {full})"
        raise ValueError(f"{name} must be {allowed}; got shape {a.shape}: {value!r}")
    if not np.all(np.isfinite(m)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return m


def check_psd(m, name, *, definite=False):
    """Check m symmetric positive (semi-)definite; ValueError naming ``name``."""
    if not np.allclose(m, m.T, rtol=1e-12, atol=1e-14 * max(1.0, np.abs(m).max())):
        raise ValueError(f"{name} must be symmetric, got {m.tolist()}")
    lam = np.linalg.eigvalsh(0.5 * (m + m.T))
    tol = 1e-12 * max(1.0, np.abs(lam).max())
    if lam.min() < -tol or (definite and lam.min() <= tol):
        kind = "positive definite" if definite else "positive semidefinite"
        raise ValueError(f"{name} must be {kind}; eigenvalues {lam.tolist()} of {m.tolist()}")
    return 0.5 * (m + m.T)


def check_C(C):
    c = np.asarray(C, dtype=float)
    if c.shape != (_M, _N):
        raise ValueError(f"C must have shape ({_M}, {_N}), got shape {c.shape}: {C!r}")
    if not np.all(np.isfinite(c)):
        raise ValueError(f"C must be finite, got {C!r}")
    return c.copy()


def check_reaching(q_s, eps, Ts):
    """q_s, eps as 2x2 PSD matrices with 1 - q_s Ts > 0 (all eigenvalues)."""
    q = check_psd(check_matrix(q_s, _M, "q_s"), "q_s")
    e = check_psd(check_matrix(eps, _M, "eps"), "eps")
    if np.linalg.eigvalsh(q).max() * Ts >= 1.0:
        raise ValueError(
            f"q_s={q.tolist()} with Ts={Ts} violates 1 - q_s Ts > 0 of (4.15): "
            f"need every eigenvalue of q_s below 1/Ts={1.0 / Ts:g}"
        )
    return q, e


def check_discretisation(discretisation):
    if discretisation not in ("euler", "zoh"):
        raise ValueError(f"discretisation must be 'euler' or 'zoh', got {discretisation!r}")
    return discretisation
