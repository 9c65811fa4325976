"""Algebraic loops: the outputs of a loop's blocks solved for together, at every evaluation."""

from __future__ import annotations

import numpy as np

from ..errors import AlgebraicLoopError
from .firstcheck import check_outputs

__all__ = ["LoopSolver"]


class LoopSolver:
    """Solves an algebraic loop ``z = F(z)`` for the outputs of its blocks (Newton, SciPy)."""

    def __init__(self, compiled, comp: list[str], ext: list[tuple[str, str]]):
        self.names = comp
        self.blocks = [compiled.blocks[b] for b in comp]
        self.ext = ext
        self.ext_pos = {s: i for i, s in enumerate(ext)}
        offsets, n = {}, 0
        for b in comp:
            for p in compiled.blocks[b].outputs:
                offsets[(b, p.name)] = (n, n + p.size)
                n += p.size
        self.n = n
        self.plan = []
        for b, blk in zip(comp, self.blocks):
            srcs = []
            for p in blk.inputs:
                s = compiled.connections[(b, p.name)]
                srcs.append(("z", *offsets[s]) if s in offsets else ("e", self.ext_pos[s], 0))
            self.plan.append((blk, compiled.state_slice.get(b), srcs,
                              [offsets[(b, p.name)] for p in blk.outputs]))
        self.z = np.zeros(n)
        self.fresh = True  # the first evaluation of a run is checked (diagrams.engine.firstcheck)

    def _check(self, t, x, ext):
        """Every block of the loop evaluated once, its outputs checked against its declaration."""
        z = self.z
        for blk, sl, srcs, _ in self.plan:
            u = tuple(z[a:c] if kind == "z" else ext[a] for kind, a, c in srcs)
            check_outputs(blk, blk.compute_outputs(t, None if sl is None else x[sl[0]:sl[1]], u))
        self.fresh = False

    def _evaluate(self, t, x, ext, z):
        out = np.empty(self.n)
        values = []
        for blk, sl, srcs, outs in self.plan:
            u = tuple(z[a:c] if kind == "z" else ext[a] for kind, a, c in srcs)
            ys = blk.compute_outputs(t, None if sl is None else x[sl[0]:sl[1]], u)
            for (a, c), y in zip(outs, ys):
                out[a:c] = y
            values.extend(ys)
        return out, values

    def __call__(self, t, x, ext):
        from scipy.optimize import root

        if self.fresh:
            self._check(t, x, ext)
        z = self.z
        for _ in range(3):  # cheap fixed-point tries first (contractive loops)
            fz, values = self._evaluate(t, x, ext, z)
            if np.allclose(fz, z, rtol=1e-13, atol=1e-13):
                self.z = fz
                return tuple(values)
            z = fz
        sol = root(lambda zz: self._evaluate(t, x, ext, zz)[0] - zz, z, method="hybr", tol=1e-13)
        fz, values = self._evaluate(t, x, ext, sol.x)
        resid = float(np.max(np.abs(fz - sol.x))) if self.n else 0.0
        if not np.all(np.isfinite(fz)) or resid > 1e-8 * (1.0 + float(np.max(np.abs(sol.x)))):
            raise AlgebraicLoopError(
                f"algebraic loop through blocks {self.names} has no solution at t = {t:g} s "
                f"(Newton stopped with residual {resid:.3g}: {sol.message.strip()}); "
                "the loop gain is singular: break it with a Delay or a block without direct feedthrough",
                self.names)
        self.z = sol.x
        return tuple(values)
