"""What every fractional operator shares: the checks of its arguments, the history of the samples,
the :class:`FractionalOperator` base class (see :mod:`blocks.operators.fractional`)."""

from __future__ import annotations

import math

import numpy as np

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
