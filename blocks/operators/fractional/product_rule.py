"""The product rules: exact D^alpha of the piecewise-linear interpolant of the samples (trapezoidal for
integrals, L1 for derivatives), full memory."""

from __future__ import annotations

import numpy as np
from scipy import special

from .base import FractionalOperator, _History
from .weights import _l1_weights, _trapezoid_weights


class ProductRule(FractionalOperator):
    """D^alpha of the piecewise-linear interpolant of the samples, exactly; full memory.

    alpha < 0 (beta = -alpha), trapezoidal product rule, O(h^2):
        y_n = h^beta / Gamma(beta + 2) [sum_{k=0}^{n-1} c_k f_{n-k} + a_n f_0]
    alpha > 0, L1 rule, O(h^(2 - alpha)):
        Caputo  y_n = h^-alpha / Gamma(2 - alpha) sum_{k=0}^{n-1} b_k (f_{n-k} - f_{n-k-1})
        RL      adds f_0 t_n^-alpha / Gamma(1 - alpha)
    with c, a, b from :func:`_trapezoid_weights` and :func:`_l1_weights`.
    """

    method = "l1"

    def __init__(self, alpha, h, definition="rl"):
        self._c = np.empty(0)
        super().__init__(alpha, h, definition)
        a = self.alpha
        self._scale = self.h ** -a * special.rgamma(2 - a)  # h^beta/G(beta+2) or h^-a/G(2-a)
        self._rl = self.h ** -a * special.rgamma(1 - a)     # t_n^-a/G(1-a) = n^-a * this

    def _grow(self, n):
        if self.alpha < 0:
            self._c, self._a = _trapezoid_weights(-self.alpha, n)
        else:
            self._c = _l1_weights(1.0 - self.alpha, n)

    def _clear(self):
        self._hist, self._prev = None, None

    def _start(self, x):
        self._hist = _History(self._width(x))
        if self.alpha < 0:
            self._hist.push(x)
        self._prev = x

    def _step(self, x, n):
        if n >= len(self._c):
            self._grow(max(2 * n, 1024))
        if self.alpha < 0:
            self._hist.push(x)
            return self._scale * (self._c[:n] @ self._hist.recent(n) + self._a[n] * self._f0)
        self._hist.push(x - self._prev)
        self._prev = x
        y = self._scale * (self._c[:n] @ self._hist.recent(n))
        if not self.caputo:
            y = y + self._rl * n ** -self.alpha * self._f0
        return y


# ----------------------------------------------------------------------------- sums of exponentials
