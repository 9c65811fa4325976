"""Fractional integrals and derivatives of order alpha in (-1, 1), as streaming operators.

The operator.  For 0 < beta < 1 the Riemann-Liouville (RL) integral is

    I^beta f(t) = 1/Gamma(beta) * int_0^t (t - s)^(beta - 1) f(s) ds,

and D^alpha, alpha in (-1, 1), means

    alpha < 0:  D^alpha f = I^(-alpha) f                         (both definitions)
    alpha = 0:  D^0 f = f
    alpha > 0:  RL      D^alpha f = d/dt I^(1 - alpha) f          thesis (2.16), n = 1
                Caputo  D^alpha f = I^(1 - alpha) f'              thesis (1.3)
                                  = RL D^alpha f - f(0) t^-alpha / Gamma(1 - alpha).

The FOISM surface (2.22), S = e + lambda D^-alpha e, is the alpha < 0 case; its derivative
(2.23) carries d/dt D^-alpha e, which is the RL D^(1 - alpha) e, hence the default "rl".
Chapter 3's surface (3.18) uses D^alpha e with alpha = 0.78.

Streaming on a fixed step h.  ``y_k = op.step(f_k)`` approximates D^alpha f(t_k), t_k = k h,
from the samples f_0..f_k; f_k is a float or an array of independent channels (shape fixed
by f_0, output of the same shape); ``op.reset()`` forgets the past.  At k = 0 every method
except the Oustaloup filter returns 0 for integrals and Caputo derivatives, f_0 for
alpha = 0, and the Grunwald-Letnikov value h^-alpha f_0 for RL derivatives (the exact value
is infinite unless f_0 = 0).

Methods (error at a fixed t > 0 for smooth f), cost per step:

    GrunwaldLetnikov  O(h)                                   full memory, O(k)   thesis (1.4)
    LubichBDF2        O(h^2), convolution quadrature         full memory, O(k)
    ProductRule       exact D^alpha of the piecewise-linear interpolant of the samples:
                      trapezoidal product rule O(h^2) for integrals, L1 O(h^(2 - alpha)) for
                      derivatives                            full memory, O(k)
    FastProductRule   ProductRule with the kernel beyond the last step replaced by a sum of
                      exponentials (SOE); agrees with it to ~1e-10     O(number of exponentials)
    OustaloupFilter   Tustin discretisation of Oustaloup's rational approximation of s^alpha
                      on [wb, wh]; accurate for times 1/wh << t << 1/wb     O(number of poles)

The SOE of the kernel is also available as a continuous-time linear system
(:class:`SOERealization`), and Oustaloup's approximation as python-control systems
(:func:`oustaloup_tf`, :func:`oustaloup_ss`, :func:`oustaloup_discrete`).
Closed forms for tests: :func:`power_reference` (t^p) and :func:`harmonic_reference` (sin).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import integrate, special

__all__ = [
    "FractionalOperator", "GrunwaldLetnikov", "LubichBDF2", "ProductRule", "FastProductRule",
    "OustaloupFilter", "fractional_operator", "METHODS",
    "SumOfExponentials", "soe_kernel", "SOERealization",
    "oustaloup_zpk", "oustaloup_tf", "oustaloup_ss", "oustaloup_discrete",
    "power_reference", "harmonic_reference",
]

_DEFINITIONS = {"rl": "rl", "riemann-liouville": "rl", "riemann_liouville": "rl", "caputo": "caputo"}


# ----------------------------------------------------------------------------- validation

def _real(name, value) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    return float(value)


def _check_alpha(alpha) -> float:
    a = _real("alpha", alpha)
    if not -1.0 < a < 1.0:
        raise ValueError(f"alpha must be in (-1, 1), got {alpha!r}")
    # an order this close to 0 is the identity to rounding (1 - alpha == 1.0 in floating point)
    return 0.0 if abs(a) < 1e-12 else a


def _check_positive(name, value) -> float:
    v = _real(name, value)
    if not (v > 0.0 and math.isfinite(v)):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return v


def _check_definition(definition) -> str:
    key = definition.lower() if isinstance(definition, str) else None
    if key not in _DEFINITIONS:
        raise ValueError(f"definition must be 'rl' or 'caputo', got {definition!r}")
    return _DEFINITIONS[key]


def _check_tol(tol) -> float:
    t = _real("tol", tol)
    if not 1e-14 <= t <= 1e-2:
        raise ValueError(f"tol must be in [1e-14, 1e-2], got {tol!r}")
    return t


def _check_int(name, value, low, high=None) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) \
            or value < low or (high is not None and value > high):
        rng = f">= {low}" if high is None else f"in {low}..{high}"
        raise ValueError(f"{name} must be an integer {rng}, got {value!r}")
    return int(value)


# ----------------------------------------------------------------------------- closed forms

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


class _History:
    """Past samples, newest first, contiguous: recent(n) = (x_k, x_{k-1}, ..., x_{k-n+1})."""

    def __init__(self, width):
        self._tail = () if width is None else (width,)
        self._buf = np.empty((1024,) + self._tail)
        self._pos = 1024

    def push(self, x):
        if self._pos == 0:
            cap = len(self._buf)
            new = np.empty((2 * cap,) + self._tail)
            new[cap:] = self._buf
            self._buf, self._pos = new, cap
        self._pos -= 1
        self._buf[self._pos] = x

    def recent(self, n):
        return self._buf[self._pos:self._pos + n]


# ----------------------------------------------------------------------------- operators

class FractionalOperator:
    """Streaming D^alpha on the grid t_k = k h (see the module docstring for conventions).

    Subclasses implement ``_clear()`` (forget the past), ``_start(f0)`` (take the first
    sample) and ``_step(f, k)`` (k >= 1, return y_k).  Samples reach them as floats or
    flat float arrays (channels).
    """

    method = ""

    def __init__(self, alpha, h, definition="rl"):
        self.alpha = _check_alpha(alpha)
        self.h = _check_positive("h", h)
        self.definition = _check_definition(definition)
        self.derivative = self.alpha > 0
        self.caputo = self.derivative and self.definition == "caputo"
        self.reset()

    def reset(self) -> None:
        """Forget every sample: the next ``step`` is k = 0."""
        self.k = 0
        self._shape = None
        self._f0 = None
        self._clear()

    @property
    def t(self) -> float:
        """Time of the last output, (k - 1) h."""
        return (self.k - 1) * self.h

    def step(self, f):
        """Take f_k, return y_k ~ D^alpha f(t_k) (a float, or an array shaped like f)."""
        if self._shape is None:
            a = np.array(f, dtype=float)
            self._shape = a.shape
            x = float(a) if a.ndim == 0 else a.reshape(-1)
            self._f0 = x
            if self.alpha == 0:
                y = x
            else:
                self._start(x)
                y = self._first(x)
        else:
            x = self._coerce(f)
            y = x if self.alpha == 0 else self._step(x, self.k)
        self.k += 1
        return float(y) if not self._shape else np.array(y, dtype=float).reshape(self._shape)

    def run(self, samples) -> np.ndarray:
        """Step through ``samples`` (along the first axis) and stack the outputs."""
        return np.array([self.step(f) for f in samples], dtype=float)

    def _first(self, x):
        if self.derivative and not self.caputo:
            return self.h ** -self.alpha * x
        return 0.0 * x

    def _coerce(self, f):
        if not self._shape:
            if isinstance(f, float):
                return f
            a = np.asarray(f, dtype=float)
            if a.shape != ():
                raise ValueError(f"f must be a scalar like the first sample, got shape {a.shape}")
            return float(a)
        a = np.array(f, dtype=float)
        if a.shape != self._shape:
            raise ValueError(f"f must have shape {self._shape} like the first sample, got {a.shape}")
        return a.reshape(-1)

    def _width(self, x):
        return None if isinstance(x, float) else x.size

    def _clear(self):
        pass

    def _start(self, x):
        pass

    def _step(self, x, k):
        raise NotImplementedError

    def __repr__(self):
        return f"{type(self).__name__}(alpha={self.alpha!r}, h={self.h!r}, definition={self.definition!r})"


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


class LubichBDF2(FractionalOperator):
    """Lubich's convolution quadrature generated by BDF2, full memory, second order.

    y_n = h^-alpha [sum_{j=0}^n w_j f_{n-j} + sum_{m < starting} s_{n,m} f_m],
    sum_j w_j z^j = ((1 - z) + (1 - z)^2 / 2)^alpha.  The starting weights s_{n,m} make the
    rule exact on 1 and t (starting=2, the default; 1: on 1 only; 0: none), so that the error
    is O(h^2) at fixed t > 0 for smooth f; without them f(0) != 0 costs O(h t^(-alpha-1)).
    Caputo is the same rule applied to f - f_0.
    """

    method = "cq2"

    def __init__(self, alpha, h, definition="rl", starting=2):
        self.starting = _check_int("starting", starting, 0, 2)
        self._w = np.empty(0)
        super().__init__(alpha, h, definition)

    def _grow(self, n):
        a = self.alpha
        w = _bdf2_weights(a, n)
        j = np.arange(n, dtype=float)
        c0 = np.cumsum(w)
        c1 = np.cumsum(j * w)
        with np.errstate(divide="ignore"):
            # residuals of the plain rule on 1 and on t (in units h^-alpha and h^(1-alpha))
            self._e0 = j ** -a * special.rgamma(1 - a) - c0
            self._e1 = j ** (1 - a) * special.rgamma(2 - a) - (j * c0 - c1)
        self._w, self._c0 = w, c0

    def _clear(self):
        self._hist, self._f1 = None, None

    def _start(self, x):
        self._hist = _History(self._width(x))
        self._hist.push(x)

    def _step(self, x, n):
        self._hist.push(x)
        if n == 1:
            self._f1 = x
        if n >= len(self._w):
            self._grow(max(2 * n, 1024))
        y = self._w[:n + 1] @ self._hist.recent(n + 1)
        f0, f1 = self._f0, self._f1
        if self.caputo:
            y = y - self._c0[n] * f0
            if self.starting == 2:
                y = y + self._e1[n] * (f1 - f0)
        elif self.starting == 1:
            y = y + self._e0[n] * f0
        elif self.starting == 2:
            y = y + (self._e0[n] - self._e1[n]) * f0 + self._e1[n] * f1
        return self.h ** -self.alpha * y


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

METHODS = {cls.method: cls for cls in
           (GrunwaldLetnikov, LubichBDF2, ProductRule, FastProductRule, OustaloupFilter)}


def fractional_operator(alpha, h, method="soe", definition="rl", **options) -> FractionalOperator:
    """``METHODS[method](alpha, h, definition, **options)``; method in gl, cq2, l1, soe, oustaloup."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(map(repr, METHODS))}, got {method!r}")
    return METHODS[method](alpha, h, definition, **options)
