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

__all__ = ["pcg64_uniform", "uniform_draw", "jump_table", "MULTIPLIER"]

#: PCG64's LCG multiplier M (numpy's PCG_DEFAULT_MULTIPLIER_128): the state steps as s -> M s + inc mod 2^128.
MULTIPLIER = (2549297995355413924 << 64) + 4865540595714422341


def jump_table(n: int = 64) -> list[tuple[int, int]]:
    """``(M_i, C_i)`` for ``i < n``: ``M_i = M^(2^i)`` and ``C_i = 1 + M + ... + M^(2^i - 1)`` mod 2^128,
    the constants of the jump-ahead in ``templates/pcg64.c`` (``s_n = M^n s_0 + (1 + ... + M^(n-1)) inc``)."""
    mask, table, m, c = (1 << 128) - 1, [], MULTIPLIER, 1
    for _ in range(n):
        table.append((m, c))
        m, c = m * m & mask, (m + 1) * c & mask
    return table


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
