"""Integral sliding-mode torque laws of chapter 2: ISM, ISMC, FISM, FFOISM (2.20)-(2.31).

One block, :class:`IntegralSlidingTorque`, with the switching law and the
integral order as parameters; :func:`torque_law` builds the four variants of
2.5.2:

========  =========  =====================================  ===========================
variant   alpha      switching term                         thesis
========  =========  =====================================  ===========================
ISM       1          K sgn(S), constant K                   [89], (2.27)
ISMC      1          K tanh(S / phi), boundary layer phi    2.5.2 (II), phi = 1 printed
FISM      1          K_f(S) sgn(S), fuzzy K_f (Table 2.1)   2.5.2 (III)
FFOISM    0.2        K_f(S) sgn(S)                          (2.22), (2.31), 2.4.4
========  =========  =====================================  ===========================

Law (per channel; e_c = U - U_c (2.20), S = e_c + lambda D^-alpha e_c (2.22))::

    tau = -H_bar^-1 [ -dU_c + lambda D^(1-alpha) e_c + K sw(S) ]          (2.31)

with the nominal H_bar = M_bar^-1 B_bar, M_bar = diag(m, I - m d^2), B_bar =
(1/r)[[1, 1], [R, -R]] (2.5).  On the nominal model (2.5) this gives dS/dt =
-K sw(S) exactly (tested).  ``dU_c`` comes from the formation block (analytic).

Fuzzy gain: one :class:`~blocks.operators.fuzzy.FuzzyGainScheduler` per channel with
evenly spaced input peaks on [-s_max, s_max] and output peaks (0, 1/3, 2/3, 1)
x ``fuzzy_peak``; with Table 2.1 this is K_f = fuzzy_peak min(|S|/s_max, 1),
so K_f sgn(S) is continuous.  Evaluated in pure Python from the scheduler's
tables (same numbers, no numpy call per stage).

Realisation of the fractional integral (continuous states, RK4-friendly):

* alpha = 1: one integrator per channel, D^-1 e = z, z' = e; D^0 e = e.
* 0 < alpha < 1: the sum-of-exponentials kernel of
  :class:`~blocks.operators.fractional.SOERealization` (beta = alpha, on [soe_t_min,
  soe_t_max], plus its extra short-time mode): t^(alpha-1)/Gamma(alpha) ~
  sum_i w_i exp(-s_i t).  Modes with s_i <= ``s_fast`` are states z_i' = -s_i
  z_i + e, so D^-alpha e ~ sum w_i z_i and the RL derivative D^(1-alpha) e =
  d/dt D^-alpha e = sum w_i (e - s_i z_i), exactly consistent with the states.
  Modes faster than ``s_fast`` would make RK4 unstable (s dt > 2.78) and are
  taken quasi-static (z_i = e / s_i, their equilibrium; error O(1/s_i)
  relative to the time scale of e): they add g_f = sum_fast w_i / s_i to the
  gain of e in S, S = (1 + lambda g_f) e + lambda sum_slow w_i z_i, and the
  law divides the bracket's last two terms by (1 + lambda g_f) so that dS/dt
  = -K sw(S) still holds exactly for the realised surface.  With the default
  s_fast = 1000 1/s (dt = 1 ms), 1 + lambda g_f is reported as ``gain_fast``.
* The surface starts at S(0) = e_c(0) (states at 0, the RL convention).
"""

from __future__ import annotations

import bisect
from math import tanh

import numpy as np

from ...core import Block, BlockError, Parameter, Port, as_vector, check_parameter
from ...operators.fractional import SOERealization
from ...operators.fuzzy import FuzzyGainScheduler
from ...robots.dynamics import RobotParameters
from ...units import ACCELERATION, TORQUE, VELOCITY

__all__ = ["IntegralSlidingTorque", "torque_law", "VARIANTS", "nominal_H"]

VARIANTS = {
    "ISM": dict(alpha=1.0, switching="sign"),
    "ISMC": dict(alpha=1.0, switching="tanh"),
    "FISM": dict(alpha=1.0, switching="fuzzy"),
    "FFOISM": dict(alpha=0.2, switching="fuzzy"),
}


def nominal_H(m=4.0, I=3.7, R=0.15, r=0.03, d=0.1):
    """H_bar = M_bar^-1 B_bar of (2.5) as nested lists (defaults: the robot of 2.5)."""
    try:
        return RobotParameters(m=m, I=I, R=R, r=r, d=d).input_matrix()
    except ValueError as e:
        raise BlockError(f"nominal_H: {e}") from None


def _sgn(s):
    """sign(s) as a float (0 at 0)."""
    return 1.0 if s > 0 else (-1.0 if s < 0 else 0.0)


def _interp(s, xs, ys):
    """Piecewise-linear interpolation with constant extension (np.interp, for one float)."""
    if s <= xs[0]:
        return ys[0]
    if s >= xs[-1]:
        return ys[-1]
    i = bisect.bisect_right(xs, s) - 1
    x0, x1 = xs[i], xs[i + 1]
    return ys[i] + (s - x0) * (ys[i + 1] - ys[i]) / (x1 - x0)


class IntegralSlidingTorque(Block):
    """Torque law (2.31) on the surface (2.21)/(2.22); see the module docstring.

    Inputs: follower velocities ``U``, kinematic command ``U_c`` and its
    derivative ``dU_c``.  Outputs: wheel torques ``tau = [tau_l, tau_r]``, the
    surface ``S`` and the switching gain in use ``K`` (per channel).
    """

    alpha = Parameter(1.0, None, low=0.0, high=1.0, low_open=True)
    lam = Parameter(5e-2, "1/s", low=0.0)
    inputs = (Port("U", 2, VELOCITY, "follower velocities [v, w]"),
              Port("U_c", 2, VELOCITY, "kinematic command [v_c, w_c]"),
              Port("dU_c", 2, ACCELERATION, "dU_c/dt"))
    outputs = (Port("tau", 2, TORQUE, "wheel torques [tau_l, tau_r] (2.31)"),
               Port("S", 2, VELOCITY, "sliding surface (2.22)"),
               Port("K", 2, None, "switching gain per channel"))

    def __init__(self, alpha: float = 1.0, switching: str = "sign", K=(10.0, 2.0), lam: float = 5e-2,
                 boundary_layer=1.0, fuzzy_s_max=(1.0, 1.0), fuzzy_peak=None,
                 m: float = 4.0, I: float = 3.7, R: float = 0.15, r: float = 0.03, d: float = 0.1,
                 soe_t_min: float = 1e-3, soe_t_max: float = 100.0, soe_tol: float = 1e-6,
                 s_fast: float = 1000.0):
        if switching not in ("sign", "tanh", "fuzzy"):
            raise BlockError(f"IntegralSlidingTorque: switching must be 'sign', 'tanh' or 'fuzzy', "
                             f"got {switching!r}")
        for name, v in (("alpha", alpha), ("lam", lam), ("m", m), ("I", I), ("R", R), ("r", r), ("d", d),
                        ("soe_t_min", soe_t_min), ("soe_t_max", soe_t_max), ("soe_tol", soe_tol), ("s_fast", s_fast)):
            check_parameter(self, name, v)
        for name, v in (("K", K), ("boundary_layer", boundary_layer), ("fuzzy_s_max", fuzzy_s_max),
                        ("fuzzy_peak", fuzzy_peak)):
            if v is not None:
                check_parameter(self, name, v, shape=None)
        self.alpha, self.lam, self.switching = float(alpha), float(lam), switching
        self.K = [float(k) for k in as_vector(K, 2, "IntegralSlidingTorque: K")]
        self.phi = [float(p) for p in as_vector(boundary_layer, 2, "IntegralSlidingTorque: boundary_layer")]
        if min(self.K) < 0 or min(self.phi) <= 0:
            raise BlockError(f"IntegralSlidingTorque: K {self.K} must be >= 0 and boundary_layer "
                             f"{self.phi} > 0")
        peak = self.K if fuzzy_peak is None else fuzzy_peak
        self.fuzzy_peak = [float(k) for k in as_vector(peak, 2, "IntegralSlidingTorque: fuzzy_peak")]
        self.fuzzy_s_max = [float(s) for s in as_vector(fuzzy_s_max, 2, "IntegralSlidingTorque: fuzzy_s_max")]
        self.schedulers = [FuzzyGainScheduler(s_max=sm, output_peaks=tuple(kp * c for c in (0, 1 / 3, 2 / 3, 1)))
                           for sm, kp in zip(self.fuzzy_s_max, self.fuzzy_peak)]
        self._tables = [(list(map(float, f.input_peaks)), list(map(float, f.peak_gains))) for f in self.schedulers]
        H = nominal_H(m, I, R, r, d)
        det = H[0][0] * H[1][1] - H[0][1] * H[1][0]
        self.H = H
        self.Hinv = [[H[1][1] / det, -H[0][1] / det], [-H[1][0] / det, H[0][0] / det]]
        if self.alpha == 1.0:
            self.poles, self.weights, self.gain_fast = [], [], 1.0
            self.n_modes = 1
        else:
            soe = SOERealization(-self.alpha, soe_t_min, soe_t_max, soe_tol)
            s, w = soe.poles, soe.weights
            slow = s <= s_fast
            self.poles = [float(v) for v in s[slow]]
            self.weights = [float(v) for v in w[slow]]
            self.gain_fast = 1.0 + self.lam * float(np.sum(w[~slow] / s[~slow]))
            self.n_modes = len(self.poles)
        self.n_states = 2 * self.n_modes

    def _frac(self, x, e1, e2):
        """(D^-alpha e, D^(1-alpha) e) of the realised surface, per channel (without the fast gain)."""
        if self.alpha == 1.0:
            return float(x[0]), float(x[1]), e1, e2
        n, s, w = self.n_modes, self.poles, self.weights
        i1 = i2 = d1 = d2 = 0.0
        for i in range(n):
            wi, si, z1, z2 = w[i], s[i], x[i], x[n + i]
            i1 += wi * z1
            i2 += wi * z2
            d1 += wi * (e1 - si * z1)
            d2 += wi * (e2 - si * z2)
        return i1, i2, d1, d2

    def surface(self, x, e1, e2):
        g, lam = self.gain_fast, self.lam
        i1, i2, d1, d2 = self._frac(x, e1, e2)
        return g * e1 + lam * i1, g * e2 + lam * i2, d1, d2

    def compute_outputs(self, t, x, u):
        (v, w), (vc, wc), (dvc, dwc) = u
        e1, e2 = v - vc, w - wc
        s1, s2, d1, d2 = self.surface(x, e1, e2)
        lam, g = self.lam, self.gain_fast
        if self.switching == "sign":
            k1, k2 = self.K
            sw1 = k1 * _sgn(s1)
            sw2 = k2 * _sgn(s2)
        elif self.switching == "tanh":
            k1, k2 = self.K
            sw1 = k1 * tanh(s1 / self.phi[0])
            sw2 = k2 * tanh(s2 / self.phi[1])
        else:
            (xa, ya), (xb, yb) = self._tables
            k1, k2 = _interp(s1, xa, ya), _interp(s2, xb, yb)
            sw1 = k1 * _sgn(s1)
            sw2 = k2 * _sgn(s2)
        # desired dU = dU_c - (lambda D^(1-alpha) e + K sw(S)) / g   (g = 1 for alpha = 1)
        a1 = dvc - (lam * d1 + sw1) / g
        a2 = dwc - (lam * d2 + sw2) / g
        Hi = self.Hinv
        tau = [Hi[0][0] * a1 + Hi[0][1] * a2, Hi[1][0] * a1 + Hi[1][1] * a2]
        return (tau, [s1, s2], [k1, k2])

    def derivatives(self, t, x, u):
        (v, w), (vc, wc), _ = u
        e1, e2 = v - vc, w - wc
        if self.alpha == 1.0:
            return [e1, e2]
        n, s = self.n_modes, self.poles
        return [e1 - s[i] * x[i] for i in range(n)] + [e2 - s[i] * x[n + i] for i in range(n)]


def torque_law(variant: str, **kw) -> IntegralSlidingTorque:
    """The block of one of the variants ``ISM``, ``ISMC``, ``FISM``, ``FFOISM`` (keywords override)."""
    if variant not in VARIANTS:
        raise BlockError(f"unknown torque law {variant!r}; choose one of {', '.join(VARIANTS)}")
    return IntegralSlidingTorque(**{**VARIANTS[variant], **kw})
