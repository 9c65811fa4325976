"""The convolution weights of the full-memory rules (Grunwald-Letnikov, Lubich's BDF2, the trapezoidal
and L1 product rules) and the exponential integrals of the SOE step."""

from __future__ import annotations

import math

import numpy as np


def _gl_weights(alpha, n):
    """Coefficients of (1 - z)^alpha: w_0 = 1, w_j = w_{j-1} (1 - (alpha + 1) / j)   (1.4)."""
    w = np.ones(n)
    if n > 1:
        w[1:] = np.cumprod(1.0 - (alpha + 1.0) / np.arange(1, n))
    return w


def _bdf2_weights(alpha, n):
    """Coefficients of ((1 - z) + (1 - z)^2 / 2)^alpha = (3/2)^alpha (1 - z)^alpha (1 - z/3)^alpha."""
    a = _gl_weights(alpha, n)
    m = min(n, 48)  # 3^-48 ~ 1e-23: the second factor is exhausted
    b = a[:m] * 3.0 ** -np.arange(m)
    return 1.5 ** alpha * np.convolve(a, b)[:n]


def _binom(p, m):
    """Generalised binomial coefficients C(p, 0..m-1)."""
    c = np.ones(m)
    for j in range(1, m):
        c[j] = c[j - 1] * (p - j + 1) / j
    return c


def _trapezoid_weights(beta, n):
    """Trapezoidal product rule for I^beta (Diethelm's fractional Adams-Moulton weights).

    I^beta f(t_n) ~ h^beta / Gamma(beta + 2) [sum_{k=0}^{n-1} c_k f_{n-k} + a_n f_0], with
    c_0 = 1, c_k = (k+1)^p - 2 k^p + (k-1)^p, a_n = (n-1)^p - (n-1-beta) n^beta, p = beta + 1.
    Large k use the series k^p [(1+x)^p + (1-x)^p - 2] = 2 k^p sum C(p, 2m) x^2m, x = 1/k,
    and n^p [(1-x)^p - 1 + p x] = n^p sum_{m>=2} C(p, m) (-x)^m, free of cancellation.
    Returns (c_0..c_{n-1}, a_0..a_{n-1}).
    """
    p = beta + 1.0
    k = np.arange(n, dtype=float)
    c, a = np.zeros(n), np.zeros(n)
    small = k < 32
    ks = k[small]
    c[small] = (ks + 1) ** p - 2 * ks ** p + np.abs(ks - 1) ** p
    a[small] = np.abs(ks - 1) ** p - (ks - 1 - beta) * ks ** beta
    c[0], a[0] = 1.0, 0.0
    kl = k[~small]
    if kl.size:
        cb = _binom(p, 16)
        x = 1.0 / kl
        c[~small] = 2 * kl ** p * sum(cb[2 * m] * x ** (2 * m) for m in range(1, 8))
        a[~small] = kl ** p * sum(cb[m] * (-x) ** m for m in range(2, 16))
    return c, a


def _l1_weights(q, n):
    """L1 weights b_k = (k+1)^q - k^q = k^q expm1(q log1p(1/k)), b_0 = 1, q = 1 - alpha."""
    k = np.arange(1, n, dtype=float)
    return np.concatenate(([1.0], k ** q * np.expm1(q * np.log1p(1.0 / k))))[:n]


def _psi(z):
    """psi0 = (1 - e^-z)/z and psi1 = (1 - (1+z) e^-z)/z^2, by series for small z."""
    z = np.asarray(z, dtype=float)
    small = z < 0.1
    zs = np.where(small, z, 1.0)
    zl = np.where(small, 1.0, z)
    psi0 = np.where(small, 0.0, -np.expm1(-zl) / zl)
    psi1 = np.where(small, 0.0, (-np.expm1(-zl) - zl * np.exp(-zl)) / zl ** 2)
    s0 = s1 = 0.0
    for k in range(14):
        term = (-zs) ** k / math.factorial(k + 2)
        s0, s1 = s0 + (k + 2) * term, s1 + (k + 1) * term
    return np.where(small, s0, psi0), np.where(small, s1, psi1)
