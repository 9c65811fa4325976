"""Draws of numpy's PCG64 stream by index, as a sympy function: random sources written as equations.

``pcg64_uniform(seed, n)`` is the ``n``-th double (0-based) of ``Generator(PCG64(seed)).random()``:
a pure function of ``(seed, n)``, so a sampled source's output at hit ``k`` is an expression of the
time (``n`` from ``k``) and runs alike in Python (numpy), in the master's fused C and in an exported FMU
(``templates/pcg64.c``, the same bits). Its derivative is 0 (it is piecewise constant in whatever
``n`` depends on).
"""

from __future__ import annotations

import numpy as np
import sympy as sp

__all__ = ["pcg64_uniform", "uniform_draw"]


def uniform_draw(seed, n) -> float:
    """The ``n``-th double of numpy's ``Generator(PCG64(seed)).random()`` stream (integer parts of
    ``seed`` and ``n``; ``n < 0`` as 0): the reference the C function is tested against."""
    bits = np.random.PCG64(max(int(seed), 0))
    bits.advance(max(int(n), 0))
    return float(np.random.Generator(bits).random())


class pcg64_uniform(sp.Function):
    """``pcg64_uniform(seed, n)`` in [0, 1): the ``n``-th draw of numpy's PCG64 stream seeded with
    ``seed`` (:func:`uniform_draw`); printed in C as the function of ``templates/pcg64.c``."""

    nargs = 2
    is_real = True
    _imp_ = staticmethod(lambda seed, n: uniform_draw(seed, n) if np.ndim(seed) == np.ndim(n) == 0
                         else np.vectorize(uniform_draw, otypes=[float])(seed, n))

    def fdiff(self, argindex=1):
        return sp.S.Zero

    def _eval_is_extended_real(self):
        return True
