"""A diagram's right-hand side at one point, evaluated from its blocks alone: the oracle of the linearize
property (it shares no code with ``diagrams.analysis`` nor with the engine).

:class:`Point` flattens the diagram, maps its exposed inputs to the inputs they feed and its exposed outputs
to the ports they carry, and evaluates at ``(t, x, u)`` each group of a block's outputs that depend on the same
inputs as soon as those are known (a block without direct feedthrough at once, given ``u = None``), the
inputs not known yet given as the block's ``input_placeholder`` (the calling convention of blocks.core);
then every block's derivatives, all inputs known. ``x`` stacks the blocks' continuous states in the
flattened diagram's order, ``u`` the exposed inputs in their order, ``y`` the exposed outputs.
"""

from __future__ import annotations

import numpy as np

from diagrams.graph import flatten

__all__ = ["Point"]


class Point:
    def __init__(self, diagram):
        flat = flatten(diagram)
        self.blocks, self.connections = flat.blocks, flat.connections
        self.feeds = {}  # flat (block, input) -> index of the exposed input that feeds it
        self.in_sizes = [diagram.input_port(name).size for name in diagram.exposed_inputs]
        for k, targets in enumerate(diagram.exposed_inputs.values()):
            for b, p in targets:
                for target in flat.inner_inputs.get((b, p), [(b, p)]):
                    self.feeds[target] = k
        self.out = [flat.inner_outputs.get(src, src) for src in diagram.exposed_outputs.values()]
        self.slices, n = {}, 0
        for b, blk in self.blocks.items():
            if blk.n_states:
                self.slices[b] = (n, n + blk.n_states)
                n += blk.n_states
        self.n_states = n
        self.state_names = [f"{b}.state[{i}]" for b, (a, c) in self.slices.items() for i in range(c - a)]

    def initial_state(self) -> np.ndarray:
        x = [np.asarray(self.blocks[b].initial_state(), dtype=float).ravel() for b in self.slices]
        return np.concatenate(x) if x else np.zeros(0)

    def _x(self, b, x):
        a, c = self.slices.get(b, (0, 0))
        return list(x[a:c]) if c > a else None

    def evaluate(self, t: float, x, u) -> tuple[np.ndarray, np.ndarray]:
        """``(dx/dt, y)`` at ``(t, x, u)`` (``u``: one array per exposed input)."""
        values = {}  # (block, port) -> its value

        def source(b, p):
            k = self.feeds.get((b, p))
            return ("u", k) if k is not None else self.connections[(b, p)]

        def known(b, p):
            src = source(b, p)
            return src[0] == "u" or src in values

        def value(b, p):
            src = source(b, p)
            return list(u[src[1]]) if src[0] == "u" else values[src]

        todo = {}  # (block, the inputs a group of its outputs depends on) -> the group
        for b, blk in self.blocks.items():
            for p in blk.outputs:
                todo.setdefault((b, tuple(blk.output_dependencies(p.name))), []).append(p.name)
        while todo:
            progress = False
            for (b, reads), ports in list(todo.items()):
                blk = self.blocks[b]
                if not all(known(b, i) for i in reads):
                    continue
                if not blk.feedthrough:
                    ys = blk.compute_outputs(t, self._x(b, x), None)
                else:
                    ins = tuple(value(b, p.name) if known(b, p.name) else blk.input_placeholder(p) for p in blk.inputs)
                    ys = blk.compute_outputs(t, self._x(b, x), ins)
                wanted = set(ports)
                values.update({(b, p.name): list(np.ravel(y)) for p, y in zip(blk.outputs, ys) if p.name in wanted})
                del todo[(b, reads)]
                progress = True
            if not progress:
                raise RuntimeError(f"cannot order the blocks {sorted({b for b, _ in todo})}: a loop")
        dx = []
        for b in self.slices:
            blk = self.blocks[b]
            dx += list(np.ravel(blk.derivatives(t, self._x(b, x), tuple(value(b, p.name) for p in blk.inputs))))
        y = [v for b, p in self.out for v in values[(b, p)]]
        return np.array(dx, dtype=float), np.array(y, dtype=float)
