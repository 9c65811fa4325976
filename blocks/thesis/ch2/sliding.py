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
so K_f sgn(S) is continuous.  In the equations K_f is a ``Piecewise`` of |S|:
the linear interpolation of the scheduler's peak gains at its peaks ZO, PS, PM,
PB (0, s_max/3, 2 s_max/3, s_max), held beyond PB; the peaks and gains are the
scheduler's numbers, passed as parameters (Table 2.1 is symmetric, so the
negative half is the mirror image; an asymmetric scheduler is refused).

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

The law is written once in sympy (:func:`sliding_model`, one model per switching law
and number of modes); the nominal model's m, I, R, r, d, the gains and the SOE
poles and weights (computed in ``__init__`` by :class:`SOERealization`) are its
parameters, so a sweep over any of them does not rebuild it (alpha, the SOE range or
s_fast rebuild it only when the number of slow modes changes).  H_bar^-1 = B_bar^-1
M_bar = (r/2) [[m, (I - m d^2)/R], [m, -(I - m d^2)/R]] in closed form.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import sympy as sp

from ...core import BlockError, Parameter, Port, as_vector, check_parameter
from ...operators.fractional import SOERealization
from ...operators.fuzzy import FuzzyGainScheduler
from ...robots.parameters import RobotParameters
from ...symbolic import Constraint, Input, Output, State, SymbolicBlock, SymbolicParameter, SymbolicPlant
from ...units import ACCELERATION, TORQUE, VELOCITY

__all__ = ["IntegralSlidingTorque", "torque_law", "VARIANTS", "nominal_H", "sliding_model"]

VARIANTS = {
    "ISM": dict(alpha=1.0, switching="sign"),
    "ISMC": dict(alpha=1.0, switching="tanh"),
    "FISM": dict(alpha=1.0, switching="fuzzy"),
    "FFOISM": dict(alpha=0.2, switching="fuzzy"),
}

_INF = math.inf
_FUZZY_PEAKS = 4  # ZO, PS, PM, PB: the half of Table 2.1 that K_f(|S|) needs


def nominal_H(m=4.0, I=3.7, R=0.15, r=0.03, d=0.1):
    """H_bar = M_bar^-1 B_bar of (2.5) as nested lists (defaults: the robot of 2.5)."""
    try:
        return RobotParameters(m=m, I=I, R=R, r=r, d=d).input_matrix()
    except ValueError as e:
        raise BlockError(f"nominal_H: {e}") from None


def fuzzy_gain(s_abs, peaks, gains):
    """K_f(|S|): linear interpolation of ``gains`` at the increasing ``peaks`` (peaks[0] = 0), held beyond
    the last (Table 2.1's centre-average defuzzification on the half S >= 0), as a sympy ``Piecewise``."""
    pieces = [(gains[k] + (s_abs - peaks[k]) * (gains[k + 1] - gains[k]) / (peaks[k + 1] - peaks[k]),
               s_abs <= peaks[k + 1]) for k in range(len(peaks) - 1)]
    return sp.Piecewise(*pieces, (gains[-1], True))


@cache
def sliding_model(switching: str, n_modes: int | None) -> SymbolicPlant:
    """Law (2.31) on the surface (2.22) with switching law ``switching`` ('sign', 'tanh', 'fuzzy');
    ``n_modes = None``: alpha = 1 (one integrator per channel), else that many slow SOE modes per channel."""
    v, w, vc, wc, dvc, dwc = sp.symbols("v w v_c w_c dv_c dw_c", real=True)
    lam = sp.Symbol("lam", real=True)
    m, I, R, r, d = sp.symbols("m I R r d", real=True)
    e = (v - vc, w - wc)                                                  # (2.20)
    params = [SymbolicParameter(lam, 5e-2, "1/s", 0.0, _INF, "integral gain lambda of the surface (2.22)")]
    if n_modes is None:
        z = [sp.Symbol(f"z{c}", real=True) for c in (1, 2)]
        states = [State(zc, 0.0, u, f"integral of e_{c}") for c, zc, u in zip((1, 2), z, ("m", "rad"))]
        integral, rl, gain, dz = z, e, 1, list(e)
    else:
        z = [[sp.Symbol(f"z{c}_{i}", real=True) for i in range(1, n_modes + 1)] for c in (1, 2)]
        poles = [sp.Symbol(f"pole_{i}", real=True) for i in range(1, n_modes + 1)]
        weights = [sp.Symbol(f"weight_{i}", real=True) for i in range(1, n_modes + 1)]
        gain = sp.Symbol("gain_fast", real=True)
        states = [State(zc[i], 0.0, None, f"SOE mode {i + 1} of D^-alpha e_{c + 1}")
                  for c, zc in enumerate(z) for i in range(n_modes)]
        integral = [sum((wi * zi for wi, zi in zip(weights, zc)), sp.S.Zero) for zc in z]      # D^-alpha e
        rl = [sum((wi * (ec - si * zi) for wi, si, zi in zip(weights, poles, zc)), sp.S.Zero) for ec, zc in zip(e, z)]
        dz = [ec - si * zi for ec, zc in zip(e, z) for si, zi in zip(poles, zc)]
        params += [SymbolicParameter(si, 1.0, "1/s", 0.0, _INF, f"SOE pole {i + 1}") for i, si in enumerate(poles)]
        params += [SymbolicParameter(wi, 1.0, None, 0.0, _INF, f"SOE weight {i + 1}") for i, wi in enumerate(weights)]
        params.append(SymbolicParameter(gain, 1.0, None, 1.0, _INF, "1 + lambda (sum of w/s of the fast modes)"))
    S = [gain * ec + lam * ic for ec, ic in zip(e, integral)]            # (2.22), realised
    if switching == "fuzzy":
        peaks = [[sp.Symbol(f"fuzzy_peak{c}_{k}", real=True) for k in range(_FUZZY_PEAKS)] for c in (1, 2)]
        gains = [[sp.Symbol(f"fuzzy_gain{c}_{k}", real=True) for k in range(_FUZZY_PEAKS)] for c in (1, 2)]
        K = [fuzzy_gain(sp.Abs(Sc), pc, gc) for Sc, pc, gc in zip(S, peaks, gains)]
        sw = [Kc * sp.sign(Sc) for Kc, Sc in zip(K, S)]
        for c in range(2):
            params += [SymbolicParameter(p, k / 3, None, 0.0, _INF, f"fuzzy input peak {k} of channel {c + 1}")
                       for k, p in enumerate(peaks[c])]
            params += [SymbolicParameter(g, k / 3, None, 0.0, _INF, f"fuzzy peak gain {k} of channel {c + 1}")
                       for k, g in enumerate(gains[c])]
    else:
        K = list(sp.symbols("K1 K2", real=True))
        params += [SymbolicParameter(Kc, v0, None, 0.0, _INF, f"switching gain K of channel {c}")
                   for c, Kc, v0 in zip((1, 2), K, (10.0, 2.0))]
        if switching == "sign":
            sw = [Kc * sp.sign(Sc) for Kc, Sc in zip(K, S)]
        else:
            phi = list(sp.symbols("phi1 phi2", real=True))
            sw = [Kc * sp.tanh(Sc / pc) for Kc, Sc, pc in zip(K, S, phi)]
            params += [SymbolicParameter(pc, 1.0, None, 0.0, _INF, f"boundary layer phi of channel {c} (> 0)")
                       for c, pc in zip((1, 2), phi)]
    acc = [dc - (lam * rc + sc) / gain for dc, rc, sc in zip((dvc, dwc), rl, sw)]  # desired dU
    Ir = I - m * d**2
    Hinv = sp.Matrix([[m, Ir / R], [m, -Ir / R]]) * r / 2                       # B_bar^-1 M_bar (2.5)
    tau = Hinv * sp.Matrix(acc)                                                    # (2.31)
    params += [SymbolicParameter(m, 4.0, "kg", 0.0, _INF, "nominal mass m"),
               SymbolicParameter(I, 3.7, "kg.m2", 0.0, _INF, "nominal inertia I"),
               SymbolicParameter(R, 0.15, "m", 0.0, _INF, "nominal half width R"),
               SymbolicParameter(r, 0.03, "m", 0.0, _INF, "nominal wheel radius r"),
               SymbolicParameter(d, 0.1, "m", 0.0, _INF, "nominal look-ahead distance d")]
    return SymbolicPlant(
        name=f"sliding_{switching}_" + ("integer" if n_modes is None else f"soe{n_modes}"),
        description="Integral sliding-mode torque law (2.31) on the surface (2.22)",
        states=states,
        inputs=[Input("U", [v, w], 0.0, ("m/s", "rad/s")), Input("U_c", [vc, wc], 0.0, ("m/s", "rad/s")),
                Input("dU_c", [dvc, dwc], 0.0, ("m/s2", "rad/s2"))],
        outputs=[Output("tau", list(tau), unit="N.m"), Output("S", S, unit=("m/s", "rad/s")), Output("K", K)],
        parameters=params,
        derivatives=dz,
        constraints=[Constraint(sp.StrictGreaterThan(I - m * d**2, 0), "I - m d^2 > 0 (2.5)"),
                     Constraint(sp.StrictGreaterThan(R, 0), "R > 0 (B_bar invertible)"),
                     Constraint(sp.StrictGreaterThan(r, 0), "r > 0")],
    )


class IntegralSlidingTorque(SymbolicBlock):
    """Torque law (2.31) on the surface (2.21)/(2.22); see the module docstring.

    Inputs: follower velocities ``U``, kinematic command ``U_c`` and its
    derivative ``dU_c``.  Outputs: wheel torques ``tau = [tau_l, tau_r]``, the
    surface ``S`` and the switching gain in use ``K`` (per channel).  States: one
    integrator per channel (alpha = 1) or the slow SOE modes of each channel.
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
        H = nominal_H(m, I, R, r, d)
        det = H[0][0] * H[1][1] - H[0][1] * H[1][0]
        self.H = H
        self.Hinv = [[H[1][1] / det, -H[0][1] / det], [-H[1][0] / det, H[0][0] / det]]
        values = dict(lam=self.lam, m=float(m), I=float(I), R=float(R), r=float(r), d=float(d))
        if self.alpha == 1.0:
            self.poles, self.weights, self.gain_fast = [], [], 1.0
            self.n_modes = None
        else:
            soe = SOERealization(-self.alpha, soe_t_min, soe_t_max, soe_tol)
            s, w = soe.poles, soe.weights
            slow = s <= s_fast
            self.poles = [float(v) for v in s[slow]]
            self.weights = [float(v) for v in w[slow]]
            self.gain_fast = 1.0 + self.lam * float(np.sum(w[~slow] / s[~slow]))
            self.n_modes = len(self.poles)
            values.update({f"pole_{i}": p for i, p in enumerate(self.poles, 1)},
                          **{f"weight_{i}": q for i, q in enumerate(self.weights, 1)}, gain_fast=self.gain_fast)
        if switching == "fuzzy":
            for c, f in enumerate(self.schedulers, 1):
                values.update(_half_table(f, c))
        else:
            values.update(K1=self.K[0], K2=self.K[1])
            if switching == "tanh":
                values.update(phi1=self.phi[0], phi2=self.phi[1])
        super().__init__(sliding_model(switching, self.n_modes), **values)


def _half_table(scheduler: FuzzyGainScheduler, channel: int) -> dict[str, float]:
    """The parameters fuzzy_peak{c}_k, fuzzy_gain{c}_k of K_f(|S|): the scheduler's peaks and gains ZO..PB,
    checked symmetric (mirror image on S < 0), as K_f(|S|) needs."""
    p, g = np.asarray(scheduler.input_peaks, float), np.asarray(scheduler.peak_gains, float)
    h = len(p) // 2
    if p[h] != 0.0 or not (np.array_equal(p[h:], -p[h::-1]) and np.array_equal(g[h:], g[h::-1])):
        raise BlockError(f"IntegralSlidingTorque: the fuzzy scheduler of channel {channel} is not symmetric "
                         f"about S = 0 (peaks {p.tolist()}, gains {g.tolist()})")
    return {**{f"fuzzy_peak{channel}_{k}": float(v) for k, v in enumerate(p[h:])},
            **{f"fuzzy_gain{channel}_{k}": float(v) for k, v in enumerate(g[h:])}}


def torque_law(variant: str, **kw) -> IntegralSlidingTorque:
    """The block of one of the variants ``ISM``, ``ISMC``, ``FISM``, ``FFOISM`` (keywords override)."""
    if variant not in VARIANTS:
        raise BlockError(f"unknown torque law {variant!r}; choose one of {', '.join(VARIANTS)}")
    return IntegralSlidingTorque(**{**VARIANTS[variant], **kw})
