"""Oustaloup's rational approximation of s^alpha on [wb, wh]: as zeros, poles and gain, python-control
systems, and a streaming operator (the Tustin discretisation)."""

from __future__ import annotations

import numpy as np

from .base import FractionalOperator, _check_alpha, _check_int, _check_positive


def _check_band(wb, wh, n):
    wb = _check_positive("wb", wb)
    wh = _check_positive("wh", wh)
    if not wh > wb:
        raise ValueError(f"wh must be > wb = {wb!r}, got {wh!r}")
    return wb, wh, _check_int("n", n, 1)


def oustaloup_zpk(alpha, wb, wh, n):
    """Oustaloup's recursive approximation of s^alpha on [wb, wh] with n poles:

        G(s) = K prod_{k=1}^n (s + z_k) / (s + p_k),   K = wh^alpha,
        z_k = wb (wh/wb)^((2k - 1 - alpha) / 2n),   p_k = wb (wh/wb)^((2k - 1 + alpha) / 2n),
    |G(jw)| ~ w^alpha, arg G ~ alpha pi/2 inside the band, G(0) = wb^alpha, G(inf) = wh^alpha.
    Returns (zeros, poles, gain) with zeros = -z_k, poles = -p_k.
    """
    alpha = _check_alpha(alpha)
    wb, wh, n = _check_band(wb, wh, n)
    k = np.arange(1, n + 1)
    r = wh / wb
    return -wb * r ** ((2 * k - 1 - alpha) / (2 * n)), -wb * r ** ((2 * k - 1 + alpha) / (2 * n)), wh ** alpha


def oustaloup_tf(alpha, wb, wh, n):
    """Oustaloup's approximation as a python-control TransferFunction (ill-conditioned for large n)."""
    import control

    z, p, k = oustaloup_zpk(alpha, wb, wh, n)
    return control.tf(k * np.poly(z), np.poly(p))


def oustaloup_ss(alpha, wb, wh, n):
    """Oustaloup's approximation as a StateSpace: a cascade of (s + z_k)/(s + p_k) sections.

    (s + z)/(s + p) = 1 + (z - p)/(s + p): section k has x_k' = -p_k x_k + v_{k-1} and output
    v_k = (z_k - p_k) x_k + v_{k-1}, with v_0 = K u and y = v_n.  A is lower triangular with
    the poles on its diagonal, which keeps it well conditioned for any n.
    """
    import control

    z, p, k = oustaloup_zpk(alpha, wb, wh, n)
    zk, pk = -z, -p
    c = zk - pk
    A = np.diag(-pk)
    A += np.tril(np.broadcast_to(c, (n, n)), -1)
    B = np.full((n, 1), k)
    C = c.reshape(1, n)
    D = np.array([[k]])
    return control.ss(A, B, C, D)


def oustaloup_discrete(alpha, wb, wh, n, h, prewarp=None):
    """Tustin discretisation (control.sample_system) of :func:`oustaloup_ss`, step h."""
    import control

    h = _check_positive("h", h)
    if prewarp is not None:
        prewarp = _check_positive("prewarp", prewarp)
    return control.sample_system(oustaloup_ss(alpha, wb, wh, n), h, method="tustin",
                                 prewarp_frequency=prewarp)


class OustaloupFilter(FractionalOperator):
    """Streaming Oustaloup filter: x_{k+1} = Ad x_k + Bd u_k, y_k = Cd x_k + Dd u_k.

    (Ad, Bd, Cd, Dd) from :func:`oustaloup_discrete`; u = f for integrals and RL derivatives,
    u = f - f_0 for Caputo derivatives.  The output at k = 0 is the filter's (Dd u_0).
    The approximation holds for 1/wh << t << 1/wb (and wh well below pi/h).
    """

    method = "oustaloup"

    def __init__(self, alpha, h, definition="rl", wb=1e-3, wh=1e3, n=12, prewarp=None):
        super().__init__(alpha, h, definition)
        self.wb, self.wh, self.n = _check_band(wb, wh, n)
        sysd = oustaloup_discrete(self.alpha, self.wb, self.wh, self.n, self.h, prewarp)
        self.system = sysd
        self._ad = np.asarray(sysd.A)
        self._bd = np.asarray(sysd.B)[:, 0]
        self._cd = np.asarray(sysd.C)[0]
        self._dd = float(np.asarray(sysd.D)[0, 0])

    def _clear(self):
        self._x = None

    def _start(self, x):
        if isinstance(x, float):
            self._x, self._bb = np.zeros(self.n), self._bd
        else:
            self._x, self._bb = np.zeros((self.n, x.size)), self._bd[:, None]

    def _first(self, x):
        return self._step(x, 0)

    def _step(self, x, n):
        u = x - self._f0 if self.caputo else x
        y = self._cd @ self._x + self._dd * u
        self._x = self._ad @ self._x + self._bb * u
        return y


# ----------------------------------------------------------------------------- factory
