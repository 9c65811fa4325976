"""Closed forms for tests: D^alpha of t^p (:func:`power_reference`) and of a sine (:func:`harmonic_reference`)."""

from __future__ import annotations

import math

import numpy as np
from scipy import integrate, special

from .base import _check_alpha, _check_definition, _real


def power_reference(alpha, p, t, definition="rl"):
    """D^alpha t^p = Gamma(p + 1) / Gamma(p + 1 - alpha) t^(p - alpha), p >= 0.

    Same for both definitions except p = 0 < alpha, where the Caputo derivative of 1 is 0.
    """
    alpha, definition = _check_alpha(alpha), _check_definition(definition)
    p = _real("p", p)
    if p < 0:
        raise ValueError(f"p must be >= 0, got {p!r}")
    t = np.asarray(t, dtype=float)
    if p == 0 and alpha > 0 and definition == "caputo":
        return np.zeros_like(t)
    with np.errstate(divide="ignore"):
        return special.gamma(p + 1) * special.rgamma(p + 1 - alpha) * t ** (p - alpha)


def _integral_cos_sin(nu, t):
    """(I^nu cos, I^nu sin)(t) for 0 < nu < 1, t >= 0.

    t <= 4: the series I^nu t^m = m! t^(m + nu) / Gamma(m + 1 + nu) term by term.
    t > 4:  I^nu e^(it) = e^(i(t - pi nu/2)) - e^(it)/Gamma(nu) int_t^inf u^(nu-1) e^(-iu) du, and
            turning the tail's path to u = t - i r makes it non-oscillatory (e^-45 ~ 3e-20 ends it):
            e^(it) int_t^inf u^(nu-1) e^(-iu) du = -i int_0^inf (t - i r)^(nu-1) e^(-r) dr.
    """
    if t == 0.0:
        return 0.0, 0.0
    if t <= 4.0:
        m = np.arange(60)
        terms = (-1.0) ** (m // 2) * t ** (m + nu) * special.rgamma(m + 1 + nu)
        return float(terms[0::2].sum()), float(terms[1::2].sum())
    part = lambda r, f: f((t - 1j * r) ** (nu - 1.0)) * math.exp(-r)
    gr = integrate.quad(part, 0.0, 45.0, args=(np.real,), epsabs=1e-15, epsrel=1e-13, limit=200)[0]
    gi = integrate.quad(part, 0.0, 45.0, args=(np.imag,), epsabs=1e-15, epsrel=1e-13, limit=200)[0]
    r = special.rgamma(nu)
    return (math.cos(t - math.pi * nu / 2) - r * gi,
            math.sin(t - math.pi * nu / 2) + r * gr)


def harmonic_reference(alpha, t, definition="rl", phase=0.0):
    """D^alpha sin(t + phase) at the times t (array), to ~1e-14.

    alpha < 0: cos(phase) I^nu sin + sin(phase) I^nu cos, nu = -alpha;
    alpha > 0: cos(phase) I^nu cos - sin(phase) I^nu sin, nu = 1 - alpha (Caputo), and RL adds
    sin(phase) t^-alpha / Gamma(1 - alpha).
    """
    alpha, definition = _check_alpha(alpha), _check_definition(definition)
    phase = _real("phase", phase)
    t = np.asarray(t, dtype=float)
    if alpha == 0:
        return np.sin(t + phase)
    nu = -alpha if alpha < 0 else 1.0 - alpha
    cs = np.array([_integral_cos_sin(nu, float(tk)) for tk in t.ravel()]).reshape(t.shape + (2,))
    ic, is_ = cs[..., 0], cs[..., 1]
    cp, sp = math.cos(phase), math.sin(phase)
    if alpha < 0:
        return cp * is_ + sp * ic
    y = cp * ic - sp * is_
    if definition == "rl" and sp != 0.0:
        with np.errstate(divide="ignore"):
            y = y + sp * t ** (-alpha) * special.rgamma(1 - alpha)
    return y


# ----------------------------------------------------------------------------- weights
