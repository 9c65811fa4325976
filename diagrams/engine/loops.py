"""Algebraic loops: the outputs of a loop's blocks solved for together, at every evaluation."""

from __future__ import annotations

import numpy as np

from ..errors import AlgebraicLoopError
from .firstcheck import check_outputs
from .nodes import block_of, ports_of

__all__ = ["LoopSolver"]


class LoopSolver:
    """Solves an algebraic loop ``z = F(z)`` for the outputs of its nodes (Newton, SciPy).

    ``comp``: the loop's nodes (block names, or :class:`~diagrams.engine.nodes.Part` s of blocks);
    ``ext``: the signals from outside the loop its blocks read, given at each call in that order (None
    for one not computed yet, which none of the loop's outputs depends on: the reading block is given
    its placeholder there)."""

    def __init__(self, compiled, comp: list, ext: list[tuple[str, str]]):
        self.names = [str(n) for n in comp]
        self.blocks = [compiled.blocks[block_of(n)] for n in comp]
        self.ext = ext
        self.ext_pos = {s: i for i, s in enumerate(ext)}
        offsets, n = {}, 0
        for node in comp:
            for p in ports_of(compiled.blocks, node):
                size = compiled.blocks[block_of(node)].output_port(p).size
                offsets[(block_of(node), p)] = (n, n + size)
                n += size
        self.n = n
        self.plan = []
        for node, blk in zip(comp, self.blocks):
            b, srcs = block_of(node), []
            for p in blk.inputs:
                s = compiled.connections[(b, p.name)]
                srcs.append(("z", *offsets[s]) if s in offsets else ("e", self.ext_pos[s], blk.input_placeholder(p)))
            ports = set(ports_of(compiled.blocks, node))
            picks = [(j, offsets[(b, p.name)]) for j, p in enumerate(blk.outputs) if p.name in ports]
            self.plan.append((blk, compiled.state_slice.get(b), srcs, picks))
        self.z = np.zeros(n)
        self.fresh = True  # the first evaluation of a run is checked (diagrams.engine.firstcheck)

    @staticmethod
    def _u(srcs, z, ext):
        return tuple(z[a:c] if kind == "z" else (c if ext[a] is None else ext[a]) for kind, a, c in srcs)

    def _check(self, t, x, ext):
        """Every block of the loop evaluated once, its outputs checked against its declaration."""
        for blk, sl, srcs, _ in self.plan:
            xb = None if sl is None else x[sl[0]:sl[1]]
            check_outputs(blk, blk.compute_outputs(t, xb, self._u(srcs, self.z, ext)))
        self.fresh = False

    def _evaluate(self, t, x, ext, z):
        out = np.empty(self.n)
        values = []
        for blk, sl, srcs, picks in self.plan:
            ys = blk.compute_outputs(t, None if sl is None else x[sl[0]:sl[1]], self._u(srcs, z, ext))
            for j, (a, c) in picks:
                out[a:c] = ys[j]
                values.append(ys[j])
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
