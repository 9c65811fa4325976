"""A sum of exponentials (SOE) for the kernel t^(beta - 1) / Gamma(beta), and its continuous-time
realisation (:class:`SOERealization`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import special

from .base import _check_alpha, _check_definition, _check_positive, _check_tol, _real
from .weights import _psi


@dataclass(frozen=True, eq=False)
class SumOfExponentials:
    """t^(beta - 1) / Gamma(beta) ~ sum_i weights_i exp(-poles_i t) for t_min <= t <= t_max.

    ``max_rel_error`` is the largest relative error measured on a dense logarithmic grid of
    [t_min, t_max] (<= tol).  Poles [1/s] and weights are positive.
    """

    beta: float
    poles: np.ndarray
    weights: np.ndarray
    t_min: float
    t_max: float
    tol: float
    max_rel_error: float

    def __len__(self):
        return len(self.poles)

    def __call__(self, t):
        """sum_i w_i exp(-s_i t)."""
        t = np.asarray(t, dtype=float)
        return np.exp(-np.multiply.outer(t, self.poles)) @ self.weights

    def exact(self, t):
        """t^(beta - 1) / Gamma(beta)."""
        return np.asarray(t, dtype=float) ** (self.beta - 1) * special.rgamma(self.beta)

    def unresolved_moments(self):
        """(m0, m1) = int_0^t_min t^j [kernel - SOE](t) dt, j = 0, 1: what the SOE misses."""
        b, tm, s, w = self.beta, self.t_min, self.poles, self.weights
        psi0, psi1 = _psi(s * tm)
        m0 = tm ** b * special.rgamma(b + 1) - tm * (w @ psi0)
        m1 = tm ** (b + 1) * special.rgamma(b) / (b + 1) - tm ** 2 * (w @ psi1)
        return float(m0), float(m1)


def _soe_nodes(b, delta, tol, dx):
    """Trapezoidal rule, step dx, for tau^-b = 1/Gamma(b) int e^(b phi - tau e^phi) phi' dx,

    phi(x) = x - e^-x (s = e^phi: exponential decay of the integrand for x -> +inf, double
    exponential for x -> -inf), keeping the nodes that matter for delta <= tau <= 1.
    """
    x_lo = -math.log((math.log(1e3 / tol) + 50.0) / b) - 2.0
    x_hi = math.log(50.0 / delta) + 1.0
    x = np.arange(math.floor(x_lo / dx), math.ceil(x_hi / dx) + 1) * dx
    phi = x - np.exp(-x)
    with np.errstate(under="ignore"):
        om = dx * (1.0 + np.exp(-x)) * np.exp(b * phi) * special.rgamma(b)
    lam = np.exp(phi)
    keep = (lam * delta < 50.0) & (np.cumsum(om) > 1e-3 * tol) & (om > 0)
    return lam[keep], om[keep]


def _gauss_compress(lam, om, k):
    """k-point Gauss rule of the discrete measure sum_j om_j delta(lam_j) (Golub-Welsch).

    Lanczos on diag(lam) from sqrt(om) (full reorthogonalisation) gives the Jacobi matrix;
    its eigenvalues are the nodes, mass * (first eigenvector components)^2 the weights.
    Exact for polynomials of degree < 2k in lam, so exp(-lam tau) is kept to
    ~(lam_max tau / 2)^2k / (2k)!; nodes stay in [min lam, max lam], weights positive.
    """
    mass = float(om.sum())
    q = [np.sqrt(om / mass)]
    diag, off = [], []
    for j in range(k):
        v = lam * q[-1]
        for qq in q:
            v -= (qq @ v) * qq
        diag.append(float(q[-1] @ (lam * q[-1])))
        if j < k - 1:
            off.append(float(np.linalg.norm(v)))
            q.append(v / off[-1])
    nodes, vecs = np.linalg.eigh(np.diag(diag) + np.diag(off, 1) + np.diag(off, -1))
    return nodes, mass * vecs[0] ** 2


def soe_kernel(beta, t_min, t_max, tol=1e-10) -> SumOfExponentials:
    """Sum of exponentials for t^(beta-1)/Gamma(beta), 0 < beta < 1, on [t_min, t_max].

    With b = 1 - beta, t^-b = 1/Gamma(b) int_0^inf s^(b-1) e^(-st) ds.  In tau = t / t_max the
    substitution s = exp(x - e^-x) (McLean 2018) and the trapezoidal rule of step dx give
    tau^-b ~ sum_j om_j exp(-lam_j tau) with relative error ~ 20 exp(-pi^2 / dx) uniformly in
    tau; dx starts at pi^2 / log(40 / tol) and shrinks until a dense check grid shows the
    relative error <= tol.  The slow modes (lam <= 0.3, nearly polynomial in tau on [0, 1])
    are then merged into a 4-point Gauss rule of their discrete measure (:func:`_gauss_compress`),
    which changes nothing measurable up to ~10 t_max.  About 2.6 exponentials per e-fold of
    t_max / t_min plus ~16: 46 for t_max / t_min = 1e5 and tol = 1e-10 (51 if beta < 0.05).
    """
    beta = _real("beta", beta)
    if not 0.0 < beta < 1.0:
        raise ValueError(f"beta must be in (0, 1), got {beta!r}")
    t_min = _check_positive("t_min", t_min)
    t_max = _check_positive("t_max", t_max)
    if not t_max > t_min:
        raise ValueError(f"t_max must be > t_min = {t_min!r}, got {t_max!r}")
    tol = _check_tol(tol)
    b, delta = 1.0 - beta, t_min / t_max
    taus = np.exp(np.linspace(math.log(delta), 0.0, max(64, math.ceil(48 * math.log(1 / delta)))))
    dx = math.pi ** 2 / math.log(40.0 / tol)
    for _ in range(30):
        lam, om = _soe_nodes(b, delta, tol, dx)
        slow = lam <= 0.3
        if slow.sum() > 4:
            ls, ws = _gauss_compress(lam[slow], om[slow], 4)
            lam, om = np.concatenate((ls, lam[~slow])), np.concatenate((ws, om[~slow]))
        err = float(np.max(np.abs((np.exp(-np.outer(taus, lam)) @ om) * taus ** b - 1.0)))
        if err <= tol:
            break
        dx *= 0.9
    else:  # pragma: no cover - not reached for valid parameters
        raise RuntimeError(f"no SOE reached tol={tol} for beta={beta}, t_max/t_min={1 / delta:g}")
    order = np.argsort(lam)
    return SumOfExponentials(beta, lam[order] / t_max, om[order] * t_max ** -b * special.rgamma(beta),
                             t_min, t_max, tol, err)


class SOERealization:
    """D^alpha as a continuous-time LTI system from the SOE of its kernel (transfer ~ s^alpha).

    With K(t) = t^(beta-1)/Gamma(beta) ~ sum_i w_i exp(-s_i t) on [t_min, t_max] and states
    x_i' = -s_i x_i + u (A = -diag(s), B = 1):
        alpha < 0 (beta = -alpha):    y = sum w_i x_i                   ~ I^beta u
        alpha > 0 (beta = 1 - alpha): y = d/dt sum w_i x_i = -sum w_i s_i x_i + (sum w_i) u
                                                                          ~ RL D^alpha u
    One extra mode (1/tau_e, m0/tau_e) carries the kernel mass the SOE misses on [0, t_min]
    (its zeroth and first moments m0, m1 = m0 tau_e), so the error for smooth u is
    O(tol + t_min^(beta+2)) instead of O(t_min^beta).  x(0) = 0 gives the RL operator; for the
    Caputo derivative start at x(0) = u(0) / s (``initial_state``), the equilibrium for
    constant input, which removes u(0) sum w_i e^(-s_i t) ~ u(0) t^-alpha / Gamma(1-alpha).
    Valid for 1/t_max << frequencies << 1/t_min; the fastest pole is ~1e2..3e3 / t_min (stiff).
    """

    def __init__(self, alpha, t_min, t_max, tol=1e-10):
        self.alpha = _check_alpha(alpha)
        if self.alpha == 0:
            self.kernel = None
            self.poles = self.weights = np.empty(0)
            return
        beta = -self.alpha if self.alpha < 0 else 1.0 - self.alpha
        self.kernel = soe_kernel(beta, t_min, t_max, tol)
        m0, m1 = self.kernel.unresolved_moments()
        tau = m1 / m0 if m0 > 0 and 0 < m1 < m0 * t_min else t_min / 50.0
        self.poles = np.append(1.0 / tau, self.kernel.poles)
        self.weights = np.append(m0 / tau, self.kernel.weights)

    def abcd(self):
        """(A, B, C, D) as 2-D arrays (n x n, n x 1, 1 x n, 1 x 1)."""
        s, w = self.poles, self.weights
        n = len(s)
        A, B = -np.diag(s), s.reshape(n, 1)
        if self.alpha < 0:
            return A, B, (w / s).reshape(1, n), np.zeros((1, 1))
        if self.alpha > 0:
            return A, B, -w.reshape(1, n), np.array([[w.sum()]])
        return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1))

    def as_state_space(self):
        """The same as a python-control StateSpace."""
        import control

        return control.ss(*self.abcd())

    def initial_state(self, u0=0.0, definition="rl"):
        """x(0): zeros, or u0 (every lag at the constant input) for a Caputo derivative."""
        definition = _check_definition(definition)
        if self.alpha > 0 and definition == "caputo":
            return np.full(len(self.poles), _real("u0", u0))
        return np.zeros(len(self.poles))
