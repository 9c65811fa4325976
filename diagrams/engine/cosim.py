"""Stepping the co-simulation blocks of a diagram at a communication point.

``coupling="gauss-seidel"`` (the default): the co-simulation blocks step one
after the other, in the order of the graph (a block whose inputs come from
another one steps after it; the blocks of a feedback loop in the diagram's
order), and a block steps with the outputs its predecessors reached at the end
of the step, ``t + h``, propagated through the static and continuous blocks
between them. ``coupling="jacobi"``: every block steps with the inputs of
``t``, as if in parallel.

``extrapolation="hold"`` (the default) keeps each input constant over the step
(zero-order hold). ``extrapolation="linear"`` makes each input linear over the
step, from its value at ``t`` to an estimate at ``t + h`` computed through the
diagram from the other co-simulation blocks' outputs at ``t + h``: those
reached already (Gauss-Seidel: interpolation), else extrapolated, from the
block's output derivatives where it gives them (``output_derivative_order`` >= 1,
an FMU's ``maxOutputDerivativeOrder``), else from its last two outputs; the
diagram's own sources are read at ``t + h`` (continuous-state blocks with their
states of ``t``). A block that declares
``accepts_input_slopes`` (blocks.core's co-simulation protocol) is given the slopes
in :meth:`do_step`: an FMU takes them as input derivatives if it can interpolate its
inputs, else holds the mid-step value (the trapezoidal mean); either way the
coupling error falls from first to second order in the step. A block that does not
declare it steps with its inputs of ``t`` held.

``cosim_iterations`` = N > 1 (with ``"linear"``, for blocks that declare
``can_roll_back``, as FMUs with ``canGetAndSetFMUstate`` do) repeats each
communication step up to N times: every block is rolled back to ``t`` and steps
again with the inputs' end values taken from the outputs the last pass reached
at ``t + h``, until those change by at most ``cosim_tolerance``: a fixed-point
(waveform) iteration that makes the coupling implicit (trapezoidal).
"""

from __future__ import annotations

from ..errors import DiagramError
from ..graph import sccs

__all__ = ["Coupling", "COUPLINGS", "EXTRAPOLATIONS"]

COUPLINGS = ("gauss-seidel", "jacobi")
EXTRAPOLATIONS = ("hold", "linear")


class Coupling:
    """Called by the compiled diagram as ``coupling(t, k, x)`` after the outputs at ``t_k``."""

    def __init__(self, compiled, input_functions):
        mode = self.mode = compiled.coupling
        self.extrapolation = compiled.extrapolation
        self.iterations, self.tolerance = compiled.cosim_iterations, compiled.cosim_tolerance
        if self.iterations > 1:
            cannot = [b for b in compiled.cosim_blocks if not compiled.blocks[b].can_roll_back]
            if cannot:
                raise DiagramError(f"cosim_iterations = {self.iterations} repeats each step from the blocks' "
                                   f"saved states, which co-simulation block(s) {cannot} cannot save")
            if self.extrapolation != "linear":
                raise DiagramError("cosim_iterations > 1 refines the inputs' values at t + h: use it with "
                                   "extrapolation='linear'")
        self.H = compiled.H
        names = compiled.cosim_blocks
        funcs = dict(zip(names, input_functions))
        order = self._order(compiled, names) if mode == "gauss-seidel" else list(names)
        slot = {b: i for i, b in enumerate(compiled.blocks)}
        self.plan = []
        for b in order:
            blk = compiled.blocks[b]
            self.plan.append((b, blk, slot[b], compiled.timing[b], funcs[b], blk.accepts_input_slopes))
        self.previous: dict[str, tuple] = {}

    @staticmethod
    def _order(compiled, names):
        """Gauss-Seidel order: sources first; a feedback loop in the diagram's order."""
        cs = set(names)
        edges = {b: [] for b in names}
        for b in names:
            seen, todo = set(), [compiled.connections[(b, p.name)][0] for p in compiled.blocks[b].inputs]
            while todo:
                s = todo.pop()
                if s in seen:
                    continue
                seen.add(s)
                if s in cs:
                    if s != b:
                        edges[s].append(b)
                elif compiled.blocks[s].sample_time is None:
                    todo.extend(compiled.connections[(s, p.name)][0] for p in compiled.blocks[s].inputs)
        return [b for comp in sccs(list(names), edges)[::-1] for b in sorted(comp, key=list(names).index)]

    def reset(self):
        self.previous.clear()

    def _inputs(self, fn, t, x, values):
        """The inputs ``fn`` gives with the held outputs of some blocks replaced by ``values``."""
        H = self.H
        saved = [(i, H[i]) for i in values]
        for i, v in values.items():
            H[i] = v
        try:
            return fn(t, x)[0]
        finally:
            for i, v in saved:
                H[i] = v

    def __call__(self, t, k, x):
        linear = self.extrapolation == "linear"
        due = [e for e in self.plan if k >= e[3][1] and (k - e[3][1]) % e[3][0] == 0]
        end = {e[2]: self._extrapolate(e[0], e[1], self.H[e[2]], t) for e in due} if linear else {}
        if self.iterations == 1 or not due:
            self._step(t, x, due, end)
            return
        snaps = [(blk, blk.get_state()) for _, blk, *_ in due]
        try:
            for it in range(self.iterations):
                reached = self._step(t, x, due, end)
                change = max(abs(a - c) for i in reached for yr, ye in zip(reached[i], end[i])
                             for a, c in zip(yr, ye))
                end = reached
                if change <= self.tolerance or it == self.iterations - 1:
                    break
                for blk, snap in snaps:  # roll every block back to t and step again
                    blk.set_state(snap)
        finally:
            for blk, snap in snaps:
                blk.free_state(snap)

    def _step(self, t, x, due, end):
        """Step the blocks due at ``t``; returns their outputs at ``t + h``."""
        gs, linear = self.mode == "gauss-seidel", self.extrapolation == "linear"
        reached = {}  # outputs at t + h of the blocks stepped so far (Gauss-Seidel)
        for n, (b, blk, i, _, inputs, takes) in enumerate(due):
            h = blk.sample_time
            u = self._inputs(inputs, t, x, reached if gs else {})
            if linear and takes:
                u0 = self._inputs(inputs, t, x, {}) if gs and reached else u
                u1 = self._inputs(inputs, t + h, x, {**end, **reached} if gs else end)
                blk.do_step(t, h, u0, [[(a - c) / h for a, c in zip(p1, p0)] for p1, p0 in zip(u1, u0)])
            else:
                blk.do_step(t, h, u)
            if gs and n < len(due) - 1 or self.iterations > 1:
                reached[i] = blk.compute_outputs(t + h, None, u if blk.feedthrough else None)
        return reached

    def _extrapolate(self, b, blk, y, t):
        """Outputs of ``blk`` at ``t + h`` extrapolated from ``y`` at ``t``: from the FMU's output
        derivatives where it gives them, else from the last two values (held at the first step)."""
        h = blk.sample_time
        prev, self.previous[b] = self.previous.get(b), (t, y)
        if blk.output_derivative_order >= 1:
            return tuple([a + h * d for a, d in zip(yp, blk.output_derivatives(p.name))]
                         for yp, p in zip(y, blk.outputs))
        if prev is None or not t > prev[0]:
            return y
        r = h / (t - prev[0])
        return tuple([a + r * (a - c) for a, c in zip(yp, pp)] for yp, pp in zip(y, prev[1]))
