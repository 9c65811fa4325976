"""The Grunwald-Letnikov operator, O(h), full memory: thesis (1.4)."""

from __future__ import annotations

import numpy as np

from .base import FractionalOperator, _History
from .weights import _gl_weights


class GrunwaldLetnikov(FractionalOperator):
    """Grunwald-Letnikov, full memory, first order                              thesis (1.4).

    y_n = h^-alpha sum_{j=0}^n w_j f_{n-j},  w_0 = 1, w_j = w_{j-1} (1 - (alpha + 1)/j).
    This is the RL operator; Caputo uses f_j - f_0 in place of f_j.
    """

    method = "gl"

    def __init__(self, alpha, h, definition="rl"):
        self._w = self._wsum = np.empty(0)
        super().__init__(alpha, h, definition)

    def _clear(self):
        self._hist = None

    def _start(self, x):
        self._hist = _History(self._width(x))
        self._hist.push(x)

    def _step(self, x, n):
        self._hist.push(x)
        if n >= len(self._w):
            self._w = _gl_weights(self.alpha, max(2 * n, 1024))
            self._wsum = np.cumsum(self._w)
        y = self._w[:n + 1] @ self._hist.recent(n + 1)
        if self.caputo:
            y = y - self._wsum[n] * self._f0
        return self.h ** -self.alpha * y
