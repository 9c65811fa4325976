"""The product rule with the kernel beyond the last step a sum of exponentials: O(number of exponentials)
a step, to ~1e-10 of :class:`~.product_rule.ProductRule`."""

from __future__ import annotations

import numpy as np
from scipy import special

from .base import FractionalOperator, _check_positive, _check_tol
from .soe import SOERealization, soe_kernel
from .weights import _psi


class FastProductRule(FractionalOperator):
    """:class:`ProductRule` at O(n_exp) per step (fast L1 / fast trapezoid, Jiang et al. 2017).

    Split the operator at t_{n-1}.  The last step [t_{n-1}, t_n] is done exactly:
        alpha < 0:  h^beta / Gamma(beta + 2) (f_n + beta f_{n-1})
        alpha > 0:  h^-alpha / Gamma(2 - alpha) (f_n - f_{n-1})
    and the history [0, t_{n-1}], where t_n - s >= h, uses K(t) ~ sum_i w_i exp(-s_i t) on
    [h, t_max] (:func:`soe_kernel`).  With g the interpolant (alpha < 0) or its slope
    (alpha > 0), U_i(n) = int_0^{t_{n-1}} exp(-s_i (t_n - s)) g(s) ds obeys, with z = s_i h,
        U_i(n+1) = e^-z U_i(n) + e^-z h [(psi0 - psi1) f_n + psi1 f_{n-1}]      (alpha < 0)
        U_i(n+1) = e^-z U_i(n) + e^-z psi0 (f_n - f_{n-1})                     (alpha > 0)
    (psi from :func:`_psi`) and y_n = local + sum_i w_i U_i(n) (+ the RL term f_0 t^-a/G(1-a)).
    Past t_max the kernel's relative error stays near tol up to ~2 t_max, then grows: ~1e-9
    at 5 t_max, ~1e-7 at 10 t_max, ~1e-3 at 100 t_max (tol = 1e-10).  Default t_max = 1e6 h.
    """

    method = "soe"

    def __init__(self, alpha, h, definition="rl", t_max=None, tol=1e-10):
        super().__init__(alpha, h, definition)
        h = self.h
        self.t_max = 1e6 * h if t_max is None else _check_positive("t_max", t_max)
        if not self.t_max > h:
            raise ValueError(f"t_max must be > h = {h!r}, got {t_max!r}")
        self.tol = _check_tol(tol)
        a = self.alpha
        self.kernel = None
        if a == 0:
            return
        beta = -a if a < 0 else 1.0 - a
        self.kernel = soe_kernel(beta, h, self.t_max, self.tol)
        s = self.kernel.poles
        e = np.exp(-s * h)
        psi0, psi1 = _psi(s * h)
        self._w = self.kernel.weights
        self._e = e
        if a < 0:
            self._beta = beta
            self._loc = h ** beta * special.rgamma(beta + 2)
            self._q0, self._q1 = e * h * (psi0 - psi1), e * h * psi1
        else:
            self._loc = h ** -a * special.rgamma(2 - a)
            self._q0 = e * psi0
            self._rl = special.rgamma(1 - a) * h ** -a

    def step_coefficients(self) -> tuple:
        """``(w, e^-z, q0, local)`` of the recursion above (derivatives, alpha > 0: ``q0 = e^-z psi0``,
        ``local = h^-alpha / Gamma(2 - alpha)``; integrals: ``q0 = e^-z h (psi0 - psi1)``, ``local =
        h^beta / Gamma(beta + 2)``), for a model that writes the same step as equations (chapter 3's
        controller); None for alpha = 0."""
        if self.kernel is None:
            return None
        return self._w, self._e, self._q0, self._loc

    def realization(self) -> SOERealization:
        """The continuous-time system with the same kernel (t_min = h)."""
        return SOERealization(self.alpha, self.h, self.t_max, self.tol)

    def _clear(self):
        self._u = self._prev = self._prev2 = self._dprev = None

    def _start(self, x):
        n = len(self._w)
        if isinstance(x, float):
            self._u = np.zeros(n)
            self._eb, self._q0b = self._e, self._q0
            self._q1b = self._q1 if self.alpha < 0 else None
        else:
            self._u = np.zeros((n, x.size))
            self._eb, self._q0b = self._e[:, None], self._q0[:, None]
            self._q1b = self._q1[:, None] if self.alpha < 0 else None
        self._prev = x

    def _step(self, x, n):
        u = self._u
        if self.alpha < 0:
            if n >= 2:
                u *= self._eb
                u += self._q0b * self._prev + self._q1b * self._prev2
            y = self._loc * (x + self._beta * self._prev) + self._w @ u
            self._prev2, self._prev = self._prev, x
            return y
        d = x - self._prev
        if n >= 2:
            u *= self._eb
            u += self._q0b * self._dprev
        y = self._loc * d + self._w @ u
        if not self.caputo:
            y = y + self._rl * n ** -self.alpha * self._f0
        self._dprev, self._prev = d, x
        return y


# ----------------------------------------------------------------------------- Oustaloup
