"""A block's Jacobians by central differences of its own functions: what ``diagrams.linearize`` takes for a
block that gives none, and what ``check_block`` sets an FMU's directional derivatives against."""

from __future__ import annotations

import numpy as np

from .core import Block

__all__ = ["difference_jacobians"]


def _fd_step(v: np.ndarray) -> np.ndarray:
    return 6e-6 * np.maximum(1.0, np.abs(v))  # ~ eps^(1/3): the central difference's best step


def difference_jacobians(blk: Block, t: float, x, u: tuple) -> tuple[np.ndarray, ...]:
    """``(dfdx, dfdu, dgdx, dgdu, "finite differences")`` of ``blk`` at ``(t, x, u)`` (``u`` one array per
    input port; ``f`` its derivatives, ``g`` its outputs stacked) by central differences of its own
    ``derivatives`` and ``compute_outputs``, whatever else it offers (each probe sets its whole point)."""
    n = blk.n_states
    uf = np.concatenate([np.asarray(v, dtype=float) for v in u]) if u else np.zeros(0)
    cuts = np.cumsum([0] + [p.size for p in blk.inputs])

    def split(vec):
        return tuple(vec[a:b] for a, b in zip(cuts[:-1], cuts[1:]))

    def g(xv, uv):
        if blk.outputs_are_states and type(blk).compute_outputs is Block.compute_outputs:
            return np.asarray(xv, dtype=float)
        ys = blk.compute_outputs(t, xv if n else None, split(uv) if blk.feedthrough else None)
        return np.concatenate([np.asarray(y, dtype=float).ravel() for y in ys])

    def f(xv, uv):
        return np.asarray(blk.derivatives(t, xv, split(uv)), dtype=float) if n else np.zeros(0)

    x0 = np.asarray(x if n else [], dtype=float)
    jac = [np.zeros((n, n)), np.zeros((n, uf.size)), None, None]
    ny = sum(p.size for p in blk.outputs)
    jac[2], jac[3] = np.zeros((ny, n)), np.zeros((ny, uf.size))
    for col, (base, which) in enumerate([(x0, 0)] * n + [(uf, 1)] * uf.size):
        j = col if which == 0 else col - n
        h = _fd_step(base[j:j + 1])[0]
        plus, minus = base.copy(), base.copy()
        plus[j] += h
        minus[j] -= h
        args_p = (plus, uf) if which == 0 else (x0, plus)
        args_m = (minus, uf) if which == 0 else (x0, minus)
        if n:
            jac[which][:, j] = (f(*args_p) - f(*args_m)) / (2 * h)
        if which == 0 or blk.feedthrough:
            jac[2 + which][:, j] = (g(*args_p) - g(*args_m)) / (2 * h)
    return (*jac, "finite differences")
