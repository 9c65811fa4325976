"""A continuous diagram as the functions ``dx/dt = f(t, x, u)``, ``y = g(t, x, u)`` over its exposed ports,
and their Jacobians by the chain rule over its blocks' own ones.

``u`` stacks the diagram's exposed inputs (:meth:`Diagram.expose_input`), ``y`` its exposed outputs
(:meth:`Diagram.expose_output`), ``x`` the continuous states of its blocks in the order of the flattened
diagram, named ``block.state[i]``. Each block's Jacobians are exact where the block offers them (a
method ``jacobians(t, x, u) -> (dfdx, dfdu, dgdx, dgdu)`` over its stacked states and inputs, a
:class:`~blocks.symbolic.PlantBlock`'s from the sympy Jacobians of its plant, a continuous
:class:`~blocks.StateSpace`'s matrices) and central finite differences of its own methods otherwise;
they are joined along the wiring in feedthrough order, so an exact block stays exact.

Blocks that compute nothing before they start (``needs_start``: a model-exchange FMU) are started at the point
for the analysis and stopped after (:meth:`PointModel.running`).

Refused, with the block named: sampled, co-simulation and ``linearizable = False`` blocks (a
transport delay), an input neither wired nor exposed, and algebraic loops. Hybrid blocks are taken
in their current mode (a relay's is held).
"""

from __future__ import annotations

from contextlib import contextmanager

import numpy as np

from blocks.core import Block
from blocks.differences import difference_jacobians

from ..errors import AlgebraicLoopError, DiagramError
from ..engine.nodes import block_of, feedthrough_order, ports_of
from ..graph import Diagram, flatten

__all__ = ["PointModel", "block_jacobians"]


def block_jacobians(blk: Block, t: float, x, u: tuple) -> tuple[np.ndarray, ...]:
    """``(dfdx, dfdu, dgdx, dgdu, how)`` of one block at ``(t, x, u)``: ``u`` its inputs (one array per
    port), ``f`` its derivatives, ``g`` its outputs stacked; ``how`` is ``"exact"``, ``"finite differences"``, or
    what a block's own ``jacobians`` says (an FMU's: its directional derivatives; it returns None to be
    differenced)."""
    n = blk.n_states
    uf = np.concatenate([np.asarray(v, dtype=float) for v in u]) if u else np.zeros(0)
    own = getattr(blk, "jacobians", None)
    given = own(t, x, u) if callable(own) else None  # (dfdx, dfdu, dgdx, dgdu[, how]) over its stacked x and u
    if given is not None:
        fx, fu, gx, gu = given[:4]
        ny = sum(p.size for p in blk.outputs)
        return (np.asarray(fx, dtype=float).reshape(n, n), np.asarray(fu, dtype=float).reshape(n, uf.size),
                np.asarray(gx, dtype=float).reshape(ny, n), np.asarray(gu, dtype=float).reshape(ny, uf.size),
                given[4] if len(given) > 4 else "exact")
    num = getattr(blk, "num", None)
    if num is not None and hasattr(num, "dfdx"):  # a PlantBlock: the plant's exact Jacobians
        xl, ul = list(map(float, x)), list(map(float, uf))
        ny = sum(p.size for p in blk.outputs)
        return (np.asarray(num.dfdx(xl, ul), dtype=float).reshape(n, n),
                np.asarray(num.dfdu(xl, ul), dtype=float).reshape(n, uf.size),
                np.asarray(num.dgdx(xl, ul), dtype=float).reshape(ny, n),
                np.asarray(num.dgdu(xl, ul), dtype=float).reshape(ny, uf.size), "exact")
    if type(blk).__name__ in ("StateSpace", "TransferFunction") and hasattr(blk, "A") and blk.sample_time is None:
        return blk.A, blk.B, blk.C, blk.D, "exact"
    return difference_jacobians(blk, t, x, u)


class PointModel:
    """``diagram`` flattened and ordered for evaluation at a point: :meth:`evaluate` and :meth:`jacobian`."""

    def __init__(self, diagram: Diagram, what: str = "linearize"):
        if not isinstance(diagram, Diagram):
            raise DiagramError(f"{what} needs a Diagram, got {type(diagram).__name__}")
        self.what = what
        flat = flatten(diagram)
        if not flat.blocks:
            raise DiagramError(f"{what}: the diagram has no blocks")
        self.blocks, self.connections = flat.blocks, flat.connections
        self.in_names, self.in_sizes, self.in_targets = [], [], {}
        for name, targets in diagram.exposed_inputs.items():
            port = diagram.input_port(name)
            self.in_names.append(name)
            self.in_sizes.append(port.size)
            for b, p in targets:
                for tb, tp in flat.inner_inputs.get((b, p), [(b, p)]):
                    self.in_targets[(tb, tp)] = len(self.in_names) - 1
        self.out_names = list(diagram.exposed_outputs)
        self.out_sources = [flat.inner_outputs.get(src, src) for src in diagram.exposed_outputs.values()]
        self.out_sizes = [diagram.output_port(n).size for n in self.out_names]
        self._check()
        self._order()
        self.state_slice, n = {}, 0
        for b, blk in self.blocks.items():
            if blk.n_states:
                self.state_slice[b] = (n, n + blk.n_states)
                n += blk.n_states
        self.n_states = n
        self.state_names = [f"{b}.state[{i}]" for b, (a, c) in self.state_slice.items() for i in range(c - a)]
        self.n_inputs, self.n_outputs = sum(self.in_sizes), sum(self.out_sizes)
        self.input_names = _scalar_names(self.in_names, self.in_sizes)
        self.output_names = _scalar_names(self.out_names, self.out_sizes)

    def _check(self):
        for b, blk in self.blocks.items():
            if blk.cosim or blk.sample_time is not None:
                kind = "a co-simulation block" if blk.cosim else f"sampled (Ts = {blk.sample_time:g} s)"
                raise DiagramError(f"{self.what} works on continuous diagrams: {blk.describe()} is {kind}; "
                                   "linearise its continuous part, or use a continuous form of the block")
            if not getattr(blk, "linearizable", True):
                raise DiagramError(f"{self.what}: {blk.describe()} has no finite-dimensional linearisation "
                                   "(a delay: replace it by a rational approximation, e.g. control.pade)")
        missing = [f"{b}.{p.name}" for b, blk in self.blocks.items() for p in blk.inputs
                   if (b, p.name) not in self.connections and (b, p.name) not in self.in_targets]
        if missing:
            raise DiagramError(f"{self.what}: input{'s' if len(missing) > 1 else ''} {', '.join(missing)} "
                               "neither connected nor exposed (Diagram.expose_input)")

    def _order(self):
        order = feedthrough_order(self.blocks, self.connections)
        for comp, loop in order.components:
            if loop:
                names = sorted({block_of(n) for n in comp})
                raise AlgebraicLoopError(f"{self.what}: algebraic loop through blocks {names}: not handled here "
                                         "(give one of its blocks no direct feedthrough)", names)
        self.order = [comp[0] for comp, _ in order.components]

    # -- blocks that run only once started ------------------------------------------------------
    @contextmanager
    def running(self, t: float, u):
        """Within: the blocks that compute nothing before ``start`` (``needs_start``: an FMU) started at ``t``;
        one whose initial event waits for its inputs (``needs_initial_event``) has had it, with the inputs the
        diagram gives it at ``(t, initial states, u)``, as the master gives them at t0. Stopped on leaving."""
        started = [b for b, blk in self.blocks.items() if blk.needs_start]
        try:
            for b in started:
                self.blocks[b].start(t)
            waiting = [b for b in started if self.blocks[b].needs_initial_event]
            if waiting:
                x0 = self.state_vector(None)
                _, _, _, ins = self.evaluate(t, x0, u)
                for b in waiting:
                    a, c = self.state_slice.get(b, (0, 0))
                    self.blocks[b].handle_event(t, x0[a:c], ins[b])
            yield self
        finally:
            for b in started:
                self.blocks[b].stop()

    # -- points --------------------------------------------------------------------------------
    def state_vector(self, x) -> np.ndarray:
        """``x`` as the full state vector: None (the blocks' initial states), a vector, or
        ``{block: values}`` over the initial states."""
        x0 = [np.asarray(self.blocks[b].initial_state(), dtype=float).ravel() for b in self.state_slice]
        full = np.concatenate(x0) if x0 else np.zeros(0)
        if x is None:
            return full
        if isinstance(x, dict):
            for b, v in x.items():
                if b not in self.state_slice:
                    raise DiagramError(f"{self.what}: x names {b!r}, which is no block with continuous states; "
                                       f"blocks with states: {list(self.state_slice)}")
                a, c = self.state_slice[b]
                v = np.atleast_1d(np.asarray(v, dtype=float)).ravel()
                if v.size != c - a:
                    raise DiagramError(f"{self.what}: x[{b!r}] has {v.size} values for {c - a} states")
                full[a:c] = v
            return full
        v = np.atleast_1d(np.asarray(x, dtype=float)).ravel()
        if v.size != self.n_states:
            raise DiagramError(f"{self.what}: x has {v.size} values for the diagram's {self.n_states} states "
                               f"({', '.join(self.state_names) or 'none'})")
        return v

    def input_vector(self, u) -> np.ndarray:
        """``u`` as the stacked exposed inputs: None (zeros), a vector, or ``{input: values}`` over zeros."""
        full = np.zeros(self.n_inputs)
        if u is None:
            return full
        if isinstance(u, dict):
            offsets = np.cumsum([0] + self.in_sizes)
            for name, v in u.items():
                if name not in self.in_names:
                    raise DiagramError(f"{self.what}: u names {name!r}, which is no exposed input; "
                                       f"exposed inputs: {self.in_names}")
                i = self.in_names.index(name)
                v = np.atleast_1d(np.asarray(v, dtype=float)).ravel()
                if v.size != self.in_sizes[i]:
                    raise DiagramError(f"{self.what}: u[{name!r}] has {v.size} values for size {self.in_sizes[i]}")
                full[offsets[i]:offsets[i + 1]] = v
            return full
        v = np.atleast_1d(np.asarray(u, dtype=float)).ravel()
        if v.size != self.n_inputs:
            raise DiagramError(f"{self.what}: u has {v.size} values for the diagram's {self.n_inputs} exposed "
                               f"input values ({', '.join(self.input_names) or 'none'})")
        return v

    def _inputs_of(self, b, sig, u_split):
        """Block ``b``'s inputs from the signals known so far; one not known yet, which by the order none
        of the outputs evaluated now depends on, is the block's placeholder (as the master gives it)."""
        blk = self.blocks[b]
        out = []
        for p in blk.inputs:
            key = (b, p.name)
            if key in self.in_targets:
                out.append(u_split[self.in_targets[key]])
            else:
                src = self.connections[key]
                out.append(sig[src] if src in sig else blk.input_placeholder(p))
        return tuple(out)

    def evaluate(self, t: float, x, u):
        """``(dx/dt, y, signals, inputs)`` at a point: the derivatives, the exposed outputs stacked,
        every signal by ``(block, port)`` and every block's inputs."""
        x, u = np.asarray(x, dtype=float), np.asarray(u, dtype=float)
        offsets = np.cumsum([0] + self.in_sizes)
        u_split = [u[a:c] for a, c in zip(offsets[:-1], offsets[1:])]
        sig, dx = {}, np.zeros(self.n_states)
        for node in self.order:  # the outputs, in feedthrough order
            b = block_of(node)
            blk = self.blocks[b]
            a, c = self.state_slice.get(b, (0, 0))
            xb = x[a:c] if c > a else None
            if blk.outputs_are_states and type(blk).compute_outputs is Block.compute_outputs:
                ys = (xb,)
            else:
                ys = blk.compute_outputs(t, xb, self._inputs_of(b, sig, u_split) if blk.feedthrough else None)
            ports = set(ports_of(self.blocks, node))
            for p, y in zip(blk.outputs, ys):
                if p.name in ports:
                    sig[(b, p.name)] = np.asarray(y, dtype=float).ravel()
        ins = {b: self._inputs_of(b, sig, u_split) for b in self.blocks}  # every signal known now
        for b, (a, c) in self.state_slice.items():
            dx[a:c] = np.asarray(self.blocks[b].derivatives(t, x[a:c], ins[b]), dtype=float)
        y = np.concatenate([sig[s] for s in self.out_sources]) if self.out_sources else np.zeros(0)
        return dx, y, sig, ins

    def jacobian(self, t: float, x, u):
        """``(A, B, C, D, how)`` at a point; ``how`` says per block whether its Jacobians were exact."""
        x, u = np.asarray(x, dtype=float), np.asarray(u, dtype=float)
        _, _, _, ins = self.evaluate(t, x, u)
        n, m = self.n_states, self.n_inputs
        offsets = np.cumsum([0] + self.in_sizes)
        jac, how = {}, {}
        for b, blk in self.blocks.items():
            a, c = self.state_slice.get(b, (0, 0))
            *jac[b], how[b] = block_jacobians(blk, t, x[a:c], ins[b])
        dsx, dsu = {}, {}  # d signal / dx, d signal / du

        def selector(b):
            a, c = self.state_slice.get(b, (0, 0))
            ex = np.zeros((c - a, n))
            ex[:, a:c] = np.eye(c - a)
            return ex

        def input_rows(b):
            rows_x, rows_u = [], []
            for p in self.blocks[b].inputs:
                key = (b, p.name)
                if key in self.in_targets:
                    i = self.in_targets[key]
                    sel = np.zeros((p.size, m))
                    sel[:, offsets[i]:offsets[i + 1]] = np.eye(p.size)
                    rows_x.append(np.zeros((p.size, n)))
                    rows_u.append(sel)
                else:  # a source not known yet: none of the outputs depends on it
                    src = self.connections[key]
                    rows_x.append(dsx.get(src, np.zeros((p.size, n))))
                    rows_u.append(dsu.get(src, np.zeros((p.size, m))))
            return (np.vstack(rows_x) if rows_x else np.zeros((0, n)),
                    np.vstack(rows_u) if rows_u else np.zeros((0, m)))

        for node in self.order:
            b = block_of(node)
            blk = self.blocks[b]
            _, _, gx, gu = jac[b]
            ux, uu = input_rows(b)  # an input not known yet has no sensitivity: no output here depends on it
            yx, yu = gx @ selector(b) + gu @ ux, gu @ uu
            k, ports = 0, set(ports_of(self.blocks, node))
            for p in blk.outputs:
                if p.name in ports:
                    dsx[(b, p.name)], dsu[(b, p.name)] = yx[k:k + p.size], yu[k:k + p.size]
                k += p.size
        A, B = np.zeros((n, n)), np.zeros((n, m))
        for b, (a, c) in self.state_slice.items():
            fx, fu, _, _ = jac[b]
            ux, uu = input_rows(b)
            A[a:c] = fx @ selector(b) + fu @ ux
            B[a:c] = fu @ uu
        C = np.vstack([dsx[s] for s in self.out_sources]) if self.out_sources else np.zeros((0, n))
        D = np.vstack([dsu[s] for s in self.out_sources]) if self.out_sources else np.zeros((0, m))
        return A, B, C, D, how


def _scalar_names(names, sizes):
    return [n if s == 1 else f"{n}[{i}]" for n, s in zip(names, sizes) for i in range(s)]
