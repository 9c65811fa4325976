"""The exact Jacobian d(dx/dt)/dx of a compiled diagram whose continuous path is all equations.

For SciPy's implicit solvers (Radau, BDF, LSODA): where every block a stage evaluates has
equations (a :class:`~blocks.symbolic.SymbolicBlock`, or a block whose ``as_symbolic()`` gives
one), the chain rule through the feedthrough order gives the Jacobian from the blocks' exact
ones: for each block, ``dy/dx = dg/dx E + dg/du du/dx`` and for its states ``dg -> df``, where
``E`` selects the block's states and ``du/dx`` stacks the sensitivities of the signals wired to
its inputs (held outputs of sampled blocks have none). Otherwise there is none, and SciPy
differences the stage function itself.
"""

from __future__ import annotations

import numpy as np

from .nodes import block_of

__all__ = ["IMPLICIT", "exact_jacobian"]

IMPLICIT = ("Radau", "BDF", "LSODA")


def exact_jacobian(c):
    """``jac(t, x) -> ndarray (n, n)`` for ``c`` (a Compiled diagram), or None if a block a stage
    evaluates has no equations."""
    continuous = [b for b, blk in c.blocks.items() if blk.n_states]
    if not continuous:
        return None
    needed, todo = set(continuous), list(continuous)
    while todo:
        b = todo.pop()
        for p in c.blocks[b].inputs:
            src = c.connections[(b, p.name)][0]
            if src not in needed and src not in c.timing:
                needed.add(src)
                todo.append(src)
    forms = {}
    for b in needed:
        blk = c.blocks[b]
        if blk.hybrid or blk.cosim:
            return None
        form = blk.as_symbolic()
        if form is None:
            return None
        forms[b] = form
    order = [b for b in dict.fromkeys(block_of(n)
                                      for comp, _ in c.components for n in comp) if b in needed]
    n = c.n_states

    def jac(t, x):
        row = c.major(t, -1, x if c.array_mode else list(x), False)[0]
        sens, out = {}, np.zeros((n, n))
        # twice: the first pass gets every input-free output right (a block with states may come
        # after its readers in the feedthrough order), the second everything
        for b in order + order:
            form, blk = forms[b], c.blocks[b]
            u = [v for p in blk.inputs for v in np.ravel(row[c.sig_index[c.connections[(b, p.name)]]])]
            du = [sens.get(c.connections[(b, p.name)], np.zeros((p.size, n))) for p in blk.inputs]
            dudx = np.vstack(du) if du else np.zeros((0, n))
            xb = list(x[slice(*c.state_slice[b])]) if form.n_states else []
            num = form.num
            E = np.zeros((len(xb), n))
            if form.n_states:
                a, e = c.state_slice[b]
                E[:, a:e] = np.eye(e - a)
            gx, gu = np.asarray(num.dgdx(xb, u, t), float), np.asarray(num.dgdu(xb, u, t), float)
            dy = (gx.reshape(-1, len(xb)) @ E if len(xb) else 0.0) + (
                gu.reshape(-1, len(u)) @ dudx if len(u) else 0.0)
            dy = np.broadcast_to(dy, (num.n_outputs, n))
            k = 0
            for p in blk.outputs:
                sens[(b, p.name)] = dy[k:k + p.size]
                k += p.size
            if form.n_states:
                fx, fu = np.asarray(num.dfdx(xb, u, t), float), np.asarray(num.dfdu(xb, u, t), float)
                a, e = c.state_slice[b]
                out[a:e] = fx.reshape(e - a, e - a) @ E + (fu.reshape(e - a, len(u)) @ dudx if len(u) else 0.0)
        return out

    return jac
