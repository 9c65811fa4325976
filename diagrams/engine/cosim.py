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

A block's communication step ``h`` is its ``sample_time``, or the master's ``dt`` if it has none;
in a run whose last master step is shortened to end at ``t_end``, a step that would pass
``t_end`` ends there (the master checked the block ``can_vary_step``). A slope that is not finite
(an FMU's output derivatives, or what was extrapolated, at the first step say) is not passed on:
that input is held over that step, and the log says so (warning, once per run and block).
Only real signals are extrapolated: integers, Booleans, text and bytes (``Port.dtype``,
:mod:`blocks.dtypes`) change at communication points only, and are held over each step.
"""

from __future__ import annotations

import logging
from math import isfinite

from blocks.dtypes import is_float

from ..errors import DiagramError
from ..graph import sccs

log = logging.getLogger(__name__)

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
            self.plan.append((b, blk, slot[b], compiled.timing[b], funcs[b], blk.accepts_input_slopes,
                              compiled.period[b]))
        self.previous: dict[str, tuple] = {}
        self.t_end, self.warned = None, set()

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
                elif s not in compiled.timing:
                    todo.extend(compiled.connections[(s, p.name)][0] for p in compiled.blocks[s].inputs)
        return [b for comp in sccs(list(names), edges)[::-1] for b in sorted(comp, key=list(names).index)]

    def reset(self, t_end=None):
        """A new run; ``t_end``: where it ends after a shortened last master step (else None)."""
        self.previous.clear()
        self.t_end, self.warned = t_end, set()

    def _warn_once(self, key, message):
        if key not in self.warned:
            self.warned.add(key)
            log.warning("%s (said once per run)", message)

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
        te = self.t_end
        due = [(b, blk, i, h if te is None or t + h <= te else te - t, fn, takes)
               for b, blk, i, (p, o), fn, takes, h in self.plan if k >= o and (k - o) % p == 0]
        end = {e[2]: self._extrapolate(e[0], e[1], self.H[e[2]], t, e[3]) for e in due} if linear else {}
        if self.iterations == 1 or not due:
            self._step(t, x, due, end)
            return
        snaps = [(blk, blk.get_state()) for _, blk, *_ in due]
        try:
            for it in range(self.iterations):
                reached = self._step(t, x, due, end)
                change = max(_change(a, c) for i in reached for yr, ye in zip(reached[i], end[i])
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
        for n, (b, blk, i, h, inputs, takes) in enumerate(due):
            u = self._inputs(inputs, t, x, reached if gs else {})
            if linear and takes:
                u0 = self._inputs(inputs, t, x, {}) if gs and reached else u
                u1 = self._inputs(inputs, t + h, x, {**end, **reached} if gs else end)
                blk.do_step(t, h, u0, self._slopes(blk, t, h, u0, u1))
            else:
                blk.do_step(t, h, u)
            if gs and n < len(due) - 1 or self.iterations > 1:
                reached[i] = blk.compute_outputs(t + h, None, u if blk.feedthrough else None)
        return reached

    def _slopes(self, blk, t, h, u0, u1):
        """The inputs' slopes over the step; ``None`` (held) for an input whose slope is not finite."""
        out = []
        for p, p1, p0 in zip(blk.inputs, u1, u0):
            if not is_float(p.dtype):  # held over the step
                out.append(None)
                continue
            s = [(a - c) / h for a, c in zip(p1, p0)]
            if not all(map(isfinite, s)):
                self._warn_once(("slope", blk.name, p.name), (
                    f"{blk.describe()}: the slope of input {p.name!r} over the step from t = {t:g} s is "
                    f"not finite ({s}); that input is held over the step"))
                s = None
            out.append(s)
        return out

    def _extrapolate(self, b, blk, y, t, h):
        """Outputs of ``blk`` at ``t + h`` extrapolated from ``y`` at ``t``: from the FMU's output
        derivatives where it gives them, else from the last two values (held at the first step).
        Non-finite derivatives are said (and stay: the slopes they make are not passed on)."""
        prev, self.previous[b] = self.previous.get(b), (t, y)
        if blk.output_derivative_order >= 1:
            ends = []
            for yp, p in zip(y, blk.outputs):
                if not is_float(p.dtype):
                    ends.append(yp)
                    continue
                d = blk.output_derivatives(p.name)
                if not all(map(isfinite, d)):
                    self._warn_once(("derivatives", b, p.name), (
                        f"{blk.describe()}: output derivatives of {p.name!r} at t = {t:g} s are not finite "
                        f"({list(d)}); the inputs fed from them are held over that step"))
                ends.append([a + h * v for a, v in zip(yp, d)])
            return tuple(ends)
        if prev is None or not t > prev[0]:
            return y
        r = h / (t - prev[0])
        return tuple([a + r * (a - c) for a, c in zip(yp, pp)] if is_float(p.dtype) else yp
                     for yp, pp, p in zip(y, prev[1], blk.outputs))


def _change(a, c) -> float:
    """How much a value moved between two passes (0 or inf for values that are not numbers)."""
    try:
        return abs(a - c)
    except TypeError:
        return 0.0 if a == c else float("inf")
